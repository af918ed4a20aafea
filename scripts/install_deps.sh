#!/usr/bin/env bash
# Installs the Debian packages kickbench needs to build and test, and nothing else.
# Says what it installs; does nothing (and needs no network) when all are present.
# Usage: scripts/install_deps.sh        (run as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libbullet-dev libeigen3-dev libboost-math-dev libtbb-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  liburdfdom-dev libtinyxml-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libceres-dev libnlopt-dev gnuplot-nox
  libopenmpi-dev openmpi-bin
  clang-14 libclang-rt-14-dev   # make fuzz: libFuzzer and the sanitizers' runtimes
  chromium libpng-dev           # tests only: the 3-D view rendered headless, its screenshots decoded
  ffmpeg                        # kickbench view --video (and its test)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install_deps: installing missing Debian packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo_cmd=(sudo); else
    echo "install_deps: need root to install: ${missing[*]}" >&2; exit 2
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install_deps: done"
