#!/bin/sh
# tests/fault/valgrind.sh BUILD OUT JOBS - run every example (examples/*/*.c,
# built in BUILD) under valgrind memcheck with --error-exitcode=1, each
# writing into OUT as `make run` does, JOBS at a time; each one's report in
# OUT/valgrind/NAME.log.  Exit status 1 when any example has a memory error,
# a definite leak (the blocks it points to are lost with it), or fails.
# Open MPI's own are suppressed (tests/fault/openmpi.supp and Debian's
# openmpi-valgrind.supp).  Used by make valgrind.
set -u
build=$1 out=$2 jobs=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out/valgrind"
supp="--suppressions=$here/openmpi.supp"
[ -f /usr/share/openmpi/openmpi-valgrind.supp ] && supp="$supp --suppressions=/usr/share/openmpi/openmpi-valgrind.supp"
[ ! -f examples/mri/fetch.sh ] || sh examples/mri/fetch.sh "$out" >/dev/null 2>&1 || true
export build out supp
ls examples/*/*.c | sort | xargs -n 1 basename | sed 's/\.c$//' | xargs -P "$jobs" -I{} sh -c '
  if valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite \
       $supp "$build/{}" "$out" >"$out/valgrind/{}.out" 2>"$out/valgrind/{}.log"; then
    echo "valgrind {}: clean"
  else
    echo "valgrind {}: FAILED (see $out/valgrind/{}.log)"; cat "$out/valgrind/{}.log"
  fi'  | tee "$out/valgrind/summary"
! grep -q FAILED "$out/valgrind/summary"
