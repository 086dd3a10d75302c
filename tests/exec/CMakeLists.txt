# Issue 18, `ffconform exec`: an OSMesa program of our own and the examples run on Mesa and on the shim through the
# capture layer, judged from the exit status, the output and report.json (label exec).
if(NOT TARGET ffconform_capture)
  return()
endif()
add_executable(exec_lit_sphere lit_sphere.c)
set_target_properties(exec_lit_sphere PROPERTIES OUTPUT_NAME lit_sphere)
target_link_libraries(exec_lit_sphere PRIVATE PkgConfig::OSMESA PkgConfig::GLU)
# An ordinary program, as users build them: the capture layer and libOSMesa are preloaded ahead of it (an ASan
# runtime could not be first).
target_compile_options(exec_lit_sphere PRIVATE -fno-sanitize=all)
target_link_options(exec_lit_sphere PRIVATE -fno-sanitize=all)
add_dependencies(exec_lit_sphere ffconform ffconform_capture)

set(run_exec ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/exec_test.py $<TARGET_FILE:ffconform>)
function(ffconform_exec_test name)
  add_test(NAME "exec: ${name}" COMMAND ${run_exec} ${ARGN})
  set_tests_properties("exec: ${name}" PROPERTIES LABELS exec ENVIRONMENT "NO_COLOR=1")
endfunction()
ffconform_exec_test("an OSMesa program's two frames are identical on Mesa and the shim"
  match $<TARGET_FILE:exec_lit_sphere> --expect-frames=2)
ffconform_exec_test("an OSMesa program's frames on softpipe and the shim's softpipe profile are identical"
  match --exec-opt=--ref=mesa:softpipe --exec-opt=--test=shim:softpipe $<TARGET_FILE:exec_lit_sphere> --expect-frames=2)
ffconform_exec_test("the colour-material deviation makes a frame fail against shim:spec"
  differ $<TARGET_FILE:exec_lit_sphere>)
ffconform_exec_test("an entry point the shim does not implement is named in the output and report.json"
  unimplemented $<TARGET_FILE:exec_lit_sphere> unimplemented)
ffconform_exec_test("a program that crashes on the test side only is a crash case and exit 3"
  crash $<TARGET_FILE:exec_lit_sphere> crash-on-shim)
ffconform_exec_test("a program that does not exist is one line and exit 2"
  missing ${CMAKE_CURRENT_BINARY_DIR}/no-such-program)
ffconform_exec_test("a program that outlives the timeout on both sides is killed and one timeout case"
  timeout --exec-opt=--timeout=1 sleep 30)

if(FFCONFORM_BUILD_EXAMPLES)
  foreach(name IN LISTS FFCONFORM_GLUT_EXAMPLES ITEMS osmesa_quadrics)
    set(events)
    if(EXISTS "${PROJECT_SOURCE_DIR}/examples/${name}.events")
      set(events "--exec-opt=--events=${PROJECT_SOURCE_DIR}/examples/${name}.events")
    endif()
    set(frames 3)
    set(args)
    if(name STREQUAL "osmesa_quadrics")
      set(frames 1)
      set(args ${CMAKE_CURRENT_BINARY_DIR}/osmesa_quadrics.ppm)
    endif()
    ffconform_exec_test("example ${name}: every frame identical on Mesa llvmpipe and the shim"
      match --exec-opt=--frames=${frames} ${events} $<TARGET_FILE:example_${name}> ${args} --expect-frames=${frames})
    # The examples run the same exec code as lit_sphere's tests above: the sanitizer workflow leaves them out.
    set_property(TEST "exec: example ${name}: every frame identical on Mesa llvmpipe and the shim"
      APPEND PROPERTY LABELS release-only)
    ffconform_exec_test("example ${name}: every frame identical on Mesa softpipe and the shim's softpipe profile"
      match --exec-opt=--frames=${frames} --exec-opt=--ref=mesa:softpipe --exec-opt=--test=shim:softpipe ${events}
      $<TARGET_FILE:example_${name}> ${args} --expect-frames=${frames})
    set_property(TEST "exec: example ${name}: every frame identical on Mesa softpipe and the shim's softpipe profile"
      APPEND PROPERTY LABELS release-only)
  endforeach()
endif()

# The traces exec saves, as cases of run, list, export, blame, explain and reduce; exec --expect.
set(run_trace ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trace_test.py $<TARGET_FILE:ffconform>)
function(ffconform_trace_test name scenario)
  add_test(NAME "exec: ${name}" COMMAND ${run_trace} ${scenario} $<TARGET_FILE:exec_lit_sphere>)
  set_tests_properties("exec: ${name}" PROPERTIES LABELS exec ENVIRONMENT "NO_COLOR=1")
endfunction()
ffconform_trace_test("a program's traces are cases of run list export blame and explain with exec's figures" tools)
ffconform_trace_test("reduce shrinks a frame's trace to a few calls that fail the same way" reduce)
ffconform_trace_test("exec --expect judges a recorded deviation xfail and a gone one xpass and refuses a bad file" expect)
add_test(NAME "exec: every recorded deviation file of the public programs is one exec --expect reads"
  COMMAND ${run_trace} recorded ${PROJECT_SOURCE_DIR}/docs/programs-expect)
set_tests_properties("exec: every recorded deviation file of the public programs is one exec --expect reads"
  PROPERTIES LABELS exec ENVIRONMENT "NO_COLOR=1")
