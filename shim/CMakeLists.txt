# The shim: our own GL 1.x fixed-function engine. One folder per pipeline stage.
add_library(ffshim_state INTERFACE)
target_include_directories(ffshim_state INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/state/include)
target_link_libraries(ffshim_state INTERFACE glm::glm)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/light/CMakeLists.txt)
  add_subdirectory(light)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raster/CMakeLists.txt)
  add_subdirectory(raster)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/api/CMakeLists.txt)
  add_subdirectory(api)
endif()
