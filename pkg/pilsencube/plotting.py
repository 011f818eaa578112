"""Reusable figures for the book. Every function draws on ``ax`` (a new figure if omitted) and returns it."""
import matplotlib.pyplot as plt
import numpy as np

from . import detectors as det
from . import thesis_data as td
from .constants import EARTH_TEMPERATURE_K, SUN_SOLID_ANGLE_SR, SUN_TEMPERATURE_K
from .spectra import am0_spectrum, planck_radiance

COLORS = {"epd": "tab:purple", "bpw": "tab:green", "tps": "tab:red", "thesis": "k", "physical": "tab:blue"}


def _axes(ax, **subplot_kw):
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4), **subplot_kw)
    return ax


def blackbody_curves(ax=None):
    """Spectral exitance of the Sun's photosphere and of the Earth (thesis fig. A.1), log-log."""
    ax = _axes(ax)
    lam = np.geomspace(0.1e-6, 100e-6, 800)
    for temperature, label in ((SUN_TEMPERATURE_K, "Sun"), (EARTH_TEMPERATURE_K, "Earth")):
        ax.loglog(lam * 1e6, np.pi * planck_radiance(lam, temperature) * 1e-6, label=f"{label}, {temperature:.0f} K")
    ax.set_xlabel("wavelength (µm)")
    ax.set_ylabel("spectral exitance (W m⁻² µm⁻¹)")
    ax.set_ylim(1e-2, 1e9)
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return ax


def am0_with_bands(ax=None):
    """The AM0 spectrum used by the package, a 5772 K blackbody at 1 AU, and each detector's relative response."""
    ax = _axes(ax)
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
    twin.set_ylabel("relative response")
    twin.set_ylim(0, 1.05)
    lines = ax.get_legend_handles_labels()
    fills = twin.get_legend_handles_labels()
    ax.legend(lines[0] + fills[0], lines[1] + fills[1], loc="upper right", fontsize="small")
    return ax


def spectral_responses(axes=None):
    """Three panels: each detector's spectral response curve with the datasheet points it was built from."""
    if axes is None:
        _, axes = plt.subplots(1, 3, figsize=(11, 3.3))
    ranges = {"epd": (200e-9, 450e-9), "bpw": (300e-9, 1000e-9), "tps": (3e-6, 20e-6)}
    for ax, (key, d) in zip(axes, det.DETECTORS.items()):
        lam = np.linspace(*ranges[key], 600)
        scale = 1e6 if d.kind == "thermopile" else 1e9
        ax.plot(lam * scale, d.spectral_response(lam), color=COLORS[key])
        ax.set_title(d.name)
        ax.set_xlabel("wavelength (µm)" if d.kind == "thermopile" else "wavelength (nm)")
        ax.set_ylabel("transmittance" if d.kind == "thermopile" else "responsivity (A/W)")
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
        ax.legend(fontsize="small")
    return axes


def angular_responses(ax=None):
    """Datasheet angular responses of the three detectors, and Table C.1's Sun column normalised."""
    ax = _axes(ax)
    angle = np.linspace(0, 90, 181)
    for key, d in det.DETECTORS.items():
        ax.plot(angle, d.relative_sensitivity(angle), color=COLORS[key], label=f"{d.name} (datasheet)")
    for name, marker in (("EPD", "o"), ("BPW", "s")):
        column = td.C1_CURRENT_A[(name, "sun")]
        ax.plot(td.C1_ANGLE_DEG, column / column[0], marker, mfc="none", color="k", label=f"Table C.1 {name} Sun / I(0°)")
    ax.set_xlabel("angle of incidence (°)")
    ax.set_ylabel("relative sensitivity")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    return ax


def currents_vs_angle(thesis, physical, ax=None, title=""):
    """One detector and source: Table C.1 (thesis) and the physical model, currents vs angle, log scale."""
    ax = _axes(ax)
    ax.semilogy(td.C1_ANGLE_DEG, thesis, "o-", color=COLORS["thesis"], ms=4, label="thesis (Table C.1)")
    ax.semilogy(td.C1_ANGLE_DEG, physical, "s-", color=COLORS["physical"], ms=4, label="physical model")
    ax.set_xlabel("angle (°)")
    ax.set_ylabel("current (A)")
    ax.set_title(title)
    ax.legend(fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def tps_calibration_curve(ax=None):
    """The TPS 230 datasheet output table (thesis fig. 3.5) and the package's calibrated radiometric curve."""
    ax = _axes(ax)
    t_c = np.linspace(-60, 140, 201)
    ax.plot(t_c, det.tps_output_V(det.tps_band_radiance(t_c + 273.15)) * 1e3, color=COLORS["physical"],
            label="radiometric model (calibrated)")
    ax.plot(td.TPS230_TABLE_OBJECT_C, td.TPS230_TABLE_OUTPUT_V * 1e3, "ko", ms=4, label="datasheet table (sensor 25 °C)")
    ax.set_xlabel("object temperature (°C)")
    ax.set_ylabel("output (mV)")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def tps_apparent_temperature(angle_deg, thesis_C, physical_C, ax=None):
    """Apparent Earth temperature seen by the TPS vs the face's angle from nadir (thesis fig. 5.2)."""
    ax = _axes(ax)
    ax.plot(angle_deg, thesis_C, color=COLORS["thesis"], label="thesis (script D.4)")
    ax.plot(angle_deg, physical_C, color=COLORS["physical"], label="physical model")
    ax.axhline(td.TVIS_EARTH_C, color="0.5", ls=":", label="TvisEarth (thesis)")
    ax.set_xlabel("angle between face normal and nadir (°)")
    ax.set_ylabel("apparent temperature (°C)")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def noise_budget_bars(budgets, ax=None, terms=None):
    """Horizontal stacked bars: each bar one budget, its length the total rms noise (uV), each segment
    a term's share of the total variance."""
    from .noise import TERMS

    terms = TERMS if terms is None else terms
    ax = _axes(ax)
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
        ax.text(total, y, f" {total:.3g} µV", va="center", fontsize="small")
    ax.set_xlabel("rms noise at the preamp input, one conversion (µV); segments: share of the variance")
    ax.set_xlim(0, left.max() * 1.3)
    ax.invert_yaxis()
    ax.legend(fontsize="small", loc="lower right")
    return ax


def adc_voltage_vs_angle(angle_deg, curves, reference_V, ax=None, title=""):
    """Voltage at the ADC against angle for several signal paths, with the ADC's range shaded."""
    ax = _axes(ax)
    for label, (volts, style) in curves.items():
        ax.plot(angle_deg, volts, style, label=label)
    ax.axhspan(0, reference_V, color="tab:green", alpha=0.08, label="ADC range")
    ax.axhline(reference_V, color="tab:green", lw=0.8)
    ax.axhline(0, color="tab:green", lw=0.8)
    ax.set_xlabel("angle (°)")
    ax.set_ylabel("voltage at the ADC (V)")
    ax.set_title(title)
    ax.legend(fontsize="small")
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
    """RGB per face: the Sun's share in yellow, albedo in blue, Earth infrared in red, each 0...1."""
    sun = np.clip(np.asarray(sun_level, float), 0, 1)[..., None] * np.array([1.0, 0.85, 0.1])
    alb = np.clip(np.asarray(albedo_level, float), 0, 1)[..., None] * np.array([0.2, 0.45, 1.0])
    ir = np.clip(np.asarray(ir_level, float), 0, 1)[..., None] * np.array([0.85, 0.15, 0.1])
    base = np.array([0.93, 0.93, 0.93])
    mix = base * (1 - np.clip(sun + alb + ir, 0, 1).max(axis=-1, keepdims=True)) + sun + alb + ir
    return np.clip(mix, 0, 1)


def draw_cube(ax, colors=None, sun=None, nadir=None, earth_radius_deg=None, rotation=None, labels=True, title=""):
    """A 3-D cube with numbered faces (thesis fig. 5.3 frame), optional Sun and nadir arrows.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
    colors : (6, 3) array, optional
        Face colours (see :func:`face_colors`).
    sun, nadir : (3,) arrays, optional
        Body-frame directions, drawn as arrows (orange: Sun, blue: nadir).
    earth_radius_deg : float, optional
        Draw the Earth's disk edge around the nadir arrow.
    rotation : (3, 3) array, optional
        Body-to-display rotation (identity: body axes as drawn).
    """
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    r = np.eye(3) if rotation is None else np.asarray(rotation)
    colors = np.full((6, 3), 0.9) if colors is None else np.asarray(colors)
    polys = [np.array(_CUBE_VERTS[f], float) @ r.T * 0.5 for f in range(1, 7)]
    ax.add_collection3d(Poly3DCollection(polys, facecolors=colors, edgecolors="k", linewidths=0.8, alpha=0.95))
    if labels:
        from .geometry import FACE_NORMALS

        for f, n in enumerate(FACE_NORMALS @ r.T, start=1):
            ax.text(*(0.8 * n), str(f), ha="center", va="center", fontsize=11, weight="bold")
    for vec, color, label in ((sun, "orange", "Sun"), (nadir, "tab:blue", "nadir")):
        if vec is None:
            continue
        v = np.asarray(vec, float) @ r.T
        v = v / np.linalg.norm(v)
        ax.quiver(0, 0, 0, *(1.4 * v), color=color, lw=2, arrow_length_ratio=0.12)
        ax.text(*(1.55 * v), label, color=color)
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
    """Points (points, 3) on the Earth's apparent edge: a circle ``earth_radius_deg`` around nadir."""
    n = np.asarray(nadir, float) / np.linalg.norm(nadir)
    a = np.cross(n, [1, 0, 0] if abs(n[0]) < 0.9 else [0, 1, 0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    t = np.linspace(0, 2 * np.pi, points)
    rho = np.radians(earth_radius_deg)
    return radius * (np.cos(rho) * n[None] + np.sin(rho) * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b))


def quantization_staircase(quantizer, curve_angle_deg, curve_values, ax=None, log=False, title=""):
    """A detector's reading against angle with its 5 deg thresholds and the codes they give."""
    ax = _axes(ax)
    plot = ax.semilogy if log else ax.plot
    plot(curve_angle_deg, curve_values, color="k", lw=1.2, label="reading")
    angles = np.arange(0, 91, 5)
    for angle, t in zip(angles, quantizer.thresholds):
        ax.axhline(t, color="0.8", lw=0.6) if (not log or t > 0) else None
    codes = quantizer.code(curve_values)
    twin = ax.twinx()
    twin.step(curve_angle_deg, codes, where="post", color="tab:red", lw=1, label="code")
    twin.set_ylabel("code k", color="tab:red")
    twin.set_ylim(-0.5, 19.5)
    ax.set_xlabel("angle (°)")
    ax.set_ylabel(f"reading ({quantizer.unit})")
    ax.set_title(title or quantizer.name)
    return ax


def error_map(az_deg, el_deg, error_deg, ax=None, vmax=45.0, title=""):
    """Angular error (colour) over the true direction's azimuth and elevation; undetermined as grey crosses."""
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
        ax.legend(loc="lower right", fontsize="small")
    return ax


def flowchart(steps, ax=None, title=""):
    """A top-to-bottom flow chart: ``steps`` is a list of (text, kind) with kind "box" or "decision"."""
    ax = _axes(ax)
    n = len(steps)
    for i, (text, kind) in enumerate(steps):
        y = n - i
        style = dict(boxstyle="round,pad=0.4", fc="#e8f0fe", ec="k") if kind == "box" else \
            dict(boxstyle="sawtooth,pad=0.4", fc="#fff4d6", ec="k")
        ax.text(0.5, y, text, ha="center", va="center", fontsize=8.5, bbox=style, wrap=True)
        if i < n - 1:
            ax.annotate("", xy=(0.5, y - 0.62), xytext=(0.5, y - 0.38), arrowprops=dict(arrowstyle="->"))
    ax.set_xlim(0, 1)
    ax.set_ylim(0.3, n + 0.7)
    ax.axis("off")
    ax.set_title(title)
    return ax
