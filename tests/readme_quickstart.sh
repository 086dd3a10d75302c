#!/usr/bin/env bash
# The README's quick start, checked from a fresh clone: exactly two commands; .ci/run runs the second
# verbatim; the first, run in a fresh clone of the committed tree, builds and ends with a real comparison
# of the default suite (a summary on the terminal, report.json and junit.xml written).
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
git clone --quiet "$src" "$work/clone" || fail "cannot clone $src"
cd "$work/clone"
export XDG_CACHE_HOME="$work/cache"
log="$work/first-command.log"
if ! bash -c "$first" >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  fail "the README's first command failed: $first"
fi
grep -Eq '^ffconform: mesa:llvmpipe vs [a-z:]+: [0-9]+ cases: ' "$log" || { tail -n 30 "$log" >&2; fail "no summary line"; }
# summary.cases is the only "cases" key with a number (the other is the array of cases).
cases=$(grep -oE '"cases": [0-9]+' ffconform-out/report.json | head -n 1 | grep -oE '[0-9]+$' || echo 0)
[ "$cases" -ge 20 ] || fail "the default suite ran $cases cases; expected at least 20"
grep -q '<testsuites name="ffconform"' ffconform-out/junit.xml || fail "no junit.xml"
echo "readme_quickstart: the first command compared $cases cases; the second is in .ci/run"
