"""AcquisitionCamera through fmpy: detection of a beam swept past the receiver at 0.9 and 1.1 R_d
(with R_d from `lisa-acq rd`, the same physics), and sampled-mode detection probability and
centroid scatter against the detector theory."""

import math
import subprocess

import numpy as np
import pytest

from conftest import ROOT

URAD = 1e-6
PLANCK = 6.62607015e-34
C = 299792458.0
SPEED = 200 * URAD  # the FMUs' default scan speed; the camera's default t_int gives gamma t_int = 1 urad


def rd_from_cli(speed):
    out = subprocess.run(
        [str(ROOT / "target" / "release" / "lisa-acq"), "rd", "--at", str(speed / URAD)],
        capture_output=True, text=True, check=True,
    ).stdout
    row = out.strip().splitlines()[-1].split()
    assert float(row[0]) == pytest.approx(speed / URAD)
    return float(row[1]) * URAD


def sweep(slave, distance, noise_model=0):
    """Sweeps the FarFieldLink beam past its receiver at closest distance `distance` and feeds
    the received power to a camera whose window 40 is centred on the closest approach; returns
    the camera and the best SNR of any window."""
    link = slave("FarFieldLink", rx_dir_x=distance)
    t_int = 1 * URAD / SPEED
    light_time = link.get("light_time")
    closest, fine = 1.0, t_int / 20
    arrival = closest + light_time
    camera_start = arrival - 40.5 * t_int
    camera = slave("AcquisitionCamera", start_time=camera_start, integration_time=t_int, noise_model=noise_model)

    # Before and after the sweep the beam points where the sweep starts and ends, far off.
    link.set(tx_point_y=-SPEED * 0.15)
    link.step(closest - 0.15)
    for _ in range(round(0.3 / fine)):
        # Hold the pointing of each step's midpoint: a fine staircase of the continuous sweep.
        link.set(tx_point_y=SPEED * (link.time + fine / 2 - closest))
        link.step(fine)
    link.step(camera_start - link.time)
    best = 0.0
    for _ in range(81 * 20):
        spot_x, spot_y, power = link.get_reals(["spot_x", "spot_y", "sensor_power"])
        camera.set(sensor_power=power, spot_x=spot_x, spot_y=spot_y)
        link.step(fine)
        camera.step(fine)
        best = max(best, camera.get("snr"))
    assert camera.get("windows") == 81
    return camera, best


def test_beam_detected_inside_rd_and_missed_outside(slave):
    rd = rd_from_cli(SPEED)
    assert sweep(slave, 0.9 * rd)[0].get("detected")
    assert not sweep(slave, 1.1 * rd)[0].get("detected")
    # At R_d itself the best window, centred on the closest approach, sits on the threshold.
    assert sweep(slave, rd)[1] == pytest.approx(40.0, rel=0.005)


def test_detection_time_is_the_end_of_the_window(slave):
    camera, _ = sweep(slave, 0.5 * rd_from_cli(SPEED))
    t = camera.get("detection_time")
    windows = (t - camera.start_time) / camera.get("integration_time")
    assert windows == pytest.approx(round(windows), abs=1e-6)


class Theory:
    """The detector's expected numbers, computed here from the camera's parameters."""

    def __init__(self, camera):
        g = camera.get
        self.qe, self.t = g("quantum_efficiency"), g("integration_time")
        self.n = g("roi_size")
        self.p = g("pixel_scale")
        self.sigma_psf = g("psf_fwhm") / (2 * math.sqrt(2 * math.log(2)))
        self.photon = PLANCK * C / g("wavelength")
        self.v = self.t * (g("read_noise") ** 2 * g("frame_rate") + g("stray_rate") * self.qe + g("dark_current"))
        self.noise = self.n**2 * self.v
        self.enclosed = math.erf(self.n * self.p / 2 / (math.sqrt(2) * self.sigma_psf)) ** 2

    def threshold_electrons(self, snr):
        k2 = snr * snr
        return 0.5 * (k2 + math.sqrt(k2 * k2 + 4 * k2 * self.noise))

    def power_for_electrons(self, electrons):
        return electrons / (self.qe * self.enclosed) * self.photon / self.t

    def centroid_sigma(self, electrons):
        n2 = self.n**2
        var = electrons * (self.sigma_psf**2 + self.p**2 / 12) + self.v * n2 * (n2 - 1) * self.p**2 / 12
        return math.sqrt(var) / electrons


def windows(camera, power, spot, count):
    camera.set(sensor_power=power, spot_x=spot[0], spot_y=spot[1])
    t = camera.get("integration_time")
    out = []
    for _ in range(count):
        camera.step(t)
        out.append(camera.get_reals(["snr", "signal_e", "centroid_x", "centroid_y"]))
    return np.array(out)


def test_sampled_detection_probability_matches_theory(slave):
    camera = slave("AcquisitionCamera", noise_model=1, seed=2)
    th = Theory(camera)
    s_thr = th.threshold_electrons(40.0)
    electrons = s_thr + 0.5 * math.sqrt(s_thr + th.noise)
    centre = [0.5 * th.p, 0.5 * th.p]  # a pixel centre: the ROI is centred on the spot
    w = windows(camera, th.power_for_electrons(electrons), centre, 3000)
    expected = 0.5 * math.erfc(-0.5 / math.sqrt(2))  # Phi(0.5)
    assert np.mean(w[:, 0] > 40.0) == pytest.approx(expected, abs=0.035)
    assert np.mean(w[:, 1]) == pytest.approx(electrons, rel=0.005)


@pytest.mark.parametrize("noise_model", [0, 1])
def test_centroid_scatter_matches_theory_and_stays_below_a_third_of_a_pixel(slave, noise_model):
    camera = slave("AcquisitionCamera", noise_model=noise_model, snr_threshold=1e9, seed=3)
    th = Theory(camera)
    electrons = th.threshold_electrons(40.0)
    centre = [0.5 * th.p, -1.5 * th.p]
    w = windows(camera, th.power_for_electrons(electrons), centre, 3000)
    sigma = th.centroid_sigma(electrons)
    for axis, truth in [(2, centre[0]), (3, centre[1])]:
        assert np.mean(w[:, axis]) == pytest.approx(truth, abs=4 * sigma / math.sqrt(3000))
        assert np.std(w[:, axis]) == pytest.approx(sigma, rel=0.08)
    assert sigma < th.p / 3


def test_nothing_outside_the_field_of_view_is_seen(slave):
    camera = slave("AcquisitionCamera")
    w = windows(camera, 1e-9, [150 * URAD, 150 * URAD], 3)
    assert np.all(w[:, 0] == 0.0) and not camera.get("detected")
