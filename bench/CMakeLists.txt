# Benchmarks: their own targets, never run by ctest; results are ratios measured in one run.
find_package(benchmark REQUIRED)
add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE ffconform_scenes ffconform_compare benchmark::benchmark)
target_compile_definitions(bench_loop PRIVATE FFCONFORM_SUITES_DIR="${PROJECT_SOURCE_DIR}/scenes/suites")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE ffconform_app)
target_compile_definitions(bench_render PRIVATE FFCONFORM_SUITES_DIR="${PROJECT_SOURCE_DIR}/scenes/suites"
  FFCONFORM_EXECUTABLE="$<TARGET_FILE:ffconform>")
add_dependencies(bench_render ffconform)
