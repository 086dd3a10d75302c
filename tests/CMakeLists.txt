find_package(Catch2 REQUIRED)
include(Catch)

# The test programs are optimised at -O1 in a release build: the code they check is in the libraries, built at
# -O3 as users get it, while optimising the tests' own expanded CHECK macros at -O3 took half of the release
# build's compile time (tests/test_scene_parse.cpp: 17.3 s of CPU at -O3, 8.6 s at -O1, g++ 12). No float result
# changes: neither level contracts to FMA on the baseline x86-64 target, and no fast-math is used.
string(REPLACE "-O3" "-O1" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")

add_library(ffconform_catch_main OBJECT catch_main.cpp)
target_link_libraries(ffconform_catch_main PUBLIC Catch2::Catch2)
# Catch2's own runner (nothing of ours) unoptimised, without debug information or sanitizers: it is the
# costliest file of either build to compile (measured with g++ 12: 49 s of CPU with -O0 -g and the sanitizers,
# 33 s at -O2, 18 s like this), and the tests run no slower for it.
set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS "-O0;-g0;-fno-sanitize=all")

# Catch2's header (and nlohmann/json's), precompiled once per build: parsing it costs each test file about 2 s of CPU (g++ 12,
# -O2), some 80 s of a build's CPU over the test programs. Every program with ffconform_catch_main reuses it.
add_library(ffconform_catch_pch OBJECT catch_pch.cpp)
target_link_libraries(ffconform_catch_pch PUBLIC Catch2::Catch2 nlohmann_json::nlohmann_json)
# nlohmann/json too: a dozen test files read reports and scenes with it (3 s of CPU each to parse).
target_precompile_headers(ffconform_catch_pch PRIVATE <catch2/catch.hpp> <nlohmann/json.hpp>)
# Compiled as the programs' own files are (-fPIE, not a library's -fPIC), or g++ refuses the header for them.
set_target_properties(ffconform_catch_pch PROPERTIES POSITION_INDEPENDENT_CODE OFF)
target_compile_options(ffconform_catch_pch PRIVATE -fPIE)
function(ffconform_use_catch_pch name)
  target_precompile_headers(${name} REUSE_FROM ffconform_catch_pch)
endfunction()

# One test program per component; every TEST_CASE is registered with CTest on its own.
# COST: seconds its longest test takes, for CTest's order (below, "The longest tests start first").
function(ffconform_add_test_program name)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS" ${ARGN})
  set(cost)
  if(ARG_COST)
    set(cost COST ${ARG_COST})
  endif()
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:ffconform_catch_main>)
  ffconform_use_catch_pch(${name})
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    FFCONFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FFCONFORM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FFCONFORM_EXECUTABLE="$<TARGET_FILE:ffconform>")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES ENVIRONMENT "NO_COLOR=1" ${cost})
endfunction()

ffconform_add_test_program(test_scenes SOURCES test_json.cpp test_scene_parse.cpp test_sweep.cpp
  test_geometry.cpp test_replay.cpp test_coverage.cpp LIBS ffconform_scenes glm::glm)
if(FFCONFORM_SANITIZE)
  target_compile_definitions(test_scenes PRIVATE FFCONFORM_SANITIZED) # the knife-edge masks compared two ways: release only
endif()
ffconform_add_test_program(test_compare SOURCES test_compare.cpp test_image_io.cpp test_idiff.cpp test_report.cpp
  test_report_html.cpp
  LIBS ffconform_compare OpenImageIO::OpenImageIO)
# bench's figure and page (ffconform/bench_report.h).
target_sources(test_compare PRIVATE test_bench_report.cpp)

# Stand-in OSMesa libraries: one that behaves (renders black), one that aborts, one that hangs and one that
# writes NaN and Inf into its float buffer on a chosen case, and a library without the OSMesa ABI.
foreach(flavour IN ITEMS none abort hang nan)
  set(lib fake_osmesa_${flavour})
  if(flavour STREQUAL "none")
    set(lib fake_osmesa)
  endif()
  string(TOUPPER ${flavour} mode)
  add_library(${lib} SHARED fixtures/fake_osmesa.c)
  target_compile_definitions(${lib} PRIVATE FAKE_MODE=FAKE_MODE_${mode})
  target_compile_options(${lib} PRIVATE -fvisibility=hidden -Wno-unused-parameter)
  # Loaded into worker processes that may not carry the sanitizer runtime first.
  target_compile_options(${lib} PRIVATE -fno-sanitize=all)
  target_link_options(${lib} PRIVATE -fno-sanitize=all)
  set_target_properties(${lib} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
add_library(not_osmesa SHARED fixtures/not_osmesa.c)
target_compile_options(not_osmesa PRIVATE -fvisibility=hidden -fno-sanitize=all)
target_link_options(not_osmesa PRIVATE -fno-sanitize=all)
set_target_properties(not_osmesa PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Baselines (known-failures files), the Mesa version check's parsing and the determinism check's comparison.
ffconform_add_test_program(test_run_checks SOURCES test_baseline.cpp test_determinism.cpp LIBS ffconform_evaluate)

ffconform_add_test_program(test_cli SOURCES test_cli.cpp test_cli_images.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli ffconform fake_osmesa fake_osmesa_abort fake_osmesa_hang fake_osmesa_nan not_osmesa)

# A scene's "expect" (known deviations, finite output): parsing and validation, backend patterns, judging.
# Its backend names include shim ones, which the parser accepts only where the shim library exists.
ffconform_add_test_program(test_expect SOURCES test_expect.cpp LIBS ffconform_app)
add_dependencies(test_expect ffshim_osmesa)

# `ffconform curves` (the SGI-style curve checks on scenes/suites/curves) end to end, and its model.
ffconform_add_test_program(test_curves SOURCES test_curves.cpp LIBS ffconform_app nlohmann_json::nlohmann_json)
add_dependencies(test_curves ffconform fake_osmesa)

# Suites labelled release-only run in the release workflow, not again under the sanitizers: they pair
# other backends (softpipe, shim:fast, shim:spec, Mesa against Mesa) through the same ffconform code that the
# sanitized default, extremes and mesa-deviations suites run; the shim's softpipe, fast and spec profiles are
# tested under the sanitizers by test_shim_raster, test_shim_raster_softpipe and test_shim_light.

# The default suite through CTest, one test per scene file: the shim against each Mesa driver, exactly
# (every pixel, every coverage bit; phong within 1 LSB as its scene tolerance says).
ffconform_add_suite(NAME default SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/default
  ARGS --ref mesa:llvmpipe --test shim:llvmpipe)
ffconform_add_suite(NAME default-softpipe SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/default
  ARGS --ref mesa:softpipe --test shim:softpipe LABELS release-only)
# shim:fast trades accuracy for speed: every pixel within 8 LSB of llvmpipe and none differing in coverage
# (measured: max 7 LSB, on two shininess-0 cases at n.L = 0; 95% of the suite's pixels exact).
ffconform_add_suite(NAME default-fast SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/default
  ARGS --ref mesa:llvmpipe --test shim:fast --max-lsb 8 LABELS release-only)
# Mesa's two drivers against each other: they differ measurably (softpipe's fill rule includes
# right/top edges; powf vs llvmpipe's exp2/log2 pow), so the bound is the one measured on the suite:
# at most 0.1% of a case's pixels more than 1 LSB off or differing in coverage.
ffconform_add_suite(NAME default-mesa-drivers SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/default
  ARGS --ref mesa:llvmpipe --test mesa:softpipe --max-lsb 1 --max-percent 0.1 LABELS release-only)
# Issue 19: the texture suites against shim:spec (GL 2.1's sampling in double): the cases where the drivers' sampling
# departs from the text are expect.differ, each with its figures (docs/mesa-facts.md, "Texturing: where the drivers
# depart from GL").
file(GLOB texture_suites ${PROJECT_SOURCE_DIR}/scenes/suites/default/texture-*.json)
ffconform_add_suite(NAME texture-spec SCENES ${texture_suites} ARGS --ref mesa:llvmpipe --test shim:spec LABELS release-only)
ffconform_add_suite(NAME texture-spec-softpipe SCENES ${texture_suites}
  ARGS --ref mesa:softpipe --test shim:spec LABELS release-only)

# Every row of the coverage table (every light parameter and value class, light model, materials, colour
# material, normal handling, shade model) is exercised by some case of the default suite or, for the
# settings where Mesa departs from the spec, of mesa-deviations.
add_test(NAME coverage/default COMMAND ffconform list --coverage default mesa-deviations call-order)

# Where Mesa 22.3 departs from the GL spec and the shim does not (yet) model it: the mismatch must still be
# there (exit 1, not a crash or an error), so a change on either side is noticed.
file(GLOB deviation_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/suites/mesa-deviations/*.json)
foreach(file IN LISTS deviation_scenes)
  get_filename_component(stem "${file}" NAME_WE)
  add_test(NAME mesa-deviations/${stem} COMMAND sh -c "\"$1\" run \"$2\" --out \"$3\" --quiet; test $? -eq 1" sh
    $<TARGET_FILE:ffconform> ${file} ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/mesa-deviations/${stem})
  set_tests_properties(mesa-deviations/${stem} PROPERTIES LABELS "suite;mesa-deviations")
endforeach()

# References that do not depend on order (docs/determinism.md): each suite with --check-determinism, every
# reference frame rendered again in fresh workers in reverse order. Passes when no case is unstable (isolated cases
# render alone on both passes); the default suite must pass as well, mesa-deviations must still mismatch (exit 1).
# Measured on the shared 2-core VM: default 17 s (149 cases; the shim's frames and the masks from the cache),
# mesa-deviations 42 s (five isolated cases: a worker start per side and pass each), so that one is release-only;
# so is default's under the sanitizers (109 s in a fresh-clone .ci/run: the sanitized shim renders the suite three
# times), where test_cli's determinism tests run the check's code.
foreach(entry IN ITEMS "default:0:release-only" "mesa-deviations:1:release-only")
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 suite)
  list(GET entry 1 expected_exit)
  list(LENGTH entry fields)
  set(labels suite determinism)
  if(fields GREATER 2)
    list(GET entry 2 extra_label)
    list(APPEND labels ${extra_label})
  endif()
  # One worker per pass (--jobs 1) and a cache of the test's own: the two histories are then exactly the input order
  # and its reverse, the same in every run. With two workers which case follows which depended on the machine's load
  # (two cold CTest runs on a loaded machine each found one case unstable, a different one each time, that no run
  # of the suite alone reproduced), and frames other tests stored in the shared cache came from other histories.
  add_test(NAME determinism/${suite} COMMAND sh -c
    "rm -rf \"$5\"; out=$(XDG_CACHE_HOME=\"$5\" \"$1\" run \"$2\" --check-determinism --jobs 1 --quiet --out \"$3\"); rc=$?; printf '%s\\n' \"$out\"; test $rc -eq $4 && printf '%s' \"$out\" | grep -q ' 0 unstable,'"
    sh $<TARGET_FILE:ffconform> ${suite} ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/determinism/${suite} ${expected_exit}
    ${CMAKE_CURRENT_BINARY_DIR}/determinism-cache/${suite})
  set_tests_properties(determinism/${suite} PROPERTIES LABELS "${labels}")
endforeach()

# Links ffconform_app for select_cases: the test takes the default suite as `ffconform run` selects it.
ffconform_add_test_program(test_reference SOURCES test_reference.cpp LIBS ffconform_app)

# ffconform_add_suite on its own (a fake ffconform; no rendering): names, commands, labels, properties, errors.
add_test(NAME cmake/ffconform_add_suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite_function_test.sh ${PROJECT_SOURCE_DIR})

# `ffconform --help` names every environment variable that app/, core/, evaluate/ and reference/ read.
add_test(NAME cli/help-names-environment
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/help_env_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:ffconform>)

# Installing: `cmake --install` to a prefix that is then moved; no source or build path in the installed
# binary or shim; a project outside this tree (tests/external_project, copied away) finds the package with
# CMAKE_PREFIX_PATH alone and runs its suites through ctest -L and --output-junit. No rebuild of ffconform:
# it installs what the build made. Release only: the sanitizer build is not what users install.
add_test(NAME install/relocated-external-project
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(install/relocated-external-project PROPERTIES LABELS "install;release-only" TIMEOUT 300)
# The .deb: what cpack -G DEB packs (the install layout under /usr, the version, the dependencies).
add_test(NAME install/deb-package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(install/deb-package PROPERTIES LABELS "install;release-only" TIMEOUT 300)

# The README's two commands: the first run as written on this tree's release build (RUN_SERIAL: it
# configures and builds that tree, which no other test may be reading meanwhile); the second must be what
# .ci/run runs. Excluded from the sanitizer workflow (it builds and runs the release preset).
add_test(NAME readme_quickstart COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_quickstart.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(readme_quickstart PROPERTIES LABELS "quickstart" TIMEOUT 900 RUN_SERIAL TRUE)

# The extremes suite, exact (the default tolerance): each scene's "expect" states the outcome. The shim
# reproduces each Mesa driver exactly, NaN/Inf resolution included (no known deviation between them);
# every shim backend's float buffer holds no NaN or Inf (expect.finite); where Mesa's drivers differ from
# each other or from the spec, expect.differ names the cases and why, and they must still differ: a case
# that differs where no deviation is known, or agrees where one is, fails the test.
ffconform_add_suite(NAME extremes SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/extremes
  ARGS --ref mesa:llvmpipe --test shim:llvmpipe)
ffconform_add_suite(NAME extremes-softpipe SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/extremes
  ARGS --ref mesa:softpipe --test shim:softpipe LABELS release-only)
ffconform_add_suite(NAME extremes-mesa-drivers SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/extremes
  ARGS --ref mesa:llvmpipe --test mesa:softpipe LABELS release-only)
ffconform_add_suite(NAME extremes-spec SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/extremes
  ARGS --ref mesa:llvmpipe --test shim:spec LABELS release-only)
ffconform_add_suite(NAME extremes-spec-softpipe SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/extremes
  ARGS --ref mesa:softpipe --test shim:spec LABELS release-only)
# shim:fast against the spec at the extremes: within 2 LSB (its table pow and estimates), finite, and where it
# resolves an overflow as Mesa does, a known deviation.
ffconform_add_suite(NAME extremes-fast SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/extremes
  ARGS --ref shim:spec --test shim:fast --max-lsb 2 LABELS release-only)

# The shim against Mesa in the same process: each Mesa driver is fixed per process, so softpipe has a
# test program of its own.
foreach(t IN ITEMS test_shim_raster test_shim_raster_softpipe test_shim_api)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
  target_compile_definitions(${t} PRIVATE FFSHIM_OSMESA_DIR="$<TARGET_FILE_DIR:ffshim_osmesa>")
  add_dependencies(${t} ffshim_osmesa)
endforeach()
if(FFCONFORM_SANITIZE)
  # The longer randomized comparison on a quarter of its seeds (the same code on more triangles), on each driver
  # (softpipe's took 21 s of the sanitizer workflow with all 40).
  target_compile_definitions(test_shim_raster PRIVATE FFCONFORM_SANITIZED)
  target_compile_definitions(test_shim_raster_softpipe PRIVATE FFCONFORM_SANITIZED)
endif()
# shim:fast's eight-pixel (AVX2) loop on a CPU whose AVX-512 would take the sixteen-pixel one:
# GALLIUM_OVERRIDE_CPU_CAPS=avx turns AVX-512 off for the shim (Mesa reads the same variable; the tests compare
# against it under it).
set(avx2_test "test_shim_raster: shim:fast's raster under GALLIUM_OVERRIDE_CPU_CAPS=avx")
add_test(NAME ${avx2_test} COMMAND test_shim_raster "[fast]")
# The same code as the [fast] cases of test_shim_raster itself, on another loop width: not again under the
# sanitizers (14 s there).
set_tests_properties(${avx2_test} PROPERTIES ENVIRONMENT "NO_COLOR=1;GALLIUM_OVERRIDE_CPU_CAPS=avx"
  LABELS release-only)

# The shim's per-pixel lighting and specular model against Mesa, both through their backends (mesa:llvmpipe,
# shim:llvmpipe: the drop-in library), and the reference's per-vertex program on a Mesa context of its own.
# shim:fast's instruction-set files define only their own entry points: no weak copy of a shared inline
# function (is_front, std::swap, ...) compiled for AVX2 or AVX-512 that the linker could give the baseline code.
# nm -A prints "archive:member:address type symbol"; the templates instantiated on the files' own (anonymous)
# loop types are theirs alone.
set(isa_test "shim:fast's instruction-set files export no shared inline code")
add_test(NAME ${isa_test} COMMAND sh -c
  "nm -A -C --defined-only \"$1\" | grep -E 'rs_fast_avx(2|512)[.]cpp[.]o:[0-9a-f]+ [Ww] ' | grep -v 'anonymous namespace' && exit 1; exit 0"
  sh $<TARGET_FILE:ffshim_raster>)

ffconform_add_test_program(test_shim_phong SOURCES test_shim_phong.cpp LIBS ffshim_api ffconform_reference ffconform_scenes PkgConfig::OSMESA)
add_dependencies(test_shim_phong ffshim_osmesa)

ffconform_add_test_program(test_shim_light
  SOURCES test_shim_light.cpp test_shim_light_mesa.cpp test_shim_light_generic.cpp test_shim_fast.cpp
    shim_light/mesa_probe.cpp
  LIBS ffshim_light PkgConfig::OSMESA COST 58)
target_include_directories(test_shim_light PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(FFCONFORM_SANITIZE)
  target_compile_definitions(test_shim_light PRIVATE FFCONFORM_SANITIZED)
endif()

# Per-pixel lighting in AVX2 lanes against the scalar program, bit for bit (llvmpipe with and without FMA, softpipe).
ffconform_add_test_program(test_fragment_lanes SOURCES test_fragment_lanes.cpp LIBS ffshim_light)
target_include_directories(test_fragment_lanes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Float against double, term by term: the error budget of the llvmpipe profile's lighting arithmetic. A
# measurement of the release build's float error, so not built under the sanitizers (16 s of their tests), whose
# lighting code runs there in test_shim_light.
if(NOT FFCONFORM_SANITIZE)
  ffconform_add_test_program(test_error_budget SOURCES test_error_budget.cpp LIBS ffshim_light)
endif()

# The README's recipes, run as written (tests/readme_recipes.sh says how blocks are marked): each runnable block
# must exit as the README says and print the lines it quotes. The driver placeholder is the shim's drop-in library;
# BUILD_DIR makes the script install this build into its temporary folder once (FFCONFORM_PREFIX), for the
# recipes that install ffconform or use its CMake package.
# Release only: it runs Mesa's llvmpipe on the whole default suite through the user's reference cache, as the
# recipes do (measured on 2 shared cores: 12-17 s with the cache filled; about 100 s without, measured before
# the install, CTest and baseline recipes ran, which add 3 s).
add_test(NAME readme_recipes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_recipes.sh ${PROJECT_SOURCE_DIR}
  $<TARGET_FILE_DIR:ffconform> SHIM_LIBRARY=$<TARGET_FILE:ffshim_osmesa> BUILD_DIR=${PROJECT_BINARY_DIR})
set_tests_properties(readme_recipes PROPERTIES LABELS "release-only" TIMEOUT 300)

# Every report.json and junit.xml the suites write (every test labelled "suite" writes under
# build/tests/ffconform-reports, where ffconform_add_suite puts them) is valid against docs/report.schema.json and
# tests/junit.xsd: report_schema/start marks the time before them, report_schema/suites and suites-junit check
# after them the reports written since (at least one). Running any suite test brings them along (CTest fixtures).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME report_schema/start COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/.ctest-start)
add_test(NAME report_schema/suites COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/validate-report
  --require 1 --since ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/.ctest-start ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports)
set_tests_properties(report_schema/start PROPERTIES FIXTURES_SETUP ffconform_reports)
add_test(NAME report_schema/suites-junit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate_junit.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/junit.xsd ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports/.ctest-start
  ${CMAKE_CURRENT_BINARY_DIR}/ffconform-reports)
set_tests_properties(report_schema/suites report_schema/suites-junit PROPERTIES FIXTURES_CLEANUP ffconform_reports)
get_property(registered DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS registered)
  get_test_property(${t} LABELS labels)
  if("suite" IN_LIST labels)
    set_property(TEST ${t} APPEND PROPERTY FIXTURES_REQUIRED ffconform_reports)
  endif()
endforeach()

# The sanitizer workflow runs the unit and API tests in full and each suite on a fixed sample of its scene
# files: spotlights (cutoff and exponent), per-pixel lighting with several lights, every colour-material face and mode,
# eight lights at once, clipping at w = 0 and the degenerate normals; and every mesa-deviations scene. The
# other suite tests are labelled release-only: under the sanitizers they would run the same ffconform code
# (scene parsing, workers, the reference, the comparison, the reports) on other light and material values.
# The debug preset (CMakePresets.json) also leaves out, by name, the four test_idiff tests that hold ours to idiff
# (three run the real idiff beside it, one reads its recorded answers) and the test_cli test ("... diff answers as
# idiff does on those files") that runs it too: agreement with
# another program is established by the release run (and by diff/idiff_text); test_idiff's own tests of every option
# still run under the sanitizers.
set(sanitized_suite_sample default/spot default/phong-lights default/color-material-faces
  default/eight-lights extremes/clip-w extremes/normals)
get_property(registered_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS registered_tests)
  if(t MATCHES "^(default|extremes)/" AND NOT t IN_LIST sanitized_suite_sample)
    set_property(TEST ${t} APPEND PROPERTY LABELS release-only)
  endif()
endforeach()
foreach(t IN LISTS sanitized_suite_sample)
  if(NOT t IN_LIST registered_tests)
    message(FATAL_ERROR "tests/CMakeLists.txt: the sanitizer sample names ${t}, which is no suite test")
  endif()
endforeach()

# ffconform diff against OpenImageIO's idiff, word for word, on generated pairs (docs/diff.md): every eighth of the
# recorded checks through the CLI and the installed idiff (test_compare holds every check in process), and -o's
# images against the installed idiff's. Skipped, not passed, where idiff is not installed. About 45 tool runs (each
# OpenImageIO process spends about 0.4 s of CPU loading its libraries; running both tools on every check took 92 s in
# CI, the CLI on every check 56 s); release only (the diff code runs under the sanitizers in test_compare).
add_test(NAME diff/idiff_text COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/idiff/compare_text.sh
  $<TARGET_FILE:ffconform> ${CMAKE_CURRENT_BINARY_DIR}/idiff-text)
set_tests_properties(diff/idiff_text PROPERTIES SKIP_RETURN_CODE 77 LABELS "diff;release-only" TIMEOUT 900)
# EXR alpha: a PNG and an EXR of one frame with partial alpha compare equal (docs/diff.md, "Alpha").
add_test(NAME diff/alpha_png_exr COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/idiff/alpha_png_exr.sh
  $<TARGET_FILE:ffconform> ${CMAKE_CURRENT_SOURCE_DIR}/data/alpha-partial.json ${CMAKE_CURRENT_BINARY_DIR}/alpha-png-exr)
set_tests_properties(diff/alpha_png_exr PROPERTIES SKIP_RETURN_CODE 77 LABELS "diff" TIMEOUT 300)
# report.md (docs/report.md): its text from made-up runs (escaping, order, cap, baseline, verdict, appending), and
# end to end: real failing, blamed and passing runs, each report.md rendered by python3-markdown-it and its tables
# read back against report.json, GITHUB_STEP_SUMMARY appended to and unwritable. About 6 s; release only (the
# writer's code runs under the sanitizers in test_report_markdown).
ffconform_add_test_program(test_report_markdown SOURCES test_report_markdown.cpp LIBS ffconform_compare)
add_test(NAME report/markdown-renders-as-tables COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/report_markdown_test.py $<TARGET_FILE:ffconform> ${CMAKE_CURRENT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report-markdown)
set_tests_properties(report/markdown-renders-as-tables PROPERTIES LABELS "report;release-only" TIMEOUT 300)
# docs/scene.schema.json: the built-in scenes valid, typos and bad values rejected, its keys the parser's.
add_test(NAME schema/scenes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_scene_schema.py ${PROJECT_SOURCE_DIR}
  $<TARGET_FILE:ffconform> ${CMAKE_CURRENT_BINARY_DIR}/schema-scenes)
# Release only, as ci/examples: they check files against schemas; the parser's errors on bad scenes run under
# the sanitizers in test_scenes.
set_tests_properties(schema/scenes PROPERTIES SKIP_RETURN_CODE 77 LABELS "docs;release-only" TIMEOUT 300)
# docs/ci/*.yml: valid YAML, the documented jobs, matrix/parallel and artifacts, only flags the binary has.
add_test(NAME ci/examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ci/check_ci_examples.py ${PROJECT_SOURCE_DIR}
  $<TARGET_FILE:ffconform> ${CMAKE_BINARY_DIR})
set_tests_properties(ci/examples PROPERTIES SKIP_RETURN_CODE 77 LABELS "docs;release-only" TIMEOUT 120)

# A Catch2 test name must not start with '-': the test program reads it as an option (a name "-o writes ..."
# made it write its output to a file of that name and run every test of the program, so the test it named passed
# whatever it did), and CTest runs each test by its name.
add_test(NAME "tests: no Catch2 test name starts with a dash" COMMAND sh -c
  "grep -n 'TEST_CASE(\"-' \"$1\"/*.cpp && exit 1; exit 0" sh ${CMAKE_CURRENT_SOURCE_DIR})

# ffconform explain (issue 15, item 1): the traced terms are the vertex stage's, the verdict follows the lit vertex
# colours (against Mesa), bad input is one line and exit 2.
ffconform_add_test_program(test_explain SOURCES test_explain.cpp LIBS ffconform_app nlohmann_json::nlohmann_json)
if(FFCONFORM_SANITIZE)
  # VertexStage::trace against run() on every fourth default case (the same code; 21 s for all of them there).
  target_compile_definitions(test_explain PRIVATE FFCONFORM_SANITIZED)
endif()
add_dependencies(test_explain ffconform ffconform-worker ffshim_osmesa)
# The default suite through explain against softpipe (149 cases, about 30 s on 2 shared cores): hidden from Catch2's
# discovery and registered here, release-only.
set(explain_suite_test "On every default-suite case shim:llvmpipe vs mesa:softpipe, explain's verdict agrees with whether the vertex colours differ")
# (Catch2 reads a comma in a test spec as "or": escaped; -w NoTests fails the test should the name match nothing.)
string(REPLACE "," "\\," explain_suite_spec "${explain_suite_test}")
add_test(NAME "test_explain: ${explain_suite_test}" COMMAND test_explain -w NoTests "${explain_suite_spec}")
set_tests_properties("test_explain: ${explain_suite_test}" PROPERTIES LABELS "release-only" ENVIRONMENT "NO_COLOR=1" TIMEOUT 300)
# The probe behind docs/mesa-facts.md, "Lit vertex colours": glRenderMode(GL_FEEDBACK) colours against the shim's
# profiles, per driver in a child process with a time limit. Built, never run by CTest.
add_executable(probe_feedback probe_feedback.cpp)
target_link_libraries(probe_feedback PRIVATE ffconform_evaluate)

# ---- ffconform fuzz (issue 15, item 5) ---------------------------------------------------------------------------
# The generator: deterministic by seed, legal, and wide (every coverage row from 252 cases of seed 1).
ffconform_add_test_program(test_fuzz SOURCES test_fuzz.cpp LIBS ffconform_scenes)
# The same through the CLI: the scenes written as files, `list --coverage` over them with no zero row (exit 0).
add_test(NAME fuzz/coverage COMMAND sh -c
  "\"$1\" fuzz --seed 1 --count 252 --no-render --write-scenes \"$2\" >/dev/null && \"$1\" list --coverage \"$2\" | tail -1"
  sh $<TARGET_FILE:ffconform> ${CMAKE_CURRENT_BINARY_DIR}/fuzz-scenes)
set_tests_properties(fuzz/coverage PROPERTIES LABELS fuzz)
# Findings saved and loadable, a foreign --out refused, --illegal refused (a black backend against Mesa).
add_test(NAME fuzz/findings COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cli_test.sh $<TARGET_FILE:ffconform>
  $<TARGET_FILE:fake_osmesa> ${CMAKE_CURRENT_BINARY_DIR}/fuzz-findings)
set_tests_properties(fuzz/findings PROPERTIES LABELS "fuzz;release-only")
# What the fuzzer found, reduced, as suite cases (one worker per side: consecutive cases share it).
ffconform_add_suite(NAME fuzz-regressions SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/fuzz-regressions
  ARGS --ref mesa:llvmpipe --test shim:llvmpipe -j1)
ffconform_add_suite(NAME fuzz-regressions-softpipe SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/fuzz-regressions
  ARGS --ref mesa:softpipe --test shim:softpipe -j1 LABELS release-only)
# ---- Blame (issue 15, item 2) ----------------------------------------------------------------------------------
# The planted perturbation: an OSMesa-ABI library that forwards to the real Mesa (by the absolute path found here,
# so it never loads itself) and changes one parameter named by FFCONFORM_PERTURB (tests/fixtures/perturb_osmesa.c
# says which and how). Other tests use it as --test osmesa:$<TARGET_FILE:perturb_osmesa>.
add_library(perturb_osmesa SHARED fixtures/perturb_osmesa.c)
target_compile_definitions(perturb_osmesa PRIVATE PERTURB_MESA_LIBRARY="${OSMESA_LIBDIR}/libOSMesa.so.8")
target_compile_options(perturb_osmesa PRIVATE -fvisibility=hidden -fno-sanitize=all)
target_link_options(perturb_osmesa PRIVATE -fno-sanitize=all)
target_link_libraries(perturb_osmesa PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(perturb_osmesa PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Blame at unit level: the text naming the top entry, the cases chosen, the report keys.
ffconform_add_test_program(test_blame SOURCES test_blame.cpp LIBS ffconform_evaluate nlohmann_json::nlohmann_json)
# Blame end to end: `ffconform run` against each planted perturbation (seconds each: two Mesa workers and about
# a dozen renders per side), labelled release-only like the suites: under the sanitizers test_blame runs the report
# code, and the suites' sample the workers; so a sanitizer build does not build it (nor test_reduce_e2e below).
if(NOT FFCONFORM_SANITIZE)
  add_executable(test_blame_perturb test_blame_perturb.cpp $<TARGET_OBJECTS:ffconform_catch_main>)
  ffconform_use_catch_pch(test_blame_perturb)
  target_link_libraries(test_blame_perturb PRIVATE Catch2::Catch2 nlohmann_json::nlohmann_json ffconform_evaluate)
  target_compile_definitions(test_blame_perturb PRIVATE
    FFCONFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FFCONFORM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FFCONFORM_EXECUTABLE="$<TARGET_FILE:ffconform>")
  add_dependencies(test_blame_perturb ffconform perturb_osmesa)
  catch_discover_tests(test_blame_perturb TEST_PREFIX "test_blame_perturb: "
    PROPERTIES ENVIRONMENT "NO_COLOR=1" LABELS release-only) # one label: a list here would reach CTest as two properties
endif()
# explain against the blame engineer's planted perturbations (tests/fixtures/perturb_osmesa.c): four Mesa-backed rows,
# release-only like test_blame_perturb.
add_dependencies(test_explain perturb_osmesa)
set(explain_perturb_test "explain on a case of a planted perturbation says lighting")
add_test(NAME "test_explain: ${explain_perturb_test}" COMMAND test_explain -w NoTests "${explain_perturb_test}")
set_tests_properties("test_explain: ${explain_perturb_test}" PROPERTIES LABELS "perturb;release-only"
  ENVIRONMENT "NO_COLOR=1" TIMEOUT 300)
# Feedback and selection mode on the shim against Mesa in the same process, one program per Mesa driver.
foreach(t IN ITEMS test_shim_feedback test_shim_feedback_softpipe)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
endforeach()

# Reduce (delta debugging over the typed scene) under synthetic predicates, and generated objects as triangles.
ffconform_add_test_program(test_reduce SOURCES test_reduce.cpp LIBS ffconform_evaluate glm::glm)
# `ffconform reduce` end to end: its refusals, a case that does not fail (seconds).
ffconform_add_test_program(test_reduce_cli SOURCES test_reduce_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_reduce_cli ffconform)
# `ffconform reduce` on real mismatches (llvmpipe vs softpipe, the planted perturbations): each reduction renders a few
# hundred frames, so release-only (and not built under the sanitizers).
if(NOT FFCONFORM_SANITIZE)
  add_executable(test_reduce_e2e test_reduce_e2e.cpp $<TARGET_OBJECTS:ffconform_catch_main>)
  ffconform_use_catch_pch(test_reduce_e2e)
  target_link_libraries(test_reduce_e2e PRIVATE Catch2::Catch2 ffconform_scenes nlohmann_json::nlohmann_json)
  target_compile_definitions(test_reduce_e2e PRIVATE FFCONFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FFCONFORM_BINARY_DIR="${PROJECT_BINARY_DIR}" FFCONFORM_EXECUTABLE="$<TARGET_FILE:ffconform>")
  catch_discover_tests(test_reduce_e2e TEST_PREFIX "test_reduce_e2e: " PROPERTIES ENVIRONMENT "NO_COLOR=1"
    LABELS "release-only")
  add_dependencies(test_reduce_e2e ffconform perturb_osmesa)
endif()

# The call stream (issue 15, item 4: docs/calls.md): record, text, parse, execute on the shim and on Mesa, parse
# errors, illegal calls on worker processes of both sides.
# Registered by tag, so the three that stream the whole default suite (17, 18 and 8.5 s in release, measured on the
# shared 2-core VM at a load of 14) can be release-only: the sanitizer workflow runs the same code on a sample of four cases.
add_executable(test_calls test_calls.cpp $<TARGET_OBJECTS:ffconform_catch_main>)
ffconform_use_catch_pch(test_calls)
target_link_libraries(test_calls PRIVATE Catch2::Catch2 ffconform_app)
target_compile_definitions(test_calls PRIVATE FFCONFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FFCONFORM_WORKER="$<TARGET_FILE:ffconform-worker>")
add_dependencies(test_calls ffconform-worker ffshim_osmesa)
foreach(entry IN ITEMS "roundtrip:every default-suite stream reads back as itself:release-only"
                       "mesa:every default-suite stream executes on Mesa as the reference renders:release-only"
                       "shim:every default-suite stream executes on the shim as replayed:release-only"
                       "sample:a sample of streams round-trips and executes on the shim:"
                       "floats:floats are shortest round-trip text:" "errors:bad streams are refused with line and column:"
                       "worker:illegal calls on workers of both sides give the same errors:"
                       "texture:texture calls read back, are refused when short, execute alike on Mesa and the shim:")
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 tag)
  list(GET entry 1 title)
  list(GET entry 2 label)
  add_test(NAME "test_calls: ${title}" COMMAND test_calls "[calls][${tag}]")
  set_tests_properties("test_calls: ${title}" PROPERTIES ENVIRONMENT "NO_COLOR=1" LABELS "calls;${label}")
endforeach()

# `ffconform export`: the C programs of every default-suite scene file (its first and last case) built with cc (ccache-wrapped where found, so a rerun
# compiles nothing) and run on Mesa llvmpipe against the reference's frame (measured on the shared 2-core VM at a
# load of 15: 51 s with ccache warm, 193 s cold; release-only); programs on the shim's drop-in library through
# LD_LIBRARY_PATH (release-only too: under the sanitizers the drop-in is instrumented and a plain C program cannot
# load it); the CLI's outputs and errors.
find_program(FFCONFORM_CCACHE ccache)
set(export_cc cc)
if(FFCONFORM_CCACHE)
  set(export_cc "${FFCONFORM_CCACHE} cc")
endif()
include(CheckLinkerFlag)
check_linker_flag(C "-fuse-ld=gold" FFCONFORM_CC_HAS_GOLD)
set(export_ldflags "")
if(FFCONFORM_CC_HAS_GOLD)
  set(export_ldflags "-fuse-ld=gold")
endif()
add_executable(test_export test_export.cpp $<TARGET_OBJECTS:ffconform_catch_main>)
ffconform_use_catch_pch(test_export)
target_link_libraries(test_export PRIVATE Catch2::Catch2 ffconform_app nlohmann_json::nlohmann_json)
target_compile_definitions(test_export PRIVATE FFCONFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FFCONFORM_BINARY_DIR="${PROJECT_BINARY_DIR}" FFCONFORM_EXECUTABLE="$<TARGET_FILE:ffconform>"
  FFCONFORM_EXPORT_CC="${export_cc}" FFCONFORM_EXPORT_LDFLAGS="${export_ldflags}")
add_dependencies(test_export ffconform ffshim_osmesa)
foreach(entry IN ITEMS "mesa:every default-suite scene file's programs write the reference's frame:release-only"
                       "shim:a program runs on the shim's libOSMesa.so.8:release-only" "cli:the CLI's outputs and errors:")
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 tag)
  list(GET entry 1 title)
  list(GET entry 2 label)
  add_test(NAME "test_export: ${title}" COMMAND test_export "[export][${tag}]")
  set_tests_properties("test_export: ${title}" PROPERTIES ENVIRONMENT "NO_COLOR=1" LABELS "export;${label}")
endforeach()
# The longest tests start first: CTest runs a higher COST first, and a fresh clone (CI) has no timing history, so
# without these the longest ran last, alone on one core of a -j2 run (diff/idiff_text: 90 s, started at test
# 440 of 498). Seconds as measured in CI's release workflow.
set_tests_properties(diff/idiff_text PROPERTIES COST 14)
set_tests_properties("test_export: every default-suite scene file's programs write the reference's frame" PROPERTIES COST 27)
set_tests_properties(readme_recipes PROPERTIES COST 17)

# libFuzzer targets and the replay of their corpora and findings (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)

# ---- ffconform fuzz --illegal (issue 15, item 5) --------------------------------------------------------------
# GL misuse whose errors (and frames) the shim must give as its Mesa driver does, replayed on both: what
# `fuzz --illegal` found (the adjacency and GL_PATCHES glBegin modes) and one stream of every illegal family it mixes in.
file(GLOB FFCONFORM_ILLEGAL_STREAMS ${CMAKE_CURRENT_SOURCE_DIR}/data/illegal/*.calls)
foreach(driver llvmpipe softpipe)
  add_test(NAME fuzz-illegal/replay-${driver}
    COMMAND ffconform fuzz --illegal --replay ${FFCONFORM_ILLEGAL_STREAMS} --ref mesa:${driver} --test shim:${driver}
            --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz-illegal-${driver} -q)
  set_tests_properties(fuzz-illegal/replay-${driver} PROPERTIES LABELS fuzz)
endforeach()
ffconform_add_test_program(test_illegal_calls SOURCES test_illegal_calls.cpp LIBS ffconform_scenes)

# ---- report.html in a real browser (issue 16, item 3) -------------------------------------------------------------
# Debian's chromium headless through chromium-driver and python3-selenium (scripts/install-deps): the report of a run
# against the planted spot-cutoff perturbation, sorted, filtered, inspected at its worst pixel, and a screenshot of
# the case view in the output folder; then a small bench's bench.html, its figure drawn whole and screenshot
# (bench.png). Skipped (77) without the browser, failed without it where
# FFCONFORM_REQUIRE_BROWSER=1 (.ci/run). Debian's python first: python3-selenium installs there.
find_program(FFCONFORM_BROWSER_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FFCONFORM_BROWSER_PYTHON)
  find_program(FFCONFORM_BROWSER_PYTHON NAMES python3)
endif()
add_test(NAME "browser: report.html shows the failing case first and the inspector shows its worst pixel's values"
  COMMAND ${FFCONFORM_BROWSER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser_report_test.py
    --ffconform $<TARGET_FILE:ffconform> --perturb $<TARGET_FILE:perturb_osmesa>
    --scene ${CMAKE_CURRENT_SOURCE_DIR}/data/blame/spot.json --out ${CMAKE_CURRENT_BINARY_DIR}/browser-report --bench)
set_tests_properties("browser: report.html shows the failing case first and the inspector shows its worst pixel's values"
  PROPERTIES LABELS release-only SKIP_RETURN_CODE 77 TIMEOUT 120)

# ---- The drop-in's exports against Mesa's (issue 17, item 2) -------------------------------------------------------
# Every name Mesa's libOSMesa.so.8 exports is exported by the drop-in (missing ones named); the committed list
# (shim/api/mesa_exports.txt, from which the stubs are made) is still what the installed Mesa exports; the stubs,
# OSMesaGetProcAddress, OSMesaCreateContextAttribs and OSMesaPostprocess against Mesa; and the GL 1.0-1.5 variants.
add_test(NAME "shim: every name Mesa's libOSMesa.so.8 exports is exported by the drop-in"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shim_exports_test.sh ${OSMESA_LIBDIR}/libOSMesa.so.8 $<TARGET_FILE:ffshim_osmesa>)
add_test(NAME "shim: the committed list of Mesa's exports is what the installed Mesa exports"
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/mesa-exports --check ${OSMESA_LIBDIR}/libOSMesa.so.8
          ${PROJECT_SOURCE_DIR}/shim/api/mesa_exports.txt)
ffconform_add_test_program(test_shim_exports SOURCES test_shim_exports.cpp LIBS ffshim_api PkgConfig::OSMESA ${CMAKE_DL_LIBS})
target_compile_definitions(test_shim_exports PRIVATE FFSHIM_OSMESA_DIR="$<TARGET_FILE_DIR:ffshim_osmesa>")
add_dependencies(test_shim_exports ffshim_osmesa)
ffconform_add_test_program(test_shim_variants SOURCES test_shim_variants.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
# The softpipe twins of the issue-17 in-process tests (and both blend programs, about ten seconds each) are built and
# run by the release workflow only. Under the sanitizers they would run the same shim code as their llvmpipe twins
# and test_shim_raster_softpipe (which keeps softpipe's raster under them) beside Mesa's softpipe: 119 s of the
# sanitizer workflow's test CPU (measured: fragops 67, fog 20, polymode 14, call order 12, rasterpos 6), plus their
# build. ffconform_with_softpipe_twin(OUT NAME) gives NAME and, outside sanitizer builds, NAME_softpipe.
function(ffconform_with_softpipe_twin out name)
  if(FFCONFORM_SANITIZE)
    set(${out} ${name} PARENT_SCOPE)
  else()
    set(${out} ${name} ${name}_softpipe PARENT_SCOPE)
  endif()
endfunction()
# ---- Call order (issue 17) --------------------------------------------------------------------------------------
# The call-order probes: each case of scenes/suites/call-order on Mesa and the shim in the same process, the state
# read back (glGetMaterialfv, current colour and normal, enables) after every state call and the float frame equal
# bit for bit; one program per Mesa driver.
ffconform_with_softpipe_twin(programs test_call_order)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference ffconform_scenes PkgConfig::OSMESA)
endforeach()
# The call-order probes as a suite (scenes/suites/call-order), exactly: the shim against each Mesa driver, Mesa's
# drivers against each other (their fill rules differ on the shared edge of triangles whose vertex colours differ:
# expect.differ), and shim:spec, which keeps the GL text where Mesa departs (expect.differ).
ffconform_add_suite(NAME call-order SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/call-order
  ARGS --ref mesa:llvmpipe --test shim:llvmpipe)
ffconform_add_suite(NAME call-order-softpipe SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/call-order
  ARGS --ref mesa:softpipe --test shim:softpipe LABELS release-only)
ffconform_add_suite(NAME call-order-mesa-drivers SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/call-order
  ARGS --ref mesa:llvmpipe --test mesa:softpipe --max-lsb 1 --max-percent 0.1 LABELS release-only)
ffconform_add_suite(NAME call-order-spec SCENES ${PROJECT_SOURCE_DIR}/scenes/suites/call-order
  ARGS --ref mesa:llvmpipe --test shim:spec LABELS release-only)
# The scene key "calls": model, canonical text, load-time checks, replay's places.
target_sources(test_scenes PRIVATE test_scene_calls.cpp)
# The call-order suites' reports are checked against the report schema like the other suites' (report_schema/*).
foreach(suite IN ITEMS call-order call-order-softpipe call-order-mesa-drivers call-order-spec)
  get_property(registered DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS registered)
    if(t MATCHES "^${suite}/")
      set_property(TEST ${t} APPEND PROPERTY FIXTURES_REQUIRED ffconform_reports)
    endif()
  endforeach()
endforeach()
# Evaluators (glMap, glMapGrid, glEvalCoord/Point/Mesh, GL_AUTO_NORMAL) on the shim against Mesa in the same process,
# one program per Mesa driver.
foreach(t IN ITEMS test_shim_eval test_shim_eval_softpipe)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
endforeach()
# Issue 17, clip planes and fragment operations: the shim against each Mesa driver in process, bit for bit.
ffconform_with_softpipe_twin(programs test_shim_fragops)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
  add_dependencies(${t} ffshim_osmesa)
endforeach()
if(FFCONFORM_SANITIZE)
  target_compile_definitions(test_shim_fragops PRIVATE FFCONFORM_SANITIZED) # the alpha test's coverage marking on 3 refs
endif()
# glPushAttrib/glPopAttrib of every attribute group: what each restores, on the shim against Mesa in process.
ffconform_add_test_program(test_shim_attrib SOURCES test_shim_attrib.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
# Issue 17, raster position, bitmaps and pixel rectangles: the shim against each Mesa driver in process, bit for bit.
ffconform_with_softpipe_twin(programs test_shim_rasterpos)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
  add_dependencies(${t} ffshim_osmesa)
endforeach()
# Issue 19, texturing: lit textured scenes on the shim against each Mesa driver in process, bit for bit.
ffconform_with_softpipe_twin(programs test_shim_texture)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
endforeach()
add_test(NAME "test_shim_texture: textured scenes match llvmpipe without FMA and AVX (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  COMMAND test_shim_texture)
set_tests_properties("test_shim_texture: textured scenes match llvmpipe without FMA and AVX (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  PROPERTIES ENVIRONMENT "NO_COLOR=1;GALLIUM_OVERRIDE_CPU_CAPS=sse4.1" LABELS release-only)
# Issue 19, textured lines and points (widths, point sizes, filters, mipmaps, shading, generation, polygon mode): the
# shim against each Mesa driver in process, bit for bit; llvmpipe also without FMA and AVX.
ffconform_with_softpipe_twin(programs test_shim_texture_lines)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
endforeach()
add_test(NAME "test_shim_texture_lines: textured lines and points match llvmpipe without FMA and AVX (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  COMMAND test_shim_texture_lines)
set_tests_properties("test_shim_texture_lines: textured lines and points match llvmpipe without FMA and AVX (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  PROPERTIES ENVIRONMENT "NO_COLOR=1;GALLIUM_OVERRIDE_CPU_CAPS=sse4.1" LABELS release-only)
# Issue 19, texturing: softpipe's sampler and texture environment (ffshim/texture.h) against Mesa's softpipe in
# process, bit for bit.
ffconform_add_test_program(test_texture_sampler_softpipe SOURCES test_texture_sampler_softpipe.cpp
  LIBS ffshim_raster ffconform_reference PkgConfig::OSMESA)
# Issue 17, fog: the shim against each Mesa driver in process, bit for bit; llvmpipe also without FMA.
ffconform_with_softpipe_twin(programs test_shim_fog)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
  add_dependencies(${t} ffshim_osmesa)
endforeach()
add_test(NAME "test_shim_fog: fog matches llvmpipe without FMA (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  COMMAND test_shim_fog)
# Release only, as the texture tests' reruns are: the unfused paths run under the sanitizers in test_shim_raster's and
# test_fragment_lanes' own cases, and this rerun took 16 s of the sanitizer workflow.
set_tests_properties("test_shim_fog: fog matches llvmpipe without FMA (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  PROPERTIES ENVIRONMENT "NO_COLOR=1;GALLIUM_OVERRIDE_CPU_CAPS=sse4.1" LABELS release-only)
# Issue 19, texturing: llvmpipe's sampler and texture environment (shim/raster) against Mesa's llvmpipe, bit for
# bit; also without FMA and with 4-wide vectors.
ffconform_add_test_program(test_texture_sampler_llvmpipe SOURCES test_texture_sampler_llvmpipe.cpp
  LIBS ffshim_raster PkgConfig::OSMESA)
add_test(NAME "test_texture_sampler_llvmpipe: llvmpipe's sampler without FMA (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  COMMAND test_texture_sampler_llvmpipe)
# Release only, as test_shim_texture's rerun: the sampler's code under the sanitizers is the default run's; this one
# checks the arithmetic of another CPU level (18 s of the sanitizer workflow's CPU).
set_tests_properties("test_texture_sampler_llvmpipe: llvmpipe's sampler without FMA (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1)"
  PROPERTIES ENVIRONMENT "NO_COLOR=1;GALLIUM_OVERRIDE_CPU_CAPS=sse4.1" LABELS release-only)
# Issue 17, polygon mode and offset: the shim against each Mesa driver in process, bit for bit.
ffconform_with_softpipe_twin(programs test_shim_polymode)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
  add_dependencies(${t} ffshim_osmesa)
endforeach()
# Issue 18, where the public programs found the shim departing from Mesa (docs/programs.md, "Deviations found"):
# the shim against each Mesa driver in process, bit for bit.
ffconform_with_softpipe_twin(programs test_shim_programs)
foreach(t IN LISTS programs)
  ffconform_add_test_program(${t} SOURCES ${t}.cpp LIBS ffshim_api ffconform_reference PkgConfig::OSMESA)
endforeach()
# Issue 17, blending: the shim against each Mesa driver in process, bit for bit (about ten seconds each: release-only,
# the sanitizer workflow leaves them out).
if(NOT FFCONFORM_SANITIZE)
  foreach(t IN ITEMS test_shim_blend test_shim_blend_softpipe)
    add_executable(${t} ${t}.cpp $<TARGET_OBJECTS:ffconform_catch_main>)
    ffconform_use_catch_pch(${t})
    target_link_libraries(${t} PRIVATE Catch2::Catch2 ffshim_api ffconform_reference PkgConfig::OSMESA)
    add_dependencies(${t} ffshim_osmesa)
    catch_discover_tests(${t} TEST_PREFIX "${t}: " PROPERTIES ENVIRONMENT "NO_COLOR=1" LABELS release-only)
  endforeach()
endif()

# Issue 18, the headless GLUT (glut/): its behaviour, scenario by scenario (label glut).
add_subdirectory(glut)
# Issue 18, ffconform exec (label exec): needs the capture layer (capture/).
add_subdirectory(exec)
# ---- The capture layer (issue 18; docs/capture.md) ------------------------------------------------------------
add_subdirectory(capture)
