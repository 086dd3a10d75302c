# Mesa through OSMesa: library loading (system Mesa or any OSMesa-ABI library), driver choice,
# rendering a case through the GL table (gl_resolve.h fills it; glsl_lighting.h runs the phong programs),
# RGBA8/float/coverage readback, backend identity.
add_library(ffconform_reference
  src/backend_name.cpp
  src/osmesa_backend.cpp
  src/cpu_caps.cpp
  src/gl_resolve.cpp
  src/glsl_lighting.cpp
  src/phong_program.cpp
  src/case_stream.cpp
)
target_include_directories(ffconform_reference PUBLIC include PRIVATE src)
target_link_libraries(ffconform_reference PUBLIC ffconform_core ffconform_scenes PRIVATE ffshim_state ${CMAKE_DL_LIBS})
# The shim backends load the shim's drop-in library from the private folder (shim_library_path(),
# ffconform/install_layout.h); shim/api/CMakeLists.txt builds it there.
