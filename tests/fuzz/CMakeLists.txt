# Fuzz targets (docs/fuzzing.md): the scene parser, the image readers behind `diff`, GL call sequences on
# the shim's API. Each target's entry point (fuzz_<target>.cpp, LLVMFuzzerTestOneInput) is built
# - with FFCONFORM_FUZZ=ON (the fuzz preset, clang): as a libFuzzer program, fuzz_<target>;
# - in the other builds: as a plain program, fuzz_<target>_replay (replay_main.cpp), which the CTest tests
#   fuzz/<target>/corpus and fuzz/<target>/regressions/<file> run over the seed corpus
#   (corpus/<target>/) and every saved finding (regressions/<target>/), under the sanitizers in the debug preset.
set(ffconform_fuzz_targets scene image gl)
set(ffconform_fuzz_libs_scene ffconform_scenes)
# fuzz_image takes the image codec in process (OpenImageIO linked, our code around it instrumented).
set(ffconform_fuzz_libs_image ffconform_image_files ffconform_images_builtin)
set(ffconform_fuzz_libs_gl ffshim_api)

foreach(target IN LISTS ffconform_fuzz_targets)
  if(FFCONFORM_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${ffconform_fuzz_libs_${target}})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_${target}_replay)
    add_executable(${exe} fuzz_${target}.cpp replay_main.cpp)
    target_link_libraries(${exe} PRIVATE ${ffconform_fuzz_libs_${target}})
    add_test(NAME fuzz/${target}/corpus COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    # A hang is a finding too: far above the seconds a replay takes.
    set_tests_properties(fuzz/${target}/corpus PROPERTIES LABELS "fuzz" TIMEOUT 120)
    file(GLOB findings CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}/*)
    foreach(finding IN LISTS findings)
      get_filename_component(name ${finding} NAME)
      add_test(NAME fuzz/${target}/regressions/${name} COMMAND ${exe} ${finding})
      set_tests_properties(fuzz/${target}/regressions/${name} PROPERTIES LABELS "fuzz" TIMEOUT 120)
    endforeach()
  endif()
endforeach()
