#!/usr/bin/env bash
# Installs exactly the Debian 12 packages that ActiveGrasp-DDS builds and tests with.
# Idempotent: when everything is already there it prints one line and touches nothing.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake pkg-config
  # DDS: runtime, type generator (a Java program), CLI tools (shm clean, discovery server)
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless fastdds-tools
  # maths, geometry, point clouds, images, physics, robot models
  libeigen3-dev libpcl-dev libopencv-dev libsimbody-dev liburdfdom-dev
  # small helpers
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libzstd-dev liblz4-dev
  # tests (openssl: also deploy/security/make-security.sh)
  libgtest-dev tcpdump iproute2 openssl
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "install-deps: done"
fi

# Some tests read our files with other tools' npm packages (tests/node: @mcap/core, Foxglove's
# schemas; versions pinned by its package-lock.json). Optional: without node or the npm registry
# those checks are skipped, and say so; nothing else needs them.
npm_dir="$(dirname "$0")/../tests/node"
if [ -d "$npm_dir/node_modules/@foxglove/schemas" ] && [ "$npm_dir/node_modules/.package-lock.json" -nt "$npm_dir/package-lock.json" ]; then
  echo "install-deps: tests/node npm packages present"
elif command -v npm > /dev/null && command -v node > /dev/null; then
  if (cd "$npm_dir" && timeout 300 npm ci --no-audit --no-fund --loglevel=error > /dev/null 2>&1); then
    echo "install-deps: tests/node npm packages installed"
  else
    echo "install-deps: warning: npm ci in tests/node failed (registry unreachable?): the checks with @mcap/core and Foxglove's schemas will be skipped"
  fi
else
  echo "install-deps: note: no node/npm: the checks with @mcap/core and Foxglove's schemas (tests/node) will be skipped"
fi
