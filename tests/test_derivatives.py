"""FMI 2.0 input and output derivatives, as fmpy calls them: each FMU does what its
canInterpolateInputs and maxOutputDerivativeOrder declare and refuses the rest, the derivatives
it gives are the derivatives of its outputs, and the inputs it interpolates move as they say."""

import math

import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException

from conftest import MODELS, Slave, fmu_path
from test_step_size import EVENTS, run


def continuous_reals(md, causality):
    return [v for v in md.modelVariables if v.type == "Real" and v.causality == causality and v.variability == "continuous"]


def refused(s, call, *args):
    """The call fails, as an fmi2Error leaves the instance: in the error state, until reset."""
    with pytest.raises(FMICallException):
        call(*args)
    s.reset()


@pytest.mark.parametrize("model", MODELS)
def test_the_declared_capabilities_are_what_the_fmu_does(model, slave):
    md = read_model_description(str(fmu_path(model)))
    cs = md.coSimulation
    s = slave(model)
    inputs, outputs = continuous_reals(md, "input"), continuous_reals(md, "output")
    assert inputs or not cs.canInterpolateInputs
    if cs.canInterpolateInputs:
        for bad in [([inputs[0].valueReference], [0], [1.0]), ([inputs[0].valueReference], [1], [math.nan])] + [
                ([v.valueReference], [1], [1.0]) for v in outputs[:1]]:
            refused(s, s.fmu.setRealInputDerivatives, *bad)
        s.fmu.setRealInputDerivatives([v.valueReference for v in inputs], [1] * len(inputs), [0.0] * len(inputs))
        s.fmu.setRealInputDerivatives([inputs[0].valueReference], [2], [0.0])  # higher orders are accepted
    elif inputs:
        refused(s, s.fmu.setRealInputDerivatives, [inputs[0].valueReference], [1], [0.0])
    s.step(0.001)
    if cs.maxOutputDerivativeOrder >= 1:
        values = s.fmu.getRealOutputDerivatives([v.valueReference for v in outputs], [1] * len(outputs))
        assert all(math.isfinite(x) for x in values)
        refused(s, s.fmu.getRealOutputDerivatives, [outputs[0].valueReference], [cs.maxOutputDerivativeOrder + 1])
    elif outputs:
        refused(s, s.fmu.getRealOutputDerivatives, [outputs[0].valueReference], [1])


def test_the_mirror_gives_the_rate_of_its_pointing():
    mirror = Slave("IfpMirror", mirror_jitter_rms=0.0)
    try:
        names = ["point_x", "point_y", "scan_radius_now", "point_time"]
        mirror.step(7.3)
        before = mirror.get_reals(names)
        rates = mirror.fmu.getRealOutputDerivatives([mirror.vr[n] for n in names], [1] * len(names))
        h = 1e-6
        mirror.step(h)
        after = mirror.get_reals(names)
        for name, b, a, r in zip(names, before, after, rates):
            assert (a - b) / h == pytest.approx(r, rel=1e-4, abs=1e-12), name
        speed = mirror.get("scan_speed")
        assert math.hypot(rates[0], rates[1]) == pytest.approx(speed, rel=1e-12)
    finally:
        mirror.close()


def test_the_link_follows_the_pointing_it_is_told_of_and_gives_the_slope_of_the_power():
    """With the light-time delay the received beam left the transmitter a light time ago: with the
    pointing's rate the link knows where it pointed at every instant of each step, held it knows
    only the communication points."""
    rate = 40e-6  # rad/s, the beam sweeping past the receiver
    tx = lambda t: -10e-6 + rate * t
    end = None

    def received(with_rate, h):
        link = Slave("FarFieldLink", rx_dir_x=0.0, rx_dir_y=0.0)
        light_time = link.get("light_time")
        # Until the beam emitted at 0.2 s arrives, on the same grid point for every step.
        steps = math.ceil((light_time + 0.2) / 0.25) * round(0.25 / h)
        for k in range(steps):
            t = k * h
            link.set(tx_point_x=tx(t), tx_point_time=t)
            if with_rate:
                link.fmu.setRealInputDerivatives([link.vr["tx_point_x"]], [1], [rate])
            link.step(h)
        power = link.get("sensor_power")
        slope = link.fmu.getRealOutputDerivatives([link.vr["sensor_power"]], [1])[0]
        emitted = tx(link.time - light_time)
        link.close()
        return power, slope, emitted

    exact, _, _ = received(True, 0.001)
    coarse_rate, slope, emitted = received(True, 0.25)
    coarse_held, held_slope, _ = received(False, 0.25)
    # The same at a fine and a coarse step with rates; held, the coarse step sees an older beam.
    assert coarse_rate == pytest.approx(exact, rel=1e-9)
    assert abs(coarse_held - exact) > 1e-3 * exact
    assert held_slope == 0
    # The slope of the power along the path it knows, against probing the far field itself.
    probe = Slave("FarFieldLink", rx_dir_x=0.0, rx_dir_y=0.0, propagation_delay=False)
    try:
        d = 1e-3
        at = []
        for x in (emitted - rate * d, emitted + rate * d):
            probe.set(tx_point_x=x)
            at.append(probe.get("sensor_power"))
        assert slope == pytest.approx((at[1] - at[0]) / (2 * d), rel=1e-3)
        assert slope != 0
    finally:
        probe.close()


def test_the_camera_integrates_a_ramp_it_is_told_of():
    """One window of a power rising from P0 at slope P0 / t_int: 1.5 times the energy of P0 held."""
    signal = {}
    for with_rate in (False, True):
        camera = Slave("AcquisitionCamera")
        try:
            t_int = camera.get("integration_time")
            p0 = 1e-13
            camera.set(sensor_power=p0)
            if with_rate:
                camera.fmu.setRealInputDerivatives([camera.vr["sensor_power"]], [1], [p0 / t_int])
            camera.step(t_int)
            signal[with_rate] = camera.get("signal_e")
        finally:
            camera.close()
    assert signal[False] > 0
    assert signal[True] == pytest.approx(1.5 * signal[False], rel=1e-12)


def test_our_master_passes_them_on_request_and_the_arm_closes_as_at_the_fine_step(tmp_path):
    """`--input-derivatives`: the mirror's motion reaches the link and the link's power slope the
    camera, so at 20 ms (eight times the camera's max_step) the receiver is hit no farther from
    where it is at 2.5 ms than with held inputs; every phase stays within three steps."""
    fine, _ = run(tmp_path, 0.0025, "--input-derivatives")
    coarse, said = run(tmp_path, 0.02, "--input-derivatives")
    held, _ = run(tmp_path, 0.02)
    run(tmp_path, 0.0025)
    # The traces (every output, every second) differ where the beam's motion within a step shows.
    with_rates, without = (tmp_path / f"t0.0025{o}.csv" for o in ["--input-derivatives", ""])
    assert with_rates.read_text() != without.read_text(), "the derivatives changed nothing: were they passed?"
    assert "longer than max_step" in said
    assert all(coarse[e] is not None for e in EVENTS), coarse
    assert abs(coarse["receiver_hit"] - fine["receiver_hit"]) <= abs(held["receiver_hit"] - fine["receiver_hit"])
    for e in EVENTS:
        assert abs(coarse[e] - fine[e]) <= 3 * 0.02 + 1e-9, (e, coarse, fine)
