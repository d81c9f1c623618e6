# shellcheck shell=bash
# What the comotctl CLI tests share; sourced, not run. It gives a test a scratch directory $work,
# removed on exit after the test's own `cleanup` (define one to stop what the test started), a
# count of `failures`, and `expect`.
cleanup() { :; }
work=$(mktemp -d)
trap 'cleanup; rm -rf "$work"' EXIT
failures=0

# expect NAME EXPECTED_EXIT PATTERN -- command...: runs the command and checks its exit code and
# that its output (stdout and stderr) matches the extended regular expression PATTERN. The output
# stays in $work/last.out for a test that reads something out of it.
expect() {
  local name=$1 want=$2 pattern=$3
  shift 4
  local out code
  out=$("$@" 2>&1)
  code=$?
  printf '%s\n' "$out" >"$work/last.out"
  if [[ $code -ne $want ]] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL $name: exit $code (want $want), output:"
    echo "$out" | head -20
    failures=$((failures + 1))
  else
    echo "ok   $name"
  fi
}
