"""A braking manoeuvre co-simulated with flexring's two FMUs, in Python with fmpy.

The virtual intelligent tire (flexring_sensor.fmu) rolls under a braking profile: the speed
falls from 60 to 40 km/h, the load on the (front) tire rises from 1500 to 1900 N as the load
transfers, and the slip goes from 0 to -0.06. Its strain gauge reading feeds the real-time
estimator (flexring_estimator.fmu), which gives Fz and Fx revolution by revolution; the
speed is passed on as a known wheel speed (an ABS sensor). The plot shows the true Fz and Fx
against the estimates.

    cargo run --release -- fmu --out target/fmu
    pip install fmpy matplotlib
    python examples/python/fmu_braking.py target/fmu docs/figures/fmu_braking.png

The co-simulation loop is `cosimulate`; tests/python/test_fmu.py runs it too.
"""

import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

SAMPLE_RATE_HZ = 10_000.0
DURATION_S = 3.0


def ramp(t, t0, t1, a, b):
    """a before t0, b after t1, linear between."""
    return a + (b - a) * np.clip((t - t0) / (t1 - t0), 0.0, 1.0)


def profile(t):
    """The manoeuvre at time t [s]: (fz_n, slip, speed_kmh)."""
    speed = ramp(t, 0.5, 2.5, 60.0, 40.0)
    fz = ramp(t, 0.5, 1.3, 1500.0, 1900.0)
    slip = ramp(t, 0.5, 1.3, 0.0, -0.06)
    return fz, slip, speed


class Unit:
    """One FMU instance with its variables by name."""

    def __init__(self, path, name, start):
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.dir = extract(path)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for key, value in start.items():
            self.set(key, value)
        self.fmu.exitInitializationMode()

    def set(self, name, value):
        kind = self.types[name]
        setter = {
            "Real": self.fmu.setReal,
            "Integer": self.fmu.setInteger,
            "Boolean": self.fmu.setBoolean,
            "String": self.fmu.setString,
        }[kind]
        setter([self.vr[name]], [value])

    def real(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def get(self, name):
        kind = self.types[name]
        getter = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger, "Boolean": self.fmu.getBoolean}[kind]
        return getter([self.vr[name]])[0]

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def cosimulate(fmu_dir, preset="int1", fs=SAMPLE_RATE_HZ, duration_s=DURATION_S):
    """Runs the manoeuvre; returns the true signals (t_s, fz_n, fx_n) at every step and the
    estimator's revolutions (t_s, fz_n, fx_n, fz_se_n, valid, flags), one row per revolution."""
    fmu_dir = Path(fmu_dir)
    h = 1.0 / fs
    fz0, slip0, v0 = profile(0.0)
    tire = Unit(
        str(fmu_dir / "flexring_sensor.fmu"),
        "tire",
        {"preset": preset, "fz_n": fz0, "slip": slip0, "speed_kmh": v0},
    )
    est = Unit(str(fmu_dir / "flexring_estimator.fmu"), "estimator", {"preset": preset, "sensor": 0})
    n = int(round(duration_s * fs))
    truth = np.empty((n, 3))
    revs = []
    seen = 0
    for k in range(n):
        t = k * h
        fz, slip, speed = profile(t)
        # The tire's inputs for [t, t + h]; its outputs at t (computed at the end of the
        # previous step) are the estimator's sample at t.
        strain, fx = tire.real("strain", "fx_n")
        truth[k] = (t, fz, fx)
        est.set("strain", strain)
        est.set("speed_kmh", speed)
        est.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        tire.set("fz_n", fz)
        tire.set("slip", slip)
        tire.set("speed_kmh", speed)
        tire.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        count = est.get("revolutions")
        if count > seen:
            seen = count
            t_rev, fz_e, fx_e, se = est.real("revolution_t_s", "fz_n", "fx_n", "fz_se_n")
            revs.append((t_rev, fz_e, fx_e, se, bool(est.get("valid")), est.get("flags")))
    tire.free()
    est.free()
    return truth, np.array(revs, dtype=float).reshape(-1, 6)


def main():
    fmu_dir = sys.argv[1] if len(sys.argv) > 1 else "target/fmu"
    out = sys.argv[2] if len(sys.argv) > 2 else "fmu_braking.png"
    truth, revs = cosimulate(fmu_dir)
    t, fz, fx = truth.T
    valid = revs[:, 4] > 0
    for r in revs:
        i = min(int(round(r[0] * SAMPLE_RATE_HZ)), len(t) - 1)
        print(
            f"t {r[0]:.4f} s  Fz {r[1]:8.1f} N (true {fz[i]:7.1f})  Fx {r[2]:8.1f} N "
            f"(true {fx[i]:7.1f})  valid {bool(r[4])}  flags {int(r[5])}"
        )
    fz_true = np.interp(revs[:, 0], t, fz)
    fx_true = np.interp(revs[:, 0], t, fx)
    print(
        f"{len(revs)} revolutions, {int(valid.sum())} valid; largest errors: Fz "
        f"{100 * np.max(np.abs(revs[:, 1] - fz_true) / fz_true):.3f} % of Fz, Fx "
        f"{100 * np.max(np.abs(revs[:, 2] - fx_true) / fz_true):.3f} % of Fz"
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(t, fz, "k-", label="true Fz (sensor FMU input)")
    ax[0].plot(revs[valid, 0], revs[valid, 1], "o", color="tab:blue", label="estimator FMU, valid")
    ax[0].plot(revs[~valid, 0], revs[~valid, 1], "o", mfc="none", color="tab:blue",
               label="estimator FMU, flagged (misfit: the load ramps within the revolution)")
    ax[0].set_ylabel("Fz [N]")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, fx, "k-", label="true Fx (sensor FMU output)")
    ax[1].plot(revs[valid, 0], revs[valid, 2], "o", color="tab:red", label="estimator FMU, valid")
    ax[1].plot(revs[~valid, 0], revs[~valid, 2], "o", mfc="none", color="tab:red",
               label="estimator FMU, flagged")
    ax[1].set_ylabel("Fx [N]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend(fontsize=8)
    fig.suptitle("Braking, INT1 tire, strain gauge at 10 kHz: flexring_sensor.fmu -> flexring_estimator.fmu")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
