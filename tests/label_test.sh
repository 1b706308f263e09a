#!/usr/bin/env bash
# label_test.sh — the workstation driven by keystroke scripts on an in-memory terminal (--headless), and in
# a real terminal through tmux: label three shapes by box moves, accept, train, segment the rest, quit, then
# check the session's files and the model (bit for bit against `train --session`); resume; undo / redo;
# resizes to 60x20 and 200x60; ASCII and NO_COLOR; malformed scripts; kill -9 and SIGTERM. Needs $PEAKSEG.
set -u
unset COLUMNS # help reflows to $COLUMNS; the tests set it where they mean to
P=${PEAKSEG:?}
T=$(mktemp -d /tmp/peakseg-label.XXXXXX)
SOCK="peakseg-test-$$"
cleanup() { tmux -L "$SOCK" kill-server 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$T"; }
trap cleanup EXIT
fails=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1: $2"; fails=$((fails + 1)); }
expect() { if eval "$2"; then ok "$1"; else bad "$1" "$2"; fi; }
export LANG=C.UTF-8
unset NO_COLOR
ENGINE="--patches 120 --epochs 8 --iters 2"
"$P" -q demo-data "$T/cat" --count 6 --seed 5 || { bad demo-data "demo-data failed"; exit 1; }
faces() { awk 'NR==1 && $1=="OFF"{next} !h && NF>=2 {print $2; exit}' "$1"; }
lines() { wc -l <"$1" | tr -d ' '; }
braille() { LC_ALL=C grep -q $'\xe2[\xa0-\xa3]' "$1"; } # any of U+2800..U+28FF
label() { # label SESSION KEYS DUMP [args...]
    local s=$1 k=$2 d=$3
    shift 3
    printf '%s' "$k" >"$T/keys"
    "$P" -q label "$@" --session "$s" --headless 100x30 --keys "$T/keys" --dump-screen "$d"
}

# --- the whole job: three shapes labelled by box moves, train, segment the rest, quit -------------------
S=$T/s1
label "$S" '<S-Left><S-Down><S-Down><S-Down><Space><Left><Space><Space>ms<Tab>q' "$T/d1" "$T/cat" $ENGINE
expect e2e-exit "[ $? = 0 ]"
nlab=$(grep -c '^shape [0-9]* [^ ]* [^ ]* [0-9]' "$S/session.txt")
npred=$(awk '$1=="shape" && $5!="-"' "$S/session.txt" | wc -l)
expect e2e-three-labeled "[ '$nlab' = 3 ]"
expect e2e-rest-predicted "[ '$npred' = 3 ]"
ok_files=1
for i in 1 2 3; do
    n=$(faces "$T/cat/data/off/$i.off")
    [ -s "$S/labels/$i.seg" ] && [ "$(lines "$S/labels/$i.seg")" = "$n" ] && [ "$(lines "$S/labels/$i.labels")" = "$n" ] || ok_files=0
done
for i in 4 5 6; do
    n=$(faces "$T/cat/data/off/$i.off")
    [ ! -e "$S/labels/$i.seg" ] && [ "$(lines "$S/predicted/$i.seg")" = "$n" ] || ok_files=0
done
expect e2e-seg-files "[ $ok_files = 1 ]"
expect e2e-history "grep -c ' accept ' '$S/history.log' | grep -qx 3 && grep -q ' train$' '$S/history.log' && grep -q ' segment$' '$S/history.log'"
expect e2e-screen "grep -q '3/6 labeled' '$T/d1' && grep -q 'model' '$T/d1' && grep -q 'predicted' '$T/d1' && braille '$T/d1'"
"$P" -q eval "$S/predicted/4.seg" "$T/cat/data/seg/Benchmark/4/4_0.seg" >"$T/eval" 2>&1
expect e2e-eval "awk '\$1==\"mean\" && \$2 >= 0 && \$2 < 0.5 {f=1} END {exit !f}' '$T/eval'"
"$P" -q --threads 1 train --session "$S" -o "$T/m1.psm"
expect train-session-bit-identical "cmp -s '$T/m1.psm' '$S/model.psm'"
"$P" -q --threads 2 train --session "$S" -o "$T/m2.psm"
expect train-session-any-threads "cmp -s '$T/m2.psm' '$S/model.psm'"
# the same job in a session that tunes its clean-up on folds (--tune-folds 2): the workstation's model is
# train --session's, bit for bit, and not the untuned one; a session of fewer accepted shapes than folds
# is refused before training
S2=$T/s2
label "$S2" '<S-Left><S-Down><S-Down><S-Down><Space><Left><Space><Space>m' "$T/d1t" "$T/cat" $ENGINE --tune-folds 2
expect tune-exit "[ $? = 0 ] && grep -q '^param tune-folds 2$' '$S2/session.txt' && [ -s '$S2/model.psm' ]"
expect tune-note "grep -q 'trained: [0-9]* labels, 3 networks, clean-up tuned on 2 folds' '$T/d1t'"
"$P" -q train --session "$S2" -o "$T/m2t.psm"
expect tune-train-session-bit-identical "cmp -s '$T/m2t.psm' '$S2/model.psm' && ! cmp -s '$S2/model.psm' '$S/model.psm'"
# painted references (reference/<name>.seg): the tuning agrees with them; a short one is refused at its line
mkdir -p "$S2/reference"
head -n 5 "$T/cat/data/seg/Benchmark/1/1_0.seg" >"$S2/reference/1.seg"
"$P" -q train --session "$S2" -o "$T/mref.psm" >"$T/out" 2>&1
expect tune-reference-short "[ $? = 3 ] && grep -q 'reference/1.seg:6: 5 labels for a mesh of' '$T/out' && [ ! -e '$T/mref.psm' ]"
cp "$T/cat/data/seg/Benchmark/1/1_0.seg" "$S2/reference/1.seg"
"$P" -q --threads 1 train --session "$S2" -o "$T/mref1.psm" && "$P" -q --threads 2 train --session "$S2" -o "$T/mref2.psm"
expect tune-reference "[ $? = 0 ] && cmp -s '$T/mref1.psm' '$T/mref2.psm' && ! cmp -s '$T/mref1.psm' '$S2/model.psm'"
rm -r "$S2/reference"
cp -r "$S2" "$T/s2few"
sed -i 's/^param tune-folds 2$/param tune-folds 4/' "$T/s2few/session.txt"
"$P" -q train --session "$T/s2few" -o "$T/mfew.psm" >"$T/out" 2>&1
expect tune-too-few-shapes "[ $? != 0 ] && grep -q 'tune-folds 4: 3 accepted shapes' '$T/out' && [ ! -e '$T/mfew.psm' ]"
# --preset psb: the engine side of the configuration measured best on PSB, stored in a new session;
# options after it override it; an unknown preset is refused
label "$T/sp" 'q' "$T/dp" "$T/cat" --patches 120 --preset psb
expect preset-psb "[ $? = 0 ] && grep -qx 'param nets 4' '$T/sp/session.txt' && grep -qx 'param tune-folds 3' '$T/sp/session.txt' &&
    grep -qx 'param prior-weight 10' '$T/sp/session.txt' && grep -qx 'param face-gamma 2' '$T/sp/session.txt' &&
    grep -qx 'param sdf-clip 0.01' '$T/sp/session.txt' && grep -qx 'param gc-scale 0.050000000000000003' '$T/sp/session.txt' &&
    grep -q '^param split-crease 0.2094395' '$T/sp/session.txt' && grep -qx 'param patches 120' '$T/sp/session.txt'"
# the crease split makes segments, not labels: accepted with it, every shape's .labels is the one accepted
# without it (no merges either way) while its .seg has more pieces; the legend shows only the 2 labels
NM="--min-segment 0 --merge-flat 0"
label "$T/sc0" 'Aq' "$T/dsc0" "$T/cat" $ENGINE $NM && label "$T/sc1" 'Aq' "$T/dsc1" "$T/cat" $ENGINE $NM --split-crease 12
same_lab=1; diff_seg=0
for i in 1 2 3 4 5 6; do
    cmp -s "$T/sc0/labels/$i.labels" "$T/sc1/labels/$i.labels" || same_lab=0
    cmp -s "$T/sc0/labels/$i.seg" "$T/sc1/labels/$i.seg" || diff_seg=$((diff_seg + 1))
done
expect split-keeps-labels "[ $same_lab = 1 ] && [ $diff_seg -ge 1 ] && grep -q 'accepted all shapes (2 labels)' '$T/dsc1' && grep -q '█ 1 ' '$T/dsc1' && ! grep -q '█ 2 ' '$T/dsc1'"
label "$T/sp2" 'q' "$T/dp2" "$T/cat" --patches 120 --preset psb --nets 2
expect preset-then-option "[ $? = 0 ] && grep -qx 'param nets 2' '$T/sp2/session.txt' && grep -qx 'param tune-folds 3' '$T/sp2/session.txt'"
"$P" -q label "$T/cat" --session "$T/sp3" --headless 80x24 --preset best >"$T/out" 2>&1
expect preset-unknown "[ $? = 2 ] && grep -q -- \"--preset: expected psb or default, got 'best'\" '$T/out' && [ ! -e '$T/sp3/session.txt' ]"

# a session whose parameter is out of range is refused at its line, and nothing is written
cp -r "$S" "$T/sbad"
sed -i 's/^param prior-weight .*/param prior-weight -5/' "$T/sbad/session.txt"
pl=$(grep -n '^param prior-weight' "$T/sbad/session.txt" | cut -d: -f1)
"$P" -q train --session "$T/sbad" -o "$T/mbad.psm" >"$T/out" 2>&1
expect session-bad-param "[ $? != 0 ] && grep -q \"session.txt:$pl: cannot read 'param prior-weight -5'\" '$T/out' && [ ! -e '$T/mbad.psm' ]"
cp -r "$S" "$T/sbad2"
sed -i 's/^match .*/match nearest/' "$T/sbad2/session.txt"
ml=$(grep -n '^match' "$T/sbad2/session.txt" | cut -d: -f1)
"$P" -q train --session "$T/sbad2" -o "$T/mbad2.psm" >"$T/out" 2>&1
expect session-bad-match "[ $? != 0 ] && grep -q \"session.txt:$ml: cannot read 'match nearest'\" '$T/out' && [ ! -e '$T/mbad2.psm' ]"

# --- resume: reopening shows the same state and changes nothing -----------------------------------------
cp "$S/session.txt" "$T/before.txt"
label "$S" '' "$T/d2"
expect resume-exit "[ $? = 0 ]"
expect resume-state "grep -q '3/6 labeled' '$T/d2' && grep -q 'model' '$T/d2'"
expect resume-unchanged "cmp -s '$T/before.txt' '$S/session.txt'"
"$P" -q label "$T/cat/data/off/1.off" --session "$S" --headless 80x24 >"$T/out" 2>&1
expect resume-other-meshes "[ $? = 2 ] && grep -q 'holds a session over 6 other shapes' '$T/out'"

# --- undo / redo -------------------------------------------------------------------------------------
U=$T/u
cp -r "$S/cache" "$T/cache-keep"
boxline() { grep '^box ' "$1/session.txt"; }
fresh() { rm -rf "$U"; mkdir -p "$U"; cp -r "$T/cache-keep" "$U/cache"; }
fresh; label "$U" '<Left>' "$T/du" "$T/cat" $ENGINE; b1=$(boxline "$U")
fresh; label "$U" '<Left><Left>u' "$T/du" "$T/cat" $ENGINE; b2=$(boxline "$U")
expect undo-box "[ '$b1' = '$b2' ]"
fresh; label "$U" '<Left><Left>' "$T/du" "$T/cat" $ENGINE; b3=$(boxline "$U")
fresh; label "$U" '<Left><Left>uu<C-r><C-r>' "$T/du" "$T/cat" $ENGINE; b4=$(boxline "$U")
expect redo-box "[ '$b3' = '$b4' ] && [ '$b3' != '$b1' ]"
fresh; label "$U" '<Space>u' "$T/du" "$T/cat" $ENGINE
expect undo-accept "grep -q '0/6 labeled' '$T/du' && ! grep -q '^shape [0-9]* [^ ]* [^ ]* [0-9]' '$U/session.txt'"
fresh; label "$U" '<Space>u<C-r>' "$T/du" "$T/cat" $ENGINE
expect redo-accept "grep -q '1/6 labeled' '$T/du' && grep -q '^shape 0 [^ ]* [^ ]* [0-9]' '$U/session.txt'"
fresh; label "$U" 'u' "$T/du" "$T/cat" $ENGINE
expect undo-nothing "grep -q 'nothing to undo' '$T/du'"
# the labels/ files follow undo and redo
fresh; label "$U" '<Space>u' "$T/du" "$T/cat" $ENGINE
expect undo-accept-files "[ ! -e '$U/labels/1.seg' ] && [ ! -e '$U/labels/1.labels' ]"
fresh; label "$U" '<Space>u<C-r>' "$T/du" "$T/cat" $ENGINE
expect redo-accept-files "[ -s '$U/labels/1.seg' ] && [ -s '$U/labels/1.labels' ]"

# --- t: a shape labelled as the model segments it --------------------------------------------------------
# a predicted shape taken as training data: its labels are the model's prediction, file for file, and
# undo gives the prediction back; a labelled shape's labelling replaced: exactly what `segment` writes
# with the session's model; training on the result runs
K=$T/take
cp -r "$S" "$K"
label "$K" '<Home>nnnt' "$T/dk"
expect take-exit "[ $? = 0 ]"
expect take-predicted "cmp -s '$K/labels/4.seg' '$K/predicted/4.seg' && grep -q '4/6 labeled' '$T/dk' && grep -q ' take 4 ' '$K/history.log'"
cp -r "$S" "$K.u"
label "$K.u" '<Home>nnntu' "$T/dku"
expect take-undo "[ ! -e '$K.u/labels/4.seg' ] && grep -q '3/6 labeled' '$T/dku'"
cp "$K/labels/1.seg" "$T/own1.seg"
label "$K" '<Home>t' "$T/dk1"
"$P" -q segment -m "$K/model.psm" "$T/cat/data/off/1.off" -o "$T/segk" >"$T/out" 2>&1
expect take-labeled "cmp -s '$K/labels/1.seg' '$T/segk/1.seg' && grep -q '4/6 labeled' '$T/dk1'"
"$P" -q train --session "$K" -o "$T/mk.psm" >"$T/out" 2>&1
expect take-trains "[ $? = 0 ] && [ -s '$T/mk.psm' ]"

# --- growing the box never loses a centre (the automatic start sits exactly on its weakest centre) ----------
centres() { grep -o 'centres [0-9]*' "$1" | grep -o '[0-9]*'; }
prev=0; grow_ok=1
for k in '' '<S-Down>' '<S-Down><S-Down>' '<S-Down><S-Down><S-Left>' '<S-Down><S-Down><S-Left><S-Left>'; do
    fresh; label "$U" "$k" "$T/dg" "$T/cat" $ENGINE
    c=$(centres "$T/dg"); [ -n "$c" ] && [ "$c" -ge "$prev" ] || grow_ok=0; prev=${c:-0}
done
expect box-grows-monotone "[ $grow_ok = 1 ] && [ $prev -ge 2 ]"

# --- terminal sizes, glyphs, colours ------------------------------------------------------------------------
maxw() { wc -L <"$1" | tr -d ' '; } # display width in the UTF-8 locale
label "$S" '<Resize:60x20>' "$T/r1"
expect resize-60x20 "[ \$(lines '$T/r1') = 20 ] && [ \$(maxw '$T/r1') -le 60 ] && grep -q 'centres' '$T/r1'"
# a message wider than the terminal wraps upwards over the panels' last rows instead of losing its end
label "$S" '<Resize:60x20>]i' "$T/rm"
expect message-wraps "[ \$(lines '$T/rm') = 20 ] && [ \$(maxw '$T/rm') -le 60 ] && grep -q '^name label [0-9]*: _ .*Esc$' '$T/rm' && grep -q '^ *cancels)$' '$T/rm'"
# a message of three rows covers the shape list's last row; the list scrolls so the current shape stays in view
cp -r "$S" "$T/sq" # a copy: the session keeps its current shape, which the tests below expect
label "$T/sq" '<Resize:40x12><Home><Tab>]iabcdefghijklmnopqrstuvwxyz01234' "$T/rq"
expect message-keeps-current "grep -q '^name label [0-9]*:\$' '$T/rq' && grep -q '^│> 2 ' '$T/rq'"
# the graph's title gives way from its end, a whole word at a time, and never splits a glyph
expect graph-title-narrow "head -1 '$T/r1' | grep -Eq '^┌─ ρ≥[^ ]+ δ≥[^ ]+ ( (joint|shape)( graph)?( log)?( [0-9]+ pts)? )?─' && head -1 '$T/r1' | iconv -f UTF-8 -t UTF-8 >/dev/null"
label "$S" '<Resize:200x60>' "$T/r2"
expect resize-200x60 "[ \$(lines '$T/r2') = 60 ] && [ \$(maxw '$T/r2') -le 200 ] && [ \$(maxw '$T/r2') -gt 150 ] && grep -q 'shapes' '$T/r2'"
# below 40x12 the workstation says so, word-wrapped to the width, and draws again once it is larger
label "$S" '<Resize:22x10>' "$T/r4"
expect resize-too-small "[ \$(maxw '$T/r4') -le 22 ] && grep -qx 'peakseg label: 22x10' '$T/r4' && grep -qx 'is too small, 40x12 at' '$T/r4' && grep -qx 'least' '$T/r4'"
label "$S" '<Resize:22x10><Resize:60x20>' "$T/r5"
expect resize-back "cmp -s '$T/r5' '$T/r1'"
"$P" -q label --session "$S" --headless 60x20 --dump-screen "$T/r3"
expect headless-60x20 "[ \$(lines '$T/r3') = 20 ] && grep -q 'ρ≥' '$T/r3' && grep -q 'shapes' '$T/r3'"
"$P" -q label --session "$S" --headless 100x30 --ascii --dump-screen "$T/a1"
expect ascii-plot "! braille '$T/a1' && grep -q '^+-' '$T/a1' && grep -q '  joint' '$T/a1'"
NO_COLOR=1 "$P" -q label --session "$S" --headless 100x30 --dump-screen "$T/n1"
expect no-color-preview "! grep -q '▀' '$T/n1' && braille '$T/n1'"
label "$S" '?' "$T/h1"
expect help-overlay "grep -q 'undo / redo' '$T/h1'"
# the help fits a standard 80x24 terminal whole: every key line as --help prints it, none cut or wrapped
label "$S" '<Resize:80x24>?' "$T/h2"
env -u COLUMNS "$P" label --help 2>&1 | awk '/^Keys/{on=1; next} on && /^$/{exit} on' >"$T/helplines"
hmiss=$(while IFS= read -r l; do grep -qF -- "$l" "$T/h2" || echo "$l"; done <"$T/helplines" | wc -l)
expect help-80x24-whole "[ \$(lines '$T/helplines') -ge 15 ] && [ $hmiss = 0 ] && ! grep -q 'rows [0-9]' '$T/h2'"
# in a smaller pane it wraps under the key column and scrolls (j k, arrows); any other key closes it and does nothing else
label "$S" '<Resize:50x14>?' "$T/h3"
label "$S" "<Resize:50x14>?$(printf 'j%.0s' $(seq 60))" "$T/h4"
label "$S" "<Resize:50x14>?jjjjjjk" "$T/h5"
label "$S" '<Resize:50x14>?jjx' "$T/h6"
label "$S" '<Resize:50x14>' "$T/h7"
expect help-small-wraps "[ \$(maxw '$T/h3') -le 50 ] && grep -q '^│  arrows  h j k l   move the box corner *│' '$T/h3' && grep -q '^│                    (shifted' '$T/h3' && grep -q '(rows 1-11 of ' '$T/h3'"
expect help-small-scrolls "grep -q 'quit (asks if the' '$T/h4' && grep -Eq '\(rows ([0-9]+)-([0-9]+) of \2;' '$T/h4' && grep -q '(rows 6-16 of ' '$T/h5'"
expect help-small-closes "cmp -s '$T/h6' '$T/h7'"
# the status bar keeps "? help" at its right end: at 80 columns the state stays whole and the hints shrink;
# narrower, the state is cut and says so (the dump drops trailing blanks)
expect status-80 "tail -1 '$T/h2' | grep -Eq '^ \[[0-9]+/[0-9]+\] [^ ]+ \| centres [0-9]+( clusters [0-9]+)? segments [0-9]+ \| [a-z|/ -]+  \? help\$'"
expect status-50 "tail -1 '$T/h7' | grep -Eq '^ \[[0-9]+/[0-9]+\] .*…  \? help\$' && [ \$(tail -1 '$T/h7' | wc -L) = 49 ]"
# with a model at 80 columns the state leaves room for the next keys (it used to show "? help" alone)
printf '%s' '<S-Left><S-Down><S-Down><S-Down><Space><Space><Space>ms' >"$T/keys"
"$P" -q label "$T/cat" $ENGINE --session "$T/s80" --headless 80x24 --keys "$T/keys" --dump-screen "$T/h8"
expect status-80-model "tail -1 '$T/h8' | grep -q '| model  *n/p review  .*? help\$'"

# --- descriptor weights (keys 1-5): graphs rebuilt from the cached features, undoable, what training uses --
cp -r "$S" "$T/sw"
nprep0=$(ls "$T/sw/cache" | grep -c '\.prep$')
label "$T/sw" '' "$T/w0"
label "$T/sw" '1' "$T/w1"
expect weights-key "grep -q '^param weight-agd 1\$' '$T/sw/session.txt' && grep -q 'weights 1 1 0.15 0.25 0 mean\$' '$T/sw/history.log' && grep -q 'weights AGD 1 SDF 1 GC 0.15' '$T/w1' && grep -q 'model has other' '$T/w1'"
printf '' >"$T/keys"
"$P" -q label --session "$T/sw" --headless 140x45 --keys "$T/keys" --dump-screen "$T/w1w"
expect weights-shown "grep -q '^└ δ ↑ .* weights 1 1 0.15 0.25 0 mean ─* ρ → ' '$T/w1w' && grep -Eq '^└ δ ↑ .* w 1 (1 )?0?\\.15 0?\\.25 0 m .*ρ → ' '$T/w1'"
expect weights-no-features "[ \$(ls '$T/sw/cache' | grep -c '\\.prep\$') = $nprep0 ]"
expect weights-new-graph "! cmp -s <(head -14 '$T/w0') <(head -14 '$T/w1')"
label "$T/sw" '' "$T/w1b" # reopened at that weighting: the same graph and preview (the dots were once stale)
expect weights-as-reopened "cmp -s <(head -14 '$T/w1') <(head -14 '$T/w1b')"
label "$T/sw" 's' "$T/w2"
expect weights-model-refused "grep -q 'trained with other descriptor weights' '$T/w2' && ! grep -q ' segment\$' <(tail -1 '$T/sw/history.log')"
label "$T/sw" '1u' "$T/w3" # back to 0.3 and undone: AGD 1 and its graph again
expect weights-undo "grep -q '^param weight-agd 1\$' '$T/sw/session.txt' && grep -q '^undo (' '$T/w3' && cmp -s <(head -14 '$T/w1') <(head -14 '$T/w3')"
label "$T/sw" '1' "$T/w5"
expect weights-step-wraps "grep -q '^param weight-agd 0.2999' '$T/sw/session.txt'"
# the representative and the other three, each its own step; training and train --session agree on them
label "$T/sw" '5432<S-Left><S-Down><S-Down><Space><Space><Space>m' "$T/w4"
expect weights-all-keys "grep -q '^param rep 0\$' '$T/sw/session.txt' && grep -q '^param weight-gc 1\$' '$T/sw/session.txt' && grep -q '^param weight-aniso 1\$' '$T/sw/session.txt' && grep -q '^param weight-tube 0.29999' '$T/sw/session.txt'"
# on a shape's own graph: the graph rebuilt there too and the mode kept
cp -r "$T/sw" "$T/sw2"
label "$T/sw2" 'g<S-Left><S-Left>' "$T/w6"
label "$T/sw2" '1' "$T/w7"
expect weights-own-graph "grep -q '^mode per-shape\$' '$T/sw2/session.txt' && grep -q 'shape graph' '$T/w7' && ! cmp -s <(head -14 '$T/w6') <(head -14 '$T/w7')"
"$P" -q train --session "$T/sw" -o "$T/mw.psm"
expect weights-train-session "cmp -s '$T/mw.psm' '$T/sw/model.psm' && ! cmp -s '$T/mw.psm' '$S/model.psm'"

# --- label ids across box moves and weightings -------------------------------------------------------------
# A joint box moved, or a weighting changed, after shapes are accepted keeps the ids the accepted shapes
# gave their parts: shape 1 accepted, the graph changed, shape 2 accepted; every label the two share has, on
# shape 1, its nearest part (by mean descriptors, an oracle the matching does not use) under the same id.
# Before the matching, the new graph's clusters were numbered afresh (gamma order): ids meant other parts.
for i in 1 2; do "$P" -q features "$T/cat/data/off/$i.off" >"$T/feat$i.tsv"; done
same_parts() { # SESSION: 0 when shapes 1 and 2 agree on every shared label, with at least 2 shared
    python3 - "$T/feat1.tsv" "$1/labels/1.labels" "$T/feat2.tsv" "$1/labels/2.labels" <<'PY'
import sys
def means(feat, lab):
    rows = [l.split('\t')[1:] for l in open(feat).read().splitlines()[1:]]
    acc = {}
    for r, l in zip(rows, open(lab).read().split()):
        s = acc.setdefault(int(l), [0.0] * (len(r) + 1))
        for j, x in enumerate(r):
            s[j] += float(x)
        s[-1] += 1
    return {l: [x / s[-1] for x in s[:-1]] for l, s in acc.items()}
a, b = means(sys.argv[1], sys.argv[2]), means(sys.argv[3], sys.argv[4])
shared = [l for l in b if l in a]
near = lambda v: min(a, key=lambda k: sum((x - y) ** 2 for x, y in zip(a[k], v)))
bad = [(l, near(b[l])) for l in shared if near(b[l]) != l]
print("shared", len(shared), "moved", bad)
sys.exit(0 if len(shared) >= 2 and not bad else 1)
PY
}
for keys in '1' '<Right><Right><Right>' '<Up><Up><Up>'; do
    fresh; label "$U" "<S-Left><S-Down><S-Down><S-Down><Space>$keys<Space>" "$T/dj" "$T/cat" $ENGINE
    expect "joint-ids-kept ($keys)" "grep -q '2 of 6 shapes labeled' '$T/dj' && same_parts '$U' >'$T/same' 2>&1 || { cat '$T/same'; false; }"
done
# ... and there (fewer centres) a part shape 1 does not have: a new id, after every label in use
k1=$(($(sort -n "$U/labels/1.labels" | tail -1) + 1))
expect joint-ids-new "[ \$(sort -un '$U/labels/2.labels' | awk -v k=$k1 '\$1 >= k' | wc -l) = 1 ] && grep -q 'accepted 2 ([0-9]* labels)' '$T/dj'"

# --- f: the weighting and joint box fitted to painted references ------------------------------------------
# refused without one; with two (shapes 1 and 2's ground truth) the current shape's reference score drops,
# the fitted previews score no worse than the box before, 1 and 2 threads fit the same, and u undoes it
fresh; label "$U" 'f' "$T/df0" "$T/cat" $ENGINE
expect fit-no-reference "grep -q 'no reference to fit to' '$T/df0' && ! grep -q ' fit ' '$U/history.log'"
mkdir -p "$U/reference"
cp "$T/cat/data/seg/Benchmark/1/1_0.seg" "$U/reference/1.seg"
cp "$T/cat/data/seg/Benchmark/2/2_0.seg" "$U/reference/2.seg"
label "$U" '' "$T/df1"
cp "$U/session.txt" "$T/fit-before.txt"
cp -r "$U" "$T/fit2"
"$P" -q --threads 1 label --session "$U" --headless 100x30 --keys <(printf f) --dump-screen "$T/df2"
"$P" -q --threads 2 label --session "$T/fit2" --headless 100x30 --keys <(printf f) --dump-screen "$T/df2b"
r0=$(grep -o 'ref 1-RI [0-9.]*' "$T/df1" | awk '{print $3}')
r1=$(grep -o 'ref 1-RI [0-9.]*' "$T/df2" | awk '{print $3}')
fit_scores() { tr -d '\n' <"$1" | grep -Eo "previews' 1-RI [0-9.]+ \(the box *before: [0-9.]+" | tr -d '(:' | awk '{print $3, $NF}'; }
read -r fa fb < <(fit_scores "$T/df2")
expect fit-better "grep -q ' fit 2 weights ' '$U/history.log' && grep -q 'fitted to 2 references' '$T/df2' && [ -n '$r0' ] && [ -n '$r1' ] && awk 'BEGIN {exit !($r1 < $r0)}'"
expect fit-scores "[ -n '${fa:-}' ] && [ -n '${fb:-}' ] && awk 'BEGIN {exit !(${fa:-1} <= ${fb:-0})}'"
expect fit-any-threads "cmp -s <(grep -E '^(param|box|mode)' '$U/session.txt') <(grep -E '^(param|box|mode)' '$T/fit2/session.txt') && ! cmp -s <(grep -E '^(param|box)' '$U/session.txt') <(grep -E '^(param|box)' '$T/fit-before.txt')"
cp "$T/fit-before.txt" "$T/fit2/session.txt" # the threads' copy as it was: undo works within one run
label "$T/fit2" 'fu' "$T/df3"
# a reference of the wrong length is refused at its line, in the fit's note; the others are fitted to
cp -r "$T/fit2" "$T/fit3"
head -n 5 "$T/cat/data/seg/Benchmark/3/3_0.seg" >"$T/fit3/reference/3.seg"
label "$T/fit3" 'f' "$T/df4"
expect fit-reference-refused "tr -d '\\n' <'$T/df4' | grep -q '1 refused: *[^ ]*reference/3.seg:6: 5 labels' && grep -q ' fit 2 weights ' '$T/fit3/history.log'"
fitted=$(grep '^box ' "$U/session.txt")
expect fit-undo "cmp -s <(grep -E '^(param|mode)' '$T/fit2/session.txt') <(grep -E '^(param|mode)' '$T/fit-before.txt') && ! grep -qx '$fitted' '$T/fit2/session.txt' && grep -q '^undo (' '$T/df3'"

# --- per-shape graphs, PNG export ------------------------------------------------------------------------
fresh; label "$U" 'g<Space><S-Down><Space>' "$T/dp" "$T/cat" $ENGINE
expect per-shape-mode "grep -q 'shape graph' '$T/dp' && grep -q '^mode per-shape' '$U/session.txt' && grep -q '2/6 labeled' '$T/dp'"
expect per-shape-files "[ -s '$U/labels/1.seg' ] && [ -s '$U/labels/2.seg' ] && [ \$(grep -c ' accept ' '$U/history.log') = 2 ]"
# the own graph's centres are marked (and coloured) by the label their cluster takes, as the preview and its
# legend show it, not by the cluster's index: here three clusters, two voted onto label 0
fresh; label "$U" 'g' "$T/dmk" "$T/cat" $ENGINE
marks=$(awk 'NR == 1 {next} /^└/ {exit} {split($0, p, "││"); gsub(/[│└─┘┌┐]/, "", p[1]); print p[1]}' "$T/dmk" | LC_ALL=C grep -o '[0-9a-zA-Z]' | sort -u | tr '\n' ' ')
legend=$(grep -o '█ [0-9]*' "$T/dmk" | awk '{print $2}' | sort -u | tr '\n' ' ')
expect own-graph-markers-are-labels "grep -q 'centres 3 ' '$T/dmk' && [ -n '$marks' ] && [ '$marks' = '$legend' ] || { echo '  markers $marks legend $legend'; false; }"
# v: the own graph's clusters matched to the category's label means instead of the joint vote; undoable
label "$U" 'v' "$T/dv"
expect per-shape-means "grep -q 'per-shape means' '$T/dv' && grep -q '^match means' '$U/session.txt' && grep -q ' match means$' '$U/history.log'"
label "$U" 'vvu' "$T/dv2"
expect per-shape-means-undo "grep -q '^match vote' '$U/session.txt' && ! grep -q 'per-shape means' '$T/dv2'"
label "$U" '' "$T/dv3"
expect per-shape-means-resume "grep -q '^match vote' '$U/session.txt' && grep -q 'per-shape' '$T/dv3'"
# [ ] , . N: a cluster of the own box labelled by hand, here with a label no other shape has (a part the
# joint graph has no peak for); saved as the shape's relabel line, undoable, cleared when its box moves,
# kept across a resume, and trained on
maxlab() { sort -n "$1" | tail -1; }
fresh; label "$U" 'g<Space>' "$T/dr0" "$T/cat" $ENGINE; m0=$(maxlab "$U/labels/1.labels")
fresh; label "$U" 'g]N<Space>' "$T/dr1" "$T/cat" $ENGINE; m1=$(maxlab "$U/labels/1.labels")
expect relabel-new "[ -n '$m0' ] && [ '$m1' -gt '$m0' ] && grep -qx 'relabel 0 0:$m1' '$U/session.txt' && grep -q ' relabel 1 cluster 1 label $m1$' '$U/history.log'"
label "$U" '<Space>m' "$T/dr2"
expect relabel-trains "grep -q \"trained: \$(($m1 + 1)) labels\" '$T/dr2'"
"$P" -q train --session "$U" -o "$T/mr.psm" >"$T/out" 2>&1
expect relabel-train-session "[ $? = 0 ] && cmp -s '$T/mr.psm' '$U/model.psm'"
fresh; label "$U" 'g]N];' "$T/dr2b" "$T/cat" $ENGINE
expect relabel-repeat "grep -qx 'relabel 0 0:$m1 1:$m1' '$U/session.txt'"
fresh; label "$U" 'g].,' "$T/dr3" "$T/cat" $ENGINE
expect relabel-back "! grep -q '^relabel' '$U/session.txt' && [ \$(grep -c ' relabel 1 ' '$U/history.log') = 2 ] && grep -q 'as matched' '$T/dr3'"
fresh; label "$U" 'g]Nu' "$T/dr4" "$T/cat" $ENGINE
expect relabel-undo "! grep -q '^relabel' '$U/session.txt'"
fresh; label "$U" 'g]N<S-Left>' "$T/dr5" "$T/cat" $ENGINE
expect relabel-box-clears "! grep -q '^relabel' '$U/session.txt' && grep -q ' box 1 ' '$U/history.log'"
fresh; label "$U" 'g]N' "$T/dr6" "$T/cat" $ENGINE
cp "$U/session.txt" "$T/rel-before.txt"
label "$U" '<Space>' "$T/dr7"
expect relabel-resume "grep -q '^relabel 0 0:$m1' '$T/rel-before.txt' && [ \$(maxlab '$U/labels/1.labels') = '$m1' ]"
fresh; label "$U" ']N' "$T/dr8" "$T/cat" $ENGINE
expect relabel-joint-refused "grep -q 'press g' '$T/dr8' && ! grep -q '^relabel' '$U/session.txt'"
# the picked cluster is drawn in full colour and the rest faded, in the preview and in its PNG
fresh; label "$U" 'g]w' "$T/dr9" "$T/cat" $ENGINE; pk=$(ls "$U"/png/*.png | head -1); cp "$pk" "$T/pick.png"
fresh; label "$U" 'gw' "$T/dr10" "$T/cat" $ENGINE; pk=$(ls "$U"/png/*.png | head -1)
expect relabel-highlight "[ -s '$T/pick.png' ] && ! cmp -s '$T/pick.png' '$pk'"
# a script's first key waits until the finished preparation is folded in: on an uncached session, the own
# graph's clusters take the joint labels every time (one run in four took its own ids before)
same=1; first=
for n in 1 2 3 4 5 6; do
    rm -rf "$U"; label "$U" 'g<Space>' "$T/dr11" "$T/cat" $ENGINE
    h=$(cksum <"$U/labels/1.labels"); [ -z "$first" ] && first=$h; [ "$h" = "$first" ] || same=0
done
expect script-first-key-settled "[ $same = 1 ] && [ '$(maxlab "$U/labels/1.labels")' = '$m0' ]"
# i: the picked label named by typing (on the joint graph a cluster is a label); saved as a name line and
# labels/label-names.txt, undoable, refused twice for two labels, carried by the model trained afterwards
# into segment's legend
fresh; label "$U" ']ibody<Enter>' "$T/dn1" "$T/cat" $ENGINE
expect name-label "grep -qx 'name 0 body' '$U/session.txt' && grep -qx '0	body' '$U/labels/label-names.txt' && grep -q ' name 0 body$' '$U/history.log' && grep -q 'label 0 body' '$T/dn1' && grep -q '█ 0 body  █ 1 ' '$T/dn1'"
fresh; label "$U" ']ibody<Enter>u' "$T/dn2" "$T/cat" $ENGINE
expect name-undo "! grep -q '^name' '$U/session.txt' && [ ! -e '$U/labels/label-names.txt' ]"
fresh; label "$U" ']ibo dy!<Esc>]ia b!<Enter>' "$T/dn3" "$T/cat" $ENGINE
expect name-typed-chars "grep -qx 'name 1 ab' '$U/session.txt' && [ \$(grep -c '^name' '$U/session.txt') = 1 ]"
fresh; label "$U" ']ibody<Enter>]ibody<Enter>' "$T/dn4" "$T/cat" $ENGINE
expect name-unique "[ \$(grep -c '^name' '$U/session.txt') = 1 ] && grep -q 'called body already' '$T/dn4'"
fresh; label "$U" ']ibody<Enter>i<BS><BS><BS><BS><Enter>' "$T/dn5" "$T/cat" $ENGINE
expect name-removed "! grep -q '^name' '$U/session.txt' && grep -q 'has no name' '$T/dn5'"
fresh; label "$U" ']ibody<Enter>]ilegs<Enter><Space><Space>ms' "$T/dn6" "$T/cat" $ENGINE
"$P" -q segment -m "$U/model.psm" "$T/cat/data/off/5.off" -o "$T/segn" --labels >"$T/out" 2>&1
"$P" -q train --session "$U" -o "$T/mn.psm" >"$T/out" 2>&1
expect name-in-model "printf '0\tbody\n1\tlegs\n' | cmp -s - '$T/segn/label-names.txt' && cmp -s '$T/mn.psm' '$U/model.psm' && cmp -s '$T/segn/label-names.txt' '$U/predicted/label-names.txt'"
# named after training: the model takes the name at once (a new model, the same networks), so segment's
# legend has it and `train --session` still gives model.psm bit for bit; undo brings the unnamed model back
fresh; label "$U" '<Space><Space>m]ibody<Enter>s' "$T/dn7" "$T/cat" $ENGINE
"$P" -q segment -m "$U/model.psm" "$T/cat/data/off/5.off" -o "$T/segn2" --labels >"$T/out" 2>&1
"$P" -q train --session "$U" -o "$T/mn2.psm" >"$T/out" 2>&1
cp "$U/model.psm" "$T/named.psm"
expect name-after-training "grep -qx '0	body' '$U/predicted/label-names.txt' && grep -qx '0	body' '$T/segn2/label-names.txt' && cmp -s '$T/mn2.psm' '$U/model.psm' && [ \$(ls '$U/models' | wc -l) = 2 ]"
fresh; label "$U" '<Space><Space>m]ibody<Enter>u' "$T/dn8" "$T/cat" $ENGINE
"$P" -q segment -m "$U/model.psm" "$T/cat/data/off/5.off" -o "$T/segn3" --labels >"$T/out" 2>&1
first=$(ls "$U"/models/*.psm | sort -V | head -1)
expect name-after-training-undo "grep -qx '0	label0' '$T/segn3/label-names.txt' && ! grep -q '^name' '$U/session.txt' && cmp -s '$first' '$U/model.psm' && ! cmp -s '$T/named.psm' '$U/model.psm'"
# a retraining undone: model.psm is the older model again (it was left as the newer one before)
fresh; label "$U" '<Space><Space>m<Space>mu' "$T/dn9" "$T/cat" $ENGINE
first=$(ls "$U"/models/*.psm | sort -V | head -1); last=$(ls "$U"/models/*.psm | sort -V | tail -1)
expect retrain-undo "[ \$(ls '$U/models' | wc -l) = 2 ] && cmp -s '$first' '$U/model.psm' && ! cmp -s '$last' '$U/model.psm' && grep -qx 'model '\$(basename '$first' .psm) '$U/session.txt'"
# a mesh file replaced after its shape was accepted (the same patch count, so only the fingerprint tells):
# the shape shows as changed and its labels are set aside; training refuses, naming the file, in the
# workstation and in `train --session`; accepting it again clears it
rm -rf "$T/catc"; cp -r "$T/cat" "$T/catc"
fresh; label "$U" '<Space><Space>' "$T/dc1" "$T/catc" $ENGINE
cp "$T/catc/data/off/3.off" "$T/catc/data/off/1.off"
label "$U" 'm' "$T/dc2"
"$P" -q train --session "$U" -o "$T/mc.psm" >"$T/out" 2>&1; rc=$?
expect mesh-changed "grep -q '1 .* changed' '$T/dc2' && grep -q 'shapes 1/6 labeled' '$T/dc2' && grep -q 'catc/data/off/1.off: the mesh changed after it was accepted' '$T/dc2' && [ ! -e '$U/model.psm' ] && [ $rc = 3 ] && grep -q 'catc/data/off/1.off: the mesh changed' '$T/out' && [ ! -e '$T/mc.psm' ]"
cp -r "$U" "$T/uc"
label "$U" '<Home><Space>m' "$T/dc3"
expect mesh-changed-accepted "grep -q 'trained:' '$T/dc3' && ! grep -q ' changed ' '$T/dc3' && [ -s '$U/model.psm' ]"
label "$T/uc" 'Am' "$T/dc4" # A takes the changed shape as one without labels
expect mesh-changed-accept-all "grep -q 'trained:' '$T/dc4' && grep -q 'shapes 6/6 labeled' '$T/dc4' && ! grep -q ' changed ' '$T/dc4'"
# a segmentation painted elsewhere in reference/: the status bar gives the preview's 1-RI against it (0 for
# the accepted labelling itself, more once the box moves off it); one of the wrong length is named
fresh; label "$U" '<Space>' "$T/dr1" "$T/cat" $ENGINE
mkdir -p "$U/reference" && cp "$U/labels/1.seg" "$U/reference/1.seg" && head -3 "$U/labels/1.seg" >"$U/reference/2.seg"
label "$U" '<Home>' "$T/dr2"
label "$U" '<Home><S-Left><S-Left><S-Down><S-Down>' "$T/dr3"
label "$U" '<Home>n' "$T/dr4"
expect reference-score "grep -q 'ref 1-RI 0.000 ' '$T/dr2' && grep -q 'ref 1-RI 0\.[0-9]*[1-9]' '$T/dr3' && grep -q 'reference/2.seg:4: 3 labels for a mesh of' '$T/dr4' && ! grep -q 'ref 1-RI' '$T/dr4'"
fresh; label "$U" ']ibody<Enter>]ilegs<Enter><Space><Space>ms' "$T/dn6" "$T/cat" $ENGINE
# refused_at NAME SESSION LINE [MESSAGE]: reopening SESSION fails at the line that reads LINE, with
# MESSAGE (default: cannot read 'LINE'), and a non-zero exit
refused_at() {
    local l rc msg=${4:-"cannot read '$3'"}
    l=$(grep -nxF -- "$3" "$2/session.txt" | head -1 | cut -d: -f1)
    "$P" -q label --session "$2" --headless 80x24 >"$T/out" 2>&1
    rc=$?
    expect "$1" "[ $rc != 0 ] && [ -n '$l' ] && grep -qF \"session.txt:$l: $msg\" '$T/out'"
}
cp -r "$U" "$T/nbad"
echo 'name 1 two words' >>"$T/nbad/session.txt"
refused_at name-bad-line "$T/nbad" 'name 1 two words'
sed -i 's/^name 1 two words$/name 2 body/' "$T/nbad/session.txt"
refused_at name-bad-twice "$T/nbad" 'name 2 body'
cp -r "$U" "$T/rbad"
echo 'relabel 9 0:1' >>"$T/rbad/session.txt"
refused_at relabel-bad-shape "$T/rbad" 'relabel 9 0:1' 'relabel of shape 9, but the session lists 6'
sed -i 's/^relabel .*/relabel 0 0:1 0:2/' "$T/rbad/session.txt"
refused_at relabel-bad-twice "$T/rbad" 'relabel 0 0:1 0:2'
sed -i 's/^relabel .*/relabel 0 0:1x/' "$T/rbad/session.txt"
refused_at relabel-bad-junk "$T/rbad" 'relabel 0 0:1x'
label "$U" 'gw' "$T/dw"
png=$(ls "$U"/png/*.png 2>/dev/null | head -1)
expect png-export "[ -n '$png' ] && head -c 8 '$png' | od -An -c | grep -q 'P   N   G' && grep -q 'wrote ' '$T/dw'"

# --- --record writes what was typed, in the script syntax ------------------------------------------------
printf '<S-Left>x<Space>\n<lt>u<C-r>' >"$T/rk"
"$P" -q label --session "$S" --headless 80x24 --keys "$T/rk" --record "$T/rec"
expect record-round-trip "[ \"\$(tr -d '\n' <'$T/rec')\" = '<S-Left>x<Space><lt>u<C-r>' ]"

# --- a bad mesh among good ones: the others can still be labeled, the bad one says why ------------------------
mkdir -p "$T/mixed"
cp "$T/cat/data/off/1.off" "$T/cat/data/off/2.off" "$T/mixed/"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$T/mixed/3.off"
"$P" -q label "$T/mixed" --session "$T/mx" --headless 100x30 --keys <(printf '<End>') --dump-screen "$T/dm" $ENGINE
expect bad-mesh-listed "[ $? = 0 ] && grep -q 'failed' '$T/dm' && tr -d '\n│ ' <'$T/dm' | grep -q '3.off:6:face0referstovertex7'"
"$P" -q label --session "$T/mx" --headless 100x30 --keys <(printf '<Home><Space>') --dump-screen "$T/dm2"
expect bad-mesh-others-label "grep -q '1/3 labeled' '$T/dm2'"
# long names keep their ends (where a dataset's names differ) and whole glyphs; the message line too
mkdir -p "$T/long"
cp "$T/cat/data/off/1.off" "$T/long/scan_2019_chair_élan_collection_000113.off"
cp "$T/cat/data/off/2.off" "$T/long/scan_2019_chair_élan_collection_000114.off"
"$P" -q label "$T/long" --session "$T/lg" --headless 80x24 --dump-screen "$T/dl" $ENGINE
expect long-names "grep -q '^│> scan_…000113  ' '$T/dl' && grep -q '^│  scan_…000114  ' '$T/dl' && iconv -f UTF-8 -t UTF-8 '$T/dl' >/dev/null && head -1 '$T/dl' | grep -q '─ scan_[^ ]*…[^ ]*000113: [a-z ]* ─'"
"$P" -q label "$T/long" --session "$T/lg" --headless 100x30 --dump-screen "$T/dl3"
expect long-name-status "tail -1 '$T/dl3' | grep -q '^ \[1/2\] scan_[^ ]*…[^ ]*000113 | centres [0-9]*\( clusters [0-9]*\)\{0,1\} segments [0-9]* | joint '"
"$P" -q label "$T/long" --session "$T/lg" --headless 160x30 --dump-screen "$T/dl2"
expect long-names-wide "grep -q '^│> scan_2019_chair_élan_collection_000113 ' '$T/dl2'"

# --- bad scripts and options -------------------------------------------------------------------------------
printf 'jj\n  <Foo>' >"$T/badkeys"
"$P" label "$T/cat" --session "$T/never" --headless 80x24 --keys "$T/badkeys" >"$T/out" 2>&1
expect bad-key-name "[ $? = 3 ] && grep -q 'badkeys:2:3: unknown key <Foo>' '$T/out' && [ ! -e '$T/never' ]"
printf '<Left' >"$T/badkeys2"
"$P" label "$T/cat" --session "$T/never" --headless 80x24 --keys "$T/badkeys2" >"$T/out" 2>&1
expect bad-key-unclosed "[ $? = 3 ] && grep -q \"without a closing '>'\" '$T/out'"
"$P" label "$T/cat" --session "$T/never" --headless 8x3 >"$T/out" 2>&1
expect bad-headless-size "[ $? = 2 ] && grep -q 'expected WxH' '$T/out'"
"$P" label --session "$T/never" --headless 80x24 >"$T/out" 2>&1
expect session-without-meshes "[ $? = 2 ] && grep -q 'holds no session yet' '$T/out' && [ ! -e '$T/never' ]"
"$P" label "$T/cat/data/off/1.off" "$T/cat/data/off/nosuch.off" --session "$T/never" --headless 80x24 >"$T/out" 2>&1
expect missing-mesh "[ $? = 3 ] && grep -q 'nosuch.off: cannot open: No such file' '$T/out' && [ ! -e '$T/never' ]"
# a screen dump that could not be written is refused before the session, not after the script ran
"$P" label "$T/cat" --session "$T/never" --headless 80x24 --dump-screen "$T/nodir/screen.txt" >"$T/out" 2>&1
expect dump-unwritable "[ $? = 1 ] && grep -q 'screen.txt: cannot write: $T/nodir is not a folder that exists' '$T/out' && [ ! -e '$T/never' ]"
# meshes of two PSB categories by their ids: refused before a session is made over them
mkdir -p "$T/mix/data/off" && cp "$T/cat/data/off/1.off" "$T/mix/data/off/1.off" && cp "$T/cat/data/off/2.off" "$T/mix/data/off/121.off"
"$P" label "$T/mix" --session "$T/never" --headless 80x24 >"$T/out" 2>&1
expect mixed-categories "[ $? = 2 ] && grep -q '2 PSB categories by their ids (Human: 1.off, Octopus: 121.off)' '$T/out' && [ ! -e '$T/never' ]"
# session.txt keeps one path a line: a path with a line break is refused before the folder is made
nl="$T/a
b.off"
cp "$T/cat/data/off/1.off" "$nl"
"$P" label "$T/cat/data/off/2.off" "$nl" --session "$T/never" --headless 80x24 >"$T/out" 2>&1
expect mesh-path-line-break "[ $? = 2 ] && grep -q 'a mesh path with a line break cannot be kept' '$T/out' && [ ! -e '$T/never' ]"
rm -f "$nl"
"$P" label "$T/cat" --session "$T/never" </dev/null >"$T/out" 2>&1
expect no-tty "[ $? = 1 ] && grep -q 'needs a terminal' '$T/out' && [ ! -e '$T/never' ]"
# a terminal that cannot be drawn on (under script(1)'s pseudo-terminal): refused before the session or the
# key record is created, naming TERM and what to set instead
if command -v script >/dev/null; then
    for tt in dumb nosuchterm-xyz ''; do
        script -qec "env TERM=$tt '$P' label '$T/cat' --session '$T/never' --record '$T/never.rec'; echo rc=\$?" /dev/null </dev/null >"$T/out" 2>&1
        case $tt in
        dumb) want='TERM=dumb cannot move the cursor' ;;
        '') want='TERM is not set' ;;
        *) want="TERM=$tt is unknown to terminfo" ;;
        esac
        expect "unusable-term-${tt:-unset}" "grep -q '$want' '$T/out' && grep -q 'rc=1' '$T/out' && [ ! -e '$T/never' ] && [ ! -e '$T/never.rec' ]"
    done
else
    echo "skip unusable-term: script(1) is not installed"
fi
fresh; label "$U" '' "$T/du" "$T/cat" $ENGINE
"$P" -q train --session "$U" -o "$T/x.psm" >"$T/out" 2>&1
expect train-session-none-accepted "[ $? = 2 ] && grep -q '0 accepted shapes; training needs at least 2' '$T/out' && [ ! -e '$T/x.psm' ]"
label "$U" 'm' "$T/du"
expect train-key-needs-two "grep -q 'accept at least 2' '$T/du'"

# --- a real terminal: tmux -------------------------------------------------------------------------------
if ! command -v tmux >/dev/null; then
    echo "skip tmux: tmux is not installed"
elif [ ! -c /dev/null ]; then
    echo "skip tmux: /dev/null is not a character device here, and tmux's daemon() refuses to start"
else
    R=$T/tm
    rm -rf "$R"; mkdir -p "$R"; cp -r "$T/cache-keep" "$R/cache"
    tm() { tmux -L "$SOCK" "$@"; }
    # a session of its own keeps the server up between the test's sessions: killing the last session makes
    # the server exit, and a new-session that connects while it is exiting fails with "server exited
    # unexpectedly" (seen once in CI, before tmux-ascii-locale)
    tm -f /dev/null new-session -d -s keep -x 20 -y 5 "sleep 100000"
    waitfor() { # waitfor PATTERN: up to 60 s for the pane to show it
        for _ in $(seq 600); do tm capture-pane -p -t t >"$T/pane" 2>/dev/null; grep -q "$1" "$T/pane" && return 0; sleep 0.1; done
        echo "waited 60 s for '$1'; the pane shows:"; cat "$T/pane"
        # what a rare timeout needs for a diagnosis: is the session there, and what are the workstations doing
        echo "tmux sessions:"; tm list-sessions 2>&1
        echo "peakseg processes:"; ps -o pid,stat,wchan:24,etime,args -C "$(basename "$P")" 2>&1
        return 1
    }
    eventually() { # eventually CHECK...: up to 60 s for CHECK to pass (a frame is drawn before the session
        # file is saved, so a check of the file right after the frame shows can fall between the two)
        for _ in $(seq 600); do "$@" && return 0; sleep 0.1; done
        echo "waited 60 s for '$*'"
        return 1
    }
    until_pane() { # until_pane CHECK...: up to 60 s for a fresh capture of the pane to pass CHECK
        # (a capture can fall between two writes of one frame: the title already drawn, the dots not yet)
        for _ in $(seq 600); do tm capture-pane -p -t t >"$T/pane" 2>/dev/null; "$@" && return 0; sleep 0.1; done
        echo "waited 60 s for '$*'; the pane shows:"; cat "$T/pane"
        return 1
    }
    graph_drawn() { grep -q '  joint' "$T/pane" && braille "$T/pane"; }
    loaded() { # the graph is up and every shape is loaded (accept and train wait for that)
        waitfor '  joint' >/dev/null && for _ in $(seq 600); do
            tm capture-pane -p -t t >"$T/pane"; grep -q 'loading [0-9]' "$T/pane" || return 0; sleep 0.1
        done
        return 1
    }
    tm -f /dev/null new-session -d -s t -x 120 -y 40 "env LANG=C.UTF-8 TERM=tmux-256color $P label $T/cat --session $R $ENGINE; echo EXITED \$?; sleep 30"
    expect tmux-first-frame "until_pane graph_drawn"
    # the shape count once loading is over: while shapes load, the status bar shows their progress instead
    # (on a busy machine the graph, from the cache, can be drawn before the first shape is in)
    expect tmux-shape-count "loaded && grep -q 'shapes 0/6' '$T/pane'"
    # a second workstation on the same session (another SSH login, say) is refused, naming the first; the
    # first goes on (and after its kill -9 below, the session opens again: the kernel drops the lock)
    pid=$(pgrep -f "^$P label $T/cat --session $R" | head -1)
    # while the workstation is up its stdout is /dev/null and the screen has a descriptor of its own, so a
    # library that prints on stdout (METIS does, on some small uneven meshes) cannot write over the screen
    stdout_parked() {
        local tty f
        tty=$(readlink "/proc/$pid/fd/0") && [ "$(readlink "/proc/$pid/fd/1")" = /dev/null ] || return 1
        for f in /proc/"$pid"/fd/*; do
            [ "${f##*/}" -gt 2 ] && [ "$(readlink "$f")" = "$tty" ] && return 0
        done
        return 1
    }
    expect tmux-stdout-parked "stdout_parked"
    printf 'q' >"$T/keys2"
    printf 'kept' >"$T/rec-kept"
    "$P" label --session "$R" --headless 80x24 --keys "$T/keys2" --record "$T/rec-kept" >"$T/second.out" 2>&1
    second_rc=$?
    expect tmux-second-refused "[ $second_rc = 1 ] && grep -q 'is open in another peakseg label (pid $pid on ' '$T/second.out' && grep -q 'pid $pid on ' '$R/lock' && [ \"\$(cat '$T/rec-kept')\" = kept ]"
    tm send-keys -t t '?'
    expect tmux-help "waitfor 'undo / redo'"
    tm send-keys -t t Escape
    tm send-keys -t t S-Left
    tm send-keys -t t Space
    expect tmux-accept "waitfor 'shapes 1/6 labeled'"
    pid=$(pgrep -f "^$P label $T/cat --session $R" | head -1)
    kill -9 "$pid"
    expect tmux-kill9 "waitfor 'EXITED 137'"
    label "$R" '' "$T/k1"
    expect resume-after-kill "grep -q '1/6 labeled' '$T/k1' && grep -q ' accept ' '$R/history.log'"
    tm kill-session -t t
    tm -f /dev/null new-session -d -s t -x 100 -y 30 "env LANG=C.UTF-8 TERM=tmux-256color $P label --session $R; echo EXITED \$?; sleep 30"
    waitfor '  joint' || echo "(the workstation was not up before SIGTERM)"
    pid=$(pgrep -f "^$P label --session $R" | head -1)
    kill -TERM "$pid"
    expect tmux-sigterm-restores "waitfor 'EXITED 143' && ! grep -q '  joint' '$T/pane'"
    tm kill-session -t t
    tm -f /dev/null new-session -d -s t -x 100 -y 30 "env LANG=C.UTF-8 TERM=tmux-256color $P label --session $R; echo EXITED \$?; sleep 30"
    waitfor '  joint' >/dev/null
    tm resize-window -t t -x 70 -y 22
    expect tmux-follows-resize "waitfor 'shapes' && [ \$(wc -L <'$T/pane') -le 70 ] && [ \$(wc -l <'$T/pane') -le 22 ] && waitfor 'centres'"
    # a name typed in a real terminal, with its Backspace. First the shape's preview: the status bar counts
    # the box's centres as soon as the joint graph is up, but a cluster can be picked only once the shape is
    # loaded and its preview made (segments counted); keys typed before that are commands ('p', 'l', Enter)
    until_pane grep -q 'segments [1-9]' "$T/pane" >/dev/null
    tm send-keys -t t ']' i p a l x BSpace m Enter
    expect tmux-name-typed "waitfor 'label 0 is palm' && eventually grep -qx 'name 0 palm' '$R/session.txt'"
    tm send-keys -t t Left
    tm send-keys -t t q
    expect tmux-quit-asks "waitfor 'y quits'"
    tm send-keys -t t y
    expect tmux-quit-yes "waitfor 'EXITED 0'"
    tm kill-session -t t
    # a non-UTF-8 locale gets ASCII; an 8-colour terminal gets only the 8 ANSI colours
    tm -f /dev/null new-session -d -s t -x 100 -y 30 "env LANG=C LC_ALL=C TERM=screen $P label --session $R; echo EXITED \$?; sleep 30"
    expect tmux-ascii-locale "waitfor '  joint' && ! braille '$T/pane' && grep -q '^+-' '$T/pane'"
    tm capture-pane -p -e -t t >"$T/pane-e"
    expect tmux-8-colours "grep -q \$'\\e\\[3[0-7]m' '$T/pane-e' && ! grep -q '38;5;' '$T/pane-e'"
    tm send-keys -t t q
    waitfor 'EXITED 0' >/dev/null
    tm kill-session -t t
    # cancelling a long training: a session whose network trains for many epochs
    C=$T/cancel
    rm -rf "$C"; mkdir -p "$C"; cp -r "$T/cache-keep" "$C/cache"
    tm -f /dev/null new-session -d -s t -x 120 -y 40 "env LANG=C.UTF-8 TERM=tmux-256color $P label $T/cat --session $C --patches 120 --epochs 5000 --iters 4; echo EXITED \$?; sleep 30"
    loaded
    tm send-keys -t t S-Left Space Space
    waitfor 'shapes 2/6 labeled' >/dev/null
    tm send-keys -t t m
    expect tmux-training-progress "waitfor 'training 0/4'"
    tm send-keys -t t c
    expect tmux-training-cancelled "waitfor 'training: cancelled' && [ ! -e '$C/model.psm' ]"
    tm send-keys -t t q
    expect tmux-quit-after-cancel "waitfor 'EXITED 0'"
fi
echo "label: $fails failed"
[ "$fails" = 0 ]
