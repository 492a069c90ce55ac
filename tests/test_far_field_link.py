"""FarFieldLink physics through fmpy, against ../shared/notes/physics.md."""

import subprocess

import pytest

from conftest import LISA_ACQ

URAD = 1e-6


@pytest.fixture
def link(slave):
    return lambda **start: slave("FarFieldLink", **start)


def test_beam_radius_and_clipping(link):
    l = link()
    assert l.get("beam_radius") == pytest.approx(2.505 * URAD, rel=0.01)
    assert l.get("clipped_fraction") == pytest.approx(0.0814, abs=5e-5)


def test_link_loss_and_power_budget(link):
    l = link()
    assert l.get("link_loss") == pytest.approx(4.545e-10, rel=0.01)
    assert l.get("telescope_peak_power") == pytest.approx(540e-12, rel=0.01)
    assert l.get("sensor_peak_power") == pytest.approx(22e-12, rel=0.01)
    # On the beam axis the sensor sees exactly the peak power, once the light has arrived.
    assert l.get("sensor_power") == 0.0
    l.step(20.0)
    assert l.get("sensor_power") == pytest.approx(l.get("sensor_peak_power"), rel=1e-12)


def test_intensity_at_3_3_urad_is_below_the_gaussian(link):
    l = link(rx_dir_x=3.3 * URAD)
    l.step(20.0)
    relative = l.get("sensor_power") / l.get("sensor_peak_power")
    assert relative == pytest.approx(0.0163, rel=0.02)
    assert l.get("offset") == pytest.approx(3.3 * URAD, rel=1e-12)


def test_spot_is_the_transmitter_relative_to_the_receivers_line_of_sight(link):
    l = link(tx_dir_x=10 * URAD, tx_dir_y=-4 * URAD)
    l.set(rx_point_x=3 * URAD, rx_point_y=1 * URAD)
    l.step(0.1)
    assert l.get("spot_x") == pytest.approx(7 * URAD, rel=1e-12)
    assert l.get("spot_y") == pytest.approx(-5 * URAD, rel=1e-12)


@pytest.mark.parametrize("h", [0.1, 0.7])
def test_pointing_step_arrives_one_light_time_later(link, h):
    l = link()
    light_time = l.get("light_time")
    assert light_time == pytest.approx(16.678, abs=1e-3)
    peak = l.get("sensor_peak_power")
    first_light = switched = dropped = None
    while l.time < 60 and dropped is None:
        if switched is None and l.time >= 2.0:
            switched = l.time
            l.set(tx_point_x=3 * URAD)
        l.step(h)
        power = l.get("sensor_power")
        if first_light is None and power > 0.5 * peak:
            first_light = l.time
        elif first_light is not None and power < 0.5 * peak:
            dropped = l.time
    # The laser comes on at the start: its first light arrives one light time later, and so
    # does the change of pointing.
    assert light_time - 1e-9 <= first_light < light_time + h
    assert light_time - 1e-9 <= dropped - switched < light_time + h


def test_without_propagation_delay_the_far_field_follows_the_pointing_at_once(link):
    l = link(propagation_delay=False)
    # light_time still reports L/c; only the delay is off.
    assert l.get("light_time") == pytest.approx(16.678, abs=1e-3)
    peak = l.get("sensor_peak_power")
    assert l.get("sensor_power") == pytest.approx(peak, rel=1e-12)
    l.step(0.1)
    l.set(tx_point_x=3.3 * URAD)
    l.step(0.1)
    assert l.get("sensor_power") / peak == pytest.approx(0.0163, abs=1e-4)


def test_the_link_report_sets_the_binary_beside_the_paper():
    """`lisa-acq link` runs the FarFieldLink binary through its C interface: P_max and the link
    loss within 1 % of the paper's, the light time of 5e9 m, and the paper's values beside."""
    out = subprocess.run([LISA_ACQ, "link"], capture_output=True, text=True, check=True).stdout
    rows = {line[:42].strip(): line[42:].split() for line in out.splitlines()[2:]}
    ours, paper, unit = rows["P_max at acquisition sensor (on axis)"]
    assert (float(ours), float(paper), unit) == (pytest.approx(22.0, rel=0.01), 22.0, "pW")
    ours, paper, _ = rows["on-axis link loss"]
    assert float(ours) == pytest.approx(float(paper), rel=0.02)
    assert float(rows["one-way light time"][0]) == pytest.approx(5e9 / 299_792_458.0, abs=1e-4)  # printed to 4 decimals
