#!/usr/bin/env bash
# End-to-end checks of comotctl as a user runs it: real files, real exit codes and messages.
#   comotctl_test.sh PATH_TO_COMOTCTL
set -uo pipefail
ctl=$1
source "$(dirname "$0")/cli_test_lib.sh"

expect "unknown preset" 2 "unknown boids preset 'nope' \(known: .*flock" -- "$ctl" simulate --preset nope
expect "missing params" 2 "Wc is missing" -- "$ctl" simulate --params Ws=0.1,Wa=0.5
expect "bad param name" 1 "unknown parameter 'Wz'" -- "$ctl" simulate --preset flock --params Wz=1
expect "bad param value" 1 "Wa: 'x' is not a finite number" -- "$ctl" simulate --preset flock --params Wa=x
expect "out of bounds" 1 "Ra = 900 is outside \[20, 500\]" -- "$ctl" simulate --preset flock --params Ra=900
expect "bad rater" 2 "rater" -- "$ctl" simulate --preset flock --rater human
expect "no subcommand" 2 "subcommand" -- "$ctl"

expect "simulate preset" 0 "cumulative reward" -- "$ctl" simulate --preset school --windows 5 --trajectory "$work/t.csv"
lines=$(wc -l <"$work/t.csv")
[[ $lines -eq $((5 * 10 * 200 + 1)) ]] && echo "ok   trajectory rows" || { echo "FAIL trajectory rows: $lines"; failures=$((failures + 1)); }
expect "simulate json" 0 '"cumulative_reward"' -- "$ctl" --json simulate --preset drift --windows 2

expect "dataset generate" 0 "train" -- "$ctl" dataset generate --rows 40000 --seed 3 --out "$work/d"
expect "dataset import" 0 "$work/d-train.csv" -- "$ctl" dataset import "$work/d-train.csv"
head -c 300 "$work/d-train.csv" >"$work/broken.csv"
expect "import truncated" 1 "line 1, column [0-9]+: expected 2401 columns" -- "$ctl" dataset import "$work/broken.csv"
expect "import missing" 1 "cannot open" -- "$ctl" dataset import "$work/nothing.csv"

expect "kb train from csv" 0 "held-out evaluation" -- "$ctl" kb train --train-csv "$work/d-train.csv" --test-csv "$work/d-test.csv" --leaves 9 --out "$work/kb.json"
expect "kb rules" 0 "^R1 " -- "$ctl" kb rules --kb "$work/kb.json"
expect "kb evaluate csv" 0 "window" -- "$ctl" kb evaluate --kb "$work/kb.json" --csv "$work/d-test.csv"
echo '{"format": "comot.knowledge_base.v1"' >"$work/bad.json"
expect "kb corrupt" 1 "not valid JSON" -- "$ctl" kb rules --kb "$work/bad.json"
expect "demo" 0 "school .*collective" -- "$ctl" demo

expect "tune comot" 0 "comot tuned in .* ms \(10 windows\)" -- "$ctl" tune --preset drift --windows 20
expect "tune baseline json" 0 '"tuner": "hill_climb"' -- "$ctl" --json tune --preset murmur --tuner hill_climb --budget 3 --windows 5
expect "tune bad budget" 2 "budget" -- "$ctl" tune --preset drift --budget 0
expect "policy evaluate" 0 "^comot " -- "$ctl" policy evaluate --starts 4 --report "$work/report/comot.md"
[[ -s "$work/report/figures/comot_success.svg" ]] && echo "ok   report figure" || { echo "FAIL report figure"; failures=$((failures + 1)); }
expect "policy train" 0 "PPO, 32 episodes" -- "$ctl" policy train --episodes 32 --seed 4 --out "$work/p.json" --checkpoint "$work/ck.json" --checkpoint-every 16
expect "policy resume" 0 "PPO, 48 episodes" -- "$ctl" policy train --episodes 48 --seed 4 --out "$work/p48.json" --resume "$work/ck.json"
expect "resume other seed" 1 "checkpoint of another run" -- "$ctl" policy train --episodes 48 --seed 5 --out "$work/x.json" --resume "$work/ck.json"
expect "policy other kb" 1 "trained on knowledge base" -- "$ctl" tune --preset drift --policy "$work/p.json" --kb "$work/kb.json"
echo '{"format": "comot.policy.v1"}' >"$work/bad_policy.json"
expect "policy corrupt" 1 "missing field" -- "$ctl" tune --preset drift --policy "$work/bad_policy.json"

expect "platform list" 0 "spherobolt +3 +200 x 200 cm" -- "$ctl" platform list
expect "platform run sphero" 0 "coverage [0-9]+ % of the 10 x 10 grid" -- "$ctl" platform run sphero SC2 --seconds 30 --out "$work/sc2"
[[ -s "$work/sc2.svg" && $(wc -l <"$work/sc2.csv") -eq $((120 * 3 + 1)) ]] && echo "ok   sphero trajectory files" || { echo "FAIL sphero trajectory files"; failures=$((failures + 1)); }
expect "platform run pioneer" 0 "pioneer3dx PC1: .*" -- "$ctl" platform run pioneer PC1 --seconds 20 --out "$work/pc1"
[[ -s "$work/pc1.svg" && $(wc -l <"$work/pc1.csv") -eq $((200 * 8 + 1)) ]] && echo "ok   pioneer trajectory files" || { echo "FAIL pioneer trajectory files"; failures=$((failures + 1)); }
expect "platform unknown preset" 2 "unknown spherobolt preset 'PR1'" -- "$ctl" platform run sphero PR1
expect "platform unknown" 2 "unknown platform 'roomba'" -- "$ctl" platform run roomba X

# The Sphero codec: the doc's vectors (docs/sphero-api-v2.md), a capture split across notifications,
# a corrupted frame.
expect "sphero encode wake" 0 "^8D 0A 13 0D 00 D5 D8$" -- "$ctl" sphero encode wake
expect "sphero encode escaped" 0 "^8D 0A 13 0D AB 05 48 D8$" -- "$ctl" sphero encode wake --seq 141
expect "sphero encode drive" 0 "^8D 3A 12 01 16 07 01 64 00 5A 00 D6 D8$" -- "$ctl" sphero encode drive 100 90 --seq 1
expect "sphero encode stream mask" 0 "^8D 3A 12 01 18 00 05 00 64 00 00 01 00 78 B8 D8$" -- \
  "$ctl" sphero encode stream-mask 100 0 0x00010078 --seq 5
expect "sphero encode bad value" 2 "HEADING \(0-359\) '400' is not a number from 0 to 359" -- "$ctl" sphero encode drive 1 400
expect "sphero decode split" 0 "drive with heading \(DID 0x16 CID 0x07\) seq 1 .*payload \[64 00 5A 00\]" -- \
  "$ctl" sphero decode "8D 3A 12" "01 16 07 01 64 00 5A 00 D6 D8"
expect "sphero decode bad checksum" 4 "bad checksum: expected 0xD5, got 0xD6" -- "$ctl" sphero decode "8D0A130D00D6D8"

expect "paper quick" 0 "paper experiments: .* x 1 seed\(s\)" -- "$ctl" paper --quick --out "$work/paper/results.md"
report="$work/paper/results.md"
if [[ -s "$work/paper/figures/results-tuning-judge-sphero.svg" ]] && grep -q "built-in rater" "$report" &&
   [[ $(grep -cE "^## [1-5]\. " "$report") -eq 5 ]] &&
   grep -qE "^\| no transfer \| — \| — \| — \| — \| [0-9]+\.[0-9] ± [0-9]+\.[0-9] % \|" "$report" &&
   grep -qE "^\| \*\*mean over presets × seeds\*\* \| -?[0-9]+ ± [0-9]+ \|" "$report"; then
  echo "ok   paper report"
else
  echo "FAIL paper report: sections, tables or figures missing"
  failures=$((failures + 1))
fi

if [[ $failures -ne 0 ]]; then echo "$failures comotctl checks failed"; exit 1; fi
echo "all comotctl checks passed"
