#!/bin/sh
# fuzz/run.sh BINARY NAME DICT SEEDS WORKDIR - run one libFuzzer target for
# $FUZZ_SECONDS seconds (default 5), with the libFuzzer dictionary DICT (or none): new inputs go to WORKDIR/corpus/NAME
# (kept between runs), crashes to WORKDIR/artifacts/NAME-*, the seed
# corpus SEEDS is read but never written.  Used by ctest (label fuzz) and
# by `make fuzz` (FUZZ_SECONDS=60).  Exits non-zero on a crash, a leak, a
# sanitizer report, a timeout (an input running over 20 s) or running out
# of memory (2 GB).
set -eu
bin=$1 name=$2 dict=$3 seeds=$4 work=$5
secs=${FUZZ_SECONDS:-5}
mkdir -p "$work/corpus/$name" "$work/artifacts"
dictarg=
[ "$dict" = none ] || dictarg=-dict=$dict
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# known leaks inside third-party libraries (fuzz/README.md, bug 7)
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(dirname "$0")/lsan.supp}
exec "$bin" -max_total_time="$secs" -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 $dictarg \
    -artifact_prefix="$work/artifacts/$name-" \
    "$work/corpus/$name" "$seeds"
