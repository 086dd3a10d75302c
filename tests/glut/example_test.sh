#!/bin/sh
# An example program under the headless GLUT on Mesa: it exits 0 and leaves exactly the frames it should, each
# with more than one colour (it drew something). Arguments: the program, the frame count, Mesa's libOSMesa.so.8,
# the folder holding our libglut.so.3.12, and optionally an event file.
set -u
program=$1 frames=$2 mesa=$3 glut_dir=$4 events=${5:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "example_test $(basename "$program"): FAILED: $*" >&2; exit 1; }
LD_PRELOAD=$mesa LD_LIBRARY_PATH="$glut_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" GALLIUM_DRIVER=llvmpipe \
  FFCONFORM_GLUT_FRAMES=$frames FFCONFORM_GLUT_DUMP_DIR=$work FFCONFORM_GLUT_EVENTS=$events "$program" >"$work/log" 2>&1
status=$?
[ $status -eq 0 ] || fail "exit status $status, expected 0: $(cat "$work/log")"
[ ! -s "$work/log" ] || fail "it wrote to stdout or stderr: $(cat "$work/log")"
i=1
while [ $i -le "$frames" ]; do
  f=$work/$(printf 'frame-%04d.ppm' $i)
  [ -f "$f" ] || fail "$(basename "$f") was not written; the folder has: $(ls "$work" | tr '\n' ' ')"
  # The pixels after the 3-line header: more than one distinct RGB triple.
  colours=$(tail -n +4 "$f" | od -An -v -tx1 -w3 | sort -u | head -2 | wc -l)
  [ "$colours" -ge 2 ] || fail "$(basename "$f") is one colour: nothing was drawn"
  i=$((i + 1))
done
extra=$work/$(printf 'frame-%04d.ppm' $i)
[ ! -e "$extra" ] || fail "$(basename "$extra") was written: more than $frames frames"
exit 0
