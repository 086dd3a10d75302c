# `cmake --install` and the .deb: the layout of core/include/ffconform/install_layout.h under a prefix.
#   bin/ffconform
#   lib/ffconform/libOSMesa.so.8          the drop-in shim, private: never on the loader's path
#   lib/ffconform/ffconform-worker        the worker processes' program
#   lib/ffconform/glut/libglut.so.3.12    the headless GLUT (and libglut.so.3), private as the shim is
#   lib/ffconform/libffconform_capture.so the capture layer exec preloads (docs/capture.md)
#   share/ffconform/suites/               the built-in suites
#   lib/cmake/ffconform/                  find_package(ffconform CONFIG): ffconform::ffconform, ffconform_add_suite
#   share/doc/ffconform/                  README.md, CHANGELOG.md, docs/*.md, scenes/README.md
# Every path is relative to the prefix, so the tree can be moved after installing (tests/install_test.sh).
include(CMakePackageConfigHelpers)

install(TARGETS ffconform EXPORT ffconformTargets RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# The program worker processes run (without OpenImageIO), private as the shim is.
install(TARGETS ffconform-worker RUNTIME DESTINATION "${FFCONFORM_INSTALL_PRIVATE_LIBDIR}")
# libOSMesa.so.8 (and the file it names, libOSMesa.so.8.0.0); no libOSMesa.so: nothing links against it.
install(TARGETS ffshim_osmesa LIBRARY DESTINATION "${FFCONFORM_INSTALL_PRIVATE_LIBDIR}" NAMELINK_SKIP)
# The headless GLUT (docs/glut.md), its own folder so `exec` can put it on LD_LIBRARY_PATH without the shim;
# libglut.so.3, the soname of freeglut builds elsewhere, beside it as a link.
install(TARGETS ffconform_glut LIBRARY DESTINATION "${FFCONFORM_INSTALL_PRIVATE_LIBDIR}/glut" NAMELINK_SKIP)
install(FILES "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}/glut/libglut.so.3"
  DESTINATION "${FFCONFORM_INSTALL_PRIVATE_LIBDIR}/glut")
# The image codec module, which the binary opens from the same folder when it reads or writes an image file.
install(TARGETS ffconform_images LIBRARY DESTINATION "${FFCONFORM_INSTALL_PRIVATE_LIBDIR}")
# The capture layer `ffconform exec` preloads into a program (docs/capture.md), beside the drop-in.
install(TARGETS ffconform_capture LIBRARY DESTINATION "${FFCONFORM_INSTALL_PRIVATE_LIBDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/scenes/suites/" DESTINATION "${FFCONFORM_INSTALL_SUITESDIR}")

install(EXPORT ffconformTargets NAMESPACE ffconform:: DESTINATION "${FFCONFORM_INSTALL_CMAKEDIR}")
configure_package_config_file(cmake/ffconformConfig.cmake.in "${PROJECT_BINARY_DIR}/ffconformConfig.cmake"
  INSTALL_DESTINATION "${FFCONFORM_INSTALL_CMAKEDIR}"
  PATH_VARS FFCONFORM_INSTALL_SUITESDIR FFCONFORM_INSTALL_PRIVATE_LIBDIR)
# docs/stability.md: within a major version the CLI, scene keys and report schemas only grow.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ffconformConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ffconformConfig.cmake" "${PROJECT_BINARY_DIR}/ffconformConfigVersion.cmake"
  cmake/FFConformSuite.cmake DESTINATION "${FFCONFORM_INSTALL_CMAKEDIR}")

# The docs keep their relative places, so README.md's links to docs/ and scenes/README.md still resolve.
set(doc_dir "${CMAKE_INSTALL_DOCDIR}")
install(FILES README.md CHANGELOG.md DESTINATION "${doc_dir}")
file(GLOB doc_pages CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md")
install(FILES ${doc_pages} DESTINATION "${doc_dir}/docs")
install(FILES scenes/README.md DESTINATION "${doc_dir}/scenes")

# cpack -G DEB (tests/package_test.sh checks the package). Installs under /usr: /usr/bin/ffconform,
# /usr/lib/ffconform/libOSMesa.so.8 (the private folder keeps it off the loader's path, so Mesa's
# /usr/lib/x86_64-linux-gnu/libOSMesa.so.8 is what every other program still gets).
set(CPACK_PACKAGE_NAME ffconform)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VENDOR "ffconform")
set(CPACK_PACKAGE_CONTACT "ffconform maintainers <ffconform@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
# dpkg-shlibdeps finds what the binaries link (libopenimageio2.4, libstdc++6, libc6, ...); Mesa is loaded
# with dlopen at run time, so libosmesa6 is named here.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6 (>= 22.3)")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "${PROJECT_DESCRIPTION}.\n Renders fixed-function GL scenes on Mesa's llvmpipe or softpipe (through OSMesa) and on a\n test renderer, compares every pixel and writes report.json and junit.xml. Ships its own\n fixed-function engine as a private drop-in libOSMesa.so.8 and a CMake package with\n ffconform_add_suite() for registering scene suites as CTest tests.")
include(CPack)
