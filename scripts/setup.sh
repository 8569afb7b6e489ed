#!/usr/bin/env bash
# Installs what railvib needs from Debian 12's archive (only what is missing; quiet when
# nothing is), then configures and builds the release preset. Safe to run again and again.
# Usage: bash scripts/setup.sh        (run by scripts/run.sh and scripts/test.sh)
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config clang-format git
  libeigen3-dev libfftw3-dev libsundials-dev libceres-dev libsuitesparse-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-dev python3-pytest pybind11-dev
  file dpkg-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "railvib setup: installing ${missing[*]}"
  as_root=(env DEBIAN_FRONTEND=noninteractive)
  if [ "$(id -u)" -ne 0 ]; then as_root=(sudo env DEBIAN_FRONTEND=noninteractive); fi
  "${as_root[@]}" apt-get update -qq >/dev/null
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
mkdir -p build
log="$root/build/setup.log"
if ! { cmake --preset release && cmake --build --preset release; } >"$log" 2>&1; then
  tail -n 60 "$log"
  echo "railvib setup: the build failed; the full log is $log" >&2
  exit 1
fi
