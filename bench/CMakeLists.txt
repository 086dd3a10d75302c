# Benchmarks: their own targets, never run by ctest; results are ratios measured in one run.
find_package(benchmark REQUIRED)
add_executable(bench_loop bench_loop.cpp)
target_link_libraries(bench_loop PRIVATE ffconform_scenes ffconform_compare benchmark::benchmark)
target_compile_definitions(bench_loop PRIVATE FFCONFORM_SUITES_DIR="${PROJECT_SOURCE_DIR}/scenes/suites")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE ffconform_app nlohmann_json::nlohmann_json)
target_compile_definitions(bench_render PRIVATE FFCONFORM_SUITES_DIR="${PROJECT_SOURCE_DIR}/scenes/suites"
  FFCONFORM_EXECUTABLE="$<TARGET_FILE:ffconform>")
add_dependencies(bench_render ffconform)

add_executable(bench_shim bench_shim.cpp)
target_link_libraries(bench_shim PRIVATE ffshim_api ffconform_bench_scenes ffconform_scenes benchmark::benchmark nlohmann_json::nlohmann_json)
target_compile_definitions(bench_shim PRIVATE FFCONFORM_SUITES_DIR="${PROJECT_SOURCE_DIR}/scenes/suites")

add_executable(bench_vertex bench_vertex.cpp)
target_link_libraries(bench_vertex PRIVATE ffshim_light benchmark::benchmark)
