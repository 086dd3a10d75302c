#!/usr/bin/env bash
# The README's quick start: exactly two commands; .ci/run runs the second verbatim (on a fresh clone, which
# is what proves that the committed tree builds from nothing); the first is run here as written, in this
# source tree, on its release build (which the release workflow has just built, so its build step is
# quick): it must end with a real comparison of the default suite (a summary on the terminal, report.json and
# junit.xml written). The report goes to a folder of the test's own (TEST_UNDECLARED_OUTPUTS_DIR, which `run`
# takes as its default --out), so nothing of a developer's ./ffconform-out is touched.
# Usage: readme_quickstart.sh SOURCE_DIR
set -euo pipefail
src=$1
fail() { echo "readme_quickstart: $*" >&2; exit 1; }

commands=$(awk '/^## Quick start/{q=1; next} q && /^```/{if (inblock) exit; inblock=1; next} inblock' "$src/README.md")
count=$(printf '%s\n' "$commands" | grep -c . || true)
[ "$count" -eq 2 ] || fail "the README's quick start has $count commands; expected exactly 2"
first=$(printf '%s\n' "$commands" | sed -n 1p)
second=$(printf '%s\n' "$commands" | sed -n 2p)
grep -qxF -- "$second" "$src/.ci/run" || fail ".ci/run does not run the README's second command verbatim: $second"

work=$(mktemp -d "${TMPDIR:-/tmp}/ffconform-quickstart-XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir "$work/out"
cd "$src"
log="$work/first-command.log"
if ! TEST_UNDECLARED_OUTPUTS_DIR="$work/out" bash -c "$first" >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  fail "the README's first command failed: $first"
fi
grep -Eq '^ffconform: mesa:llvmpipe vs [a-z:]+: [0-9]+ cases: ' "$log" || { tail -n 30 "$log" >&2; fail "no summary line"; }
report=$(find "$work/out" -name report.json | head -n 1)
[ -n "$report" ] || fail "the first command wrote no report.json"
# summary.cases is the only "cases" key with a number (the other is the array of cases).
cases=$(grep -oE '"cases": [0-9]+' "$report" | head -n 1 | grep -oE '[0-9]+$' || echo 0)
[ "$cases" -ge 20 ] || fail "the default suite ran $cases cases; expected at least 20"
grep -q '<testsuites name="ffconform"' "$(dirname "$report")/junit.xml" || fail "no junit.xml"
echo "readme_quickstart: the first command compared $cases cases; the second is in .ci/run"
