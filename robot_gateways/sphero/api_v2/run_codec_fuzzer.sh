#!/usr/bin/env bash
# Runs the codec fuzzer for SECONDS (or RUNS executions with --runs N) from the seed corpus: the
# frames of docs/sphero-api-v2.md's test vectors, written here so the repository holds no binaries.
#   run_codec_fuzzer.sh FUZZER SECONDS [--runs N]
# libFuzzer exits non-zero on a crash, leak, timeout or sanitizer report; so does this script.
set -euo pipefail
fuzzer=$1 seconds=$2
runs=-1
[[ ${3:-} == --runs ]] && runs=$4
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
printf '\x8d\x0a\x13\x0d\x00\xd5\xd8' >"$corpus/wake"
printf '\x8d\x0a\x13\x0d\xab\x05\x48\xd8' >"$corpus/wake_escaped"
printf '\x8d\x3a\x12\x01\x16\x07\x01\x64\x00\x5a\x00\xd6\xd8' >"$corpus/drive"
printf '\x8d\x3a\x12\x01\x18\x13\x03\x84\xd8' >"$corpus/reset_locator"
printf '\x8d\x3a\x12\x01\x18\x00\x05\x00\x64\x00\x00\x01\x00\x78\xb8\xd8' >"$corpus/streaming_mask"
cat "$corpus/drive" "$corpus/wake" "$corpus/streaming_mask" >"$corpus/three_packets"
# -timeout: a single input taking a second is a hang; -rss_limit_mb bounds memory (a leak fails).
"$fuzzer" -max_total_time="$seconds" -runs="$runs" -timeout=1 -rss_limit_mb=512 -seed=1 -print_final_stats=1 \
  "$corpus" 2>&1 | grep -E "^(codec_fuzzer|stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY|INFO: Seed)|ERROR|crash" 
exit "${PIPESTATUS[0]}"
