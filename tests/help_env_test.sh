#!/usr/bin/env bash
# `ffconform --help` names every environment variable the binary reads: each getenv("NAME") in app/, core/,
# evaluate/ and reference/, and the shard variables read through a table (TEST_/GTEST_..._TOTAL_SHARDS,
# ..._SHARD_INDEX, ..._SHARD_STATUS_FILE).
# HOME and TERM are the system's own (the cache default says ~/.cache).
# Usage: help_env_test.sh SOURCE_DIR FFCONFORM
set -euo pipefail
src=$1
ffconform=$2
help=$("$ffconform" --help)
names=$( (grep -rhoE 'getenv\("[A-Z0-9_]+"\)' "$src/app" "$src/core" "$src/evaluate" "$src/reference" | sed -E 's/getenv\("(.*)"\)/\1/'
          grep -rhoE '"[A-Z]+_(TOTAL_SHARDS|SHARD_INDEX|SHARD_STATUS_FILE)"' "$src/app" | tr -d '"') | sort -u | grep -vxE 'HOME|TERM')
[ -n "$names" ] || { echo "help_env_test: found no getenv calls under $src; the test is broken" >&2; exit 1; }
missing=""
for name in $names; do
  grep -qF -- "$name" <<<"$help" || missing="$missing $name"
done
[ -z "$missing" ] || { echo "help_env_test: ffconform --help does not name:$missing" >&2; exit 1; }
echo "help_env_test: --help names" $names
