# The capture layer's tests (docs/capture.md): small C programs of our own, run with the layer preloaded ahead of
# Mesa's libOSMesa.so.8 and ahead of the drop-in, as `ffconform exec` runs a program; capture_test.py checks
# frames.jsonl, summary.json and each frame's bytes against the program's own glReadPixels.
add_executable(capture_probe capture_probe.c)
target_link_libraries(capture_probe PRIVATE PkgConfig::OSMESA Threads::Threads)
# Linked as GLUT programs are: glvnd's libGL first, so its gl* calls reach OSMesa only through LD_PRELOAD.
pkg_check_modules(GLVND_GL REQUIRED IMPORTED_TARGET gl)
add_executable(capture_glvnd capture_glvnd.c)
target_link_libraries(capture_glvnd PRIVATE PkgConfig::GLVND_GL PkgConfig::OSMESA)
# Linked against no GL library: every name the layer exports lacks a next definition.
add_executable(capture_nolib capture_nolib.c)
target_link_libraries(capture_nolib PRIVATE ${CMAKE_DL_LIBS})
# Executes a frame's call stream on Mesa, for the frames whose stream the layer wrote.
add_executable(capture_replay capture_replay.cpp)
target_link_libraries(capture_replay PRIVATE ffconform_reference ffconform_scenes)
add_dependencies(capture_probe ffconform_capture ffshim_osmesa capture_replay)

set(capture_backends "Mesa" "${OSMESA_LIBDIR}/libOSMesa.so.8" "the drop-in" "$<TARGET_FILE_DIR:ffshim_osmesa>/libOSMesa.so.8")
set(capture_cases
  basic "glFinish saves the frame byte for byte as the program's glReadPixels reads it and a second glFinish saves none"
  exit "a frame drawn but never finished is saved at exit"
  switch "switching contexts or buffers and destroying the current context save each context's frame"
  limit "FFCONFORM_CAPTURE_FRAMES caps the frames saved and counts the rest"
  vectors "a frame drawn with the array variants of glColor glNormal and glVertex keeps a call stream that reproduces it"
  doubles "a frame drawn with the double and unsigned-byte variants keeps a call stream that reproduces it"
  shorthands "a frame drawn with glRect glRasterPos2 and the other shorthands keeps a call stream that reproduces it"
  textured "a frame drawn with a textured quad keeps a call stream that reproduces it"
  none "a program that makes no context gets an empty frames.jsonl and a summary"
  threads "two threads with a context each save a frame each"
  procaddress "calls through OSMesaGetProcAddress's pointers go through the layer"
  passthrough "without FFCONFORM_CAPTURE_DIR the layer writes nothing and changes no pixel"
  unwritable "a capture folder that does not exist is one line on stderr and the program runs on"
  glvnd "a program linked against glvnd's libGL is recorded with the OSMesa library preloaded"
  # Mesa only: the drop-in models OSMESA_RGBA alone (docs/mesa-facts.md, "OSMesaCreateContextAttribs").
  formats "every buffer format Mesa renders reads back as Mesa's own glReadPixels reads it")
list(LENGTH capture_cases n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET capture_cases ${i} case)
  list(GET capture_cases ${j} sentence)
  foreach(b RANGE 0 2 2)
    math(EXPR bl "${b} + 1")
    list(GET capture_backends ${b} backend)
    list(GET capture_backends ${bl} library)
    if(case STREQUAL "formats" AND NOT backend STREQUAL "Mesa")
      continue()
    endif()
    set(name "capture: ${sentence} (${backend})")
    add_test(NAME "${name}" COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/capture_test.py ${case}
      --probe $<TARGET_FILE:capture_probe> --glvnd $<TARGET_FILE:capture_glvnd> --nolib $<TARGET_FILE:capture_nolib>
      --replay $<TARGET_FILE:capture_replay>
      --layer $<TARGET_FILE:ffconform_capture> --osmesa ${library})
    set_tests_properties("${name}" PROPERTIES LABELS capture TIMEOUT 120)
  endforeach()
endforeach()
# Once, with no OSMesa library preloaded at all.
set(name "capture: a name the next library lacks returns 0 and does not crash")
add_test(NAME "${name}" COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/capture_test.py missing
  --probe $<TARGET_FILE:capture_probe> --glvnd $<TARGET_FILE:capture_glvnd> --nolib $<TARGET_FILE:capture_nolib>
      --replay $<TARGET_FILE:capture_replay>
  --layer $<TARGET_FILE:ffconform_capture> --osmesa none)
set_tests_properties("${name}" PROPERTIES LABELS capture TIMEOUT 120)
# The formats again on softpipe, whose readback is its own code.
set(name "capture: every buffer format softpipe renders reads back as its own glReadPixels reads it (Mesa)")
add_test(NAME "${name}" COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/capture_test.py formats
  --probe $<TARGET_FILE:capture_probe> --glvnd $<TARGET_FILE:capture_glvnd> --nolib $<TARGET_FILE:capture_nolib>
      --replay $<TARGET_FILE:capture_replay>
  --layer $<TARGET_FILE:ffconform_capture> --osmesa ${OSMESA_LIBDIR}/libOSMesa.so.8)
set_tests_properties("${name}" PROPERTIES LABELS capture TIMEOUT 120 ENVIRONMENT GALLIUM_DRIVER=softpipe)
