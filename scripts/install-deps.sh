#!/usr/bin/env bash
# Installs the Debian 12 packages capsflow needs to build, test and plot.
# Idempotent: when every package is already installed it does nothing and
# needs no network. Set CAPSFLOW_SKIP_DEPS=1 to skip it entirely (e.g. on a
# machine where the libraries come from elsewhere).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libfftw3-dev libhdf5-openmpi-dev libeigen3-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-matplotlib python3-h5py
)

if [[ "${CAPSFLOW_SKIP_DEPS:-0}" == "1" ]]; then
  echo "install-deps: CAPSFLOW_SKIP_DEPS=1, not checking packages"
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps: apt-get not found; install these packages by hand: ${missing[*]}" >&2
  exit 1
fi
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then sudo=(sudo); else
    echo "install-deps: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
