"""Every public figure of pilsencube.plotting, drawn on Agg: its artists, labels (with units), titles."""
import inspect

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import PathCollection, PolyCollection, QuadMesh  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

import pilsencube as pc  # noqa: E402
from conftest import public_functions  # noqa: E402
from pilsencube import electronics as el, noise, plotting, quantize, thesis_data as td  # noqa: E402
from pilsencube.reproduce import c1_physical_currents_A  # noqa: E402

PUBLIC = public_functions(plotting)
pytestmark = pytest.mark.usefixtures("close_figures")


@pytest.fixture(scope="module")
def proposed():
    rng = np.random.default_rng(2013)
    sample = pc.Scene(sun=rng.normal(size=(400, 3)), nadir=rng.normal(size=(400, 3)))
    return el.electronics_for(pc.simulate(sample))


def _unit(label, unit):
    assert f"({unit})" in label, f"{label!r} lacks the unit ({unit})"


def test_every_public_function_has_a_test():
    assert len(PUBLIC) > 25 and "error_maps" in PUBLIC
    tested = {name[len("test_"):] for name in globals() if name.startswith("test_")}
    missing = sorted(set(PUBLIC) - tested)
    assert not missing, f"plotting functions without a test: {missing}"


FIGURE_FUNCTIONS = ("earth_angular_diameter", "view_factors", "albedo_and_earth_ir", "table_c1_currents",
                    "table_c2_snr", "thesis_circuit_adc_voltage", "proposed_circuit", "angle_uncertainty",
                    "body_frame_cube", "sources_on_cube", "tps_earth_vs_sun", "published_quantizers",
                    "thesis_flowcharts", "lookup_tables", "rule_azimuth_error_map", "error_maps")


def test_figure_functions_document_that_they_return_the_figure():
    assert set(FIGURE_FUNCTIONS) <= set(PUBLIC)
    for name in FIGURE_FUNCTIONS:
        doc = inspect.getdoc(getattr(plotting, name))
        assert "Returns\n-------\nmatplotlib.figure.Figure" in doc, name


# ------------------------------------------------------------------ panels (return the axes)
def test_blackbody_curves():
    ax = plotting.blackbody_curves(title="fig. A.1")
    assert len(ax.get_lines()) == 2
    assert ax.get_xscale() == ax.get_yscale() == "log"
    _unit(ax.get_xlabel(), "µm")
    _unit(ax.get_ylabel(), "W m⁻² µm⁻¹")
    assert ax.get_title() == "fig. A.1"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["Sun, 5772 K", "Earth, 288 K"]


def test_am0_with_bands():
    ax = plotting.am0_with_bands(title="AM0")
    twin = [a for a in ax.figure.axes if a is not ax][0]
    assert len(ax.get_lines()) == 2
    assert sum(isinstance(c, PolyCollection) for c in twin.collections) == 3  # one band per detector
    _unit(ax.get_ylabel(), "W m⁻² nm⁻¹")
    _unit(ax.get_xlabel(), "µm")
    assert len(ax.get_legend().get_texts()) == 5
    assert ax.get_title() == "AM0"


def test_spectral_responses():
    axes = plotting.spectral_responses()
    assert len(axes) == 3
    positions = [a.get_position() for a in axes]
    assert positions[0].y0 > positions[1].y0 > positions[2].y0  # stacked, not side by side
    assert [a.get_title() for a in axes] == [d.name for d in pc.detectors.DETECTORS.values()]
    _unit(axes[0].get_xlabel(), "nm")
    _unit(axes[2].get_xlabel(), "µm")
    _unit(axes[0].get_ylabel(), "A/W")
    for a in axes:
        assert a.get_legend() is not None


def test_angular_responses():
    ax = plotting.angular_responses(title="angular")
    assert len(ax.get_lines()) == 3 + 2
    _unit(ax.get_xlabel(), "°")
    _unit(ax.get_ylabel(), "dimensionless")
    assert ax.get_title() == "angular"


def test_currents_vs_angle():
    key = ("BPW", "sun")
    ax = plotting.currents_vs_angle(td.C1_CURRENT_A[key], c1_physical_currents_A()[key], title="BPW sun")
    assert len(ax.get_lines()) == 2 and ax.get_yscale() == "log"
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), td.C1_CURRENT_A[key])
    _unit(ax.get_ylabel(), "A")
    _unit(ax.get_xlabel(), "°")
    assert ax.get_title() == "BPW sun"


def test_tps_calibration_curve():
    ax = plotting.tps_calibration_curve(title="TPS")
    assert len(ax.get_lines()) == 2
    np.testing.assert_allclose(ax.get_lines()[1].get_ydata(), td.TPS230_TABLE_OUTPUT_V * 1e3)
    _unit(ax.get_xlabel(), "°C")
    _unit(ax.get_ylabel(), "mV")


def test_tps_apparent_temperature():
    angle = np.arange(0.0, 181.0, 5.0)
    ax = plotting.tps_apparent_temperature(angle, angle * 0 + 1.0, angle * 0 - 1.0, title="T")
    assert len(ax.get_lines()) == 3  # thesis, physical, TvisEarth
    _unit(ax.get_ylabel(), "°C")
    _unit(ax.get_xlabel(), "°")
    assert ax.get_title() == "T"


def test_noise_budget_bars():
    budgets = {"BPW (thesis)": noise.noise_budget("BPW", convention="thesis"),
               "BPW face-on": noise.noise_budget("BPW", td.C1_CURRENT_A[("BPW", "albedo")][0])}
    ax = plotting.noise_budget_bars(budgets, title="budgets")
    assert len(ax.patches) == len(budgets) * len(noise.TERMS)
    totals = [t.get_text() for t in ax.texts]
    assert len(totals) == 2 and all("µV" in t for t in totals)
    _unit(ax.get_xlabel(), "µV")
    assert ax.get_title() == "budgets"
    # A bar's length is the budget's total rms noise.
    widths = np.array([p.get_width() for p in ax.patches]).reshape(len(noise.TERMS), 2).sum(axis=0)
    rss = [np.sqrt(sum(float(b.get(t, 0.0)) ** 2 for t in noise.TERMS)) * 1e6 for b in budgets.values()]
    np.testing.assert_allclose(widths, rss, rtol=1e-12)


def test_adc_voltage_vs_angle():
    angle = np.linspace(0, 90, 10)
    ax = plotting.adc_voltage_vs_angle(angle, {"a": (angle / 90, "-"), "b": (angle / 45, "--")}, 2.5, title="ADC")
    assert len(ax.get_lines()) == 2 + 2  # the curves and the range's two edges
    assert len(ax.patches) == 1  # the shaded range
    _unit(ax.get_ylabel(), "V")
    assert ax.get_title() == "ADC"


def test_face_colors():
    c = plotting.face_colors(np.eye(6)[0], 0, 0)
    assert c.shape == (6, 3)
    np.testing.assert_allclose(c[0], [1.0, 0.85, 0.1])  # full Sun: yellow
    np.testing.assert_allclose(c[1], [0.93] * 3)  # nothing: the base grey


def test_draw_cube():
    ax = plt.figure().add_subplot(projection="3d")
    plotting.draw_cube(ax, sun=[1.0, 0, 0], nadir=[0, 0, -1.0], earth_radius_deg=60.0, title="cube")
    assert sum(isinstance(c, Poly3DCollection) for c in ax.collections) == 1
    texts = [t.get_text() for t in ax.texts]
    assert sorted(texts) == sorted(["1", "2", "3", "4", "5", "6", "Sun", "nadir"])
    assert len(ax.get_lines()) == 1  # the Earth's edge
    assert ax.get_title() == "cube"


def test_earth_edge():
    nadir = np.array([0.3, -0.2, -0.9])
    points = plotting.earth_edge(nadir, 66.0, radius=2.0, points=40)
    assert points.shape == (40, 3)
    np.testing.assert_allclose(np.linalg.norm(points, axis=-1), 2.0)
    np.testing.assert_allclose(pc.geometry.angle_between_deg(points / 2.0, nadir), 66.0, atol=1e-9)


def test_quantization_staircase():
    curves = quantize.model_curves("thesis")
    a, v = curves["tps"]
    ax = plotting.quantization_staircase(quantize.THESIS_QUANTIZERS["tps"], a[a <= 90], v[a <= 90])
    twin = [x for x in ax.figure.axes if x is not ax][0]
    assert len(ax.get_lines()) == 1 + len(quantize.THESIS_QUANTIZERS["tps"].thresholds)
    assert len(twin.get_lines()) == 1
    _unit(ax.get_ylabel(), "°C")
    assert "code" in twin.get_ylabel()
    assert ax.get_title() == "kvatps"


def test_error_map():
    az = np.array([10.0, 100.0, 200.0, 300.0])
    ax = plotting.error_map(az, np.zeros(4), np.array([1.0, 2.0, np.nan, 3.0]), title="map")
    scatter = [c for c in ax.collections if isinstance(c, PathCollection)]
    assert [len(c.get_offsets()) for c in scatter] == [3, 1]  # determined, undetermined
    assert len(ax.figure.axes) == 2  # and the colour bar
    _unit(ax.get_xlabel(), "°")
    _unit(ax.figure.axes[1].get_ylabel(), "°")
    assert ax.get_legend() is not None and ax.get_title() == "map"


def test_flowchart():
    ax = plotting.flowchart([("a", "box"), ("b?", "decision"), ("c", "box")], title="chart", fontsize=9)
    texts = [t.get_text() for t in ax.texts if t.get_text()]
    assert texts == ["a", "b?", "yes", "no", "skip", "c"]  # a decision has both branches, labelled
    assert sum(1 for t in ax.texts if not t.get_text()) == 3  # two arrows down, one to the "no" branch
    assert all(t.get_fontsize() == 9 for t in ax.texts if t.get_text())
    assert ax.get_title() == "chart"


def test_flowchart_no_branch_rejoins():
    steps = [("q?", "decision", "other", True), ("then", "box"), ("end", "box")]
    ax = plotting.flowchart(steps)
    assert [t.get_text() for t in ax.texts if t.get_text()] == ["q?", "yes", "no", "other", "then", "end"]
    assert sum(1 for t in ax.texts if not t.get_text()) == 4  # and back into the main column


# ------------------------------------------------------------------ figures (return the Figure)
def test_earth_angular_diameter():
    fig = plotting.earth_angular_diameter()
    assert isinstance(fig, Figure) and len(fig.axes) == 1
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 2
    x, y = ax.get_lines()[0].get_data()
    np.testing.assert_allclose(y, 2 * pc.earth.angular_radius_deg(x))
    _unit(ax.get_xlabel(), "km")
    _unit(ax.get_ylabel(), "°")
    assert len(ax.get_legend().get_texts()) == 2


def test_view_factors():
    fig = plotting.view_factors(altitudes_km=(400.0, 1000.0))
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 2
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["400 km", "1000 km"]
    y0 = ax.get_lines()[0].get_ydata()[0]
    assert y0 == pytest.approx((pc.constants.EARTH_RADIUS_M / (pc.constants.EARTH_RADIUS_M + 400e3)) ** 2, rel=1e-9)
    _unit(ax.get_xlabel(), "°")
    _unit(ax.get_ylabel(), "dimensionless")


def test_albedo_and_earth_ir():
    fig = plotting.albedo_and_earth_ir()
    top, bottom = fig.axes
    assert top.get_position().y0 > bottom.get_position().y0
    assert len(top.get_lines()) == 5 and len(bottom.get_lines()) == 5
    for ax in (top, bottom):
        _unit(ax.get_ylabel(), "W/m²")
        assert len(ax.get_legend().get_texts()) == 5
    _unit(top.get_xlabel(), "km")
    _unit(bottom.get_xlabel(), "°")
    assert "600 km" in bottom.get_title()


def test_table_c1_currents():
    fig = plotting.table_c1_currents()
    assert len(fig.axes) == 4
    assert [a.get_title() for a in fig.axes] == ["EPD albedo", "EPD sun", "BPW albedo", "BPW sun"]
    for ax in fig.axes:
        assert len(ax.get_lines()) == 2 and ax.get_yscale() == "log"
        _unit(ax.get_ylabel(), "A")
        for line in ax.get_lines():  # a zero current is left out, not clipped into a plunge off the axis
            y = np.asarray(line.get_ydata(), dtype=float)
            assert np.all(y[np.isfinite(y)] >= ax.get_ylim()[0])
        assert ax.get_xlim()[1] >= 90
    for ax in fig.axes[1::2]:  # the Sun panels say where their zero went
        assert any("0 A at 90°" in t.get_text() for t in ax.texts)


def test_table_c2_snr():
    fig = plotting.table_c2_snr()
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 2 * len(td.C2_SNR_DB)  # recomputed line and printed circles per column
    assert [t.get_text() for t in ax.get_legend().get_texts()] == list(td.C2_SNR_DB)
    _unit(ax.get_ylabel(), "dB")
    _unit(ax.get_xlabel(), "°")
    assert "Table C.2" in ax.get_title()


def test_thesis_circuit_adc_voltage():
    fig = plotting.thesis_circuit_adc_voltage()
    assert len(fig.axes) == 3
    epd, bpw, tps = fig.axes
    for ax in (epd, bpw):
        assert len(ax.get_lines()) == 4 + 2 and ax.get_yscale() == "symlog"
    assert len(tps.get_lines()) == 1 + 2
    assert np.all(tps.get_lines()[0].get_ydata() < 0)  # the thermopile's outputs are below the ADC's range
    for ax in fig.axes:
        _unit(ax.get_ylabel(), "V")
        assert len(ax.patches) == 1
    assert [a.get_title() for a in fig.axes] == ["EPD, thesis circuit", "BPW, thesis circuit", "TPS, thesis circuit"]


def test_proposed_circuit(proposed):
    fig = plotting.proposed_circuit(proposed)
    snr, volts = fig.axes
    assert len(snr.get_lines()) == 5
    _unit(snr.get_ylabel(), "dB")
    assert len(volts.get_lines()) == 5 + 2
    _unit(volts.get_ylabel(), "V")
    for line in volts.get_lines()[:5]:  # the proposed circuit keeps every reading inside the ADC's range
        y = line.get_ydata()
        assert np.all((y >= 0) & (y <= proposed.adc.reference_V))
    # One colour and style per detector and source, the same in both panels.
    look = [{line.get_label().split(" (")[0]: (line.get_color(), line.get_linestyle()) for line in ax.get_lines()}
            for ax in (snr, volts)]
    for label in ("EPD sun", "EPD albedo", "BPW sun", "BPW albedo", "TPS Earth"):
        assert look[0][label] == look[1][label], label
    assert len({look[0][label] for label in look[0]}) == 5


def test_angle_uncertainty(proposed):
    fig = plotting.angle_uncertainty(proposed)
    assert len(fig.axes) == 3
    assert [len(ax.get_lines()) for ax in fig.axes] == [4, 4, 3]  # curves and the 5 deg line
    for ax in fig.axes:
        assert ax.get_yscale() == "log"
        _unit(ax.get_ylabel(), "°")
        assert ax.get_legend() is not None
    _unit(fig.axes[-1].get_xlabel(), "°")


def test_body_frame_cube():
    fig = plotting.body_frame_cube(pc.azel_to_vector(30, 10), title="frame")
    (ax,) = fig.axes
    assert ax.name == "3d" and ax.get_title() == "frame"
    texts = [t.get_text() for t in ax.texts]
    assert "Sun" in texts
    assert sorted(t for t in texts if t.isdigit()) == ["1", "2", "3", "4", "5", "6"]  # all six faces
    grey = [t.get_text() for t in ax.texts if t.get_text().isdigit() and t.get_color() != "k"]
    assert len(grey) == 3  # the three faces turned away from the viewer


def test_sources_on_cube():
    fig = plotting.sources_on_cube()
    assert len(fig.axes) == 4 and all(ax.name == "3d" for ax in fig.axes)
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[:3] == ["one face: Sun along +X", "two faces: az 30°, el 0°", "three faces: az 30°, el 35°"]
    assert titles[3].startswith("the Earth: ") and titles[3].endswith(" faces lit")
    lit = int(titles[3].split()[2])
    assert 3 <= lit <= 6
    # Every face a Sun panel's Sun lights is turned towards the viewer (none hidden behind the cube).
    suns = (pc.azel_to_vector(0, 0), pc.azel_to_vector(30, 0), pc.azel_to_vector(30, 35))
    for ax, sun in zip(fig.axes[:3], suns):
        toward = pc.azel_to_vector(ax.azim, ax.elev)
        lit_faces = pc.FACE_NORMALS @ sun > 1e-9
        assert np.all(pc.FACE_NORMALS[lit_faces] @ toward > 0), ax.get_title()


def test_tps_earth_vs_sun():
    fig = plotting.tps_earth_vs_sun()
    ax = fig.axes[0]
    assert len(ax.get_lines()) == 4 + 1
    assert ax.get_lines()[-1].get_ydata()[0] == td.TVIS_EARTH_C
    _unit(ax.get_ylabel(), "°C")
    _unit(ax.get_xlabel(), "°")
    assert len(ax.get_legend().get_texts()) == 5


def test_published_quantizers():
    fig = plotting.published_quantizers("thesis")
    visible = [ax for ax in fig.axes if ax.axison and ax.get_title()]
    assert [ax.get_title() for ax in visible] == [q.name for q in quantize.THESIS_QUANTIZERS.values()]
    for ax in visible:
        assert ax.get_ylabel().startswith("reading (")


def test_thesis_flowcharts():
    fig = plotting.thesis_flowcharts()
    assert len(fig.axes) == 3
    for ax, (title, steps) in zip(fig.axes, plotting.THESIS_FLOWCHARTS.items()):
        assert ax.get_title() == title
        texts = [t.get_text() for t in ax.texts if t.get_text()]
        assert [s[0] for s in steps] == [t for t in texts if t not in ("yes", "no") and
                                         t not in [s[2] for s in steps if len(s) > 2]]
        decisions = sum(s[1] == "decision" for s in steps)
        assert decisions >= 1 and texts.count("yes") == texts.count("no") == decisions
        assert min(t.get_fontsize() for t in ax.texts if t.get_text()) >= plotting.BOOK_MIN_FONT_PT
    assert fig.get_figwidth() <= plotting.BOOK_WIDTH_IN  # the book's column
    (one,) = plotting.thesis_flowcharts(["E.3"]).axes
    assert one.get_title().startswith("E.3:")


def test_book_style():
    style = plotting.book_style(svg=False)
    assert style["figure.figsize"][0] <= plotting.BOOK_WIDTH_IN
    assert min(style[k] for k in style if k.endswith("size") and not k.startswith("figure.fig")) >= 9
    assert plt.rcParams["legend.fontsize"] >= plotting.BOOK_MIN_FONT_PT


def test_figures_fit_the_column():
    for fig in (plotting.blackbody_curves().figure, plotting.body_frame_cube(), plotting.sources_on_cube(),
                plotting.tps_earth_vs_sun(), plotting.published_quantizers(), plotting.lookup_tables()):
        assert fig.get_figwidth() <= plotting.BOOK_WIDTH_IN


def test_lookup_tables():
    fig = plotting.lookup_tables("thesis")
    table_ax, bars_ax = fig.axes[0], fig.axes[1]
    (image,) = table_ax.images
    assert image.get_array().shape == (32, 32)
    assert len(bars_ax.patches) == 20
    np.testing.assert_allclose([p.get_height() for p in bars_ax.patches], pc.lut.elevation_table_deg())
    _unit(bars_ax.get_ylabel(), "°")
    assert "(°)" in fig.axes[2].get_ylabel()  # the colour bar
    assert len(bars_ax.get_legend().get_texts()) == 2


def test_rule_azimuth_error_map():
    fig = plotting.rule_azimuth_error_map(step_deg=4.0)
    ax = fig.axes[0]
    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    assert mesh.get_rasterized()  # as SVG vector cells the mesh drew grey seams between them
    values = np.asarray(mesh.get_array()).reshape(len(np.arange(-88.0, 89.0, 4.0)), -1)
    equator = np.flatnonzero(np.arange(-88.0, 89.0, 4.0) == 0.0)[0]
    np.testing.assert_allclose(values[equator], 0.0, atol=1e-9)  # exact at el = 0
    assert values.max() > 10.0
    _unit(ax.get_xlabel(), "°")
    _unit(ax.get_ylabel(), "°")
    _unit(fig.axes[1].get_ylabel(), "°")


def test_error_maps():
    study = {"eclipsed": np.array([False, True, False]), "sun_true_az": np.array([10.0, 20.0, 30.0]),
             "sun_true_el": np.zeros(3), "sun_error_deg": np.array([1.0, 2.0, np.nan]),
             "earth_true_az": np.array([10.0, 20.0, 30.0]), "earth_true_el": np.zeros(3),
             "earth_error_deg": np.array([1.0, 2.0, 3.0])}
    fig = plotting.error_maps([(study, "sun", "Sun"), (study, "earth", "Earth")])
    maps = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in maps] == ["Sun", "Earth"]
    assert len(fig.axes) == 4  # two maps, two colour bars
    counts = [[len(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection)] for ax in maps]
    assert counts == [[1, 1], [3, 0]]  # the eclipsed scene left out of the Sun's map
    assert maps[0].get_position().y0 > maps[1].get_position().y0


def test_bound_maps():
    az, el = np.array([10.0, 100.0, 200.0]), np.array([0.0, 30.0, -45.0])
    fig = plotting.bound_maps([(az, el, np.array([0.01, np.nan, 2.0]), "Sun"),
                               (az, el, np.array([0.1, 0.2, 0.3]), "Earth")])
    maps = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in maps] == ["Sun", "Earth"]
    _unit(maps[0].get_xlabel(), "°")
    assert len(maps[0].collections) == 2 and len(maps[1].collections) == 1  # undetermined crosses on the first only
    assert any("bound (°)" == ax.get_ylabel() for ax in fig.axes)  # colour bars


def test_estimator_medians():
    rows = [{"method": "vector", "sun": {"median": 0.4}}, {"method": "ml", "sun": {"median": 0.005}},
            {"method": "bound", "sun": {"median": 0.006}}]
    fig = plotting.estimator_medians({"proposed": rows, "thesis": rows}, body="sun")
    ax = fig.axes[0]
    assert len(ax.patches) == 6 and ax.get_yscale() == "log"
    _unit(ax.get_ylabel(), "°")
    assert [t.get_text() for t in ax.get_xticklabels()] == ["vector", "ml", "bound"]
    # A median of the 0.1 % of scenes an estimator determines gets no bar (height 0 on the log axis).
    blind = [dict(r, sun={**r["sun"], "undetermined": 0.999}) if r["method"] == "ml" else r for r in rows]
    heights = [p.get_height() for p in plotting.estimator_medians({"thesis": blind}).axes[0].patches]
    assert heights == [0.4, 0.0, 0.006]


def test_assumption_errors():
    fig = plotting.assumption_errors([0.2, 0.3, 0.4], {"vector": [1.0, 0.5, 1.2], "ml": [np.nan, 0.03, np.nan]},
                                     "albedo the estimator is told", title="Earth")
    ax = fig.axes[0]
    assert len(ax.lines) == 2 and ax.get_title() == "Earth"
    _unit(ax.get_ylabel(), "°")
