#!/usr/bin/env bash
# Creates a venv (tests/python/.venv), builds the FMUs and the CLI, and runs the fmpy tests.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${DRIVELINE_VENV:-$here/.venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q -r "$here/requirements.txt"
# cargo-zigbuild (with ziglang) from the venv builds the FMU binaries against glibc 2.17.
export PATH="$venv/bin:$PATH"
# The CLI and fmu-build as the Rust tests build them: the dev-dependencies add features to
# the libraries the driveline crate uses, so a plain `cargo build` would compile it again
# (after tests/run-all.sh's `cargo test` with the same arguments this is up to date). fmu-build
# then builds the FMU library for glibc 2.17 (its own target, the crate without the tests'
# features), and writes Driveline.fmu, Engine.fmu, Vehicle.fmu and DrivelineEngine.fmu; then
# the systems the three-FMU tests run: their FMUs packed and the Rust master's run of each.
(cd "$root" && cargo test --release --workspace --features fmu-build/standard-headers --no-run \
    && "$root/target/release/fmu-build" \
    && "$root/target/release/fmu-build" --system examples/vehicle_tip_in.toml \
    && "$root/target/release/fmu-build" --system tests/python/data/small_vehicle.toml)
cd "$here"
exec "$venv/bin/python" -m pytest -q "$@"
