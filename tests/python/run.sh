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
(cd "$root" && cargo build --release --bin driveline && cargo run --release -p fmu-build)
cd "$here"
exec "$venv/bin/python" -m pytest -q "$@"
