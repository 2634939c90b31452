#!/usr/bin/env bash
# Runs every test of the project: the Rust unit and integration tests (release mode: the
# numerical tests integrate tens of thousands of steps), then the FMU tests with fmpy and
# pythonfmu (tests/python/run.sh creates their virtual environment, installs the pinned
# packages and builds both FMUs with cargo-zigbuild for glibc 2.17).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release --workspace
bash tests/python/run.sh
