# The headless GLUT's behaviour (docs/glut.md): one C program of GLUT scenarios, each run as its own test with the
# environment it needs. The program links Mesa's libOSMesa itself, so its frames are Mesa's.
add_executable(glut_behaviour glut_behaviour.c)
target_link_libraries(glut_behaviour PRIVATE ffconform_glut PkgConfig::OSMESA PkgConfig::GLU)
# As the library it loads: never instrumented (glut/CMakeLists.txt says why).
target_compile_options(glut_behaviour PRIVATE -fno-sanitize=all -Wno-missing-field-initializers)
target_link_options(glut_behaviour PRIVATE -fno-sanitize=all)

function(ffconform_glut_test name scenario)
  cmake_parse_arguments(ARG "" "" "ENVIRONMENT" ${ARGN})
  add_test(NAME "glut: ${name}" COMMAND glut_behaviour ${scenario})
  set_tests_properties("glut: ${name}" PROPERTIES LABELS glut
    ENVIRONMENT "FFCONFORM_GLUT_DUMP_DIR=;FFCONFORM_GLUT_EVENTS=;${ARG_ENVIRONMENT}")
endfunction()

ffconform_glut_test("the main loop exits after FFCONFORM_GLUT_FRAMES frames" frames
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=3")
ffconform_glut_test("the main loop exits when nothing could draw again" idle-less
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=5")
ffconform_glut_test("the elapsed time advances FFCONFORM_GLUT_FRAME_MS a frame" clock
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=4;FFCONFORM_GLUT_FRAME_MS=10")
ffconform_glut_test("timers fire at the first pass at or after their due time in registration order" timers
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=10")
ffconform_glut_test("scripted events reach the callbacks before the frames they name" events
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=4;FFCONFORM_GLUT_EVENTS=${CMAKE_CURRENT_SOURCE_DIR}/events.txt")
ffconform_glut_test("a scripted menu event calls the callback of the menu holding the chosen entry" menus
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=3;FFCONFORM_GLUT_EVENTS=${CMAKE_CURRENT_SOURCE_DIR}/menu_events.txt")
ffconform_glut_test("glutInit takes the X options out and glutGet answers from the display mode" get)
ffconform_glut_test("every shape draws inside its bounds with normals facing the viewer" shapes
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=100")
ffconform_glut_test("each window draws in its own context and a scripted close destroys the current one" windows
  ENVIRONMENT "FFCONFORM_GLUT_FRAMES=3;FFCONFORM_GLUT_EVENTS=${CMAKE_CURRENT_SOURCE_DIR}/close_events.txt")
ffconform_glut_test("a bitmap glyph lights its pattern inside its cell and advances its width" text)

# A mistake in the event file: the line and column named, exit status 2, before any window is made.
add_test(NAME "glut: a bad event file is named with its line and column and exits 2"
  COMMAND sh -c "out=$(\"$1\" events-error 2>&1); rc=$?; printf '%s\\n' \"$out\"; test $rc -eq 2 && printf '%s' \"$out\" | grep -qF \"$2:2:3: error: unknown event \\\"kye\\\"\"" sh
    $<TARGET_FILE:glut_behaviour> ${CMAKE_CURRENT_SOURCE_DIR}/bad_events.txt)
set_tests_properties("glut: a bad event file is named with its line and column and exits 2" PROPERTIES LABELS glut
  ENVIRONMENT "FFCONFORM_GLUT_EVENTS=${CMAKE_CURRENT_SOURCE_DIR}/bad_events.txt")

# A menu entry the program's menus do not have: the event's line named, exit status 2.
add_test(NAME "glut: a menu event naming an entry the menus lack is named with its line and exits 2"
  COMMAND sh -c "out=$(\"$1\" menus-error 2>&1); rc=$?; printf '%s\\n' \"$out\"; test $rc -eq 2 && printf '%s' \"$out\" | grep -qF \"$2:2: error: menu entry \\\"2.5\\\" does not exist: menu 1 has 2 entries\"" sh
    $<TARGET_FILE:glut_behaviour> ${CMAKE_CURRENT_SOURCE_DIR}/bad_menu_events.txt)
set_tests_properties("glut: a menu event naming an entry the menus lack is named with its line and exits 2"
  PROPERTIES LABELS glut ENVIRONMENT "FFCONFORM_GLUT_EVENTS=${CMAKE_CURRENT_SOURCE_DIR}/bad_menu_events.txt")

# Every glut* name Debian's freeglut exports is exported here (its 38 *Ucall variants aside, docs/glut.md), so any
# program linked against it finds its names.
find_library(FFCONFORM_SYSTEM_GLUT_FOR_ABI NAMES libglut.so.3.12 glut)
if(FFCONFORM_SYSTEM_GLUT_FOR_ABI)
  add_test(NAME "glut: every name Debian's freeglut exports is exported but the Ucall variants"
    COMMAND sh -c "nm -D --defined-only \"$1\" | awk '{print $3}' | grep '^glut' | grep -v Ucall | sort > \"$3/glut-freeglut.txt\" && nm -D --defined-only \"$2\" | awk '{print $3}' | sort > \"$3/glut-ours.txt\" && missing=$(comm -23 \"$3/glut-freeglut.txt\" \"$3/glut-ours.txt\") && { [ -z \"$missing\" ] || { echo \"missing: $missing\"; exit 1; }; }" sh
      ${FFCONFORM_SYSTEM_GLUT_FOR_ABI} $<TARGET_FILE:ffconform_glut> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties("glut: every name Debian's freeglut exports is exported but the Ucall variants" PROPERTIES LABELS glut)
endif()

# The examples on Mesa (label examples): each exits 0 and dumps its three frames.
if(FFCONFORM_BUILD_EXAMPLES)
  foreach(name IN LISTS FFCONFORM_GLUT_EXAMPLES)
    set(events)
    if(EXISTS "${PROJECT_SOURCE_DIR}/examples/${name}.events")
      set(events "${PROJECT_SOURCE_DIR}/examples/${name}.events")
    endif()
    add_test(NAME "examples: ${name} runs on Mesa under the headless GLUT and draws its 3 frames"
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/example_test.sh $<TARGET_FILE:example_${name}> 3
        ${OSMESA_LIBDIR}/libOSMesa.so.8 $<TARGET_FILE_DIR:ffconform_glut> ${events})
    set_tests_properties("examples: ${name} runs on Mesa under the headless GLUT and draws its 3 frames"
      PROPERTIES LABELS examples)
  endforeach()
  add_test(NAME "examples: osmesa_quadrics runs on Mesa and writes its image"
    COMMAND sh -c "f=$(mktemp) && trap 'rm -f \"$f\"' EXIT && \"$1\" \"$f\" && head -c 15 \"$f\" | grep -q '^P6' && test $(wc -c < \"$f\") -eq $((15 + 240 * 180 * 3))" sh
      $<TARGET_FILE:example_osmesa_quadrics>)
  set_tests_properties("examples: osmesa_quadrics runs on Mesa and writes its image" PROPERTIES LABELS examples)
endif()

# A window the program grows (glutReshapeWindow before the loop, after a clear) under `ffconform exec`: the frame
# that ends at the resize's OSMesaMakeCurrent is read by the capture layer from the buffer bound before, so the GLUT
# keeps it until the new one is bound (it freed it first: SIGSEGV on both sides, as mesa-demos' trippy did). A fixed
# mmap threshold makes the freed buffer unmapped, so the old order fails every time. Linked as GLUT programs are.
if(FFCONFORM_BUILD_EXAMPLES AND TARGET ffconform_capture)
  add_executable(glut_reshape_window reshape_window.c)
  set_target_properties(glut_reshape_window PROPERTIES OUTPUT_NAME reshape_window)
  target_include_directories(glut_reshape_window PRIVATE ${FFCONFORM_FREEGLUT_INCLUDE_DIR})
  target_link_libraries(glut_reshape_window PRIVATE ${FFCONFORM_SYSTEM_GLUT} PkgConfig::GLU ${FFCONFORM_SYSTEM_GL})
  target_compile_options(glut_reshape_window PRIVATE -fno-sanitize=all)
  target_link_options(glut_reshape_window PRIVATE -fno-sanitize=all)
  add_dependencies(glut_reshape_window ffconform ffconform_glut ffconform_capture ffshim_osmesa)
  add_test(NAME "glut: a window the program resizes under ffconform exec keeps its frames identical on Mesa and the shim"
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/exec/exec_test.py $<TARGET_FILE:ffconform> match
      --exec-opt=--frames=3 $<TARGET_FILE:glut_reshape_window> --expect-frames=3)
  set_tests_properties("glut: a window the program resizes under ffconform exec keeps its frames identical on Mesa and the shim"
    PROPERTIES LABELS glut ENVIRONMENT "NO_COLOR=1;GLIBC_TUNABLES=glibc.malloc.mmap_threshold=131072")
endif()
