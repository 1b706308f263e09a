#!/usr/bin/env bash
# demo_quality.sh — the engine end to end on the generated demo category, the issue's quality bar: the
# simulated user labels 15 creatures, a model is trained and tunes its finish on them, and the 5 creatures
# it never saw must score test 1-RI <= 0.05 against their generated parts. Needs $PEAKSEG (set by meson).
set -u
P=${PEAKSEG:?}
T=$(mktemp -d /tmp/peakseg-demoq.XXXXXX)
trap 'rm -rf "$T"' EXIT
"$P" -q demo-data "$T/demo" --count 20 --seed 1 || { echo "FAIL demo-data"; exit 1; }
"$P" -q bench category "$T/demo" --face-gamma 2 --prior-weight 10 --refine --try-weights standard \
    --pick-variant preview --tune-join --tune-smooth --json "$T/bench.json" >"$T/out" 2>&1 ||
    { echo "FAIL bench: $(tail -5 "$T/out")"; exit 1; }
test_ri=$(grep -o '"test": {"rand_index": [0-9.]*' "$T/bench.json" | grep -o '[0-9.]*$')
train_ri=$(grep -o '"train": {"rand_index": [0-9.]*' "$T/bench.json" | grep -o '[0-9.]*$')
echo "demo category: train 1-RI $train_ri, test 1-RI $test_ri (bar: test <= 0.05)"
awk -v t="$test_ri" 'BEGIN { exit !(t != "" && t <= 0.05) }' || { echo "FAIL test 1-RI above 0.05"; exit 1; }
echo "ok   demo-quality"
