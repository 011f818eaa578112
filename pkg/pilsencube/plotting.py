"""Reusable figures for the book.

Panel functions draw on ``ax`` (a new figure if omitted) and return it; figure functions (the
book's multi-panel and computed figures, below the panels) build a figure sized for the book's
688-px column and return the :class:`matplotlib.figure.Figure`. Every axis label carries its unit.
"""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patheffects
from matplotlib.colors import LogNorm
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from . import detectors as det
from . import earth, evaluate, lut, noise, quantize
from . import thesis_data as td
from .constants import EARTH_TEMPERATURE_K, SUN_SOLID_ANGLE_SR, SUN_TEMPERATURE_K
from .electronics import THESIS_ELECTRONICS
from .geometry import FACE_NORMALS, azel_to_vector
from .noise import TERMS
from .reproduce import c1_physical_currents_A
from .scene import Scene, face_sweep, simulate
from .spectra import am0_spectrum, planck_radiance

#: The book's figure style: sized for its 688-px column (6.9 in at 100 dpi), no text under 9 pt.
BOOK_RC = {
    "figure.figsize": (6.9, 4.0), "figure.dpi": 100, "savefig.dpi": 100,
    "font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10, "xtick.labelsize": 9,
    "ytick.labelsize": 9, "legend.fontsize": 9, "legend.title_fontsize": 9, "figure.titlesize": 10,
}
#: Widest figure the book displays at its natural size, in.
BOOK_WIDTH_IN = 6.9
#: Smallest font the book's figures use, pt.
BOOK_MIN_FONT_PT = 9.0


def book_style(svg=True):
    """Apply the book's figure style (:data:`BOOK_RC`) and, in IPython, display figures as SVG.

    Parameters
    ----------
    svg : bool
        Ask IPython's inline backend for SVG output (vector figures, sharp at any zoom).

    Returns
    -------
    dict
        The rcParams that were set.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> with plt.rc_context():  # the style is undone on leaving the block
    ...     style = plotting.book_style(svg=False)
    ...     tick_pt = plt.rcParams["xtick.labelsize"]
    >>> style["figure.figsize"], tick_pt  # in, pt
    ((6.9, 4.0), 9.0)
    """
    plt.rcParams.update(BOOK_RC)
    if svg:
        try:
            from matplotlib_inline.backend_inline import set_matplotlib_formats
            set_matplotlib_formats("svg")
        except ImportError:  # no IPython: nothing displays inline anyway
            pass
    return dict(BOOK_RC)


COLORS = {"epd": "tab:purple", "bpw": "tab:green", "tps": "tab:red", "thesis": "k", "physical": "tab:blue"}


def _axes(ax, **subplot_kw):
    if ax is None:
        _, ax = plt.subplots(figsize=(BOOK_WIDTH_IN, 4), **subplot_kw)
    return ax


def blackbody_curves(ax=None, title=""):
    """Spectral exitance of the Sun's photosphere and of the Earth (thesis fig. A.1), log-log.

    Planck's law times pi at :data:`pilsencube.constants.SUN_TEMPERATURE_K` and
    :data:`pilsencube.constants.EARTH_TEMPERATURE_K`, 0.1-100 µm, in W m⁻² µm⁻¹.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        Wavelength (µm) against spectral exitance (W m⁻² µm⁻¹), both logarithmic.

    References
    ----------
    Karel 2013, appendix A.1 and fig. A.1.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> ax = plotting.blackbody_curves(title="Planck")
    >>> [line.get_label() for line in ax.get_lines()]
    ['Sun, 5772 K', 'Earth, 288 K']
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ax.set_title(title)
    lam = np.geomspace(0.1e-6, 100e-6, 800)
    for temperature, label in ((SUN_TEMPERATURE_K, "Sun"), (EARTH_TEMPERATURE_K, "Earth")):
        ax.loglog(lam * 1e6, np.pi * planck_radiance(lam, temperature) * 1e-6, label=f"{label}, {temperature:.0f} K")
    ax.set_xlabel("wavelength (µm)")
    ax.set_ylabel("spectral exitance (W m⁻² µm⁻¹)")
    ax.set_ylim(1e-2, 1e9)
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return ax


def am0_with_bands(ax=None, title=""):
    """The AM0 spectrum used by the package, a 5772 K blackbody at 1 AU, and each detector's relative response.

    The spectrum (W m⁻² nm⁻¹) over 0.2-20 µm on the left axis; each detector's spectral response,
    normalised to its peak, shaded on a second axis (dimensionless).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The spectrum's axes (its twin holds the responses).

    References
    ----------
    ASTM G173-03 (the AM0 spectrum); Karel 2013, ch. 2 and 3.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> ax = plotting.am0_with_bands()
    >>> len(ax.figure.axes), ax.get_ylabel()
    (2, 'spectral irradiance (W m⁻² nm⁻¹)')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ax.set_title(title)
    lam, e = am0_spectrum()
    keep = (lam > 0.2e-6) & (lam < 20e-6)
    ax.plot(lam[keep] * 1e6, e[keep] * 1e-9, color="0.3", lw=0.7, label="AM0 (ASTM G173 + blackbody tails)")
    ax.plot(lam[keep] * 1e6, planck_radiance(lam[keep], SUN_TEMPERATURE_K) * SUN_SOLID_ANGLE_SR * 1e-9,
            color="orange", ls="--", label="blackbody 5772 K at 1 AU")
    ax.set_xscale("log")
    ax.set_xlabel("wavelength (µm)")
    ax.set_ylabel("spectral irradiance (W m⁻² nm⁻¹)")
    twin = ax.twinx()
    for key, d in det.DETECTORS.items():
        r = d.spectral_response(lam[keep])
        twin.fill_between(lam[keep] * 1e6, r / r.max(), color=COLORS[key], alpha=0.25, label=d.name)
    twin.set_ylabel("relative response (dimensionless)")
    twin.set_ylim(0, 1.05)
    lines = ax.get_legend_handles_labels()
    fills = twin.get_legend_handles_labels()
    ax.legend(lines[0] + fills[0], lines[1] + fills[1], loc="upper right", fontsize=9)
    return ax


def spectral_responses(axes=None):
    """Three stacked panels: each detector's spectral response curve with the datasheet points it was built from.

    EPD-365 and BPW 21 responsivity (A/W) against wavelength (nm); the TPS 230's filter transmittance
    (dimensionless) against wavelength (µm).

    Parameters
    ----------
    axes : sequence of 3 matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of three stacked axes (then laid out tightly).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        The three axes: EPD-365, BPW 21, TPS 230.

    References
    ----------
    The EPD-365, BPW 21 and TPS 230 datasheets (Karel 2013, ch. 3 and appendix B).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> axes = plotting.spectral_responses()
    >>> [ax.get_ylabel() for ax in axes]
    ['responsivity (A/W)', 'responsivity (A/W)', 'filter transmittance (dimensionless)']
    >>> plt.close(axes[0].figure)
    """
    made = axes is None
    if made:
        _, axes = plt.subplots(3, 1, figsize=(BOOK_WIDTH_IN, 8.5))
    ranges = {"epd": (200e-9, 450e-9), "bpw": (300e-9, 1000e-9), "tps": (3e-6, 20e-6)}
    for ax, (key, d) in zip(axes, det.DETECTORS.items()):
        lam = np.linspace(*ranges[key], 600)
        scale = 1e6 if d.kind == "thermopile" else 1e9
        ax.plot(lam * scale, d.spectral_response(lam), color=COLORS[key])
        ax.set_title(d.name)
        ax.set_xlabel("wavelength (µm)" if d.kind == "thermopile" else "wavelength (nm)")
        ax.set_ylabel("filter transmittance (dimensionless)" if d.kind == "thermopile" else "responsivity (A/W)")
        ax.grid(alpha=0.3)
    sheet = det.EPD365.datasheet
    axes[0].plot(np.array(sheet["range_1pct_m"]) * 1e9, [0.01 * sheet["peak_A_W"]] * 2, "ko", ms=4, label="datasheet")
    axes[0].plot([sheet["peak_m"] * 1e9], [sheet["peak_A_W"]], "ko", ms=4)
    sheet = det.BPW21.datasheet
    axes[1].plot(np.array(sheet["range_10pct_m"]) * 1e9, [0.1 * sheet["peak_A_W"]] * 2, "ko", ms=4, label="datasheet")
    axes[1].plot([sheet["peak_m"] * 1e9], [sheet["peak_A_W"]], "ko", ms=4)
    axes[2].plot([5.5], [0.05], "ko", ms=4, label="datasheet")
    axes[2].hlines(0.77, 7.5, 13.5, color="k", ls=":", label="> 77 % (7.5-13.5 µm)")
    for ax in axes:
        ax.legend(fontsize=9)
    if made:
        axes[0].figure.tight_layout()
    return axes


def angular_responses(ax=None, title=""):
    """Datasheet angular responses of the three detectors, and Table C.1's Sun column normalised.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        Angle of incidence (deg) against relative sensitivity (dimensionless): three datasheet curves
        and Table C.1's EPD and BPW Sun columns over their 0 deg value (markers).

    References
    ----------
    Karel 2013, Table C.1; the EPD-365, BPW 21 and TPS 230 datasheets (appendix B).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> ax = plotting.angular_responses()
    >>> len(ax.get_lines()), ax.get_xlabel()
    (5, 'angle of incidence (°)')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ax.set_title(title)
    angle = np.linspace(0, 90, 181)
    for key, d in det.DETECTORS.items():
        ax.plot(angle, d.relative_sensitivity(angle), color=COLORS[key], label=f"{d.name} (datasheet)")
    for name, marker in (("EPD", "o"), ("BPW", "s")):
        column = td.C1_CURRENT_A[(name, "sun")]
        ax.plot(td.C1_ANGLE_DEG, column / column[0], marker, mfc="none", color="k",
                label=f"Table C.1 {name} Sun / I(0°)")
    ax.set_xlabel("angle of incidence (°)")
    ax.set_ylabel("relative sensitivity (dimensionless)")
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    return ax


def currents_vs_angle(thesis, physical, ax=None, title=""):
    """One detector and source: Table C.1 (thesis) and the physical model, currents vs angle, log scale.

    Parameters
    ----------
    thesis, physical : array_like, shape (19,)
        Currents at Table C.1's angles 0, 5, ..., 90 deg, A (NaN or 0: a gap on the log axis).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes

    References
    ----------
    Karel 2013, Table C.1 (figs. 3.1-3.4).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> from pilsencube import thesis_data as td
    >>> from pilsencube.reproduce import c1_physical_currents_A
    >>> key = ("EPD", "albedo")
    >>> ax = plotting.currents_vs_angle(td.C1_CURRENT_A[key], c1_physical_currents_A()[key], title="EPD albedo")
    >>> ax.get_ylabel(), ax.get_yscale()
    ('current (A)', 'log')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ax.semilogy(td.C1_ANGLE_DEG, thesis, "o-", color=COLORS["thesis"], ms=4, label="thesis (Table C.1)")
    ax.semilogy(td.C1_ANGLE_DEG, physical, "s-", color=COLORS["physical"], ms=4, label="physical model")
    ax.set_xlabel("angle (°)")
    ax.set_ylabel("current (A)")
    ax.set_title(title)
    ax.legend(fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    return ax


def tps_calibration_curve(ax=None, title=""):
    """The TPS 230 datasheet output table (thesis fig. 3.5) and the package's calibrated radiometric curve.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        Object temperature -60...140 deg C against the output, mV (sensor at 25 deg C).

    References
    ----------
    Karel 2013, fig. 3.5 and appendix B.1 (the TPS 230 datasheet's table).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> ax = plotting.tps_calibration_curve()
    >>> ax.get_xlabel(), ax.get_ylabel()
    ('object temperature (°C)', 'output (mV)')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ax.set_title(title)
    t_c = np.linspace(-60, 140, 201)
    ax.plot(t_c, det.tps_output_V(det.tps_band_radiance(t_c + 273.15)) * 1e3, color=COLORS["physical"],
            label="radiometric model (calibrated)")
    ax.plot(td.TPS230_TABLE_OBJECT_C, td.TPS230_TABLE_OUTPUT_V * 1e3, "ko", ms=4,
            label="datasheet table (sensor 25 °C)")
    ax.set_xlabel("object temperature (°C)")
    ax.set_ylabel("output (mV)")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def tps_apparent_temperature(angle_deg, thesis_C, physical_C, ax=None, title=""):
    """Apparent Earth temperature seen by the TPS vs the face's angle from nadir (thesis fig. 5.2).

    Parameters
    ----------
    angle_deg : array_like, shape (K,)
        Angles between the face normal and nadir, deg.
    thesis_C, physical_C : array_like, shape (K,)
        Apparent temperatures of the thesis's model (script D.4) and of the physical model, deg C.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The two curves and the thesis's ``TvisEarth`` (-202.4 deg C, dotted).

    References
    ----------
    Karel 2013, fig. 5.2 and script D.4.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> from pilsencube.detectors import script_d4_curve_C
    >>> angle, curve = script_d4_curve_C()
    >>> ax = plotting.tps_apparent_temperature(angle[:181], curve[:181], curve[:181] + 5.0)
    >>> [line.get_label() for line in ax.get_lines()]
    ['thesis (script D.4)', 'physical model', 'TvisEarth (thesis)']
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ax.set_title(title)
    ax.plot(angle_deg, thesis_C, color=COLORS["thesis"], label="thesis (script D.4)")
    ax.plot(angle_deg, physical_C, color=COLORS["physical"], label="physical model")
    ax.axhline(td.TVIS_EARTH_C, color="0.5", ls=":", label="TvisEarth (thesis)")
    ax.set_xlabel("angle between face normal and nadir (°)")
    ax.set_ylabel("apparent temperature (°C)")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def noise_budget_bars(budgets, ax=None, terms=None, title=""):
    """Horizontal stacked bars of noise budgets: each bar's length the total rms noise, segments its terms.

    Each bar is one budget, its length the total rms noise (µV), each segment a term's share of the
    total variance; the total is printed at the bar's end.

    Parameters
    ----------
    budgets : dict
        Label -> a :func:`pilsencube.noise.noise_budget` result (term -> rms V).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    terms : sequence of str, optional
        The terms to stack (default ``pilsencube.noise.TERMS``, that is
        :data:`pilsencube.electronics.NOISE_TERMS`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        One bar per budget (top to bottom in the order given), the legend below the axes.

    References
    ----------
    Karel 2013, sec. 4.1, eq. (4.6) (the thesis's budget; the corrected one adds shot and ADC noise).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import noise, plotting
    >>> budgets = {name: noise.noise_budget(name, convention="thesis") for name in ("EPD", "BPW")}
    >>> ax = plotting.noise_budget_bars(budgets)
    >>> [t.get_text() for t in ax.texts]  # the totals, uV
    [' 37.5 µV', ' 7.21 µV']
    >>> plt.close(ax.figure)
    """
    terms = TERMS if terms is None else terms
    if ax is None:
        _, ax = plt.subplots(figsize=(BOOK_WIDTH_IN, 1.5 + 0.45 * len(budgets)))
    ax.set_title(title)
    labels = list(budgets)
    left = np.zeros(len(labels))
    colors = plt.get_cmap("tab10").colors
    for i, term in enumerate(terms):
        var = np.array([float(np.asarray(budgets[b].get(term, 0.0))) ** 2 for b in labels])
        rss = np.array([sum(float(np.asarray(budgets[b].get(t, 0.0))) ** 2 for t in terms) for b in labels])
        width = var / rss * np.sqrt(rss) * 1e6
        ax.barh(labels, width, left=left, color=colors[i], label=term.replace("_", " "))
        left += width
    for y, total in enumerate(left):
        ax.text(total, y, f" {total:.3g} µV", va="center", fontsize=9)
    ax.set_xlabel("rms noise at the preamp input, one conversion (µV)\nsegments: each term's share of the variance")
    ax.set_xlim(0, left.max() * 1.3)
    ax.invert_yaxis()
    ax.legend(fontsize=9, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3)  # clear of the bars
    return ax


def adc_voltage_vs_angle(angle_deg, curves, reference_V, ax=None, title=""):
    """Voltage at the ADC against angle for several signal paths, with the ADC's range shaded (grey).

    Parameters
    ----------
    angle_deg : array_like, shape (K,)
        Angles, deg.
    curves : dict
        Label -> ``(volts, style)`` or ``(volts, style, color)``: voltages at ``angle_deg`` (V, shape
        (K,)), a matplotlib format string and, optionally, a colour.
    reference_V : float
        The ADC's full scale, V (its range 0...reference_V is shaded).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> angle = np.arange(0.0, 91.0, 5.0)
    >>> ax = plotting.adc_voltage_vs_angle(angle, {"cosine": (3.0 * np.cos(np.radians(angle)), "-")}, 2.5)
    >>> ax.get_ylabel(), ax.get_legend().get_texts()[-1].get_text()
    ('voltage at the ADC (V)', 'ADC range')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    for label, (volts, style, *color) in curves.items():
        ax.plot(angle_deg, volts, style, label=label, **({"color": color[0]} if color else {}))
    ax.axhspan(0, reference_V, color="0.5", alpha=0.1, label="ADC range")
    ax.axhline(reference_V, color="0.4", lw=0.8)
    ax.axhline(0, color="0.4", lw=0.8)
    ax.set_xlabel("angle (°)")
    ax.set_ylabel("voltage at the ADC (V)")
    ax.set_title(title)
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    return ax


_CUBE_VERTS = {  # face number -> its four corners, counter-clockwise seen from outside
    1: [(1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)],
    2: [(1, 1, -1), (-1, 1, -1), (-1, 1, 1), (1, 1, 1)],
    3: [(-1, 1, -1), (-1, -1, -1), (-1, -1, 1), (-1, 1, 1)],
    4: [(-1, -1, -1), (1, -1, -1), (1, -1, 1), (-1, -1, 1)],
    5: [(1, -1, 1), (1, 1, 1), (-1, 1, 1), (-1, -1, 1)],
    6: [(1, -1, -1), (-1, -1, -1), (-1, 1, -1), (1, 1, -1)],
}


def face_colors(sun_level, albedo_level, ir_level):
    """RGB per face: the Sun's share in yellow, albedo in blue, Earth infrared in red, each 0...1.

    Light grey where nothing is lit; the three colours add (clipped to 1).

    Parameters
    ----------
    sun_level, albedo_level, ir_level : float or array_like, shape (..., 6)
        Each face's level of each source, 0...1 (clipped), broadcast together.

    Returns
    -------
    ndarray, shape (..., 6, 3)
        RGB colours, 0...1 (the broadcast shape of the levels plus 3).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube import plotting
    >>> colors = plotting.face_colors([1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], 0)
    >>> colors.shape, colors[0].tolist(), colors[2].tolist()
    ((6, 3), [1.0, 0.85, 0.1], [0.93, 0.93, 0.93])
    """
    sun = np.clip(np.asarray(sun_level, float), 0, 1)[..., None] * np.array([1.0, 0.85, 0.1])
    alb = np.clip(np.asarray(albedo_level, float), 0, 1)[..., None] * np.array([0.2, 0.45, 1.0])
    ir = np.clip(np.asarray(ir_level, float), 0, 1)[..., None] * np.array([0.85, 0.15, 0.1])
    base = np.array([0.93, 0.93, 0.93])
    mix = base * (1 - np.clip(sun + alb + ir, 0, 1).max(axis=-1, keepdims=True)) + sun + alb + ir
    return np.clip(mix, 0, 1)


def draw_cube(ax, colors=None, sun=None, nadir=None, earth_radius_deg=None, rotation=None, labels=True, title="",
              view=None):
    """A 3-D cube with numbered faces (thesis fig. 5.3 frame), optional Sun and nadir arrows.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
        Axes to draw on (``fig.add_subplot(projection="3d")``).
    colors : array_like, shape (6, 3), optional
        Face colours, RGB 0...1 (see :func:`face_colors`); default light grey.
    sun, nadir : array_like, shape (3,), optional
        Body-frame directions (any length), drawn as arrows (orange: Sun, blue: nadir).
    earth_radius_deg : float, optional
        The Earth's angular radius, deg: draw the Earth's disk edge around the nadir arrow
        (:func:`earth_edge`).
    rotation : array_like, shape (3, 3), optional
        Body-to-display rotation (identity: body axes as drawn).
    labels : bool
        Number the faces 1-6.
    title : str, optional
        The axes' title.
    view : (float, float), optional
        Camera direction ``(elev, azim)``, deg (``Axes3D.view_init``). Given it, the labels of the three
        faces turned away from the viewer are drawn in grey outside the cube, so that all six faces are
        named.

    Returns
    -------
    mpl_toolkits.mplot3d.Axes3D
        ``ax``, limits -1.2...1.2 on each axis (the cube has edge 1), equal aspect.

    References
    ----------
    Karel 2013, sec. 5.3.1 and fig. 5.3 (faces 1-6; face 1 = +X, 2 = +Y, 5 = +Z).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plt.figure()
    >>> ax = plotting.draw_cube(fig.add_subplot(projection="3d"), sun=[1.0, 1.0, 0.5], view=(20, 30))
    >>> sorted(t.get_text() for t in ax.texts)
    ['1', '2', '3', '4', '5', '6', 'Sun']
    >>> plt.close(fig)
    """
    r = np.eye(3) if rotation is None else np.asarray(rotation)
    colors = np.full((6, 3), 0.9) if colors is None else np.asarray(colors)
    polys = [np.array(_CUBE_VERTS[f], float) @ r.T * 0.5 for f in range(1, 7)]
    ax.add_collection3d(Poly3DCollection(polys, facecolors=colors, edgecolors="k", linewidths=0.8, alpha=0.95))
    if view is not None:
        ax.view_init(elev=view[0], azim=view[1])
    if labels:
        # Text sits above the cube's faces (mplot3d would draw the faces over it); a face turned away
        # from the viewer gets its label further out, in grey, so that it is not read as a front face.
        ax.computed_zorder = False
        toward = None if view is None else azel_to_vector(view[1], view[0])
        for f, n in enumerate(FACE_NORMALS @ r.T, start=1):
            behind = toward is not None and float(n @ toward) < -1e-9
            ax.text(*((0.95 if behind else 0.62) * n), str(f), ha="center", va="center", fontsize=11,
                    weight="bold", color="0.45" if behind else "k", zorder=10)
    for vec, color, label in ((sun, "orange", "Sun"), (nadir, "tab:blue", "nadir")):
        if vec is None:
            continue
        v = np.asarray(vec, float) @ r.T
        v = v / np.linalg.norm(v)
        ax.quiver(0, 0, 0, *(1.4 * v), color=color, lw=2, arrow_length_ratio=0.12)
        # A dark halo: the orange "Sun" is read over yellow (sunlit) faces too.
        ax.text(*(1.55 * v), label, color=color, weight="bold", zorder=11,
                path_effects=[patheffects.withStroke(linewidth=2.5, foreground="0.15")])
    if nadir is not None and earth_radius_deg is not None:
        ax.plot(*earth_edge(np.asarray(nadir, float) @ r.T, earth_radius_deg).T, color="tab:blue", lw=1, alpha=0.6)
    lim = 1.2
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.set_zlabel("Z")
    ax.set_title(title)
    return ax


def earth_edge(nadir, earth_radius_deg, radius=1.3, points=90):
    """Points on the Earth's apparent edge: a circle ``earth_radius_deg`` around nadir.

    Parameters
    ----------
    nadir : array_like, shape (3,)
        Direction of nadir (any length, not zero).
    earth_radius_deg : float
        The Earth's angular radius, deg (:func:`pilsencube.earth.angular_radius_deg`).
    radius : float
        Distance of the points from the origin, in the plot's units (the cube has edge 1).
    points : int
        Points on the circle (the first and the last coincide).

    Returns
    -------
    ndarray, shape (points, 3)
        Points each ``earth_radius_deg`` from nadir, at distance ``radius``.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube import plotting
    >>> edge = plotting.earth_edge([0.0, 0.0, -1.0], 66.05, points=8)
    >>> edge.shape, round(float(np.degrees(np.arccos(-edge[0, 2] / 1.3))), 2)  # deg from nadir
    ((8, 3), 66.05)
    """
    n = np.asarray(nadir, float) / np.linalg.norm(nadir)
    a = np.cross(n, [1, 0, 0] if abs(n[0]) < 0.9 else [0, 1, 0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    t = np.linspace(0, 2 * np.pi, points)
    rho = np.radians(earth_radius_deg)
    return radius * (np.cos(rho) * n[None] + np.sin(rho) * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b))


def quantization_staircase(quantizer, curve_angle_deg, curve_values, ax=None, log=False, title=""):
    """A detector's reading against angle with its 5 deg thresholds and the codes they give.

    Parameters
    ----------
    quantizer : pilsencube.quantize.Quantizer
        Its 19 thresholds are drawn as grey lines; its codes of ``curve_values`` as a red staircase on a
        second axis (code k, 0...19).
    curve_angle_deg : array_like, shape (K,)
        Angles, deg.
    curve_values : array_like, shape (K,)
        Readings at those angles, in the quantiser's unit (A, or deg C for the TPS).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    log : bool
        Logarithmic reading axis (thresholds at or below 0 then not drawn).
    title : str, optional
        The axes' title (default the quantiser's name).

    Returns
    -------
    matplotlib.axes.Axes
        The reading's axes (its twin holds the codes).

    References
    ----------
    Karel 2013, sec. 5.3.4 (5 deg steps, 20 states) and appendix D.6.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import detectors, plotting, quantize
    >>> angle = np.linspace(0.0, 90.0, 91)
    >>> current = detectors.thesis_current_A("EPD", "sun", angle)
    >>> ax = plotting.quantization_staircase(quantize.THESIS_QUANTIZERS["epd_sun"], angle, current, log=True)
    >>> ax.get_title(), ax.get_ylabel()
    ('kvaepdsun', 'reading (A)')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    plot = ax.semilogy if log else ax.plot
    plot(curve_angle_deg, curve_values, color="k", lw=1.2, label="reading")
    angles = np.arange(0, 91, 5)
    for angle, t in zip(angles, quantizer.thresholds):
        ax.axhline(t, color="0.8", lw=0.6) if (not log or t > 0) else None
    codes = quantizer.code(curve_values)
    twin = ax.twinx()
    twin.step(curve_angle_deg, codes, where="post", color="tab:red", lw=1, label="code")
    twin.set_ylabel("code k (5° bin)", color="tab:red")
    twin.set_ylim(-0.5, 19.5)
    twin.yaxis.set_major_locator(MaxNLocator(integer=True))
    unit = {"degC": "°C"}.get(quantizer.unit, quantizer.unit)
    ax.set_xlabel("angle (°)")
    ax.set_ylabel(f"reading ({unit})")
    ax.set_title(title or quantizer.name)
    return ax


def error_map(az_deg, el_deg, error_deg, ax=None, vmax=45.0, title=""):
    """Angular error (colour) over the true direction's azimuth and elevation; undetermined as grey crosses.

    Parameters
    ----------
    az_deg, el_deg : ndarray, shape (N,)
        True azimuth (0...360) and elevation (-90...90) of each scene's direction, deg.
    error_deg : ndarray, shape (N,)
        Angular error there, deg (NaN: undetermined).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    vmax : float
        Top of the colour scale, deg.
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.axes.Axes
        The scatter plot (a colour bar beside it, in the same figure).

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> ax = plotting.error_map(np.array([0.0, 90.0]), np.array([0.0, 45.0]), np.array([1.5, np.nan]))
    >>> len(ax.figure.axes), ax.get_legend().get_texts()[0].get_text()  # the map and its colour bar
    (2, 'undetermined')
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    ok = np.isfinite(error_deg)
    sc = ax.scatter(az_deg[ok], el_deg[ok], c=error_deg[ok], s=6, cmap="viridis", vmin=0, vmax=vmax)
    ax.scatter(az_deg[~ok], el_deg[~ok], marker="x", s=5, color="0.6", lw=0.5, label="undetermined")
    ax.figure.colorbar(sc, ax=ax, label="angular error (°)")
    ax.set_xlim(0, 360)
    ax.set_ylim(-90, 90)
    ax.set_xticks(range(0, 361, 90))
    ax.set_yticks(range(-90, 91, 45))
    ax.set_xlabel("true azimuth (°)")
    ax.set_ylabel("true elevation (°)")
    ax.set_title(title)
    if (~ok).any():
        ax.legend(loc="lower right", fontsize=9)
    return ax


def flowchart(steps, ax=None, title="", fontsize=9.0):
    """A top-to-bottom flow chart with yes/no branches.

    Parameters
    ----------
    steps : list of tuple
        ``(text, "box")`` or ``(text, "decision")`` or ``(text, "decision", no_text)`` or
        ``(text, "decision", no_text, rejoin)``. The main column continues down from a decision along
        its "yes" branch; ``no_text``, if given, is a box to its right on the "no" branch (without it
        the "no" branch ends at "skip"); with ``rejoin`` the "no" box leads back into the main column
        two steps further down.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width.
    title : str
        The axes' title.
    fontsize : float
        Font size of every step, pt.

    Returns
    -------
    matplotlib.axes.Axes
        Without coordinates (a diagram: no units).

    References
    ----------
    Karel 2013, appendix E (the flow charts E.1-E.3 the book draws with it).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> ax = plotting.flowchart([("read tps1...tps6", "box"), ("above -202.4 degC?", "decision", "not the Earth")])
    >>> [t.get_text() for t in ax.texts if t.get_text()]  # the arrows are empty annotations
    ['read tps1...tps6', 'above -202.4 degC?', 'no', 'not the Earth']
    >>> plt.close(ax.figure)
    """
    ax = _axes(ax)
    n = len(steps)
    main_x, side_x = 0.36, 0.82
    for i, step in enumerate(steps):
        text, kind = step[0], step[1]
        y = n - i
        style = dict(boxstyle="round,pad=0.4", fc="#e8f0fe", ec="k") if kind == "box" else \
            dict(boxstyle="round4,pad=0.45", fc="#fff4d6", ec="k", lw=1.3)
        ax.text(main_x, y, text, ha="center", va="center", fontsize=fontsize, bbox=style)
        if i < n - 1:
            ax.annotate("", xy=(main_x, y - 0.62), xytext=(main_x, y - 0.38), arrowprops=dict(arrowstyle="->"))
            if kind == "decision":
                ax.text(main_x + 0.02, y - 0.5, "yes", ha="left", va="center", fontsize=fontsize,
                        style="italic")
        if kind == "decision":
            no_text = step[2] if len(step) > 2 else "skip"
            ax.annotate("", xy=(side_x - 0.13, y), xytext=(main_x + 0.2, y), arrowprops=dict(arrowstyle="->"))
            ax.text((main_x + side_x - 0.13 + 0.2) / 2 + 0.01, y + 0.1, "no", ha="center", va="bottom",
                    fontsize=fontsize, style="italic")
            ax.text(side_x, y, no_text, ha="center", va="center", fontsize=fontsize,
                    bbox=dict(boxstyle="round,pad=0.4", fc="#f3f3f3", ec="k"))
            if len(step) > 3 and step[3] and i + 2 < n:
                ax.annotate("", xy=(main_x + 0.2, y - 2), xytext=(side_x, y - 0.4),
                            arrowprops=dict(arrowstyle="->", connectionstyle="angle,angleA=-90,angleB=180"))
    ax.set_xlim(0, 1)
    ax.set_ylim(0.3, n + 0.7)
    ax.axis("off")
    ax.set_title(title)
    return ax


# ---------------------------------------------------------------------------------- figure functions
# Each builds the figure of one of the book's analyses, computing what it draws through the package,
# and returns the Figure. Widths stay near the book's 688-px column (7 in at 100 dpi); panels stack.

#: Angles of the book's "one face swept from 0 to 90 deg" figures, deg.
SWEEP_90_DEG = np.arange(0.0, 90.5, 1.0)
#: Angles of the book's "one face swept from 0 to 180 deg" figures, deg.
SWEEP_180_DEG = np.arange(0.0, 180.5, 1.0)


def _figure(ax, figsize, **subplot_kw):
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize, subplot_kw=subplot_kw or None)
        return fig, ax
    return ax.figure, ax


def _in_xz_plane(angle_deg):
    """Unit vectors at ``angle_deg`` from face 1's normal (+X) towards +Z, shape angle.shape + (3,)."""
    t = np.radians(np.asarray(angle_deg, dtype=float))
    return np.stack([np.cos(t), np.zeros_like(t), np.sin(t)], -1)


def _earth_only_tps_C(angle_deg, model):
    """Face 1's TPS reading with nadir at ``angle_deg`` from its normal and the Sun hidden, deg C."""
    return face_sweep(angle_deg, "earth", model=model).tps_C[..., 0]


def earth_angular_diameter(altitude_km=None, ax=None):
    """The Earth's apparent (angular) diameter against altitude, with the thesis's "about 130 deg".

    The curve is 2 asin(R / (R + h)) (:func:`pilsencube.earth.angular_radius_deg`).

    Parameters
    ----------
    altitude_km : array_like, optional
        Altitudes, km (default 200...2000 km).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (the figure returned is its figure); default a new figure of the book's width.

    Returns
    -------
    matplotlib.figure.Figure

    References
    ----------
    Karel 2013, ch. 2 and sec. 5.2 (the Earth spans about 130 deg from a low orbit).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.earth_angular_diameter([400.0, 600.0, 800.0])
    >>> [round(float(y), 1) for y in fig.axes[0].get_lines()[0].get_ydata()]  # deg
    [140.4, 132.1, 125.4]
    >>> plt.close(fig)
    """
    altitude = np.linspace(200, 2000, 200) if altitude_km is None else np.asarray(altitude_km, dtype=float)
    fig, ax = _figure(ax, (BOOK_WIDTH_IN, 3.5))
    ax.plot(altitude, 2 * earth.angular_radius_deg(altitude), label="2ρ = 2 arcsin(R / (R + h))")
    ax.axhline(130, color="k", ls=":", label="thesis: ~130°")
    ax.set_xlabel("altitude (km)")
    ax.set_ylabel("Earth's apparent diameter (°)")
    ax.legend()
    ax.grid(alpha=0.3)
    return fig


def view_factors(altitudes_km=(400.0, 600.0, 1000.0), angle_deg=None, ax=None):
    """Flat-plate-to-sphere view factor against the angle between face normal and nadir, per altitude.

    Parameters
    ----------
    altitudes_km : sequence of float
        One curve per altitude, km.
    angle_deg : array_like, optional
        Angles between the face normal and nadir, deg (default 0...180 in 0.5 deg steps).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (the figure returned is its figure); default a new figure of the book's width.

    Returns
    -------
    matplotlib.figure.Figure

    See Also
    --------
    pilsencube.earth.plate_sphere_view_factor

    References
    ----------
    J. R. Howell, R. Siegel, M. P. Menguc, *Thermal Radiation Heat Transfer* (differential planar
    element to sphere).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.view_factors([600.0], angle_deg=[0.0, 90.0, 180.0])
    >>> [round(float(f), 3) for f in fig.axes[0].get_lines()[0].get_ydata()]  # dimensionless
    [0.835, 0.249, 0.0]
    >>> plt.close(fig)
    """
    theta = np.linspace(0, 180, 361) if angle_deg is None else np.asarray(angle_deg, dtype=float)
    fig, ax = _figure(ax, (BOOK_WIDTH_IN, 3.5))
    for h in altitudes_km:
        ax.plot(theta, earth.plate_sphere_view_factor(theta, h), label=f"{h:.0f} km")
    ax.set_xlabel("angle between face normal and nadir (°)")
    ax.set_ylabel("view factor F (dimensionless)")
    ax.legend()
    ax.grid(alpha=0.3)
    return fig


def albedo_and_earth_ir(altitude_km=None, angle_deg=None, tilt_altitude_km=600.0):
    """Albedo and Earth-infrared irradiance on one face: physical model against the thesis's lit disk.

    Top: a nadir-facing face against altitude, the Sun at the zenith of the point below (noon), on
    its horizon (dusk) or behind the Earth (midnight). Bottom: at ``tilt_altitude_km``, the face
    tilted from nadir in the plane containing the Sun, for three solar zenith angles below.

    Parameters
    ----------
    altitude_km : array_like, optional
        Altitudes of the top panel, km (default 200...2000 km).
    angle_deg : array_like, optional
        Angles between face normal and nadir of the bottom panel, deg (default 0...180).
    tilt_altitude_km : float
        Altitude of the bottom panel, km.

    Returns
    -------
    matplotlib.figure.Figure
        Two stacked axes, irradiance in W/m².

    References
    ----------
    Karel 2013, eq. (3.2) (the albedo of a whole lit disk, albedo 0.3) and ch. 2 (the Earth at 288 K).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.albedo_and_earth_ir(altitude_km=[400.0, 600.0], angle_deg=[0.0, 90.0])
    >>> [ax.get_title() for ax in fig.axes]
    ['A face looking straight down', 'A face tilted from nadir, 600 km']
    >>> plt.close(fig)
    """
    altitude = np.linspace(200, 2000, 200) if altitude_km is None else np.asarray(altitude_km, dtype=float)
    theta = np.linspace(0, 180, 361) if angle_deg is None else np.asarray(angle_deg, dtype=float)
    fig, axes = plt.subplots(2, 1, figsize=(BOOK_WIDTH_IN, 8))
    nadir = np.broadcast_to([0, 0, -1.0], (altitude.size, 3))
    sun_cases = {"noon": [0, 0, 1.0], "dusk (Sun on the horizon below)": [1.0, 0, 0], "midnight": [0, 0, -1.0]}
    for label, sun in sun_cases.items():
        irr = earth.albedo_irradiance_W_m2(np.broadcast_to(sun, (altitude.size, 3)), nadir, altitude)
        axes[0].plot(altitude, irr[:, 5], label=f"physical, {label}")
    uniform = earth.albedo_irradiance_W_m2(np.broadcast_to([0, 0, 1.0], (altitude.size, 3)), nadir, altitude,
                                           model="uniform")
    axes[0].plot(altitude, uniform[:, 5], "k--", label="thesis: whole disk lit")
    axes[0].plot(altitude, earth.earth_ir_irradiance_W_m2(0.0, altitude), color="tab:red", label="Earth IR, 288 K")
    axes[0].set_xlabel("altitude (km)")
    axes[0].set_ylabel("irradiance (W/m²)")
    axes[0].set_title("A face looking straight down")

    t = np.radians(theta)
    toward_nadir = _in_xz_plane(theta)  # nadir seen from face 1 (+X)
    side = np.stack([-np.sin(t), np.zeros_like(t), np.cos(t)], -1)
    for label, zenith_deg in (("Sun overhead below", 0.0), ("solar zenith 60° below", 60.0),
                              ("solar zenith 85° below", 85.0)):
        z = np.radians(zenith_deg)
        sun = np.cos(z) * -toward_nadir + np.sin(z) * side
        axes[1].plot(theta, earth.albedo_irradiance_W_m2(sun, toward_nadir, tilt_altitude_km)[:, 0],
                     label=f"physical, {label}")
    axes[1].plot(theta,
                 earth.albedo_irradiance_W_m2(-toward_nadir, toward_nadir, tilt_altitude_km, model="uniform")[:, 0],
                 "k--", label="thesis: whole disk lit")
    axes[1].plot(theta, earth.earth_ir_irradiance_W_m2(theta, tilt_altitude_km), color="tab:red",
                 label="Earth IR, 288 K")
    axes[1].set_xlabel("angle between face normal and nadir (°)")
    axes[1].set_ylabel("irradiance (W/m²)")
    axes[1].set_title(f"A face tilted from nadir, {tilt_altitude_km:.0f} km")
    for ax in axes:
        ax.legend(fontsize=9)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def table_c1_currents(physical=None):
    """Table C.1 against the physical model: EPD and BPW currents, Sun and albedo columns (figs. 3.1-3.4).

    Parameters
    ----------
    physical : dict, optional
        ``(detector, source) -> currents`` at Table C.1's angles, A (default
        :func:`pilsencube.reproduce.c1_physical_currents_A`).

    Returns
    -------
    matplotlib.figure.Figure
        Four stacked axes: EPD albedo, EPD Sun, BPW albedo, BPW Sun.

    References
    ----------
    Karel 2013, Table C.1 and figs. 3.1-3.4.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.table_c1_currents()
    >>> [ax.get_title() for ax in fig.axes]
    ['EPD albedo', 'EPD sun', 'BPW albedo', 'BPW sun']
    >>> plt.close(fig)
    """
    physical = c1_physical_currents_A() if physical is None else physical
    fig, axes = plt.subplots(4, 1, figsize=(BOOK_WIDTH_IN, 11))  # stacked: each panel the column's width
    for ax, key in zip(axes.flat, [("EPD", "albedo"), ("EPD", "sun"), ("BPW", "albedo"), ("BPW", "sun")]):
        # A log axis has no 0: a zero current (the Sun at 90 deg) is left out of the line, not drawn as a plunge.
        thesis, model = (np.where(np.asarray(c) > 0, c, np.nan) for c in (td.C1_CURRENT_A[key], physical[key]))
        currents_vs_angle(thesis, model, ax=ax, title=f"{key[0]} {key[1]}")
        ax.set_xlim(-4.5, 94.5)  # every panel 0-90 deg, whether or not its last point is drawn
        if key[1] == "sun":
            bottom = td.C1_CURRENT_A[key][-2] / 3
            ax.set_ylim(bottom, None)
            zero = [a for a, t, m in zip(td.C1_ANGLE_DEG, td.C1_CURRENT_A[key], physical[key]) if t <= 0 and m <= 0]
            if zero:
                ax.annotate(f"both 0 A at {zero[0]:.0f}°\n(off the log axis)", xy=(zero[0], bottom),
                            xytext=(zero[0] - 12, bottom * 2), ha="right", va="center", fontsize=9,
                            annotation_clip=False, arrowprops={"arrowstyle": "->", "color": "0.3"})
    fig.tight_layout()
    return fig


def table_c2_snr(recomputed=None, ax=None):
    """Table C.2's SNR as printed (circles) and recomputed by scripts D.1 (lines), per column.

    Parameters
    ----------
    recomputed : dict, optional
        Column -> SNR at Table C.2's angles, dB (default :func:`pilsencube.noise.table_c2_snr_db`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (the figure returned is its figure); default a new figure of the book's width.

    Returns
    -------
    matplotlib.figure.Figure

    References
    ----------
    Karel 2013, Table C.2 and scripts D.1.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.table_c2_snr()
    >>> fig.axes[0].get_ylabel(), len(fig.axes[0].get_legend().get_texts())  # one entry per column
    ('SNR (dB)', 6)
    >>> plt.close(fig)
    """
    c2 = noise.table_c2_snr_db() if recomputed is None else recomputed
    fig, ax = _figure(ax, (BOOK_WIDTH_IN, 4.5))
    for i, (column, printed) in enumerate(td.C2_SNR_DB.items()):
        color = plt.get_cmap("tab10").colors[i]
        ax.plot(td.C2_ANGLE_DEG, c2[column], "-", color=color, label=column)
        ax.plot(td.C2_ANGLE_DEG, printed, "o", mfc="none", color=color, ms=4)
    ax.set_ylim(0, 125)
    ax.set_xlabel("angle of incidence (°)")
    ax.set_ylabel("SNR (dB)")
    ax.set_title("Table C.2: printed (circles) and recomputed (lines)")
    ax.legend(fontsize=9, ncol=2)
    ax.grid(alpha=0.3)
    return fig


def thesis_circuit_adc_voltage(angle_deg=SWEEP_90_DEG, currents=None, electronics=THESIS_ELECTRONICS):
    """Voltage at the ADC behind the thesis's circuit: EPD and BPW (Sun and albedo), and the TPS.

    Each photodiode as the thesis writes it (G I R_in, dashed) and as the diode in photovoltaic mode
    delivers it (solid); the TPS with the Earth at that angle from the face normal, the Sun hidden.

    Parameters
    ----------
    angle_deg : ndarray, shape (K,)
        Angles, deg.
    currents : dict, optional
        ``(detector, source) -> currents`` at ``angle_deg``, A (default: the physical model's,
        :func:`pilsencube.reproduce.c1_physical_currents_A`).
    electronics : pilsencube.electronics.Electronics
        The circuit (default the thesis's).

    Returns
    -------
    matplotlib.figure.Figure
        Three stacked axes: EPD, BPW (symlog voltage), TPS.

    References
    ----------
    Karel 2013, sec. 4.1, eqs. (4.1)-(4.2) (G = 1 + R2/R1) and appendix B (the detectors' datasheets).

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.thesis_circuit_adc_voltage(np.arange(0.0, 91.0, 15.0))
    >>> [ax.get_title() for ax in fig.axes]
    ['EPD, thesis circuit', 'BPW, thesis circuit', 'TPS, thesis circuit']
    >>> plt.close(fig)
    """
    angle = np.asarray(angle_deg, dtype=float)
    currents = c1_physical_currents_A(angle) if currents is None else currents
    fig, axes = plt.subplots(3, 1, figsize=(BOOK_WIDTH_IN, 11))
    for ax, name in zip(axes[:2], ("EPD", "BPW")):
        ch = electronics.channel(name.lower())
        curves = {}
        for source in ("sun", "albedo"):
            curves[f"{source}: G·I·R_in (thesis)"] = (ch.adc_voltage_V(currents[(name, source)], ideal=True), "--")
            curves[f"{source}: diode in photovoltaic mode"] = (ch.adc_voltage_V(currents[(name, source)]), "-")
        adc_voltage_vs_angle(angle, curves, electronics.adc.reference_V, ax=ax, title=f"{name}, thesis circuit")
        ax.set_yscale("symlog", linthresh=1e-2)
    tps_out = det.tps_output_for_temperature_V(_earth_only_tps_C(angle, "physical"))
    adc_voltage_vs_angle(angle,
                         {"TPS, Earth at that angle from the normal": (electronics.tps.adc_voltage_V(tps_out), "-")},
                         electronics.adc.reference_V, ax=axes[2], title="TPS, thesis circuit")
    fig.tight_layout()
    return fig


def proposed_circuit(electronics, angle_deg=SWEEP_90_DEG, currents=None):
    """SNR and voltage at the ADC of a proposed circuit, against angle, for every detector and source.

    Parameters
    ----------
    electronics : pilsencube.electronics.Electronics
        The circuit (e.g. :func:`pilsencube.electronics.electronics_for`).
    angle_deg : ndarray, shape (K,)
        Angles, deg.
    currents : dict, optional
        ``(detector, source) -> currents`` at ``angle_deg``, A (default: the physical model's).

    Returns
    -------
    matplotlib.figure.Figure
        Two stacked axes: SNR of one averaged reading (dB), voltage at the ADC (V).

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import pilsencube as pc
    >>> from pilsencube import electronics, plotting
    >>> readings = pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0]))
    >>> fig = plotting.proposed_circuit(electronics.electronics_for(readings), np.arange(0.0, 91.0, 15.0))
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['SNR of one averaged reading (dB)', 'voltage at the ADC (V)']
    >>> plt.close(fig)
    """
    angle = np.asarray(angle_deg, dtype=float)
    currents = c1_physical_currents_A(angle) if currents is None else currents
    p = electronics
    # One colour per detector, one line style per source, the same in both panels.
    styles = {("EPD", "sun"): ("-", COLORS["epd"]), ("EPD", "albedo"): ("--", COLORS["epd"]),
              ("BPW", "sun"): ("-", COLORS["bpw"]), ("BPW", "albedo"): ("--", COLORS["bpw"])}
    fig, axes = plt.subplots(2, 1, figsize=(BOOK_WIDTH_IN, 8.5))
    for (name, source), (style, color) in styles.items():
        current = currents[(name, source)]
        total = noise.noise_budget(name, current, electronics=p)["total"]
        axes[0].plot(angle, noise.snr_db(p.channel(name.lower()).input_voltage_V(current), total), style,
                     color=color, label=f"{name} {source}")
    tps_out = det.tps_output_for_temperature_V(_earth_only_tps_C(angle, "physical"))
    tps_signal = tps_out - det.tps_output_for_temperature_V(-272.0)  # above the output for empty space
    seen = tps_signal > 0
    axes[0].plot(angle[seen], noise.snr_db(tps_signal[seen], noise.noise_budget("TPS", electronics=p)["total"]),
                 ":", color=COLORS["tps"], label="TPS Earth (signal above space)")
    axes[0].set_xlabel("angle (°)")
    axes[0].set_ylabel("SNR of one averaged reading (dB)")
    axes[0].set_title("Proposed circuit: SNR")
    axes[0].legend(fontsize=9)
    axes[0].grid(alpha=0.3)
    curves = {f"{n} {s}": (p.channel(n.lower()).adc_voltage_V(currents[(n, s)]), *styles[n, s]) for n, s in styles}
    curves["TPS Earth"] = (p.tps.adc_voltage_V(tps_out), ":", COLORS["tps"])
    adc_voltage_vs_angle(angle, curves, p.adc.reference_V, ax=axes[1], title="Proposed circuit: voltage at the ADC")
    fig.tight_layout()
    return fig


def angle_uncertainty(proposed, angle_deg=SWEEP_90_DEG, currents=None, thesis_electronics=THESIS_ELECTRONICS):
    """sigma_theta of one reading against angle: the thesis's picture, its circuit corrected, a proposed one.

    EPD (Sun), BPW (albedo) and TPS (Earth) panels, log scale, with the thesis's 5 deg resolution dotted.

    Parameters
    ----------
    proposed : pilsencube.electronics.Electronics
        The proposed circuit.
    angle_deg : ndarray, shape (K,)
        Increasing angles, deg.
    currents : dict, optional
        ``(detector, source) -> currents`` at ``angle_deg``, A (default: the physical model's).
    thesis_electronics : pilsencube.electronics.Electronics
        The thesis's circuit.

    Returns
    -------
    matplotlib.figure.Figure
        Three stacked axes sharing the angle axis, sigma_theta in deg.

    See Also
    --------
    pilsencube.noise.photodiode_angle_uncertainty_deg, pilsencube.noise.tps_angle_uncertainty_deg

    References
    ----------
    Karel 2013, sec. 4.2 (the noise in degrees; 5 deg chosen as the resolution) and Table C.1.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import pilsencube as pc
    >>> from pilsencube import electronics, plotting
    >>> readings = pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0]))
    >>> fig = plotting.angle_uncertainty(electronics.electronics_for(readings), np.arange(0.0, 90.0, 15.0))
    >>> [ax.get_title() for ax in fig.axes]
    ['EPD sun', 'BPW albedo', 'TPS, Earth (thesis circuit: no reading at all)']
    >>> plt.close(fig)
    """
    angle = np.asarray(angle_deg, dtype=float)
    currents = c1_physical_currents_A(angle) if currents is None else currents
    fig, axes = plt.subplots(3, 1, figsize=(BOOK_WIDTH_IN, 10.5), sharex=True)
    c1_angle = td.C1_ANGLE_DEG[:-1]
    for ax, (name, source) in zip(axes[:2], (("EPD", "sun"), ("BPW", "albedo"))):
        ax.semilogy(c1_angle, noise.photodiode_angle_uncertainty_deg(c1_angle, td.C1_CURRENT_A[(name, source)][:-1],
                                                                     name, "thesis"),
                    "ko-", ms=3, label="thesis: Table C.1, U = I·R_in, U_n/2")
        ax.semilogy(angle, noise.photodiode_angle_uncertainty_deg(angle, currents[(name, source)], name, "corrected",
                                                                  thesis_electronics),
                    color="tab:red", label="thesis circuit, corrected")
        ax.semilogy(angle, noise.photodiode_angle_uncertainty_deg(angle, currents[(name, source)], name, "corrected",
                                                                  proposed),
                    color="tab:blue", label="proposed circuit")
        ax.set_title(f"{name} {source}")
    axes[2].semilogy(angle, noise.tps_angle_uncertainty_deg(angle, _earth_only_tps_C(angle, "thesis"), "thesis"), "k-",
                     label="thesis: D.4 curve, 8.3 µV/2")
    axes[2].semilogy(angle, noise.tps_angle_uncertainty_deg(angle, _earth_only_tps_C(angle, "physical"), "corrected",
                                                            proposed),
                     color="tab:blue", label="physical model, proposed circuit")
    axes[2].set_title("TPS, Earth (thesis circuit: no reading at all)")
    for ax in axes:
        ax.axhline(5, color="k", ls=":")
        ax.set_ylim(1e-4, 1e2)
        ax.set_ylabel("σθ (°)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=9)
    axes[-1].set_xlabel("angle (°)")
    fig.tight_layout()
    return fig


def body_frame_cube(direction=None, title="Body frame, faces 1–6; the arrow: az 225°, el 45°"):
    """The cube with its numbered faces and one direction (thesis fig. 5.3).

    Parameters
    ----------
    direction : array_like, shape (3,), optional
        Body-frame direction drawn as the arrow (default the thesis's example [az, el] = [225, 45] deg).
    title : str
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure
        One three-dimensional axes (:func:`draw_cube`).

    References
    ----------
    Karel 2013, sec. 5.3.1 and fig. 5.3.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.body_frame_cube(direction=[0.0, 0.0, 1.0], title="the zenith of face 5")
    >>> fig.axes[0].name, fig.axes[0].get_title()
    ('3d', 'the zenith of face 5')
    >>> plt.close(fig)
    """
    direction = azel_to_vector(225, 45) if direction is None else direction
    fig = plt.figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    draw_cube(ax, sun=direction, title=title, view=(22, -50))
    return fig


def sources_on_cube(altitude_km=600.0):
    """What a source lights (thesis fig. 5.1): the Sun on one, two and three faces; the Earth on several.

    Faces are shaded by the BPW current relative to the brightest face (physical model): yellow the Sun
    (the Earth behind the cube), blue the albedo (the Sun behind the Earth's faces, noon below). The
    Sun's cubes are seen from between faces 1 and 2 (all their lit faces in view), the Earth's from
    between faces 1 and 4 (its nadir arrow in view).

    Parameters
    ----------
    altitude_km : float
        Altitude of the Earth panel, km.

    Returns
    -------
    matplotlib.figure.Figure
        2 x 2 three-dimensional axes.

    References
    ----------
    Karel 2013, sec. 5.1 and fig. 5.1.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.sources_on_cube()
    >>> fig.axes[-1].get_title()
    'the Earth: 6 faces lit'
    >>> plt.close(fig)
    """
    cases = {"one face: Sun along +X": azel_to_vector(0, 0), "two faces: az 30°, el 0°": azel_to_vector(30, 0),
             "three faces: az 30°, el 35°": azel_to_vector(30, 35)}
    fig = plt.figure(figsize=(BOOK_WIDTH_IN, 7))
    for i, (label, sun) in enumerate(cases.items()):
        ax = fig.add_subplot(2, 2, i + 1, projection="3d")
        r = simulate(Scene(sun=sun, nadir=-sun), model="physical")  # the Earth behind: the Sun alone
        # Seen from between faces 1 and 2: every face these Suns light faces the viewer.
        draw_cube(ax, face_colors(r.bpw_A / r.bpw_A.max(), 0, 0), sun=sun, title=label, view=(18, 60))
    nadir = azel_to_vector(200, -40)
    ax = fig.add_subplot(2, 2, 4, projection="3d")
    r = simulate(Scene(sun=-nadir, nadir=nadir, altitude_km=altitude_km), model="physical")
    lit_by_earth = int(np.sum(r.bpw_A > 1e-3 * r.bpw_A.max()))
    draw_cube(ax, face_colors(0, r.bpw_A / r.bpw_A.max(), 0), nadir=nadir,
              earth_radius_deg=float(earth.angular_radius_deg(altitude_km)),
              title=f"the Earth: {lit_by_earth} faces lit", view=(20, -35))
    fig.tight_layout()
    return fig


def tps_earth_vs_sun(angle_deg=SWEEP_180_DEG, ax=None):
    """Face 1's TPS reading against the angle to the Earth (Sun hidden) and to the Sun (Earth behind).

    Both forward models (thesis solid, physical dashed), with the thesis's TvisEarth threshold
    (thesis fig. 5.2).

    Parameters
    ----------
    angle_deg : array_like, shape (K,)
        Angles between the face normal and the source, deg.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (the figure returned is its figure); default a new figure of the book's width.

    Returns
    -------
    matplotlib.figure.Figure
        Angle (deg) against the TPS's apparent temperature (deg C): four curves and the threshold.

    References
    ----------
    Karel 2013, fig. 5.2, sec. 5.3.3 and scripts D.2-D.4.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.tps_earth_vs_sun(np.arange(0.0, 181.0, 30.0))
    >>> len(fig.axes[0].get_lines()), fig.axes[0].get_ylabel()
    (5, 'TPS apparent temperature (°C)')
    >>> plt.close(fig)
    """
    angle = np.asarray(angle_deg, dtype=float)
    fig, ax = _figure(ax, (BOOK_WIDTH_IN, 4.2))
    for model, style in (("thesis", "-"), ("physical", "--")):
        ax.plot(angle, face_sweep(angle, "earth", model=model).tps_C[:, 0], style, color="tab:blue",
                label=f"Earth, {model} model")
        ax.plot(angle, face_sweep(angle, "sun", model=model).tps_C[:, 0], style, color="orange",
                label=f"Sun (no Earth), {model} model")
    ax.axhline(td.TVIS_EARTH_C, color="k", ls=":", label="TvisEarth = −202.4 °C")
    ax.set_xlabel("angle between the face normal and the source (°)")
    ax.set_ylabel("TPS apparent temperature (°C)")
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    return fig


def published_quantizers(curves_model="thesis"):
    """The thesis's five quantisers (appendix D.6, as published) on a forward model's curves.

    Parameters
    ----------
    curves_model : {"thesis", "physical"}
        The model whose readings against angle are quantised (:func:`pilsencube.quantize.model_curves`).

    Returns
    -------
    matplotlib.figure.Figure
        Five stacked axes (and their code axes): EPD Sun, EPD albedo, BPW Sun, BPW albedo, TPS.

    References
    ----------
    Karel 2013, appendix D.6 (``kvaepdsun``, ``kvaepdalb``, ``kvabpwsun``, ``kvabpwalb``, ``kvatps``) and
    sec. 5.3.4.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.published_quantizers()
    >>> len(fig.axes), fig.axes[0].get_title()  # five readings' axes and their five code axes
    (10, 'kvaepdsun')
    >>> plt.close(fig)
    """
    curves = quantize.model_curves(curves_model)
    fig, axes = plt.subplots(5, 1, figsize=(BOOK_WIDTH_IN, 14))  # stacked: each panel the column's width
    for ax, key in zip(axes.flat, ["epd_sun", "epd_albedo", "bpw_sun", "bpw_albedo", "tps"]):
        a, v = curves[key]
        keep = a <= 90
        quantization_staircase(quantize.THESIS_QUANTIZERS[key], a[keep], v[keep], ax=ax, log=key.endswith("sun"))
    fig.tight_layout()
    return fig


THESIS_FLOWCHARTS = {  # appendix E, as the book draws them: title -> steps (see :func:`flowchart`)
    "E.1: the Earth from the TPS": [
        ("read tps1…tps6 (°C)", "box"), ("two warmest of faces 1–4,\nwarmer of faces 5/6", "box"),
        ("face above −202.4 °C\n(TvisEarth)?", "decision", "not the Earth:\ncode 11111"),
        ("quantise with kvatps\n→ TPSalbedo codes", "box"),
        ("elevation: face 5 (+) or 6 (−);\nazimuth: rules of faces 1–4", "box"),
        ("Earth [az, el] from the TPS", "box")],
    "E.2: the Earth and the Sun from the EPD (BPW alike)": [
        ("read epd1…epd6 (bpw1…bpw6)", "box"), ("Earth faces (E.1):\nkvaepdalb → EPDalbedo", "box"),
        ("bar every face that\nsees the Earth from the Sun", "box"),
        ("three strongest remaining faces:\nkvaepdsun → EPDsun", "box"),
        ("code < 19:\nis the face lit?", "decision", "not lit:\ncode 11111"),
        ("rules of sec. 5.3.2 →\n[az, el] of the Earth and the Sun", "box")],
    "E.3: credibility of the Sun's position": [
        ("faces that see the Earth but\nwere not used (tpspos4–6)", "box"),
        ("TPS code <\nEPD Sun code?", "decision", "Sun error at least\nazimut(TPS code)", True),
        ("Sun error at most\nazimut(TPS code)", "box"),
        ("report per face", "box")],
}


def thesis_flowcharts(charts=None):
    """The thesis's flow charts E.1-E.3 (appendix E), stacked, with their yes/no branches.

    Parameters
    ----------
    charts : sequence of str, optional
        Titles of ``THESIS_FLOWCHARTS`` to draw, or their prefixes ("E.1"); default all three.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per chart, without coordinates (a diagram: no units).

    References
    ----------
    Karel 2013, appendix E (flow charts E.1-E.3).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.thesis_flowcharts(["E.1"])
    >>> fig.axes[0].get_title()
    'E.1: the Earth from the TPS'
    >>> plt.close(fig)
    """
    wanted = list(THESIS_FLOWCHARTS) if charts is None else \
        [t for c in charts for t in THESIS_FLOWCHARTS if t == c or t.startswith(c + ":")]
    heights = [len(THESIS_FLOWCHARTS[t]) for t in wanted]
    fig, axes = plt.subplots(len(wanted), 1, figsize=(BOOK_WIDTH_IN, 0.75 * sum(heights) + 0.5 * len(wanted)),
                             gridspec_kw={"height_ratios": heights}, squeeze=False)
    for ax, title in zip(axes[:, 0], wanted):
        flowchart(THESIS_FLOWCHARTS[title], ax=ax, title=title, fontsize=9.5)
        ax.title.set_fontsize(10.5)
    fig.tight_layout()
    return fig


def lookup_tables(rule="thesis"):
    """The on-board look-up tables (sec. 5.3.5): the azimuth quadrant table and the elevation table.

    Parameters
    ----------
    rule : {"thesis", "vector"}
        The azimuth table's rule (:func:`pilsencube.lut.azimuth_table_deg`).

    Returns
    -------
    matplotlib.figure.Figure
        Two stacked axes: the 32 x 32 azimuth table as an image (white: undefined), the elevation
        table as bars with Table C.3's values as dots (and the image's colour bar).

    References
    ----------
    Karel 2013, sec. 5.3.5 and Table C.3.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.lookup_tables()
    >>> fig.axes[0].get_images()[0].get_array().shape, fig.axes[1].get_title()
    ((32, 32), 'elevation table (Table C.3)')
    >>> plt.close(fig)
    """
    az_table = lut.azimuth_table_deg(rule)
    fig, axes = plt.subplots(2, 1, figsize=(BOOK_WIDTH_IN, 9.5), gridspec_kw={"height_ratios": [1.6, 1]})
    im = axes[0].imshow(az_table, origin="lower", cmap="twilight", vmin=0, vmax=90)
    axes[0].set_xlabel("code of the Y face (2 or 4)")
    axes[0].set_ylabel("code of the X face (1 or 3)")
    axes[0].set_title("azimuth table; white: undefined")
    fig.colorbar(im, ax=axes[0], label="angle within the quadrant (°)")
    axes[1].bar(np.arange(20), lut.elevation_table_deg(), color="tab:blue", label="package")
    axes[1].plot(np.arange(20), td.C3_ELEVATION_DEG, "k.", label="Table C.3 (thesis)")
    axes[1].xaxis.set_major_locator(MaxNLocator(integer=True))
    axes[1].set_xlabel("code of face 5 (or 6)")
    axes[1].set_ylabel("elevation (°)")
    axes[1].legend()
    axes[1].set_title("elevation table (Table C.3)")
    fig.tight_layout()
    return fig


def rule_azimuth_error_map(step_deg=2.0, ax=None):
    """Absolute azimuth error of the sec. 5.3.2 rules with exact angles, over azimuth and elevation.

    Parameters
    ----------
    step_deg : float
        Grid step, deg (azimuth 0...360, elevation -88...88).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (the figure returned is its figure); default a new figure of the book's width.

    Returns
    -------
    matplotlib.figure.Figure
        The map (deg) and its colour bar.

    See Also
    --------
    pilsencube.evaluate.exact_rule_azimuth_error_deg

    References
    ----------
    Karel 2013, sec. 5.3.2 (the azimuth rules).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.rule_azimuth_error_map(step_deg=10.0)
    >>> len(fig.axes), fig.axes[1].get_ylabel()  # the map and its colour bar
    (2, '|azimuth error| (°)')
    >>> plt.close(fig)
    """
    grid_az, grid_el = np.meshgrid(np.arange(0.0, 360.0, step_deg), np.arange(-88.0, 89.0, step_deg))
    az_err = evaluate.exact_rule_azimuth_error_deg(grid_az, grid_el)
    fig, ax = _figure(ax, (BOOK_WIDTH_IN, 3.6))
    # Rasterised, cells without edges: as SVG vector cells the mesh showed grey seams between them.
    mesh = ax.pcolormesh(grid_az, grid_el, np.abs(az_err), cmap="magma", shading="auto", edgecolors="none",
                         linewidth=0, antialiased=False, rasterized=True)
    fig.colorbar(mesh, ax=ax, label="|azimuth error| (°)")
    ax.set_xticks(range(0, 361, 90))
    ax.set_yticks(range(-90, 91, 45))
    ax.set_xlabel("azimuth (°)")
    ax.set_ylabel("elevation (°)")
    ax.set_title("The azimuth rule's error with exact angles\n(no quantisation, no noise)", fontsize="medium")
    return fig


def error_maps(panels, vmax=45.0):
    """Angular error over the true direction for several studies, one stacked panel each.

    Parameters
    ----------
    panels : sequence of (dict, str, str)
        ``(study, body, title)``: an :func:`pilsencube.evaluate.error_study` result, ``"sun"`` (sunlit
        scenes only) or ``"earth"``, and the panel's title.
    vmax : float
        Top of the colour scale, deg.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel (see :func:`error_map`), each with its colour bar.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> study = {"eclipsed": np.array([False, True]), "sun_true_az": np.array([0.0, 90.0]),
    ...          "sun_true_el": np.array([0.0, 45.0]), "sun_error_deg": np.array([1.5, 3.0])}
    >>> fig = plotting.error_maps([(study, "sun", "Sun, vector method")])
    >>> len(fig.axes), fig.axes[0].get_title()  # the panel and its colour bar
    (2, 'Sun, vector method')
    >>> plt.close(fig)
    """
    fig, axes = plt.subplots(len(panels), 1, figsize=(BOOK_WIDTH_IN, 3.1 * len(panels)), squeeze=False)
    for ax, (study, body, title) in zip(axes[:, 0], panels):
        keep = ~study["eclipsed"] if body == "sun" else np.ones(study["eclipsed"].shape, bool)
        error_map(study[f"{body}_true_az"][keep], study[f"{body}_true_el"][keep], study[f"{body}_error_deg"][keep],
                  ax=ax, vmax=vmax, title=title)
    fig.tight_layout()
    return fig


def bound_maps(panels, vmin=1e-3, vmax=10.0):
    """The Cramér-Rao bound over the true direction, one stacked panel each, on a logarithmic colour scale.

    Parameters
    ----------
    panels : sequence of (az_deg, el_deg, bound_deg, title)
        Directions (deg, arrays of shape (N,)) and the bound there (deg; NaN: undetermined, drawn as grey
        crosses), and the panel's title.
    vmin, vmax : float
        Range of the colour scale, deg.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel, each with its colour bar.

    References
    ----------
    S. M. Kay, *Fundamentals of Statistical Signal Processing: Estimation Theory*, 1993 (the bound).

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> az, el = np.array([0.0, 90.0]), np.array([0.0, 45.0])
    >>> fig = plotting.bound_maps([(az, el, np.array([0.02, np.nan]), "Sun")])
    >>> len(fig.axes), fig.axes[1].get_ylabel()
    (2, 'bound (°)')
    >>> plt.close(fig)
    """
    fig, axes = plt.subplots(len(panels), 1, figsize=(6.9, 3.0 * len(panels)), squeeze=False)
    for ax, (az, el, bound, title) in zip(axes[:, 0], panels):
        ok = np.isfinite(bound)
        sc = ax.scatter(az[ok], el[ok], c=np.clip(bound[ok], vmin, vmax), s=6, cmap="viridis",
                        norm=LogNorm(vmin=vmin, vmax=vmax))
        if (~ok).any():
            ax.scatter(az[~ok], el[~ok], marker="x", s=5, color="0.6", lw=0.5, label="undetermined")
            ax.legend(loc="lower right", fontsize="small")
        fig.colorbar(sc, ax=ax, label="bound (°)")
        ax.set_xlim(0, 360)
        ax.set_ylim(-90, 90)
        ax.set_xticks(range(0, 361, 90))
        ax.set_yticks(range(-90, 91, 45))
        ax.set_xlabel("true azimuth (°)")
        ax.set_ylabel("true elevation (°)")
        ax.set_title(title)
    fig.tight_layout()
    return fig


#: :func:`estimator_medians` draws no bar for an estimator that determines fewer scenes than this leaves.
MOSTLY_UNDETERMINED = 0.99


def estimator_medians(tables, body="sun"):
    """Median angular error of each estimator next to the bound, per circuit, on a logarithmic axis.

    An estimator that leaves more than :data:`MOSTLY_UNDETERMINED` of the scenes undetermined gets no
    bar: the median of the few it determines says nothing about it.

    Parameters
    ----------
    tables : mapping
        Circuit name -> rows of :func:`pilsencube.evaluate.estimator_table` (each with ``method`` and,
        for ``body``, ``median`` in deg and ``undetermined``, a fraction); every table lists the same
        methods in the same order.
    body : {"sun", "earth"}
        Whose errors.

    Returns
    -------
    matplotlib.figure.Figure
        One group of bars per method, one bar per circuit, median error in deg.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> rows = [{"method": "vector", "sun": {"median": 2.0, "undetermined": 0.0}},
    ...         {"method": "least_squares", "sun": {"median": 0.5, "undetermined": 0.0}}]
    >>> fig = plotting.estimator_medians({"thesis circuit": rows})
    >>> [t.get_text() for t in fig.axes[0].get_xticklabels()], fig.axes[0].get_ylabel()
    (['vector', 'least squares'], 'median Sun error (°)')
    >>> plt.close(fig)
    """
    fig, ax = plt.subplots(figsize=(6.9, 3.4))
    names = [r["method"] for r in next(iter(tables.values()))]
    width = 0.8 / len(tables)
    for k, (circuit, rows) in enumerate(tables.items()):
        values = [np.nan if r[body].get("undetermined", 0.0) > MOSTLY_UNDETERMINED else r[body]["median"]
                  for r in rows]
        x = np.arange(len(rows)) + (k - (len(tables) - 1) / 2) * width
        ax.bar(x, np.nan_to_num(values, nan=0.0), width, label=circuit)
    ax.set_xticks(range(len(names)), [n.replace("_", " ") for n in names])
    ax.set_yscale("log")
    ax.set_ylabel(f"median {'Sun' if body == 'sun' else 'Earth'} error (°)")
    ax.legend(title="circuit", fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def assumption_errors(values, errors, xlabel, ax=None, title=""):
    """Median error against a wrong assumption (albedo, Earth temperature or altitude), one line per curve.

    Parameters
    ----------
    values : array_like, shape (K,)
        The assumed value on the x axis (its unit in ``xlabel``).
    errors : mapping
        Label -> median errors (deg), one per value (NaN: none determined, a gap in the line).
    xlabel : str
        The x axis's label, with the unit.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure of the book's width (:data:`BOOK_WIDTH_IN`).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure
        The axes' figure; median error (deg) on a log scale.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube import plotting
    >>> fig = plotting.assumption_errors([0.2, 0.3, 0.4], {"vector": [3.0, 1.0, 2.5]}, "assumed albedo (dimensionless)")
    >>> fig.axes[0].get_xlabel(), fig.axes[0].get_yscale()
    ('assumed albedo (dimensionless)', 'log')
    >>> plt.close(fig)
    """
    ax = _axes(ax)
    for label, curve in errors.items():
        ax.plot(values, curve, marker="o", label=label)
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("median error (°)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    ax.set_title(title)
    return ax.figure
