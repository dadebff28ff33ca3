#!/usr/bin/env bash
# One-time set-up on a fresh Debian machine that has Rust and Python: the HDF5 C library
# (Debian's libhdf5-dev, found through pkg-config by hdf5-metno) and the Python packages used
# by the Python package, its tests and the plot scripts. Safe to run again: it installs only what is missing.
set -euo pipefail

missing=()
pkg-config --version >/dev/null 2>&1 || missing+=(pkg-config)
if ! pkg-config --exists hdf5 2>/dev/null; then
    missing+=(libhdf5-dev)
fi
if ((${#missing[@]})); then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    echo "setup: installing ${missing[*]} (apt)" >&2
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if ! python3 -c "import numpy, h5py, matplotlib, pytest, maturin" >/dev/null 2>&1; then
    echo "setup: installing numpy, h5py, matplotlib, pytest, maturin (pip)" >&2
    python3 -m pip install -q numpy h5py matplotlib pytest "maturin>=1.9.4,<2"
fi
