# The core: error/result values, images, the JSON reader with locations, the typed Scene (parser,
# canonical text, edits) and Case. Every other ffconform library depends on it; it depends on the GL
# headers (GLenum values in the scene model) and the shim's state library (the one light classification, ffshim/light_class.h).
add_library(ffconform_core STATIC
  src/json.cpp
  src/scene.cpp
  src/scene_text.cpp
  src/case.cpp
)
target_include_directories(ffconform_core PUBLIC include)
# ffshim/light_class.h: the one classification of a light, shared with the engine.
target_link_libraries(ffconform_core PUBLIC ffshim_state)
