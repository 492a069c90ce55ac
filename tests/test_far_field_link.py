"""FarFieldLink physics through fmpy, against ../shared/notes/physics.md."""

import pytest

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
    # On the beam axis the sensor sees exactly the peak power.
    assert l.get("sensor_power") == pytest.approx(l.get("sensor_peak_power"), rel=1e-12)


def test_intensity_at_3_3_urad_is_below_the_gaussian(link):
    l = link(rx_dir_x=3.3 * URAD)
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
    on_axis = l.get("sensor_power")
    switched = None
    while l.time < 40:
        if switched is None and l.time >= 2.0:
            switched = l.time
            l.set(tx_point_x=3 * URAD)
        l.step(h)
        if l.get("sensor_power") < 0.5 * on_axis:
            break
    arrival = l.time - switched
    assert light_time - 1e-9 <= arrival < light_time + h
