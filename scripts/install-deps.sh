#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Install spmhd's build dependencies on Debian 12 (or a close relative) with apt-get; only what is missing.
# Runs as root, or through sudo when not root. Safe to run repeatedly.
set -euo pipefail

# libclang-rt-dev: clang's sanitizer and libFuzzer runtimes (libclang-rt-14-dev; only recommended by clang, and
# recommends are not installed below), for the sanitizer and fuzzing legs of .ci/run;
# libhdf5-dev: snapshots and checkpoints (optional component, on when found); libtomlplusplus-dev: --config files;
# python3-h5py, python3-yt: the snapshot tests and tools/; python3-numpy, python3-matplotlib: tools/ figures;
# splash: SPH visualisation (Debian's build reads CSV/ASCII, not HDF5)
packages=(cmake make g++ clang libclang-rt-dev libomp-dev libeigen3-dev catch2 libbenchmark-dev
          libhdf5-dev libtomlplusplus-dev python3-numpy python3-matplotlib python3-h5py python3-yt splash)

if ! command -v dpkg-query >/dev/null 2>&1 || ! command -v apt-get >/dev/null 2>&1; then
    echo "install-deps.sh: needs a Debian-based system (dpkg-query and apt-get). Install by hand:" >&2
    echo "  ${packages[*]}" >&2
    exit 1
fi

missing=()
for pkg in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps.sh: all dependencies present"
    exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
    sudo=()
elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
else
    echo "install-deps.sh: not root and no sudo; as root run: apt-get install ${missing[*]}" >&2
    exit 1
fi

echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
