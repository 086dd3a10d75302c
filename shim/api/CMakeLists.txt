# The GL/OSMesa API: the context object and every entry point. Built twice over the same objects:
# ffshim_api (static, in-process; no global gl*/OSMesa* symbols) and ffshim_osmesa, the drop-in
# libOSMesa.so.8 exporting only the GL and OSMesa names.
add_library(ffshim_api STATIC
  src/gl_matrix.cpp
  src/gl_light.cpp
  src/gl_state.cpp
  src/gl_draw.cpp
  src/gl_fragops.cpp
  src/gl_polygon.cpp
  src/gl_lists.cpp
  src/gl_feedback.cpp
  src/gl_eval.cpp
  src/osmesa.cpp
  src/gl_variants.cpp # i17-exports
  src/gl_raster_pos.cpp # Issue 17: raster position, bitmaps, pixel rectangles
  src/gl_fog.cpp # issue 17: fog
  src/gl_fragtests.cpp # issue 17: alpha test and polygon stipple
  src/gl_blend.cpp # issue 17: blending
  src/gl_texture.cpp) # issue 19: texturing
target_include_directories(ffshim_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffshim_api PUBLIC ffshim_state ffshim_light ffshim_raster)
target_compile_features(ffshim_api PUBLIC cxx_std_20)
target_compile_options(ffshim_api PRIVATE -ffp-contract=off)
set_target_properties(ffshim_api PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# Every other gl* name Mesa's libOSMesa.so.8 exports (mesa_exports.txt, written by scripts/mesa-exports) as an
# exported weak stub (src/stubs.h), generated at build time; the strong exports of exports.cpp override the stubs of
# the names the shim implements.
set(FFSHIM_MESA_EXPORTS ${CMAKE_CURRENT_SOURCE_DIR}/mesa_exports.txt)
set(FFSHIM_STUBS_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/stubs.cpp)
add_custom_command(OUTPUT ${FFSHIM_STUBS_CPP}
  COMMAND ${CMAKE_COMMAND} -DLIST=${FFSHIM_MESA_EXPORTS} -DOUT=${FFSHIM_STUBS_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/make_stubs.cmake
  DEPENDS ${FFSHIM_MESA_EXPORTS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/make_stubs.cmake
  COMMENT "Generating the drop-in's stubs of Mesa's exports" VERBATIM)

add_library(ffshim_osmesa SHARED src/exports.cpp src/stubs.cpp ${FFSHIM_STUBS_CPP})
target_include_directories(ffshim_osmesa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ffshim_osmesa PRIVATE ffshim_api)
target_compile_options(ffshim_osmesa PRIVATE -ffp-contract=off)
set_target_properties(ffshim_osmesa PROPERTIES
  OUTPUT_NAME OSMesa VERSION 8.0.0 SOVERSION 8
  # The private folder, as installed (lib/ffconform), where the shim backends look for it.
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Only the GL/OSMesa names (and ffshim_select_profile) are exported; everything else is local.
target_link_options(ffshim_osmesa PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/libOSMesa.map -Wl,--no-undefined)
set_property(TARGET ffshim_osmesa APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/libOSMesa.map)
