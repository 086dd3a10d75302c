# ffconform_add_suite(NAME <suite> SCENES <file-or-folder>... [ARGS <run flags>...] [LABELS <label>...])
#
# Registers every scene file of a suite as a CTest test of its own, named "<suite>/<file stem>", that runs
# `ffconform run <file> --out <build>/reports/<suite>/<stem> ARGS...`; so `ctest -j` spreads a suite over
# cores, `ctest -L <suite>` selects it, and CDash/JUnit consumers see one test per scene file.
# Folders are searched for *.json (recursively) when CMake configures.
function(ffconform_add_suite)
  cmake_parse_arguments(ARG "" "NAME" "SCENES;ARGS;LABELS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SCENES)
    message(FATAL_ERROR "ffconform_add_suite: NAME and SCENES are required")
  endif()
  set(files "")
  foreach(input IN LISTS ARG_SCENES)
    if(IS_DIRECTORY "${input}")
      file(GLOB_RECURSE found CONFIGURE_DEPENDS "${input}/*.json")
      list(SORT found)
      list(APPEND files ${found})
    elseif(EXISTS "${input}")
      list(APPEND files "${input}")
    else()
      message(FATAL_ERROR "ffconform_add_suite(${ARG_NAME}): no scene file or folder \"${input}\"")
    endif()
  endforeach()
  if(NOT files)
    message(FATAL_ERROR "ffconform_add_suite(${ARG_NAME}): the scenes hold no *.json file")
  endif()
  foreach(file IN LISTS files)
    get_filename_component(stem "${file}" NAME_WE)
    set(test_name "${ARG_NAME}/${stem}")
    add_test(NAME "${test_name}"
      COMMAND ffconform run "${file}" --out "${CMAKE_BINARY_DIR}/reports/${ARG_NAME}/${stem}" --quiet ${ARG_ARGS})
    set_tests_properties("${test_name}" PROPERTIES LABELS "suite;${ARG_NAME};${ARG_LABELS}")
  endforeach()
endfunction()
