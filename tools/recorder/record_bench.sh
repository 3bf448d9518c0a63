#!/usr/bin/env bash
# Sustained recording benchmark: agdds_record (uncompressed, ag/bench/ping only) records the 2 MiB
# samples of `dds_bench run` (closed loop: each sample waits for the acknowledgment of the
# previous one, from the echo responder and the recorder). Prints the recorded count (end to end,
# from the file), the rate over the recorded log-time span, and the recorder's CPU (user + sys,
# from /proc between the first and the last sample, so start-up is left out) and peak RSS.
#
#   tools/recorder/record_bench.sh BUILD_DIR [COUNT=200] [OUT_DIR=/tmp/agdds_record_bench] [--compression C]
#
# Environment: AGDDS_BENCH_RATE_HZ (default 0 = closed loop; e.g. 50 = open loop at 50 Hz, where a
# recorder that falls behind the writer's KEEP_LAST history loses samples), AGDDS_RECORD_BIN (another
# agdds_record binary, to compare builds), AGDDS_BENCH_DOMAIN (default 231).
set -euo pipefail
build=${1:?usage: record_bench.sh BUILD_DIR [COUNT] [OUT_DIR] [recorder options...]}
count=${2:-200}
out=${3:-/tmp/agdds_record_bench}
shift $(( $# < 3 ? $# : 3 ))
bin=$build/bin
domain=${AGDDS_BENCH_DOMAIN:-231}
rm -rf "$out/rec"
mkdir -p "$out/rec"
file=$out/rec/bench.mcap  # with --split-*: bench_0000.mcap, ... in the same directory
"${AGDDS_RECORD_BIN:-$bin/agdds_record}" --domain "$domain" -o "$file" --include ag/bench/ping "$@" > "$out/record.log" 2>&1 &
rec=$!
trap 'kill -INT $rec 2>/dev/null || true' EXIT
for _ in $(seq 100); do grep -q "recording 1 topics" "$out/record.log" && break; sleep 0.1; done

ticks() { awk '{print $14 + $15}' "/proc/$rec/stat"; }
hz=$(getconf CLK_TCK)
t0=$(ticks)
"$bin/dds_bench" --domain "$domain" --delivery shm run --sizes-mb 2 --count "$count" --rate-hz "${AGDDS_BENCH_RATE_HZ:-0}" > "$out/bench.log" 2>&1
t1=$(ticks)
hwm_kb=$(awk '/VmHWM/ {print $2}' "/proc/$rec/status")
kill -INT $rec
wait $rec || { echo "recorder exited with $?"; cat "$out/record.log"; exit 1; }
trap - EXIT

"$bin/agdds_mcap_info" "$out/rec" > "$out/info.txt"
recorded=$(awk -F'Count: ' '/Topic: ag\/bench\/ping/ {split($2, a, " "); print a[1]}' "$out/info.txt")
duration=$(awk '/^Duration:/ {print $2}' "$out/info.txt")
bytes=$(( recorded * 2 * 1048576 ))
awk -v n="$recorded" -v c="$count" -v d="$duration" -v b="$bytes" -v t="$((t1 - t0))" -v hz="$hz" -v hwm="$hwm_kb" '
BEGIN {
  cpu = t / hz; mib = b / 1048576; gib = b / 1073741824
  printf "recorded %d of %d samples of 2 MiB (%.0f MiB) over %.3f s of log time: %.0f MiB/s\n", n, c, mib, d, mib / d
  printf "recorder CPU (user+sys) during the run: %.2f s = %.2f s per GiB = %.0f%% of one core over the span\n", cpu, cpu / gib, 100 * cpu / d
  printf "recorder peak RSS: %.1f MiB\n", hwm / 1024
}'
echo "dds_bench: $(tail -1 "$out/bench.log")"
