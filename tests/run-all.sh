#!/usr/bin/env bash
# Runs every test of the project: the Rust unit and integration tests (release mode: the
# numerical tests integrate tens of thousands of steps), then the FMU tests with fmpy and
# pythonfmu (tests/python/run.sh creates their virtual environment, installs the pinned
# packages and builds both FMUs with cargo-zigbuild for glibc 2.17).
#
# The Rust tests build with the feature standard-headers: the FMI exports and the importer
# checked against the standard's headers by fmi-sys, whose bindgen needs libclang. It is
# installed from Debian's packages (libclang-dev) when the machine has none.
set -euo pipefail
cd "$(dirname "$0")/.."

has_libclang() {
    [ -n "${LIBCLANG_PATH:-}" ] && return 0
    compgen -G "/usr/lib/llvm-*/lib/libclang.so*" >/dev/null \
        && compgen -G "/usr/lib/llvm-*/lib/clang/*/include/stddef.h" >/dev/null
}
if ! has_libclang; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    echo "installing libclang-dev (bindgen of the FMI headers)" >&2
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get install -y --no-install-recommends libclang-dev >/dev/null \
        || { $sudo apt-get update >/dev/null && $sudo apt-get install -y --no-install-recommends libclang-dev >/dev/null; } \
        || { echo "error: libclang is needed (Debian: apt-get install libclang-dev)" >&2; exit 1; }
fi

cargo test --release --workspace --features fmu-build/standard-headers
bash tests/python/run.sh
