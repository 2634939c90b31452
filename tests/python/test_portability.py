"""The shipped FMU binaries: only FMI symbols exported, no glibc newer than 2.17, and no
dependency beyond the C runtime (libc, libm, libgcc_s and glibc's libpthread, libdl, librt)."""
import re
import subprocess
import zipfile

import pytest

from conftest import FMU2, FMU3, _require

ALLOWED_LIBRARIES = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "libpthread.so.0",
                     "libdl.so.2", "librt.so.1", "ld-linux-x86-64.so.2"}


@pytest.fixture(scope="module", params=[(FMU2, "binaries/linux64/Driveline.so"),
                                        (FMU3, "binaries/x86_64-linux/Driveline.so")],
                ids=["fmi2", "fmi3"])
def binary(request, tmp_path_factory):
    fmu, member = request.param
    out = tmp_path_factory.mktemp("bin")
    with zipfile.ZipFile(_require(fmu)) as z:
        z.extract(member, out)
    return out / member


def test_only_fmi_symbols_are_exported(binary):
    out = subprocess.run(["nm", "-D", "--defined-only", str(binary)], check=True,
                         capture_output=True, text=True).stdout
    names = [line.split()[-1] for line in out.splitlines() if line.strip()]
    assert names, "no exported symbols"
    others = [n for n in names if not n.startswith("fmi")]
    assert others == [], others
    for required in ("fmi2DoStep", "fmi2Instantiate", "fmi3DoStep", "fmi3InstantiateCoSimulation"):
        assert required in names


def test_needs_no_glibc_newer_than_2_17(binary):
    out = subprocess.run(["objdump", "-T", str(binary)], check=True, capture_output=True,
                         text=True).stdout
    versions = {tuple(int(x) for x in m.split(".")) for m in re.findall(r"GLIBC_(\d+\.\d+(?:\.\d+)?)", out)}
    assert versions, "no versioned glibc symbols found"
    assert max(versions) <= (2, 17), sorted(versions)


def test_depends_only_on_the_c_runtime(binary):
    out = subprocess.run(["objdump", "-p", str(binary)], check=True, capture_output=True,
                         text=True).stdout
    needed = set(re.findall(r"NEEDED\s+(\S+)", out))
    assert needed <= ALLOWED_LIBRARIES, needed - ALLOWED_LIBRARIES
