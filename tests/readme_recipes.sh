#!/usr/bin/env bash
# The README's recipes, run as written. Under "## Recipes", every ```sh block must follow a marker line:
#   <!-- recipe: exit N -->                              run it; it must exit N
#   <!-- recipe: exit N; placeholder TEXT = NAME -->     the same, TEXT replaced by NAME's value (given below);
#                                                        more "; placeholder TEXT = NAME" may follow, applied in order
#   <!-- recipe: not yet runnable (why) -->              skipped, and listed as skipped
# A ```text block right after a ```sh block (blank lines between at most) is what the commands print: each of its
# lines must appear in their output (stdout and stderr together), in any order. A line that is only "..." stands
# for lines left out; "..." inside a line stands for text left out there (the pieces around it must appear in
# that order in one line). Placeholders are replaced in the expected lines too.
# The blocks of one recipe (one ### heading) run in order, each in its own bash -e, in one fresh folder, with the
# built ffconform first on PATH.
# Usage: readme_recipes.sh SOURCE_DIR FFCONFORM_DIR [NAME=VALUE...]   (the values placeholders may name)
# Always defined: SOURCE_DIR (the source tree) and INSTALL_PREFIX (a folder in this test's temporary folder that
# does not exist yet, for a recipe that installs). BUILD_DIR=DIR (the build tree) also defines FFCONFORM_PREFIX: DIR
# installed once (cmake --install) into this test's temporary folder, for the recipes that use the CMake package.
set -euo pipefail
src=$1
ffconform_dir=$2
shift 2
fail() { echo "readme_recipes: $*" >&2; exit 1; }
declare -A values=()
for pair in "$@"; do
  [[ $pair == *=* ]] || fail "argument \"$pair\" is not NAME=VALUE"
  values[${pair%%=*}]=${pair#*=}
done
[ -x "$ffconform_dir/ffconform" ] || fail "no ffconform in $ffconform_dir"

work=$(mktemp -d "${TMPDIR:-/tmp}/ffconform-recipes-XXXXXX")
trap 'rm -rf "$work"' EXIT

values[SOURCE_DIR]=$(cd "$src" && pwd)
values[INSTALL_PREFIX]=$work/install-prefix
if [ -n "${values[BUILD_DIR]+set}" ] && [ -z "${values[FFCONFORM_PREFIX]+set}" ]; then
  cmake --install "${values[BUILD_DIR]}" --prefix "$work/prefix" >"$work/install.log" 2>&1 ||
    { cat "$work/install.log" >&2; fail "cmake --install ${values[BUILD_DIR]} failed"; }
  values[FFCONFORM_PREFIX]=$work/prefix
fi

# Split the recipes into blocks: $work/blocks/NNN.{recipe,marker,sh,expect}.
mkdir -p "$work/blocks"
awk -v out="$work/blocks" '
  function fname(ext) { return sprintf("%s/%03d.%s", out, n, ext) }
  /^## / { in_recipes = ($0 == "## Recipes"); state = ""; next }
  !in_recipes { next }
  state == "sh" { if ($0 ~ /^```/) { state = "after"; close(fname("sh")); next } print > fname("sh"); next }
  state == "text" { if ($0 ~ /^```/) { state = ""; close(fname("expect")); next } print > fname("expect"); next }
  /^### / { recipe = substr($0, 5); marker = ""; state = ""; next }
  /^<!-- recipe: .* -->$/ { marker = $0; sub(/^<!-- recipe: /, "", marker); sub(/ -->$/, "", marker); next }
  /^```sh$/ {
    ++n; state = "sh"
    if (recipe == "") { print "a ```sh block before the first ### recipe heading" > "/dev/stderr"; bad = 1 }
    if (marker == "") marker = "(no marker)"
    print recipe > fname("recipe"); close(fname("recipe"))
    print marker > fname("marker"); close(fname("marker"))
    printf "" > fname("sh"); printf "" > fname("expect"); close(fname("expect"))
    marker = ""; next
  }
  state == "after" && /^```text$/ { state = "text"; next }
  state == "after" && /^$/ { next }
  { state = "" }
  END { if (!n) { print "no ```sh block under ## Recipes" > "/dev/stderr"; bad = 1 } exit bad }
' "$src/README.md" || fail "cannot read the recipes of $src/README.md"

# Does the output hold this expected line? Exact whole line, or the "..."-separated pieces in order in one line.
holds() { # expected-line log
  local want=$1 log=$2
  if [[ $want != *...* ]]; then
    grep -qxF -- "$want" "$log"
    return
  fi
  WANT=$want awk 'BEGIN { n = split(ENVIRON["WANT"], piece, /\.\.\./) }
    { rest = $0; ok = 1
      for (i = 1; i <= n; ++i) {
        if (piece[i] == "") continue
        at = index(rest, piece[i]); if (!at) { ok = 0; break }
        rest = substr(rest, at + length(piece[i]))
      }
      if (ok) { found = 1; exit } }
    END { exit !found }' "$log"
}

PATH="$ffconform_dir:$PATH"
export PATH
ran=0 skipped=0 failed=0
previous_recipe=""
t0=$SECONDS
for sh_file in "$work"/blocks/*.sh; do
  base=${sh_file%.sh}
  recipe=$(cat "$base.recipe")
  marker=$(cat "$base.marker")
  block="\"$recipe\", block $(basename "$base")"
  if [ "$recipe" != "$previous_recipe" ]; then
    dir="$work/run/$(basename "$base")"
    mkdir -p "$dir"
    previous_recipe=$recipe
  fi
  if [[ $marker == "not yet runnable"* ]]; then
    echo "skipped: $block: $marker"
    skipped=$((skipped + 1))
    continue
  fi
  bad_marker="$block: the marker \"$marker\" is none of \"exit N\", \"exit N; placeholder TEXT = NAME[; placeholder ...]\", \"not yet runnable (why)\""
  [[ $marker =~ ^exit\ ([0-9]+)(\;\ placeholder\ .+)?$ ]] || fail "$bad_marker"
  want_status=${BASH_REMATCH[1]}
  placeholders=${BASH_REMATCH[2]}
  script=$(cat "$sh_file")
  expect=$(cat "$base.expect")
  while [ -n "$placeholders" ]; do
    placeholders=${placeholders#; placeholder }
    one=${placeholders%%; placeholder *}
    placeholders=${placeholders:${#one}}
    [[ $one =~ ^(.+)\ =\ ([A-Za-z_]+)$ ]] || fail "$bad_marker"
    text=${BASH_REMATCH[1]} name=${BASH_REMATCH[2]}
    [ -n "${values[$name]+set}" ] || fail "$block: placeholder value $name was not given to the test"
    [[ $script == *"$text"* ]] || fail "$block: the placeholder \"$text\" is not in its commands"
    script=${script//"$text"/${values[$name]}}
    expect=${expect//"$text"/${values[$name]}}
  done
  log="$base.log"
  status=0 started=$SECONDS
  (cd "$dir" && bash -e -o pipefail -c "$script") >"$log" 2>&1 || status=$?
  problems="" checked=0
  [ "$status" -eq "$want_status" ] || problems+="  exit status $status; the README says $want_status"$'\n'
  while IFS= read -r line; do
    [ -z "$line" ] || [ "$line" = "..." ] && continue
    checked=$((checked + 1))
    holds "$line" "$log" || problems+="  no output line matches: $line"$'\n'
  done <<<"$expect"
  if [ -n "$problems" ]; then
    echo "FAILED: $block (exit $want_status):"
    printf '%s' "$problems"
    echo "  its commands:"; sed 's/^/    /' <<<"$script"
    echo "  their output (last 30 lines):"; tail -n 30 "$log" | sed 's/^/    /'
    failed=$((failed + 1))
  else
    echo "ran: $block (exit $status, $checked output lines found, $((SECONDS - started)) s)"
    ran=$((ran + 1))
  fi
done
echo "readme_recipes: $ran blocks ran as the README says, $failed failed, $skipped skipped (not yet runnable) in $((SECONDS - t0)) s"
[ "$failed" -eq 0 ] || exit 1
[ "$ran" -gt 0 ] || fail "no recipe block ran"
