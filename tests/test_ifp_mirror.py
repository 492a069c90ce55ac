"""IfpMirror through fmpy: the spiral's speed, track width and final radius measured from the
output trajectory, and the timing and accuracy of re-pointing."""

import numpy as np
import pytest

URAD = 1e-6


def trace(s, duration, h, names):
    rows = []
    for _ in range(int(round(duration / h))):
        s.step(h)
        rows.append([s.time] + s.get_reals(names))
    return np.array(rows)


@pytest.fixture
def small_scan():
    # A short scan: R_uc = 3.44 * 3 urad, D_t 2 urad, gamma 50 urad/s.
    return dict(scan_speed=50 * URAD, track_width=2 * URAD, sigma_uc=3 * URAD, scan_confidence=3.44)


def test_spiral_speed_track_width_and_radius(slave, small_scan):
    s = slave("IfpMirror", **small_scan)
    duration = s.get("scan_duration")
    limit = s.get("scan_limit")
    assert limit == pytest.approx(3.44 * 3 * URAD, rel=1e-12)
    names = ["deflect_x", "deflect_y", "scan_radius_now"]
    # Constant linear speed along the curve from the first step on: near the centre, where the
    # turns are tightest, short steps keep the chord close to the arc.
    fine = 0.0002
    t = trace(s, 0.1, fine, names)
    speed = np.hypot(np.diff(t[:, 1]), np.diff(t[:, 2])) / fine
    assert np.allclose(speed, 50 * URAD, rtol=2e-3), (speed.min(), speed.max())
    h = 0.002
    t = np.vstack([t, trace(s, duration - 0.1 - h, h, names)])
    x, y, r = t[:, 1], t[:, 2], t[:, 3]
    speed = np.hypot(np.diff(x[500:]), np.diff(y[500:])) / h
    assert np.allclose(speed, 50 * URAD, rtol=2e-3), (speed.min(), speed.max())
    # Track width: the radius grows by D_t per turn.
    phi = np.unwrap(np.arctan2(y, x))
    slope = np.polyfit(phi[len(phi) // 4 :], r[len(r) // 4 :], 1)[0]
    assert slope * 2 * np.pi == pytest.approx(2 * URAD, rel=1e-6)
    assert np.hypot(x, y) == pytest.approx(r, rel=1e-12)
    # The scan ends at R_uc: it is still running just before, and complete after.
    assert r[-1] == pytest.approx(limit, rel=2e-3)
    assert s.get("scanning") and not s.get("scan_complete")
    s.step(2 * h)
    assert s.get("scan_complete") and s.get("scans") == 1
    assert s.get("scan_radius_now") < 0.2 * limit  # the next scan began at the centre


def test_scanner_gives_up_after_max_scans(slave, small_scan):
    s = slave("IfpMirror", max_scans=2, **small_scan)
    duration = s.get("scan_duration")
    s.step(2 * duration + 0.01)
    assert s.get("scans") == 2 and s.get("scan_complete") and not s.get("scanning")


def test_waiter_repoints_after_the_reorientation_time(slave):
    s = slave("IfpMirror", role=1, reorient_time=1.0)
    s.set(att_x=0.3 * URAD, att_y=-0.1 * URAD)
    h = 0.01
    for _ in range(100):
        s.step(h)
    assert s.get_reals(["deflect_x", "deflect_y"]) == [0.0, 0.0]
    assert s.get("point_x") == pytest.approx(0.3 * URAD, rel=1e-12)
    s.set(detected=True, target_x=7 * URAD, target_y=-4 * URAD)
    detected_at = s.time
    while s.time < detected_at + 0.99:
        s.step(h)
        assert not s.get("pointed")
        assert s.get_reals(["deflect_x", "deflect_y"]) == [0.0, 0.0]
    s.step(0.02)
    assert s.get("pointed")
    assert s.get("pointed_time") == pytest.approx(detected_at + 1.0, abs=1e-9)
    assert s.get_reals(["deflect_x", "deflect_y"]) == pytest.approx([7 * URAD, -4 * URAD], rel=1e-12)
    # Later measurements no longer move it.
    s.set(target_x=0.0, detected=False)
    s.step(h)
    s.set(detected=True)
    s.step(2.0)
    assert s.get("deflect_x") == pytest.approx(7 * URAD, rel=1e-12)


def test_scanner_stops_where_it_detected_and_adds_the_measurement(slave, small_scan):
    s = slave("IfpMirror", reorient_time=0.5, **small_scan)
    for _ in range(300):
        s.step(0.01)
    here = s.get_reals(["deflect_x", "deflect_y"])
    s.set(detected=True, target_x=1 * URAD, target_y=2 * URAD)
    s.step(0.01)
    assert not s.get("scanning")
    assert s.get_reals(["deflect_x", "deflect_y"]) == pytest.approx(here, rel=1e-12)
    s.step(0.5)
    assert s.get_reals(["deflect_x", "deflect_y"]) == pytest.approx([here[0] + 1 * URAD, here[1] + 2 * URAD], rel=1e-12)


def test_mirror_jitter_has_its_rms_and_is_seeded(slave):
    a = slave("IfpMirror", role=1, mirror_jitter_rms=0.2 * URAD, seed=4)
    b = slave("IfpMirror", role=1, mirror_jitter_rms=0.2 * URAD, seed=4)
    ta = trace(a, 400.0, 0.1, ["point_x", "point_y"])
    tb = trace(b, 400.0, 0.1, ["point_x", "point_y"])
    assert ta.tobytes() == tb.tobytes()
    assert ta[:, 1].std() == pytest.approx(0.2 * URAD, rel=0.1)
