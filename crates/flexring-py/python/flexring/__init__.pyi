"""Type hints of the flexring extension. SI units throughout."""

from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = Union[npt.ArrayLike, Sequence[float]]

class Params:
    """A tire's parameters (Table 1 of the paper), SI units.

    Keys: b [m], h [m], ei [N m^2], radius [m], rho_a [kg/m], k_w [N/m^2], k_v [N/m^2],
    c_w [N s/m^2], c_v [N s/m^2], k_x [N/m], p0 [Pa], mu_s [-], mu_d [-], and the tread:
    k_t [N/m^2] (a Winkler tread; 0: none, the tread is the layer), e_t [Pa], nu_t [-],
    t_t [m]. The tread keys may be left out: they take their defaults (the presets' tread
    layer) with a UserWarning.
    """

    def __init__(self, preset: Optional[str] = None, **keys: float) -> None: ...
    @staticmethod
    def preset(name: str, damped: bool = False) -> "Params":
        """The parameters of "table2", "int1" or "int2"; damped=True: with the preset's
        documented foundation damping (the presets are undamped)."""
    @staticmethod
    def from_toml(path: str) -> "Params":
        """Reads a TOML parameter file."""
    def with_tread(self, tread: str) -> "Params":
        """This tire with the tread model "layer" (k_t = 0: the elastic layer of e_t, nu_t,
        t_t) or "winkler" (springs of the k_t given, or of e_t*b/t_t), as the CLI's --tread."""
    def to_dict(self) -> dict[str, float]: ...
    def to_toml(self) -> str: ...
    def __getattr__(self, key: str) -> float: ...
    def __setattr__(self, key: str, value: float) -> None:
        """Sets a key; the whole set is validated and an invalid value refused (ValueError)."""

class Result:
    """The response of one load case, named as the columns of `flexring simulate`. The old
    names phi, w, v, x, z still work, with a DeprecationWarning."""

    phi_rad: npt.NDArray[np.float64]
    """Angles [rad]."""
    w_m: npt.NDArray[np.float64]
    """Radial displacement [m], positive outward."""
    v_m: npt.NDArray[np.float64]
    """Tangential displacement [m], positive towards increasing phi."""
    strain: npt.NDArray[np.float64]
    """Circumferential strain [-] at the sensor offset, positive in tension."""
    x_m: npt.NDArray[np.float64]
    """Deformed shape, wheel-fixed x [m] (forward)."""
    z_m: npt.NDArray[np.float64]
    """Deformed shape, wheel-fixed z [m] (up)."""
    u_m: Optional[npt.NDArray[np.float64]]
    """Lateral displacement [m] at phi_rad (slip_angle_rad given), else None."""
    theta_rad: Optional[npt.NDArray[np.float64]]
    """Twist [rad] at phi_rad (slip_angle_rad given), else None."""
    summary: dict[str, Any]
    """The `summary` of `flexring simulate --format json`: fz_n, fz_integrated_n, fx_n [N],
    slip, patch_half_angle_rad, contact_length_m, rim_lowering_m, patch_iterations, modes,
    load_steps, speed_kmh, load, patch_rule; with slip_angle_rad also fy_n, mz_nm,
    pneumatic_trail_m, cornering_stiffness_n_per_rad, ... and lateral_params."""

class Model:
    """The modal basis for a parameter set, speed and number of modes, built once."""

    def __init__(self, params: Params, modes: Optional[int] = None, speed_kmh: float = 0.0, load_steps: Optional[int] = None) -> None:
        """modes, load_steps None: the converged rule for the tire (max(120, 8 n*) modes)."""
    def simulate(
        self,
        fz_n: Union[float, ArrayLike],
        slip: Union[float, ArrayLike, None] = None,
        patch_half_angle_rad: Optional[float] = None,
        phi_rad: Optional[ArrayLike] = None,
        load: Optional[str] = None,
        sensor_offset_m: Optional[float] = None,
        patch_length_m: Optional[float] = None,
        *,
        slip_angle_rad: Optional[float] = None,
    ) -> Union[Result, dict[str, npt.NDArray[Any]]]:
        """Solve one load case (fz_n [N], SAE slip (None: 0), patch half-angle [rad] or None for the
        geometric patch) and evaluate w, v, strain at phi_rad [rad] (default: 360 angles).
        load: "unilateral" (the default, the contact that sits on the road; "distributed"
        when a patch is given), "distributed" (the paper's parabola) or "concentrated".
        The old keywords fz, patch, phi, sensor_offset, patch_length warn and still work.
        fz_n and slip as arrays (broadcast): one sweep, a dict of arrays of their shape.
        slip_angle_rad [rad] (ISO 8855; one case): the lateral brush, as `flexring simulate
        --slip-angle-rad`: Fy, Mz, ... in the summary, u_m and theta_rad on the result."""
    def modes(self) -> dict[str, npt.NDArray[np.float64]]:
        """The columns of `flexring modes`: n, k_n_n_per_m2, ..., natural_frequency_hz."""

def signal(
    params: Params,
    sensor: str,
    fz_n: Union[float, ArrayLike],
    speed_kmh: Union[float, ArrayLike],
    sample_rate_hz: float,
    revolutions: float = 1.0,
    slip: Union[float, ArrayLike, None] = None,
    mount_angle_rad: Optional[float] = None,
    noise: Optional[float] = None,
    seed: int = 0,
    quantize: Optional[float] = None,
    gravity: bool = False,
    modes: Optional[int] = None,
    load_steps: Optional[int] = None,
    sensor_offset_m: Optional[float] = None,
    patch_half_angle_rad: Optional[float] = None,
    load: Optional[str] = None,
    *,
    slip_angle_rad: Optional[float] = None,
    sensor_offset_lat_m: Optional[float] = None,
) -> dict[str, Any]:
    """The signal of a "strain", "laser" or "accel" sensor: t_s [s], phi_rad [rad], the
    channel arrays, summary and features, on the load model `load` (as Model.simulate's:
    "unilateral" by default). The old keywords fz, sample_rate, mount_angle,
    sensor_offset, patch warn and still work. fz_n, slip, speed_kmh as arrays (broadcast):
    one sweep of one revolution each, a dict of arrays of their shape.
    slip_angle_rad [rad] (ISO 8855; one case): the lateral channel, as `flexring signal
    --slip-angle-rad`: strain_diff (a gauge pair at +-sensor_offset_lat_m [m]) or a_y_mps2,
    and Fy, Mz, ... in the summary."""

def fit(
    records: Sequence[Union[str, Mapping[str, Any]]],
    fit: Sequence[str],
    params: Params,
    modes: Optional[int] = None,
    load_steps: Optional[int] = None,
    starts: int = 3,
    load: str = "unilateral",
) -> dict[str, Any]:
    """Fit the parameters `fit` (e.g. ["ei", "k_w", "k_v"]) of `params` to the records."""

def limits() -> list[dict[str, Any]]:
    """The rules every numeric input is checked against (flexring::rules::RULES): id, name,
    min, min_allowed, max, max_allowed, reason."""

def read_record(path: str, time_column: Optional[str] = None, signal_column: Optional[str] = None, time_unit: Optional[str] = None, signal_unit: Optional[str] = None, sensor: Optional[str] = None) -> dict[str, Any]:
    """Reads a record file with the CLI's reader (delimiter, BOM, units, named columns):
    t_s, phi_rad (if any), the signal under strain/dz_m/a_r_mps2 in SI, p0_pa (if any),
    sensor, conditions (a dict of the # key=value lines) and ignored (columns not read)."""

def unit_of(name: str) -> Optional[str]:
    """The unit of a name flexring writes ("N" for fz_n, "1" for strain), or None."""

class Rows(list[dict[str, Any]]):
    """Revolutions (StreamEstimator.push, finish): a list of dicts, and a table."""

    def to_arrow(self) -> Any:
        """A pyarrow.Table: integers int64, flags a list of names, units as field metadata."""
    def to_pandas(self) -> Any:
        """A pandas.DataFrame, the units in df.attrs["units"]."""

class StreamEstimator:
    """The streaming estimator of `flexring estimate`: push samples in any chunks, get one
    dict per revolution (the keys of `flexring estimate --format json`: rev, t_s from the
    first sample, first_sample, samples, then Estimator.estimate's keys, or error); with
    lateral=, also slip_angle_rad (None when the patch slides whole), fy_n, mz_nm, ..."""

    def __init__(self, params: Params, sample_rate_hz: float, sensor: str = "strain", speed_kmh: Optional[float] = None, modes: int = 30, patch_modes: Optional[int] = None, load: str = "unilateral", gravity: bool = False, min_speed_kmh: float = 10.0, max_acceleration_mps2: float = 15.0, p0_range_pa: Optional[tuple[float, float]] = None, track: Optional[list[str]] = None, track_memory_revs: float = 50.0, track_state: Optional[Union[dict[str, Any], str]] = None, *, lateral: Optional[str] = None, sensor_offset_lat_m: Optional[float] = None) -> None:
        """speed_kmh: the known constant speed, or None for each revolution's own.
        p0_range_pa: the pressures [Pa] push's p0_pa may take (tables made over it).
        track: tire keys to track while estimating (of ei, k_w, k_v, k_x, p0, k_t, e_t,
        t_t): each revolution gains track_<key> and track_<key>_se; track_memory_revs: the
        tracker's memory [revolutions]; track_state: what an earlier stream learned
        (its .track_state) to start from.
        lateral: the lateral channel beside the sensor's, "strain_diff" (a gauge pair at
        +-sensor_offset_lat_m [m]) or "a_y_mps2": each revolution gains slip_angle_rad,
        slip_angle_se_rad, fy_n, fy_se_n, mz_nm, lateral_rms (or lateral_error)."""
    def push(self, samples: ArrayLike, p0_pa: Optional[ArrayLike] = None, wheel_angle_rad: Optional[ArrayLike] = None, lateral: Optional[ArrayLike] = None) -> Rows:
        """The revolutions these samples complete; p0_pa: the pressure at each sample [Pa];
        wheel_angle_rad: the wheel angle at each sample (increasing; wrapped to ±pi is
        unwrapped) [rad]; lateral: the lateral channel's samples (a stream made with
        lateral=; beside strain_diff, samples is the pair's mean, as signal's strain)."""
    def finish(self) -> Rows:
        """Ends the stream: the revolutions the last samples complete."""
    @property
    def samples(self) -> int: ...
    @property
    def angle_fallbacks(self) -> int:
        """Revolutions whose wheel angle was missing, constant or decreasing around their
        passage, and that took their angle from the passages instead."""
    @property
    def track_state(self) -> Optional[dict[str, Any]]:
        """What the tracker learned (track=), for the next stream's track_state=; None
        without tracking."""

class Estimator:
    """Real-time estimation of Fz [N], slip, Fx [N], contact length [m] and rim lowering [m]
    from one revolution of a "strain", "laser" or "accel" signal."""

    def __init__(self, params: Params, sensor: str = "strain", modes: int = 30, patch_modes: Optional[int] = None, load: str = "unilateral", gravity: bool = False) -> None:
        """gravity: the accelerometer's record includes gravity (as signal(gravity=True))."""
    def estimate(self, signal: ArrayLike, sample_rate_hz: float, speed_kmh: Optional[float] = None) -> dict[str, Any]:
        """One revolution of samples at sample_rate_hz [Hz]; speed from the revolution's length
        when speed_kmh is None. Keys: fz_n, fz_se_n, slip, slip_se, fx_n, fx_se_n,
        contact_length_m, contact_length_se_m, rim_lowering_m, rim_lowering_se_m, rms, noise,
        offset_rad, speed_kmh, p0_pa, iterations, flags (a list of names). slip and slip_se are NaN
        when the tire slides (flag "sliding"): Fx then no longer tells the slip."""
    def baseline(self, signal: ArrayLike, sample_rate_hz: float, speed_kmh: float) -> dict[str, float]:
        """The feature-based estimate: fz_n, contact_length_m, centre_t_s."""
    def reset(self) -> None: ...

def sweep_len(grid: Optional[dict[str, Any]] = None, cases: Optional[dict[str, Any]] = None) -> int:
    """The number of cases of a sweep's grid or case table."""

def sweep(params: Params, grid: Optional[dict[str, Any]] = None, *, cases: Optional[dict[str, Any]] = None, signal: Optional[str] = None, sample_rate_hz: float = 10000.0, features: bool = False, curves_points: int = 0, fz_n: float = 3000.0, slip: float = 0.0, speed_kmh: float = 0.0, load: str = "unilateral", modes: Optional[int] = None, load_steps: Optional[int] = None, sensor_offset_m: Optional[float] = None, threads: Optional[int] = None, start: int = 0, stop: Optional[int] = None, arrow: Optional[bool] = None, progress: Any = None) -> Any:
    """Many cases, one row each (as `flexring sweep`): a pyarrow.Table, or a dict of numpy
    arrays without pyarrow (or with arrow=False)."""
