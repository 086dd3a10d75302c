#!/usr/bin/env python3
"""ffconform exec end to end (issue 18): one scenario per call, judged from the exit status, the output and report.json.

    exec_test.py FFCONFORM SCENARIO PROGRAM [PROGRAM ARGS...]

Scenarios:
  match          every frame identical: exit 0, each case PROGRAM/frame=N passes, as many as the program saves
                 (--expect-frames N), both sides exited 0
  differ         the test side (shim:spec) differs from Mesa on a recorded deviation: exit 1, a failing frame
  unimplemented  the program calls an entry point the shim stubs: its name in the output and in report.json
  crash          the program crashes on the test side only: exit 3, a PROGRAM/exit case with status crash
  missing        the program does not exist: exit 2, one line naming it, no report folder
  timeout        the program outlives --timeout on both sides: exit 3, one timeout case NAME/frames, both killed
Extra ffconform exec options go after the scenario as --exec-opt=VALUE (each one argument).
"""
import json
import os
import subprocess
import sys
import tempfile


def fail(message):
    print(f"exec_test: FAILED: {message}")
    sys.exit(1)


def main():
    ffconform, scenario = sys.argv[1], sys.argv[2]
    rest = sys.argv[3:]
    opts = [a.split("=", 1)[1] for a in rest if a.startswith("--exec-opt=")]
    expect_frames = None
    for a in rest:
        if a.startswith("--expect-frames="):
            expect_frames = int(a.split("=", 1)[1])
    program = [a for a in rest if not a.startswith("--exec-opt=") and not a.startswith("--expect-frames=")]
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "out")
        env = dict(os.environ)
        test = {"differ": "shim:spec"}.get(scenario, "shim:llvmpipe")
        chosen = [] if any(o.startswith("--test") for o in opts) else ["--test", test]
        command = [ffconform, "exec", "--out", out, *chosen, "-q", *opts, "--", *program]
        done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
        text = done.stdout + done.stderr
        print(text)
        if scenario == "missing":
            if done.returncode != 2:
                fail(f"exit {done.returncode}, expected 2 for a program that does not exist")
            lines = [l for l in done.stderr.splitlines() if l.strip()]
            if len(lines) != 1 or program[0] not in lines[0] or "cannot run" not in lines[0]:
                fail(f"expected one line naming {program[0]!r} and saying it cannot run; got {lines!r}")
            if os.path.exists(os.path.join(out, "report.json")):
                fail("a report was written for a program that never ran")
            return
        report = json.load(open(os.path.join(out, "report.json")))
        cases = {c["id"]: c for c in report["cases"]}
        name = os.path.basename(program[0])
        e = report["exec"]
        if e is None or e["program"] != program[0] or e["args"] != program[1:]:
            fail(f"report.json's exec does not name the program and its arguments: {e!r}")
        frame_ids = sorted((i for i in cases if i.startswith(name + "/frame=")), key=lambda i: int(i.split("=")[1]))
        if scenario == "match":
            if done.returncode != 0:
                fail(f"exit {done.returncode}, expected 0: every frame identical")
            if expect_frames is not None and len(frame_ids) != expect_frames:
                fail(f"{len(frame_ids)} frames compared, expected {expect_frames}")
            if not frame_ids:
                fail("no frame was compared")
            for i in frame_ids:
                c = cases[i]
                if c["status"] != "pass" or c["pixels_differing"] != 0:
                    fail(f"{i}: {c['status']}, {c['pixels_differing']} px differ; expected identical")
            for side in ("ref", "test"):
                if e[side]["exit_status"] != 0 or e[side]["frames_saved"] != len(frame_ids):
                    fail(f"{side}: exit {e[side]['exit_status']}, {e[side]['frames_saved']} frames saved")
                if len(e[side]["traces"]) != len(frame_ids):
                    fail(f"{side}: {len(e[side]['traces'])} trace entries for {len(frame_ids)} frames")
                for trace in e[side]["traces"]:
                    if trace is None:
                        continue
                    first = open(os.path.join(out, trace)).readline()
                    if '"format":"ffconform-calls"' not in first:
                        fail(f"{trace} does not start with a call-stream header: {first[:80]!r}")
        elif scenario == "differ":
            if done.returncode != 1:
                fail(f"exit {done.returncode}, expected 1: a frame differs")
            failing = [i for i in frame_ids if cases[i]["status"] == "fail"]
            if not failing or cases[failing[0]]["pixels_differing"] == 0:
                fail("no frame fails with differing pixels")
            if not cases[failing[0]]["images"].get("diff"):
                fail("the failing frame has no diff image")
        elif scenario == "unimplemented":
            if e["test"]["unimplemented"] != ["glLogicOp"]:
                fail(f"test.unimplemented is {e['test']['unimplemented']!r}, expected ['glLogicOp']")
            if e["ref"]["unimplemented"]:
                fail(f"Mesa reported unimplemented entry points: {e['ref']['unimplemented']!r}")
            if "the program called glLogicOp, which is not implemented there" not in text:
                fail("exec's output does not name glLogicOp as not implemented")
        elif scenario == "crash":
            if done.returncode != 3:
                fail(f"exit {done.returncode}, expected 3: the program crashed on one side")
            c = cases.get(name + "/exit")
            if not c or c["status"] != "crash" or c["failed_side"] != "test" or "SIGSEGV" not in c["message"]:
                fail(f"expected a crash case {name}/exit on test naming SIGSEGV; got {c!r}")
            if e["test"]["signal"] != "SIGSEGV" or e["ref"]["exit_status"] != 0:
                fail(f"exec's sides: ref exit {e['ref']['exit_status']}, test signal {e['test']['signal']}")
        elif scenario == "timeout":
            if done.returncode != 3:
                fail(f"exit {done.returncode}, expected 3: the program was killed on both sides")
            c = cases.get(name + "/frames")
            if not c or c["status"] != "timeout" or len(cases) != 1:
                fail(f"expected one timeout case {name}/frames; got {sorted(cases)!r}")
            if not (e["ref"]["timed_out"] and e["test"]["timed_out"]) or e["ref"]["exit_status"] is not None:
                fail(f"exec's sides do not say both timed out: {e['ref']!r} {e['test']!r}")
        else:
            fail(f"unknown scenario {scenario!r}")


if __name__ == "__main__":
    main()
