# The raster stage: clipping, viewport, triangle setup, rasterization, fragment operations.
add_library(ffshim_raster STATIC
  src/rs_pipeline.cpp
  src/rs_llvmpipe.cpp
  src/rs_softpipe.cpp
  src/rs_fragment.cpp)
target_include_directories(ffshim_raster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffshim_raster PUBLIC ffshim_state)
target_compile_features(ffshim_raster PUBLIC cxx_std_20)
# Mesa's float operation order is reproduced literally: no contraction, FMA only via std::fma.
target_compile_options(ffshim_raster PRIVATE -ffp-contract=off)
set_target_properties(ffshim_raster PROPERTIES POSITION_INDEPENDENT_CODE ON)
