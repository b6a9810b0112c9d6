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

from ._flexring import Estimator, Model, Params, Result, StreamEstimator, __version__, fit, limits, read_record, signal
from . import _flexring

__all__ = ["Estimator", "Model", "Params", "Result", "StreamEstimator", "fit", "limits", "read_record", "signal", "sweep", "sweep_len", "__version__"]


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
          load_steps=None, sensor_offset_m=None, threads=None, start=0, stop=None, arrow=None):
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

    Returns a ``pyarrow.Table`` (an error row has its message in ``error`` and nulls) with
    the sweep's description in its schema metadata, or, without pyarrow (or ``arrow=False``),
    a dict of numpy arrays (NaN where missing; lists as object arrays of arrays).
    """
    cols, meta = _flexring._sweep(
        params, grid=grid, cases=cases, fz_n=fz_n, slip=slip, speed_kmh=speed_kmh, load=load,
        modes=modes, load_steps=load_steps, sensor_offset_m=sensor_offset_m, signal=signal,
        features=features, sample_rate_hz=sample_rate_hz, curves_points=curves_points,
        threads=threads, start=start, stop=stop)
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
    arrays, names = [], []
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
        names.append(name)
    table = pa.Table.from_arrays(arrays, names=names)
    return table.replace_schema_metadata({str(k): str(v) for k, v in meta.items()})
