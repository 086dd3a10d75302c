# Evaluation: between the backends and the reports. Worker processes (a crash or hang becomes a result),
# the reference cache, rendering a case on a side, knife edges, tolerances, expectations, the verdict.
add_library(ffconform_evaluate STATIC
  src/evaluate.cpp
  src/curves.cpp
  src/worker.cpp
  src/cache.cpp
  src/baseline.cpp
  src/mesa_version.cpp
)
target_include_directories(ffconform_evaluate PUBLIC include)
target_link_libraries(ffconform_evaluate PUBLIC ffconform_core ffconform_scenes ffconform_compare ffconform_reference
  Threads::Threads)
