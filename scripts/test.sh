#!/usr/bin/env bash
# The project's test command (README command 2, run by CI): set-up, every default Rust test,
# then the Python package installed from crates/py and its pytest suite. Long validation runs
# are `--ignored` tests, see the README.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export RUST_BACKTRACE=0
cargo test --release --workspace
# The pytest suite compares Python with this binary bit for bit.
cargo build --release -p sphale-cli
python3 -m pip install -q ./crates/py
python3 -m pytest -q tests/python
