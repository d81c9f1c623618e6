#!/usr/bin/env bash
# Keeps the README true for a newcomer (issue 11):
#  1. runs the README's first walk (the sh block after `<!-- readme-walk -->`) line by line against
#     a real comotd started as `make run` starts it (anonymous reads, token from COMOT_TOKEN), with
#     the server's address, the build directory and /tmp put where this test has them;
#  2. checks every command of the README's comotctl listing: each (sub)command exists and every
#     --flag the listing shows for it is one the program accepts.
#   readme_test.sh README.md PATH_TO_COMOTCTL PATH_TO_COMOTD
set -uo pipefail
readme=$1
ctl=$2
comotd=$3
pid=
source "$(dirname "$0")/cli_test_lib.sh"
source "$(dirname "$0")/comotd_test_lib.sh"
cleanup() { stop "$pid"; }

# --- 1. the walk -------------------------------------------------------------------------------
walk=$(awk '/^<!-- readme-walk -->$/ {found = 1; next}
            found && /^```sh$/ {inside = 1; next}
            inside && /^```$/ {exit}
            inside {print}' "$readme")
if [[ -z $walk ]]; then
  echo "FAIL the README has no walk block after <!-- readme-walk -->"
  exit 1
fi
token=$(sed -n 's/^export COMOT_TOKEN=\(.*\)$/\1/p' <<<"$walk")
COMOT_TOKEN=$token start_comotd "$work/comotd.log" --db "$work/comot.db" --allow-anonymous-reads
export COMOT_SERVER="127.0.0.1:$grpc_port"
mkdir -p "$work/tmp"
line_number=0
while IFS= read -r line; do
  line_number=$((line_number + 1))
  command=${line%%  #*}  # the comment after two spaces is what the reader should see
  [[ $command =~ ^[[:space:]]*(#|$) ]] && continue
  command=${command//localhost:8080/127.0.0.1:$http_port}
  command=${command//\/tmp\//$work/tmp/}
  command=${command//ctl=build\/clients\/comotctl\/comotctl/ctl=$ctl}
  echo "\$ $line"
  # In this shell, not a subshell: the walk's export and assignments hold for the lines after them.
  if ! eval "$command" >"$work/walk.out" 2>&1; then
    echo "FAIL readme walk line $line_number: $line"
    head -20 "$work/walk.out"
    failures=$((failures + 1))
  else
    head -5 "$work/walk.out" | sed 's/^/    /'
  fi
done <<<"$walk"

# --- 2. the comotctl listing -------------------------------------------------------------------
listing=$(awk '/^## comotctl$/ {found = 1; next}
               found && /^```$/ {if (inside) exit; inside = 1; next}
               inside {print}' "$readme")
[[ -n $listing ]] || { echo "FAIL the README has no comotctl listing"; exit 1; }

# check_flags LINE HELP...: every --flag of LINE appears in one of the help texts.
check_flags() {
  local line=$1 flag
  shift
  for flag in $(grep -oE -- '--[a-z][a-z0-9-]*' <<<"$line" | sort -u); do
    if ! grep -qE -- "(^|[ ,])$flag([ ,=]|$)" <<<"$*"; then
      echo "FAIL listing: '$flag' is not an option of: $line"
      failures=$((failures + 1))
    fi
  done
}
help_of() {  # help_of WORDS...: the help text, or a failure counted
  local help
  if ! help=$("$ctl" "$@" --help 2>&1); then
    echo "FAIL listing: 'comotctl $*' is not a command: $help" | head -3
    failures=$((failures + 1))
  fi
  printf '%s' "$help"
}
subcommands_of() { help_of "$@" | awk '/^SUBCOMMANDS:|^Subcommands:/ {on = 1; next} on && /^ +[a-z]/ {print $1}'; }

# The command gathered so far (its line and continuation lines) is checked when the next one starts.
flush() { [[ -z $current ]] || check_flags "$current" "$(help_of $words)"; current=; }
commands=0
current=
while IFS= read -r raw; do
  text=$(sed -E 's/ {2,}.*$//' <<<"${raw#"${raw%%[! ]*}"}")  # trimmed, description cut off
  if [[ $raw =~ ^\ {30} ]]; then continue  # the description column
  elif [[ $raw == "comotctl server ..."* ]]; then
    flush
  elif [[ $raw == comotctl\ * ]]; then
    flush
    current=$text
    words=$(awk '{for (i = 2; i <= NF; ++i) { if ($i !~ /^[a-z][a-z0-9_-]*$/) break; printf "%s ", $i }}' <<<"$text")
    commands=$((commands + 1))
  elif [[ $raw =~ ^\ \ [a-z] ]]; then  # a server subcommand line: GROUP alt | alt | ...
    flush
    group=$(awk '{print $1}' <<<"$text")
    [[ $group == telemetry ]] && group="telemetry upload"
    known=$(subcommands_of server $group)
    helps=$(help_of server $group)
    if [[ -n $known ]]; then
      rest=${text#"${group%% *}"}
      IFS='|' read -ra pieces <<<"$rest"
      for piece in "${pieces[@]}"; do
        sub=$(awk '{print $1}' <<<"$piece")
        [[ $sub =~ ^[a-z] ]] || continue
        if grep -qx -- "$sub" <<<"$known"; then helps+=$'\n'$(help_of server $group "$sub")
        else echo "FAIL listing: 'comotctl server $group $sub' is not a command"; failures=$((failures + 1)); fi
      done
    fi
    check_flags "$text" "$helps"
    commands=$((commands + 1))
  elif [[ -n $current ]]; then
    current+=" $text"  # a continuation line of the command above
  fi
done <<<"$listing"
flush
echo "checked $commands listed commands"
[[ $commands -ge 20 ]] || { echo "FAIL listing: only $commands commands found"; failures=$((failures + 1)); }

[[ $failures -eq 0 ]] || { echo "$failures failures"; exit 1; }
echo "the README's walk and listing hold"
