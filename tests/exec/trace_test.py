#!/usr/bin/env python3
"""ffconform exec's traces as cases, and exec --expect (issue 18): one scenario per call.

    trace_test.py FFCONFORM SCENARIO PROGRAM

PROGRAM is tests/exec/lit_sphere (two frames; against shim:spec each differs in 960 px on the colour-material
deviation, identical against the shim's llvmpipe profile). Scenarios:
  tools    the traces exec saves are cases of run, list, export, blame and explain with exec's own figures
  reduce   reduce shrinks a frame's trace to a few calls that still fail the same way, and only there
  expect   exec --expect: a recorded deviation makes the frames xfail, a gone one xpass, a bad file exit 2
  recorded PROGRAM is a folder: each of its --expect files (docs/programs-expect/) is one exec reads
"""
import json
import os
import subprocess
import sys
import tempfile


def fail(message):
    print(f"trace_test: FAILED: {message}")
    sys.exit(1)


def run(*command, expect=None):
    done = subprocess.run(list(command), capture_output=True, text=True, timeout=300)
    print("$", " ".join(command), f"-> {done.returncode}")
    print(done.stdout[-3000:] + done.stderr[-3000:])
    if expect is not None and done.returncode != expect:
        fail(f"{command[1]} exited {done.returncode}, expected {expect}")
    return done


def report(folder):
    with open(os.path.join(folder, "report.json")) as f:
        return json.load(f)


def exec_against_spec(ffconform, program, work, *extra, expect=1):
    out = os.path.join(work, "exec")
    run(ffconform, "exec", "-q", "--test", "shim:spec", "--out", out, *extra, "--", program, expect=expect)
    return out


def tools(ffconform, program, work):
    out = exec_against_spec(ffconform, program, work)
    exec_report = report(out)
    traces = os.path.join(out, "exec", "ref")
    # exec itself blames each failing frame through its trace and explains its worst pixel.
    for c in exec_report["cases"]:
        top = c["blame"][0] if c["blame"] else None
        if not top or (top["light"], top["term"]) != (0, "diffuse") or not c["explain"] or \
                c["explain"]["verdict"] != "lighting":
            fail(f"exec's {c['id']}: blame {c['blame']!r}, explain {c['explain'] and c['explain']['verdict']!r}")
    expected_ids = ["lit_sphere/frame=1", "lit_sphere/frame=2"]
    if exec_report["exec"]["ref"]["traces"] != ["exec/ref/frame-1.calls", "exec/ref/frame-2.calls"]:
        fail(f"report.json's exec.ref.traces: {exec_report['exec']['ref']['traces']!r}")
    listed = json.loads(run(ffconform, "list", "--json", traces, expect=0).stdout)
    if [c["id"] for c in listed] != expected_ids or any(c["input"] != "trace" for c in listed):
        fail(f"list --json of the traces: {listed!r}; expected the frames' ids, input trace")
    # run on the traces gives exec's figures, blames the diffuse term of GL_LIGHT0 and explains the worst pixel.
    again = os.path.join(work, "run")
    run(ffconform, "run", "-q", "--test", "shim:spec", "--out", again, traces, expect=1)
    cases = {c["id"]: c for c in report(again)["cases"]}
    for c in exec_report["cases"]:
        r = cases.get(c["id"])
        if r is None or r["status"] != "fail" or r["pixels_differing"] != c["pixels_differing"] or \
                r["max_abs_lsb"] != c["max_abs_lsb"]:
            fail(f"run on {c['id']}'s trace: {r and (r['status'], r['pixels_differing'], r['max_abs_lsb'])}; exec "
                 f"measured {c['pixels_differing']} px, {c['max_abs_lsb']} LSB")
        if c["pixels_differing"] != 960:
            fail(f"{c['id']}: {c['pixels_differing']} px differ against shim:spec, expected 960")
        top = r["blame"][0] if r["blame"] else None
        if not top or top["light"] != 0 or top["term"] != "diffuse":
            fail(f"{c['id']}: blame {r['blame']!r}; expected GL_LIGHT0 diffuse first")
        e = r["explain"]
        if not e or e["verdict"] != "lighting" or not e["ref"]["draw"].startswith("glVertex3f at line ") or \
                not e["vertices"] or not all(v["line"] and v["colors_differ"] for v in e["vertices"]):
            fail(f"{c['id']}: explain {e and (e['verdict'], e['ref']['draw'])!r}; expected lighting, the pixel "
                 "written last by a glVertex3f, each vertex's lit colours differing")
    # Against the shim's llvmpipe profile every trace passes.
    run(ffconform, "run", "-q", "--out", os.path.join(work, "run-llvmpipe"), traces, expect=0)
    # export gives the trace back as a stream, and as a C program.
    first = os.path.join(traces, "frame-1.calls")
    stream = run(ffconform, "export", "--format", "calls", first, expect=0).stdout
    if stream != open(first).read():
        fail("export --format calls of a trace is not the trace")
    program_text = run(ffconform, "export", "--format", "c", first, expect=0).stdout
    if "OSMesaCreateContextExt" not in program_text or "glBegin" not in program_text:
        fail("export --format c of a trace is not an OSMesa program")


def reduce(ffconform, program, work):
    out = exec_against_spec(ffconform, program, work)
    trace = os.path.join(out, "exec", "ref", "frame-1.calls")
    small = os.path.join(work, "small.calls")
    done = run(ffconform, "reduce", "-q", "--test", "shim:spec", trace, "-o", small, expect=0)
    lines = open(small).read().splitlines()
    calls = len(lines) - 2
    if calls > 40:
        fail(f"the reduced trace holds {calls} calls (the frame's holds {len(open(trace).read().splitlines()) - 2})")
    if json.loads(lines[0])["case"] != "lit_sphere/frame=1-reduced":
        fail(f"the reduced trace's header: {lines[0]}")
    if "GL_LIGHT0 diffuse" not in done.stdout:
        fail("reduce did not keep the top blame entry, GL_LIGHT0 diffuse")
    # It still fails against shim:spec, in the same light and term, and passes against the llvmpipe profile.
    run(ffconform, "run", "-q", "--test", "shim:spec", "--out", os.path.join(work, "small-spec"), small, expect=1)
    top = report(os.path.join(work, "small-spec"))["cases"][0]["blame"][0]
    if top["light"] != 0 or top["term"] != "diffuse":
        fail(f"the reduced trace's blame: {top!r}")
    run(ffconform, "run", "-q", "--out", os.path.join(work, "small-llvmpipe"), small, expect=0)
    # A trace reduces to a trace.
    bad = run(ffconform, "reduce", "--test", "shim:spec", trace, "-o", os.path.join(work, "small.json"), expect=2)
    if "expected a file name ending in .calls" not in bad.stderr:
        fail("reduce of a trace to a .json file: no error saying it writes a trace")


def expect(ffconform, program, work):
    def expect_file(name, text):
        path = os.path.join(work, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    why = "glMaterial before glEnable(GL_COLOR_MATERIAL): shim:spec follows GL, Mesa keeps the material"
    both = expect_file("both.json", json.dumps({"differ": [{"between": ["mesa:*", "shim:spec"], "why": why}]}))
    out = exec_against_spec(ffconform, program, work, "--expect", both, expect=0)
    for c in report(out)["cases"]:
        if c["status"] != "xfail" or why not in c["message"] or c["expect"]["differ"]["key"] != "differ[0]":
            fail(f"{c['id']} with the deviation recorded: {c['status']} {c['message']!r}")
    # An entry for frame 1 only leaves frame 2 failing.
    one = expect_file("one.json", json.dumps(
        {"differ": [{"between": ["shim:spec", "mesa:llvmpipe"], "cases": ["frame=1"], "why": why}]}))
    cases = {c["id"]: c["status"] for c in report(exec_against_spec(ffconform, program, work, "--expect", one,
                                                                    expect=1))["cases"]}
    if cases != {"lit_sphere/frame=1": "xfail", "lit_sphere/frame=2": "fail"}:
        fail(f"frame=1 recorded: {cases!r}")
    # A deviation that is gone (against the llvmpipe profile the frames are identical) is xpass: exit 1.
    gone = expect_file("gone.json", json.dumps({"differ": [{"between": ["mesa:*", "shim:*"], "why": why}]}))
    out = os.path.join(work, "gone")
    run(ffconform, "exec", "-q", "--out", out, "--expect", gone, "--", program, expect=1)
    if any(c["status"] != "xpass" for c in report(out)["cases"]):
        fail("an expected deviation that is gone is not xpass")
    # Bad files: one line naming the file, the place and the key; exit 2; nothing run.
    for text, says in [('{"differ": [{"between": ["mesa:*", "shim:nope"], "why": "x"}]}', "shim:nope"),
                       ('{"differ": [{"between": ["mesa:*", "shim:*"], "cases": ["frame=0"], "why": "x"}]}',
                        "differ[0].cases[0]"),
                       ('{"differ": [{"between": ["mesa:*", "shim:*"]}]}', "differ[0].why"),
                       ('{"deviations": []}', "unknown key \"deviations\"")]:
        path = expect_file("bad.json", text)
        out = os.path.join(work, "bad")
        done = run(ffconform, "exec", "-q", "--out", out, "--expect", path, "--", program, expect=2)
        lines = [l for l in done.stderr.splitlines() if l.strip()]
        if len(lines) != 1 or path not in lines[0] or says not in lines[0]:
            fail(f"--expect {text}: expected one line naming {path} and {says!r}; got {lines!r}")
        if os.path.exists(os.path.join(out, "report.json")):
            fail("a bad --expect file still ran the program")
    missing = os.path.join(work, "no-such.json")
    done = run(ffconform, "exec", "-q", "--out", os.path.join(work, "missing"), "--expect", missing, "--", program,
               expect=2)
    if missing not in done.stderr or "cannot open" not in done.stderr:
        fail(f"--expect of a missing file: {done.stderr!r}")


def recorded(ffconform, folder, work):
    """Every file of docs/programs-expect/ (the public programs' recorded deviations) is one exec takes: run with a
    program that draws nothing, each file is read (no exit 2) and the run ends for want of frames (exit 3)."""
    files = sorted(f for f in os.listdir(folder) if f.endswith(".json"))
    if not files:
        fail(f"no files in {folder}")
    for f in files:
        done = run(ffconform, "exec", "-q", "--frames", "10", "--out", os.path.join(work, f), "--expect",
                   os.path.join(folder, f), "--", "true", expect=3)
        if "error:" in done.stderr and f in done.stderr:
            fail(f"{f} is refused: {done.stderr.strip()}")


def main():
    ffconform, scenario, program = sys.argv[1], sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as work:
        {"tools": tools, "reduce": reduce, "expect": expect, "recorded": recorded}[scenario](ffconform, program, work)
    print(f"trace_test: {scenario}: ok")


if __name__ == "__main__":
    main()
