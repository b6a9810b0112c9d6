"""#26 in Python: ``StreamEstimator(track=[...])`` tracks a tire that is not its preset (int1
at 80 % of its pressure, loads changing every three revolutions), the tracked columns reach
Arrow, and what it learned starts the next stream (``track_state``, through JSON)."""

import json

import numpy as np
import pytest

import flexring

INT1 = flexring.Params.preset("int1")
FS = 10000.0


def low_pressure_record(revolutions=12):
    d = INT1.to_dict()
    d["p0"] *= 0.8
    tire = flexring.Params(**d)
    loads = [1000.0, 2600.0, 1700.0, 3000.0]
    parts = [flexring.signal(tire, "strain", fz_n=loads[i % 4], speed_kmh=60.0,
                             sample_rate_hz=FS, revolutions=3.0)["strain"]
             for i in range(revolutions // 3)]
    y = np.concatenate(parts)
    rng = np.random.default_rng(4)
    return y + 0.005 * np.ptp(y) * rng.standard_normal(len(y)), d["p0"]


def test_a_low_pressure_is_tracked_and_its_state_starts_the_next_stream():
    y, truth = low_pressure_record(36)
    est = flexring.StreamEstimator(INT1, FS, track=["p0"])
    revs = est.push(y) + est.finish()
    assert len(revs) >= 30
    last = revs[-1]
    assert last["track_p0"] == pytest.approx(truth, rel=0.05)
    assert last["track_p0_se"] > 0
    table = revs.to_arrow()
    assert table.column_names[-2:] == ["track_p0", "track_p0_se"]
    state = json.loads(json.dumps(est.track_state))
    assert state["keys"] == ["p0"]
    nxt = flexring.StreamEstimator(INT1, FS, track=["p0"], track_state=state)
    first = (nxt.push(y[: len(y) // 3]))[0]
    assert first["track_p0"] == pytest.approx(truth, rel=0.05)


def test_tracking_is_refused_with_a_plain_message():
    with pytest.raises(ValueError, match="radius"):
        flexring.StreamEstimator(INT1, FS, track=["radius"])
    with pytest.raises(ValueError, match="track="):
        flexring.StreamEstimator(INT1, FS, track_state={"keys": ["p0"]})
    with pytest.raises(ValueError, match="saved tracker state"):
        flexring.StreamEstimator(INT1, FS, track=["p0"], track_state="{}")
    assert flexring.StreamEstimator(INT1, FS).track_state is None
