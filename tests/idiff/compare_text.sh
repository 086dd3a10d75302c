#!/usr/bin/env bash
# `ffconform diff` against OpenImageIO's idiff: for every pair and option set below, ffconform diff's standard output
# and exit code must be idiff's. idiff's answers are recorded in tests/idiff/idiff-answers.txt (made by this script
# with --record from the idiff named in the file's first line; the pairs, made by oiiotool, are in tests/idiff/pairs),
# because each idiff, oiiotool and ffconform process spends about 0.4 s of CPU loading OpenImageIO's libraries, and
# running both tools on every check took 92 s of CI's release workflow. test_compare holds idiff_main (what `ffconform
# diff` prints, line for line) to every recorded answer in process; here every eighth check runs the CLI and the
# installed idiff, each failing where it no longer answers as recorded (a new OpenImageIO: rerun --record and review
# the diff), and every check must be recorded. Where -o is given, ffconform's difference image must equal the one the
# installed idiff writes (compared by idiff -fail 0), and the usage errors' exit codes come from the CLI.
# usage: compare_text.sh FFCONFORM WORKDIR [--record]
# exit: 0 identical everywhere, 1 a difference (each one printed), 77 idiff/oiiotool missing (CTest SKIP), 2 usage.
set -u
if [ $# -lt 2 ] || [ $# -gt 3 ] || { [ $# -eq 3 ] && [ "$3" != --record ]; }; then
  echo "usage: compare_text.sh FFCONFORM WORKDIR [--record]" >&2
  exit 2
fi
ff=$(realpath "$1" 2>/dev/null)
if [ ! -x "$ff" ]; then
  echo "compare_text.sh: \"$1\" is not an executable ffconform; expected the built binary" >&2
  exit 2
fi
dir=$2
record=${3:+yes}
here=$(cd "$(dirname "$0")" && pwd)
answers_file=$here/idiff-answers.txt
for tool in idiff oiiotool; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIPPED: $tool is not on PATH; this test compares ffconform diff with OpenImageIO's idiff (Debian: apt-get install openimageio-tools)"
    exit 77
  fi
done
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 2

if [ -n "$record" ]; then
  # The pairs, generated with oiiotool (part of the same package as idiff). 4x4 unless said otherwise.
  gen() { oiiotool "$@" || { echo "compare_text.sh: oiiotool $* failed" >&2; exit 2; }; }
  grey='--pattern constant:color=0.5,0.5,0.5,1 4x4 4'
  gen $grey -d uint8 -o base.png
  gen $grey -d uint8 -o same.png
  gen base.png --box:color=0.51,0.5,0.5,1 1,1,1,1 -d uint8 -o two_lsb.png           # one pixel, R + 2 LSB
  gen base.png --box:color=0.504,0.5,0.5,1 2,0,2,0 -d uint8 -o one_lsb.png          # one pixel, R + 1 LSB
  gen base.png --box:color=0.51,0.5,0.5,1 0,0,1,1 -d uint8 -o four.png              # four pixels, 2 LSB
  gen base.png --box:color=0.9,0.5,0.5,1 3,3,3,3 -d uint8 -o huge.png               # one pixel, R + 0.4
  gen --pattern checker:color1=0,0,0,1:color2=1,1,1,1:width=1:height=1 4x4 4 -d uint8 -o checker.png
  gen --pattern constant:color=0.5,0.5,0.5,1 5x4 4 -d uint8 -o wide.png             # another size
  gen --pattern constant:color=0.5,0.5,0.5 4x4 3 -d uint8 -o rgb.png                # three channels
  gen --pattern constant:color=0.5,0.5,0.5,1 4x4 4 -d float -o fa.exr
  gen fa.exr --box:color=0.6,0.5,0.5,1 1,1,1,1 -d float -o fb.exr                   # float, peak 1
  gen fa.exr --box:color=4,0.5,0.5,1 1,1,1,1 -d float -o fbig.exr                   # float, peak 4
  gen --pattern constant:color=-4,0.5,0.5,1 4x4 4 -d float -o fneg.exr              # float, peak |-4|
  gen --pattern constant:color=0.5,0.5,0.5,3 4x4 4 -d float -o falpha3.exr          # float, peak in alpha
  gen --pattern constant:color=0.2,0.2,0.2,0.2 4x4 4 -d float -o fsmall.exr
  gen --pattern constant:color=0.25,0.2,0.2,0.2 4x4 4 -d float -o fsmall2.exr        # float, all under 1
  gen --pattern constant:color=3,0.5,0.5,1 4x4 4 -d half -o h3.exr                  # half float
  echo "hello" > not_an_image.png
  rm -rf "$here/pairs" && mkdir -p "$here/pairs" && cp -- *.png *.exr "$here/pairs/" || exit 2
  {
    echo "# idiff's answers for tests/idiff/compare_text.sh, recorded by it with --record from idiff $(idiff --version 2>&1 | head -1)"
    echo "# ('> ARGS': one check; then 'exit N' and its standard output, each line after '| ')"
  } > answers.new
else
  cp -- "$here"/pairs/* . || exit 2
  echo "hello" > not_an_image.png
  declare -A answer
  key=
  while IFS= read -r line; do
    case $line in
      '#'*) ;;
      '> '*) key=${line#> }; answer[$key]= ;;
      *) answer[$key]+="$line"$'\n' ;;
    esac
  done < "$answers_file"
fi

failures=0
checks=0
# The answer as recorded: "exit N", then each line of standard output after "| ".
answer_of() { # EXIT OUTPUT
  printf 'exit %s\n' "$1"
  [ -n "$2" ] && printf '%s\n' "$2" | sed 's/^/| /'
}
check() { # options... A B
  local key="$*" expected ff_out ff_rc idiff_out idiff_rc got
  checks=$((checks + 1))
  if [ -n "$record" ]; then
    idiff_out=$(idiff "$@" 2>/dev/null); idiff_rc=$?
    { echo "> $key"; answer_of "$idiff_rc" "$idiff_out"; } >> answers.new
    return
  fi
  if [ -z "${answer[$key]+set}" ]; then
    failures=$((failures + 1))
    echo "NOT RECORDED: diff $key (add the check with compare_text.sh FFCONFORM DIR --record)"
    return
  fi
  expected=${answer[$key]}
  [ $((checks % 8)) -eq 1 ] || return 0 # the others: test_compare, in process
  ff_out=$("$ff" diff "$@" 2>/dev/null); ff_rc=$?
  got=$(answer_of "$ff_rc" "$ff_out")$'\n'
  if [ "$got" != "$expected" ]; then
    failures=$((failures + 1))
    echo "DIFFERENT: diff $key"
    echo "  idiff (recorded):"; printf '%s' "$expected" | sed 's/^/    /'
    echo "  ffconform diff:"; printf '%s' "$got" | sed 's/^/    /'
  fi
  idiff_out=$(idiff "$@" 2>/dev/null); idiff_rc=$?
  got=$(answer_of "$idiff_rc" "$idiff_out")$'\n'
  if [ "$got" != "$expected" ]; then
    failures=$((failures + 1))
    echo "IDIFF CHANGED: the installed idiff answers diff $key otherwise than recorded; rerun with --record and review"
    printf '%s' "$got" | sed 's/^/    /'
  fi
}
check_output() { # EXT options... A B: both tools write -o, the images must be equal
  local ext=$1; shift
  [ -n "$record" ] && return
  idiff -o "idiff-out.$ext" "$@" >/dev/null 2>&1
  "$ff" diff -o "ff-out.$ext" "$@" >/dev/null 2>&1
  if [ ! -f "idiff-out.$ext" ] || [ ! -f "ff-out.$ext" ] || ! idiff -fail 0 -warn 0 "idiff-out.$ext" "ff-out.$ext" >/dev/null 2>&1; then
    failures=$((failures + 1))
    echo "DIFFERENT -o images: diff -o X.$ext $*"
    idiff -fail 0 -warn 0 "idiff-out.$ext" "ff-out.$ext" 2>&1 | sed 's/^/    | /'
  fi
  rm -f "idiff-out.$ext" "ff-out.$ext"
}
# On bad usage idiff prints its own help text on standard output; ffconform prints one line naming the
# mistake on standard error (docs/diff.md, "Differences"), so here only the exit code must be the same.
check_rc() {
  local key="rc $*" ff_rc idiff_rc
  if [ -n "$record" ]; then
    idiff "$@" >/dev/null 2>&1; idiff_rc=$?
    { echo "> $key"; echo "exit $idiff_rc"; } >> answers.new
    return
  fi
  "$ff" diff "$@" >/dev/null 2>&1; ff_rc=$?
  if [ "${answer[$key]-}" != "exit $ff_rc"$'\n' ]; then
    failures=$((failures + 1))
    echo "DIFFERENT exit codes: diff $*: idiff ${answer[$key]:-(not recorded)}, ffconform diff $ff_rc"
  fi
}

# Equal images, in every verbosity.
check base.png same.png
check -v base.png same.png
check -q base.png same.png
check -a base.png same.png
check -a -v base.png same.png
check -v -fail 0 -warn 0 base.png same.png
# 1- and 2-LSB differences around the thresholds.
check base.png one_lsb.png
check base.png two_lsb.png
check two_lsb.png base.png
check -fail 0.004 base.png one_lsb.png
check -fail 0.00392 base.png one_lsb.png
check -fail 0.004 base.png two_lsb.png
check -v -fail 0.004 base.png one_lsb.png
check -v -fail 0.01 -warn 0.004 base.png two_lsb.png
check -fail 1e-3 base.png two_lsb.png
check -fail 0.123456789 -warn 0.000123456789 base.png two_lsb.png
check -warn 2 -fail 3 base.png two_lsb.png
check --fail 0.5 base.png two_lsb.png
# Percentages, hard limits, allowed failures.
check -failpercent 10 base.png two_lsb.png
check -failpercent 6.25 base.png two_lsb.png
check -failpercent 6.24 base.png two_lsb.png
check -failpercent 10 -warnpercent 10 base.png two_lsb.png
check -failpercent 50 -hardfail 0.35 base.png huge.png
check -fail 0.5 -hardfail 0.1 base.png huge.png
check -failpercent 50 -warnpercent 50 -hardwarn 0.1 base.png huge.png
check -allowfailures 1 base.png two_lsb.png
check -allowfailures 1 base.png four.png
check -allowfailures 4 base.png four.png
check -allowfailures 5 -hardfail 0.1 base.png huge.png
check -warn 0.5 base.png huge.png
check -fail 0.5 -warn 0.01 base.png huge.png
check -failrelative 0.56 base.png huge.png
check -failrelative 0.58 base.png huge.png
check -warnrelative 0.5 -failpercent 50 base.png huge.png
check -q base.png huge.png
check -q -failpercent 10 base.png two_lsb.png
check -a base.png huge.png
# Large differences.
check base.png huge.png
check huge.png base.png
check base.png checker.png
check -v -failpercent 100 base.png checker.png
# Different sizes and channel counts.
check base.png wide.png
check wide.png base.png
check -a base.png wide.png
check base.png rgb.png
check rgb.png base.png
check -failpercent 100 rgb.png base.png
# Float inputs: PSNR against the images' peak value.
check fa.exr fb.exr
check fb.exr fa.exr
check fa.exr fbig.exr
check fbig.exr fa.exr
check fa.exr fneg.exr
check fa.exr falpha3.exr
check fsmall.exr fsmall2.exr
check fa.exr h3.exr
check base.png fbig.exr
check base.png fa.exr
check -v fa.exr fa.exr
check -fail 0.2 -warn 0.05 fa.exr fb.exr
# Difference images: same text, and equal images.
check -o d.png base.png huge.png
check -o d.exr -abs -scale 2 base.png huge.png
check -od -o d2.png base.png same.png
check -scale 4 base.png huge.png
check -abs base.png huge.png
check_output png base.png huge.png
check_output png huge.png base.png
check_output png -abs base.png huge.png
check_output exr base.png huge.png
check_output exr -abs -scale 2 huge.png base.png
check_output exr fa.exr fbig.exr
check_output exr base.png wide.png
# Unreadable files and usage errors (text on standard output only: idiff writes its errors to standard error).
check base.png no_such_file.png
check no_such_file.png base.png
check base.png not_an_image.png
check base.png no_such_file.png -v
check_rc -zzz base.png same.png
check_rc base.png
check_rc base.png same.png huge.png
check_rc base.png same.png -fail
check_rc --help


if [ -n "$record" ]; then
  mv answers.new "$answers_file" || exit 2
  echo "compare_text.sh: recorded $checks answers of idiff $(idiff --version 2>&1 | head -1) in $answers_file"
  exit 0
fi
if [ "$failures" -ne 0 ]; then
  echo "compare_text.sh: $failures comparison(s) differ between idiff and ffconform diff"
  exit 1
fi
echo "compare_text.sh: every check recorded ($checks); ffconform diff and the installed idiff printed the recorded text, with its exit code, on every eighth, and -o wrote idiff's images"
