#!/usr/bin/env bash
# cli_test.sh — the peakseg command line as a user meets it: help and version, exit codes (0 ok, 1 failure,
# 2 usage, 3 bad input), "peakseg: FILE:LINE: ..." messages, nothing half written, same output for any
# thread count. Needs $PEAKSEG (set by meson).
set -u
unset COLUMNS # help reflows to $COLUMNS; the tests set it where they mean to
P=${PEAKSEG:?}
T=$(mktemp -d /tmp/peakseg-cli.XXXXXX)
trap 'rm -rf "$T"' EXIT
fails=0
check() { # check NAME EXPECTED_RC EXPECTED_STDERR_SUBSTRING -- cmd...
    local name=$1 want=$2 msg=$3
    shift 4
    "$@" >"$T/out" 2>"$T/err"
    local rc=$?
    if [ "$rc" != "$want" ] || { [ -n "$msg" ] && ! grep -qF -- "$msg" "$T/err" "$T/out"; }; then
        echo "FAIL $name: rc $rc (want $want), stderr: $(head -c 300 "$T/err")"
        fails=$((fails + 1))
    else
        echo "ok   $name"
    fi
}
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$T/tet.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$T/bad.off"
printf 'OFF\n3 1000000000000 0\n0 0 0\n' >"$T/huge.off"

check help 0 "usage: peakseg" -- "$P" --help
check version 0 "peakseg 0." -- "$P" --version
check cmd-help 0 "usage: peakseg features" -- "$P" features --help
# every command in the main help says what it does (a summary of a few words, not just its name)
env -u COLUMNS "$P" --help >"$T/hm" 2>&1
ncmd=$(awk '/^commands:/{on=1;next} /^$/{on=0} on' "$T/hm" | wc -l)
nbad=$(awk '/^commands:/{on=1;next} /^$/{on=0} on && NF < 4' "$T/hm" | wc -l)
if [ "$ncmd" -ge 9 ] && [ "$nbad" = 0 ]; then echo "ok   help-summaries"; else
    echo "FAIL help-summaries: $ncmd commands, $nbad without a summary"; fails=$((fails + 1)); fi
check no-command 2 "usage" -- "$P"
# help reflows to the terminal ($COLUMNS here): every command's at 80 and 60 columns, the same words in the
# same order; into a pipe without $COLUMNS, as written (some lines are wider than 80)
wrap_ok=1 wide=0
for c in "" info features demo-data render eval train segment bench label; do
    env -u COLUMNS "$P" $c --help >"$T/h0" 2>&1
    [ "$(wc -L <"$T/h0")" -gt 80 ] && wide=$((wide + 1))
    for w in 80 60; do
        COLUMNS=$w "$P" $c --help >"$T/hw" 2>&1
        [ "$(wc -L <"$T/hw")" -le $w ] && cmp -s <(tr -s ' \n' '\n\n' <"$T/h0") <(tr -s ' \n' '\n\n' <"$T/hw") ||
            { wrap_ok=0; echo "  (${c:-peakseg} --help at $w columns)"; }
    done
done
if [ $wrap_ok = 1 ] && [ $wide -ge 5 ]; then echo "ok   help-reflow"; else echo "FAIL help-reflow: $wrap_ok, $wide wide"; fails=$((fails + 1)); fi
COLUMNS=80 "$P" render --help >"$T/hr" 2>&1
if grep -qx '       \[--zoom Z\] \[--sheet\] \[--size WxH\]' "$T/hr" && grep -qx '                 both, faces are coloured by label and lines drawn between' "$T/hr"; then
    echo "ok   help-reflow-layout"
else
    echo "FAIL help-reflow-layout: $(head -c 400 "$T/hr")"; fails=$((fails + 1))
fi
check unknown-command 2 "unknown command 'frobnicate'" -- "$P" frobnicate
check unknown-option 2 "unknown option '--bogus'" -- "$P" info --bogus "$T/tet.off"
check bad-threads 2 "--threads: expected an integer" -- "$P" --threads zero info "$T/tet.off"
check bad-rays 2 "--rays: expected an integer in 1..512" -- "$P" features --rays 0 "$T/tet.off"
check missing-arg 2 "usage: peakseg info" -- "$P" info
# a usage error says what is wrong, then the synopsis alone (the error stays in sight), not the whole help
check missing-arg-says 2 "info needs a MESH" -- "$P" info
check usage-brief 2 "(peakseg train --help tells more)" -- "$P" train
if [ "$(wc -l <"$T/err")" -le 12 ] && grep -q "train needs the training meshes" "$T/err" && ! grep -q "Over-segments" "$T/err"; then
    echo "ok   usage-brief-short"; else echo "FAIL usage-brief-short: $(wc -l <"$T/err") lines"; fails=$((fails + 1)); fi
check segment-needs-model 2 "segment needs -m MODEL" -- "$P" segment "$T/tet.off" -o "$T/so"
check segment-needs-out 2 "segment needs -o DIR" -- "$P" segment -m "$T/none.psm" "$T/tet.off"
check bench-needs-what 2 "expected psb, category or coseg, got 'coco'" -- "$P" bench coco "$T"
check eval-needs-two 2 "eval needs a prediction and at least one ground truth" -- "$P" eval "$T/tet.off"
check info 0 "non-manifold edges 0" -- "$P" info "$T/tet.off"
check info-json 0 '"components": 1' -- "$P" info --json "$T/tet.off"
check bad-index 3 "bad.off:6: face 0 refers to vertex 7" -- "$P" info "$T/bad.off"
check huge-header 3 "huge.off:2: header declares" -- "$P" features "$T/huge.off"
check missing-file 3 "nope.off: cannot open" -- "$P" info "$T/nope.off"
printf '0 0 0\n1 0 0\n0 1 0\n' >"$T/tet.xyz"
check unknown-ext 3 "tet.xyz: unknown mesh extension (expected .off, .obj, .ply or .stl), and the content is not OFF" -- "$P" info "$T/tet.xyz"
cp "$T/tet.off" "$T/tet.mesh"
check off-content-no-ext 0 "tet.mesh (OFF, native reader)" -- "$P" info "$T/tet.mesh"
check native-not-obj 2 "native reader reads OFF only" -- "$P" info --reader native "$T/x.obj"

# features: one row per face plus a header, written atomically
"$P" -q demo-data "$T/demo" --count 2 --seed 3 || { echo "FAIL demo-data"; fails=$((fails + 1)); }
m="$T/demo/data/off/1.off"
nf=$(sed -n 2p "$m" | cut -d' ' -f2)
check features 0 "" -- "$P" features "$m" -o "$T/f.tsv"
rows=$(($(wc -l <"$T/f.tsv") - 1))
[ "$rows" = "$nf" ] && head -1 "$T/f.tsv" | grep -q "^face	agd	sdf	gc	aniso	tube$" && echo "ok   features-rows" ||
    { echo "FAIL features-rows: $rows rows for $nf faces"; fails=$((fails + 1)); }
"$P" --threads 1 features "$m" -o "$T/f1.tsv" && "$P" --threads 2 features "$m" -o "$T/f2.tsv" &&
    cmp -s "$T/f1.tsv" "$T/f2.tsv" && echo "ok   threads-identical" || { echo "FAIL threads-identical"; fails=$((fails + 1)); }
# SDF's clipped range changes the sdf column only (and keeps it in [0, 1]); a share of half or more is refused
"$P" features "$m" --sdf-clip 0.05 -o "$T/fc.tsv" &&
    cmp -s <(cut -f1,2,4 "$T/f.tsv") <(cut -f1,2,4 "$T/fc.tsv") && ! cmp -s <(cut -f3 "$T/f.tsv") <(cut -f3 "$T/fc.tsv") &&
    awk 'NR > 1 && ($3 < 0 || $3 > 1) { bad = 1 } END { exit bad }' "$T/fc.tsv" && echo "ok   features-sdf-clip" ||
    { echo "FAIL features-sdf-clip"; fails=$((fails + 1)); }
check bad-sdf-clip 2 "--sdf-clip: expected a number in 0..0.49" -- "$P" features "$m" --sdf-clip 0.5
# GC read over discs changes the gc column only, and smooths it: its mean step between consecutive faces
# (neighbours, mostly) shrinks
"$P" features "$m" --gc-scale 0.05 -o "$T/fg.tsv" &&
    cmp -s <(cut -f1-3 "$T/f.tsv") <(cut -f1-3 "$T/fg.tsv") && ! cmp -s <(cut -f4 "$T/f.tsv") <(cut -f4 "$T/fg.tsv") &&
    paste "$T/f.tsv" "$T/fg.tsv" | awk 'NR > 2 { a += ($4 - p4 < 0 ? p4 - $4 : $4 - p4); b += ($8 - p8 < 0 ? p8 - $8 : $8 - p8) }
        { p4 = $4; p8 = $8 } END { exit !(b < 0.7 * a) }' && echo "ok   features-gc-scale" ||
    { echo "FAIL features-gc-scale"; fails=$((fails + 1)); }
check bad-gc-scale 2 "--gc-scale: expected a number in 0..0.5" -- "$P" features "$m" --gc-scale 0.6
segl=$(wc -l <"$T/demo/data/seg/Benchmark/1/1_0.seg")
[ "$segl" = "$nf" ] && echo "ok   demo-seg-lines" || { echo "FAIL demo-seg-lines"; fails=$((fails + 1)); }
# same seed, same bytes
"$P" -q demo-data "$T/demo2" --count 2 --seed 3 && cmp -s "$T/demo/data/off/2.off" "$T/demo2/data/off/2.off" &&
    echo "ok   demo-deterministic" || { echo "FAIL demo-deterministic"; fails=$((fails + 1)); }
# unwritable output: exit 1, no file, no temporary left behind
mkdir -p "$T/ro" && chmod 500 "$T/ro"
if [ "$(id -u)" = 0 ]; then # root writes anywhere; use a path under a regular file instead
    touch "$T/ro/file"
    out="$T/ro/file/x.tsv"
else
    out="$T/ro/x.tsv"
fi
check unwritable 1 "cannot write" -- "$P" features "$T/tet.off" -o "$out"
[ -z "$(ls "$T/ro" | grep -v '^file$')" ] && echo "ok   nothing-half-written" ||
    { echo "FAIL nothing-half-written: $(ls "$T/ro")"; fails=$((fails + 1)); }
check demo-into-file 1 "not a directory" -- "$P" demo-data "$T/tet.off/sub"
# render: a PNG, terminal pictures, and its bad input
segf="$T/demo/data/seg/Benchmark/1/1_0.seg"
check render-png 0 "" -- "$P" render "$m" --seg "$segf" --size 96x64 -o "$T/r.png"
[ -s "$T/r.png" ] && head -c 8 "$T/r.png" | od -c | grep -q "P   N   G" && echo "ok   render-png-file" ||
    { echo "FAIL render-png-file"; fails=$((fails + 1)); }
# outputs into a pipe or through a link: written in place (the pipe stays a pipe), the link kept and its
# file replaced, the file's permission bits kept
mkfifo "$T/fifo"
cat "$T/fifo" >"$T/fromfifo.png" &
"$P" -q render "$m" --size 64x48 -o "$T/fifo" && wait $! && [ -p "$T/fifo" ] && head -c 8 "$T/fromfifo.png" | od -c |
    grep -q "P   N   G" && echo "ok   render-into-pipe" || { echo "FAIL render-into-pipe"; fails=$((fails + 1)); }
rows=$("$P" -q features "$m" -o /dev/stdout | wc -l)
[ "$rows" = $((nf + 1)) ] && echo "ok   features-to-stdout" || { echo "FAIL features-to-stdout: $rows rows"; fails=$((fails + 1)); }
cp "$T/r.png" "$T/kept.png" && chmod 600 "$T/kept.png" && ln -s kept.png "$T/link.png" &&
    "$P" -q render "$m" --size 32x32 -o "$T/link.png" && [ -L "$T/link.png" ] && ! cmp -s "$T/r.png" "$T/kept.png" &&
    [ "$(stat -c %a "$T/kept.png")" = 600 ] && [ -z "$(ls "$T" | grep '\.tmp\.')" ] && echo "ok   render-through-link" ||
    { echo "FAIL render-through-link"; fails=$((fails + 1)); }
check render-term 0 "" -- "$P" render "$m" --term --cols 40 --rows 12 --term-mode mono
[ "$(wc -l <"$T/out")" = 12 ] && echo "ok   render-term-rows" || { echo "FAIL render-term-rows"; fails=$((fails + 1)); }
check render-256 0 "" -- "$P" render "$m" --labels "$T/demo/data/labels/1.labels" --term --cols 30 --rows 10 --term-mode 256
grep -q $'\e\[38;5;' "$T/out" && echo "ok   render-256-codes" || { echo "FAIL render-256-codes"; fails=$((fails + 1)); }
check render-huge 2 "--size: 100000x100000 is outside" -- "$P" render "$m" --size 100000x100000 -o "$T/h.png"
check render-zero 2 "--size: 0x10 is outside" -- "$P" render "$m" --size 0x10 -o "$T/h.png"
head -n 5 "$segf" >"$T/short.seg"
check render-short-seg 3 "short.seg:6: 5 labels for a mesh of $nf faces" -- "$P" render "$m" --seg "$T/short.seg" -o "$T/h.png"
printf '0\n1\nx\n' >"$T/word.seg"
check render-word-seg 3 "word.seg:3: expected one non-negative integer" -- "$P" render "$m" --seg "$T/word.seg" -o "$T/h.png"
check render-no-output 2 "give exactly one of -o OUT.png and --term" -- "$P" render "$m"
check render-bad-mode 2 "--term-mode: expected" -- "$P" render "$m" --term --term-mode sepia
check render-unwritable 1 "cannot write" -- "$P" render "$m" -o "$T/ro/file/x.png"
[ ! -e "$T/h.png" ] && [ -z "$(ls "$T/ro" | grep -v '^file$')" ] && echo "ok   render-nothing-half-written" ||
    { echo "FAIL render-nothing-half-written"; fails=$((fails + 1)); }
# eval: a prediction against ground truths
check eval-self 0 "mean                                       0.0000" -- "$P" eval "$segf" "$segf" --mesh "$m"
check eval-json 0 '"rand_index": 0.000000' -- "$P" eval "$segf" "$segf" --json
check eval-short 3 "short.seg:6: 5 labels for a mesh of $nf faces" -- "$P" eval "$segf" "$T/short.seg" --mesh "$m"
check eval-one-file 2 "usage: peakseg eval" -- "$P" eval "$segf"
# a prediction from a pipe (process substitution) reads as the file does; a folder of predictions needs a tree
# a ground truth's path longer than the table's column keeps its end, where a mesh's files differ
mkdir -p "$T/a/rather/long/folder/of/the/benchmark/humans" && cp "$segf" "$T/a/rather/long/folder/of/the/benchmark/humans/12_10.seg"
check eval-long-path 0 "/benchmark/humans/12_10.seg " -- "$P" eval "$segf" "$T/a/rather/long/folder/of/the/benchmark/humans/12_10.seg"
check eval-from-pipe 0 '"rand_index": 0.000000' -- "$P" eval <(cat "$segf") "$segf" --json
check eval-folder-gt-file 3 "is neither a PSB tree" -- "$P" eval "$T" "$segf"
# train / segment on the two demo creatures, then bad input to both
check train 0 "model written" -- "$P" --threads 2 train "$T/demo" --select auto -o "$T/m.psm" --patches 200 --epochs 5 --iters 1 --seg-out "$T/trseg"
[ "$(wc -l <"$T/trseg/1.seg")" = "$nf" ] && echo "ok   train-seg-out" || { echo "FAIL train-seg-out"; fails=$((fails + 1)); }
check segment 0 "segments" -- "$P" segment -m "$T/m.psm" "$m" -o "$T/segd" --labels
check segment-summary 0 "segment: 1 mesh written to $T/segd in " -- "$P" segment -m "$T/m.psm" "$m" -o "$T/segd" --labels
[ "$(wc -l <"$T/segd/1.seg")" = "$nf" ] && [ -s "$T/segd/1.labels" ] && echo "ok   segment-files" ||
    { echo "FAIL segment-files"; fails=$((fails + 1)); }
# What a library prints stays out of a command's output. METIS prints "Cannot bisect a graph with 0
# vertices!" with printf while it cuts this graded disk (570 triangles whose areas span 10^5) into the
# model's 200 patches: on stderr, and under -q nowhere; stdout stays empty and the .seg is the same
awk 'BEGIN { R = 10; S = 30; pi = atan2(0, -1); print "OFF"; print 1 + R * S, S + 2 * (R - 1) * S, 0; print 0, 0, 0
    for (i = 0; i < R; i++) for (k = 0; k < S; k++) printf "%.17g %.17g 0\n", 2 ^ i * cos(2 * pi * k / S), 2 ^ i * sin(2 * pi * k / S)
    for (k = 0; k < S; k++) print 3, 0, 1 + k, 1 + (k + 1) % S
    for (i = 0; i + 1 < R; i++) for (k = 0; k < S; k++) { a = 1 + i * S + k; e = 1 + i * S + (k + 1) % S; print 3, a, a + S, e + S; print 3, a, e + S, e } }' >"$T/disk.off"
"$P" segment -m "$T/m.psm" "$T/disk.off" -o "$T/dsk" >"$T/dsk.out" 2>"$T/dsk.err" && [ ! -s "$T/dsk.out" ] &&
    grep -q "Cannot bisect" "$T/dsk.err" && "$P" -q segment -m "$T/m.psm" "$T/disk.off" -o "$T/dskq" >"$T/dskq.out" 2>"$T/dskq.err" &&
    [ ! -s "$T/dskq.out" ] && [ ! -s "$T/dskq.err" ] && cmp -s "$T/dsk/disk.seg" "$T/dskq/disk.seg" && echo "ok   library-prints-off-stdout" ||
    { echo "FAIL library-prints-off-stdout: stdout $(head -c 200 "$T/dsk.out")"; fails=$((fails + 1)); }
# ... while the commands' own output is on stdout, and nothing else is; a model written to /dev/stdout (a
# pipe) is the model written to a file
"$P" -q --threads 2 train "$T/demo" --select auto -o /dev/stdout --patches 200 --epochs 5 --iters 1 2>"$T/tp.err" | cat >"$T/tp.psm"
cmp -s "$T/tp.psm" "$T/m.psm" && [ ! -s "$T/tp.err" ] && echo "ok   train-model-to-stdout" || { echo "FAIL train-model-to-stdout"; fails=$((fails + 1)); }
# ... but not onto a terminal (here a pseudo-terminal from script(1)): a model or a PNG there is refused
# before any work, with exit 2
if command -v script >/dev/null; then
    script -qec "'$P' -q train '$T/demo' --select auto -o /dev/stdout --patches 200; echo rc=\$?; '$P' -q render '$T/disk.off' -o /dev/stdout; echo rc=\$?" /dev/null >"$T/tty.out" 2>&1
    grep -q 'train: -o /dev/stdout is a terminal; a model is binary' "$T/tty.out" && grep -q 'render: -o /dev/stdout is a terminal' "$T/tty.out" &&
        [ "$(grep -c 'rc=2' "$T/tty.out")" = 2 ] && [ "$(wc -c <"$T/tty.out")" -lt 400 ] &&
        echo "ok   binary-not-to-terminal" || { echo "FAIL binary-not-to-terminal: $(head -c 300 "$T/tty.out")"; fails=$((fails + 1)); }
else
    echo "skip binary-not-to-terminal: script(1) is not installed"
fi
"$P" info --json "$T/disk.off" >"$T/o1" 2>"$T/e1" && "$P" features "$T/disk.off" >"$T/o2" 2>"$T/e2" &&
    "$P" eval "$T/dsk/disk.seg" "$T/dsk/disk.seg" --json >"$T/o3" 2>"$T/e3" && [ ! -s "$T/e1" ] && [ ! -s "$T/e2" ] && [ ! -s "$T/e3" ] &&
    python3 -c 'import json, sys; assert json.load(open(sys.argv[1]))["faces"] == 570; assert json.load(open(sys.argv[2]))["mean"]["rand_index"] == 0' "$T/o1" "$T/o3" &&
    [ "$(wc -l <"$T/o2")" = 571 ] && echo "ok   output-on-stdout" || { echo "FAIL output-on-stdout"; fails=$((fails + 1)); }
# a path naming a descriptor is written through it, at its offset, so what the redirection's file holds
# before and after stays; a descriptor not open, or open only for reading, is refused
{ echo first; "$P" -q features "$T/disk.off" -o /dev/stdout; echo last; } >"$T/fd.tsv" 2>"$T/fd.err"
"$P" -q features "$T/disk.off" -o /dev/fd/97 >"$T/fd97.out" 2>&1
rc97=$?
"$P" -q features "$T/disk.off" -o /dev/stdin <"$T/fd.tsv" >"$T/fd0.out" 2>&1
rc0=$?
[ "$(head -1 "$T/fd.tsv")" = first ] && [ "$(tail -1 "$T/fd.tsv")" = last ] && [ ! -s "$T/fd.err" ] &&
    sed '1d;$d' "$T/fd.tsv" | cmp -s - "$T/o2" && [ $rc97 = 1 ] && grep -q '/dev/fd/97: cannot write: descriptor 97 is not open' "$T/fd97.out" &&
    [ $rc0 = 1 ] && grep -q 'descriptor 0 is open for reading only' "$T/fd0.out" && [ "$(head -1 "$T/fd.tsv")" = first ] &&
    echo "ok   output-through-descriptor" || { echo "FAIL output-through-descriptor"; fails=$((fails + 1)); }
# a mesh from a pipe (no extension to go by): OFF content is read, as from the file; other content is refused
"$P" info "$T/disk.off" | sed 1d >"$T/pi1" && cat "$T/disk.off" | "$P" info /dev/stdin >"$T/pi2" &&
    head -1 "$T/pi2" | grep -q '/dev/stdin (OFF, native reader)' && sed 1d "$T/pi2" | cmp -s - "$T/pi1" &&
    "$P" -q render "$T/disk.off" --size 64x64 -o "$T/pr1.png" && "$P" -q render <(cat "$T/disk.off") --size 64x64 -o "$T/pr2.png" &&
    cmp -s "$T/pr1.png" "$T/pr2.png" && ! printf 'ply\n' | "$P" info /dev/stdin 2>"$T/pi3" && grep -q 'content is not OFF' "$T/pi3" &&
    echo "ok   mesh-from-pipe" || { echo "FAIL mesh-from-pipe"; fails=$((fails + 1)); }
# "-" is stdin for an input and stdout for an output, as in most Unix tools (before, "-o -" made a file "-")
(cd "$T" && "$P" info - <disk.off | sed 1d | cmp -s - pi1 && "$P" -q features disk.off -o - | cmp -s - o2 && [ ! -e ./- ] &&
    "$P" -q render - --size 64x64 -o - <disk.off | cmp -s - pr1.png && "$P" -q segment -m m.psm - -o dash <disk.off &&
    cmp -s dash/stdin.seg dsk/disk.seg && "$P" -q eval - dsk/disk.seg --json <dash/stdin.seg | grep -q '"rand_index": 0.000000' &&
    "$P" -q train demo --select auto -o - --patches 200 --epochs 5 --iters 1 | cmp -s - m.psm) &&
    echo "ok   dash-is-stdin-and-stdout" || { echo "FAIL dash-is-stdin-and-stdout"; fails=$((fails + 1)); }
# the legend of the .labels files (not written without --labels): unnamed labels as label<ID>; every id in
# a .labels file is in it
kl=$(sort -un "$T/segd/1.labels" | awk '{print $1}')
legend_ok=1
for l in $kl; do grep -q "^$l	label$l\$" "$T/segd/label-names.txt" || legend_ok=0; done
[ -n "$kl" ] && [ $legend_ok = 1 ] && echo "ok   segment-legend" ||
    { echo "FAIL segment-legend"; fails=$((fails + 1)); }
# with the crease split, a label cut at a crease loop is two segments in .seg but one label in .labels: the
# .labels ids stay the model's (all in the legend) and the two files' partitions differ
"$P" -q --threads 2 train "$T/demo" --select auto -o "$T/msc.psm" --patches 200 --epochs 5 --iters 1 --split-crease 12 &&
    "$P" -q segment -m "$T/msc.psm" "$m" -o "$T/segsc" --labels || { echo "FAIL segment-split-run"; fails=$((fails + 1)); }
kl=$(sort -un "$T/segsc/1.labels" | awk '{print $1}'); legend_ok=1
for l in $kl; do grep -q "^$l	" "$T/segsc/label-names.txt" || legend_ok=0; done
sc_ri=$("$P" -q eval "$T/segsc/1.labels" "$T/segsc/1.seg" --mesh "$m" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["mean"]["rand_index"])')
[ -n "$kl" ] && [ $legend_ok = 1 ] && python3 -c "import sys; sys.exit(not float('$sc_ri') > 0)" &&
    echo "ok   segment-split-labels" || { echo "FAIL segment-split-labels"; fails=$((fails + 1)); }
# the clean-up replaced for one run: the model's own values give its files byte for byte; without the
# crease split the segments are exactly the labels' connected pieces; a larger share never gives more
# pieces, and at 0.2 every piece holds a fifth of the surface (at most five on the one-piece creature)
"$P" -q segment -m "$T/msc.psm" "$m" -o "$T/sego" --labels --min-segment 0.001 --merge-flat 0 --split-crease 12 &&
    cmp -s "$T/sego/1.seg" "$T/segsc/1.seg" && cmp -s "$T/sego/1.labels" "$T/segsc/1.labels" &&
    echo "ok   segment-cleanup-same" || { echo "FAIL segment-cleanup-same"; fails=$((fails + 1)); }
"$P" -q segment -m "$T/msc.psm" "$m" -o "$T/sego0" --labels --split-crease 0 &&
    ! cmp -s "$T/sego0/1.seg" "$T/segsc/1.seg" &&
    "$P" -q eval "$T/sego0/1.labels" "$T/sego0/1.seg" --mesh "$m" --json |
    python3 -c 'import json,sys; sys.exit(json.load(sys.stdin)["mean"]["rand_index"] != 0)' &&
    echo "ok   segment-cleanup-nosplit" || { echo "FAIL segment-cleanup-nosplit"; fails=$((fails + 1)); }
prev=999999; mono=1
for share in 0 0.01 0.05 0.2; do
    "$P" -q segment -m "$T/msc.psm" "$m" -o "$T/segm$share" --min-segment $share || mono=0
    ns=$(sort -u "$T/segm$share/1.seg" | wc -l)
    [ "$ns" -le "$prev" ] || mono=0
    prev=$ns
done
[ $mono = 1 ] && [ "$prev" -le 5 ] && [ "$(sort -u "$T/segm0/1.seg" | wc -l)" -gt "$prev" ] &&
    echo "ok   segment-cleanup-shares" || { echo "FAIL segment-cleanup-shares: $prev"; fails=$((fails + 1)); }
check segment-cleanup-range 2 "--min-segment" -- "$P" segment -m "$T/msc.psm" "$m" -o "$T/segx" --min-segment 0.7
# render with both: coloured by label, lines between segments too: not the labels' picture alone
"$P" -q render "$m" --labels "$T/segsc/1.labels" --seg "$T/segsc/1.seg" -o "$T/both.png" &&
    "$P" -q render "$m" --labels "$T/segsc/1.labels" -o "$T/labonly.png" && ! cmp -s "$T/both.png" "$T/labonly.png" &&
    echo "ok   render-labels-and-seg" || { echo "FAIL render-labels-and-seg"; fails=$((fails + 1)); }
check render-seg-twice 2 "--seg given twice" -- "$P" render "$m" --seg "$T/segsc/1.seg" --seg "$T/segsc/1.seg" -o "$T/x.png"
check segment-shard 0 "" -- "$P" segment -m "$T/m.psm" "$T/demo" -o "$T/shard" --shard 2/2
[ -e "$T/shard/2.seg" ] && [ ! -e "$T/shard/1.seg" ] && [ ! -e "$T/shard/label-names.txt" ] && echo "ok   segment-shard-files" ||
    { echo "FAIL segment-shard-files"; fails=$((fails + 1)); }
# --tune-folds: the clean-up tuned on folds that never saw their shapes, the folds' networks kept; the same
# model on one thread or two; fold counts that cannot work are refused before any training
check train-tune 0 "the clean-up is tuned" -- "$P" --threads 2 train "$T/demo" --select auto -o "$T/mt.psm" --patches 200 --epochs 5 --iters 1 --tune-folds 2
check train-tune-1thread 0 "model written" -- "$P" --threads 1 train "$T/demo" --select auto -o "$T/mt1.psm" --patches 200 --epochs 5 --iters 1 --tune-folds 2
cmp -s "$T/mt.psm" "$T/mt1.psm" && ! cmp -s "$T/mt.psm" "$T/m.psm" && echo "ok   train-tune-any-threads" ||
    { echo "FAIL train-tune-any-threads"; fails=$((fails + 1)); }
check segment-tuned 0 "segments" -- "$P" segment -m "$T/mt.psm" "$m" -o "$T/segt"
check train-tune-one 2 "--tune-folds: 0 (off) or 2 to 16 folds, got 1" -- "$P" train "$T/demo" --select auto --tune-folds 1 -o "$T/x.psm"
check train-tune-nets 2 "the model would hold 40 networks, at most 32" -- "$P" train "$T/demo" --select auto --nets 8 --tune-folds 4 -o "$T/x.psm"
check train-tune-shapes 2 "--tune-folds 3: 2 training shapes" -- "$P" train "$T/demo" --select auto --tune-folds 3 -o "$T/x.psm"
check train-session-options 2 "no engine options" -- "$P" train --session "$T" --nets 2 -o "$T/x.psm"
[ ! -e "$T/x.psm" ] && echo "ok   train-tune-nothing-written" || { echo "FAIL train-tune-nothing-written"; fails=$((fails + 1)); }
# --tune-ref DIR: painted segmentations (DIR/<name>.seg) where there are some, trained labels elsewhere
mkdir -p "$T/ref" "$T/noref" && cp "$T/demo/data/seg/Benchmark/1/1_0.seg" "$T/ref/1.seg"
check train-tune-ref 0 "tuned against 1 painted segmentation from $T/ref, the other 1 shapes' trained labels" -- \
    "$P" train "$T/demo" --select auto -o "$T/mr.psm" --patches 200 --epochs 5 --iters 1 --tune-folds 2 --tune-ref "$T/ref"
check segment-tuned-ref 0 "segments" -- "$P" segment -m "$T/mr.psm" "$m" -o "$T/segr"
head -n 5 "$T/demo/data/seg/Benchmark/1/1_0.seg" >"$T/ref/2.seg"
check train-tune-ref-short 3 "2.seg:6: 5 labels for a mesh of" -- "$P" train "$T/demo" --select auto -o "$T/x.psm" --patches 200 --tune-folds 2 --tune-ref "$T/ref"
check train-tune-ref-none 3 "no <name>.seg for any of the 2 training shapes" -- "$P" train "$T/demo" --select auto -o "$T/x.psm" --patches 200 --tune-folds 2 --tune-ref "$T/noref"
check train-tune-ref-no-folds 2 "give --tune-folds F too" -- "$P" train "$T/demo" --select auto -o "$T/x.psm" --tune-ref "$T/ref"
[ ! -e "$T/x.psm" ] && echo "ok   train-tune-ref-nothing-written" || { echo "FAIL train-tune-ref-nothing-written"; fails=$((fails + 1)); }
check train-one 2 "at least 2 are needed" -- "$P" train "$m" --select auto -o "$T/x.psm"
# an output that cannot be written is refused before the training, not after it
check train-out-no-folder 1 "x.psm: cannot write: $T/nodir is not a folder that exists" -- "$P" train "$T/demo" --select auto -o "$T/nodir/x.psm"
! grep -q "patches" "$T/err" && echo "ok   train-out-refused-first" || { echo "FAIL train-out-refused-first"; fails=$((fails + 1)); }
check train-out-folder 1 "$T: cannot write: it is a folder" -- "$P" train "$T/demo" --select auto -o "$T"
check train-seg-out-blocked 1 "sub: cannot create the folder: $T/tet.off is not a folder" -- "$P" train "$T/demo" --select auto -o "$T/x.psm" --seg-out "$T/tet.off/sub"
[ ! -e "$T/x.psm" ] && echo "ok   train-seg-out-nothing-written" || { echo "FAIL train-seg-out-nothing-written"; fails=$((fails + 1)); }
check train-session-out-no-folder 1 "cannot write: $T/nodir is not a folder that exists" -- "$P" train --session "$T" -o "$T/nodir/x.psm"
# meshes of two categories, as a PSB tree's ids tell them (1, 2 Human; 21 Cup): a model learns one category
mkdir -p "$T/mix/data/off" && cp "$m" "$T/mix/data/off/1.off" && cp "$T/demo/data/off/2.off" "$T/mix/data/off/2.off" &&
    cp "$m" "$T/mix/data/off/21.off"
check train-mixed-categories 2 "these meshes are of 2 PSB categories by their ids (Human: 1.off, Cup: 21.off)" -- \
    "$P" train "$T/mix" --select auto -o "$T/x.psm"
check train-mixed-files 2 "2 PSB categories by their ids" -- "$P" train "$T/mix/data/off/2.off" "$T/mix/data/off/21.off" --select auto -o "$T/x.psm"
[ ! -e "$T/x.psm" ] && echo "ok   train-mixed-nothing-written" || { echo "FAIL train-mixed-nothing-written"; fails=$((fails + 1)); }
check train-category 0 "model written" -- "$P" train "$T/mix" --category human --select auto -o "$T/xc.psm" --patches 200 --epochs 5 --iters 1
check train-category-all 0 "model written" -- "$P" train "$T/mix" --category all --select auto -o "$T/xa.psm" --patches 200 --epochs 5 --iters 1
check train-category-none 3 "no meshes of Hand (expected data/off/181.off ... 200.off)" -- "$P" train "$T/mix" --category Hand --select auto -o "$T/x.psm"
check segment-mixed-categories 2 "2 PSB categories by their ids (Human: 1.off, Cup: 21.off)" -- "$P" segment -m "$T/xc.psm" "$T/mix" -o "$T/mixo"
[ ! -e "$T/mixo" ] && echo "ok   segment-mixed-nothing-written" || { echo "FAIL segment-mixed-nothing-written"; fails=$((fails + 1)); }
check segment-category 0 "21.off" -- "$P" segment -m "$T/xc.psm" "$T/mix" --category Cup -o "$T/mixo"
[ -s "$T/mixo/21.seg" ] && [ ! -e "$T/mixo/1.seg" ] && echo "ok   segment-category-files" || { echo "FAIL segment-category-files"; fails=$((fails + 1)); }
check train-category-session 2 "no meshes, --select, --seg-out, --tune-ref or --category" -- "$P" train --session "$T" --category Cup -o "$T/x.psm"
check train-bad-select 2 "--select: expected" -- "$P" train "$T/demo" --select maybe -o "$T/x.psm"
printf '0\n1.5\n' >"$T/cbad.txt" && printf '3\n7\n3\n' >"$T/cdup.txt"
check train-centres-bad-line 3 "cbad.txt:2: expected one non-negative integer" -- "$P" train "$T/demo" --select "centers:$T/cbad.txt" -o "$T/x.psm"
check train-centres-twice 2 "centre 3 is given twice (the 1st and the 3rd)" -- "$P" train "$T/demo" --select "centers:$T/cdup.txt" -o "$T/x.psm" --patches 50
check train-empty-box 2 "at least 2 are needed" -- "$P" train "$T/demo" --select box:0,1e30 -o "$T/x.psm" --patches 50
# the descriptor weights: three (the anisotropy keeps its default) or four, each in 0..100
check train-bad-weights 2 "--weights: expected AGD,SDF,GC[,ANISO[,TUBE]]" -- "$P" train "$T/demo" --weights 1,1,1,1,1,1 -o "$T/x.psm"
check train-bad-weights2 2 "--weights: expected AGD,SDF,GC[,ANISO[,TUBE]]" -- "$P" train "$T/demo" --weights 1,1 -o "$T/x.psm"
check train-bad-weights3 2 "--weights: expected AGD,SDF,GC[,ANISO[,TUBE]]" -- "$P" train "$T/demo" --weights 1,1,1,-2 -o "$T/x.psm"
head -c 100 "$T/m.psm" >"$T/trunc.psm"
check segment-truncated-model 3 "trunc.psm: truncated model" -- "$P" segment -m "$T/trunc.psm" "$m" -o "$T/segd"
check segment-foreign-model 3 "not a peakseg model" -- "$P" segment -m "$m" "$m" -o "$T/segd"
check segment-bad-shard 2 "--shard: expected K/N" -- "$P" segment -m "$T/m.psm" "$m" -o "$T/segd" --shard 3/2
# a batch: the meshes run side by side, one per thread, but files and messages (in mesh order) are the
# same for any thread count; a bad mesh is reported by name and the others are still written
m2="$T/demo/data/off/2.off"
"$P" --threads 1 segment -m "$T/m.psm" "$m" "$m2" "$T/bad.off" "$T/tet.off" -o "$T/batch1" 2>"$T/batch1.err"
rc1=$?
"$P" --threads 2 segment -m "$T/m.psm" "$m" "$m2" "$T/bad.off" "$T/tet.off" -o "$T/batch2" 2>"$T/batch2.err"
rc2=$?
[ $rc1 = 3 ] && [ $rc2 = 3 ] && cmp -s "$T/batch1.err" "$T/batch2.err" && diff -r "$T/batch1" "$T/batch2" >/dev/null &&
    [ -s "$T/batch2/1.seg" ] && [ -s "$T/batch2/2.seg" ] && [ -s "$T/batch2/tet.seg" ] && [ ! -e "$T/batch2/bad.seg" ] &&
    grep -q "bad.off:6: face 0 refers to vertex 7" "$T/batch2.err" && grep -q "1 of 4 meshes failed" "$T/batch2.err" &&
    [ "$(grep -n 'bad.off' "$T/batch2.err" | cut -d: -f1 | head -1)" = 3 ] && echo "ok   segment-batch" ||
    { echo "FAIL segment-batch: rc $rc1 $rc2: $(cat "$T/batch2.err")"; fails=$((fails + 1)); }
# two meshes whose names differ only by folder would write one file (in parallel, whichever ends last)
mkdir -p "$T/other" && cp "$m2" "$T/other/1.off"
check segment-same-stem 2 "$T/other/1.off would both write $T/dup/1.seg" -- "$P" segment -m "$T/m.psm" "$m" "$T/other/1.off" -o "$T/dup"
[ ! -e "$T/dup" ] && echo "ok   segment-same-stem-nothing" || { echo "FAIL segment-same-stem-nothing"; fails=$((fails + 1)); }
check bench-no-category 3 "no category found" -- "$P" bench psb "$T/demo"
check bench-usage 2 "usage: peakseg bench" -- "$P" bench coco "$T/demo"
check bench-coseg-none 3 "no category found (expected at least 4 meshes shapes/<id>.off)" -- "$P" bench coseg "$T/demo"
# COSEG's layout: demo-data writes it (the same meshes, the part types from 1 as gt/); bench coseg runs each
# set folder. A COSEG copy of a PSB category whose gt/ is the PSB segments + 1 scores exactly as the PSB
# layout does (the same split, ids and 1-RI); on the semantic gt/, the JSON's accuracy is eval's label
# accuracy of the written .labels (COSEG style) and its 1-RI is eval's of the written .seg
"$P" -q demo-data "$T/cs/Creature" --count 6 --seed 11 --faces 6000 --layout coseg &&
"$P" -q demo-data "$T/ps" --count 6 --seed 11 --faces 6000 || { echo "FAIL demo-data-coseg"; fails=$((fails + 1)); }
mkdir -p "$T/cp/Copy/gt" && cp -r "$T/cs/Creature/shapes" "$T/cp/Copy/" && for cf in "$T"/ps/data/off/*.off; do
    ci=$(basename "$cf" .off); awk '{ print $1 + 1 }' "$T/ps/data/seg/Benchmark/$ci/${ci}_0.seg" >"$T/cp/Copy/gt/$ci.seg"; done
[ "$(sort -n "$T/cs/Creature/gt/1.seg" | head -1)" = 1 ] && cmp -s "$T/cs/Creature/shapes/2.off" "$T/ps/data/off/2.off" &&
    [ ! -e "$T/cs/Creature/data" ] && grep -qx '3	leg' "$T/cs/Creature/gt/part_names.txt" &&
    echo "ok   demo-data-coseg-layout" || { echo "FAIL demo-data-coseg-layout"; fails=$((fails + 1)); }
CQ="--patches 150 --epochs 8 --iters 2 --grid 6"
"$P" -q bench category "$T/ps" $CQ --json "$T/bp.json" --out "$T/bpo" >"$T/bp.txt" 2>&1
"$P" -q bench coseg "$T/cp" $CQ --json "$T/bc.json" >"$T/bc.txt" 2>&1
"$P" -q bench coseg "$T/cs" $CQ --json "$T/bs.json" --out "$T/bso" >"$T/bs.txt" 2>&1
# (with the JSON on stdout after the table, stdout a regular file: the JSON written through the descriptor
# keeps the table before it, where a rename over the redirection's file kept only the JSON; nothing on
# stderr under -q)
"$P" -q bench category "$T/cs/Creature" $CQ --json /dev/stdout 2>"$T/bs1.txt" >"$T/bs1.out"
python3 - "$T" <<'PY' && echo "ok   bench-json-stdout" || { echo "FAIL bench-json-stdout"; fails=$((fails + 1)); }
import sys
T = sys.argv[1]
lines = open(f"{T}/bs1.out").read().splitlines()
assert lines[0].startswith("category ") and lines[1].startswith("Category ") and open(f"{T}/bs1.txt").read() == ""
j = next(i for i, l in enumerate(lines) if l.startswith("{"))
assert lines[j - 1].startswith("mean ") and j == len(lines) - 1, lines
open(f"{T}/bs1.json", "w").write(lines[j] + "\n")
PY
python3 - "$T" <<'PY' && echo "ok   bench-coseg" || { echo "FAIL bench-coseg"; fails=$((fails + 1)); }
import json, sys
T = sys.argv[1]
p, c, s, s1 = (json.load(open(f"{T}/{n}.json"))["categories"] for n in ("bp", "bc", "bs", "bs1"))
assert len(p) == len(c) == len(s) == len(s1) == 1 and c[0]["name"] == "Copy" and s[0]["name"] == "Creature"
p, c, s, s1 = p[0], c[0], s[0], s1[0]
for k in ("train_ids", "test_ids"):
    assert p[k] == c[k] == s[k], k
for part in ("train", "test"):  # accuracy differs: COSEG's compares labels, PSB's segments
    for m in ("rand_index", "cut_discrepancy", "hamming", "gce"):
        assert p[part][m] == c[part][m], (part, m)
    assert s[part] == s1[part], part  # bench category on one COSEG set: the same run
PY
# SUM + eval's --json mean KEY; and whether a bench JSON's test 1-RI and accuracy are N shapes' sums' means
add_mean() { python3 -c 'import json,sys; print(float(sys.argv[1]) + json.loads(sys.argv[2])["mean"][sys.argv[3]])' "$1" "$2" "$3"; }
test_scores_are() {
    python3 -c '
import json, sys
t = json.load(open(sys.argv[1]))["categories"][0]["test"]
n, ri, acc = int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
assert n >= 1 and abs(t["rand_index"] - ri / n) < 2e-6 and abs(t["accuracy"] - acc / n) < 2e-6, (t, ri / n, acc / n)
' "$@"
}
# the JSON's test scores, recomputed by eval from the files bench coseg wrote
cok=1; cn=0; sri=0; sacc=0 # (own names: m, g and the like are the script's)
for ci in $(python3 -c 'import json,sys; print(*json.load(open(sys.argv[1]))["categories"][0]["test_ids"])' "$T/bs.json"); do
    cg="$T/cs/Creature/gt/$ci.seg"; cm="$T/cs/Creature/shapes/$ci.off"
    ca=$("$P" -q eval "$T/bso/Creature/$ci.labels" "$cg" --mesh "$cm" --json) || cok=0
    cr=$("$P" -q eval "$T/bso/Creature/$ci.seg" "$cg" --mesh "$cm" --json) || cok=0
    sacc=$(add_mean "$sacc" "$ca" accuracy)
    sri=$(add_mean "$sri" "$cr" rand_index)
    cn=$((cn + 1))
done
test_scores_are "$T/bs.json" "$cn" "$sri" "$sacc" && [ $cok = 1 ] && echo "ok   bench-coseg-eval" || { echo "FAIL bench-coseg-eval"; fails=$((fails + 1)); }
# PSB layout: the JSON's test 1-RI and accuracy are eval's of the written .seg files against the humans
pok=1; pn=0; pri=0; pacc=0
pname=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["categories"][0]["name"])' "$T/bp.json")
for ci in $(python3 -c 'import json,sys; print(*json.load(open(sys.argv[1]))["categories"][0]["test_ids"])' "$T/bp.json"); do
    pe=$("$P" -q eval "$T/bpo/$pname/$ci.seg" "$T"/ps/data/seg/Benchmark/"$ci"/*.seg --mesh "$T/ps/data/off/$ci.off" --json) || pok=0
    pri=$(add_mean "$pri" "$pe" rand_index)
    pacc=$(add_mean "$pacc" "$pe" accuracy)
    pn=$((pn + 1))
done
test_scores_are "$T/bp.json" "$pn" "$pri" "$pacc" && [ $pok = 1 ] && echo "ok   bench-psb-eval" || { echo "FAIL bench-psb-eval"; fails=$((fails + 1)); }
# eval of a whole folder against the tree: each mesh exactly as eval of its files scores it, the category
# named by its folder, and the test shapes' mean the bench JSON's test scores; the COSEG set's likewise
"$P" -q eval "$T/bpo" "$T/ps" --json >"$T/ef.json" 2>"$T/ef.err" && "$P" -q eval "$T/bpo" "$T/ps" >"$T/ef.txt" 2>&1 &&
"$P" -q eval "$T/bso/Creature" "$T/cs/Creature" --json >"$T/efc.json" 2>&1
efr=$?
for ci in $(python3 -c 'import json,sys; print(*[m["id"] for m in json.load(open(sys.argv[1]))["meshes"]])' "$T/ef.json"); do
    "$P" -q eval "$T/bpo/$pname/$ci.seg" "$T"/ps/data/seg/Benchmark/"$ci"/*.seg --mesh "$T/ps/data/off/$ci.off" --json >"$T/efone.$ci" || efr=1
done
for ci in $(python3 -c 'import json,sys; print(*[m["id"] for m in json.load(open(sys.argv[1]))["meshes"]])' "$T/efc.json"); do
    "$P" -q eval "$T/bso/Creature/$ci.seg" "$T/cs/Creature/gt/$ci.seg" --mesh "$T/cs/Creature/shapes/$ci.off" --json >"$T/efcone.$ci" || efr=1
    "$P" -q eval "$T/bso/Creature/$ci.labels" "$T/cs/Creature/gt/$ci.seg" --mesh "$T/cs/Creature/shapes/$ci.off" --json >"$T/efclab.$ci" || efr=1
done
python3 - "$T" "$pname" "$efr" <<'PY' && echo "ok   eval-folder" || { echo "FAIL eval-folder"; fails=$((fails + 1)); }
import json, sys
T, pname, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
assert rc == 0
keys = ("rand_index", "cut_discrepancy", "hamming", "gce", "lce", "accuracy")
for fj, one, n in (("ef", "efone", 6), ("efc", "efcone", 6)):
    d = json.load(open(f"{T}/{fj}.json"))
    assert len(d["meshes"]) == n and [m["id"] for m in d["meshes"]] == sorted(m["id"] for m in d["meshes"])
    for m in d["meshes"]:
        e = json.load(open(f"{T}/{one}.{m['id']}"))
        assert m["humans"] == len(e["ground_truths"]), m
        for k in keys:  # COSEG's accuracy: of the .labels beside the .seg, against gt's labels
            want = json.load(open(f"{T}/efclab.{m['id']}"))["mean"][k] if fj == "efc" and k == "accuracy" else e["mean"][k]
            assert m[k] == want, (fj, m["id"], k, m[k], want)
assert [c["name"] for c in json.load(open(f"{T}/ef.json"))["categories"]] == [pname]
assert [c["name"] for c in json.load(open(f"{T}/efc.json"))["categories"]] == ["Creature"]
for fj, bj in (("ef", "bp"), ("efc", "bs")):
    d = json.load(open(f"{T}/{fj}.json"))
    cat = json.load(open(f"{T}/{bj}.json"))["categories"][0]
    by = {m["id"]: m for m in d["meshes"]}
    for part in ("train", "test"):
        ids = cat[part + "_ids"]
        for k in ("rand_index", "hamming", "gce", "accuracy"):
            mean = sum(by[i][k] for i in ids) / len(ids)
            assert abs(mean - cat[part][k]) < 2e-6, (fj, part, k, mean, cat[part][k])
rows = open(f"{T}/ef.txt").read().splitlines()
assert rows[0].split()[:4] == ["category", "mesh", "humans", "1-RI"] and rows[-1].startswith(pname) and "mean of 6" in rows[-1]
PY
mkdir -p "$T/efb/a" "$T/efb/b" "$T/efe" "$T/efn"
cp "$T/bpo/$pname/1.seg" "$T/efb/a/1.seg" && cp "$T/bpo/$pname/1.seg" "$T/efb/b/1.seg"
cp "$T/bpo/$pname/1.seg" "$T/efn/one.seg"
check eval-folder-twice 2 "are both predictions of mesh 1" -- "$P" eval "$T/efb" "$T/ps"
check eval-folder-bad-name 3 "efn/one.seg: a prediction is named by its mesh's id" -- "$P" eval "$T/efn" "$T/ps"
check eval-folder-empty 3 "holds no prediction" -- "$P" eval "$T/efe" "$T/ps"
check eval-folder-not-tree 3 "is neither a PSB tree" -- "$P" eval "$T/bpo" "$T/efe"
check eval-folder-set-slash 0 "Creature   mean of 6" -- "$P" eval "$T/bso/Creature" "$T/cs/Creature/"
mkdir -p "$T/efl" && cp -r "$T/bpo/$pname" "$T/efl/AVeryLongCategoryName"
check eval-folder-long-name 0 "AVeryLongCategoryName mean of 6 " -- "$P" eval "$T/efl" "$T/ps"
check eval-folder-mesh 2 "no --mesh" -- "$P" eval "$T/bpo" "$T/ps" --mesh "$T/ps/data/off/1.off"
rm "$T/efb/b/1.seg" && cp "$T/bpo/$pname/1.seg" "$T/efb/b/99.seg"
check eval-folder-no-mesh 3 "99.off: cannot open" -- "$P" eval "$T/efb" "$T/ps"
rm "$T/efb/b/99.seg" && head -3 "$T/bpo/$pname/1.seg" >"$T/efb/b/2.seg"
check eval-folder-short 3 "efb/b/2.seg:4:" -- "$P" eval "$T/efb" "$T/ps"
check bench-coseg-one-set 0 "Creature " -- "$P" bench coseg "$T/cs/Creature/" $CQ
cp -r "$T/cs" "$T/cbad" && head -5 "$T/cs/Creature/gt/2.seg" >"$T/cbad/Creature/gt/2.seg"
check bench-coseg-bad-gt 3 "cbad/Creature/gt/2.seg:6: 5 labels for a mesh of" -- "$P" bench coseg "$T/cbad" $CQ
rm "$T/cbad/Creature/gt/2.seg"
check bench-coseg-no-gt 3 "mesh 2 has no human segmentation (gt/<id>.seg)" -- "$P" bench coseg "$T/cbad" $CQ
check bench-coseg-no-root 3 "cannot open" -- "$P" bench coseg "$T/nowhere"
# the simulated user's variant picking on a small generated category (4 train, 1 test)
"$P" -q demo-data "$T/cat5" --count 5 --seed 11 || { echo "FAIL demo-data-5"; fails=$((fails + 1)); }
check bench-pick-preview 0 "merge-flat" -- "$P" bench category "$T/cat5" --try-weights 0.3,1,0.15/1,1,1:closest \
    --pick-variant preview --try-merge-flat 0,4 --json "$T/b.json" --patches 200
# valid JSON (a category of our own has no paper score: null, not nan); meson's python3 is always there
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$T/b.json" &&
    grep -q '"merge_flat_degrees"' "$T/b.json" && grep -q '"weights"' "$T/b.json" && grep -q "kept" "$T/out" &&
    echo "ok   bench-pick-json" || { echo "FAIL bench-pick-json"; fails=$((fails + 1)); }
# in a terminal narrower than the table (COLUMNS, as a terminal sets it) the table narrows: the same scores,
# the counts and seconds in a note, every line within 80 columns; a pipe keeps the wide table
cp "$T/out" "$T/bwide"
COLUMNS=80 "$P" bench category "$T/cat5" --try-weights 0.3,1,0.15/1,1,1:closest --pick-variant preview \
    --try-merge-flat 0,4 --json "$T/b80.json" --patches 200 >"$T/bnarrow" 2>/dev/null
[ "$(wc -L <"$T/bnarrow")" -le 80 ] && [ "$(wc -L <"$T/bwide")" -gt 80 ] && ! head -1 "$T/bnarrow" | grep -q seconds &&
    head -1 "$T/bwide" | grep -q seconds && grep -q '^ *[0-9]* labels, [0-9]* box moves, preview ' "$T/bnarrow" &&
    [ "$(awk 'NR==2 {print $1,$2,$3,$6,$7,$8,$9,$10}' "$T/bnarrow")" = "$(awk 'NR==2 {print $1,$2,$3,$6,$7,$8,$9,$10}' "$T/bwide")" ] &&
    echo "ok   bench-narrow-table" || { echo "FAIL bench-narrow-table"; fails=$((fails + 1)); }
check bench-bad-pick 2 "--pick-variant: expected trained or preview" -- "$P" bench category "$T/cat5" --pick-variant best
# Ctrl-C during a command: it ends by the signal (130) and leaves no temporary file behind
timeout --preserve-status -s INT 0.7 "$P" -q bench category "$T/cat5" --out "$T/intr" --json "$T/intr.json" >/dev/null 2>&1
rc_int=$?
[ $rc_int = 130 ] && [ -z "$(find "$T" -name '*.tmp.*')" ] && echo "ok   sigint-clean" ||
    { echo "FAIL sigint-clean: rc $rc_int, $(find "$T" -name '*.tmp.*' | head -3)"; fails=$((fails + 1)); }
check bench-bad-flat 2 "--try-merge-flat: expected" -- "$P" bench category "$T/cat5" --try-merge-flat 0,95
check bench-bad-grid 2 "--grid: expected an integer" -- "$P" bench category "$T/cat5" --grid 1
check bench-json-unwritable 1 "x.json: cannot write: $T/nodir is not a folder that exists" -- "$P" bench category "$T/cat5" --json "$T/nodir/x.json"
[ ! -s "$T/out" ] && echo "ok   bench-json-refused-first" || { echo "FAIL bench-json-refused-first"; fails=$((fails + 1)); }
# per-shape refinement with its own soft rows, a heavier prior and the clean-up tuned on the model's
# segmentations of the training shapes: runs, reports a preview and the thresholds kept (from its grid)
check bench-refine-prior 0 "clean-up: min-segment" -- "$P" bench category "$T/cat5" --refine --prior-weight 10 \
    --tune-post --try-rates 1,4 --face-gamma 2 --patches 200 --json "$T/rj.json"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["categories"][0]; assert 0 <= c["preview_rand_index"] < 1 and c["labels"] >= 2 and c["min_segment"] in (0.001, 0.003, 0.01, 0.02) and c["merge_flat_degrees"] in (0, 2, 4) and c["neighbour_rate"] in (0.01, 0.04)' \
    "$T/rj.json" && echo "ok   bench-refine-prior-json" || { echo "FAIL bench-refine-prior-json"; fails=$((fails + 1)); }
# the refinement that also tries the workstation's `v` (clusters matched to label means), with the tuned
# joins and smoothness: runs and reports what it kept
check bench-refine-means 0 "face-level smoothness" -- "$P" bench category "$T/cat5" --refine-means --tune-join \
    --tune-smooth --patches 200 --json "$T/rm.json"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["categories"][0]; assert 0 <= c["preview_rand_index"] < 1 and c["face_gamma"] in (0.5, 1, 2, 4) and 0 <= c["labels_joined"] < c["labels"]' \
    "$T/rm.json" && echo "ok   bench-refine-means-json" || { echo "FAIL bench-refine-means-json"; fails=$((fails + 1)); }
check bench-bad-rates 2 "--try-rates: expected up to 4 percentages" -- "$P" bench category "$T/cat5" --try-rates 2,60
check bench-bad-try-weights 2 "--try-weights: expected A,S,G[,T[,U]]" -- "$P" bench category "$T/cat5" --try-weights 1,1,0
check bench-bad-try-weights6 2 "--try-weights: expected A,S,G[,T[,U]]" -- "$P" bench category "$T/cat5" --try-weights 1,1,1,1,1,1
# the crease split for training shapes, with previews scored after it: runs and reports the split the
# tuned clean-up kept (one of its candidates)
check bench-split 0 "crease split" -- "$P" bench category "$T/cat5" --split-crease 12 --preview-split --tune-post \
    --patches 200 --json "$T/sp.json"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["categories"][0]; assert c["split_crease_degrees"] in (0, 5, 8, 12, 18, 30) and 0 <= c["preview_rand_index"] < 1' \
    "$T/sp.json" && echo "ok   bench-split-json" || { echo "FAIL bench-split-json"; fails=$((fails + 1)); }
check bench-bad-split 2 "--split-crease: expected" -- "$P" bench category "$T/cat5" --split-crease 200
# a training shape's final segmentation: its labels (the default), the model's, or the user's pick of the
# two; test shapes are segmented alike whichever it is, and the count of model-made training shapes is
# recorded (all of them for `model`); folds for the clean-up's tuning run
check bench-final-labels 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --tune-post --json "$T/fl.json" \
    --out "$T/flo"
check bench-final-review 0 "training shapes end as the model segments them" -- "$P" bench category "$T/cat5" \
    --patches 200 --tune-post --train-final review --json "$T/fr.json" --out "$T/fro"
check bench-final-model 0 "training shapes end as the model segments them" -- "$P" bench category "$T/cat5" \
    --patches 200 --tune-post --train-final model --tune-folds 2 --fold-nets 2 --json "$T/fm.json"
# as the user accepted them (the workstation's labels/), and the review of all three: the demo has one human
# segmentation a shape, the intent, so the review's training score is at most each of the others'
check bench-final-accepted 0 "as the user accepted them" -- "$P" bench category "$T/cat5" --patches 200 --tune-post \
    --train-final accepted --json "$T/fa.json" --out "$T/fao"
check bench-final-best 0 "as the user accepted them" -- "$P" bench category "$T/cat5" --patches 200 --tune-post \
    --train-final best --json "$T/fb.json" --out "$T/fbo"
python3 -c '
import json, sys, filecmp
l, r, m, a, b = (json.load(open(f))["categories"][0] for f in sys.argv[1:6])
assert l["test"] == r["test"] == a["test"] == b["test"] and "train_final" not in l, (l["test"], r["test"])
assert r["train_final"] == "review" and 0 <= r["train_from_model"] <= len(r["train_ids"]) and r["train_from_accepted"] == 0
assert m["train_final"] == "model" and m["train_from_model"] == len(m["train_ids"])
assert a["train_final"] == "accepted" and a["train_from_accepted"] == len(a["train_ids"]) and a["train_from_model"] == 0
assert b["train_final"] == "best" and b["train_from_model"] + b["train_from_accepted"] + b["train_from_cleaned"] <= len(b["train_ids"])
assert r["train_from_cleaned"] == 0 and a["train_from_cleaned"] == 0
assert b["train"]["rand_index"] <= min(r["train"]["rand_index"], a["train"]["rand_index"], l["train"]["rand_index"])
for i in l["test_ids"]:
    d = l["name"]
    for o in ("fro", "fao", "fbo"):
        assert filecmp.cmp(f"{sys.argv[6]}/flo/{d}/{i}.seg", f"{sys.argv[6]}/{o}/{d}/{i}.seg", shallow=False)
' "$T/fl.json" "$T/fr.json" "$T/fm.json" "$T/fa.json" "$T/fb.json" "$T" && echo "ok   bench-final-json" || { echo "FAIL bench-final-json"; fails=$((fails + 1)); }
check bench-bad-tune-ref 2 "--tune-ref: expected intent, labels or intent:N (N in 0..15), got 'truth'" -- "$P" bench category "$T/cat5" --tune-ref truth
check bench-tune-ref-alone 2 "--tune-ref labels or intent:N: needs a tuning" -- "$P" bench category "$T/cat5" --tune-ref labels
check bench-bad-final 2 "--train-final: expected labels, model, review, accepted or best" -- "$P" bench category "$T/cat5" --train-final all
check bench-bad-folds 2 "--tune-folds: expected an integer in 2..15" -- "$P" bench category "$T/cat5" --tune-folds 1
check bench-bad-fold-nets 2 "--fold-nets: expected an integer in 1..8" -- "$P" bench category "$T/cat5" --fold-nets 9
check bench-bad-pick-top 2 "--pick-top: expected an integer in 1..8" -- "$P" bench category "$T/cat5" --pick-top 0
check bench-bad-fold-epochs 2 "--fold-epochs: expected an integer in 1..100000" -- "$P" bench category "$T/cat5" --fold-epochs 0
# the folds' networks train twice bench's 20 epochs unless told: 40 is the default exactly, 3 is not
check bench-fold-epochs 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --tune-post --train-final model \
    --tune-folds 2 --fold-nets 2 --fold-epochs 40 --json "$T/fe40.json"
check bench-fold-epochs-short 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --tune-post --train-final model \
    --tune-folds 2 --fold-nets 2 --fold-epochs 3 --json "$T/fe3.json"
python3 -c '
import json, sys
m, a, b = (json.load(open(f))["categories"][0] for f in sys.argv[1:4])
assert m["fold_rand_index"] == a["fold_rand_index"] and m["test"] == a["test"], (m["fold_rand_index"], a["fold_rand_index"])
assert b["fold_rand_index"] != m["fold_rand_index"], b["fold_rand_index"]
' "$T/fm.json" "$T/fe40.json" "$T/fe3.json" && echo "ok   bench-fold-epochs-json" || { echo "FAIL bench-fold-epochs-json"; fails=$((fails + 1)); }
# the folds' networks kept in the model's ensemble: two folds of two join it after the tuning, which they
# do not change (the same fold score and clean-up as without)
check bench-fold-ensemble 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --tune-post --train-final model \
    --tune-folds 2 --fold-nets 2 --fold-ensemble --json "$T/fen.json"
python3 -c '
import json, sys
m, x = (json.load(open(f))["categories"][0] for f in sys.argv[1:3])
assert x["model_nets"] == m["model_nets"] + 4 and m["model_nets"] == 1, (m["model_nets"], x["model_nets"])
for k in ("fold_rand_index", "min_segment", "merge_flat_degrees", "split_crease_degrees"):
    assert m[k] == x[k], k
' "$T/fm.json" "$T/fen.json" && echo "ok   bench-fold-ensemble-json" || { echo "FAIL bench-fold-ensemble-json"; fails=$((fails + 1)); }
check bench-bad-fold-ensemble 2 "--fold-ensemble: the folds' networks come from --tune-folds" -- "$P" bench category \
    "$T/cat5" --fold-ensemble
# --models: the kept variant's final model, with which `segment` gives each test shape exactly the bench's
# prediction; the top variants deferred to the folds (an ensemble of 1 + 2 * 2 networks), and variants each
# trained and finished in turn (the first is kept here: the better one's model, not the last one's)
check bench-models-deferred 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --try-weights 0.3,1,0.15/1,1,1 \
    --pick-variant preview --pick-top 2 --tune-post --tune-price --tune-folds 2 --fold-nets 2 --fold-ensemble \
    --out "$T/bmd" --models "$T/bmd-models" --json "$T/bmd.json"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["categories"][0]; assert c["seg_price"] in (0, 30)' \
    "$T/bmd.json" && echo "ok   bench-tune-price-json" || { echo "FAIL bench-tune-price-json"; fails=$((fails + 1)); }
check bench-models-each 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --try-weights 1,1,1:closest/0.3,1,0.15 \
    --out "$T/bme" --models "$T/bme-models" --json "$T/bme.json"
cat >"$T/models.py" <<'PY'
import json, subprocess, sys
P, T, run, nets = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
c = json.load(open(f"{T}/{run}.json"))["categories"][0]
assert c["model_nets"] == nets, c["model_nets"]
for i in c["test_ids"]:
    subprocess.run([P, "segment", "-m", f"{T}/{run}-models/{c['name']}.psm", f"{T}/cat5/data/off/{i}.off", "-o",
                    f"{T}/{run}-seg"], check=True, stdout=subprocess.DEVNULL)
    with open(f"{T}/{run}-seg/{i}.seg", "rb") as a, open(f"{T}/{run}/{c['name']}/{i}.seg", "rb") as b:
        assert a.read() == b.read(), (run, i)
PY
for run in "bmd 5" "bme 1"; do
    read -r name nets <<<"$run"
    python3 "$T/models.py" "$P" "$T" "$name" "$nets" && echo "ok   bench-models-$name-segment" ||
        { echo "FAIL bench-models-$name-segment"; fails=$((fails + 1)); }
done
touch "$T/not-a-dir"
check bench-models-unwritable 1 "cannot write there" -- "$P" bench category "$T/cat5" --models "$T/not-a-dir/m"
check bench-out-unwritable 1 "cannot write there" -- "$P" bench category "$T/cat5" --out "$T/not-a-dir/o"
# the two best previews trained, kept by their folds: the JSON has the folds' score and one of the two
check bench-pick-top 0 "weights" -- "$P" bench category "$T/cat5" --patches 200 --try-weights 0.3,1,0.15/1,1,1/1,1,0.15 \
    --pick-variant preview --pick-top 2 --tune-folds 3 --json "$T/pt.json"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["categories"][0]; assert c["folds"] == 3 and 0 <= c["fold_rand_index"] < 1 and c["weights"][:3] in ([0.3, 1, 0.15], [1, 1, 1], [1, 1, 0.15]) and len(c["weights"]) == 5' \
    "$T/pt.json" && echo "ok   bench-pick-top-json" || { echo "FAIL bench-pick-top-json"; fails=$((fails + 1)); }
# --pick-top N takes the N best previews of each tube weight: two weightings with the tube out and one with it
# in train two with N = 1, one when all three leave it out
check bench-pick-tube 0 "weights" -- "$P" bench category "$T/cat5" --patches 200 \
    --try-weights 0.3,1,0.15,0.25,0/1,1,1,0.25,0/1,1,0.15,0.25,0.3 --pick-variant preview --pick-top 1 --tune-folds 2 \
    --json "$T/ptt.json"
check bench-pick-notube 0 "weights" -- "$P" bench category "$T/cat5" --patches 200 \
    --try-weights 0.3,1,0.15,0.25,0/1,1,1,0.25,0/1,1,0.15,0.25,0 --pick-variant preview --pick-top 1 --tune-folds 2 \
    --json "$T/ptn.json"
python3 -c 'import json, sys
t, n = (json.load(open(f))["categories"][0] for f in sys.argv[1:])
assert t["variants_trained"] == 2 and n["variants_trained"] == 1 and len(t["weights"]) == 5' "$T/ptt.json" "$T/ptn.json" &&
    echo "ok   bench-pick-tube-json" || { echo "FAIL bench-pick-tube-json"; fails=$((fails + 1)); }
# with automatic centres nothing is tuned: the folds' score is null, and the JSON still parses
check bench-folds-auto 0 "mean" -- "$P" bench category "$T/cat5" --patches 200 --select auto --tune-folds 2 --json "$T/fa.json"
python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["categories"][0]; assert c["folds"] == 2 and c["fold_rand_index"] is None' \
    "$T/fa.json" && echo "ok   bench-folds-auto-json" || { echo "FAIL bench-folds-auto-json"; fails=$((fails + 1)); }
# an ensemble of three networks: trained with one thread and with two, the models segment alike; the
# bench records the network count and seed it ran with
check train-nets 0 "model written" -- "$P" --threads 1 train "$T/demo" --select auto -o "$T/n1.psm" --patches 200 \
    --epochs 5 --iters 1 --nets 3 --seed 5
check train-nets-2t 0 "model written" -- "$P" --threads 2 train "$T/demo" --select auto -o "$T/n2.psm" --patches 200 \
    --epochs 5 --iters 1 --nets 3 --seed 5
"$P" -q segment -m "$T/n1.psm" "$m" -o "$T/nseg1" && "$P" -q segment -m "$T/n2.psm" "$m" -o "$T/nseg2" &&
    cmp -s "$T/n1.psm" "$T/n2.psm" && cmp -s "$T/nseg1/1.seg" "$T/nseg2/1.seg" && echo "ok   train-nets-same" ||
    { echo "FAIL train-nets-same"; fails=$((fails + 1)); }
check bench-nets 0 "mean" -- "$P" bench category "$T/cat5" --nets 2 --seed 9 --patches 200 --sdf-clip 0.02 \
    --gc-scale 0.04 --json "$T/nj.json"
python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["nets"] == 2 and d["seed"] == 9 and d["sdf_clip"] == 0.02 and d["gc_scale"] == 0.04' \
    "$T/nj.json" && echo "ok   bench-nets-json" || { echo "FAIL bench-nets-json"; fails=$((fails + 1)); }
# shapes are prepared in parallel: a bad mesh among good ones is still reported by name, and no model is
# written
check train-bad-mesh 3 "bad.off:6: face 0 refers to vertex 7" -- "$P" --threads 2 train "$m" "$T/demo/data/off/2.off" \
    "$T/bad.off" --select auto -o "$T/bm.psm" --patches 50
[ ! -e "$T/bm.psm" ] && echo "ok   train-bad-mesh-no-model" || { echo "FAIL train-bad-mesh-no-model"; fails=$((fails + 1)); }
# the clip and the GC disc reach training (another model) and the model segments with them
check train-sdf-clip 0 "model written" -- "$P" --threads 1 train "$T/demo" --select auto -o "$T/nc.psm" --patches 200 \
    --epochs 5 --iters 1 --nets 3 --seed 5 --sdf-clip 0.05 --gc-scale 0.05
! cmp -s "$T/n1.psm" "$T/nc.psm" && "$P" -q segment -m "$T/nc.psm" "$m" -o "$T/ncseg" && [ -s "$T/ncseg/1.seg" ] &&
    echo "ok   train-sdf-clip-model" || { echo "FAIL train-sdf-clip-model"; fails=$((fails + 1)); }
# the command line is checked before the outputs: a bad --select is a usage error even beside a bad -o
check train-select-before-out 2 "--select: expected box:RHO0,DELTA0, centers:FILE or auto, got 'bogus'" -- \
    "$P" train "$T/demo" -o /nonexistent-dir/x.psm --select bogus
check train-needs-select 2 "train needs --select box:RHO0,DELTA0, centers:FILE or auto" -- "$P" train "$T/demo" -o "$T/x.psm"
check train-bad-nets 2 "--nets: expected an integer in 1..8" -- "$P" train "$T/demo" --select auto --nets 9 -o "$T/x.psm"
check train-bad-prior 2 "--prior-weight: expected a number in 0..100" -- "$P" train "$T/demo" --select auto --prior-weight -1 \
    -o "$T/x.psm"
echo "cli: $fails failed"
[ "$fails" = 0 ]
