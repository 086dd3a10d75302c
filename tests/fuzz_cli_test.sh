#!/usr/bin/env bash
# `ffconform fuzz` end to end on a backend that renders black (tests/fixtures/fake_osmesa.c) against Mesa: every
# case that does not pass is reduced and saved as a scene file that `ffconform list` loads (its original beside it),
# fuzz.json lists it with its class,
# the exit status is 1; an --out folder holding a file ffconform did not write is refused (exit 2, nothing
# changed); each blamed finding's class and `verdict` carry explain's verdict; --illegal passes shim against Mesa on
# a few generated streams, and refuses a --replay file that does not exist in one line (exit 2).
# Usage: fuzz_cli_test.sh FFCONFORM FAKE_OSMESA_LIBRARY WORK_DIR
set -euo pipefail
ffconform=$1
fake=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "fuzz_cli_test: $*" >&2; exit 1; }

set +e
"$ffconform" fuzz --seed 3 --first 5 --count 2 --reduce-steps 8 --ref mesa:llvmpipe --test "osmesa:$fake" --out "$work/out" \
  --cache-dir "$work/cache" -j1 >"$work/stdout" 2>"$work/stderr"
rc=$?
set -e
[ "$rc" -eq 1 ] || { cat "$work/stdout" "$work/stderr"; fail "exit $rc against a black backend; expected 1"; }
grep -q '"schema": "ffconform-fuzz/1"' "$work/out/fuzz.json" || fail "fuzz.json has no schema line"
findings=$(ls "$work/out/findings"/*.json 2>/dev/null | wc -l)
[ "$findings" -ge 1 ] || fail "no findings/*.json written"
for f in "$work/out/findings"/*.json; do
  name=$(basename "$f" .json)
  [ "$("$ffconform" list "$f")" = "$name" ] || fail "$f does not load as the one case $name"
  grep -q "\"id\": \"fuzz/seed=3/i=${name##*_i}\"" "$work/out/fuzz.json" || fail "fuzz.json does not list $name"
  # Reduced: the unreduced scene kept beside it, the reduced one smaller
  [ "$("$ffconform" list "$work/out/originals/$name.json")" = "$name" ] || fail "no originals/$name.json"
  [ "$(wc -c <"$f")" -lt "$(wc -c <"$work/out/originals/$name.json")" ] || fail "$f is no smaller than its original"
done
grep -q '"original": "originals/' "$work/out/fuzz.json" || fail "fuzz.json names no reduced finding's original"
grep -q '"class": "' "$work/out/fuzz.json" || fail "fuzz.json names no class"
grep -q '^FAILURE$' "$work/stdout" || fail "the last line is not FAILURE"

mkdir -p "$work/theirs"
echo keep >"$work/theirs/notes.txt"
set +e
"$ffconform" fuzz --seed 3 --count 1 --out "$work/theirs" --cache-dir "$work/cache" 2>"$work/stderr"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "exit $rc for an --out folder with a foreign file; expected 2"
[ "$(cat "$work/theirs/notes.txt")" = keep ] || fail "the foreign file was changed"
[ "$(ls "$work/theirs")" = notes.txt ] || fail "something was written into the foreign folder"
grep -q 'notes.txt' "$work/stderr" || fail "the error does not name the foreign file"

grep -Eq '"verdict": "(lighting|raster|both)"' "$work/out/fuzz.json" || fail "fuzz.json gives no finding explain's verdict"
grep -Eq '"class": "[^"]*, (lighting|raster|both)"' "$work/out/fuzz.json" || fail "no class names explain's verdict"

"$ffconform" fuzz --illegal --seed 3 --count 8 --ref mesa:llvmpipe --test shim:llvmpipe --out "$work/illegal" -q \
  >"$work/stdout" 2>&1 || { cat "$work/stdout"; fail "fuzz --illegal of 8 cases fails shim:llvmpipe against Mesa"; }
grep -q '"illegal": true' "$work/illegal/fuzz.json" || fail "--illegal's fuzz.json does not say illegal"
set +e
"$ffconform" fuzz --illegal --replay "$work/no-such.calls" --out "$work/illegal" 2>"$work/stderr"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "exit $rc for a missing --replay file; expected 2"
[ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "the missing --replay file's error is not one line"
grep -q 'no-such.calls' "$work/stderr" || fail "the error does not name the missing file"
echo "fuzz_cli_test: $findings findings saved, listed and given explain's verdict; foreign folder refused; --illegal passes"
