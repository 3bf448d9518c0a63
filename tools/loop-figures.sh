#!/usr/bin/env bash
# The speed and fidelity figures of the loop, each beside its goal, in one Markdown table
# (docs/benchmarks.md, "Loop figures"):
#   target fidelity after 2 and 4 views   agdds_map_bench --seeds PILES --steps-per-view 1000
#   a 1000-step map fit after 2 views     the same run (its first fit: ~25k Gaussians, 160 x 120)
#   Fisher of 192 candidate views         view_selection_bench --methods fisherrf (the whole map)
#   pile settling, median per pile        arm_sim_bench --piles PILES (10 objects, no scene cache)
#   pile trials per second per core       the same run: 1 / median CPU of PILES x 10 pile trials
# With --before DIR (a build of an older commit, e.g. from `git worktree add`), every tool runs
# from both builds, before then after, tool by tool, so that the machine's drift hits both
# alike, and the table has both columns. The machine-speed probe runs first and last.
#
# Usage: bash tools/loop-figures.sh [--before BUILD_DIR] [--piles N (default 10)] [--quick]
#                                   [--out FILE (the table, also printed)]
#   --quick  2 piles and 100 mapping steps per view: minutes, to try the script; these numbers
#            are not the goals' figures.
# Env: BUILD_DIR (the "after" build, default build). About 30 min per build with 10 piles on
# the 2-core project machine; run it on a machine that does nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
AFTER=${BUILD_DIR:-build}
BEFORE="" PILES=10 STEPS=1000 OUT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --before) BEFORE=$2; shift 2 ;;
    --piles) PILES=$2; shift 2 ;;
    --quick) PILES=2 STEPS=100; shift ;;
    --out) OUT=$2; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "loop-figures: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ "$PILES" -ge 2 ] 2> /dev/null || { echo "loop-figures: --piles needs 2 or more (medians)" >&2; exit 2; }
builds=("$AFTER") tags=(after)
[ -n "$BEFORE" ] && builds=("$BEFORE" "$AFTER") tags=(before after)
for b in "${builds[@]}"; do
  for t in agdds_speed_probe agdds_map_bench view_selection_bench arm_sim_bench; do
    [ -x "$b/bin/$t" ] || { echo "loop-figures: $b/bin/$t is missing: build it first" >&2; exit 1; }
  done
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

probe_first=$("$AFTER/bin/agdds_speed_probe")
echo "$probe_first"
# Runs one tool from each build in turn (before, then after), its output in $work/KEY_<tag>.log.
run_each() {  # KEY TOOL ARGS... (a literal @OUT@ in ARGS becomes $work/KEY_<tag>)
  local key=$1 tool=$2 i b t
  shift 2
  for i in "${!builds[@]}"; do
    b=${builds[$i]} t=${tags[$i]}
    echo "== $t ($b): $tool ${*//@OUT@/$work/${key}_$t}"
    "$b/bin/$tool" "${@//@OUT@/$work/${key}_$t}" > "$work/${key}_$t.log" 2>&1 || { tail -20 "$work/${key}_$t.log"; exit 1; }
  done
}
run_each map agdds_map_bench --seeds "$PILES" --steps-per-view "$STEPS" --threads 2 --out-dir @OUT@
run_each vs view_selection_bench --methods fisherrf --threads 2 --rounds 3
run_each arm arm_sim_bench --piles "$PILES" --trials 10 --frames 5 --seed 1
probe_last=$("$AFTER/bin/agdds_speed_probe")
echo "$probe_last"

# Figures of one build, one per line, in the order of the table's rows.
figures() {
  local t=$1
  # agdds_map_bench's summary: | views | target px | PSNR | to surface p50 / p90 | surface to map p50 / p90 |
  for v in 4 2; do
    awk -F'|' -v v="$v" 'NF == 7 && $2 + 0 == v && $3 ~ /\// {
        split($5, a, "/"); split($6, b, "/"); gsub(/ /, "", a[1]); gsub(/ /, "", b[1]); print a[1] " / " b[1] }' \
      "$work/map_$t.log" | tail -1
  done
  # Per-seed rows (12 fields): the first fit's training time, median over the piles.
  awk -F'|' 'NF == 14 && $3 + 0 == 2 { print $12 + 0 }' "$work/map_$t.log" | sort -g |
    awk '{ v[NR] = $1 } END { if (NR) printf "%.1f\n", v[int(NR / 2) + 1]; else print "?" }'
  awk -F'|' '$2 ~ /fisherrf/ && $3 + 0 == 2 { printf "%.2f\n", $4 / 1000 }' "$work/vs_$t.log" | tail -1
  sed -n 's/^pile settling over .*: median \([0-9.]*\) s CPU.*/\1/p' "$work/arm_$t.log"
  sed -n 's/^pile trials over .* = \([0-9.]*\) trials\/s per core$/\1/p' "$work/arm_$t.log"
}
labels=("target fidelity, 4 views: to surface / surface to map, p50 (mm)"
        "target fidelity, 2 views: to surface / surface to map, p50 (mm)"
        "1000-step map fit after 2 views, median over piles (s, 2 threads)"
        "Fisher of 192 candidate views, whole map (s, 2 threads)"
        "pile settling, median per 10-object pile (s CPU)"
        "pile trials, 1 / median CPU per trial (trials/s per core)")
goals=("<= 3 / <= 3" "<= 5 / <= 5" "<= 5" "<= 1" "<= 3" ">= 1.5")
mapfile -t after < <(figures after)
[ -n "$BEFORE" ] && mapfile -t before < <(figures before)
[ "$STEPS" -eq 1000 ] || labels[2]="${STEPS}-step map fit after 2 views (--quick), median over piles (s, 2 threads)"

table=$work/table.md
{
  echo "Measured $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD 2> /dev/null || echo '?'), $PILES piles, $STEPS mapping steps per view."
  echo "Speed probe at the start: ${probe_first#machine: }; at the end: ${probe_last#machine: }"
  echo
  if [ -n "$BEFORE" ]; then
    echo "| figure | goal | before ($BEFORE) | after ($AFTER) |"
    echo "|---|---|---:|---:|"
  else
    echo "| figure | goal | measured |"
    echo "|---|---|---:|"
  fi
  for i in "${!labels[@]}"; do
    if [ -n "$BEFORE" ]; then
      echo "| ${labels[$i]} | ${goals[$i]} | ${before[$i]:-?} | ${after[$i]:-?} |"
    else
      echo "| ${labels[$i]} | ${goals[$i]} | ${after[$i]:-?} |"
    fi
  done
} > "$table"
echo
cat "$table"
[ -z "$OUT" ] || cp "$table" "$OUT"
