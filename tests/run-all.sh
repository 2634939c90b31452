#!/usr/bin/env bash
# Runs every test of the project: the Rust unit and integration tests (release mode: the
# numerical tests integrate tens of thousands of steps).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --workspace
