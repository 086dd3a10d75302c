# Evaluation: between the backends and the reports. Worker processes (a crash or hang becomes a result),
# the reference cache, rendering a case on a side, knife edges, tolerances, expectations, the verdict.
add_library(ffconform_evaluate STATIC
  src/evaluate.cpp
  src/curves.cpp
  src/cache.cpp
  src/baseline.cpp
  src/mesa_version.cpp
  src/fuzz_run.cpp
  src/blame.cpp
  src/trace_edits.cpp
  src/reduce_trace.cpp
  src/exec.cpp
)
target_include_directories(ffconform_evaluate PUBLIC include)
target_link_libraries(ffconform_evaluate PUBLIC ffconform_core ffconform_scenes ffconform_compare ffconform_worker
  ffconform_reference Threads::Threads)

# ffconform explain (explain.h): it replays a case on the shim in this process to read the vertex state each vertex
# is lit under (ffshim::observe_draws) and traces the terms with the shim's own light code.
target_sources(ffconform_evaluate PRIVATE src/explain.cpp)
target_link_libraries(ffconform_evaluate PUBLIC ffshim_api)

# Worker processes, both sides of the pipe: the backends and the protocol, nothing of compare/ (OpenImageIO).
add_library(ffconform_worker STATIC src/worker.cpp)
target_include_directories(ffconform_worker PUBLIC include)
target_link_libraries(ffconform_worker PUBLIC ffconform_core ffconform_reference Threads::Threads)

# The worker program the CLI starts (worker_main.cpp says why it is apart); it sits in the private folder
# (lib/ffconform, next to the shim), installed and in the build tree alike (ffconform/install_layout.h).
add_executable(ffconform-worker src/worker_main.cpp)
target_link_libraries(ffconform-worker PRIVATE ffconform_worker)
set_target_properties(ffconform-worker PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}")

# Reduce (ffconform/reduce.h): delta debugging over the typed scene.
target_sources(ffconform_evaluate PRIVATE src/reduce.cpp src/reduce_case.cpp)
