#!/usr/bin/env bash
# Installs every Debian 12 package kairos needs to build, test, plot and
# benchmark. Quick no-op when everything is present. Uses sudo when not root.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config clang libclang-rt-14-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  cyclonedds-dev cyclonedds-tools
  libfastrtps-dev fastddsgen fastdds-tools
  iproute2 procps
  iceoryx                 # iox-roudi: the shared-memory daemon of Cyclone DDS's iceoryx transport (--transport shm)
  liblz4-dev libzstd-dev
  libboost-dev            # kairos-foxglove: Boost.Beast WebSocket server (header-only)
  openssl libssl-dev      # DDS Security: `kairos security init` (openssl tool), file checks (libcrypto)
)
# Node.js runs Foxglove's own MCAP readers in the `record` tests; Debian's
# nodejs/npm only when the machine has no node of its own.
command -v npm >/dev/null || PACKAGES+=(nodejs npm)

# Foxglove's npm packages (pinned by tests/record/package-lock.json), reinstalled
# when node_modules is missing or older than the lockfile.
npm_deps() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/record"
  [ -f "$dir/node_modules/.package-lock.json" ] && [ ! "$dir/package-lock.json" -nt "$dir/node_modules/.package-lock.json" ] && return 0
  command -v npm >/dev/null || { echo "setup-deps: npm not found (install nodejs and npm)" >&2; exit 2; }
  echo "setup-deps: npm ci in tests/record" >&2
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null) ||
    { echo "setup-deps: npm ci failed in $dir (is the npm registry reachable?)" >&2; exit 2; }
}

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && { npm_deps; exit 0; }

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup-deps: need root or sudo to install: ${missing[*]}" >&2; exit 3; }
  SUDO="sudo"
fi
echo "setup-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_deps
