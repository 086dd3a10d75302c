# The capture layer (docs/capture.md): libffconform_capture.so, preloaded ahead of an OSMesa-ABI library, forwards
# every OSMesa* and gl* name of Mesa's exports and saves the program's frames. Beside the drop-in, as installed.
enable_language(ASM)

# The names the layer wraps in C++ (src/capture.cpp, and the recorded calls of src/traced_calls.h); every other name
# of the list is a generated trampoline.
set(FFCAP_WRAPPED OSMesaCreateContext OSMesaCreateContextExt OSMesaCreateContextAttribs OSMesaMakeCurrent
  OSMesaDestroyContext OSMesaPixelStore OSMesaGetProcAddress glFinish glFlush glGenTextures)
set(FFCAP_EXPORTS ${PROJECT_SOURCE_DIR}/shim/api/mesa_exports.txt)
set(FFCAP_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${FFCAP_GENERATED}/trampolines.S ${FFCAP_GENERATED}/capture_names.h
  COMMAND ${CMAKE_COMMAND} -DLIST=${FFCAP_EXPORTS} "-DWRAPPED=${FFCAP_WRAPPED}"
          -DTRACED=${CMAKE_CURRENT_SOURCE_DIR}/src/traced_calls.h
          -DOUT_ASM=${FFCAP_GENERATED}/trampolines.S -DOUT_H=${FFCAP_GENERATED}/capture_names.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/make_trampolines.cmake
  DEPENDS ${FFCAP_EXPORTS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/make_trampolines.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/src/traced_calls.h
  COMMENT "Generating the capture layer's trampolines of Mesa's exports" VERBATIM)

add_library(ffconform_capture SHARED src/capture.cpp src/pixels.cpp ${FFCAP_GENERATED}/trampolines.S
  ${FFCAP_GENERATED}/capture_names.h)
target_include_directories(ffconform_capture PRIVATE src ${FFCAP_GENERATED})
# find_call (the one list of what the call-stream format holds) comes from the scenes library, linked in statically.
target_link_libraries(ffconform_capture PRIVATE ffconform_scenes nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
  Threads::Threads)
set_target_properties(ffconform_capture PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${FFCONFORM_INSTALL_PRIVATE_LIBDIR}"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Only the GL and OSMesa names are exported: nothing of ours may interpose on the program's own symbols.
target_link_options(ffconform_capture PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/libffconform_capture.map -Wl,--no-undefined)
set_property(TARGET ffconform_capture APPEND PROPERTY LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/libffconform_capture.map)
