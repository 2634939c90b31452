"""fmpy's validation finds no problem in either FMU, and the units carry the display units."""
from fmpy import read_model_description
from fmpy.validation import validate_fmu


def test_fmi2_validates(fmu2):
    assert validate_fmu(fmu2) == []


def test_fmi3_validates(fmu3):
    assert validate_fmu(fmu3) == []


def test_units_and_capabilities(fmu2, fmu3):
    for path in (fmu2, fmu3):
        md = read_model_description(path)
        units = {u.name: u for u in md.unitDefinitions}
        rpm = [d for d in units["rad/s"].displayUnits if d.name == "rpm"][0]
        assert abs(rpm.factor - 30 / 3.141592653589793) < 1e-12
        kmh = [d for d in units["m/s"].displayUnits if d.name == "km/h"][0]
        assert kmh.factor == 3.6
        cs = md.coSimulation
        assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
        assert cs.canHandleVariableCommunicationStepSize
        names = {v.name: v for v in md.modelVariables}
        assert names["flywheel.speed"].causality == "output"
        assert names["flywheel.speed"].unit == "rad/s"
        assert names["clutch.drive[2].stiffness"].causality == "parameter"
        assert names["engine_torque"].causality == "input"
