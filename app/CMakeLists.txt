# The bench's scenes alone (bench/bench_shim.cpp times them in-process).
add_library(ffconform_bench_scenes STATIC bench_scenes.cpp)
target_include_directories(ffconform_bench_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The ffconform CLI. Everything but main.cpp is a library, so tests link the code that ships.
add_library(ffconform_app STATIC run.cpp bench.cpp curves.cpp)
# `ffconform fuzz` (issue 15, item 5).
target_sources(ffconform_app PRIVATE fuzz.cpp)
target_include_directories(ffconform_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ffconform_app PUBLIC ffconform_bench_scenes ffconform_evaluate)

# `ffconform export` (issue 15, item 4).
target_sources(ffconform_app PRIVATE export.cpp)

add_executable(ffconform main.cpp)
target_link_libraries(ffconform PRIVATE ffconform_app CLI11::CLI11)
# In bin/ as installed, so the layout lookup (ffconform/install_layout.h) serves the build tree too.
set_target_properties(ffconform PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
add_dependencies(ffconform ffconform-worker)
if(TARGET ffshim_osmesa)
  add_dependencies(ffconform ffshim_osmesa)
endif()

# `ffconform exec` (issue 18): a user's program on both sides through the capture layer.
target_sources(ffconform_app PRIVATE exec.cpp)

# `ffconform reduce` (app/reduce.cpp).
target_sources(ffconform_app PRIVATE reduce.cpp)
# `ffconform explain` (issue 15, item 1): its flag table and command, in the app library so tests link it.
target_sources(ffconform_app PRIVATE explain.cpp)
target_link_libraries(ffconform_app PUBLIC CLI11::CLI11)
