#!/usr/bin/env bash
# The project's test command (README command 2, run by CI): set-up, every default Rust test,
# then the Python package installed from crates/py and its pytest suite. Long validation runs
# are `--ignored` tests, see the README.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export RUST_BACKTRACE=0
# Builds target/release/sphale too, which the pytest suite compares with Python bit for bit.
# No separate `cargo build -p sphale-cli`: without the dev-dependencies its features differ and
# it would rebuild sphale-core (4 min); the wheel shares this build (see crates/py/Cargo.toml).
cargo test --release --workspace
python3 -m pip install -q ./crates/py
python3 -m pytest -q tests/python
