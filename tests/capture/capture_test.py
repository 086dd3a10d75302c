#!/usr/bin/env python3
"""tests/capture: runs a program of this folder with the capture layer preloaded ahead of an OSMesa library and
checks what the layer wrote (docs/capture.md) against what the program itself read back with glReadPixels.

usage: capture_test.py CASE --probe PROGRAM --glvnd PROGRAM --nolib PROGRAM --replay PROGRAM --layer LIB --osmesa LIB
Exit 0 when the case holds; 1 naming what did not."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

failures = []
ROOT = None  # every folder a case makes is under this one, removed at the end


def check(condition, what):
    if not condition:
        failures.append(what)
    return condition


def run(args, program_args, capture_dir, extra_env=None, layer=True, osmesa=True):
    work = tempfile.mkdtemp(prefix="run-", dir=ROOT)
    env = dict(os.environ)
    env.pop("FFCONFORM_CAPTURE_DIR", None)
    env.pop("FFCONFORM_CAPTURE_FRAMES", None)
    if capture_dir is not None:
        env["FFCONFORM_CAPTURE_DIR"] = capture_dir
    # As `ffconform exec` runs a program: the layer first, then the backend's libOSMesa.so.8 (alone: the same
    # program without the layer).
    env["LD_PRELOAD"] = " ".join(([args.layer] if layer else []) + ([args.osmesa] if osmesa else []))
    env["LD_LIBRARY_PATH"] = os.path.dirname(args.osmesa) + ":" + env.get("LD_LIBRARY_PATH", "")
    # A sanitizer build's runtime is not the first library when anything is preloaded; it need not be.
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":verify_asan_link_order=0:detect_leaks=0"
    env.update(extra_env or {})
    proc = subprocess.run(program_args, cwd=work, env=env, capture_output=True, text=True, timeout=120)
    return proc, work


def read(path):
    with open(path, "rb") as f:
        return f.read()


def frames_of(capture_dir):
    with open(os.path.join(capture_dir, "frames.jsonl")) as f:
        text = f.read()
    check(text == "" or text.endswith("\n"), "frames.jsonl does not end in a newline")
    return [json.loads(line) for line in text.splitlines()]


def summary_of(capture_dir):
    with open(os.path.join(capture_dir, "summary.json")) as f:
        return json.load(f)


def no_layer_output(proc):
    for stream, text in (("stdout", proc.stdout), ("stderr", proc.stderr)):
        check("ffconform-capture" not in text, f"the layer wrote on {stream}: {text!r}")


def check_stream(args, capture_dir, frame, dump):
    """The frame's call stream, executed alone on Mesa from GL's initial state, gives the program's frame."""
    out = os.path.join(tempfile.mkdtemp(prefix="replay-", dir=ROOT), "replayed.rgba")
    proc = subprocess.run([args.replay, os.path.join(capture_dir, frame["calls"]), out], capture_output=True, text=True,
                          timeout=120, env=dict(os.environ, ASAN_OPTIONS="detect_leaks=0"))
    if not check(proc.returncode == 0, f"{frame['calls']}: capture_replay failed: {proc.stderr}"):
        return
    replayed = read(out)
    if replayed != dump:
        w = frame["width"]
        diff = next((i for i in range(min(len(replayed), len(dump))) if replayed[i] != dump[i]), min(len(replayed), len(dump)))
        check(False, f"{frame['calls']} executed on Mesa differs from the program's frame first at pixel "
                     f"({diff // 4 % w}, {diff // 4 // w}) channel {diff % 4} ({len(replayed)} and {len(dump)} bytes)")


def expect_frames(args, capture_dir, work, expected):
    """expected: (event, context, width, height, dump tag, untraced or None, stream) per frame, in order; stream:
    True where the frame must have a call stream (which must reproduce it on Mesa), False where it must have none."""
    frames = frames_of(capture_dir)
    if not check(len(frames) == len(expected), f"{len(frames)} frames in frames.jsonl, expected {len(expected)}: {frames}"):
        return frames
    for n, (frame, (event, context, width, height, tag, untraced, stream)) in enumerate(zip(frames, expected), start=1):
        name = "frame-%04d.rgba" % n
        want = {"frame": n, "event": event, "context": context, "width": width, "height": height, "file": name,
                "calls": "frame-%04d.calls" % n if stream else None}
        got = {k: frame.get(k) for k in want}
        check(got == want, f"frame {n}: {got}, expected {want}")
        check(list(frame.keys()) == ["frame", "event", "context", "width", "height", "file", "calls", "untraced"],
              f"frame {n}: keys {list(frame.keys())}")
        check(frame["untraced"] == sorted(frame["untraced"]), f"frame {n}: untraced not sorted: {frame['untraced']}")
        if untraced is not None:
            check(frame["untraced"] == untraced, f"frame {n}: untraced {frame['untraced']}, expected {untraced}")
        pixels = read(os.path.join(capture_dir, name))
        check(len(pixels) == width * height * 4, f"{name}: {len(pixels)} bytes, expected {width * height * 4}")
        dump = read(os.path.join(work, f"readpixels-{tag}.rgba"))
        if pixels != dump:
            diff = next(i for i in range(min(len(pixels), len(dump))) if pixels[i] != dump[i])
            px = diff // 4
            check(False, f"{name} differs from the program's glReadPixels ({tag}) first at pixel "
                         f"({px % width}, {px // width}) channel {diff % 4}: layer {pixels[diff]}, program {dump[diff]}")
        if stream and frame.get("calls"):
            check_stream(args, capture_dir, frame, dump)
    check(not any(f.endswith(".tmp") for f in os.listdir(capture_dir)), f"temporary files left: {os.listdir(capture_dir)}")
    return frames


def expect_summary(capture_dir, saved, seen, contexts):
    summary = summary_of(capture_dir)
    want = {"frames_saved": saved, "frames_seen": seen, "contexts": contexts, "errors": []}
    check(summary == want, f"summary.json {summary}, expected {want}")


LIT = ["glColor3f", "glVertex2i"]


def case_basic(args, out):
    proc, work = run(args, [args.probe, "basic"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    check(proc.stdout == "" and proc.stderr == "", f"output: {proc.stdout!r} {proc.stderr!r}")
    expect_frames(args, out, work, [("glFinish", 1, 40, 30, "1", LIT, True)])
    expect_summary(out, 1, 1, 1)


def case_exit(args, out):
    proc, work = run(args, [args.probe, "exit"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    expect_frames(args, out, work, [("exit", 1, 20, 20, "1", LIT, True)])
    expect_summary(out, 1, 1, 1)


def case_switch(args, out):
    proc, work = run(args, [args.probe, "switch"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    expect_frames(args, out, work, [("OSMesaMakeCurrent", 1, 32, 32, "A1", LIT, True), ("glFlush", 2, 16, 16, "B", LIT, True),
                              # A was bound to a buffer of another size before: no stream reproduces its frame
                              ("OSMesaDestroyContext", 1, 24, 20, "A2", LIT, False), ("exit", 3, 8, 8, "C", LIT, True)])
    expect_summary(out, 4, 4, 3)


def case_limit(args, out):
    proc, work = run(args, [args.probe, "limit"], out, {"FFCONFORM_CAPTURE_FRAMES": "3"})
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    # Frame 3 follows a glHint, which no stream holds: it has none.
    expect_frames(args, out, work, [("glFinish", 1, 8, 8, "1", [], True), ("glFinish", 1, 8, 8, "2", [], True),
                                    ("glFinish", 1, 8, 8, "3", ["glHint"], False)])
    check(not os.path.exists(os.path.join(out, "frame-0004.rgba")), "frame-0004.rgba was saved past the limit")
    check(not os.path.exists(os.path.join(out, "frame-0003.calls")), "frame-0003.calls was written")
    expect_summary(out, 3, 5, 1)


def case_vectors(args, out):
    proc, work = run(args, [args.probe, "vectors"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    # Recorded as glColor4f, glNormal3f and glVertex3f: the stream must still give the frame on Mesa.
    expect_frames(args, out, work, [("glFinish", 1, 24, 24, "1",
                                     ["glColor3fv", "glColor4fv", "glNormal3fv", "glVertex2fv", "glVertex3fv"], True)])
    expect_summary(out, 1, 1, 1)


def case_shorthands(args, out):
    proc, work = run(args, [args.probe, "shorthands"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    # Recorded as calls of the format (glGenLists and glClearIndex left out): the stream must give the frame on Mesa.
    expect_frames(args, out, work, [("glFinish", 1, 32, 32, "1",
                                     ["glColor3d", "glColor3dv", "glColor3f", "glColor3ubv", "glColor4ubv",
                                      "glMapGrid2d", "glRasterPos2f", "glRasterPos2i", "glRasterPos3f", "glRectf",
                                      "glRecti", "glVertex3i"], True)])
    expect_summary(out, 1, 1, 1)


def case_textured(args, out):
    proc, work = run(args, [args.probe, "textured"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    # Issue 19: the texture calls recorded (glGenTextures with the names the library gave), the texture coordinate
    # variants as glTexCoord2f and glTexCoord4f: the stream must give the frame on Mesa.
    expect_frames(args, out, work, [("glFinish", 1, 24, 24, "1",
                                     ["glTexCoord2d", "glTexCoord2fv", "glTexCoord2i", "glTexCoord3f",
                                      "glTexCoord4fv"], True)])
    expect_summary(out, 1, 1, 1)
    text = read(os.path.join(out, "frame-0001.calls")).decode()
    for line in ('{"call":"glGenTextures","args":[2,[1,2]]}', '{"call":"glBindTexture","args":["GL_TEXTURE_2D",1]}',
                 '{"call":"glTexCoord4f","args":[0,1,0,1]}', '{"call":"glDeleteTextures","args":[2,[1,2]]}'):
        check(line in text.split("\n"), f"frame-0001.calls has no line {line}")


def case_doubles(args, out):
    proc, work = run(args, [args.probe, "doubles"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    expect_frames(args, out, work, [
        ("glFinish", 1, 20, 20, "D1", ["glColor3ub", "glColor4ub", "glLoadMatrixd", "glMultMatrixd", "glNormal3d",
                                       "glNormal3dv", "glRotated", "glScaled", "glTranslated", "glVertex2d",
                                       "glVertex3d", "glVertex3dv"], True),
        # No depth buffer, and the depth test enabled: no stream holds that frame.
        ("glFinish", 2, 8, 8, "D2", ["glVertex3d"], False)])
    expect_summary(out, 2, 2, 2)


def case_none(args, out):
    proc, _ = run(args, [args.probe, "none"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    check(proc.stdout == "" and proc.stderr == "", f"output: {proc.stdout!r} {proc.stderr!r}")
    check(frames_of(out) == [], "frames.jsonl is not empty")
    expect_summary(out, 0, 0, 0)


def case_threads(args, out):
    proc, work = run(args, [args.probe, "threads"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    frames = frames_of(out)
    check(sorted((f["context"], f["width"], f["event"]) for f in frames) == [(1, 10, "glFinish"), (2, 12, "glFinish")],
          f"frames {frames}")
    for f in frames:
        tag = "T1" if f["context"] == 1 else "T2"
        dump = read(os.path.join(work, f"readpixels-{tag}.rgba"))
        check(read(os.path.join(out, f["file"])) == dump, f"{f['file']} differs from the program's glReadPixels ({tag})")
        if check(f["calls"] is not None, f"frame {f['frame']} has no call stream"):
            check_stream(args, out, f, dump)
    expect_summary(out, 2, 2, 2)


def case_procaddress(args, out):
    proc, work = run(args, [args.probe, "procaddress"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    # The frame exists only if glFinish's pointer is the layer's, and lists glHint (a trampoline) and glVertex2i
    # (a recorded call) only if theirs are; glHint leaves the frame without a stream.
    expect_frames(args, out, work, [("glFinish", 1, 16, 16, "1", ["glHint", "glVertex2i"], False)])
    expect_summary(out, 1, 1, 1)


# What Mesa 22.3's OSMesa takes (capture_probe formats' table, in order): OSMESA_BGR is refused at
# OSMesaMakeCurrent; every other case renders and its frame must be the program's own glReadPixels.
FORMATS_REFUSED = {4}
FORMAT_CASES = 12
STREAMED_FORMATS = {0, 8, 9}


def case_formats(args, out):
    proc, work = run(args, [args.probe, "formats"], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    lines = proc.stdout.splitlines()
    check(len(lines) == FORMAT_CASES, f"{len(lines)} format cases ran, expected {FORMAT_CASES}: {lines}")
    refused = {int(l.split()[0]) for l in lines if l.endswith(" refused")}
    check(refused == FORMATS_REFUSED, f"Mesa refused cases {sorted(refused)}, expected {sorted(FORMATS_REFUSED)}: {lines}")
    saved = [int(l.split()[0]) for l in lines if l.endswith(" saved")]
    # Every case makes a context (the refused one too): case k's is context k + 1. The GL_UNSIGNED_BYTE RGBA ones
    # have a stream (no depth test, so their missing depth buffer does not matter), whose replay is the frame
    # whatever OSMESA_Y_UP and OSMESA_ROW_LENGTH were.
    expect_frames(args, out, work, [("glFinish", k + 1, 11, 7, f"F{k}", [], k in STREAMED_FORMATS) for k in saved])


def case_passthrough(args, out):
    proc, work = run(args, [args.probe, "basic"], None)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    check(proc.stdout == "" and proc.stderr == "", f"output: {proc.stdout!r} {proc.stderr!r}")
    check(os.listdir(out) == [], f"files written without FFCONFORM_CAPTURE_DIR: {os.listdir(out)}")
    check(sorted(os.listdir(work)) == ["readpixels-1.rgba"], f"the program's folder holds {os.listdir(work)}")
    # The same frame as without the layer.
    plain, plain_work = run(args, [args.probe, "basic"], None, layer=False)
    check(plain.returncode == 0, f"without the layer: exit {plain.returncode}: {plain.stderr}")
    check(read(os.path.join(work, "readpixels-1.rgba")) == read(os.path.join(plain_work, "readpixels-1.rgba")),
          "the program read back another frame through the layer than without it")


def case_unwritable(args, out):
    missing = os.path.join(out, "missing")
    proc, work = run(args, [args.probe, "basic"], missing)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    lines = proc.stderr.splitlines()
    check(len(lines) == 1 and lines[0].startswith("ffconform-capture: FFCONFORM_CAPTURE_DIR: error: \"" + missing + "\""),
          f"stderr {proc.stderr!r}, expected one ffconform-capture line naming the folder")
    check(os.listdir(out) == [], f"files written: {os.listdir(out)}")
    check(os.path.exists(os.path.join(work, "readpixels-1.rgba")), "the program did not run to its end")


def case_glvnd(args, out):
    proc, work = run(args, [args.glvnd], out)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr}")
    no_layer_output(proc)
    expect_frames(args, out, work, [("glFinish", 1, 24, 24, "1", ["glColor3f", "glVertex2f"], True)])
    dump = read(os.path.join(work, "readpixels-1.rgba"))
    colours = {dump[i:i + 4] for i in range(0, len(dump), 4)}
    check(len(colours) >= 2, f"the frame holds {len(colours)} colour(s): the calls did not reach the OSMesa library")
    expect_summary(out, 1, 1, 1)


def case_missing(args, out):
    proc, _ = run(args, [args.nolib], out, osmesa=False)
    check(proc.returncode == 0, f"exit {proc.returncode}: {proc.stdout} {proc.stderr}")
    check(proc.stdout == "glGetError 0 OSMesaCreateContextExt null OSMesaGetProcAddress null\n",
          f"stdout {proc.stdout!r}: a name with no next definition must return 0")
    check(proc.stderr == "", f"stderr {proc.stderr!r}")
    expect_summary(out, 0, 0, 0)


CASES = {name[len("case_"):]: f for name, f in globals().items() if name.startswith("case_")}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", choices=sorted(CASES))
    parser.add_argument("--probe", required=True)
    parser.add_argument("--glvnd", required=True)
    parser.add_argument("--nolib", required=True)
    parser.add_argument("--replay", required=True)
    parser.add_argument("--layer", required=True)
    parser.add_argument("--osmesa", required=True)
    args = parser.parse_args()
    global ROOT
    with tempfile.TemporaryDirectory(prefix="capture-test-") as root:
        ROOT = root
        out = tempfile.mkdtemp(prefix="out-", dir=ROOT)
        CASES[args.case](args, out)
    if failures:
        for f in failures:
            print(f"capture_test {args.case}: {f}", file=sys.stderr)
        return 1
    print(f"capture_test {args.case}: ok ({args.osmesa})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
