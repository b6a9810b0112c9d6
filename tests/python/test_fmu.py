"""The FMUs through fmpy, a client flexring did not write: the standard's validation, the
sensor FMU against `flexring signal`, the sensor chained into the estimator on a braking
manoeuvre, reset and rollback, two instances, and refused parameters.

The FMUs are built by `flexring fmu --out DIR`; FLEXRING_FMU_DIR
names DIR (scripts/test.sh sets it), else target/fmu.
"""

import ctypes
import importlib.util
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import flexring

import fmpy  # noqa: E402  (scripts/test.sh installs it: a missing fmpy fails, never skips)
from fmpy import extract, read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("FLEXRING_FMU_DIR", ROOT / "target" / "fmu"))
SENSOR = FMU_DIR / "flexring_sensor.fmu"
ESTIMATOR = FMU_DIR / "flexring_estimator.fmu"
BIN = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))


def test_the_fmus_exist():
    # Not a skip: a missing FMU is a failure of the build.
    assert SENSOR.is_file(), f"{SENSOR}: run flexring fmu --out {FMU_DIR}"
    assert ESTIMATOR.is_file()


@pytest.mark.parametrize("path", [SENSOR, ESTIMATOR], ids=["sensor", "estimator"])
def test_fmpy_validation_accepts_the_fmu(path):
    problems = validate_fmu(str(path))
    assert problems == [], problems
    md = read_model_description(str(path), validate=True)
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate


def test_parameters_are_the_cli_keys_with_the_preset_start_values():
    md = read_model_description(str(SENSOR))
    params = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
    out = subprocess.run([BIN, "params", "--preset", "table2", "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    table2 = json.loads(out)
    for key, value in table2.items():
        if not isinstance(value, (int, float)) or key == "p0":
            continue
        assert key in params, key
        assert float(params[key].start) == pytest.approx(value, rel=1e-15), key
    inputs = {v.name: v for v in md.modelVariables if v.causality == "input"}
    assert float(inputs["p0_pa"].start) == table2["p0"]


def signal(sensor, fs, revolutions, *args):
    out = subprocess.run(
        [BIN, "signal", "--sensor", sensor, "--sample-rate-hz", str(fs), "--revolutions",
         str(revolutions), "--format", "json", *args],
        capture_output=True, text=True, check=True,
    ).stdout
    return json.loads(out)


CASES = [
    ("table2", 0, 3000.0, -0.05, 60.0),
    ("int1", 1, 1500.0, 0.03, 70.0),
    ("int2", 2, 4000.0, -0.1, 120.0),
]


@pytest.mark.parametrize("preset,load_model,fz,slip,speed", CASES)
def test_sensor_fmu_equals_flexring_signal(preset, load_model, fz, slip, speed):
    """10 kHz for 1 s at constant inputs: every output sample equals the CLI's at the same
    time to 1e-9 of the channel's range (the accelerometer's two axes: of the sensor's
    range, the larger of the two; its tangential axis is small on stiff tires and both are
    sums of the same large fields)."""
    fs = 10_000
    r = simulate_fmu(
        str(SENSOR), start_time=0.0, stop_time=1.0, step_size=1 / fs, output_interval=1 / fs,
        start_values={"preset": preset, "load_model": load_model, "fz_n": fz, "slip": slip,
                      "speed_kmh": speed},
        output=["strain", "dz_m", "a_r_mps2", "a_t_mps2", "sensor_angle_rad", "fx_n"],
    )
    assert len(r) == fs + 1
    load = ["unilateral", "distributed", "concentrated"][load_model]
    common = ["--preset", preset, "--fz-n", str(fz), "--slip", str(slip), "--speed-kmh",
              str(speed), "--load", load]
    radius = json.loads(subprocess.run([BIN, "params", "--preset", preset, "--format", "json"],
                                       capture_output=True, text=True, check=True).stdout)["radius"]
    revs = 1.05 * speed / 3.6 / (2 * np.pi * radius)
    cli = {s: signal(s, fs, revs, *common) for s in ("strain", "laser", "accel")}
    n = len(r)
    t = np.array(cli["strain"]["t_s"][:n])
    assert len(t) == n
    np.testing.assert_allclose(r["time"], t, rtol=0, atol=1e-12)
    accel_range = max(np.ptp(cli["accel"]["a_r_mps2"][:n]), np.ptp(cli["accel"]["a_t_mps2"][:n]))
    for out, sensor, column, scale in [
        ("strain", "strain", "strain", None),
        ("dz_m", "laser", "dz_m", None),
        ("a_r_mps2", "accel", "a_r_mps2", accel_range),
        ("a_t_mps2", "accel", "a_t_mps2", accel_range),
    ]:
        want = np.array(cli[sensor][column][:n])
        scale = np.ptp(want) if scale is None else scale
        err = np.max(np.abs(r[out] - want)) / scale
        assert err <= 1e-9, f"{out}: {err:.2e} of its range"
    wrapped = (np.array(cli["strain"]["phi_rad"][:n]) + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(r["sensor_angle_rad"], wrapped, rtol=0, atol=1e-9)
    assert np.all(r["fx_n"] == cli["strain"]["summary"]["fx_n"])


@pytest.mark.parametrize("preset,fz,slip,alpha", [("int1", 3000.0, 0.0, 0.03),
                                                   ("table2", 4000.0, -0.02, -0.02)])
def test_sensor_fmu_under_a_slip_angle_equals_flexring_signal(preset, fz, slip, alpha):
    """Issue #27 in the FMU: the input slip_angle_rad, the outputs fy_n, mz_nm and the
    lateral channels (strain_diff of a gauge pair at +-4 cm, whose +y gauge is `strain`, and
    a_y_mps2) equal `flexring signal --slip-angle-rad` at every sample of a revolution to
    1e-9 of the channel's range; Fy and Mz are the CLI summary's."""
    fs, speed = 10_000, 60.0
    r = simulate_fmu(
        str(SENSOR), start_time=0.0, stop_time=0.12, step_size=1 / fs, output_interval=1 / fs,
        start_values={"preset": preset, "fz_n": fz, "slip": slip, "speed_kmh": speed,
                      "slip_angle_rad": alpha, "sensor_offset_lat_m": 0.04},
        output=["strain", "strain_diff", "a_y_mps2", "fy_n", "mz_nm"],
    )
    common = ["--preset", preset, "--fz-n", str(fz), "--slip", str(slip), "--speed-kmh",
              str(speed), f"--slip-angle-rad={alpha}"]
    pair = signal("strain", fs, 1.0, *common, "--sensor-offset-lat-m", "0.04")
    accel = signal("accel", fs, 1.0, *common)
    n = min(len(r), len(pair["t_s"]))
    assert n > 800  # a revolution
    for out, rec in [("strain", pair), ("strain_diff", pair), ("a_y_mps2", accel)]:
        want = np.array(rec[out][:n])
        err = np.max(np.abs(r[out][:n] - want)) / np.ptp(want)
        assert err <= 1e-9, f"{out}: {err:.2e} of its range"
    assert np.all(r["fy_n"] == pair["summary"]["fy_n"])
    assert np.all(r["mz_nm"] == pair["summary"]["mz_nm"])
    assert np.sign(pair["summary"]["fy_n"]) == -np.sign(alpha)


def load_example():
    spec = importlib.util.spec_from_file_location(
        "fmu_braking", ROOT / "examples" / "python" / "fmu_braking.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_sensor_into_estimator_recovers_fz_and_fx_while_braking():
    """The braking manoeuvre of examples/python/fmu_braking.py: every revolution with an
    estimate is within 2 % of the true Fz and 3 % of Fz of the true Fx at its passage. Those
    while the load and the slip ramp may be flagged `misfit` (the estimator fits one steady
    revolution; the load changed by some 2 % within it); all the others are valid."""
    ex = load_example()
    truth, revs = ex.cosimulate(FMU_DIR)
    t, fz, fx = truth.T
    assert len(revs) >= 25, len(revs)
    for t_rev, fz_e, fx_e, _, ok, flags in revs:
        fz_true = np.interp(t_rev, t, fz)
        fx_true = np.interp(t_rev, t, fx)
        assert abs(fz_e - fz_true) <= 0.02 * fz_true, (t_rev, fz_e, fz_true)
        assert abs(fx_e - fx_true) <= 0.03 * fz_true, (t_rev, fx_e, fx_true)
        # The ramps of Fz and slip run from 0.5 to 1.3 s; a revolution spans 0.09-0.13 s.
        steady = t_rev < 0.45 or t_rev > 1.45
        if steady:
            assert ok, (t_rev, int(flags))
        else:
            assert ok or int(flags) & 4, (t_rev, int(flags))
    # The manoeuvre is seen: the load and the braking force change over the run.
    assert revs[:, 1].max() - revs[:, 1].min() > 300
    assert revs[:, 2].min() < 0.5 * fx.min() < 0


class Slave:
    """An instance with named variables, outside fmpy's simulate_fmu."""

    def __init__(self, path, name="x", logger=None):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(str(path))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        callbacks = None
        if logger is not None:
            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(logger)
            self._keep = callbacks.logger
        self.fmu.instantiate(callbacks=callbacks)

    def start(self, **params):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for k, v in params.items():
            if isinstance(v, str):
                self.fmu.setString([self.vr[k]], [v])
            elif isinstance(v, int) and not isinstance(v, bool):
                self.fmu.setInteger([self.vr[k]], [v])
            else:
                self.fmu.setReal([self.vr[k]], [v])
        self.fmu.exitInitializationMode()

    def real(self, *names):
        return np.array(self.fmu.getReal([self.vr[n] for n in names]))


SENSOR_OUT = ("strain", "a_r_mps2", "a_t_mps2", "sensor_angle_rad", "rim_lowering_m", "fx_n")


def run_sensor(s, k0, steps, h=1e-4):
    """Steps the sensor from step k0 (time k0·h) with a slip and load ramp; returns its
    outputs after each step."""
    rows = []
    for k in range(k0, k0 + steps):
        t = k * h
        s.fmu.setReal([s.vr["fz_n"], s.vr["slip"], s.vr["speed_kmh"]],
                      [2000.0 + 2e5 * t, -0.5 * t, 60.0 - 100.0 * t])
        s.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        rows.append(s.real(*SENSOR_OUT))
    return np.array(rows)


def test_reset_and_state_rollback_reproduce_a_run():
    s = Slave(SENSOR)
    s.start(preset="int1")
    first = run_sensor(s, 0, 40)
    # Reset: the same run again, bit for bit.
    s.fmu.reset()
    s.start(preset="int1")
    a = run_sensor(s, 0, 20)
    state = s.fmu.getFMUstate()
    b = run_sensor(s, 20, 20)
    np.testing.assert_array_equal(np.vstack([a, b]), first)
    # Roll back to step 20 in memory, and through the serialised bytes.
    s.fmu.setFMUstate(state)
    np.testing.assert_array_equal(run_sensor(s, 20, 20), b)
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)
    restored = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(restored)
    np.testing.assert_allclose(run_sensor(s, 20, 20), b, rtol=1e-12, atol=1e-18)
    s.fmu.freeFMUstate(restored)
    s.fmu.terminate()
    s.fmu.freeInstance()


def test_estimator_state_rollback_reproduces_its_revolutions():
    """The estimator's state holds its stream: rolled back (in memory or from bytes) it
    gives the same revolutions again."""
    tire = Slave(SENSOR, "tire")
    tire.start(preset="int1", fz_n=1500.0, speed_kmh=60.0)
    est = Slave(ESTIMATOR, "est")
    est.start(preset="int1")
    h = 1e-4
    strain = []
    for k in range(6000):
        strain.append(tire.real("strain")[0])
        tire.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)

    def feed(k0, k1):
        out = []
        for k in range(k0, k1):
            est.fmu.setReal([est.vr["strain"], est.vr["speed_kmh"]], [strain[k], 60.0])
            est.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            out.append(est.real("fz_n", "fx_n", "revolution_t_s"))
        return np.array(out)

    feed(0, 2500)
    state = est.fmu.getFMUstate()
    blob = est.fmu.serializeFMUstate(state)
    later = feed(2500, 6000)
    assert np.isfinite(later[-1]).all() and abs(later[-1, 0] - 1500.0) < 15.0
    est.fmu.setFMUstate(state)
    np.testing.assert_array_equal(feed(2500, 6000), later)
    restored = est.fmu.deSerializeFMUstate(blob)
    est.fmu.setFMUstate(restored)
    np.testing.assert_array_equal(feed(2500, 6000), later)
    for s in (tire, est):
        s.fmu.terminate()
        s.fmu.freeInstance()


def test_the_estimator_fmu_tracks_the_pressure_through_fmpy():
    """#26: the parameter `track` set through fmpy; the estimator's `track_p0` follows a
    tire at 80 % of int1's pressure whose load changes every three revolutions, and the
    keys it does not track are NaN."""
    d = flexring.Params.preset("int1").to_dict()
    d["p0"] *= 0.8
    tire = flexring.Params(**d)
    y = np.concatenate([flexring.signal(tire, "strain", fz_n=f, speed_kmh=60.0,
                                        sample_rate_hz=10000.0, revolutions=3.0)["strain"]
                        for f in (1000.0, 2600.0, 1700.0, 3000.0) * 2])
    est = Slave(ESTIMATOR, "track")
    est.start(preset="int1", track="p0")
    h = 1e-4
    for k, v in enumerate(y):
        est.fmu.setReal([est.vr["strain"]], [v])
        est.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
    p0, se, kw = est.real("track_p0", "track_p0_se", "track_k_w")
    assert abs(p0 - d["p0"]) < 0.05 * d["p0"] and se > 0 and np.isnan(kw)
    est.fmu.terminate()
    est.fmu.freeInstance()


def test_two_instances_in_one_process_do_not_interfere():
    solo = Slave(SENSOR, "solo")
    solo.start(preset="table2")
    alone = run_sensor(solo, 0, 30)
    solo.fmu.terminate()
    solo.fmu.freeInstance()
    a, b = Slave(SENSOR, "a"), Slave(SENSOR, "b")
    a.start(preset="table2")
    b.start(preset="int2", load_model=0)
    rows_a, rows_b = [], []
    h = 1e-4
    for k in range(30):
        t = k * h
        rows_a.append(run_sensor(a, k, 1)[0])
        b.fmu.setReal([b.vr["fz_n"]], [5000.0])
        b.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        rows_b.append(b.real(*SENSOR_OUT))
    np.testing.assert_array_equal(np.array(rows_a), alone)
    assert not np.allclose(np.array(rows_b)[:, 4], alone[:, 4])
    for s in (a, b):
        s.fmu.terminate()
        s.fmu.freeInstance()


def test_bad_values_give_fmi2error_with_a_logged_message():
    messages = []

    def logger(env, name, status, category, message):
        messages.append((status, message.decode()))

    s = Slave(SENSOR, "bad", logger=logger)
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    for name, value in [("k_w", -1.0), ("radius", float("nan")), ("fz_n", -5.0),
                        ("slip", 3.0)]:
        with pytest.raises(FMICallException) as e:
            s.fmu.setReal([s.vr[name]], [value])
        assert "status 3" in str(e.value)
        assert messages and messages[-1][0] == 3 and name in messages[-1][1], messages[-1:]
    with pytest.raises(FMICallException):
        s.fmu.setString([s.vr["preset"]], ["int9"])
    assert "int9" in messages[-1][1]
    with pytest.raises(FMICallException):
        s.fmu.setInteger([s.vr["load_model"]], [7])
    assert "load_model" in messages[-1][1]
    # An unknown value reference, an output, a Real as an Integer.
    with pytest.raises(FMICallException):
        s.fmu.setReal([9999], [1.0])
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vr["fx_n"]], [1.0])
    with pytest.raises(FMICallException):
        s.fmu.setInteger([s.vr["k_w"]], [1])
    # The instance is still usable: good values initialise it.
    s.fmu.setReal([s.vr["k_w"]], [7e5])
    s.fmu.exitInitializationMode()
    # A parameter after initialisation is refused; a step that is not at the FMU's time too.
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vr["k_w"]], [8e5])
    assert "before fmi2ExitInitializationMode" in messages[-1][1]
    with pytest.raises(FMICallException):
        s.fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=1e-4)
    assert "not the FMU's time" in messages[-1][1]
    s.fmu.terminate()
    s.fmu.freeInstance()


def test_a_wrong_guid_is_refused():
    md = read_model_description(str(SENSOR))
    d = extract(str(SENSOR))
    fmu = FMU2Slave(guid="{not-this-one}", unzipDirectory=d,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="g")
    with pytest.raises(Exception, match="instantiate"):
        fmu.instantiate()
    fmu.freeLibrary()


# FMI 3.0: the same library and instances behind the FMI 3 functions.

SENSOR3 = FMU_DIR / "fmi3" / "flexring_sensor.fmu"
ESTIMATOR3 = FMU_DIR / "fmi3" / "flexring_estimator.fmu"


@pytest.mark.parametrize("path", [SENSOR3, ESTIMATOR3], ids=["sensor", "estimator"])
def test_fmpy_validation_accepts_the_fmi3_fmu(path):
    problems = validate_fmu(str(path))
    assert problems == [], problems
    md = read_model_description(str(path), validate=True)
    assert md.fmiVersion == "3.0"
    # fmpy reads FMI 3's capability flags under their FMI 2 names.
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate


def test_the_fmi3_sensor_equals_the_fmi2_one():
    """Bit for bit: the same instance behind both interfaces."""
    kw = dict(start_time=0.0, stop_time=0.2, step_size=1e-4, output_interval=1e-4,
              start_values={"preset": "int2", "fz_n": 3500.0, "slip": -0.04,
                            "speed_kmh": 90.0, "load_model": 0, "gravity": True},
              output=["strain", "dz_m", "a_r_mps2", "a_t_mps2", "sensor_angle_rad",
                      "rim_lowering_m", "contact_length_m", "fx_n"])
    r2 = simulate_fmu(str(SENSOR), **kw)
    r3 = simulate_fmu(str(SENSOR3), **kw)
    assert len(r2) == len(r3) == 2001
    for name in r2.dtype.names:
        np.testing.assert_array_equal(r3[name], r2[name], err_msg=name)


class Slave3:
    """An FMI 3 instance with named variables."""

    def __init__(self, path, name="x", logger=None):
        from fmpy.fmi3 import FMU3Slave
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU3Slave(guid=self.md.guid, unzipDirectory=extract(str(path)),
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(logMessage=logger)

    def start(self, **params):
        self.fmu.enterInitializationMode(startTime=0.0)
        for k, v in params.items():
            if isinstance(v, str):
                self.fmu.setString([self.vr[k]], [v])
            elif isinstance(v, int) and not isinstance(v, bool):
                self.fmu.setInt32([self.vr[k]], [v])
            else:
                self.fmu.setFloat64([self.vr[k]], [v])
        self.fmu.exitInitializationMode()

    def run(self, k0, steps, h=1e-4):
        rows = []
        for k in range(k0, k0 + steps):
            t = k * h
            self.fmu.setFloat64([self.vr["fz_n"], self.vr["slip"]], [2000.0 + 2e5 * t, -0.5 * t])
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            rows.append(self.fmu.getFloat64([self.vr[n] for n in SENSOR_OUT + ("time",)]))
        return np.array(rows)


def test_fmi3_reset_and_state_rollback_reproduce_a_run():
    s = Slave3(SENSOR3)
    s.start(preset="table2")
    first = s.run(0, 30)
    np.testing.assert_allclose(first[:, -1], (np.arange(30) + 1) * 1e-4, rtol=0, atol=1e-15)
    s.fmu.reset()
    s.start(preset="table2")
    a = s.run(0, 15)
    state = s.fmu.getFMUState()
    b = s.run(15, 15)
    np.testing.assert_array_equal(np.vstack([a, b]), first)
    s.fmu.setFMUState(state)
    np.testing.assert_array_equal(s.run(15, 15), b)
    blob = s.fmu.serializeFMUState(state)
    s.fmu.freeFMUState(state)
    restored = s.fmu.deserializeFMUState(blob)
    s.fmu.setFMUState(restored)
    np.testing.assert_allclose(s.run(15, 15), b, rtol=1e-12, atol=1e-18)
    s.fmu.freeFMUState(restored)
    s.fmu.terminate()
    s.fmu.freeInstance()


def test_fmi3_bad_values_and_unsupported_calls_give_errors_with_messages():
    messages = []

    def logger(env, status, category, message):
        messages.append((status, message.decode()))

    s = Slave3(SENSOR3, "bad3", logger=logger)
    s.fmu.enterInitializationMode(startTime=0.0)
    with pytest.raises(FMICallException):
        s.fmu.setFloat64([s.vr["k_w"]], [-1.0])
    assert messages[-1][0] == 3 and "k_w" in messages[-1][1], messages[-1:]
    with pytest.raises(FMICallException):
        s.fmu.setString([s.vr["preset"]], ["int9"])
    assert "int9" in messages[-1][1]
    with pytest.raises(FMICallException):
        s.fmu.setFloat32([s.vr["fz_n"]], [1.0])
    assert "no variable of this type" in messages[-1][1]
    s.fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.fmu.enterEventMode()
    assert "no event mode" in messages[-1][1]
    s.fmu.terminate()
    s.fmu.freeInstance()


def test_the_fmi3_estimator_equals_the_fmi2_one():
    """The estimator behind both interfaces on the same strain samples: the same outputs."""
    tire = Slave(SENSOR, "tire")
    tire.start(preset="int1", fz_n=1500.0, speed_kmh=60.0)
    h = 1e-4
    strain = []
    for k in range(4000):
        strain.append(tire.real("strain")[0])
        tire.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
    e2 = Slave(ESTIMATOR, "e2")
    e2.start(preset="int1")
    e3 = Slave3(ESTIMATOR3, "e3")
    e3.start(preset="int1")
    names = ["fz_n", "fx_n", "contact_length_m", "revolution_t_s"]
    out2, out3 = [], []
    for k, x in enumerate(strain):
        e2.fmu.setReal([e2.vr["strain"], e2.vr["speed_kmh"]], [x, 60.0])
        e2.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        out2.append(e2.real(*names))
        e3.fmu.setFloat64([e3.vr["strain"], e3.vr["speed_kmh"]], [x, 60.0])
        e3.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        out3.append(e3.fmu.getFloat64([e3.vr[n] for n in names]))
    out2, out3 = np.array(out2), np.array(out3)
    np.testing.assert_array_equal(out3, out2)
    assert abs(out3[-1, 0] - 1500.0) < 15.0
    assert e3.fmu.getInt32([e3.vr["revolutions"]])[0] >= 2
    assert e3.fmu.getBoolean([e3.vr["valid"]])[0]
    for s in (tire, e2):
        s.fmu.terminate()
        s.fmu.freeInstance()
    e3.fmu.terminate()
    e3.fmu.freeInstance()
