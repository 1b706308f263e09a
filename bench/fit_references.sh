#!/usr/bin/env bash
# fit_references.sh — what the workstation's `f` gives a person who paints a few shapes (BENCHMARKS.md,
# "The fit to painted references"): per PSB category, its fifteen training shapes (the benchmark's split,
# read from a `bench --json` file) in one headless session, the first N shapes' <id>_0.seg in reference/,
# the keys f A m (N > 0) or A m (N = 0); the five test shapes segmented with the model and scored.
# usage: bench/fit_references.sh PEAKSEG PSB_ROOT BENCH_JSON N [CATEGORY...]   (prints one line a category)
set -eu
P=$1 ROOT=$2 JSON=$3 N=$4
shift 4
cats=${*:-Human Cup Airplane Ant Chair Octopus Table Teddy Hand Plier Fish Vase Fourleg}
W=$(mktemp -d /tmp/peakseg-fit.XXXXXX)
trap 'rm -rf "$W"' EXIT
for C in $cats; do
    read -r TR TE < <(python3 -c "
import json, sys
c = [c for c in json.load(open(sys.argv[1]))['categories'] if c['name'] == sys.argv[2]][0]
print(','.join(map(str, c['train_ids'])), ','.join(map(str, c['test_ids'])))" "$JSON" "$C")
    rm -rf "$W/c"; mkdir -p "$W/c/cat/data/off" "$W/c/pred" "$W/c/s/reference"
    n=0
    for i in ${TR//,/ }; do
        ln -s "$ROOT/data/off/$i.off" "$W/c/cat/data/off/$i.off"
        n=$((n + 1))
        [ $n -le "$N" ] && cp "$ROOT/data/seg/Benchmark/$i/${i}_0.seg" "$W/c/s/reference/$i.seg"
    done
    if [ "$N" -gt 0 ]; then printf 'fAm' >"$W/c/keys"; else printf 'Am' >"$W/c/keys"; fi
    t0=$(date +%s.%N)
    "$P" -q --threads 2 label "$W/c/cat" --session "$W/c/s" --preset psb --headless 160x50 --keys "$W/c/keys" \
        --dump-screen "$W/c/dump"
    t1=$(date +%s.%N)
    for i in ${TE//,/ }; do
        "$P" -q --threads 2 segment -m "$W/c/s/model.psm" "$ROOT/data/off/$i.off" -o "$W/c/pred" >/dev/null
        "$P" -q eval "$W/c/pred/$i.seg" "$ROOT/data/seg/Benchmark/$i/"*.seg --json |
            python3 -c "import json, sys; print(json.load(sys.stdin)['mean']['rand_index'])"
    done | awk -v c="$C" -v n="$N" -v s="$(awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}')" \
        '{x += $1; k++} END {printf "%s references %d test %.4f session %.1f s\n", c, n, x / k, s}'
done
