#!/usr/bin/env bash
# Installs the Debian 12 packages gyro-drift needs, and nothing when they are
# all present already (idempotent). Non-interactive; uses sudo only when not
# root. Usage: scripts/install-deps.sh
set -euo pipefail

packages=(
  # host build
  build-essential cmake ninja-build pkg-config ccache
  libboost-dev libeigen3-dev libfmt-dev libcli11-dev googletest libgtest-dev
  libbenchmark-dev libfast-float-dev nlohmann-json3-dev
  # fuzzing and sanitizers (libFuzzer ships in clang's runtime package)
  clang libclang-rt-14-dev
  # firmware: avr-gcc and Debian's Arduino core
  gcc-avr binutils-avr avr-libc arduino-core-avr arduino-builder
  # virtual rig
  libsimavr-dev libelf-dev
  # capture terminal UI, report figures
  libncurses-dev libplplot-dev plplot-driver-cairo
  # process-level tests: an independent serial client, a real terminal
  python3 python3-serial tmux chromium
  # the Python module gyrodrift (python/) and its tests
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-dask python3-distributed
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
