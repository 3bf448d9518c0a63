#!/usr/bin/env bash
# Re-runs the benchmark tools and rewrites the figure blocks in docs/ with what they print, so
# the tables there cannot drift from the code. A block is
#   <!-- figures:NAME -->
#   ...written by this script: when, which commit, which machine and its speed probe, the command,
#   then the tool's markdown tables (or its whole output as text when it prints no table)...
#   <!-- /figures:NAME -->
# and everything between the two markers is replaced. The blocks are registered below (name, file,
# command); tests/unit/docs checks that every block in docs/ is registered here and the reverse.
#
# Usage: bash tools/update-figures.sh [--only NAME[,NAME...]] [--quick] [--list] [--docs DIR]
#   --only    just these blocks (default: all, about 30 min on the 2-core project machine)
#   --quick   each tool's smoke settings (seconds; the numbers are then not the documented ones,
#             so this is for trying the script, not for committing)
#   --list    print the registered blocks (name, file, command) and exit
#   --docs    rewrite the files under DIR instead of the repository's (DIR holds docs/...)
# Env: BUILD_DIR (default build), AGDDS_DOMAIN_ID (dds_bench's domain, default 198).
# Run it on a machine that does nothing else: the figures are timings.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD_DIR=${BUILD_DIR:-build}
DOMAIN=${AGDDS_DOMAIN_ID:-198}

# name|file|command|quick command   (commands are in $BUILD_DIR/bin, run from the repository root;
# a command starting with "bash " is a script of the repository; '-' = no quick variant: skipped
# with --quick)
FIGURES=(
  "dds-datasharing|docs/benchmarks.md|dds_bench run --sizes-mb 0.1,1,2,4 --rate-hz 10 --count 300 --domain $DOMAIN|dds_bench run --sizes-mb 0.1 --rate-hz 50 --count 20 --domain $DOMAIN"
  "dds-shm|docs/benchmarks.md|dds_bench run --sizes-mb 0.1,1,2,4 --rate-hz 10 --count 300 --delivery shm --domain $DOMAIN|dds_bench run --sizes-mb 0.1 --rate-hz 50 --count 20 --delivery shm --domain $DOMAIN"
  "dds-closed-loop|docs/benchmarks.md|dds_bench run --sizes-mb 0.1,1,2,4 --rate-hz 0 --count 300 --domain $DOMAIN|-"
  "splat-speed|docs/splatting.md|splat_bench --rounds 5 --steps 10 --no-train|splat_bench --quick --rounds 1 --steps 2 --fisher-calls 1 --no-train"
  "mapping-speed|docs/mapping.md|splat_bench --rounds 3 --steps 10|-"
  "mapping-quality|docs/mapping.md|agdds_map_bench --seeds 3 --steps-per-view 1000|-"
  "mapping-quality-full-res|docs/mapping.md|agdds_map_bench --seeds 3 --steps-per-view 1000 --downsample 1 --out-dir out/map_bench_full|-"
  "view-selection-speed|docs/view_selection.md|view_selection_bench --rounds 3|view_selection_bench --quick"
  "grasp-model-speed|docs/grasp_model.md|grasp_model_bench|-"
  "arm-sim|docs/arm_sim.md|arm_sim_bench --frames 50 --seed 1 --trials 10|-"
  "security-cost|docs/deploy.md|bash deploy/security/measure-cost.sh \$BUILD_DIR 300|bash deploy/security/measure-cost.sh \$BUILD_DIR 20"
)

only="" quick=0 list=0 docs_root="$ROOT"
while [ $# -gt 0 ]; do
  case "$1" in
    --only) only="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --list) list=1; shift ;;
    --docs) docs_root="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "update-figures: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done

if [ $list -eq 1 ]; then
  for f in "${FIGURES[@]}"; do IFS='|' read -r name file cmd _ <<< "$f"; printf '%s\t%s\t%s\n' "$name" "$file" "$cmd"; done
  exit 0
fi

# Names asked for must exist.
if [ -n "$only" ]; then
  IFS=',' read -ra wanted <<< "$only"
  for w in "${wanted[@]}"; do
    found=0
    for f in "${FIGURES[@]}"; do [ "${f%%|*}" = "$w" ] && found=1; done
    [ $found -eq 1 ] || { echo "update-figures: no figure block named '$w' (--list shows them)" >&2; exit 2; }
  done
fi
selected() { [ -z "$only" ] || [[ ",$only," == *",$1,"* ]]; }

[ -x "$BUILD_DIR/bin/agdds_speed_probe" ] || { echo "update-figures: $BUILD_DIR/bin has no agdds_speed_probe: build first" >&2; exit 1; }
commit=$(git rev-parse --short HEAD 2> /dev/null || echo "no git")
# Code not yet committed makes the commit id a lie; docs being rewritten do not.
git diff --quiet HEAD -- . ':(exclude)docs' ':(exclude)README.md' 2> /dev/null || commit="$commit + uncommitted changes"

# Replaces the block NAME in FILE by the content of CONTENT_FILE (markers kept).
replace_block() {
  local file=$1 name=$2 content=$3 tmp
  grep -q "^<!-- figures:$name -->\$" "$file" || { echo "update-figures: $file has no block <!-- figures:$name -->" >&2; return 1; }
  grep -q "^<!-- /figures:$name -->\$" "$file" || { echo "update-figures: $file has no end marker <!-- /figures:$name -->" >&2; return 1; }
  tmp=$(mktemp)
  awk -v begin="<!-- figures:$name -->" -v end="<!-- /figures:$name -->" -v content="$content" '
    $0 == begin { print; while ((getline line < content) > 0) print line; skipping = 1; next }
    $0 == end { skipping = 0 }
    !skipping { print }' "$file" > "$tmp"
  mv "$tmp" "$file"
}

failed=0
for f in "${FIGURES[@]}"; do
  IFS='|' read -r name file cmd quick_cmd <<< "$f"
  selected "$name" || continue
  run="$cmd"
  if [ $quick -eq 1 ]; then
    [ "$quick_cmd" = "-" ] && { echo "== $name: no quick variant, skipped"; continue; }
    run="$quick_cmd"
  fi
  target="$docs_root/$file"
  [ -f "$target" ] || { echo "update-figures: $target does not exist" >&2; failed=1; continue; }
  echo "== $name ($file): $run"
  out=$(mktemp) content=$(mktemp)
  start=$(date +%s)
  probe=$("$BUILD_DIR/bin/agdds_speed_probe")
  # shellcheck disable=SC2086  # the command is a word list on purpose
  if [[ "$run" == bash\ * ]]; then
    run=${run//\$BUILD_DIR/$BUILD_DIR}
    cmdline=($run)
  else
    cmdline=($BUILD_DIR/bin/$run)
  fi
  if ! "${cmdline[@]}" > "$out" 2> "$out.err"; then
    echo "update-figures: '$run' failed; $file left as it was:" >&2; tail -20 "$out.err" >&2
    failed=1; rm -f "$out" "$out.err" "$content"; continue
  fi
  {
    echo "Measured $(date -u '+%Y-%m-%d %H:%M') UTC, commit $commit, with \`${run}\`$([ $quick -eq 1 ] && echo ' (QUICK smoke settings: not the documented figures)')."
    echo "$probe (\`agdds_speed_probe\` just before)."
    echo
    if grep -q '^|' "$out"; then
      # The tables as printed, one blank line between tables.
      awk '/^\|/ { print; intable = 1; next } intable { print ""; intable = 0 }' "$out" | sed -e :a -e '/^\n*$/{$d;N;ba' -e '}'
    else
      echo '```text'
      cat "$out"
      echo '```'
    fi
    echo
  } > "$content"
  if replace_block "$target" "$name" "$content"; then
    echo "   rewritten in $(( $(date +%s) - start )) s"
  else
    failed=1
  fi
  rm -f "$out" "$out.err" "$content"
done
exit $failed
