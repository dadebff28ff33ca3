#!/usr/bin/env bash
# The project's test command (README command 2, run by CI): set-up, then every default test.
# Long validation runs are `--ignored` tests, see the README.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export RUST_BACKTRACE=0
cargo test --release --workspace
