"""fmpy's per-step cost on the Driveline FMU: time per communication step through fmpy (set the
torque input, doStep of 1 ms, get 8 outputs) at the operating point of benches/fmu.rs (2000 rpm,
60 N.m mean with a 5 Hz swing of +-20 N.m, a fresh instance every 1000 steps, not timed).
fmpy's own overhead is this time minus the FMU's doStep cost that `cargo bench --bench fmu`
measures. Usage: python bench_fmpy.py [REPEATS]"""
import math
import sys
import time

from conftest import FMU2
from helpers import Fmu2

CYCLE = 1000


def torque(k):
    return 60.0 + 20.0 * math.sin(2.0 * math.pi * 5.0 * (k % CYCLE) * 1e-3)


repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7
samples = []
for rep in range(repeats):
    inst = Fmu2(str(FMU2))
    inst.start({"initial_rpm": 2000.0}, torque=torque(0))
    outs = [v for v in inst.vr if v.endswith(".speed")][:8]
    vrs = [inst.vr[o] for o in outs]
    t0 = time.perf_counter()
    for k in range(CYCLE):
        inst.set("engine_torque", torque(k))
        inst.step(k * 1e-3, 1e-3)
        inst.fmu.getReal(vrs)
    samples.append((time.perf_counter() - t0) / CYCLE)
    inst.close()
samples.sort()
print(f"fmpy setReal + doStep + getReal(8): median {samples[len(samples) // 2] * 1e6:.1f} us per step")
