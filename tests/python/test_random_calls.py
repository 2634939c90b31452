"""Seeded random FMI call sequences on both FMI versions: lifecycle calls in and out of order,
bad and absurd values, state save / restore / serialize and corrupted state buffers. Every
outcome is classified: a call returns OK or Warning, or fmpy raises on Error / Discard, which
the FMU must have explained in a log message; an output read after an OK step is finite; and
nothing else (a crash, a hang, a Python-side exception of another kind) may happen.

CI runs `DRIVELINE_RANDOM_SEQUENCES` sequences per FMI version (default 60); a long run:
`DRIVELINE_RANDOM_SEQUENCES=5000 tests/python/.venv/bin/python -m pytest -q
tests/python/test_random_calls.py`.
"""
import math
import os
import random

from fmpy.fmi1 import FMICallException

from helpers import instance

SEQUENCES = int(os.environ.get("DRIVELINE_RANDOM_SEQUENCES", "60"))
CALLS = 25
OUTPUTS = ["flywheel.speed", "wheel_left.speed", "vehicle.velocity", "flywheel.angle"]
BAD = [float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 1e-320, 0.0, -1.0]


def _value(rng, typical):
    return rng.choice(BAD) if rng.random() < 0.1 else typical * rng.uniform(-2.0, 2.0)


def _sequence(path, seed, tally):
    rng = random.Random(seed)
    f = instance(path, name=f"random{seed}")
    t = 0.0
    states = []
    initialized = False

    def call(name, action):
        nonlocal t, initialized
        before = len(f.messages)
        try:
            result = action()
        except FMICallException:
            # Error or Discard: the FMU said why.
            said = [m for m in f.messages[before:] if m[0] >= 2]
            assert said, f"seed {seed}: {name} failed without a message"
            tally["refused"] += 1
            return False, None
        tally["ok"] += 1
        return True, result

    if rng.random() < 0.7:
        # Most sequences begin with a regular start, so that the steps and states get their
        # share of the calls.
        call("enter", lambda: f.enter(torque=_value(rng, 40.0)))
        initialized = call("exit", f.exit)[0]
    for _ in range(CALLS):
        kind = rng.randrange(10)
        if kind == 0:
            call("enter", lambda: f.enter(
                {"initial_rpm": _value(rng, 1500.0)} if rng.random() < 0.5 else None,
                torque=_value(rng, 40.0), stop_time=rng.choice([None, 10.0])))
        elif kind == 1:
            if call("exit", f.exit)[0]:
                initialized = True
        elif kind == 2:
            call("set torque", lambda: f.set("engine_torque", _value(rng, 60.0)))
        elif kind in (3, 4, 5):
            h = rng.choice([1e-3, 1e-3, 2.5e-4, 0.1]) if rng.random() < 0.8 else _value(rng, 1e-3)
            here = t if rng.random() < 0.95 else t + 1.0
            if call("doStep", lambda: f.step(here, h))[0]:
                t = here + h
                values = f.get(*OUTPUTS)
                assert all(math.isfinite(v) for v in values), f"seed {seed}: {values} after OK"
                tally["steps"] += 1
        elif kind == 6:
            call("get", lambda: f.get(*OUTPUTS))
        elif kind == 7:
            ok, state = call("getFMUstate", f.get_state)
            if ok:
                states.append((state, t))
        elif kind == 8 and states:
            state, when = rng.choice(states)
            if call("setFMUstate", lambda: f.set_state(state))[0]:
                t = when
        elif kind == 9 and states:
            state, when = rng.choice(states)
            ok, blob = call("serialize", lambda: f.serialize(state))
            if ok:
                blob = bytearray(blob)
                if rng.random() < 0.5 and blob:
                    # Corrupt it: one byte changed, or the buffer cut.
                    if rng.random() < 0.5:
                        blob[rng.randrange(len(blob))] ^= 1 << rng.randrange(8)
                    else:
                        blob = blob[: rng.randrange(len(blob))]
                    ok, _ = call("deserialize (corrupted)", lambda: f.deserialize(bytes(blob)))
                    assert not ok, f"seed {seed}: a corrupted state was accepted"
                else:
                    ok, restored = call("deserialize", lambda: f.deserialize(bytes(blob)))
                    if ok:
                        states.append((restored, when))
    tally["initialized"] += initialized
    call("terminate", f.fmu.terminate)
    f.fmu.freeInstance()


def test_random_call_sequences_are_answered_and_never_crash(fmu):
    tally = {"ok": 0, "refused": 0, "steps": 0, "initialized": 0}
    for seed in range(SEQUENCES):
        _sequence(fmu, seed, tally)
    print(tally)
    # The mix reaches every part: steps were taken after initialization, and calls refused.
    assert tally["steps"] > SEQUENCES, tally
    assert tally["refused"] > SEQUENCES, tally
