"""The paper's analytical acquisition models, in SI units (rad, rad/s, s).

Symbols as the paper's: D_t the track width, R_d the radius of detection, sigma_n the RMS
jitter per axis, sigma_uc the pointing uncertainty per axis, F the confidence factor of the scan
region R_uc = F sigma_uc, gamma the scan speed, N the number of track pairs. The functions take
scalars or NumPy arrays (broadcast). ``analyse`` evaluates the whole model for one
configuration, as ``lisa-acq analytic`` prints it.
"""

import json

import numpy as np

from . import _native
from ._files import fmu_path

#: P_lim, the failure probability the paper designs every track width for (2 sigma, 4.55 %).
DESIGN_P_FAIL = _native.DESIGN_P_FAIL
#: N, the track pairs of the paper's design (Eq. P_tot).
DESIGN_PAIRS = _native.DESIGN_PAIRS
#: sigma_uc, the pointing uncertainty per axis [rad] (14.5 urad), the IfpMirror FMU's default.
SIGMA_UC = _native.SIGMA_UC
#: F, the scan region's confidence factor (3.44), the IfpMirror FMU's default.
CONFIDENCE = _native.CONFIDENCE
#: sigma_n of the paper's controllers [rad]: "low" (50 mHz, 0.7 urad) and "mid" (250 mHz, 1.4 urad).
PAPER_SIGMA_N = dict(zip(("low", "mid"), _native.PAPER_SIGMA_N))


def _broadcast(f, *args):
    out = np.vectorize(f, otypes=[float])(*args)
    return float(out) if out.ndim == 0 else out


def p_fail_two_track(track_width, rd, sigma_n):
    """Eq. P_fail, the two-track model:
    P_fail = 1/(2 D_t) int_0^{D_t/2} erfc((R_d - x)/(sqrt2 sigma_n)) erfc((x - D_t + R_d)/(sqrt2 sigma_n)) dx."""
    return _broadcast(_native.p_fail_two_track, track_width, rd, sigma_n)


def p_fail(track_width, rd, sigma_n, pairs=DESIGN_PAIRS):
    """Eq. P_tot, N pairs of tracks: P_fail = 2/D_t int_0^{D_t/2} prod_k P_k(x) dx, with
    P_k(x) = 1/2 [erfc((x + R_d - k D_t)/(sqrt2 sigma_n)) + erfc((R_d + k D_t - x)/(sqrt2 sigma_n))],
    k = -N+1 .. N."""
    return _broadcast(_native.p_fail, track_width, rd, sigma_n, pairs)


def track_width(rd, sigma_n, p_fail=DESIGN_P_FAIL, pairs=DESIGN_PAIRS):
    """The track width D_t [rad] at which Eq. P_tot gives ``p_fail`` (the paper's design rule at
    the default 4.55 %); NaN where no width does."""

    def one(rd, sigma_n, p, pairs):
        d = _native.track_width_for(p, rd, sigma_n, int(pairs))
        return np.nan if d is None else d

    return _broadcast(one, rd, sigma_n, p_fail, pairs)


def single_scan_time(track_width, speed, sigma_uc=SIGMA_UC):
    """T_1s = 2 pi sigma_uc^2 / (D_t gamma): the mean search time of one scan for a receiver drawn
    from the Rayleigh distribution [s]."""
    return _broadcast(_native.single_scan_time, sigma_uc, track_width, speed)


def scan_region_time(track_width, speed, sigma_uc=SIGMA_UC, confidence=CONFIDENCE):
    """T_uc = pi R_uc^2 / (D_t gamma), R_uc = F sigma_uc: the duration of one full scan [s]."""
    return _broadcast(lambda d, g, s, f: _native.scan_region_time(f * s, d, g), track_width, speed, sigma_uc, confidence)


def multi_scan_time(single_scan_time, p_fail, confidence=CONFIDENCE):
    """Eq. multi_scan: T_ms = T_1s (1 + F^2/2 P_fail/(1 - P_fail)), the mean search time when
    failed scans are repeated [s]."""
    return _broadcast(_native.multi_scan_time, single_scan_time, confidence, p_fail)


def optimum(rd, sigma_n, speed, sigma_uc=SIGMA_UC, confidence=CONFIDENCE, pairs=DESIGN_PAIRS):
    """The track width that minimises T_ms (Eq. multi_scan with Eq. P_tot): (D_t [rad], P_fail,
    T_ms [s])."""
    return _native.optimum(rd, sigma_n, sigma_uc, speed, confidence, pairs)


def gamma_minus(rd, tau_half):
    """gamma_- = 2 R_d / tau_1/2 (Eq. gamma_low): below it, integration windows decorrelate [rad/s]."""
    return _broadcast(_native.gamma_minus, rd, tau_half)


def gamma_plus(tau_0, sigma_uc=SIGMA_UC):
    """gamma_+ = 2 pi sqrt(pi/2) sigma_uc / tau_0 (Eq. gamma_high): above it, the jitter stays
    correlated from one revolution to the next [rad/s]."""
    return _broadcast(_native.gamma_plus, sigma_uc, tau_0)


def regime(speed, gamma_minus, gamma_plus):
    """The regime of the paper's Table 1: 1 below gamma_-, 2 between, 3 above gamma_+."""
    return int(_native.regime(speed, gamma_minus, gamma_plus))


def parallel_search_time(arms, single_scan_time):
    """T_nps = H(n) T_1s (Eq. 3parallel): the mean time until all of n arms scanned in parallel
    have found their receivers [s]."""
    return _broadcast(_native.parallel_search_time, arms, single_scan_time)


def radius_of_detection(speed, window_path=1e-6):
    """R_d [rad] of the AcquisitionCamera and FarFieldLink defaults at scan speed gamma [rad/s], a
    camera window spanning ``window_path`` [rad] of the scan (Fig. 3: gamma t_int = 1 urad)."""
    return _broadcast(lambda g, w: _native.radius_of_detection(g, w), speed, window_path)


def analyse(
    controller="low",
    speed=6e-6,
    *,
    sigma_n=None,
    track_width=None,
    rd=None,
    sigma_uc=SIGMA_UC,
    confidence=CONFIDENCE,
    arms=3,
):
    """The analytical model for one configuration, the numbers ``lisa-acq analytic`` prints: R_d
    (the camera's at gamma unless given), sigma_n (the paper's for the controller unless given),
    D_t (the design width unless given), P_fail two-track and N = 3, T_1s, T_uc, T_ms and its
    optimum (D_t, P_fail, T_ms), the critical speeds with our jitter's correlation widths
    ("regime") and the paper's ("paper_regime"), T_light, T_const = 3 T_light + 2 T_rd,
    T_1arm and T_narm for ``arms`` arms in parallel. A dict, in SI units."""
    return json.loads(
        _native.analyse(
            controller,
            speed,
            fmu_path("AttitudeControl"),
            sigma_n=sigma_n,
            track_width=track_width,
            rd=rd,
            sigma_uc=sigma_uc,
            confidence=confidence,
            arms=arms,
        )
    )
