#!/usr/bin/env bash
# demo.sh — set-up command (1) of the README: install dependencies, build, and run the main job on the
# generated demo category: 20 creatures are generated and every mesh's features are computed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
[ -f build/build.ninja ] || meson setup build >/dev/null
ninja -C build >/dev/null
P=build/tui/peakseg
out=build/demo
"$P" -q demo-data "$out" --count 20 --seed 1
mkdir -p "$out/features"
start=$(date +%s.%N)
for m in "$out"/data/off/*.off; do
  id=$(basename "$m" .off)
  "$P" -q features "$m" -o "$out/features/$id.tsv"
done
end=$(date +%s.%N)
"$P" info "$out/data/off/1.off"
faces=$(cat "$out"/data/off/*.off | awk 'FNR==2 && $1 ~ /^[0-9]+$/ {} /^OFF$/ {getline; s += $2} END {print s}')
printf 'demo: 20 meshes, %s faces, features in %.1f s -> %s/features/<id>.tsv\n' "$faces" "$(echo "$end - $start" | bc -l 2>/dev/null || echo 0)" "$out"
