#!/usr/bin/env bash
# What DDS Security costs on this host: the 2 MB frame path (dds_bench between two processes,
# 10 Hz) and discovery (a fresh agdds_status process until its ping of a running service is
# answered), each without and with security (the bench and tools identities of a fresh
# make-security.sh run). Prints one markdown table.
# Usage: bash deploy/security/measure-cost.sh [BUILD_DIR] [COUNT]     (defaults: build, 300)
# Env: AGDDS_DOMAIN_ID (default 197). Run it on an idle machine: the figures are timings.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${1:-build}
COUNT=${2:-300}
DOMAIN=${AGDDS_DOMAIN_ID:-197}
bin="$BUILD_DIR/bin"
pki=$(mktemp -d)
trap 'rm -rf "$pki"; pkill -f "dds_bench --domain $DOMAIN" 2> /dev/null || true' EXIT
bash deploy/security/make-security.sh "$pki/out" > /dev/null

row_of() {  # the 2.0 MB row of dds_bench's table: p50 p99 max lost
  awk -F'|' '$2 ~ /^ *2\.0 *$/ { gsub(/ /, ""); print $8, $9, $10, $7 }'
}
ping_ms() {  # median of 5 fresh agdds_status pings of the responder, ms
  local profile_args=("$@") times=() t0 t1
  for _ in 1 2 3 4 5; do
    t0=$(date +%s%N)
    "$bin/agdds_status" --domain "$DOMAIN" "${profile_args[@]}" --command ping --service dds_bench_echo > /dev/null 2>&1 || { echo "n/a"; return; }
    t1=$(date +%s%N)
    times+=($(( (t1 - t0) / 1000000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | sed -n 3p
}

echo "| security | 2 MB p50 (ms) | p99 (ms) | max (ms) | lost of $COUNT | fresh agdds_status ping answered (ms, median of 5) |"
echo "|---|---:|---:|---:|---:|---:|"
for mode in off on; do
  args=()
  [ "$mode" = on ] && args=(--dds-profile "$pki/out/bench/profile.xml")
  read -r p50 p99 max lost < <("$bin/dds_bench" --domain "$DOMAIN" "${args[@]}" run --sizes-mb 2 --rate-hz 10 --count "$COUNT" 2> /dev/null | row_of)
  "$bin/dds_bench" --domain "$DOMAIN" "${args[@]}" echo > /dev/null 2>&1 &
  echo_pid=$!
  sleep 3
  tool_args=()
  [ "$mode" = on ] && tool_args=(--dds-profile "$pki/out/tools/profile.xml")
  ping=$(ping_ms "${tool_args[@]}")
  kill -INT "$echo_pid"; wait "$echo_pid" 2> /dev/null || true
  echo "| $mode | $p50 | $p99 | $max | $lost | $ping |"
done
