# The raster stage: clipping, viewport, triangle setup, rasterization, fragment operations.
add_library(ffshim_raster STATIC
  src/rs_pipeline.cpp
  src/rs_llvmpipe.cpp
  src/rs_fast.cpp
  src/rs_fast_avx2.cpp
  src/rs_fast_avx512.cpp
  src/rs_softpipe.cpp
  src/rs_lines.cpp
  src/rs_fragment.cpp
  src/rs_pixels.cpp # Issue 17: glBitmap and glDrawPixels
  src/rs_fog.cpp # Issue 17: fog
  # Issue 17: alpha test and polygon stipple.
  src/rs_fragtests.cpp
  # Issue 17: blending.
  src/rs_blend.cpp
  # Issue 19: texturing, each profile's sampler and texture environment.
  src/rs_texture_llvmpipe.cpp
  src/rs_texture_softpipe.cpp
  src/rs_texture_spec.cpp)
target_include_directories(ffshim_raster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffshim_raster PUBLIC ffshim_state)
# Issue 17, fog: gallivm's exp2 (light_math).
target_link_libraries(ffshim_raster PRIVATE ffshim_light)
target_compile_features(ffshim_raster PUBLIC cxx_std_20)
# Mesa's float operation order is reproduced literally: no contraction, FMA only via std::fma.
target_compile_options(ffshim_raster PRIVATE -ffp-contract=off)
set_target_properties(ffshim_raster PROPERTIES POSITION_INDEPENDENT_CODE ON)
# shim:fast's loops, each file compiled for its own instruction set (and run only where Arithmetic::cpu has it).
# Always at -O2, in Debug too: unoptimised, such a file emits weak out-of-line copies of the inline functions
# it calls (is_front, std::swap, glm's operator[]), compiled for its instruction set, and the linker may pick
# them for the baseline code, which would then fault on a CPU without AVX2. Optimised, every such call is
# inlined; the test "shim:fast's instruction-set files export no shared inline code" (tests/) checks it.
set_source_files_properties(src/rs_fast_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-O2")
set_source_files_properties(src/rs_fast_avx512.cpp PROPERTIES
  COMPILE_OPTIONS "-mavx2;-mfma;-mbmi2;-mavx512f;-mavx512vl;-mavx512bw;-mavx512dq;-O2")
