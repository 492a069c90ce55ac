"""One arm wired from the four FMUs alone, stepped by a plain Jacobi loop written here with fmpy:
the whole acquisition sequence must follow from the connections, with no logic in the master.

SC1 scans, SC2's camera sees SC1's beam, SC2 re-points, SC1's camera sees SC2's beam, SC1 stops
scanning and re-points."""

import pytest

URAD = 1e-6

# Where SC2 sits seen from SC1 and SC1 seen from SC2, relative to their nominal pointing.
SC2_FROM_SC1 = (12.0 * URAD, -7.5 * URAD)
SC1_FROM_SC2 = (-9.0 * URAD, 4.0 * URAD)

# (source instance, output) -> (target instance, input)
CONNECTIONS = [
    ("att1", "att_x", "mirror1", "att_x"), ("att1", "att_y", "mirror1", "att_y"),
    ("att2", "att_x", "mirror2", "att_x"), ("att2", "att_y", "mirror2", "att_y"),
    ("mirror1", "point_x", "link12", "tx_point_x"), ("mirror1", "point_y", "link12", "tx_point_y"),
    ("mirror2", "point_x", "link12", "rx_point_x"), ("mirror2", "point_y", "link12", "rx_point_y"),
    ("mirror2", "point_x", "link21", "tx_point_x"), ("mirror2", "point_y", "link21", "tx_point_y"),
    ("mirror1", "point_x", "link21", "rx_point_x"), ("mirror1", "point_y", "link21", "rx_point_y"),
    ("link12", "sensor_power", "camera2", "sensor_power"), ("link12", "spot_x", "camera2", "spot_x"),
    ("link12", "spot_y", "camera2", "spot_y"),
    ("link21", "sensor_power", "camera1", "sensor_power"), ("link21", "spot_x", "camera1", "spot_x"),
    ("link21", "spot_y", "camera1", "spot_y"),
    ("camera1", "detected", "mirror1", "detected"), ("camera1", "centroid_x", "mirror1", "target_x"),
    ("camera1", "centroid_y", "mirror1", "target_y"),
    ("camera2", "detected", "mirror2", "detected"), ("camera2", "centroid_x", "mirror2", "target_x"),
    ("camera2", "centroid_y", "mirror2", "target_y"),
]


def build(slave, quiet):
    jitter = {"str_noise": 0.0, "torque_noise_asd": 0.0} if quiet else {}
    return {
        "att1": slave("AttitudeControl", seed=1, **jitter),
        "att2": slave("AttitudeControl", seed=2, **jitter),
        "mirror1": slave("IfpMirror", role=0),
        "mirror2": slave("IfpMirror", role=1),
        "camera1": slave("AcquisitionCamera", seed=1),
        "camera2": slave("AcquisitionCamera", seed=2),
        "link12": slave("FarFieldLink", rx_dir_x=SC2_FROM_SC1[0], rx_dir_y=SC2_FROM_SC1[1],
                        tx_dir_x=SC1_FROM_SC2[0], tx_dir_y=SC1_FROM_SC2[1]),
        "link21": slave("FarFieldLink", rx_dir_x=SC1_FROM_SC2[0], rx_dir_y=SC1_FROM_SC2[1],
                        tx_dir_x=SC2_FROM_SC1[0], tx_dir_y=SC2_FROM_SC1[1]),
    }


def run(fmus, h, stop):
    """Jacobi: all outputs at t are read, then all inputs set, then every FMU steps to t + h."""
    while True:
        values = [(dst, var, fmus[src].get(out)) for src, out, dst, var in CONNECTIONS]
        for dst, var, value in values:
            fmus[dst].set(**{var: value})
        if fmus["mirror1"].get("pointed") or fmus["mirror1"].time >= stop:
            return
        for f in fmus.values():
            f.step(h)


@pytest.mark.parametrize("quiet", [True, False])
def test_the_sequence_follows_from_the_connections(slave, quiet):
    fmus = build(slave, quiet)
    h = 0.0025
    run(fmus, h, stop=120.0)
    link, m1, m2, c1, c2 = fmus["link12"], fmus["mirror1"], fmus["mirror2"], fmus["camera1"], fmus["camera2"]
    light, t_rd = link.get("light_time"), m2.get("reorient_time")
    hit2, pointed2 = c2.get("detection_time"), m2.get("pointed_time")
    hit1, pointed1 = c1.get("detection_time"), m1.get("pointed_time")
    assert 0 < hit2 < pointed2 < hit1 < pointed1, (hit2, pointed2, hit1, pointed1)
    # The beam found SC2 during the first scan, more than a light time after the start.
    assert light < hit2 < light + m1.get("scan_duration")
    # Each re-pointing takes T_rd after the detection, give or take a communication step.
    assert pointed2 - hit2 == pytest.approx(t_rd, abs=2 * h)
    assert pointed1 - hit1 == pytest.approx(t_rd, abs=2 * h)
    # SC2's new beam needs one light time to reach SC1.
    assert light < hit1 - pointed2 < light + 0.1
    # SC1 went on scanning until it saw the return beam (it cannot know earlier), then stopped.
    assert not m1.get("scanning")
    # Both lines of sight now point at the other spacecraft. Without jitter the waiter is off by
    # its centroid error only; the scanner also moved on since the light it measured left its line
    # of sight: half a window plus the two communication steps a Jacobi master puts between a
    # mirror output and a camera input. With jitter the platforms have moved since the
    # measurements, but the lines of sight stay inside the beam.
    gamma, t_int = m1.get("scan_speed"), c1.get("integration_time")
    for m, truth, quiet_tolerance in [
        (m1, SC2_FROM_SC1, gamma * (t_int / 2 + 2 * h) + 0.2 * URAD),
        (m2, SC1_FROM_SC2, 0.2 * URAD),
    ]:
        miss = ((m.get("point_x") - truth[0]) ** 2 + (m.get("point_y") - truth[1]) ** 2) ** 0.5
        assert miss < (quiet_tolerance if quiet else link.get("beam_radius")), miss
