#!/bin/sh
# Peak memory (max RSS) of `kinodyn simulate`: one run, a batch of 10^4 runs of the
# same length, and one run of 10^7 samples printed with --json. A batch streams its
# runs and a run streams its samples, so the three peaks should be alike.
#
#   cargo build --release -p kinodyn-cli
#   tools/batch_memory.sh [path/to/kinodyn]     # default: target/release/kinodyn
#
# Needs GNU time at /usr/bin/time (-v). Prints one line per case: KiB and seconds.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
kinodyn=${1:-$here/target/release/kinodyn}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

peak() {
    label=$1
    shift
    /usr/bin/time -v "$@" >"$dir/stdout" 2>"$dir/time" || true
    kib=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$dir/time")
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$dir/time")
    bytes=$(wc -c <"$dir/stdout")
    printf '%-44s %8s KiB  %10s  stdout %s bytes\n' "$label" "$kib" "$wall" "$bytes"
}

# the pendulum over 10 s, sampled every 0.01 s: 1,001 samples a run
run="simulate pendulum --x0 0.5,0 --tf 10 --dt 0.01"
peak "one run, --out CSV" $kinodyn $run --out "$dir/one.csv"
peak "batch of 10^4 runs, --out CSV" \
    $kinodyn $run --batch 10000 --seed 1 --vary q=-0.5..0.5 --out "$dir/batch.csv"
peak "batch of 10^4 runs, --json" \
    $kinodyn $run --batch 10000 --seed 1 --vary q=-0.5..0.5 --json
# 10^7 samples (9,999,901 with the initial one), printed as JSON
peak "one run of 10^7 samples, --json" \
    $kinodyn simulate pendulum --x0 0.5,0 --tf 99999 --dt 0.01 --json
