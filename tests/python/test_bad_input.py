"""Every bad input returns an error status and a log message naming the cause; the other
instance is not disturbed."""
import math

import pytest
from fmpy.fmi1 import FMICallException

from helpers import instance


def started(fmu, **start):
    inst = instance(fmu)
    inst.start(start or {"initial_rpm": 1500.0})
    return inst


def expect_error(inst, call, *fragments):
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == 3, e.value.status
    text = " ".join(m[2] for m in inst.errors())
    for f in fragments:
        assert f in text, (f, text)


def test_nan_and_inf_input(fmu):
    for value in (math.nan, math.inf):
        inst = started(fmu)
        expect_error(inst, lambda: inst.set("engine_torque", value), "engine_torque",
                     "not a finite number")
        inst.close()


def test_non_positive_steps(fmu):
    for h, words in ((0.0, "must be positive"), (-1e-3, "must be positive"),
                     (float("nan"), "must be positive")):
        inst = started(fmu)
        expect_error(inst, lambda: inst.step(0.0, h), "communicationStepSize", words)
        inst.close()


def test_wrong_communication_point(fmu):
    inst = started(fmu)
    inst.step(0.0, 1e-3)
    expect_error(inst, lambda: inst.step(0.5, 1e-3), "expected currentCommunicationPoint",
                 "0.0010000000000000", "0.5000000000000000")
    inst.close()


def test_unknown_value_reference(fmu):
    inst = started(fmu)
    expect_error(inst, lambda: inst.get_vrs([99999]), "unknown value reference 99999")
    inst.close()


def test_setting_an_output_or_a_fixed_parameter(fmu):
    inst = started(fmu)
    expect_error(inst, lambda: inst.set("flywheel.speed", 1.0), "flywheel.speed",
                 "computed by the FMU")
    inst.close()
    inst = started(fmu)
    expect_error(inst, lambda: inst.set("vehicle.mass", 1.0), "vehicle.mass",
                 "after initialization")
    inst.close()


def test_invalid_parameter_value_names_it(fmu):
    inst = instance(fmu)
    expect_error(inst, lambda: inst.start({"clutch.drive[2].stiffness": -5.0}),
                 "clutch.drive[2].stiffness", "must be positive")
    inst.close()
    inst = instance(fmu)
    expect_error(inst, lambda: inst.start({"solver.step": 0.0}), "solver.step", "positive")
    inst.close()


def test_call_in_wrong_state(fmu):
    inst = instance(fmu)
    expect_error(inst, lambda: inst.step(0.0, 1e-3), f"{inst.version}DoStep",
                 "illegal call sequence")
    inst.close()


def test_an_error_leaves_another_instance_alone(fmu):
    good = started(fmu)
    bad = started(fmu)
    good.step(0.0, 1e-3)
    expect_error(bad, lambda: bad.set("engine_torque", math.nan), "not a finite number")
    good.step(1e-3, 1e-3)
    assert good.errors() == []
    assert math.isfinite(good.get("flywheel.speed")[0])
    # The failed instance can be reset and used again.
    bad.reset()
    bad.start({"initial_rpm": 1500.0})
    bad.step(0.0, 1e-3)
    good.close()
    bad.close()
