// `ffconform exec [options] -- PROGRAM ARGS...` (issue 18): a user's unmodified OpenGL program run on the reference
// and on the test backend with the capture layer preloaded (docs/capture.md), each side's frames paired by number
// and compared as `run` compares cases (one case per frame, ids PROGRAM/frame=N), with the same reports.
#pragma once

#include "run.h"

#include <string>
#include <vector>

namespace ffc {

struct ExecCommandOptions {
    RunOptions run;                // --ref, --test, --out, --junit, --json, --max-lsb, --max-percent, --timeout, ...
    int frames = 10;               // --frames: at most this many frames per side
    std::string events_file;       // --events: the headless GLUT's scripted input (docs/glut.md)
    std::string name;              // --name: the cases' id prefix (default: the program's file name)
    std::string expect_file;       // --expect: the program's known deviations (ProgramDeviation, ffconform/exec.h)
    std::vector<std::string> argv; // the program and its arguments
};

// Runs both sides, compares, writes the reports; returns run's exit codes (0 every frame matches, 1 a frame
// differs, 2 bad input, 3 a side's program could not run, crashed or timed out, or a frame is missing).
int exec_command(const ExecCommandOptions& options);

} // namespace ffc
