#!/usr/bin/env bash
# Figures of the three-host deployment of docs/deploy.md, on one machine: three network namespaces
# joined by veth links to a bridge (as contract_multi_host), the LAN profiles of make-profile.sh, a
# discovery server on host A. Prints
#   1. time from start to every service READY: arm_sim on A, mapping + inference on B,
#      view_selection on C, the three launchers started at once (as after a power-up);
#   2. one-way latency of 2 MiB samples at 10 Hz, A -> B over the veth (UDP), against one host
#      (both processes in A's namespace with the built-in loopback profile: SHM);
#   3. the discovery server's CPU time and peak RSS over all of it;
#   4. the traffic on B's link over 10 s while the services idle (discovery and heartbeats).
# --secured: the same with DDS Security, as docs/deploy.md sets it up: peer-list discovery (no
# server), each host with its own identities signed by one CA, every process with its identity.
# Needs root (ip netns). Usage: deploy/lan/measure-split.sh BUILD_DIR [COUNT=200] [DOMAIN=195] [--secured]
set -euo pipefail
secured=0 args=()
for a in "$@"; do if [ "$a" = "--secured" ]; then secured=1; else args+=("$a"); fi; done
set -- "${args[@]}"
build=$(cd "${1:?usage: measure-split.sh BUILD_DIR [COUNT] [DOMAIN] [--secured]}" && pwd)
count=${2:-200}
domain=${3:-195}
here=$(cd "$(dirname "$0")" && pwd)
bin=$build/bin
[ "$(id -u)" -eq 0 ] || { echo "measure-split.sh: needs root (network namespaces)" >&2; exit 2; }
pre=agddsm$$ net=10.79.$(( $$ % 200 + 20 ))
dir=$(mktemp -d)
ns() { echo "$pre-$1"; }
ip_of() { case $1 in a) echo "$net.1" ;; b) echo "$net.2" ;; c) echo "$net.3" ;; esac; }
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  sleep 2
  for h in a b c; do ip netns delete "$(ns $h)" 2> /dev/null || true; done
}
trap cleanup EXIT

for h in a b c; do ip netns add "$(ns $h)"; ip -n "$(ns $h)" link set lo up; done
ip -n "$(ns a)" link add br0 type bridge
ip -n "$(ns a)" link set br0 up
ip -n "$(ns a)" addr add "$(ip_of a)/24" dev br0
for h in b c; do
  ip -n "$(ns a)" link add "v$h" type veth peer name eth0 netns "$(ns $h)"
  ip -n "$(ns a)" link set "v$h" master br0 up
  ip -n "$(ns $h)" link set eth0 up
  ip -n "$(ns $h)" addr add "$(ip_of $h)/24" dev eth0
done
discovery="$(ip_of a):11811"
[ $secured -eq 0 ] || discovery="--peers $(ip_of a),$(ip_of b),$(ip_of c)"
for h in a b c; do bash "$here/make-profile.sh" $discovery "$(ip_of $h)" > "$dir/profile-$h.xml"; done
# Runs a command on host h with h's profile.
in_host() { local h=$1; shift; env AGDDS_DDS_PROFILE="$dir/profile-$h.xml" ip netns exec "$(ns "$h")" "$@"; }
# What a process of host h adds to use identity id (nothing unsecured); the launcher's option.
identity() { [ $secured -eq 0 ] || echo "--dds-profile $dir/pki-$1/$2/profile.xml"; }
security_dir() { [ $secured -eq 0 ] || echo "--security-dir $dir/pki-$1"; }

server=""
if [ $secured -eq 1 ]; then
  bash "$here/../security/make-security.sh" "$dir/pki-ca" --identities viewer > /dev/null
  declare -A ids=([a]=arm_sim,tools,bench [b]=mapping,inference,tools,bench [c]=view_selection,tools)
  for h in a b c; do
    bash "$here/../security/make-security.sh" "$dir/pki-$h" --ca "$dir/pki-ca" --identities "${ids[$h]}" \
      --base-profile "$dir/profile-$h.xml" > /dev/null
  done
else
  (cd "$dir" && exec ip netns exec "$(ns a)" fast-discovery-server -i 0 -l "$(ip_of a)" -p 11811 > "$dir/server.log" 2>&1) &
  server=$!
  pids+=("$server")
  for _ in $(seq 100); do grep -q "Server is running" "$dir/server.log" && break; sleep 0.1; done
fi

cat > "$dir/a.yaml" << 'EOF'
name: measure_a
services:
  - name: arm_sim
    executable: arm_sim_service
EOF
cat > "$dir/b.yaml" << 'EOF'
name: measure_b
services:
  - name: mapping
    executable: mapping_service
  - name: inference
    executable: inference_service
EOF
cat > "$dir/c.yaml" << 'EOF'
name: measure_c
services:
  - name: view_selection
    executable: view_selection_service
EOF
t0=$(date +%s.%N)
for h in a b c; do
  env AGDDS_DDS_PROFILE="$dir/profile-$h.xml" ip netns exec "$(ns $h)" \
    "$bin/agdds_launch" "$dir/$h.yaml" --bin-dir "$bin" --run-dir "$dir/run-$h" --domain "$domain" $(security_dir $h) \
    > "$dir/launch-$h.log" 2>&1 &
  pids+=("$!")
done
for h in a b c; do
  for _ in $(seq 1200); do grep -q "all services READY" "$dir/launch-$h.log" && break; sleep 0.05; done
  grep -q "all services READY" "$dir/launch-$h.log" || { echo "host $h not READY in 60 s:"; cat "$dir/launch-$h.log"; exit 1; }
done
t_ready=$(date +%s.%N)
in_host a "$bin/agdds_status" --domain "$domain" $(identity a tools) --command ping --service '*' > "$dir/status.log" 2>&1 || true
answered=$(grep -c "READY OK" "$dir/status.log" || true)
t_status=$(date +%s.%N)
# Sum of the named counters of B's link (rx_bytes, tx_bytes).
link_b() {
  local files=() c
  for c in "$@"; do files+=("/sys/class/net/eth0/statistics/$c"); done
  ip netns exec "$(ns b)" awk '{ s += $1 } END { print s }' "${files[@]}"
}
idle0=$(link_b rx_bytes tx_bytes); sleep 10; idle1=$(link_b rx_bytes tx_bytes)
if [ $secured -eq 1 ]; then
  echo "## time to healthy (3 hosts, 4 services, DDS Security, peer-list discovery)"
else
  echo "## time to healthy (3 hosts, 4 services, one discovery server)"
fi
awk -v a="$t0" -v b="$t_ready" -v c="$t_status" -v n="$answered" 'BEGIN {
  printf "every launcher reported all its services READY %.1f s after the start; agdds_status ping * on A: %d of 4 answered, %.1f s\n", b - a, n, c - b }'
grep -h "READY  pid" "$dir"/launch-*.log | sed 's/^/  /'
awk -v a="$idle0" -v b="$idle1" 'BEGIN { printf "idle traffic on B'"'"'s link (sent + received, 10 s, 2 services on B): %.1f KiB/s\n", (b - a) / 10240 }'
for p in "${pids[@]}"; do [ "$p" = "$server" ] || kill -TERM "$p" 2> /dev/null || true; done
for p in "${pids[@]}"; do [ "$p" = "$server" ] || wait "$p" 2> /dev/null || true; done
pids=($server)

echo "## 2 MiB at 10 Hz, $count samples: one-way latency"
in_host b "$bin/dds_bench" --domain "$domain" $(identity b bench) echo > "$dir/echo-b.log" 2>&1 &
echo_b=$!
pids+=("$echo_b")
rx0=$(link_b rx_bytes)
in_host a "$bin/dds_bench" --domain "$domain" $(identity a bench) run --sizes-mb 2 --rate-hz 10 --count "$count" --responder-elsewhere > "$dir/bench-ab.log" 2>&1
echo "A -> B (over the veth: $(( ($(link_b rx_bytes) - rx0) / 1048576 )) MiB received by B's link; the delivery column is the QoS asked for):"
grep -E "^\| (size|---|2.0)" "$dir/bench-ab.log" | sed 's/^/  /'
kill -TERM "$echo_b"; wait "$echo_b" 2> /dev/null || true
if [ $secured -eq 1 ]; then
  in_host a "$bin/dds_bench" --domain "$domain" $(identity a bench) run --sizes-mb 2 --rate-hz 10 --count "$count" > "$dir/bench-a.log" 2>&1
  echo "one host (both in A, secured, bench identity):"
else
  ip netns exec "$(ns a)" "$bin/dds_bench" --domain "$domain" run --sizes-mb 2 --rate-hz 10 --count "$count" > "$dir/bench-a.log" 2>&1
  echo "one host (A, built-in loopback profile):"
fi
grep -E "^\| 2.0" "$dir/bench-a.log" | sed 's/^/  /'

[ -n "$server" ] || exit 0
echo "## discovery server"
awk -v hz="$(getconf CLK_TCK)" '{ printf "CPU (user+sys) %.2f s over the run\n", ($14 + $15) / hz }' "/proc/$server/stat"
awk '/VmHWM/ { printf "peak RSS %.1f MiB\n", $2 / 1024 }' "/proc/$server/status"
awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "(%.0f s since the services started)\n", b - a }'
