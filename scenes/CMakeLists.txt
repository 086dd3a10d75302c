# Scene format, parser, sweep expansion, geometry generators, replay over the GL table.
add_library(ffconform_scenes
  src/sweep.cpp
  src/geometry.cpp
  src/replay.cpp
  src/coverage.cpp
  src/knife_edge.cpp
  src/fuzz.cpp
  src/as_triangles.cpp
  src/calls.cpp
  src/call_recorder.cpp
  src/call_executor.cpp
  src/calls_c.cpp
  src/trace_case.cpp
  src/texture_image.cpp # issue 19: the images of a scene's texture
)
target_include_directories(ffconform_scenes PUBLIC include PRIVATE src)
target_link_libraries(ffconform_scenes PUBLIC ffconform_core PRIVATE glm::glm)
# Issue 19: a scene's texture from an image file (read through the lazily loaded image codec).
target_link_libraries(ffconform_scenes PRIVATE ffconform_image_files)
# `ffconform fuzz --illegal` (issue 15, item 5): illegal calls mixed into a case's call stream.
target_sources(ffconform_scenes PRIVATE src/illegal_calls.cpp)
# call-order probes (issue 17): a scene's stated calls (scene key "calls").
target_sources(ffconform_scenes PRIVATE src/scene_calls.cpp)
