find_package(Catch2 REQUIRED)
include(Catch)

add_library(ffconform_catch_main OBJECT catch_main.cpp)
target_link_libraries(ffconform_catch_main PUBLIC Catch2::Catch2)

# One test program per component; every TEST_CASE is registered with CTest on its own.
function(ffconform_add_test_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:ffconform_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    FFCONFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FFCONFORM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES ENVIRONMENT "NO_COLOR=1")
endfunction()

ffconform_add_test_program(test_scenes SOURCES test_json.cpp test_scene_parse.cpp test_sweep.cpp
  test_geometry.cpp test_replay.cpp LIBS ffconform_scenes glm::glm)
ffconform_add_test_program(test_compare SOURCES test_compare.cpp test_image_io.cpp test_idiff.cpp
  LIBS ffconform_compare OpenImageIO::OpenImageIO)
