#!/usr/bin/env bash
# CI's fuzz stage (.ci/run; docs/fuzzing.md): builds the three libFuzzer targets with the fuzz preset (clang 14,
# ASan+UBSan; only the libraries they link), then runs all three at once from their seed corpora, each a fixed
# number of inputs from a fixed seed (about a minute in all on 2 cores): the same amount of work on every machine,
# whatever its speed, drawn from the same seed, so that what CI finds a run here most likely finds too. Not bit for
# bit: two runs here of the same build ended with coverage 1 % apart (scene cov 5609 and 5643, gl 8447 and 8519;
# image the same), nondeterminism inside the targets or libFuzzer. Fuzzing to discover is a longer session's job (docs/fuzzing.md, "Runs so far"). FFCONFORM_FUZZ_SEED and
# FFCONFORM_FUZZ_RUNS_SCALE (a percentage, default 100) change them; FFCONFORM_FUZZ_SECONDS (default 300) only
# bounds a run that is slower than expected. A finding (crash, sanitizer report, broken invariant,
# timeout, out of memory) fails the stage; its input stays in build-fuzz/ci/<target>/findings/, and the log
# names it and the command that replays it.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${FFCONFORM_FUZZ_SECONDS:-300}
seed=${FFCONFORM_FUZZ_SEED:-1}
scale=${FFCONFORM_FUZZ_RUNS_SCALE:-100}
# Inputs per target: about what each ran in 60 s of CI's stage at -O0 (scene 26,726, image 166, gl 6,226).
declare -A runs=([scene]=$((20000 * scale / 100)) [image]=$((150 * scale / 100)) [gl]=$((5000 * scale / 100)))
# Unoptimised here (the preset's -O1 is for fuzzing sessions): clang 14 took 87 s of CPU to compile
# shim/raster/src/rs_llvmpipe.cpp at -O1 with the fuzz instrumentation and 10 s at -O0, and this stage is a
# minute of fuzzing after a build of some 40 files; the targets run slower, and still cover their seeds.
cmake --preset fuzz -DCMAKE_C_FLAGS_DEBUG="-O0 -gline-tables-only" -DCMAKE_CXX_FLAGS_DEBUG="-O0 -gline-tables-only" >/dev/null
cmake --build --preset fuzz
symbolizer=/usr/lib/llvm-14/bin/llvm-symbolizer
[ -x "$symbolizer" ] && export ASAN_SYMBOLIZER_PATH="$symbolizer" UBSAN_SYMBOLIZER_PATH="$symbolizer"
export UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# Leaks inside the system's OpenImageIO are not findings of ours (the file says which).
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
out=build-fuzz/ci
rm -rf "$out"
pids=()
for target in scene image gl; do
  mkdir -p "$out/$target/corpus" "$out/$target/findings"
  # fuzz_image's timeout is a minute: OpenEXR allocates whatever attribute size an EXR header claims (2 GB),
  # which under ASan took 3.5 s of CPU, and over 25 s of wall time on a loaded machine (docs/fuzzing.md).
  timeout=25
  [ "$target" = image ] && timeout=60
  args=(-seed="$seed" -runs="${runs[$target]}" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=4096
        -print_final_stats=1
        -artifact_prefix="$out/$target/findings/")
  [ "$target" = scene ] && args+=(-dict=tests/fuzz/scene.dict)
  # The first folder receives what the run finds new; the seeds in the repo are only read.
  build-fuzz/tests/fuzz/fuzz_$target "${args[@]}" "$out/$target/corpus" "tests/fuzz/corpus/$target" \
    >"$out/$target.log" 2>&1 &
  pids+=($!)
done
failed=0
i=0
for target in scene image gl; do
  status=0
  wait "${pids[$i]}" || status=$?
  i=$((i + 1))
  stats=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$out/$target.log" | tail -1 || true)
  execs=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$out/$target.log" | grep -oE '[0-9]+$' || echo '?')
  echo "fuzz: $target: exit $status, ${execs} runs; ${stats:-no DONE line}"
  if [ "$status" -ne 0 ]; then
    failed=1
    tail -40 "$out/$target.log"
    for finding in "$out/$target/findings"/*; do
      [ -e "$finding" ] || continue
      echo "fuzz: $target: finding $finding; replay it with build-fuzz/tests/fuzz/fuzz_$target $finding," \
           "and once fixed, keep it as tests/fuzz/regressions/$target/<what it found>"
    done
  fi
done
exit "$failed"
