# The headless GLUT (docs/glut.md): a drop-in libglut.so.3.12 over the OSMesa API, for unmodified GLUT programs
# that `ffconform exec` runs on Mesa and on the shim. Its window is an OSMesa context; its main loop is driven by a
# virtual clock and a file of scripted events.
# GLOBAL: the tests and examples link it too.
pkg_check_modules(GLU REQUIRED IMPORTED_TARGET GLOBAL glu)

add_library(ffconform_glut SHARED
  src/glut_main.cpp
  src/glut_events.cpp
  src/glut_fonts.cpp
  src/glut_shapes.cpp)
target_link_libraries(ffconform_glut PRIVATE PkgConfig::OSMESA PkgConfig::GLU ${CMAKE_DL_LIBS})
set_target_properties(ffconform_glut PROPERTIES
  OUTPUT_NAME glut
  # Debian 12's freeglut soname, the one programs linked there record; the file is named the same.
  VERSION 3.12 SOVERSION 3.12
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}/glut"
  LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/libglut.map")
target_link_options(ffconform_glut PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/libglut.map -Wl,--no-undefined)
# Loaded into programs built without sanitizers, and behind an LD_PRELOADed libOSMesa.so.8 that must come first in
# the library list, where ASan's runtime would insist on being first: never instrumented.
target_compile_options(ffconform_glut PRIVATE -fno-sanitize=all)
target_link_options(ffconform_glut PRIVATE -fno-sanitize=all)
# libglut.so.3: the soname of freeglut builds elsewhere (programs linked on other distributions record it).
add_custom_command(TARGET ffconform_glut POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink libglut.so.3.12 libglut.so.3
  WORKING_DIRECTORY "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}/glut" VERBATIM)
