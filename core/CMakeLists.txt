# The core: error/result values, images, the JSON reader with locations, the typed Scene (parser,
# canonical text, edits) and Case, and where the installed (or built) files are (install_layout.h). Every other ffconform library depends on it; it depends on the GL
# headers (GLenum values in the scene model) and the shim's state library (the one light classification, ffshim/light_class.h).
add_library(ffconform_core STATIC
  src/json.cpp
  src/scene.cpp
  src/scene_text.cpp
  src/case.cpp
  src/install_layout.cpp
)
# ffconform/version.h is generated into the build tree (cmake/version.h.in).
target_include_directories(ffconform_core PUBLIC include ${PROJECT_BINARY_DIR}/generated)
# The install layout, relative to the prefix, and the way from bin/ up to it (the top CMakeLists.txt derives them).
set_property(SOURCE src/install_layout.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  FFCONFORM_BINDIR_TO_PREFIX="${FFCONFORM_BINDIR_TO_PREFIX}"
  FFCONFORM_PRIVATE_LIBDIR="${FFCONFORM_INSTALL_PRIVATE_LIBDIR}" FFCONFORM_SUITESDIR="${FFCONFORM_INSTALL_SUITESDIR}")
# ffshim/light_class.h: the one classification of a light, shared with the engine.
target_link_libraries(ffconform_core PUBLIC ffshim_state)
