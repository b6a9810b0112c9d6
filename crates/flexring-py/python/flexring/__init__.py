"""flexring: the real-time analytical flexible ring tire model for intelligent tires.

All quantities are SI (m, N, Pa, rad, s) unless a name says otherwise (``speed_kmh``).
Arrays are numpy float64; any 1-D array-like is accepted as input.

>>> import flexring
>>> model = flexring.Model(flexring.Params.preset("table2"))
>>> r = model.simulate(3000.0)
>>> round(r.summary["patch_half_angle_rad"], 4)
0.3173
"""

from ._flexring import Estimator, Model, Params, Result, StreamEstimator, __version__, fit, limits, read_record, signal

__all__ = ["Estimator", "Model", "Params", "Result", "StreamEstimator", "fit", "limits", "read_record", "signal", "__version__"]
