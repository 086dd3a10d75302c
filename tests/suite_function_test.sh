#!/usr/bin/env bash
# ffconform_add_suite (cmake/FFConformSuite.cmake) as a project outside this tree calls it, without running
# ffconform: the tests it registers (names from paths relative to the registered folder, the command with the
# scene file and its own report folder, labels, PROPERTIES passed through, EXECUTABLE as a path), and the
# configure errors for bad calls, each naming the bad value. Usage: suite_function_test.sh SOURCE_DIR
set -euo pipefail
src=$1
fail() { echo "suite_function_test: $*" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/ffconform-suite-fn-XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/scenes/a" "$work/scenes/b" "$work/other" "$work/empty"
for f in scenes/a/x.json scenes/b/x.json scenes/b/y.z.json other/x.json; do echo '{}' >"$work/$f"; done
echo 'not a scene' >"$work/notes.txt"
printf '#!/bin/sh\nexit 0\n' >"$work/fake-ffconform" && chmod +x "$work/fake-ffconform"

# configure NAME 'cmake calls...': writes a project that includes the function and makes those calls.
configure() {
  local dir=$work/$1
  mkdir -p "$dir/src"
  printf 'cmake_minimum_required(VERSION 3.25)\nproject(t LANGUAGES NONE)\nenable_testing()\ninclude("%s")\n%s\n' \
    "$src/cmake/FFConformSuite.cmake" "$2" >"$dir/src/CMakeLists.txt"
  cmake -S "$dir/src" -B "$dir/build" >"$dir/log" 2>&1
}
# expect_error NAME 'calls' 'text the error must hold'
expect_error() {
  if configure "$1" "$2"; then fail "$1: configured; expected an error with \"$3\""; fi
  # CMake wraps messages at 80 columns: compare with the lines joined.
  tr '\n' ' ' <"$work/$1/log" | tr -s ' ' | grep -qF -- "$3" || fail "$1: the error does not say \"$3\": $(grep -A3 'CMake Error' "$work/$1/log")"
}

mkdir -p "$work/good/src/local" && echo '{}' >"$work/good/src/local/w.json"
configure good "ffconform_add_suite(NAME s SCENES $work/scenes $work/other/x.json local/w.json
  EXECUTABLE $work/fake-ffconform ARGS --ref mesa:llvmpipe --test shim LABELS mine PROPERTIES WILL_FAIL TRUE TIMEOUT 7
  ENVIRONMENT \"A=1;B=2\")" ||
  { cat "$work/good/log" >&2; fail "a good call does not configure"; }
ctest --test-dir "$work/good/build" --show-only=json-v1 >"$work/good/tests.json"
python3 - "$work" <<'PY' || fail "the registered tests are not what the call asks for"
import json, sys
work = sys.argv[1]
tests = {t["name"]: t for t in json.load(open(work + "/good/tests.json"))["tests"]}
def die(msg):
    print("suite_function_test:", msg, file=sys.stderr); sys.exit(1)
want = {"s/a/x": work + "/scenes/a/x.json", "s/b/x": work + "/scenes/b/x.json", "s/b/y.z": work + "/scenes/b/y.z.json",
        "s/x": work + "/other/x.json", "s/w": work + "/good/src/local/w.json"}
if sorted(tests) != sorted(want): die(f"test names {sorted(tests)}; expected {sorted(want)}")
for name, scene in want.items():
    t = tests[name]
    cmd = [work + "/fake-ffconform", "run", scene, "--out", work + "/good/build/ffconform-reports/" + name,
           "--quiet", "--ref", "mesa:llvmpipe", "--test", "shim"]
    if t["command"] != cmd: die(f"{name}: command {t['command']}; expected {cmd}")
    props = {p["name"]: p["value"] for p in t["properties"]}
    if sorted(props.get("LABELS", [])) != ["mine", "s", "suite"]: die(f"{name}: labels {props.get('LABELS')}")
    if props.get("WILL_FAIL") is not True: die(f"{name}: WILL_FAIL {props.get('WILL_FAIL')}; expected true")
    if props.get("TIMEOUT") != 7: die(f"{name}: TIMEOUT {props.get('TIMEOUT')}; expected 7")
    if props.get("ENVIRONMENT") != ["A=1", "B=2"]: die(f"{name}: ENVIRONMENT {props.get('ENVIRONMENT')}")
PY

expect_error duplicate "ffconform_add_suite(NAME s SCENES $work/scenes/a $work/scenes/b EXECUTABLE $work/fake-ffconform)" \
  'would both be test "s/x"'
expect_error unknown "ffconform_add_suite(NAME s SCENES $work/scenes EXECUTABLE $work/fake-ffconform LABEL x)" \
  'unknown argument(s) "LABEL;x"'
expect_error missing "ffconform_add_suite(NAME s SCENES $work/nope EXECUTABLE $work/fake-ffconform)" \
  "no scene file or folder \"$work/nope\""
expect_error empty "ffconform_add_suite(NAME s SCENES $work/empty EXECUTABLE $work/fake-ffconform)" \
  "the folder \"$work/empty\" holds no *.json scene file"
expect_error not-json "ffconform_add_suite(NAME s SCENES $work/notes.txt EXECUTABLE $work/fake-ffconform)" \
  "the scene file \"$work/notes.txt\" does not end in .json"
expect_error no-executable "ffconform_add_suite(NAME s SCENES $work/scenes EXECUTABLE $work/nope)" \
  "EXECUTABLE \"$work/nope\" is neither a target nor an existing file"
expect_error no-ffconform "ffconform_add_suite(NAME s SCENES $work/scenes)" \
  'no ffconform to run: call find_package(ffconform CONFIG REQUIRED) first'
expect_error bad-name "ffconform_add_suite(NAME a/b SCENES $work/scenes EXECUTABLE $work/fake-ffconform)" \
  'NAME "a/b" is empty or holds'
expect_error odd-properties "ffconform_add_suite(NAME s SCENES $work/scenes EXECUTABLE $work/fake-ffconform PROPERTIES WILL_FAIL)" \
  'PROPERTIES "WILL_FAIL" is not a list of property/value pairs'
echo "suite_function_test: names, commands, labels and properties as asked; nine bad calls refused"
