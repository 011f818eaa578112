"""Figures of the chapter "A day in orbit": each function builds a figure for the book's 688-px column.

Every function takes arrays the :mod:`pilsencube.orbit` functions return and returns the
:class:`matplotlib.figure.Figure`; every axis label carries its unit. Times on the axes are minutes or
hours from the first sample. No text under 9 pt (the book's smallest, readable at the column's width
when the figure is shown as SVG); the thousands of points of a day or an orbit are rasterized inside
the SVG (at ``RASTER_DPI``) so that the file stays small. A view on top of the package: nothing
imports it.
"""
import matplotlib.pyplot as plt
import numpy as np

from .geometry import angle_between_deg
from .orbit import seconds_since

WIDTH_IN = 6.9  # the book's column (plotting.BOOK_WIDTH_IN)
FONT_PT = 9.0  # the smallest text (plotting.BOOK_MIN_FONT_PT)
RASTER_DPI = 110  # the rasterized points: 1.6 pixels per point of the column on a phone
#: Faces 1-6: six hues that stay apart for colour-blind readers too (Okabe & Ito), face 6 (nadir) black.
FACE_COLORS = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#000000")
SUN_COLOR, NADIR_COLOR = "#E69F00", "#0072B2"
SHADE = {"color": "0.85", "lw": 0}
AXIS_COLORS = ("#0072B2", "#E69F00", "#009E73")  # rotations about body X, Y, Z
METHOD_STYLES = ({"color": "#0072B2"}, {"color": "#D55E00", "ls": "--"}, {"color": "#009E73", "ls": ":"})


def _minutes(t):
    t = np.asarray(t)
    return seconds_since(t, t.reshape(-1)[0]) / 60.0


def _shade_eclipse(ax, x, eclipsed, label=True):
    """Grey bands where ``eclipsed`` is True."""
    eclipsed = np.asarray(eclipsed, dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], eclipsed.astype(int), [0]])))
    for k, (start, stop) in enumerate(zip(edges[::2], edges[1::2])):
        ax.axvspan(x[start], x[min(stop, len(x) - 1)], **SHADE, label="eclipse" if label and k == 0 else None, zorder=0)


def ground_track(lat_deg, lon_deg, sunlit, title=""):
    """The point below the cube on a longitude-latitude grid, sunlit and eclipsed parts in two colours.

    Parameters
    ----------
    lat_deg, lon_deg : array_like
        Geodetic latitude and longitude, deg (:func:`pilsencube.orbit.ground_track`).
    sunlit : array_like
        Fraction of the Sun's light reaching the cube, 0...1 (:func:`pilsencube.orbit.sunlit_fraction`).
    """
    fig, ax = plt.subplots(figsize=(WIDTH_IN, 3.8), dpi=RASTER_DPI)
    lon = np.asarray(lon_deg, dtype=float)
    lat = np.asarray(lat_deg, dtype=float)
    dark = np.asarray(sunlit) < 0.5
    ax.scatter(lon[~dark], lat[~dark], s=1.5, color=SUN_COLOR, label="sunlit", rasterized=True)
    ax.scatter(lon[dark], lat[dark], s=1.5, color="#1f2a60", label="in the Earth's shadow", rasterized=True)
    ax.set_xlim(-180, 180)
    ax.set_ylim(-90, 90)
    ax.set_xticks(np.arange(-180, 181, 60))
    ax.set_yticks(np.arange(-90, 91, 30))
    ax.set_xlabel("longitude (°)")
    ax.set_ylabel("latitude (°)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=FONT_PT, markerscale=6)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def beta_and_eclipse_over_time(days, beta_deg, eclipse_fraction, title=""):
    """The beta angle and the fraction of each orbit in shadow, over days.

    Parameters
    ----------
    days : array_like
        Days from the start.
    beta_deg : array_like
        The Sun's angle from the orbit plane, deg.
    eclipse_fraction : dict of str -> array_like
        Fractions of the orbit in shadow (0...1) to draw, by label.
    """
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(WIDTH_IN, 4.8), sharex=True)
    top.plot(days, beta_deg, color="#D55E00")
    top.axhline(0, color="k", lw=0.5)
    top.set_ylabel("β angle (°)")
    top.grid(alpha=0.3)
    for k, (label, fraction) in enumerate(eclipse_fraction.items()):
        bottom.plot(days, 100 * np.asarray(fraction), label=label, **METHOD_STYLES[k % len(METHOD_STYLES)])
    bottom.set_xlabel("time (days)")
    bottom.set_ylabel("orbit in shadow (%)")
    bottom.grid(alpha=0.3)
    bottom.legend(fontsize=FONT_PT)
    top.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def eclipse_timeline(t, sunlit, zoom=None, title=""):
    """The fraction of sunlight reaching the cube over time, with a zoom on one shadow entry.

    Parameters
    ----------
    t : array_like of datetime64
    sunlit : dict of str -> array_like
        Sunlit fraction (0...1) by shadow model (e.g. "cylindrical", "conical").
    zoom : (array_like of datetime64, dict of str -> array_like), optional
        Finer samples of a short window (e.g. 1 s around a shadow entry) for the right panel, seconds
        from the window's start; default: the same samples around the first entry.
    """
    x = _minutes(t)
    fig, (whole, right) = plt.subplots(1, 2, figsize=(WIDTH_IN, 3.0), gridspec_kw={"width_ratios": [2.2, 1]})
    for label, fraction in sunlit.items():
        whole.plot(x / 60, fraction, label=label, lw=1)
    if zoom is None:
        first = np.asarray(next(iter(sunlit.values())))
        entries = np.flatnonzero((first[:-1] >= 0.5) & (first[1:] < 0.5))
        centre = entries[0] if entries.size else 0
        window = slice(max(centre - 5, 0), centre + 6)
        zoom = (np.asarray(t)[window], {label: np.asarray(f)[window] for label, f in sunlit.items()})
    zoom_x = _minutes(zoom[0]) * 60
    for label, fraction in zoom[1].items():
        right.plot(zoom_x, fraction, ".-", ms=3, label=label, lw=1)
    whole.set_xlabel("time (h)")
    right.set_xlabel("time in the window (s)")
    whole.set_ylabel("sunlight on the cube (fraction)")
    right.set_title("one entry into the shadow", fontsize=FONT_PT)
    for ax in (whole, right):
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    right.legend(fontsize=FONT_PT, loc="lower left")
    whole.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig


def readings_over_time(t, readings, eclipsed=None, title=""):
    """The 18 readings along an orbit: EPD and BPW photocurrents and TPS temperatures, one line per face.

    Parameters
    ----------
    t : array_like of datetime64
    readings : pilsencube.Readings
        Shape ``(len(t), 6)``.
    eclipsed : array_like of bool, optional
        Shaded where True.
    """
    x = _minutes(t)
    fig, axes = plt.subplots(3, 1, figsize=(WIDTH_IN, 7.2), sharex=True, dpi=RASTER_DPI)
    rows = ((readings.epd_A * 1e6, "EPD-365 current (µA)"), (readings.bpw_A * 1e6, "BPW 21 current (µA)"),
            (readings.tps_C, "TPS 230 reading (°C)"))
    for ax, (values, label) in zip(axes, rows):
        if eclipsed is not None:
            _shade_eclipse(ax, x, eclipsed, label=ax is axes[0])
        for face in range(6):
            ax.plot(x, values[:, face], color=FACE_COLORS[face], lw=0.9, label=f"face {face + 1}",
                    rasterized=True)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (min)")
    axes[0].set_title(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, ncol=7, fontsize=FONT_PT, loc="lower center", handlelength=1.5,
               columnspacing=1.0)
    for line in fig.legends[0].get_lines():
        line.set_linewidth(2.5)
    return fig


def directions_over_time(t, sun_true, sun_est, nadir_true, nadir_est, eclipsed=None, title=""):
    """Estimated and true Sun and nadir in the body frame over time (elevations) and their angular errors.

    Parameters
    ----------
    t : array_like of datetime64
    sun_true, sun_est, nadir_true, nadir_est : array_like, shape (len(t), 3)
        Body-frame unit vectors; estimates NaN where undetermined.
    eclipsed : array_like of bool, optional
    """
    x = _minutes(t)
    fig, axes = plt.subplots(3, 1, figsize=(WIDTH_IN, 6.6), sharex=True, dpi=RASTER_DPI)

    def elevation(v):
        v = np.asarray(v, dtype=float)
        return np.degrees(np.arctan2(v[:, 2], np.hypot(v[:, 0], v[:, 1])))

    for ax, (true, est, name) in zip(axes[:2], ((sun_true, sun_est, "Sun"), (nadir_true, nadir_est, "nadir"))):
        if eclipsed is not None:
            _shade_eclipse(ax, x, eclipsed, label=ax is axes[0])
        ax.plot(x, elevation(true), color="k", lw=1, label="true" if ax is axes[0] else None)
        ax.plot(x, elevation(est), ".", ms=1.5, color=SUN_COLOR if name == "Sun" else NADIR_COLOR,
                label=f"{name}, estimated", rasterized=True)
        ax.set_ylabel(f"{name} elevation (°)")
        ax.set_ylim(-95, 95)
        ax.grid(alpha=0.3)
    if eclipsed is not None:
        _shade_eclipse(axes[2], x, eclipsed)
    axes[2].semilogy(x, angle_between_deg(sun_est, sun_true), ".", ms=1.5, color=SUN_COLOR, label="Sun",
                     rasterized=True)
    axes[2].semilogy(x, angle_between_deg(nadir_est, nadir_true), ".", ms=1.5, color=NADIR_COLOR,
                     label="nadir", rasterized=True)
    axes[2].set_ylabel("angular error (°)")
    axes[2].set_xlabel("time (min)")
    axes[2].grid(alpha=0.3, which="both")
    axes[0].set_title(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    handles, labels = [sum(pair, []) for pair in zip(*(ax.get_legend_handles_labels() for ax in axes[:2]))]
    fig.legend(handles, labels, ncol=4, fontsize=FONT_PT, loc="lower center", markerscale=6)
    return fig


def attitude_errors(t, errors_deg, eclipsed=None, title=""):
    """The three-axis attitude error over time (first entry) and histograms of the total error (all entries).

    Parameters
    ----------
    t : array_like of datetime64
    errors_deg : dict of str -> array_like, shape (len(t), 3)
        :func:`pilsencube.orbit.attitude_error_deg` by method label (NaN where undetermined).
    eclipsed : array_like of bool, optional
    """
    x = _minutes(t)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(WIDTH_IN, 6.0), gridspec_kw={"height_ratios": [1.3, 1]},
                                      dpi=RASTER_DPI)
    first_label, first = next(iter(errors_deg.items()))
    if eclipsed is not None:
        _shade_eclipse(top, x, eclipsed)
    for k, axis in enumerate(("about body X", "about body Y", "about body Z")):
        top.plot(x, np.asarray(first)[:, k], ".", ms=1.2, label=axis, color=AXIS_COLORS[k], rasterized=True)
    top.set_xlabel("time (min)")
    top.set_ylabel("attitude error (°)")
    top.set_title(f"{title}: {first_label}" if title else first_label, fontsize=10)
    top.grid(alpha=0.3)
    top.legend(fontsize=FONT_PT, ncol=2, loc="upper center", markerscale=6)  # over the eclipse, if any
    totals = {label: np.linalg.norm(np.asarray(e), axis=-1) for label, e in errors_deg.items()}
    finite = np.concatenate([v[np.isfinite(v)] for v in totals.values()])
    top_edge = np.percentile(finite, 99.5) if finite.size else 1.0
    bins = np.linspace(0, top_edge, 60)
    for k, (label, total) in enumerate(totals.items()):
        ok = total[np.isfinite(total)]
        bottom.hist(ok, bins=bins, histtype="step", lw=1.3, label=f"{label}: median {np.median(ok):.2f}°",
                    **METHOD_STYLES[k % len(METHOD_STYLES)])
    bottom.set_xlabel("total attitude error (°)")
    bottom.set_ylabel("samples (count)")
    bottom.grid(alpha=0.3)
    bottom.legend(fontsize=FONT_PT)
    fig.tight_layout()
    return fig


def eclipse_fraction_curves(altitudes_km, beta_deg, analytic, sampled, title="", sampled_beta_deg=None):
    """Fraction of the orbit in shadow against beta, one line per altitude: analytic lines, sampled markers.

    Parameters
    ----------
    altitudes_km : array_like, shape (A,)
    beta_deg : array_like, shape (B,)
    analytic : dict of str -> array_like, shape (A, B)
        By shadow model, :func:`pilsencube.orbit.eclipse_fraction` analytic.
    sampled : dict of str -> array_like, shape (A, B')
        The same sampled, at ``sampled_beta_deg``.
    sampled_beta_deg : array_like, shape (B',), optional
        Where ``sampled`` was computed; default ``beta_deg[::k]``, the step ``k`` that gives ``B'`` values.
    """
    fig, ax = plt.subplots(figsize=(WIDTH_IN, 4.4))
    beta = np.asarray(beta_deg, dtype=float)
    styles = {"cylindrical": "-", "conical": ":"}
    for label, values in analytic.items():
        for k, h in enumerate(altitudes_km):
            ax.plot(beta, 100 * np.asarray(values)[k], styles.get(label, "-"), color=f"C{k}",
                    label=f"{h:.0f} km" if label == next(iter(analytic)) else None)
    for label, values in sampled.items():
        values = np.asarray(values)
        if sampled_beta_deg is None:
            step = next(k for k in range(1, len(beta) + 1) if len(beta[::k]) <= values.shape[1])
            where = beta[::step]
        else:
            where = np.asarray(sampled_beta_deg, dtype=float)
        if where.shape != values.shape[1:]:
            raise ValueError(f"sampled has {values.shape[1]} betas per altitude, sampled_beta_deg {where.size}")
        for k in range(len(altitudes_km)):
            ax.plot(where, 100 * values[k], "o" if label == "cylindrical" else "x",
                    color=f"C{k}", ms=4, mfc="none")
    ax.plot([], [], "k-", label="analytic, cylindrical")
    ax.plot([], [], "k:", label="analytic, conical")
    ax.plot([], [], "ko", mfc="none", ms=4, label="sampled orbit, cylindrical")
    ax.plot([], [], "kx", ms=4, label="sampled orbit, conical")
    ax.set_xlabel("β angle (°)")
    ax.set_ylabel("orbit in shadow (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=FONT_PT, ncol=4, loc="upper center", bbox_to_anchor=(0.5, -0.17))  # clear of the lines
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig
