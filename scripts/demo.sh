#!/usr/bin/env bash
# demo.sh — set-up command (1) of the README: install dependencies, build, and run the main job on the
# generated demo category: 20 creatures are generated, a simulated user labels 15 on the decision graph,
# a model is trained and segments the other 5, and the workstation is shown on the same category.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
[ -f build/build.ninja ] || meson setup build >/dev/null
ninja -C build >/dev/null
P=build/tui/peakseg
out=build/demo
# the demo category: 20 generated creatures in the PSB layout
"$P" -q demo-data "$out" --count 20 --seed 1
# the main job: a simulated user picks centres on the decision graph of 15 training creatures (the best
# of eight descriptor variants, each shape then redrawn on its own graph), the model is trained and tunes
# how it finishes a segmentation on those 15, and the 5 others are segmented with no ground truth in sight,
# then scored (the configuration tests/demo_quality.sh holds to test 1-RI <= 0.05)
"$P" bench category "$out" --face-gamma 2 --prior-weight 10 --refine --try-weights standard --pick-variant preview \
  --tune-join --tune-smooth --out "$out/predictions" --json "$out/bench.json"
"$P" render "$out/data/off/$(grep -o '"test_ids": \[[0-9]*' "$out/bench.json" | grep -o '[0-9]*$').off" \
  --seg "$out/predictions/Category/$(grep -o '"test_ids": \[[0-9]*' "$out/bench.json" | grep -o '[0-9]*$').seg" \
  --term --cols 60 --rows 20
# the workstation on the same category, driven by a keystroke script on an in-memory terminal: three box
# moves, accept one shape; the screen it leaves is printed (interactively: build/tui/peakseg label build/demo)
printf '<S-Left><S-Down><S-Down><S-Down><Space>' >"$out/demo.keys"
rm -rf "$out/session"
"$P" -q label "$out" --session "$out/session" --headless 100x30 --keys "$out/demo.keys" --dump-screen "$out/label-screen.txt"
cat "$out/label-screen.txt"
echo "demo: predictions in $out/predictions/Category/<id>.seg, scores in $out/bench.json"
echo "demo: label it yourself with: build/tui/peakseg label $out --session $out/session  (? lists the keys)"
