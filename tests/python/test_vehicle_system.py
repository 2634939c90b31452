"""The longitudinal vehicle from three FMUs: Engine.fmu, Driveline.fmu of the car cut at its hubs
and Vehicle.fmu, as `fmu-build --system` packs and runs them (examples/vehicle_tip_in.toml).

- An fmpy master (the system file's Jacobi scheme with held inputs, as fmu-build's Rust master
  steps) runs them on FMI 2 and on FMI 3: both agree with the Rust run's CSV
  to rounding (the same binaries, the same calls in the same order: bit for bit).
- fmu-manipulation-toolbox containers of the three FMUs (FMI 2 and FMI 3) run the same system
  within the coupling's own error; libcosim (FMI 2) runs the small system's two FMUs as the
  master does, to rounding.
- The coupling's accuracy against an independent integration of the same equations written
  here (tests/python/data/small_vehicle.toml: a small linear driveline at its hubs on the
  car's slip-tyre vehicle, scipy's DOP853 at a relative tolerance of 1e-11): at communication
  steps from 1e-4 to 8e-4 s the error falls linearly with the step, the order of a Jacobi
  coupling with held inputs.
"""
import math
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from scipy.integrate import solve_ivp

from conftest import ROOT
from helpers import instance

SYSTEMS = ROOT / "target" / "fmu" / "system"
TIP_IN = ROOT / "examples" / "vehicle_tip_in.toml"
SMALL = Path(__file__).parent / "data" / "small_vehicle.toml"
ARCHIVES = {"Driveline": "Driveline.fmu", "Engine": "Engine.fmu", "Vehicle": "Vehicle.fmu"}


def read_system(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def unit_fmu(system, unit, version):
    """The archive `fmu-build --system` packed for a unit of the system."""
    folder = SYSTEMS / system["name"] / unit["name"] / version
    found = sorted(folder.glob("*.fmu"))
    if not found:
        pytest.fail(f"{folder} holds no FMU: run tests/python/run.sh (it runs fmu-build "
                    "--system for the systems these tests use)")
    return str(found[0])


def split(name):
    unit, variable = name.split(".", 1)
    return unit, variable


def table_at(rows, t):
    times = [r[0] for r in rows]
    values = [r[1] for r in rows]
    return float(np.interp(t, times, values))


def run_jacobi(system, version, step=None):
    """The system file's scheme with fmpy: start values and external inputs, the connections
    propagated in initialization mode until they settle (at most 20 passes), then at every
    communication point each connected input takes its output's value, each external input
    its table's, and every unit steps. Returns the columns of `outputs` (time first)."""
    step = step or system["step"]
    units = {}
    for u in system["unit"]:
        inst = instance(unit_fmu(system, u, version), u["name"])
        units[u["name"]] = inst
        inst.enter({k: float(v) for k, v in u.get("start", {}).items()}, torque=None)
    connections = [(split(a), split(b)) for a, b in system.get("connections", [])]
    inputs = [(split(i["to"]), i["table"]) for i in system.get("input", [])]
    for (u, v), rows in inputs:
        units[u].set(v, table_at(rows, 0.0))
    values = [0.0] * len(connections)
    for _ in range(20):
        change = 0.0
        for k, ((fu, fv), _) in enumerate(connections):
            x = units[fu].get(fv)[0]
            change = max(change, abs(x - values[k]) / max(abs(x), 1.0))
            values[k] = x
        for ((_, _), (tu, tv)), x in zip(connections, values):
            units[tu].set(tv, x)
        if change < 1e-12:
            break
    for inst in units.values():
        assert inst.exit() == 0, inst.messages
    outputs = [split(o) for o in system["outputs"]]
    steps = round(system["duration"] / step)
    interval = system.get("output_interval")
    every = round(interval / step) if interval else 1
    rows = [[0.0] + [units[u].get(v)[0] for u, v in outputs]]
    for k in range(steps):
        t = k * step
        values = [units[fu].get(fv)[0] for (fu, fv), _ in connections]
        for (_, (tu, tv)), x in zip(connections, values):
            units[tu].set(tv, x)
        for (u, v), rows_ in inputs:
            units[u].set(v, table_at(rows_, t))
        for inst in units.values():
            inst.step(t, step)
        if (k + 1) % every == 0:
            rows.append([(k + 1) * step] + [units[u].get(v)[0] for u, v in outputs])
    for inst in units.values():
        inst.close()
    return np.array(rows)


def rust_run(system):
    """The CSV `fmu-build --system` wrote."""
    path = SYSTEMS / f"{system['name']}.csv"
    if not path.exists():
        pytest.fail(f"{path} is missing: run tests/python/run.sh")
    return np.genfromtxt(path, delimiter=",", skip_header=1)


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_fmpy_runs_the_three_fmus_as_the_rust_master_does(version):
    """The tip-in: fmpy on FMI 2 and on FMI 3 against the Rust master's CSV, bit for bit (same
    binaries, same calls); the car surges and accelerates."""
    system = read_system(TIP_IN)
    ours = run_jacobi(system, version)
    rust = rust_run(system)
    assert ours.shape == rust.shape, (ours.shape, rust.shape)
    worst = np.max(np.abs(ours - rust) / np.maximum(np.abs(rust).max(axis=0), 1e-300))
    print(f"{version}: largest difference from the Rust run {worst:.3e} of each column's range")
    assert worst == 0.0
    names = ["time", *system["outputs"]]
    v = ours[:, names.index("vehicle.vehicle.velocity")]
    assert v[-1] > v[0] + 3.0, "the tip-in accelerates the car"
    slip = ours[:, names.index("vehicle.front_left.slip")]
    assert 0.005 < slip.max() < 0.1, "the front tyres slip as a driven tyre does"


def tool(name):
    path = Path(sys.executable).parent / name
    return str(path) if path.exists() else shutil.which(name)


def exposed(name):
    """The name the container gives a recorded output (`unit.variable` -> `unit_variable`)."""
    u, v = split(name)
    return f"{u}_{v}"


def build_container(system, version, tmp_path):
    """An fmu-manipulation-toolbox container (FMI `version`) of the system's FMUs: the
    connections as links, the start values, the external inputs and the outputs exposed,
    stepping every communication step."""
    work = tmp_path / f"container{version}"
    work.mkdir()
    lines = ["rule;from_fmu;from_port;to_fmu;to_port"]
    files = {}
    for u in system["unit"]:
        files[u["name"]] = f"{u['name']}.fmu"
        shutil.copy(unit_fmu(system, u, f"fmi{version}"), work / files[u["name"]])
        lines.append(f"FMU;{files[u['name']]};;;")
        for k, v in u.get("start", {}).items():
            lines.append(f"START;{files[u['name']]};{k};{float(v)!r};")
    for a, b in system.get("connections", []):
        (fu, fv), (tu, tv) = split(a), split(b)
        lines.append(f"LINK;{files[fu]};{fv};{files[tu]};{tv}")
    for i in system.get("input", []):
        u, v = split(i["to"])
        lines.append(f"INPUT;;{u}_{v};{files[u]};{v}")
    for o in system["outputs"]:
        u, v = split(o)
        lines.append(f"OUTPUT;{files[u]};{v};;{exposed(o)}")
    (work / "system.csv").write_text("\n".join(lines) + "\n")
    run = subprocess.run([tool("fmucontainer"), "-container", f"system.csv:{system['step']}",
                          "-fmu-directory", str(work), "-fmi", str(version)],
                         capture_output=True, text=True, timeout=300, cwd=work)
    container = work / "system.fmu"
    assert run.returncode == 0 and container.exists(), run.stdout + run.stderr
    return str(container)


@pytest.mark.parametrize("version", [2, 3])
def test_a_container_of_the_three_fmus_runs_the_tip_in(version, tmp_path):
    """The three FMUs in one fmu-manipulation-toolbox container, simulated with fmpy: it
    initializes (it refuses a Warning) and follows the fmpy master's run within the coupling's
    own error at this step. The container schedules its FMUs its own way (its links are not
    the master's exchange at each communication point: it departs from the master by 1e-3 of
    the flywheel's speed from the first steps on), so the two are first-order couplings of one
    system: their difference must stay within that of the master from itself at half the
    step (its coupling error's size), three times over."""
    system = read_system(TIP_IN)
    container = build_container(system, version, tmp_path)
    inputs = system["input"]
    (iu, iv) = split(inputs[0]["to"])
    rows = inputs[0]["table"]
    signal = np.array([(t, x) for t, x in rows] + [(system["duration"] + 1.0, rows[-1][1])],
                      dtype=[("time", float), (f"{iu}_{iv}", float)])
    boxed = simulate_fmu(container, stop_time=system["duration"], step_size=system["step"],
                         output_interval=system["output_interval"], input=signal,
                         output=[exposed(o) for o in system["outputs"]])
    ours = run_jacobi(system, f"fmi{version}")
    finer = run_jacobi(system, f"fmi{version}", step=0.5 * system["step"])
    names = system["outputs"]
    assert len(boxed) == len(ours) == len(finer)
    for c in ["driveline.flywheel.speed", "driveline.wheel_left.speed",
              "vehicle.vehicle.velocity"]:
        i = names.index(c) + 1
        own = np.max(np.abs(finer[:, i] - ours[:, i]))
        difference = np.max(np.abs(boxed[exposed(c)] - ours[:, i]))
        print(f"container FMI {version}, {c}: {difference:.3e} from the master, whose own "
              f"difference at half the step is {own:.3e}")
        assert difference <= 3.0 * own, (c, difference, own)
    v = boxed[exposed("vehicle.vehicle.velocity")]
    assert v[-1] > v[0] + 3.0, "the tip-in accelerates the car in the container too"


# ---- the independent integration ---------------------------------------------------------

def small_driveline():
    """The reduced mass, damping and stiffness of small_at_hubs.toml in the coordinates
    [flywheel, gearbox, differential spread, wheel left, wheel right], from its nodes in
    [flywheel, gearbox, counter, crown, side_left, side_right, wheel_left, wheel_right]: the
    meshes rigid (counter = -gearbox/2, crown = -counter/4), the differential rigid (sides =
    crown +- spread)."""
    with open(SMALL.parent / "small_at_hubs.toml", "rb") as f:
        model = tomllib.load(f)
    inertia = {n["name"]: n["inertia"] for n in model["node"]}
    nodes = ["flywheel", "gearbox", "counter", "crown", "side_left", "side_right",
             "wheel_left", "wheel_right"]
    T = np.zeros((8, 5))
    T[0, 0] = 1.0
    T[1, 1] = 1.0
    T[2, 1] = -0.5
    T[3, 1] = 0.125
    T[4, 1], T[4, 2] = 0.125, 1.0
    T[5, 1], T[5, 2] = 0.125, -1.0
    T[6, 3] = 1.0
    T[7, 4] = 1.0
    M = np.diag([inertia[n] for n in nodes])
    K = np.zeros((8, 8))
    C = np.zeros((8, 8))
    for e in model["element"]:
        if e["type"] != "spring":
            continue
        i, j = (nodes.index(x) for x in e["nodes"])
        for A, value in ((K, e["stiffness"]), (C, e.get("damping", 0.0))):
            A[i, i] += value
            A[j, j] += value
            A[i, j] -= value
            A[j, i] -= value
    return T.T @ M @ T, T.T @ C @ T, T.T @ K @ T


class Car:
    """The slip-tyre vehicle's equations, written from docs/vehicle.md: Magic Formula per unit
    load, slip relaxation in the slip velocity, MF-Tyre's low-speed damping faded in below
    `low_speed`, load transfer solved with the acceleration, drag, rolling resistance through
    tanh(v / 0.05), undriven wheels on their inertia."""

    def __init__(self, path):
        with open(path, "rb") as f:
            self.f = tomllib.load(f)

    def axle(self, w):
        return self.f["front"] if w < 2 else self.f["rear"]

    def unit_force(self, w, kappa):
        t = self.axle(w)["tyre"]
        b = t["slip_stiffness"] / (t["shape"] * t["friction"])
        bk = b * kappa
        return t["friction"] * math.sin(t["shape"] * math.atan(bk - t["curvature"]
                                                              * (bk - math.atan(bk))))

    def forces(self, v, slip, wheel):
        f = self.f
        speed = abs(v)
        slips = list(slip)
        if speed < f["low_speed"]:
            fade = 0.5 * (1.0 + math.cos(math.pi * speed / f["low_speed"]))
            for w in range(4):
                radius = self.axle(w)["tyre"]["radius"]
                slips[w] += f["low_speed_damping"] * fade * (wheel[w] * radius - v)
        unit = [self.unit_force(w, slips[w]) for w in range(4)]
        weight = f["mass"] * f["gravity"]
        L = f["wheelbase"]
        static_front = weight * (L - f["cg_to_front"]) / L
        static_rear = weight * f["cg_to_front"] / L
        drag = 0.5 * f["air_density"] * f["drag_area"] * v * abs(v)
        sign = math.tanh(v / 0.05)
        rr_front = f["front"]["tyre"]["rolling_resistance"]
        rr_rear = f["rear"]["tyre"]["rolling_resistance"]
        front = 0.5 * (unit[0] + unit[1]) - sign * rr_front
        rear = 0.5 * (unit[2] + unit[3]) - sign * rr_rear
        t = f["cg_height"] / L
        accel = (static_front * front + static_rear * rear) / (f["mass"] * (1 - t * (rear - front))) \
            - drag / f["mass"]
        moved = t * (f["mass"] * accel + drag)
        loads = [0.5 * (static_front - moved)] * 2 + [0.5 * (static_rear + moved)] * 2
        return [loads[w] * unit[w] for w in range(4)], accel


def reference(duration, torque):
    """The small driveline on the vehicle, integrated by scipy: state [q (5), q' (5), v, slip
    (4), rear wheel speeds (2)]; the tyres' torques on the driven wheels -Fx R."""
    M, C, K = small_driveline()
    Minv = np.linalg.inv(M)
    car = Car(ROOT / "examples" / "compact_fwd_car_vehicle.toml")
    radius = [car.axle(w)["tyre"]["radius"] for w in range(4)]
    sigma = [car.axle(w)["tyre"]["relaxation_length"] for w in range(4)]
    rear_inertia = car.f["rear"]["wheel_inertia"]

    def rhs(t, y):
        q, qd = y[0:5], y[5:10]
        v = y[10]
        slip = y[11:15]
        wheel = [qd[3], qd[4], y[15], y[16]]
        fx, accel = car.forces(v, slip, wheel)
        load = np.zeros(5)
        load[0] = torque(t)
        load[3] = -fx[0] * radius[0]
        load[4] = -fx[1] * radius[1]
        qdd = Minv @ (load - C @ qd - K @ q)
        dslip = [(wheel[w] * radius[w] - v - abs(v) * slip[w]) / sigma[w] for w in range(4)]
        return np.concatenate([qd, qdd, [accel], dslip,
                               [-fx[2] * radius[2] / rear_inertia,
                                -fx[3] * radius[3] / rear_inertia]])

    omega = 2000.0 * math.pi / 30.0
    speeds = np.array([omega, omega, 0.0, omega / 8.0, omega / 8.0])
    v0 = omega / 8.0 * radius[0]
    y0 = np.concatenate([np.zeros(5), speeds, [v0], np.zeros(4), [v0 / radius[2]] * 2])
    return solve_ivp(rhs, (0.0, duration), y0, method="DOP853", rtol=1e-11, atol=1e-12,
                     dense_output=True, max_step=1e-3)


def test_the_coupling_converges_to_the_independent_integration_at_its_order():
    """The small system by the fmpy master at communication steps 8e-4, 4e-4, 2e-4 and 1e-4 s
    against scipy: the largest errors of the flywheel, wheel and vehicle speeds over the run
    halve with the step (ratios 2 within 25 %: a first-order coupling, the held inputs'); the
    finest is small against the speeds' changes. The engine torque's step lies on every grid (held inputs
    reproduce it exactly), so the difference is the coupling's."""
    system = read_system(SMALL)
    torque = lambda t: 0.0 if t < 0.1 - 1e-12 else 100.0
    ref = reference(system["duration"], torque)
    assert ref.success, ref.message
    names = ["time", *system["outputs"]]
    columns = {"driveline.flywheel.speed": 5, "driveline.wheel_left.speed": 8,
               "driveline.wheel_right.speed": 9, "vehicle.vehicle.velocity": 10}
    errors = {}
    steps = [8e-4, 4e-4, 2e-4, 1e-4]
    for h in steps:
        run = run_jacobi(system, "fmi2", step=h)
        exact = ref.sol(run[:, 0])
        errors[h] = {c: np.max(np.abs(run[:, names.index(c)] - exact[i]))
                     for c, i in columns.items()}
    for c in columns:
        values = [errors[h][c] for h in steps]
        ratios = [a / b for a, b in zip(values, values[1:])]
        print(f"{c}: errors {', '.join(f'{e:.3e}' for e in values)}; ratios "
              f"{', '.join(f'{r:.2f}' for r in ratios)}")
        assert all(1.5 < r < 2.5 for r in ratios), (c, values, ratios)
    # A first-order error vanishes with the step: at 1e-4 s what remains is some 1e-3 of
    # each speed's change over the run (a wrong equation, a sign or a lost load, would leave
    # an error of the order of the change itself, not falling with the step).
    exact = ref.sol(np.array([0.0, system["duration"]]))
    for c, i in columns.items():
        change = abs(exact[i][1] - exact[i][0])
        print(f"{c}: error at 1e-4 s {errors[1e-4][c] / change:.2e} of its change {change:.3f}")
        assert errors[1e-4][c] < 5e-3 * change, (c, errors[1e-4][c], change)


@pytest.mark.parametrize("version", ["fmi2", "fmi3"])
def test_the_systems_fmus_validate(version):
    """The driveline at its hubs (its port inputs and outputs), the engine and the vehicle, as
    the system packed them: fmpy's validation and fmu-manipulation-toolbox's checker find no
    problem, and the port variables are declared as the model's ports say."""
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu
    system = read_system(TIP_IN)
    for unit in system["unit"]:
        path = unit_fmu(system, unit, version)
        assert validate_fmu(path) == [], (unit["name"], version)
        run = subprocess.run([tool("fmutool"), "-input", path, "-check"], capture_output=True,
                             text=True, timeout=120)
        text = run.stdout + run.stderr
        assert run.returncode == 0 and "ERROR" not in text, text
    md = read_model_description(unit_fmu(system, system["unit"][1], version))
    names = {v.name: v for v in md.modelVariables}
    for wheel in ("wheel_left", "wheel_right"):
        assert names[f"{wheel}.load_torque"].causality == "input"
        assert names[f"{wheel}.load_torque"].unit == "N.m"
        assert names[f"{wheel}.speed"].causality == "output"
        assert names[f"{wheel}.angle"].causality == "output"
    outputs = md.outputs
    assert all(not u.dependencies for u in outputs), "no output depends on an input"


def test_libcosim_runs_the_driveline_at_its_hubs_on_the_vehicle():
    """libcosim (FMI 2) with the small system's two FMUs, the wheels' speeds and the tyres'
    torques connected, the engine torque's step at 0.1 s by its override manipulator: it
    initializes and steps through, and gives the fmpy master's run to rounding (its fixed-step
    algorithm exchanges the connections as the master's Jacobi scheme does; it counts time in
    integer nanoseconds, so the bound is the project's libcosim bound, 1e-12 of each channel's
    largest value, where the coupling's own error at this step is some 1e-4 of it)."""
    from libcosimpy.CosimEnums import CosimExecutionState
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from fmpy import read_model_description

    system = read_system(SMALL)
    step = system["step"]
    execution = CosimExecution.from_step_size(step_size=round(step * 1e9))
    index, vrs = {}, {}
    for u in system["unit"]:
        path = unit_fmu(system, u, "fmi2")
        vrs[u["name"]] = {v.name: v.valueReference
                          for v in read_model_description(path).modelVariables}
        index[u["name"]] = execution.add_local_slave(
            CosimLocalSlave(fmu_path=path, instance_name=u["name"]))
        for k, v in u.get("start", {}).items():
            assert execution.real_initial_value(index[u["name"]], vrs[u["name"]][k], float(v))
    for a, b in system["connections"]:
        (fu, fv), (tu, tv) = split(a), split(b)
        # (libcosim's C convention: 0 for success)
        assert execution.connect_real_variables(
            index[fu], vrs[fu][fv], index[tu], vrs[tu][tv]) == 0
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)
    torque = vrs["driveline"]["engine_torque"]
    names = system["outputs"]
    rows = []
    for k in range(round(system["duration"] / step)):
        if k == round(0.1 / step):
            assert manipulator.slave_real_values(index["driveline"], [torque], [100.0])
        assert execution.step(), f"libcosim step {k} failed"
        rows.append([observer.last_real_values(index[u], [vrs[u][v]])[0]
                     for u, v in map(split, names)])
    assert execution.status().state != CosimExecutionState.ERROR.value
    cosim = np.array(rows)
    ours = run_jacobi(system, "fmi2")[1:, 1:]
    for i, c in enumerate(names):
        difference = np.max(np.abs(cosim[:, i] - ours[:, i])) / np.max(np.abs(ours[:, i]))
        print(f"libcosim, {c}: {difference:.3e} of its largest value from the master")
        assert difference <= 1e-12, (c, difference)
    assert cosim[-1, names.index("vehicle.vehicle.velocity")] > \
        cosim[0, names.index("vehicle.vehicle.velocity")] + 0.5, "the car accelerates"
