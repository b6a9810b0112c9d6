"""flexring: the real-time analytical flexible ring tire model for intelligent tires.

All quantities are SI (m, N, Pa, rad, s) unless a name says otherwise (``speed_kmh``).
Arrays are numpy float64; any 1-D array-like is accepted as input.

>>> import flexring
>>> model = flexring.Model(flexring.Params.preset("table2"))
>>> r = model.simulate(3000.0)
>>> round(r.summary["patch_half_angle_rad"], 4)
0.1546
"""

import copyreg as _copyreg

import numpy as _np

from ._flexring import Estimator, Model, Params, Result, StreamEstimator, __version__, fit, limits, read_record, signal, unit_of
from . import _flexring

__all__ = ["Estimator", "Model", "Params", "Result", "Rows", "StreamEstimator", "fit", "limits", "read_record", "signal", "sweep", "sweep_len", "unit_of", "__version__"]


def _field(pa, name, type_):
    """An Arrow field with its unit as the field metadata ``unit`` (:func:`unit_of`)."""
    unit = unit_of(name)
    return pa.field(name, type_, metadata={"unit": unit} if unit else None)


class Rows(list):
    """The revolutions of :class:`StreamEstimator` (``push``, ``finish``): a list of dicts, one
    per revolution, with the keys of ``flexring estimate --format json``; and as a table.
    """

    _INTEGERS = ("rev", "first_sample", "samples", "iterations")
    _STRINGS = ("stop_reason", "error", "lateral_error")

    def __add__(self, other):
        return Rows(list.__add__(self, list(other)))

    def __getitem__(self, index):
        # A slice of revolutions is revolutions still (with to_arrow, to_pandas).
        item = list.__getitem__(self, index)
        return Rows(item) if isinstance(index, slice) else item

    def copy(self):
        return Rows(self)

    def to_arrow(self):
        """A ``pyarrow.Table``: one row per revolution, the same columns whatever the
        revolutions (``flexring._flexring.REVOLUTION_KEYS``: ``rev``, ``t_s``,
        ``first_sample``, ``samples``, the estimate's keys, ``error``; then a tracking
        stream's ``track_<key>`` and ``track_<key>_se``, and a lateral stream's
        ``REVOLUTION_LATERAL_KEYS``: ``slip_angle_rad`` ... ``lateral_error``), integers as int64,
        ``flags`` a list of names, each column's unit as its field metadata ``unit``; a
        value a revolution does not have is null."""
        import pyarrow as pa

        fields, arrays = [], []
        # The tracked keys' columns (a tracking stream's track_<key>, track_<key>_se) follow.
        tracked = list(dict.fromkeys(k for r in self for k in r if k.startswith("track_")))
        # A lateral stream's columns, when a revolution has them.
        keys = _flexring.REVOLUTION_LATERAL_KEYS
        lateral = list(keys) if any(k in r for r in self for k in keys) else []
        for k in list(_flexring.REVOLUTION_KEYS) + tracked + lateral:
            values = [r.get(k) for r in self]
            if k == "flags":
                t = pa.list_(pa.string())
            elif k in self._INTEGERS:
                t = pa.int64()
            elif k in self._STRINGS:
                t = pa.string()
            else:
                t = pa.float64()
            fields.append(_field(pa, k, t))
            arrays.append(pa.array(values, type=t))
        return pa.Table.from_arrays(arrays, schema=pa.schema(fields))

    def to_pandas(self):
        """A ``pandas.DataFrame`` (through :meth:`to_arrow`; integers nullable ``Int64``),
        with the units in ``df.attrs["units"]`` (column → unit)."""
        import pandas as pd

        table = self.to_arrow()
        df = table.to_pandas(types_mapper={__import__("pyarrow").int64(): pd.Int64Dtype()}.get)
        df.attrs["units"] = {f.name: f.metadata[b"unit"].decode() for f in table.schema
                             if f.metadata and b"unit" in f.metadata}
        return df


def _broadcast(**values):
    """The values broadcast together (numpy rules): their shape and each as a flat float64
    array. Only real numbers are taken (not booleans, strings or complex numbers)."""
    arrays = []
    for k, v in values.items():
        a = _np.asarray(v)
        if a.dtype.kind not in "iuf":
            raise TypeError(f"`{k}` must be real numbers, not an array of {a.dtype}")
        arrays.append(a.astype(float))
    arrays = _np.broadcast_arrays(*arrays)
    return arrays[0].shape, {k: a.ravel() for k, a in zip(values, arrays)}


def _empty_like_case(out, shape):
    """``out`` (the dict of one case, shape ``(1,)``) as the dict of no case, shape ``shape``
    (numpy's rule: empty in, empty out, with the same keys and trailing shapes)."""
    empty = {}
    for k, v in out.items():
        if k == "phi_rad" and v.ndim == 1 and v.dtype != object:
            empty[k] = v
        else:
            empty[k] = _np.empty(shape + v.shape[1:], dtype=v.dtype)
    return empty


def _is_array(*values):
    return any(_np.ndim(v) > 0 for v in values if v is not None)


def _sweep_dict(table, shape, skip=("case", "error", "preset")):
    """A sweep's dict of columns (``arrow=False``) reshaped to ``shape``: floats and integers
    as arrays of the shape, lists as arrays of the shape and the lists' length when they all
    have it (else object arrays of arrays); an error row raises ``ValueError``."""
    errors = [e for e in table.get("error", []) if e]
    if errors:
        raise ValueError(errors[0])
    out = {}
    for name, col in table.items():
        if name in skip:
            continue
        if col.dtype == object and len(col) and isinstance(col[0], _np.ndarray):
            if len({len(x) for x in col}) == 1:
                col = _np.stack(list(col))
                out[name] = col.reshape(shape + col.shape[1:])
            else:
                out[name] = col.reshape(shape)
        else:
            out[name] = col.reshape(shape)
    return out


def _simulate_many(params, fz_n, slip, speed_kmh, modes, load_steps, load, sensor_offset_m,
                   points):
    """``Model.simulate`` over arrays: the rows of a sweep (one call, every core), as a dict
    of arrays of the broadcast shape of ``fz_n`` and ``slip``: the summary's values, and
    ``w_m``, ``v_m``, ``strain`` of that shape and ``points`` angles, on ``phi_rad``."""
    shape, cases = _broadcast(fz_n=fz_n, slip=slip)
    if 0 in shape:
        one = _simulate_many(params, _flexring.DEFAULTS["fz_n"], [0.0], speed_kmh, modes,
                             load_steps, load, sensor_offset_m, points)
        return _empty_like_case(one, shape)
    t = sweep(params, cases=cases, speed_kmh=speed_kmh, modes=modes, load_steps=load_steps,
              load=load or _flexring.DEFAULTS["load"], sensor_offset_m=sensor_offset_m,
              curves_points=points, arrow=False)
    out = _sweep_dict(t, shape)
    for name in ("w_m", "v_m", "strain"):
        out[name] = out.pop("curve_" + name)
    out["phi_rad"] = -_np.pi + 2.0 * _np.pi * _np.arange(points) / points
    return out


def _signal_many(params, sensor, fz_n, slip, speed_kmh, sample_rate_hz, modes, load_steps,
                 sensor_offset_m, load):
    """``signal`` over arrays: the rows of a sweep with one sampled revolution (one call, every
    core), as a dict of arrays of the broadcast shape of ``fz_n``, ``slip`` and ``speed_kmh``:
    each channel, ``t_s`` and ``phi_rad`` an object array of the revolutions' arrays (their
    lengths differ with the speed), the summary's values and the sensor's features
    (``features_*``; those of another sensor, NaN in every case, left out)."""
    shape, cases = _broadcast(fz_n=fz_n, slip=slip, speed_kmh=speed_kmh)
    if 0 in shape:
        one = _signal_many(params, sensor, _flexring.DEFAULTS["fz_n"], [0.0], 60.0,
                           sample_rate_hz, modes, load_steps, sensor_offset_m, load)
        return _empty_like_case(one, shape)
    t = sweep(params, cases=cases, signal=sensor, sample_rate_hz=sample_rate_hz, modes=modes,
              load_steps=load_steps, sensor_offset_m=sensor_offset_m,
              load=load or _flexring.DEFAULTS["load"], arrow=False)
    channels = {k[len("signal_"):]: v.reshape(shape) for k, v in t.items() if k.startswith("signal_")}
    out = _sweep_dict({k: v for k, v in t.items() if not k.startswith("signal_")}, shape)
    for k in [k for k in out if k.startswith("features_")]:
        if out[k].dtype.kind == "f" and _np.isnan(out[k]).all():
            del out[k]
    # Each revolution's times and angles, as the scalar signal's: from the mount angle -pi,
    # turning at the speed over the radius.
    first = next(iter(channels.values()))
    t_s = _np.empty(shape, dtype=object)
    phi = _np.empty(shape, dtype=object)
    omega = cases["speed_kmh"].reshape(shape) / 3.6 / params.to_dict()["radius"]
    for i in _np.ndindex(shape):
        t_s[i] = _np.arange(len(first[i])) / sample_rate_hz
        phi[i] = -_np.pi + omega[i] * t_s[i]
    out["t_s"] = t_s
    out["phi_rad"] = phi
    out.update(channels)
    return out


def _params_from_dict(d):
    return Params(**d)


# Params pickle by their keys (Dask sends them to its workers).
_copyreg.pickle(Params, lambda p: (_params_from_dict, (p.to_dict(),)))


def sweep_len(grid=None, cases=None):
    """The number of cases of a sweep's ``grid`` or ``cases`` (see :func:`sweep`)."""
    return _flexring._sweep_len(grid=grid, cases=cases)


def sweep(params, grid=None, *, cases=None, signal=None, sample_rate_hz=10000.0, features=False,
          curves_points=0, fz_n=_flexring.DEFAULTS["fz_n"], slip=0.0, speed_kmh=0.0,
          load=_flexring.DEFAULTS["load"], modes=None,
          load_steps=None, sensor_offset_m=None, threads=None, start=0, stop=None, arrow=None,
          progress=None):
    """Solves many cases, one row each, in Rust on every core (the GIL released): the same
    rows as ``flexring sweep``.

    ``grid``: a dict ``{key: spec}``, spec ``"start:stop:count"``, ``"v1,v2"`` or a sequence;
    the cases are the Cartesian product, the first key varying slowest. Keys: ``fz_n``,
    ``slip``, ``fx_n`` (a target force, the slip solved for), ``speed_kmh``, ``preset`` (names)
    or any parameter key (``p0``, ``k_w``...). Or ``cases``: a dict of equal-length columns,
    one case per row. Keys not given take ``fz_n``, ``slip``, ``speed_kmh`` and ``params``.

    ``signal`` ("strain", "laser", "accel") adds one sampled revolution at ``sample_rate_hz``
    as list columns (``signal_strain``...) and its features; ``features=True`` the features of
    a strain revolution; ``curves_points=N`` the ``curve_w_m``, ``curve_v_m``,
    ``curve_strain`` lists on ``phi_j = -pi + 2 pi j / N``. ``start``/``stop``: a range of
    the cases (rows equal the whole sweep's when ``start`` is a multiple of
    ``flexring._flexring.WARM_BLOCK``).

    ``progress``: a callable ``progress(done, total)``, called with the cases done at least
    every 0.1 s (an exception in it stops the sweep and is raised), or ``True`` for a tqdm bar
    (tqdm must be installed).

    Returns a ``pyarrow.Table`` (an error row has its message in ``error`` and nulls) with
    the sweep's description in its schema metadata and each column's unit as its field
    metadata ``unit``, or, without pyarrow (or ``arrow=False``),
    a dict of numpy arrays (NaN where missing; lists as object arrays of arrays).
    """
    bar = None
    if progress is True:
        from tqdm.auto import tqdm

        bar = tqdm(total=(stop if stop is not None else sweep_len(grid, cases)) - start, unit="cases")
        progress = lambda done, total: bar.update(done - bar.n)  # noqa: E731
    try:
        cols, meta = _flexring._sweep(
            params, grid=grid, cases=cases, fz_n=fz_n, slip=slip, speed_kmh=speed_kmh, load=load,
            modes=modes, load_steps=load_steps, sensor_offset_m=sensor_offset_m, signal=signal,
            features=features, sample_rate_hz=sample_rate_hz, curves_points=curves_points,
            threads=threads, start=start, stop=stop, progress=progress or None)
    finally:
        if bar is not None:
            bar.close()
    if arrow is None:
        try:
            import pyarrow  # noqa: F401
            arrow = True
        except ImportError:
            arrow = False
    if not arrow:
        out = {}
        for name, kind, *data in cols:
            if kind == "f64":
                out[name] = data[0]
            elif kind == "i64":
                x, valid = data
                out[name] = x if valid.all() else _np.where(valid, x.astype(float), _np.nan)
            elif kind == "str":
                out[name] = _np.array(data[0], dtype=object)
            else:
                offsets, values = data
                lists = _np.empty(len(offsets) - 1, dtype=object)
                for i in range(len(lists)):
                    lists[i] = values[offsets[i]:offsets[i + 1]]
                out[name] = lists
        return out
    import pyarrow as pa
    arrays, fields = [], []
    for name, kind, *data in cols:
        if kind == "f64":
            x = data[0]
            arrays.append(pa.array(x, type=pa.float64(), mask=_np.isnan(x)))
        elif kind == "i64":
            x, valid = data
            arrays.append(pa.array(x, type=pa.int64(), mask=~valid))
        elif kind == "str":
            arrays.append(pa.array(data[0], type=pa.string()))
        else:
            offsets, values = data
            arrays.append(pa.ListArray.from_arrays(
                pa.array(offsets.astype(_np.int32)), pa.array(values, type=pa.float64()),
                type=pa.list_(pa.field("item", pa.float64(), nullable=False))))
        fields.append(_field(pa, name, arrays[-1].type))
    schema = pa.schema(fields, metadata={str(k): str(v) for k, v in meta.items()})
    return pa.Table.from_arrays(arrays, schema=schema)
