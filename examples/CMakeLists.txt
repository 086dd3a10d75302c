# Our own fixed-function programs in the classic style (examples/README.md): compiled against Debian's freeglut
# headers and linked -lglut -lGLU -lGL as any GLUT program is (the OSMesa one -lOSMesa -lGLU), so they run unmodified
# under the headless GLUT with an OSMesa library preloaded, as `ffconform exec` runs them.
find_path(FFCONFORM_FREEGLUT_INCLUDE_DIR GL/freeglut.h)
find_library(FFCONFORM_SYSTEM_GLUT glut)
find_library(FFCONFORM_SYSTEM_GL GL)
set(examples_possible OFF)
if(FFCONFORM_FREEGLUT_INCLUDE_DIR AND FFCONFORM_SYSTEM_GLUT AND FFCONFORM_SYSTEM_GL AND GLU_FOUND)
  set(examples_possible ON)
endif()
option(FFCONFORM_BUILD_EXAMPLES "Build the example programs in examples/ (needs freeglut3-dev and libglu1-mesa-dev)"
  ${examples_possible})
if(NOT FFCONFORM_BUILD_EXAMPLES)
  return()
endif()
if(NOT examples_possible)
  message(FATAL_ERROR "FFCONFORM_BUILD_EXAMPLES=ON needs freeglut's headers and libglut.so, libGL.so and GLU, but "
    "GL/freeglut.h: \"${FFCONFORM_FREEGLUT_INCLUDE_DIR}\", libglut: \"${FFCONFORM_SYSTEM_GLUT}\", libGL: "
    "\"${FFCONFORM_SYSTEM_GL}\"; install freeglut3-dev and libglu1-mesa-dev (scripts/install-deps), or configure "
    "with -DFFCONFORM_BUILD_EXAMPLES=OFF")
endif()

# The GLUT programs and the frames each draws under FFCONFORM_GLUT_FRAMES=3 (the tests check that many were written).
set(FFCONFORM_GLUT_EXAMPLES material_grid moving_light spotlights color_material teapot wire_overlay fog keyboard
  PARENT_SCOPE)
set(glut_examples material_grid moving_light spotlights color_material teapot wire_overlay fog keyboard)
foreach(name IN LISTS glut_examples)
  add_executable(example_${name} ${name}.c)
  set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name} RUNTIME_OUTPUT_DIRECTORY
    "${PROJECT_BINARY_DIR}/examples")
  target_include_directories(example_${name} PRIVATE ${FFCONFORM_FREEGLUT_INCLUDE_DIR})
  target_link_libraries(example_${name} PRIVATE ${FFCONFORM_SYSTEM_GLUT} PkgConfig::GLU ${FFCONFORM_SYSTEM_GL} m)
endforeach()
add_executable(example_osmesa_quadrics osmesa_quadrics.c)
set_target_properties(example_osmesa_quadrics PROPERTIES OUTPUT_NAME osmesa_quadrics RUNTIME_OUTPUT_DIRECTORY
  "${PROJECT_BINARY_DIR}/examples")
target_link_libraries(example_osmesa_quadrics PRIVATE PkgConfig::OSMESA PkgConfig::GLU)
# Ordinary programs, as users build them: no sanitizers (they run behind a preloaded libOSMesa.so.8, which must be
# first in the library list).
foreach(name IN LISTS glut_examples ITEMS osmesa_quadrics)
  target_compile_options(example_${name} PRIVATE -fno-sanitize=all)
  target_link_options(example_${name} PRIVATE -fno-sanitize=all)
  # Built with the GLUT they run on, though they link Debian's libglut.so (same soname).
  add_dependencies(example_${name} ffconform_glut)
endforeach()
