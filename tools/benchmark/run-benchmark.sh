#!/usr/bin/env bash
# Runs the benchmark: seeded episodes per policy on the same scenes (paired), through the launcher
# (every service its own process), then the tables and plots (agdds_benchmark_report).
#   main    activegrasp, fisherrf, breyer, random, fixed: one after the other on each seed's scene
#   lambda  activegrasp with lambda 1e-1, 1e-2, 1e-3, against 1e-4
#   n       activegrasp with N = 128, 256 grasps for the entropy gradient, against 512
# The reference of an ablation (lambda 1e-4, N 512) is the main setting's activegrasp: an episode
# is bit-identical on rerun (seeded, thread-count independent; docs/results.md), so the ablations
# reuse main's activegrasp lines for their seeds and run them (into main's file) only where missing.
# Resumable: every episode appends a line to OUT/<setting>/seeds_A_B.jsonl and a rerun skips the
# episodes already there. Shardable: run seed ranges anywhere (--seeds 0:50, --seeds 50:100) and
# put their .jsonl files in one folder; the report merges every .jsonl under OUT/<setting>.
# Usage: bash tools/benchmark/run-benchmark.sh [--seeds A:B] [--settings main,lambda,n] [--quick]
#                                              [--out-dir DIR] [--domain N] [-- more orchestrator flags]
# The services run on DDS domain 200 unless --domain says otherwise, so that a benchmark does not
# share domain 0 (every binary's default) with an episode or a test run by hand meanwhile.
set -euo pipefail
cd "$(dirname "$0")/../.."
# The committed lines (results/) were made on the splatting kernels' baseline lanes, which give the
# same bits on every x86-64; the AVX2 lanes are faster but round gradients differently, so their
# episodes are not those lines' (docs/splatting.md). AGDDS_SPLAT_LANES=best to take them anyway.
export AGDDS_SPLAT_LANES=${AGDDS_SPLAT_LANES:-baseline}
BUILD_DIR=${BUILD_DIR:-build}
seeds=0:10 settings=main out=results/benchmark spec=deploy/launch/benchmark.yaml domain=200 extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --settings) settings=$2; shift 2 ;;
    --out-dir) out=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --quick) spec=deploy/launch/benchmark-quick.yaml; out=${out/%benchmark/benchmark-quick}
             extra+=(--candidates 64 --ig-grasps 128 --ig-steps 50 --ig-fit-steps 20 --exec-grasps 256 --exec-steps 50); shift ;;
    --) shift; extra+=("$@"); break ;;
    *) echo "unknown argument $1 (see the usage at the top of $0)"; exit 2 ;;
  esac
done
first=${seeds%:*} last=${seeds#*:}
episodes=$((last - first))
[ "$episodes" -ge 1 ] || { echo "--seeds A:B needs B > A"; exit 2; }
for t in agdds_launch orchestrator arm_sim_service mapping_service inference_service view_selection_service agdds_benchmark_report; do
  [ -x "$BUILD_DIR/bin/$t" ] || { echo "$BUILD_DIR/bin/$t is missing: build the project first (cmake --build $BUILD_DIR)"; exit 1; }
done
start=$(date +%s)
run() {  # setting, tag, orchestrator flags...
  local setting=$1 tag=$2; shift 2
  local results="$out/$setting/seeds_${first}_${last}.jsonl"
  mkdir -p "$out/$setting"
  echo "== $setting${tag:+ ($tag)}: seeds $first..$((last - 1)) -> $results"
  "$BUILD_DIR/bin/agdds_launch" "$spec" --domain "$domain" --run-dir "$out/runs/$setting${tag:+-$tag}-${first}_${last}" -- \
    --seed "$first" --episodes "$episodes" --results "$(realpath "$results")" ${tag:+--tag "$tag"} "$@" "${extra[@]}" \
    || echo "== $setting${tag:+ ($tag)}: some episodes did not complete (see above); rerun the same command to retry them"
}
for setting in ${settings//,/ }; do
  case "$setting" in
    main) run main "" --method activegrasp,fisherrf,breyer,random,fixed ;;
    lambda) run main "" --method activegrasp
            for l in 1e-1 1e-2 1e-3; do run lambda "lambda$l" --method activegrasp --lambda "$l"; done ;;
    n) run main "" --method activegrasp
       for n in 128 256; do run n "n$n" --method activegrasp --ig-grasps "$n"; done ;;
    *) echo "unknown setting $setting (main, lambda, n)"; exit 2 ;;
  esac
  inputs=("$out/$setting")
  # An ablation's report: its lines and the reference's (main's other policies too), over this
  # run's seeds only, so a main table of more seeds is not plotted beside it.
  [ "$setting" = main ] || inputs+=("$out/main" --seeds "$seeds")
  "$BUILD_DIR/bin/agdds_benchmark_report" "${inputs[@]}" --out-dir "$out/$setting/report" --reference activegrasp
done
echo "== benchmark done in $(( $(date +%s) - start )) s; tables: $out/<setting>/report/results.md"
