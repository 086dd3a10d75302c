#!/usr/bin/env bash
# `cmake --install` as a user gets it: installs this build to a fresh prefix, moves the prefix elsewhere
# (nothing may depend on where it was installed), checks that the installed binary and shim hold no path of
# this source or build tree, then configures, builds and tests tests/external_project, copied out of this
# tree, with only -DCMAKE_PREFIX_PATH=<moved prefix>: its passing suite passes, its WILL_FAIL test counts as
# passed because the run failed on a real difference, and same-named scenes in two folders are two tests.
# (The runs' workers are the installed lib/ffconform/ffconform-worker: they find the shim from there.)
# Usage: install_test.sh SOURCE_DIR BUILD_DIR VERSION
set -euo pipefail
src=$(cd "$1" && pwd -P)
build=$(cd "$2" && pwd -P)
version=$3
fail() { echo "install_test: $*" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/ffconform-install-XXXXXX")
trap 'rm -rf "$work"' EXIT
# Nothing of this tree may leak in through the environment.
unset FFCONFORM_SUITES FFCONFORM_SHIM_LIBRARY
export XDG_CACHE_HOME="$work/cache"

cmake --install "$build" --prefix "$work/installed" >"$work/install.log" || { cat "$work/install.log" >&2; fail "cmake --install failed"; }
mv "$work/installed" "$work/moved"
prefix=$work/moved

for f in bin/ffconform lib/ffconform/libOSMesa.so.8 lib/ffconform/ffconform-worker \
  lib/ffconform/libffconform_images.so share/ffconform/suites/default/directional.json \
  lib/cmake/ffconform/ffconformConfig.cmake lib/cmake/ffconform/ffconformConfigVersion.cmake \
  lib/cmake/ffconform/ffconformTargets.cmake lib/cmake/ffconform/FFConformSuite.cmake \
  share/doc/ffconform/README.md share/doc/ffconform/CHANGELOG.md share/doc/ffconform/docs/install.md \
  share/doc/ffconform/docs/stability.md share/doc/ffconform/scenes/README.md; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done
# The shim stays private: a libOSMesa.so.8 in lib/ itself would shadow Mesa's for every program on that path.
[ ! -e "$prefix/lib/libOSMesa.so.8" ] || fail "the shim is installed in lib/, where it shadows Mesa's libOSMesa.so.8"

for f in bin/ffconform lib/ffconform/libOSMesa.so.8 lib/ffconform/ffconform-worker lib/ffconform/libffconform_images.so; do
  for dir in "$src" "$build"; do
    hit=$(strings -a "$prefix/$f" | grep -F -m 1 -- "$dir" || true)
    [ -z "$hit" ] || fail "the installed $f holds the path $dir: \"$hit\""
  done
done

# The moved binary finds its suites and its shim relative to itself.
got=$("$prefix/bin/ffconform" --version)
[ "$got" = "ffconform $version" ] || fail "--version printed \"$got\"; expected \"ffconform $version\""
"$prefix/bin/ffconform" list default >"$work/list.log" 2>&1 || { cat "$work/list.log" >&2; fail "the moved binary cannot list the built-in suite default"; }
grep -q '^directional/' "$work/list.log" || fail "ffconform list default names no directional/ case"

# A binary without its tree says where it looked, and exits 2 (bad input), naming what would fix it.
mkdir -p "$work/lonely/bin" && cp "$prefix/bin/ffconform" "$work/lonely/bin/"
status=0
"$work/lonely/bin/ffconform" list default >"$work/lonely.log" 2>&1 || status=$?
[ $status -eq 2 ] && grep -qF "$work/lonely/share/ffconform/suites" "$work/lonely.log" ||
  fail "a binary without share/ffconform/suites: exit $status, \"$(cat "$work/lonely.log")\"; expected 2 and the folder it looked in"
status=0
"$work/lonely/bin/ffconform" run "$prefix/share/ffconform/suites/default/directional.json" --test shim \
  --out "$work/lonely-out" >"$work/lonely.log" 2>&1 || status=$?
[ $status -eq 2 ] && grep -qF "$work/lonely/lib/ffconform/libOSMesa.so.8" "$work/lonely.log" &&
  grep -qF FFCONFORM_SHIM_LIBRARY "$work/lonely.log" ||
  fail "a binary without lib/ffconform: exit $status, \"$(cat "$work/lonely.log")\"; expected 2, the path it looked at and FFCONFORM_SHIM_LIBRARY"

# The moved binary writes and reads image files through its own codec module, and starts without it:
# OpenImageIO's libraries are loaded only by the codec.
"$prefix/bin/ffconform" render "$prefix/share/ffconform/suites/default/directional.json" \
  --case directional/position=1:1:1:0 -o "$work/frame.png" \
  >"$work/render.log" 2>&1 || { cat "$work/render.log" >&2; fail "the moved binary cannot render a case to PNG"; }
"$prefix/bin/ffconform" diff "$work/frame.png" "$work/frame.png" >"$work/diff.log" 2>&1 ||
  { cat "$work/diff.log" >&2; fail "the moved binary cannot diff a PNG with itself"; }
! ldd "$prefix/bin/ffconform" | grep -q OpenImageIO || fail "bin/ffconform links OpenImageIO itself; only the codec module should"
status=0
"$work/lonely/bin/ffconform" diff "$work/frame.png" "$work/frame.png" >"$work/lonely.log" 2>&1 || status=$?
[ $status -ne 0 ] && grep -qF "$work/lonely/lib/ffconform/libffconform_images.so" "$work/lonely.log" &&
  grep -qF FFCONFORM_IMAGE_CODEC "$work/lonely.log" ||
  fail "a binary without its codec module: exit $status, \"$(cat "$work/lonely.log")\"; expected a failure naming the path it looked at and FFCONFORM_IMAGE_CODEC"

# The version file: same major version. 0.1 is satisfied by this 0.x; a request for the next major is refused
# naming the version found.
next_major=$(( ${version%%.*} + 1 )).0
for request in "${version%.*}" "$next_major"; do
  mkdir -p "$work/version-$request"
  printf 'cmake_minimum_required(VERSION 3.25)\nproject(v LANGUAGES NONE)\nfind_package(ffconform %s CONFIG REQUIRED)\n' \
    "$request" >"$work/version-$request/CMakeLists.txt"
  status=0
  cmake -S "$work/version-$request" -B "$work/version-$request/build" -DCMAKE_PREFIX_PATH="$prefix" \
    >"$work/version.log" 2>&1 || status=$?
  if [ "$request" = "$next_major" ]; then
    [ $status -ne 0 ] && tr '\n' ' ' <"$work/version.log" | tr -s ' ' | grep -qF "version: $version" ||
      fail "find_package(ffconform $request) against $version: exit $status; expected a refusal naming version $version"
  else
    [ $status -eq 0 ] || { cat "$work/version.log" >&2; fail "find_package(ffconform $request) refused version $version"; }
  fi
done

cp -R "$src/tests/external_project" "$work/external"
ext=$work/external-build
cmake -S "$work/external" -B "$ext" -DCMAKE_PREFIX_PATH="$prefix" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "the external project does not configure against the moved prefix"; }
cmake --build "$ext" >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; fail "the external project does not build"; }
status=0
ctest --test-dir "$ext" -L external --output-junit "$work/junit.xml" >"$work/ctest.log" 2>&1 || status=$?
[ $status -eq 0 ] || { cat "$work/ctest.log" >&2; fail "the external project's ctest -L external exited $status"; }

# Exactly these three tests, each passed (CTest reports a WILL_FAIL test that failed as passed).
tests=$(grep -o '<testcase name="[^"]*"' "$work/junit.xml" | sed 's/<testcase name="//; s/"$//' | sort | tr '\n' ' ')
[ "$tests" = "drivers/sphere exact/directional/sphere exact/point/sphere " ] ||
  fail "the JUnit file names the tests \"$tests\"; expected drivers/sphere, exact/directional/sphere, exact/point/sphere"
for t in drivers/sphere exact/directional/sphere exact/point/sphere; do
  grep -q "<testcase name=\"$t\"[^>]*status=\"run\"" "$work/junit.xml" || fail "$t did not pass: $(grep "name=\"$t\"" "$work/junit.xml")"
done
# The expected failure failed for the reason it names: pixels differed (exit 1), not a crash or bad input.
report=$ext/ffconform-reports/drivers/sphere/report.json
[ -f "$report" ] || fail "drivers/sphere wrote no $report"
grep -Eq '"failed": [1-9]' "$report" || fail "drivers/sphere's report has no failed case: llvmpipe and softpipe no longer differ on it"
grep -Eq '"crashed": 0' "$report" && grep -Eq '"errors": 0' "$report" || fail "drivers/sphere failed by a crash or an error, not by a difference"
for t in directional point; do
  [ -f "$ext/ffconform-reports/exact/$t/sphere/report.json" ] || fail "exact/$t/sphere wrote no report of its own"
done
# The shim the runs used is the moved prefix's own.
grep -qF "\"library\": \"$prefix/lib/ffconform/libOSMesa.so.8" "$ext/ffconform-reports/exact/point/sphere/report.json" ||
  fail "exact/point/sphere's test backend is not $prefix/lib/ffconform/libOSMesa.so.8: $(grep -o '"library": "[^"]*"' "$ext/ffconform-reports/exact/point/sphere/report.json" | tr '\n' ' ')"
echo "install_test: installed, moved, no build paths; the external project ran $tests"
