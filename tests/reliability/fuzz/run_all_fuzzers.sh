#!/usr/bin/env bash
# The long form of the fuzz suite (issue 16 asks for at least 1 000 000 executions per target):
# every fuzz target of this directory — one per seeds/ folder — one after another for EXECUTIONS
# executions each through run_fuzzer.sh, then a table of the runs. Fails when any run failed; the
# others still run, and each failure's input and log stay in BUILD_DIR/tests/reliability/fuzz/artifacts/.
#   run_all_fuzzers.sh BUILD_DIR EXECUTIONS
set -euo pipefail
build=$1 executions=$2
here=$(cd "$(dirname "$0")" && pwd)
binaries=$build/tests/reliability/fuzz

rows=()
failed=0
for seeds in "$here"/seeds/*/; do
  name=$(basename "$seeds")
  echo "== $name: $executions executions"
  output=$("$here/run_fuzzer.sh" "$binaries/$name" --runs "$executions" 2>&1) || failed=1
  echo "$output"
  summary=$(grep '^fuzz-result ' <<<"$output" || true)
  rows+=("${summary:-fuzz-result $name executions=0 seconds=0 corpus=0 outcome=not-run}")
done

# fuzz-result NAME executions=N seconds=S corpus=C outcome=O → one row of the table.
printf '\n%-32s %12s %9s %9s %8s  %s\n' target executions seconds exec/s corpus outcome
for row in "${rows[@]}"; do
  read -r _ name fields <<<"$row"
  declare -A value=()
  for field in $fields; do value[${field%%=*}]=${field#*=}; done
  rate=$(awk -v n="${value[executions]}" -v s="${value[seconds]}" 'BEGIN { printf "%d", (s > 0 ? n / s : 0) }')
  printf '%-32s %12s %9s %9s %8s  %s\n' "$name" "${value[executions]}" "${value[seconds]}" "$rate" \
    "${value[corpus]}" "${value[outcome]}"
done
exit "$failed"
