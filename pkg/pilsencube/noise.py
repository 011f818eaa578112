"""Noise budgets of the detector channels: the thesis's (eq. 4.3-4.11, appendix D.1) and a corrected one.

Every term is an rms voltage at the preamplifier's input (across the photodiode's load R_in, or the
thermopile's terminals). The thesis's convention is reproduced exactly, including what the book's
errata lists: it adds NEP * sqrt(BW) (watts) to squared volts, treats the amplifier's bias current as
rms noise, integrates densities over the -3 dB bandwidth, omits shot noise and the ADC, and credits
16-sample averaging with halving the noise.
"""
import numpy as np

from . import detectors as det
from . import thesis_data as td
from .constants import ZERO_CELSIUS_K
from .electronics import NOISE_TERMS as TERMS
from .electronics import THESIS_ELECTRONICS
from .geometry import as_float_array

#: The thesis's Boltzmann constant (scripts D.1 use 1.3806e-23; eq. 4.7 quotes 1.3806488e-23).
K_THESIS = 1.3806e-23


def _resolve(detector):
    if isinstance(detector, det.Detector):
        for key, d in det.DETECTORS.items():
            if d is detector:
                return key
        raise ValueError(f"unknown detector {detector.name!r}")
    key = str(detector).lower()
    if key not in det.DETECTORS:
        raise ValueError(f"detector must be EPD, BPW, TPS or a Detector, got {detector!r}")
    return key


def thesis_epd_two_impedance_V2(bandwidth_hz=td.BW_PHOTODIODE_HZ):
    """Eq. (4.11) as scripts D.1.2-3 evaluate it: the largest of 4 x 4 cases (surface 5-65 deg C with its
    R_sh, interior 278-338 K), V^2.

    Parameters
    ----------
    bandwidth_hz : float, optional
        Bandwidth the densities are integrated over, Hz (default: eq. (4.2)'s 83 721 Hz).

    Returns
    -------
    float
        The squared thermal noise voltage of R_sh in parallel with R_in, V^2.

    References
    ----------
    Karel 2013, eq. (4.11) and scripts D.1.2-D.1.3.

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{pc.noise.thesis_epd_two_impedance_V2() ** 0.5 * 1e6:.2f} uV rms"
    '12.50 uV rms'
    """
    tk = td.EPD_RSH_TEMPERATURE_C + ZERO_CELSIUS_K
    t_in = (258.0 + 20.0 * np.arange(1, 5))[:, None]
    rsh, rin = td.EPD_RSH_OHM, td.R_IN_EPD_OHM
    uth2 = 4 * K_THESIS * bandwidth_hz * (tk / rsh + t_in / rin) / (1 / rsh + 1 / rin) ** 2
    return float(uth2.max())


def _thesis_budget(key, method, source_resistance_ohm):
    bw = td.BW_TPS_HZ if key == "tps" else td.GBW_HZ / (1 + td.R2_OHM / td.R1_PHOTODIODE_OHM)
    amp_v2 = (td.AMP_VOLTAGE_V_RTHZ * np.sqrt(bw)) ** 2
    terms = dict.fromkeys(TERMS, 0.0)
    if key == "tps":
        terms["amplifier_current"] = td.AMP_CURRENT_TPS_A * source_resistance_ohm
        terms["detector"] = det.TPS230.datasheet["noise_V_rtHz"] * np.sqrt(bw)
    elif key == "bpw":
        terms["amplifier_current"] = td.AMP_CURRENT_A * td.R_IN_BPW_OHM
        terms["thermal"] = np.sqrt(4 * K_THESIS * td.NOISE_TEMPERATURE_K * bw * td.R_IN_BPW_OHM)
        # W added to V^2: eq. 4.6 as printed.
        terms["detector"] = np.sqrt(det.BPW21.datasheet["nep_W_rtHz"] * np.sqrt(bw))
    else:
        rp = np.max(td.R_IN_EPD_OHM * td.EPD_RSH_OHM / (td.R_IN_EPD_OHM + td.EPD_RSH_OHM))
        terms["amplifier_current"] = td.AMP_CURRENT_A * rp
        if method == "two_impedances":
            terms["thermal"] = np.sqrt(thesis_epd_two_impedance_V2(bw))
        elif method == "nep":
            terms["detector"] = np.sqrt(det.EPD365.datasheet["nep_W_rtHz"] * np.sqrt(bw))
        else:
            raise ValueError(f"method must be 'nep' or 'two_impedances', got {method!r}")
    terms["amplifier_voltage"] = np.sqrt(amp_v2)
    terms["total"] = float(np.sqrt(sum(terms[t] ** 2 for t in TERMS)))
    terms["bandwidth_hz"] = bw
    # Sec. 4.1: averaging 16 samples "reduces the noise power four times", i.e. halves the voltage.
    terms["averaged"] = terms["total"] / 2
    return terms


def noise_budget(detector, current_A=0.0, convention="corrected", *, electronics=THESIS_ELECTRONICS,
                 temperature_K=None, samples=None, dither=None, method="two_impedances",
                 source_resistance_ohm=td.TPS_SCRIPT_CASES["0"][0]):
    """Each noise term as an rms voltage at the preamplifier's input, V.

    Parameters
    ----------
    detector : {"EPD", "BPW", "TPS"} or Detector
        The channel's detector (any case), or one of :data:`pilsencube.detectors.DETECTORS`' detectors.
    current_A : array_like
        Photocurrent (shot noise); ignored for the TPS.
    convention : {"thesis", "corrected"}
        ``"thesis"``: eq. (4.6)/(4.11) and scripts D.1 as printed, the thesis's parameters (70 deg C
        worst case, bandwidth BW); ``current_A``, ``electronics`` and ``temperature_K`` are ignored.
        ``"corrected"``: densities integrated over the noise-equivalent bandwidth pi/2 * BW; the
        amplifier's current noise sqrt(2 q I_b) (not I_b itself); Johnson noise of R_in || R_sh (or of
        the thermopile's R_TP); shot noise 2qI; NEP as optical power (x responsivity x R); the ADC's
        quantisation referred to the input, LSB / sqrt(12) / G; and 16-sample averaging, which without
        dither reduces only the analog part.
    electronics : Electronics
        The channel (gain, bandwidth, load), corrected convention only.
    temperature_K : float, optional
        Noise temperature, corrected convention (default: the electronics' temperature).
    samples, dither : optional
        Averaging (default: the ADC's 16 samples) and dither (default: the electronics' setting).
    method : {"two_impedances", "nep"}
        Thesis convention, EPD only: eq. (4.11) or the NEP term.
    source_resistance_ohm : float
        Thesis convention, TPS only: the resistance scripts D.1.7-8 multiply the current by (the NTC
        thermistor's at the object temperature: 163.9 kOhm for 15 deg C, 968.2 kOhm for -20 deg C).

    Returns
    -------
    dict
        ``amplifier_voltage``, ``amplifier_current``, ``thermal``, ``shot``, ``detector``,
        ``adc_quantization`` and ``total`` (the noise of one averaged reading: the thesis's root sum of
        squares, or the corrected one after averaging), V rms; plus ``averaged`` (thesis: total / 2)
        or ``analog``, ``single_sample`` (corrected), and the bandwidth used, Hz (``bandwidth_hz``,
        thesis; ``noise_bandwidth_hz``, corrected). The terms are floats, or arrays of the shape of
        ``current_A`` where they depend on it.

    Raises
    ------
    ValueError
        If ``detector`` is not EPD, BPW, TPS or one of :data:`pilsencube.detectors.DETECTORS`' detectors,
        ``convention`` or ``method`` is not one of its values, or (corrected) ``current_A`` is not finite
        or exceeds 1 A in magnitude.

    References
    ----------
    Karel 2013, eq. (4.3)-(4.11), sec. 4.1 and appendix D.1 (the thesis convention); the book's errata
    for the corrections.

    Examples
    --------
    Eq. (4.8)'s BPW budget as the thesis computes it, then the corrected budget of the same channel in
    Table C.1's albedo current at 0 deg:

    >>> import pilsencube as pc
    >>> thesis = pc.noise.noise_budget("BPW", convention="thesis")
    >>> f"{thesis['total'] * 1e6:.2f} uV, averaged {thesis['averaged'] * 1e6:.2f} uV"
    '7.21 uV, averaged 3.61 uV'
    >>> corrected = pc.noise.noise_budget("BPW", 0.266e-3)
    >>> f"ADC {corrected['adc_quantization'] * 1e6:.1f} uV, total {corrected['total'] * 1e6:.1f} uV"
    'ADC 41.0 uV, total 32.0 uV'
    """
    key = _resolve(detector)
    if convention == "thesis":
        return _thesis_budget(key, method, source_resistance_ohm)
    if convention != "corrected":
        raise ValueError(f"convention must be 'thesis' or 'corrected', got {convention!r}")
    current = as_float_array(current_A, "current_A")
    if not np.all(np.isfinite(current)) or np.any(np.abs(current) > 1.0):
        raise ValueError("current_A must be finite and within +-1 A (a photodiode gives uA to mA)")
    return electronics.noise_terms(key, current_A, temperature_K=temperature_K, samples=samples, dither=dither)


def snr_db(signal_V, noise_V):
    """20 log10(signal / noise); -inf where the signal is 0.

    Parameters
    ----------
    signal_V, noise_V : float or array_like
        Signal and rms noise, V (or any one unit). Broadcast.

    Returns
    -------
    ndarray
        Signal-to-noise ratio, dB.

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.noise.snr_db([1.0, 0.0], 1e-3).tolist()
    [60.0, -inf]
    """
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(np.asarray(signal_V, dtype=float) / np.asarray(noise_V, dtype=float))


def thesis_snr_db(signal_V, total_noise_V):
    """Eq. (4.10): 20 log10(U_sig / (U_n / 2)), the /2 for 16-sample averaging.

    Parameters
    ----------
    signal_V : float or array_like
        Signal U_sig, V.
    total_noise_V : float or array_like
        The budget's total U_n before averaging, V rms. Broadcast.

    Returns
    -------
    ndarray
        Signal-to-noise ratio, dB.

    References
    ----------
    Karel 2013, eq. (4.9)-(4.10): 0.5852 V over 7.21 uV gives 104.2 dB.

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{float(pc.noise.thesis_snr_db(0.5852, 7.21e-6)):.1f} dB"
    '104.2 dB'
    """
    return snr_db(signal_V, np.asarray(total_noise_V) / 2)


#: Table C.2's columns: the Table C.1 column, the load R_in (Ohm) and the thesis's EPD method of each.
C2_COLUMNS = {
    # column -> (Table C.1 column, load, thesis EPD method)
    "EPD albedo 2imp": (("EPD", "albedo"), td.R_IN_EPD_OHM, "two_impedances"),
    "EPD albedo NEP": (("EPD", "albedo"), td.R_IN_EPD_OHM, "nep"),
    "EPD sun 2imp": (("EPD", "sun"), td.R_IN_EPD_OHM, "two_impedances"),
    "EPD sun NEP": (("EPD", "sun"), td.R_IN_EPD_OHM, "nep"),
    "BPW albedo": (("BPW", "albedo"), td.R_IN_BPW_OHM, "two_impedances"),
    "BPW sun": (("BPW", "sun"), td.R_IN_BPW_OHM, "two_impedances"),
}


def table_c2_snr_db():
    """Table C.2 recomputed: scripts D.1.1-6 on Table C.1's currents (0-85 deg), dB, per column.

    Returns
    -------
    dict of str to ndarray, shape (18,)
        SNR at 0, 5, ..., 85 deg, dB, for each column of :data:`C2_COLUMNS` (the keys of
        :data:`pilsencube.thesis_data.C2_SNR_DB`).

    References
    ----------
    Karel 2013, Table C.2, scripts D.1.1-D.1.6, eq. (4.10).

    Examples
    --------
    >>> import pilsencube as pc
    >>> table = pc.noise.table_c2_snr_db()
    >>> table["BPW albedo"].shape, f"{table['BPW albedo'][0]:.1f} dB"
    ((18,), '104.2 dB')
    """
    out = {}
    for column, ((name, source), load, method) in C2_COLUMNS.items():
        budget = noise_budget(name, convention="thesis", method=method)
        current = td.C1_CURRENT_A[(name, source)][:18]
        out[column] = thesis_snr_db(current * load, budget["total"])
    return out


def angle_uncertainty_deg(angle_deg, reading, sigma):
    """sigma_theta = sigma_reading / abs(d reading / d theta) on a grid of angles, deg.

    Parameters
    ----------
    angle_deg : ndarray, shape (K,)
        Increasing angles, deg.
    reading : ndarray, shape (..., K)
        The reading (any unit) at each angle.
    sigma : array_like, broadcast to ``reading``
        Its rms noise, same unit.

    Returns
    -------
    ndarray, the broadcast shape of ``reading`` and ``sigma``
        deg; infinite where the reading does not change with angle.

    Examples
    --------
    A cosine reading with 1 % noise: the angle is poorly known near normal incidence.

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> angle = np.arange(0.0, 91.0, 5.0)
    >>> sigma = pc.noise.angle_uncertainty_deg(angle, np.cos(np.radians(angle)), 0.01)
    >>> np.round(sigma[[0, 6, 12]], 2).tolist()  # at 0, 30 and 60 deg
    [13.14, 1.15, 0.66]
    """
    slope = np.gradient(np.asarray(reading, dtype=float), np.asarray(angle_deg, dtype=float), axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(sigma) / np.abs(slope)


def _clipped_input_V(channel, adc, signal, temperature_K):
    """What the ADC can report of a signal, referred back to the preamp input (saturation included)."""
    v = np.clip(channel.adc_voltage_V(signal, temperature_K), 0.0, adc.reference_V)
    return (v - channel.preamp.offset_V) / channel.preamp.gain


def photodiode_angle_uncertainty_deg(angle_deg, current_A, detector, convention="corrected",
                                     electronics=THESIS_ELECTRONICS, method="two_impedances"):
    """Angular uncertainty of one photodiode reading, sigma / abs(d reading / d theta), deg.

    Parameters
    ----------
    angle_deg, current_A : ndarray, shape (K,)
        The current against angle (a Table C.1 column or the physical model's).
    detector : {"EPD", "BPW"}
        The photodiode (any case).
    convention : {"thesis", "corrected"}
        ``"thesis"``: reading I * R_in (linear), noise U_n / 2 of eq. (4.10). ``"corrected"``: the
        reading the ``electronics`` deliver (diode clamp, ADC range) and the corrected budget's total.
    electronics : Electronics
        The channel, corrected convention only.
    method : {"two_impedances", "nep"}
        Thesis convention, EPD only (see :func:`noise_budget`).

    Returns
    -------
    ndarray, shape (K,)
        deg; infinite where the reading does not change with angle (e.g. a saturated channel).

    Raises
    ------
    ValueError
        If ``detector`` is the TPS (use :func:`tps_angle_uncertainty_deg`) or not a known detector.

    References
    ----------
    Karel 2013, sec. 4.2 (the noise's meaning for the angle) and Table C.1.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> td = pc.thesis_data
    >>> sigma = pc.noise.photodiode_angle_uncertainty_deg(td.C1_ANGLE_DEG, td.C1_CURRENT_A["EPD", "sun"], "EPD",
    ...                                                   convention="thesis")
    >>> sigma.shape, f"{sigma[8]:.4f} deg at {td.C1_ANGLE_DEG[8]:.0f} deg"
    ((19,), '0.0012 deg at 40 deg')
    """
    key = _resolve(detector)
    if key == "tps":
        raise ValueError("detector must be a photodiode; use tps_angle_uncertainty_deg")
    current = np.asarray(current_A, dtype=float)
    if convention == "thesis":
        load = td.R_IN_EPD_OHM if key == "epd" else td.R_IN_BPW_OHM
        return angle_uncertainty_deg(angle_deg, current * load,
                                     noise_budget(key, convention="thesis", method=method)["averaged"])
    channel = electronics.channel(key)
    reading = _clipped_input_V(channel, electronics.adc, current, electronics.temperature_K)
    return angle_uncertainty_deg(angle_deg, reading, noise_budget(key, current, electronics=electronics)["total"])


def tps_angle_uncertainty_deg(angle_deg, apparent_C, convention="corrected", electronics=THESIS_ELECTRONICS):
    """Angular uncertainty of the TPS reading against the Earth, deg.

    Parameters
    ----------
    angle_deg : ndarray, shape (K,)
        Increasing angles between the face normal and nadir, deg.
    apparent_C : ndarray, shape (K,)
        The apparent temperature at each angle, deg C (e.g. :func:`pilsencube.detectors.script_d4_curve_C`).
    convention : {"thesis", "corrected"}
        ``"thesis"``: the output on the datasheet-calibrated curve at the apparent temperature, noise
        8.3 uV / 2 (scripts D.1.7, eq. 4.10). ``"corrected"``: what the ``electronics`` deliver of the
        output (a single-supply ADC cannot read the negative outputs of a scene colder than the sensor)
        and the corrected budget's total.
    electronics : Electronics
        The channel, corrected convention only.

    Returns
    -------
    ndarray, shape (K,)
        deg; infinite where the reading does not change with angle (or cannot be read at all).

    References
    ----------
    Karel 2013, sec. 4.2 and scripts D.1.7-D.1.8.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> angle, apparent = pc.detectors.script_d4_curve_C()
    >>> sigma = pc.noise.tps_angle_uncertainty_deg(angle[:91], apparent[:91], convention="thesis")
    >>> np.round(sigma[[5, 35, 60]], 2).tolist()  # at 5, 35 and 60 deg
    [1.89, 0.12, 0.44]
    >>> bool(np.all(np.isinf(pc.noise.tps_angle_uncertainty_deg(angle[:91], apparent[:91]))))
    True
    """
    output = det.tps_output_for_temperature_V(apparent_C)
    if convention == "thesis":
        return angle_uncertainty_deg(angle_deg, output, noise_budget("tps", convention="thesis")["averaged"])
    reading = _clipped_input_V(electronics.tps, electronics.adc, output, electronics.temperature_K)
    return angle_uncertainty_deg(angle_deg, reading, noise_budget("tps", electronics=electronics)["total"])
