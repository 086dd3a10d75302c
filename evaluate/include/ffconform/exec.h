// ffconform exec's machinery (issue 18): a user's unmodified program run on one backend with the capture layer
// preloaded (docs/capture.md), its frames read back, and the lines the shim prints for what it does not implement.
// app/exec.cpp pairs the two sides' frames and reports them as `run` reports cases.
#pragma once

#include "ffconform/backend.h"
#include "ffconform/case.h"
#include "ffconform/evaluate.h"
#include "ffconform/error.h"
#include "ffconform/image.h"

#include <string>
#include <vector>

namespace ffc {

// One frame the capture layer saved (one line of its frames.jsonl and the frame's pixels).
struct CapturedFrame {
    int number = 0;                     // 1-based, in the program's order
    std::string event;                  // what ended it: glFinish, glFlush, OSMesaMakeCurrent, OSMesaDestroyContext, exit
    int context = 0;                    // 1-based, in the order the program created its contexts
    Image image;                        // RGBA8, rows bottom-up; no float buffer, no coverage
    std::vector<std::string> untraced;  // gl* names the frame called that the call-stream format does not hold
    std::string calls;                  // the frame's call stream (docs/calls.md) as the layer recorded it; "" none
};

// How one side's program ran.
struct ProgramRun {
    bool started = false;      // the program was found and executed
    int exit_status = -1;      // its exit status, where it exited
    int signal = 0;            // the signal that ended it, else 0
    bool timed_out = false;    // killed after the timeout
    std::vector<CapturedFrame> frames;
    int frames_seen = 0;       // frames the layer saw, saved or not (summary.json; -1 where it wrote none)
    std::vector<std::string> unimplemented; // ffshim's "glFoo is not implemented" lines, the names, in order
    std::string output;        // the program's stdout and stderr, interleaved as written
    std::string problem;       // "" or one line: what went wrong (not found, crashed, timed out, no summary)
};

// What the program is run with.
struct ExecOptions {
    int frames = 10;                  // at most this many frames saved (FFCONFORM_CAPTURE_FRAMES, FFCONFORM_GLUT_FRAMES)
    double timeout_s = 120.0;         // per side
    std::string events_file;          // FFCONFORM_GLUT_EVENTS (the headless GLUT's scripted input); "" none
    std::string capture_library;      // libffconform_capture.so
    std::string glut_dir;             // the headless GLUT's folder (libglut.so.3.12, libglut.so.3); "" none
};

// <private_lib_dir>/libffconform_capture.so and <private_lib_dir>/glut, as installed and in the build tree.
std::string capture_library_path();
std::string headless_glut_dir();

// The OSMesa library a backend loads: Mesa's as dlopen finds "libOSMesa.so.8" (resolved, from `loaded`, the file a
// worker reported), the shim's drop-in, or the osmesa:PATH given.
// The environment a program runs with on `backend`: LD_PRELOAD (the capture layer, then the backend's library,
// then the caller's own preloads), LD_LIBRARY_PATH (the headless GLUT first), the driver or profile
// (GALLIUM_DRIVER, FFSHIM_PROFILE) and the capture and GLUT variables. `library` is the backend's libOSMesa file.
std::vector<std::string> program_environment(const BackendSpec& backend, const std::string& library,
                                             const ExecOptions& options, const std::string& capture_dir);

// Runs argv (argv[0] found on PATH as execvp finds it) with that environment, in a process group of its own, its
// stdout and stderr collected; kills the group after options.timeout_s. Then reads the capture folder. Never
// throws; a program that cannot start is a ProgramRun with started false and the reason in `problem`.
ProgramRun run_program(const std::vector<std::string>& argv, const std::vector<std::string>& environment,
                       const ExecOptions& options, const std::string& capture_dir);

// The capture folder's frames.jsonl and frame files. Errors name the file and what is wrong in it.
Result<std::vector<CapturedFrame>> read_capture(const std::string& dir);

// A signal as exec reports it: "SIGSEGV", or "signal 64" where it has no name.
std::string signal_name(int sig);

// A program's known deviation (`exec --expect FILE`, docs/reference.md "exec"): an entry of the file's "differ",
// as a scene's expect.differ, its "cases" the labels of the program's cases (the text of the id after "NAME/":
// "frame=3", "exit"); no "cases": every case of the program.
struct ProgramDeviation {
    KnownDeviation deviation;
    std::vector<std::string> labels; // empty: all
};
// Parses an expectations file's text: {"differ": [{"between": [A, B], "cases": [...], "why": "..."}, ...]}. A label
// is "exit" or "frame=N", 1 <= N <= frames_limit. Errors are one line, "ORIGIN:LINE:COL: error: KEY: what was wrong,
// the bad value quoted, and what would be right"; backend patterns are checked by the caller
// (check_backend_pattern).
Result<std::vector<ProgramDeviation>> parse_program_expectations(std::string_view text, const std::string& origin,
                                                                 int frames_limit);
// The first entry whose pair matches (ref, test) in either order and whose labels hold `label` (or are empty).
AppliedExpectation program_expectation(const std::vector<ProgramDeviation>& entries, const std::string& label,
                                       const BackendSpec& ref, const BackendSpec& test);
// The names in the shim's one-line reports, "ffshim: glFoo is not implemented; ...", each once, in order.
std::vector<std::string> unimplemented_names(const std::string& output);

} // namespace ffc
