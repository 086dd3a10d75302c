#!/usr/bin/env bash
# Every junit.xml below FOLDER written after STAMP validates against tests/junit.xsd (the rules of the Jenkins
# xUnit plugin's JUnit schema, in our words), as report_schema/suites checks their report.json files.
# Usage: validate_junit.sh XSD STAMP FOLDER. Exit 0 all valid (at least one found), 1 otherwise, 2 usage.
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: validate_junit.sh XSD STAMP FOLDER" >&2; exit 2; }
xsd=$1 stamp=$2 folder=$3
command -v xmllint >/dev/null || { echo "validate_junit.sh: xmllint is missing (Debian: libxml2-utils)" >&2; exit 2; }
mapfile -t files < <(find "$folder" -name junit.xml -newer "$stamp" | sort)
[ ${#files[@]} -gt 0 ] || { echo "validate_junit.sh: no junit.xml below $folder newer than $stamp" >&2; exit 1; }
invalid=0
for f in "${files[@]}"; do
  xmllint --noout --schema "$xsd" "$f" 2>/dev/null || { xmllint --noout --schema "$xsd" "$f" 2>&1 | head -n 3; invalid=$((invalid + 1)); }
done
echo "validate_junit.sh: ${#files[@]} junit.xml files, $invalid invalid"
[ $invalid -eq 0 ]
