"""fmpy's per-step overhead on the Driveline FMU: time per doStep (set input, step, get 8
outputs) through fmpy, for comparison with the criterion benchmark of benches/fmu.rs.
Usage: python bench_fmpy.py [N]"""
import sys
import time

from conftest import FMU2
from helpers import Fmu2

n = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
inst = Fmu2(str(FMU2))
inst.start({"initial_rpm": 1000.0})
outs = [v for v in inst.vr if v.endswith(".speed")][:8]
vrs = [inst.vr[o] for o in outs]
samples = []
for rep in range(5):
    t0 = time.perf_counter()
    for k in range(n):
        t = (rep * n + k) * 1e-3
        inst.set("engine_torque", 60.0)
        inst.step(t, 1e-3)
        inst.fmu.getReal(vrs)
    samples.append((time.perf_counter() - t0) / n)
samples.sort()
print(f"fmpy doStep + setReal + getReal(8): median {samples[2] * 1e6:.1f} us per step")
inst.close()
