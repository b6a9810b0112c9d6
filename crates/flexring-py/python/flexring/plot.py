"""Figures for a notebook (``pip install matplotlib``): the ring's shape, a sensor's signal with
the contact patch it shows, and estimates over time. Each function draws on ``ax`` (a new
figure when None) and returns the matplotlib ``Figure``; axis labels carry units, from
:func:`flexring.unit_of`.

>>> import flexring, flexring.plot
>>> r = flexring.Model(flexring.Params.preset("int1")).simulate(1500.0)
>>> fig = flexring.plot.ring_shape(r, flexring.Params.preset("int1"), scale=3.0)
"""

import numpy as _np

import flexring as _flexring


def _axes(ax):
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots()
        return fig, ax
    return ax.figure, ax


def _label(name, scale=1.0, unit=None):
    unit = unit or _flexring.unit_of(name)
    if scale != 1.0 and unit:
        unit = {1e3: "m" + unit, 1e6: "µ" + unit}.get(scale, f"{1 / scale:g} {unit}")
    return f"{name} [{unit}]" if unit else name


def ring_shape(result, params, scale=1.0, ax=None):
    """The deformed ring of ``Model.simulate``'s ``result`` (displacements times ``scale``)
    over the undeformed circle and the road, in wheel-fixed x (forward) and z (up), to scale.
    The road is mapped as the ring is (each point moved from the circle by ``scale`` times its
    distance from it), so the scaled belt lies on it where the belt lies on the road, as in
    ``flexring simulate --plot-shape --shape-scale``."""
    fig, ax = _axes(ax)
    r = params.radius
    phi, w, v = result.phi_rad, result.w_m, result.v_m
    s, c = _np.sin(phi), _np.cos(phi)
    rr = r + scale * w
    x, z = -rr * s - scale * v * c, -rr * c + scale * v * s
    t = _np.linspace(0.0, 2.0 * _np.pi, 721)
    ax.plot(-r * _np.sin(t) * 1e3, -r * _np.cos(t) * 1e3, "--", color="0.6", label="undeformed")
    ax.plot(_np.append(x, x[0]) * 1e3, _np.append(z, z[0]) * 1e3, label="deformed")
    h = r - result.summary["rim_lowering_m"]
    top = _np.arccos(_np.clip(h / (r * (1.0 + 0.1 / max(scale, 1.0))), -1.0, 1.0))
    a = _np.linspace(-top, top, 201)
    road = r + scale * (h / _np.cos(a) - r)
    ax.plot(-road * _np.sin(a) * 1e3, -road * _np.cos(a) * 1e3, color="k", label="road")
    ax.set_aspect("equal")
    ax.set_xlabel(_label("x_m", 1e3))
    ax.set_ylabel(_label("z_m", 1e3))
    ax.set_title(f"Fz {result.summary['fz_n']:.0f} N, displacements x{scale:g}")
    ax.legend()
    return fig


def signal(sig, ax=None):
    """A ``flexring.signal`` record's channel against time, with the contact patch its
    features found (entry to exit, shaded)."""
    fig, ax = _axes(ax)
    name = next(k for k in ("strain", "dz_m", "a_r_mps2") if k in sig)
    scale = 1e6 if name == "strain" else 1e3 if name == "dz_m" else 1.0
    ax.plot(sig["t_s"], _np.asarray(sig[name]) * scale, label=name)
    f = sig.get("features")
    if f and f.get("entry_t_s") is not None and f.get("exit_t_s") is not None:
        ax.axvspan(f["entry_t_s"], f["exit_t_s"], color="C1", alpha=0.2,
                   label=f"patch, {f['contact_length_m'] * 1e3:.1f} mm")
    ax.set_xlabel(_label("t_s"))
    ax.set_ylabel("strain [µm/m]" if name == "strain" else _label(name, scale))
    ax.legend()
    return fig


def estimates(rows, keys=("fz_n", "fx_n"), ax=None):
    """Estimates over time (``StreamEstimator``'s revolutions, a :class:`flexring.Rows` or a
    list of dicts): each of ``keys`` against ``t_s``, with its one-sigma band where the
    revolutions give a standard error (``fz_se_n``...); revolutions without an estimate are
    left out."""
    fig, ax = _axes(ax)
    ok = [r for r in rows if "error" not in r]
    t = _np.array([r["t_s"] for r in ok])
    for k in keys:
        y = _np.array([_np.nan if r.get(k) is None else r[k] for r in ok], dtype=float)
        ax.plot(t, y, "o-", label=_label(k))
        se = k.replace("_n", "_se_n") if k.endswith("_n") else k + "_se"
        if ok and se in ok[0]:
            e = _np.array([_np.nan if r.get(se) is None else r[se] for r in ok], dtype=float)
            ax.fill_between(t, y - e, y + e, alpha=0.2)
    ax.set_xlabel(_label("t_s"))
    units = {_flexring.unit_of(k) for k in keys}
    ax.set_ylabel(", ".join(keys) + (f" [{units.pop()}]" if len(units) == 1 else ""))
    ax.legend()
    return fig
