#!/usr/bin/env bash
# Runs one fuzz target of this directory from its seeds and judges the run (issue 16):
#   run_fuzzer.sh FUZZER --seconds N    for N seconds (ctest: 30)
#   run_fuzzer.sh FUZZER --runs N       for N executions (run_all_fuzzers.sh: 1 000 000)
# The seeds are seeds/<name of FUZZER>/ and stay untouched: inputs the run finds go to a scratch
# corpus. dictionaries/<name>.dict is used when there is one. The run fails on a crash or a broken
# property (the target aborts), a sanitizer report (address, undefined behaviour, leak), an input
# taking over 5 s (-timeout) and memory beyond 2 GiB (-rss_limit_mb); the input that did it is kept
# in artifacts/<name>/ beside FUZZER, with the log. The last line is the summary run_all_fuzzers.sh reads:
#   fuzz-result NAME executions=N seconds=S corpus=C outcome=passed|crash|undefined-behaviour|...
# The Sphero codec's run_codec_fuzzer.sh predates this runner and checks the same; it can move here
# once its seeds are files under seeds/.
set -euo pipefail
fuzzer=$1 mode=$2 amount=$3
here=$(cd "$(dirname "$0")" && pwd)
name=$(basename "$fuzzer")
seeds=$here/seeds/$name
[[ -x $fuzzer ]] || { echo "run_fuzzer.sh: $fuzzer is not an executable fuzz target" >&2; exit 2; }
[[ -d $seeds ]] || { echo "run_fuzzer.sh: no seeds in $seeds" >&2; exit 2; }
case $mode in
  --seconds) limits=(-max_total_time="$amount") ;;
  --runs) limits=(-runs="$amount") ;;
  *) echo "usage: run_fuzzer.sh FUZZER --seconds N | --runs N" >&2; exit 2 ;;
esac
dictionary=()
[[ -f $here/dictionaries/$name.dict ]] && dictionary=(-dict="$here/dictionaries/$name.dict")
artifacts=$(dirname "$fuzzer")/artifacts/$name
mkdir -p "$artifacts"
corpus=$(mktemp -d)
log=$corpus.log
trap 'rm -rf "$corpus" "$log"' EXIT

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
start=$(date +%s%N)
status=0
"$fuzzer" "${limits[@]}" "${dictionary[@]}" -timeout=5 -rss_limit_mb=2048 -seed=1 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "$corpus" "$seeds" >"$log" 2>&1 || status=$?
tenths=$((($(date +%s%N) - start) / 100000000))

executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
corpus_size=$(grep -o 'corp: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
# The first report in this order names the failure: each later one can follow an earlier one.
classify() {
  local pattern outcome
  while read -r outcome pattern; do
    grep -qF -- "$pattern" "$log" && { echo "$outcome"; return; }
  done <<'TABLE'
timeout ERROR: libFuzzer: timeout
out-of-memory ERROR: libFuzzer: out-of-memory
leak ERROR: LeakSanitizer
address-error ERROR: AddressSanitizer
undefined-behaviour runtime error:
broken-property fuzz property broken
crash ERROR: libFuzzer: deadly signal
TABLE
  echo "failed-exit-$status"
}
outcome=passed
if ((status != 0)); then
  outcome=$(classify)
  cp "$log" "$artifacts/last-failure.log"
  tail -n 80 "$log"
  echo "$name: $outcome; the input is in $artifacts/, reproduce with: $fuzzer $artifacts/<file>"
else
  grep -E '^(stat::|INFO: seed corpus|#[0-9]+ *DONE)' "$log" || true
fi
printf 'fuzz-result %s executions=%s seconds=%d.%d corpus=%s outcome=%s\n' \
  "$name" "${executions:-0}" $((tenths / 10)) $((tenths % 10)) "${corpus_size:-0}" "$outcome"
exit "$status"
