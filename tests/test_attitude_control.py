"""AttitudeControl through fmpy: jitter RMS of both controllers, determinism, step-size
independence, reset replay and independence of the axes."""

import numpy as np
import pytest

URAD = 1e-6
# The paper's sigma_n per controller (section "Spacecraft control"); the FMU must come within 10 %.
PAPER_RMS = {0: 0.7 * URAD, 1: 1.4 * URAD}


def series(s, duration, h, names=("att_x", "att_y")):
    out = []
    for _ in range(int(round(duration / h))):
        s.step(h)
        out.append(s.get_reals(names))
    return np.array(out)


@pytest.mark.parametrize("controller", [0, 1])
def test_rms_matches_the_paper_within_ten_percent(slave, controller):
    s = slave("AttitudeControl", controller=controller, seed=11)
    att = series(s, 20000.0, 0.5)
    for axis in range(2):
        rms = att[:, axis].std()
        assert rms == pytest.approx(PAPER_RMS[controller], rel=0.10), (controller, axis, rms)


def test_axes_are_independent(slave):
    att = series(slave("AttitudeControl", controller=1, seed=5), 20000.0, 0.5)
    assert abs(np.corrcoef(att[:, 0], att[:, 1])[0, 1]) < 0.05


def test_same_seed_same_bits_other_seed_other_jitter(slave):
    a = series(slave("AttitudeControl", seed=21), 4000.0, 0.5)
    b = series(slave("AttitudeControl", seed=21), 4000.0, 0.5)
    c = series(slave("AttitudeControl", seed=22), 4000.0, 0.5)
    assert a.tobytes() == b.tobytes()
    # Neighbouring seeds give uncorrelated realisations (4000 s hold some 400 correlation times).
    assert abs(np.corrcoef(a[:, 0], c[:, 0])[0, 1]) < 0.15


def test_reset_replays_the_realisation(slave):
    s = slave("AttitudeControl", seed=3)
    first = series(s, 30.0, 0.1)
    s.reset(seed=3)
    assert series(s, 30.0, 0.1).tobytes() == first.tobytes()


def test_step_sequence_does_not_change_the_trajectory(slave):
    uniform = slave("AttitudeControl", seed=9)
    irregular = slave("AttitudeControl", seed=9)
    pattern = [0.003, 0.047, 0.25, 0.0075, 0.0425, 0.15, 1.5]  # sums to 2.0
    for _ in range(10):
        for h in pattern:
            irregular.step(h)
        for _ in range(20):
            uniform.step(0.1)
        assert irregular.time == pytest.approx(uniform.time, abs=1e-9)
        a, b = uniform.get_reals(["att_x", "rate_y"]), irregular.get_reals(["att_x", "rate_y"])
        assert a == pytest.approx(b, rel=1e-10, abs=1e-18)


def test_loop_figures_are_exposed(slave):
    low = slave("AttitudeControl", controller=0)
    assert low.get("crossover_frequency") == pytest.approx(0.035, abs=0.001)
    assert np.degrees(low.get("phase_margin")) == pytest.approx(53.5, abs=0.5)
    assert low.get("bandwidth") == pytest.approx(0.048, abs=0.002)


def test_custom_controller_equal_to_k_mid_gives_k_mid(slave):
    mid = series(slave("AttitudeControl", controller=1, seed=4), 20.0, 0.1)
    custom = slave(
        "AttitudeControl",
        controller=2,
        seed=4,
        k_num_3=0.0,
        k_num_2=1202.0,
        k_num_1=2651.0,
        k_num_0=1317.0,
    )
    assert series(custom, 20.0, 0.1).tobytes() == mid.tobytes()


def test_external_torque_moves_the_platform(slave):
    quiet = {"str_noise": 0.0, "torque_noise_asd": 0.0}
    s = slave("AttitudeControl", **quiet)
    s.set(torque_x=1e-3)  # 1 mN m on 1000 kg m^2
    s.step(1.0)
    assert s.get("att_x") == pytest.approx(0.5e-6, rel=0.1)
    assert s.get("att_y") == 0.0
