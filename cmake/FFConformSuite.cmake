# ffconform_add_suite(NAME <suite> SCENES <file-or-folder>...
#                     [EXECUTABLE <target-or-path>] [ARGS <run flags>...] [LABELS <label>...]
#                     [PROPERTIES <test property> <value>...])
#
# Registers every scene file of a suite as a CTest test of its own that runs
#   <ffconform> run <file> --out <reports>/<suite>/<name> --quiet ARGS...
# so `ctest -j` spreads a suite over cores, `ctest -L <suite>` selects it and CDash/JUnit consumers
# (`ctest --output-junit`) see one test per scene file.
#
# - Test names are "<suite>/<name>": for a folder, each *.json below it (searched recursively when CMake
#   configures) named by its path relative to that folder without ".json" (a/x.json and b/x.json give
#   <suite>/a/x and <suite>/b/x); for a file, its name without ".json". Two scenes of one suite with the same
#   name are an error.
# - Reports (report.json, junit.xml, images) go to ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/<suite>/<name>.
# - The command is EXECUTABLE (a target or an existing file), else the imported target ffconform::ffconform
#   (find_package(ffconform CONFIG)), else the target ffconform of the project that builds it.
# - LABELS are added to "suite;<suite>"; PROPERTIES go to set_tests_properties as they are (WILL_FAIL TRUE,
#   TIMEOUT 60, ENVIRONMENT ...). WILL_FAIL passes on any nonzero exit: out of tolerance (1), bad input (2)
#   and a backend that could not run (3) alike.
# - Relative SCENES and EXECUTABLE paths are taken from ${CMAKE_CURRENT_SOURCE_DIR}.
function(ffconform_add_suite)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME;EXECUTABLE" "SCENES;ARGS;LABELS;PROPERTIES")
  set(where "ffconform_add_suite(${ARG_NAME})")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "${where}: unknown argument(s) \"${ARG_UNPARSED_ARGUMENTS}\"; expected NAME, SCENES, "
      "EXECUTABLE, ARGS, LABELS or PROPERTIES")
  endif()
  if("EXECUTABLE" IN_LIST ARG_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "${where}: EXECUTABLE has no value; expected a target name or the path of ffconform")
  endif()
  if(NOT ARG_NAME OR ARG_NAME MATCHES "[/ \t\n]")
    message(FATAL_ERROR "ffconform_add_suite: NAME \"${ARG_NAME}\" is empty or holds '/' or a space; expected a "
      "suite name such as my-renderer (it starts every test name and the reports' folder)")
  endif()
  if(NOT ARG_SCENES)
    message(FATAL_ERROR "${where}: no SCENES; expected scene files (*.json) or folders of them")
  endif()
  list(LENGTH ARG_PROPERTIES property_count)
  math(EXPR odd "${property_count} % 2")
  if(odd)
    message(FATAL_ERROR "${where}: PROPERTIES \"${ARG_PROPERTIES}\" is not a list of property/value pairs")
  endif()
  list(FIND ARG_PROPERTIES LABELS labels_at)
  if(NOT labels_at EQUAL -1)
    message(FATAL_ERROR "${where}: LABELS in PROPERTIES would drop the \"suite;${ARG_NAME}\" labels; "
      "pass them as LABELS ...")
  endif()

  if(DEFINED ARG_EXECUTABLE)
    if(TARGET "${ARG_EXECUTABLE}")
      set(command "$<TARGET_FILE:${ARG_EXECUTABLE}>")
    else()
      get_filename_component(command "${ARG_EXECUTABLE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
      if(NOT EXISTS "${command}" OR IS_DIRECTORY "${command}")
        message(FATAL_ERROR "${where}: EXECUTABLE \"${ARG_EXECUTABLE}\" is neither a target nor an existing "
          "file; expected a target name or the path of the ffconform executable")
      endif()
    endif()
  elseif(TARGET ffconform::ffconform)
    set(command "$<TARGET_FILE:ffconform::ffconform>")
  elseif(TARGET ffconform)
    set(command "$<TARGET_FILE:ffconform>")
  else()
    message(FATAL_ERROR "${where}: no ffconform to run: call find_package(ffconform CONFIG REQUIRED) first, or "
      "pass EXECUTABLE <target-or-path>")
  endif()

  # name -> file, in the order given; folders sorted so the test order does not depend on the file system.
  set(names "")
  set(files "")
  foreach(input IN LISTS ARG_SCENES)
    get_filename_component(path "${input}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    set(found "")
    set(found_names "")
    if(IS_DIRECTORY "${path}")
      file(GLOB_RECURSE found CONFIGURE_DEPENDS "${path}/*.json")
      list(SORT found)
      if(NOT found)
        message(FATAL_ERROR "${where}: the folder \"${input}\" holds no *.json scene file")
      endif()
      foreach(file IN LISTS found)
        file(RELATIVE_PATH relative "${path}" "${file}")
        string(REGEX REPLACE "\\.json$" "" relative "${relative}")
        list(APPEND found_names "${relative}")
      endforeach()
    elseif(EXISTS "${path}")
      if(NOT path MATCHES "\\.json$")
        message(FATAL_ERROR "${where}: the scene file \"${input}\" does not end in .json; expected a scene file "
          "(scenes/README.md) or a folder of them")
      endif()
      get_filename_component(stem "${path}" NAME)
      string(REGEX REPLACE "\\.json$" "" stem "${stem}")
      set(found "${path}")
      set(found_names "${stem}")
    else()
      message(FATAL_ERROR "${where}: no scene file or folder \"${input}\" (looked at \"${path}\")")
    endif()
    foreach(file name IN ZIP_LISTS found found_names)
      list(FIND names "${name}" taken)
      if(NOT taken EQUAL -1)
        list(GET files ${taken} other)
        message(FATAL_ERROR "${where}: \"${file}\" and \"${other}\" would both be test \"${ARG_NAME}/${name}\"; "
          "register them as separate suites, or their folder so they are named by their relative path")
      endif()
      list(APPEND names "${name}")
      list(APPEND files "${file}")
    endforeach()
  endforeach()

  set(labels suite "${ARG_NAME}" ${ARG_LABELS})
  foreach(file name IN ZIP_LISTS files names)
    set(test_name "${ARG_NAME}/${name}")
    add_test(NAME "${test_name}"
      COMMAND "${command}" run "${file}" --out "${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/${ARG_NAME}/${name}"
        --quiet ${ARG_ARGS})
    set_tests_properties("${test_name}" PROPERTIES LABELS "${labels}" ${ARG_PROPERTIES})
  endforeach()
endfunction()
