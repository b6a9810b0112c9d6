"""One table of valid and invalid tires (tests/data/tires.json, which the Rust test
crates/flexring/tests/tire_table.rs checks against Params::validate) through every interface:
each must accept exactly the tires the table calls valid and refuse the others.

- python: ``flexring.Params(preset=..., **keys)`` (or ``Params(**keys)`` for a tire given
  as keys alone), then ``Model(params).simulate(fz_n)``; the keys in both orders;
- python_toml: ``flexring.Params.from_toml`` of the CLI's file;
- cli: ``flexring simulate --params FILE.toml`` (exit status 0 or not);
- c: the cdylib through ctypes: ``flexring_params_preset``, the fields of ``FlexringParams``
  set (a key left out is a zero field), ``flexring_model_new`` and ``flexring_solve``;
- fmu: the FMI 2 sensor FMU through fmpy: ``preset`` and the keys as start values in
  initialisation mode (``p0`` is the input ``p0_pa``), in both orders, then
  ``fmi2ExitInitializationMode`` and one step; a refused call is a refused tire.

The binaries: $FLEXRING_BIN (else target/release/flexring), the C library $FLEXRING_CAPI_LIB
(else libflexring_capi.so beside the binary), the FMUs in $FLEXRING_FMU_DIR (else
target/fmu); scripts/test.sh builds them all. A missing one fails, never skips.
"""

import ctypes
import json
import os
import re
import subprocess
import warnings
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

import flexring

ROOT = Path(__file__).resolve().parents[2]
TABLE = ROOT / "tests" / "data" / "tires.json"
BIN = os.environ.get("FLEXRING_BIN", str(ROOT / "target" / "release" / "flexring"))
CAPI = os.environ.get("FLEXRING_CAPI_LIB", str(Path(BIN).parent / "libflexring_capi.so"))
FMU_DIR = Path(os.environ.get("FLEXRING_FMU_DIR", ROOT / "target" / "fmu"))
SENSOR = FMU_DIR / "flexring_sensor.fmu"
HEADER = ROOT / "crates" / "flexring-capi" / "include" / "flexring.h"

# The load every interface simulates: the CLI's default, or the case's own `fz_n` (a tire
# so small that the default load deflects it beyond the linear ring theory).
FZ_N = flexring._flexring.DEFAULTS["fz_n"]


def load_of(case):
    return case.get("fz_n", FZ_N)

CASES = json.loads(TABLE.read_text())["cases"]
INTERFACES = ["python", "python_toml", "cli", "c", "fmu"]


def value(v):
    return float(v) if isinstance(v, str) else v  # "inf", "-inf", "nan"


def tire(case):
    """(preset or None, {key: value}): the preset and the keys it changes, or, for a tire
    with `omit`, every key but those, without a preset."""
    keys = {k: value(v) for k, v in case["set"].items()}
    if not case.get("omit"):
        return case["preset"], keys
    full = flexring.Params.preset(case["preset"]).to_dict()
    full.update(keys)
    return None, {k: v for k, v in full.items() if k not in case["omit"]}


def orders(keys):
    """The keys in the table's order and reversed (the second only if it differs)."""
    forward = list(keys.items())
    return [forward] if len(forward) < 2 else [forward, forward[::-1]]


def toml_text(case):
    preset, keys = tire(case)
    lines = [f"# tests/data/tires.json: {case['name']}"]
    if preset is not None:
        lines.append(f'preset = "{preset}"')
    # TOML spells the non-finite floats inf, -inf and nan, as Python's repr.
    lines += [f"{k} = {float(v)!r}" for k, v in keys.items()]
    return "\n".join(lines) + "\n"


def write_toml(case, tmp_path):
    path = tmp_path / f"{case['name']}.toml"
    path.write_text(toml_text(case))
    return path


# --- Python


def python_verdict(case, tmp_path):
    preset, keys = tire(case)
    for order in orders(keys):
        kw = dict(order)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # the defaulted tread keys
            try:
                p = flexring.Params(preset=preset, **kw) if preset else flexring.Params(**kw)
            except ValueError as e:
                return False, f"Params({list(kw)}): {e}"
        try:
            flexring.Model(p).simulate(fz_n=load_of(case))
        except ValueError as e:
            return False, f"simulate: {e}"
    return True, "accepted"


def python_toml_verdict(case, tmp_path):
    path = write_toml(case, tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        try:
            flexring.Params.from_toml(str(path))
        except ValueError as e:
            return False, f"from_toml: {e}"
    return True, "accepted"


# --- CLI


def cli_verdict(case, tmp_path):
    assert Path(BIN).is_file(), f"{BIN}: build it (cargo build --release -p flexring-cli)"
    path = write_toml(case, tmp_path)
    out = subprocess.run([BIN, "simulate", "--params", str(path), "--fz-n", repr(load_of(case)),
                          "--format", "json"], capture_output=True, text=True)
    if out.returncode != 0:
        return False, f"exit {out.returncode}: {out.stderr.strip()}"
    return True, "exit 0"


# --- C ABI


def header_fields():
    text = HEADER.read_text()
    body = re.search(r"typedef struct FlexringParams \{(.*?)\} FlexringParams;", text, re.S)
    body = re.sub(r"/\*.*?\*/", "", body.group(1), flags=re.S)
    return re.findall(r"double (\w+);", body)


class FlexringParams(ctypes.Structure):
    _fields_ = [(k, ctypes.c_double) for k in header_fields()]


class FlexringLoadCase(ctypes.Structure):
    _fields_ = [("fz_n", ctypes.c_double), ("slip", ctypes.c_double),
                ("load", ctypes.c_int32), ("patch_half_angle_rad", ctypes.c_double)]


_capi = None


def capi():
    global _capi
    if _capi is None:
        assert Path(CAPI).is_file(), f"{CAPI}: build it (cargo build --release -p flexring-capi)"
        lib = ctypes.CDLL(CAPI)
        lib.flexring_params_preset.argtypes = [ctypes.c_char_p, ctypes.POINTER(FlexringParams)]
        lib.flexring_params_preset.restype = ctypes.c_int
        lib.flexring_model_new.argtypes = [ctypes.POINTER(FlexringParams), ctypes.c_double,
                                           ctypes.c_uint32, ctypes.c_uint32,
                                           ctypes.POINTER(ctypes.c_void_p)]
        lib.flexring_model_new.restype = ctypes.c_int
        lib.flexring_solve.argtypes = [ctypes.c_void_p, ctypes.POINTER(FlexringLoadCase),
                                       ctypes.c_void_p]
        lib.flexring_solve.restype = ctypes.c_int
        lib.flexring_model_free.argtypes = [ctypes.c_void_p]
        lib.flexring_model_free.restype = None
        lib.flexring_last_error_message.restype = ctypes.c_char_p
        _capi = lib
    return _capi


def test_the_c_struct_has_the_tire_keys_in_order():
    assert header_fields() == list(flexring.Params.preset("table2").to_dict())


def c_verdict(case, tmp_path):
    lib = capi()
    p = FlexringParams()
    assert lib.flexring_params_preset(case["preset"].encode(), ctypes.byref(p)) == 0
    for k, v in case["set"].items():
        setattr(p, k, value(v))
    for k in case.get("omit", []):
        setattr(p, k, 0.0)  # a key left out: a zero field
    model = ctypes.c_void_p()
    status = lib.flexring_model_new(ctypes.byref(p), 0.0, 0, 0, ctypes.byref(model))
    if status != 0:
        return False, f"flexring_model_new: status {status}: {lib.flexring_last_error_message().decode()}"
    try:
        load_case = FlexringLoadCase(fz_n=load_of(case), slip=0.0, load=0, patch_half_angle_rad=0.0)
        summary = ctypes.create_string_buffer(4096)  # larger than FlexringSummary
        status = lib.flexring_solve(model, ctypes.byref(load_case), summary)
        if status != 0:
            return False, f"flexring_solve: status {status}: {lib.flexring_last_error_message().decode()}"
    finally:
        lib.flexring_model_free(model)
    return True, "status 0"


# --- FMU


_fmu = None


def fmu():
    global _fmu
    if _fmu is None:
        assert SENSOR.is_file(), f"{SENSOR}: run flexring fmu --out {FMU_DIR}"
        md = read_model_description(str(SENSOR))
        _fmu = (md, extract(str(SENSOR)))
    return _fmu


def fmu_run(preset, order, fz_n):
    """Sets the tire on a new sensor instance and initialises it; (accepted, what)."""
    md, unzipped = fmu()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []

    def logger(env, name, status, category, message):
        messages.append(message.decode(errors="replace"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="tire")
    s.instantiate(callbacks=callbacks)
    step = "fmi2SetupExperiment"
    try:
        s.setupExperiment(startTime=0.0)
        step = "fmi2EnterInitializationMode"
        s.enterInitializationMode()
        if preset is not None:
            step = f"fmi2SetString(preset={preset})"
            s.setString([vr["preset"]], [preset])
        for k, v in order:
            name = "p0_pa" if k == "p0" else k
            step = f"fmi2SetReal({name}={v})"
            s.setReal([vr[name]], [v])
        step = f"fmi2SetReal(fz_n={fz_n})"
        s.setReal([vr["fz_n"]], [fz_n])
        step = "fmi2ExitInitializationMode"
        s.exitInitializationMode()
        step = "fmi2DoStep"
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4)
        s.terminate()
    except FMICallException:
        return False, f"{step} refused: {messages[-1] if messages else '(no message)'}"
    finally:
        s.freeInstance()
    return True, "initialised"


def fmu_verdict(case, tmp_path):
    preset, keys = tire(case)
    for order in orders(keys):
        ok, what = fmu_run(preset, order, load_of(case))
        if not ok:
            return False, f"{[k for k, _ in order]}: {what}"
    return True, "initialised"


VERDICTS = {
    "python": python_verdict,
    "python_toml": python_toml_verdict,
    "cli": cli_verdict,
    "c": c_verdict,
    "fmu": fmu_verdict,
}


@pytest.mark.parametrize("interface", INTERFACES)
@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_each_interface_accepts_and_refuses_as_the_table(case, interface, tmp_path):
    accepted, what = VERDICTS[interface](case, tmp_path)
    valid = case["valid"]
    if interface == "c" and "c_valid" in case:
        # The C struct has no "left out": a zero tread-layer field is the key left out
        # (flexring.h, FlexringParams), so it takes the preset's tread, as an omitted key
        # does in TOML and Python. The table says so per case (c_valid, c_why).
        valid = case["c_valid"]
    want = "accept" if valid else "refuse"
    assert accepted == valid, (
        f"{interface} should {want} {case['name']} ({case['why']}): {what}")


def test_the_table_is_well_formed():
    keys = set(flexring.Params.preset("table2").to_dict())
    names = [c["name"] for c in CASES]
    assert len(names) == len(set(names))
    for c in CASES:
        assert set(c["set"]) <= keys, c["name"]
        assert c["preset"] in ("table2", "int1", "int2"), c["name"]
        assert isinstance(c["valid"], bool) and c["why"], c["name"]
        for v in c["set"].values():
            assert isinstance(v, (int, float)) or v in ("inf", "-inf", "nan"), c["name"]
        # Only the keys that may be left out (the tread's defaults) are omitted.
        assert set(c.get("omit", [])) <= {"k_t", "e_t", "nu_t", "t_t"}, c["name"]
        # A C exception only where C's zero means "left out": a zero tread-layer key.
        if "c_valid" in c:
            assert c["c_why"] and any(
                c["set"].get(k) == 0.0 for k in ("e_t", "nu_t", "t_t")), c["name"]
    assert sum(c["valid"] for c in CASES) >= 10 and sum(not c["valid"] for c in CASES) >= 10
