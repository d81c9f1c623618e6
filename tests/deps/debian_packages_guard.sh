#!/usr/bin/env bash
# Fails when the build or the tests use something from a Debian package that `make deps` /
# `make test` would not install on a fresh Debian 12 machine (issue 11: CI on a machine with
# hand-installed packages stayed green while every new user's `make test` failed).
#
#   debian_packages_guard.sh PROJECT_ROOT BUILD_DIR
#
# What "used" means here, each read off the finished build rather than declared by hand:
#  - every system header a compiler saw (the compilers' dependency files, *.o.d),
#  - every library a link line named (link.txt, -l flags resolved through the compiler),
#  - every CMake package configuration that find_package loaded (the *_DIR entries of the cache),
#  - every shared object the built programs load (ldd),
#  - every program a test script, the README's sh blocks (readme_test.sh runs them) or the Makefile
#    runs at a command position, and the interpreter of every test script.
# Each file is mapped to its package with dpkg -S; a file no package owns (hand-installed, e.g.
# under /usr/local) fails too. A package is allowed when it is in the recursive Depends/PreDepends
# closure of DEBIAN_PACKAGES + DEBIAN_TEST_PACKAGES (from the Makefile) and of what a minimal Debian
# 12 always has: Essential and Priority-required packages, apt (which make deps runs; a minimal
# root file system records it as "important", this machine as "required"), and make, git and
# ca-certificates, which the README names as prerequisites.
set -uo pipefail
export LC_ALL=C  # sort and join must agree on the order
root=$(cd "$1" && pwd)
build=$(cd "$2" && pwd)
source=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

packages=$(make -s --no-print-directory -C "$root" print-debian-packages) || {
  echo "FAIL: could not read DEBIAN_PACKAGES from $root/Makefile"; exit 1; }
echo "packages make deps/test install: $packages"

# --- what the build and the tests used, as absolute file paths --------------------------------
used=$work/used   # lines "what<TAB>path"
: >"$used"

# Headers: dependency files hold "target: dep dep \" lines; keep absolute paths outside the
# project and the build tree.
find "$build" -name '*.o.d' -print0 | xargs -0 -r cat | tr ' \\' '\n\n' | grep '^/' |
  grep -v -e "^$root/" -e "^$source/" -e "^$build/" | sort -u | sed 's/^/header\t/' >>"$used"

# Link lines: absolute library paths and -l flags.
find "$build" -name link.txt -print0 | xargs -0 -r cat | tr ' ' '\n' >"$work/link_words"
grep -E '^/.*\.(so|a)(\.[0-9.]+)?$' "$work/link_words" | grep -v -e "^$root/" -e "^$source/" -e "^$build/" |
  sort -u | sed 's/^/link\t/' >>"$used"
for lib in $(grep -E '^-l[A-Za-z0-9_+.-]+$' "$work/link_words" | sed 's/^-l//' | sort -u); do
  for candidate in "lib$lib.so" "lib$lib.a"; do
    path=$(g++ -print-file-name="$candidate")
    if [[ $path == /* ]]; then printf 'link -l%s\t%s\n' "$lib" "$path" >>"$used"; break; fi
  done
done

# CMake package configurations found by find_package.
sed -n 's/^[A-Za-z0-9_+-]*_DIR:[A-Z]*=\(\/.*\)$/\1/p' "$build/CMakeCache.txt" |
  grep -v -e "^$root" -e "^$source" -e "^$build" | while read -r dir; do
    find "$dir" -maxdepth 1 \( -name '*Config.cmake' -o -name '*-config.cmake' \) |
      head -1 | sed 's/^/cmake package\t/'
  done >>"$used"

# Shared objects the built programs and modules load.
find "$build" -type f \( -perm -u+x -o -name '*.so' \) -print0 |
  while IFS= read -r -d '' f; do
    [[ $(head -c 4 "$f" | od -An -c | tr -d ' ') == '177ELF' ]] || continue
    ldd "$f" 2>/dev/null | sed -n 's/.*=> \(\/[^ ]*\) .*/\1/p'
  done | sort -u | grep -v -e "^$root/" -e "^$source/" -e "^$build/" | sed 's/^/loaded\t/' >>"$used"

# Programs run by the test scripts, the Makefile and ctest. Words at a command position: line
# start, after | ; & ( $( ! or a shell keyword; shell builtins and functions are not programs.
command_words() {
  sed -e 's/#.*$//' "$@" | tr '|;&()`' '\n\n\n\n\n\n' |
    sed -e 's/^[[:space:]]*//' -e 's/^\(then\|do\|else\|if\|while\|until\|!\|time\|exec\|\$\)[[:space:]]\+//' |
    awk '{print $1}' | grep -E '^[a-z][a-z0-9_.+-]*$' | sort -u
}
scripts=$(find "$root/tests" "$root/bench" -name '*.sh')
functions=$(sed -n 's/^\([a-z_][a-z0-9_]*\)() *{.*/\1/p' $scripts | sort -u)
# The README's sh blocks are run by readme_test.sh.
awk '/^```sh$/ {on = 1; next} /^```$/ {on = 0} on' "$root/README.md" | sed 's/\$ctl /comotctl /' >"$work/readme_blocks.sh"
{
  command_words $scripts "$work/readme_blocks.sh"
  sed -n 's/^\t[@-]*\([a-z][a-z0-9_.+-]*\).*/\1/p' "$root/Makefile"
  echo cmake; echo ctest
} | sort -u | while read -r word; do
  [[ $(type -t "$word") == file ]] && ! grep -qx -- "$word" <<<"$functions" || continue
  printf 'program %s\t%s\n' "$word" "$(type -P "$word")"
done >>"$used"
for script in $scripts; do
  interpreter=$(head -1 "$script" | sed -n 's/^#! *\(\/[^ ]*\)\( \(.*\)\)\?$/\1 \3/p')
  set -- $interpreter
  if [[ ${1:-} == /usr/bin/env && -n ${2:-} ]]; then printf 'interpreter\t%s\n' "$(type -P "$2")"
  elif [[ -n ${1:-} ]]; then printf 'interpreter\t%s\n' "$1"; fi
done | sort -u >>"$used"

# --- map each file to its package -------------------------------------------------------------
# Merged /usr: dpkg may know a file under /lib while the build saw /usr/lib, or through a symlink;
# every spelling of each path goes to one dpkg -S call.
cut -f2 "$used" | sort -u >"$work/paths"
while read -r path; do
  for candidate in "$path" "$(readlink -f "$path")" "${path#/usr}" "/usr$path"; do
    [[ -n $candidate ]] && printf '%s\t%s\n' "$candidate" "$path"
  done
done <"$work/paths" | sort -u >"$work/spellings"
cut -f1 "$work/spellings" | sort -u | xargs -r -d '\n' dpkg -S 2>/dev/null | grep -v '^diversion' |
  sed -n 's/^\(.*\): \(\/.*\)$/\2\t\1/p' | sort -u >"$work/spelling_owner"
# path -> first owning package (a file shared by several packages names them "a, b": take the first).
join -t $'\t' <(sort -t $'\t' -k1,1 "$work/spellings") <(sort -t $'\t' -k1,1 "$work/spelling_owner") |
  awk -F'\t' '!($2 in owner) {split($3, pkgs, ", "); owner[$2] = pkgs[1]} END {for (p in owner) print p "\t" owner[p]}' |
  sort >"$work/path_owner"
join -t $'\t' -1 2 -2 1 -a 1 <(sort -t $'\t' -k2,2 "$used") "$work/path_owner" |
  awk -F'\t' '{ if ($3 == "") print $2 " " $1 > "'"$work/unowned"'"; else print $3 "\t" $2 " " $1 }' >"$work/owned"
touch "$work/unowned"

# --- what make deps guarantees ----------------------------------------------------------------
base=$(dpkg-query -W -f='${Package} ${Essential} ${Priority}\n' |
  awk '$2 == "yes" || $3 == "required" {print $1}')
# shellcheck disable=SC2086
apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
  --no-replaces --no-enhances $packages $base apt make git ca-certificates 2>/dev/null |
  sed -n -e 's/^\([a-z0-9][a-z0-9.+-]*\)\(:[a-z0-9]*\)\?$/\1/p' \
         -e 's/^ *|\?\(Pre\)\?Depends: \([a-z0-9][a-z0-9.+-]*\)\(:[a-z0-9]*\)\?$/\2/p' |
  sort -u >"$work/allowed"

status=0
cut -f1 "$work/owned" | sed 's/:.*//' | sort -u >"$work/used_packages"
missing=$(comm -23 "$work/used_packages" "$work/allowed")
echo "checked $(wc -l <"$used") used files from $(wc -l <"$work/used_packages") packages; programs:" \
  $(sed -n 's/^program \([^\t]*\)\t.*/\1/p' "$used" | sort -u)
for pkg in $missing; do
  status=1
  echo "FAIL: the build uses Debian package '$pkg', which make deps does not install. First uses:"
  grep -P "^\Q$pkg\E(:[a-z0-9]+)?\t" "$work/owned" | cut -f2 | head -3 | sed 's/^/  /'
done
if [[ -s $work/unowned ]]; then
  status=1
  echo "FAIL: the build uses files no Debian package owns (installed by hand?):"
  sort -u "$work/unowned" | head -20 | sed 's/^/  /'
fi
[[ $status -eq 0 ]] && echo "ok: every package the build and the tests use is installed by make deps/test"
exit $status
