# ffconform_add_suite(NAME <name> SCENES <file-or-dir>... [ARGS <extra run flags>...])
#
# Registers a suite as one CTest test that runs `ffconform run` on it, so `ctest -j` spreads suites,
# and CDash/JUnit consumers see each one. The report lands in <build>/reports/<name>/.
function(ffconform_add_suite)
  cmake_parse_arguments(ARG "" "NAME" "SCENES;ARGS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SCENES)
    message(FATAL_ERROR "ffconform_add_suite: NAME and SCENES are required")
  endif()
  add_test(NAME "suite:${ARG_NAME}"
    COMMAND ffconform run ${ARG_SCENES} --out "${CMAKE_BINARY_DIR}/reports/${ARG_NAME}" ${ARG_ARGS})
  set_tests_properties("suite:${ARG_NAME}" PROPERTIES LABELS "suite")
endfunction()
