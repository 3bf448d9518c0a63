#!/usr/bin/env bash
# Installs what is needed, builds, and runs the whole test suite (unit + contract tests) while a
# packet capture on every external interface checks that nothing of ours leaves loopback.
# Usage: bash tools/run-tests.sh            (from the repository root, as root or with sudo)
# Env:   BUILD_DIR (default build), JOBS (build jobs, default: number of cores), TEST_JOBS (ctest jobs,
#        default JOBS + 1), CTEST_ARGS (extra ctest flags)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
start=$(date +%s)

bash tools/install-deps.sh
mkdir -p "$BUILD_DIR"
echo "== configure + build ($BUILD_DIR, $JOBS jobs)"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release > "$BUILD_DIR/configure.log" 2>&1 \
  || { cat "$BUILD_DIR/configure.log"; exit 1; }
# Progress: one line per finished target; the full log is kept for when something fails.
set +e
cmake --build "$BUILD_DIR" -j"$JOBS" 2>&1 | tee "$BUILD_DIR/build.log" | grep --line-buffered -E "Built target|error:"
build_rc=${PIPESTATUS[0]}
set -e
if [ "$build_rc" -ne 0 ]; then
  echo "== build FAILED (full log: $BUILD_DIR/build.log)"; grep -E "error" -A5 "$BUILD_DIR/build.log" | head -80; exit 1
fi
echo "== build done in $(( $(date +%s) - start )) s"

fastdds shm clean > /dev/null 2>&1 || true

# Network guard: outbound UDP to DDS ports (7400+) or any multicast on the external interfaces.
guards=()
if [ "$(id -u)" -eq 0 ] && command -v tcpdump > /dev/null; then
  for ifc in $(ip -o link show up | awk -F': ' '{print $2}' | cut -d@ -f1 | grep -v '^lo$'); do
    log="$BUILD_DIR/netguard-$ifc.log"
    tcpdump -i "$ifc" -Q out -n -l -p 'udp and (dst portrange 7400-65535 or dst net 224.0.0.0/4)' > "$log" 2>&1 &
    guards+=("$!:$ifc:$log")
  done
  sleep 1
else
  echo "== network guard skipped (needs root and tcpdump)"
fi

# One job more than cores: most tests wait on discovery and on their services more than they
# compute; the "dds" slots of tests/CMakeLists.txt keep the timing tests to themselves.
TEST_JOBS=${TEST_JOBS:-$(( JOBS + 1 ))}
echo "== ctest ($TEST_JOBS jobs)"
set +e
(cd "$BUILD_DIR" && ctest --output-on-failure -j"$TEST_JOBS" ${CTEST_ARGS:-})
rc=$?
set -e

# "captured", not "received by filter": -Q out is applied after the kernel's filter, so that count
# includes inbound packets (DNS answers to high ports). tcpdump reads the kernel's buffer in blocks
# about once a second: wait that long so a packet of the suite's last second is read too.
[ ${#guards[@]} -gt 0 ] && sleep 1.5
leaks=0
for g in "${guards[@]}"; do
  IFS=: read -r pid ifc log <<< "$g"
  kill -INT "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
  n=$(grep -oE '^[0-9]+ packets? captured' "$log" | grep -oE '^[0-9]+' || echo "?")
  echo "== network guard on $ifc: $n DDS/multicast packets left this host during the suite"
  if [ "$n" != "0" ]; then leaks=1; grep -vE 'packets|listening|^$' "$log" | head -20; fi
done
fastdds shm clean > /dev/null 2>&1 || true
echo "== total $(( $(date +%s) - start )) s"
[ $rc -eq 0 ] && [ $leaks -eq 0 ]
