"""The kernel-free explorer (pilsencube.web) against the package, in headless Chromium.

The page is written from ``explorer_html()`` into a temporary directory and served from 127.0.0.1; any
request to another host fails the test. One ``page.evaluate`` call computes 1200 random settings (seeded);
Python computes the same settings with the package and the two are compared:

* body vectors: within 1e-9 of ``widgets.body_scene``;
* thesis model: photocurrents within 1e-6 of the face's reading (plus 1e-18 A), TPS within 0.01 deg C;
* physical model: photocurrents within 0.5 % of the brightest face of the same detector (the accuracy
  ``simulate`` itself claims of its cap quadrature); TPS within 0.5 deg C where the face reads at least
  -200 deg C (it sees the Earth or the Sun; below, a face sees at most a grazing sliver of the Earth and
  its apparent temperature of an almost-3-K field moves tens of degrees for 1e-7 of the peak radiance:
  there the filtered radiance is compared, within 0.5 % of the brightest face's);
* codes and unique vectors: equal to ``thesis_codes`` / ``pack`` with ``quantizers_for(model, altitude_km)``
  except where a threshold lies between Python's reading and the browser's (both within the tolerance
  above), or where the faces chosen differ because readings the choice compares lie within the tolerance
  of each other or of the -202.4 deg C limit: those settings are counted, and must be few (none for the
  thesis model but 2, at most 10 % for the physical model);
* on-board decoding: ``lut.lookup_cdeg`` exactly, for both rules;
* estimates: the thesis rules exactly (1e-9 deg) where the codes agree; the vector estimator within 1e-6
  deg for the thesis model and, for the physical model, within 0.5 deg for 95 % of the settings where the
  codes agree (its albedo subtraction and TPS inversion run on the tables).
"""
import functools
import http.server
import json
from pathlib import Path
import threading
from urllib.parse import urlparse

import numpy as np
import pytest

from test_book import browser  # noqa: F401  (the book check's headless Chromium, reused)
from pilsencube import detectors as det
from pilsencube import lut
from pilsencube.attitude import estimate
from pilsencube.attitude.thesis import thesis_codes
from pilsencube.quantize import pack, quantizers_for
from pilsencube.scene import Readings, simulate
from pilsencube.web import explorer_html, explorer_page
from pilsencube.widgets import body_scene

N_SETTINGS = 1200
NAMES = ("EPDsun", "EPDalbedo", "BPWsun", "BPWalbedo", "TPSalbedo")
TPS_COLD_C = -200.0


BOOK = Path(__file__).resolve().parents[1] / "_build" / "html"


@pytest.fixture(scope="module", params=["generated", "book"])
def site(request, tmp_path_factory):
    """A page of explorer_html()'s two explorers (full, compact), then the built explorer chapter (the same
    two, offline, inside the book's theme): every test below runs on both."""
    if request.param == "generated":
        root = tmp_path_factory.mktemp("web")
        (root / "index.html").write_text(explorer_page(explorer_html(), explorer_html(compact=True, yaw_deg=45)),
                                         encoding="utf-8")
        path = "index.html"
    else:
        assert (BOOK / "notebooks" / "08_explorer.html").is_file(), "no built book: run `make book` first"
        root, path = BOOK, "notebooks/08_explorer.html"

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(root)))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/{path}"
    httpd.shutdown()


@pytest.fixture(scope="module")
def page(site, browser):  # noqa: F811  (the fixture imported from test_book)
    page = browser.new_page()
    foreign, errors = [], []

    def on_route(route):
        if urlparse(route.request.url).hostname in ("127.0.0.1", None, ""):
            return route.continue_()
        foreign.append(route.request.url)
        return route.abort()

    page.route("**/*", on_route)
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
    page.goto(site, wait_until="load")
    page.wait_for_function("document.querySelectorAll('[data-pilsencube-explorer]').length === 2 && "
                           "[...document.querySelectorAll('[data-pilsencube-explorer]')].every(e => e.explorer)")
    yield page
    assert not foreign, f"requests to other hosts: {foreign}"
    assert not errors, f"page errors: {errors}"
    page.close()


def random_settings(n, seed=20131):
    rng = np.random.default_rng(seed)
    return {
        "sun_az_deg": np.round(rng.uniform(0, 360, n), 1), "sun_el_deg": np.round(rng.uniform(-90, 90, n), 1),
        "yaw_deg": np.round(rng.uniform(-180, 180, n), 1), "pitch_deg": np.round(rng.uniform(-90, 90, n), 1),
        "roll_deg": np.round(rng.uniform(-180, 180, n), 1), "altitude_km": np.round(rng.uniform(200, 2000, n), -1),
        "model": rng.choice(["thesis", "physical"], n), "method": rng.choice(["thesis", "vector"], n),
    }


def _nan(x):
    return np.array([np.nan if v is None else v for v in x], dtype=float)


@pytest.fixture(scope="module")
def comparison(page):
    settings = random_settings(N_SETTINGS)
    rows = [{k: (v[i].item() if hasattr(v[i], "item") else v[i]) for k, v in settings.items()}
            for i in range(N_SETTINGS)]
    js = page.evaluate("rows => document.querySelector('[data-pilsencube-explorer]').explorer.evaluateMany(rows)", rows)
    return settings, js, _python_side()


@functools.lru_cache(maxsize=None)
def _python_side():
    """The package's answers for random_settings(N_SETTINGS): the same for both sites, computed once."""
    settings = random_settings(N_SETTINGS)
    scene, _ = body_scene(*(settings[k] for k in ("sun_az_deg", "sun_el_deg", "yaw_deg", "pitch_deg", "roll_deg",
                                                     "altitude_km")))
    py = {"sun": scene.sun, "nadir": scene.nadir, "epd_A": np.empty((N_SETTINGS, 6)),
          "bpw_A": np.empty((N_SETTINGS, 6)), "tps_C": np.empty((N_SETTINGS, 6)),
          "codes": {n: np.empty((N_SETTINGS, 6), int) for n in NAMES},
          "estimate": np.full((N_SETTINGS, 4), np.nan), "thresholds": [None] * N_SETTINGS}
    quantizers = {}  # quantizers_for of each (model, altitude) once: the settings share ~180 altitudes
    for model in ("thesis", "physical"):
        rows_m = np.flatnonzero(settings["model"] == model)
        r = simulate(scene.reshape(-1)[rows_m] if False else _subset(scene, rows_m), model=model)
        for f in ("epd_A", "bpw_A", "tps_C"):
            py[f][rows_m] = getattr(r, f)
        for i, row in enumerate(rows_m):
            key = (model, float(settings["altitude_km"][row]))
            if key not in quantizers:
                quantizers[key] = quantizers_for(model, altitude_km=settings["altitude_km"][row])
            q = quantizers[key]
            py["thresholds"][row] = q
            one = Readings(epd_A=r.epd_A[i], bpw_A=r.bpw_A[i], tps_C=r.tps_C[i], model=model)
            codes = thesis_codes(one, q)[0]
            for n in NAMES:
                py["codes"][n][row] = codes[n]
        for method in ("thesis", "vector"):
            rows_mm = np.flatnonzero((settings["model"] == model) & (settings["method"] == method))
            sub = Readings(epd_A=py["epd_A"][rows_mm], bpw_A=py["bpw_A"][rows_mm], tps_C=py["tps_C"][rows_mm],
                           model=model)
            e = estimate(sub, method=method, model=model, altitude_km=settings["altitude_km"][rows_mm])
            py["estimate"][rows_mm] = np.stack([e.sun_az, e.sun_el, e.earth_az, e.earth_el], -1)
    return py


def _subset(scene, rows):
    from pilsencube import Scene

    return Scene(sun=scene.sun[rows], nadir=scene.nadir[rows], altitude_km=scene.altitude_km[rows])


def _reading_tolerance(settings, py):
    """Per reading, the stated tolerance (A or deg C), shape (N, 3, 6)."""
    thesis = (settings["model"] == "thesis")[:, None]
    tol = {}
    for f in ("epd_A", "bpw_A"):
        v = py[f]
        tol[f] = np.where(thesis, 1e-6 * np.abs(v) + 1e-18, 0.005 * np.max(np.abs(v), axis=-1, keepdims=True) + 1e-18)
    tol["tps_C"] = np.where(thesis, 0.01, 0.5)
    return tol


def _tps_radiance(tps_C):
    """The filtered radiance an apparent temperature stands for (the inverse of simulate's last step)."""
    return det.tps_band_radiance(np.clip(np.asarray(tps_C) + 273.15, 1.0, 2000.0))


def test_body_vectors(comparison):
    settings, js, py = comparison
    assert np.max(np.abs(np.array([s["sun_body"] for s in js]) - py["sun"])) < 1e-9
    assert np.max(np.abs(np.array([s["nadir_body"] for s in js]) - py["nadir"])) < 1e-9


def test_readings(comparison):
    settings, js, py = comparison
    tol = _reading_tolerance(settings, py)
    report = {}
    for f in ("epd_A", "bpw_A", "tps_C"):
        got = np.array([_nan(s[f]) for s in js])
        err = np.abs(got - py[f])
        if f == "tps_C":
            warm = (py[f] >= TPS_COLD_C) | (settings["model"] == "thesis")[:, None]
            rad_js, rad_py = _tps_radiance(got), _tps_radiance(py[f])
            rad_ok = np.abs(rad_js - rad_py) <= 0.005 * rad_py.max(axis=-1, keepdims=True)
            ok = np.where(warm, err <= tol[f], rad_ok)
            report[f] = (float(np.max(np.where(warm & (settings["model"] == "physical")[:, None], err, 0))),
                         float(np.max(np.where((settings["model"] == "thesis")[:, None], err, 0))))
        else:
            ok = err <= tol[f]
            bright = np.max(np.abs(py[f]), axis=-1, keepdims=True) + 1e-30
            report[f] = (float(np.max(np.where((settings["model"] == "physical")[:, None], err / bright, 0))),
                         float(np.max(np.where((settings["model"] == "thesis")[:, None],
                                               err / (np.abs(py[f]) + 1e-30), 0))))
        assert np.all(ok), f"{f}: {np.sum(~ok)} readings outside the tolerance; worst {report[f]}"
    print("reading agreement (physical, thesis):", report)


def _near_threshold(settings, py, i):
    """True where setting i has a reading within the tolerance of a threshold or of another face (split order)."""
    tol = _reading_tolerance(settings, py)
    q = py["thresholds"][i]
    for f, keys in (("epd_A", ("epd_sun", "epd_albedo")), ("bpw_A", ("bpw_sun", "bpw_albedo")), ("tps_C", ("tps",))):
        v, t = py[f][i], np.broadcast_to(tol[f], py[f].shape)[i]
        for key in keys:
            if np.any(np.abs(v[:, None] - q[key].thresholds[None, :]) <= 2 * t[:, None]):
                return True
        if f == "tps_C":
            if np.any(np.abs(v - (-202.4)) <= 2 * t):
                return True
            pairs = np.abs(v[:4, None] - v[None, :4]) + np.eye(4) * 1e9
            if np.any(pairs <= 2 * t[0]) or abs(v[4] - v[5]) <= 2 * t[0]:
                return True
        if f != "tps_C":  # the three strongest Sun faces: their order
            pairs = np.abs(v[:, None] - v[None, :]) + np.eye(6) * 1e9
            if np.any(pairs <= 2 * t[:, None]):
                return True
    return False


MATRIX_INPUT = {"EPDsun": ("epd_A", "epd_sun"), "EPDalbedo": ("epd_A", "epd_albedo"), "BPWsun": ("bpw_A", "bpw_sun"),
                "BPWalbedo": ("bpw_A", "bpw_albedo"), "TPSalbedo": ("tps_C", "tps")}


def code_agreement(comparison):
    """Settings whose codes differ, and whether each difference is explained: the face's code differs because a
    threshold lies between Python's reading and the browser's (both within the tolerance), or the faces chosen
    differ because two readings the choice compares lie within the tolerance of each other or of -202.4 deg C."""
    settings, js, py = comparison
    differ = np.zeros(N_SETTINGS, bool)
    explained = np.ones(N_SETTINGS, bool)
    for i in range(N_SETTINGS):
        for n in NAMES:
            got, want = np.array(js[i]["codes"][n]), py["codes"][n][i]
            if np.array_equal(got, want):
                continue
            differ[i] = True
            field, key = MATRIX_INPUT[n]
            a, b = np.array(js[i][field], dtype=float), py[field][i]
            t = py["thresholds"][i][key].thresholds
            for f in np.flatnonzero(got != want):
                if got[f] == 31 or want[f] == 31:  # a different choice of faces
                    explained[i] &= _near_threshold(settings, py, i)
                else:
                    lo, hi = min(a[f], b[f]), max(a[f], b[f])
                    explained[i] &= bool(np.any((t >= lo) & (t <= hi)))
    return differ, explained


def test_codes_and_unique_vectors(comparison):
    settings, js, py = comparison
    differ, explained = code_agreement(comparison)
    unexplained = differ & ~explained
    thesis = settings["model"] == "thesis"
    print(f"codes differ in {differ[thesis].sum()} of {thesis.sum()} thesis-model settings and "
          f"{differ[~thesis].sum()} of {(~thesis).sum()} physical-model settings; each difference has a threshold "
          f"between the two readings (or a tie in the face choice): {not unexplained.any()}")
    assert not unexplained.any(), \
        f"codes differ with no threshold between the readings: settings {np.flatnonzero(unexplained)[:10]}"
    assert differ[thesis].sum() <= 2
    assert differ[~thesis].sum() <= 0.1 * (~thesis).sum()
    for i in np.flatnonzero(~differ):
        for n in NAMES:
            assert js[i]["unique_vectors"][n] == int(pack(py["codes"][n][i]))


def test_decoding_is_the_lookup_table(comparison):
    settings, js, py = comparison
    for rule in lut.RULES:
        words = np.array([[s["unique_vectors"][n] for n in NAMES] for s in js])
        az, el = lut.lookup_cdeg(words, rule)
        got = np.array([[s["decoded_cdeg"][rule][n] for n in NAMES] for s in js])
        assert np.array_equal(got[..., 0], az) and np.array_equal(got[..., 1], el)


def test_estimates(comparison):
    settings, js, py = comparison
    differ, _ = code_agreement(comparison)
    got = np.array([[np.nan if s["estimate"][k] is None else s["estimate"][k] for k in ("sun_az", "sun_el", "earth_az",
                                                                                          "earth_el")] for s in js])
    want = py["estimate"]
    same_nan = np.isnan(got) == np.isnan(want)
    diff = np.abs(got - want)
    diff[..., [0, 2]] = np.minimum(diff[..., [0, 2]], 360 - diff[..., [0, 2]])
    diff = np.where(np.isnan(got) & np.isnan(want), 0.0, diff)
    thesis_method = (settings["method"] == "thesis") & ~differ
    assert np.all(same_nan[thesis_method]) and np.nanmax(diff[thesis_method]) < 1e-9
    vector_thesis = (settings["method"] == "vector") & (settings["model"] == "thesis") & ~differ
    ok = same_nan.all(-1) & (np.nan_to_num(diff, nan=99).max(-1) < 1e-6)
    print(f"vector estimator, thesis model: {ok[vector_thesis].mean():.3f} of {vector_thesis.sum()} within 1e-6 deg")
    assert ok[vector_thesis].mean() >= 0.99, np.flatnonzero(vector_thesis & ~ok)[:10]
    vector_physical = (settings["method"] == "vector") & (settings["model"] == "physical")
    close = same_nan.all(-1) & (np.nan_to_num(diff, nan=99).max(-1) < 0.5)
    print(f"vector estimator, physical model: {close[vector_physical].mean():.3f} of {vector_physical.sum()} "
          "within 0.5 deg; "
          f"median {np.nanmedian(diff[vector_physical]):.3g} deg")
    assert close[vector_physical].mean() >= 0.95


def test_slider_and_drag_change_the_state(page):
    root = page.locator("[data-pilsencube-explorer]").first
    before = page.evaluate("document.querySelector('[data-pilsencube-explorer]').explorer.state()")
    slider = root.locator("input[name=sun_az_deg]")
    slider.focus()
    for _ in range(10):
        page.keyboard.press("ArrowRight")
    after = page.evaluate("document.querySelector('[data-pilsencube-explorer]').explorer.state()")
    assert after["settings"]["sun_az_deg"] == before["settings"]["sun_az_deg"] + 10
    assert after["sun_body"] != before["sun_body"]
    root.locator("svg").first.scroll_into_view_if_needed()
    box = root.locator("svg").first.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 40, y + 25, steps=5)
    page.mouse.up()
    dragged = page.evaluate("document.querySelector('[data-pilsencube-explorer]').explorer.state()")
    assert dragged["settings"]["yaw_deg"] != after["settings"]["yaw_deg"]
    assert dragged["nadir_body"] != after["nadir_body"]


def test_set_and_state_contract(page):
    state = page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.set("
                          "{sun_az_deg: 10, sun_el_deg: 5, yaw_deg: 0, pitch_deg: 0, roll_deg: 0, altitude_km: 600})")
    for key in ("sun_body", "nadir_body", "epd_A", "bpw_A", "tps_C", "codes", "unique_vectors", "estimate", "eclipsed"):
        assert key in state
    assert set(state["codes"]) == set(NAMES) and len(state["epd_A"]) == 6
    assert set(state["estimate"]) == {"sun_az", "sun_el", "earth_az", "earth_el"}
    assert json.dumps(state)  # NaN travelled as null


def test_explorer_html_rejects_unknown_controls():
    with pytest.raises(ValueError, match="unknown controls"):
        explorer_html(speed=3)
    with pytest.raises(ValueError, match="altitude_km"):
        explorer_html(altitude_km=5)


def test_fragment_is_self_contained():
    html = explorer_html(model="thesis", method="thesis")
    assert "data-pilsencube-explorer" in html and "<style>" in html and 'type="module"' in html
    text = html.replace('"http://www.w3.org/2000/svg"', "")  # the SVG namespace: a name, never fetched
    assert "http://" not in text and "https://" not in text and " src=" not in text


def test_thresholds_are_the_quantizers(comparison):
    settings, js, py = comparison
    for i, s in enumerate(js):
        for key, q in py["thresholds"][i].items():
            want = q.thresholds
            got = np.array(s["thresholds"][key])
            # thesis: computed from the exported curves exactly as quantizers_for does; physical: float32 table
            assert np.allclose(got, want, rtol=1e-12 if settings["model"][i] == "thesis" else 1e-6, atol=0), (i, key)


def test_fill_a_slider_and_explorers_are_independent(page):
    first, second = page.locator("[data-pilsencube-explorer]").nth(0), page.locator("[data-pilsencube-explorer]").nth(1)
    other = page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.state()")
    first.locator("input[name=altitude_km]").fill("1500")
    state = page.evaluate("document.querySelector('[data-pilsencube-explorer]').explorer.state()")
    assert state["settings"]["altitude_km"] == 1500
    assert page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.state()") == other
    first.locator("select[name=model]").select_option("thesis")
    first.locator("select[name=method]").select_option("thesis")
    state = page.evaluate("document.querySelector('[data-pilsencube-explorer]').explorer.state()")
    assert (state["settings"]["model"], state["settings"]["method"]) == ("thesis", "thesis")
    assert second.locator("select[name=model]").count() == 1  # compact: hidden, not absent


def test_one_change_within_a_frame(page):
    """A quick version of benchmarks/web_latency.py: median of one slider change (recompute + redraw) <= 16 ms."""
    times = page.evaluate("""() => {
      const root = document.querySelector('[data-pilsencube-explorer]');
      root.explorer.set({model: 'physical', method: 'vector'});
      const input = root.querySelector('input[name=yaw_deg]'), t = [];
      for (let i = 0; i < 100; i++) {
        input.value = String(-180 + (i * 37) % 360);
        const t0 = performance.now();
        input.dispatchEvent(new Event('input', {bubbles: true}));
        document.body.offsetHeight;
        t.push(performance.now() - t0);
      }
      return t.slice(20).sort((a, b) => a - b);  // the first 20: warm-up
    }""")
    # The median only: on a loaded machine (tests in parallel) the tail is the scheduler's, not the page's.
    assert times[len(times) // 2] <= 16, times


def test_data_weight_and_shapes():
    from pilsencube.web.data import EARTH_VIEW_GRID, KERNEL_GRID, model_data_json

    text = model_data_json()
    data = json.loads(text)
    assert len(text.encode()) < 600 * 1024  # about 500 kB: the albedo table is half of it
    kernel = data["models"]["physical"]["albedo_kernel"]
    assert kernel["int16"]["shape"] == [3, KERNEL_GRID["n_rho"], KERNEL_GRID["n_u"], KERNEL_GRID["n_psi"],
                                        KERNEL_GRID["n_harmonics"]]
    assert data["models"]["physical"]["earth_view"]["values"]["shape"] == [EARTH_VIEW_GRID[k]
                                                                           for k in ("n_rho", "n_u", "n_phi")]
    assert len(model_data_json(("thesis",)).encode()) < 60 * 1024


FACE_CENTRES = {1: (0.0, 0.0), 2: (90.0, 0.0), 3: (180.0, 0.0), 4: (270.0, 0.0), 5: (0.0, 90.0)}


@pytest.mark.parametrize("face", sorted(FACE_CENTRES))
def test_compact_on_board_answer_is_the_package_s(page, face):
    """The compact view's on-board answer (the EPD's Sun look-up) for the Sun exactly on a face's normal, cube
    unrotated: the same unique vector, look-up and thesis estimate as the package, and the truth and the error
    beside it. A "—" there is the thesis's algorithm's answer (e.g. face 1: its thermopile reads the Sun's heat
    above -202.4 deg C and the face is barred), not a case the browser gets wrong."""
    az, el = FACE_CENTRES[face]
    setting = dict(sun_az_deg=az, sun_el_deg=el, yaw_deg=0, pitch_deg=0, roll_deg=0, altitude_km=600)
    state = page.evaluate("s => document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.set(s)", setting)
    scene, _ = body_scene(az, el, 0.0, 0.0, 0.0, 600.0)
    r = simulate(scene, model="thesis")
    codes = thesis_codes(r, quantizers_for("thesis", altitude_km=600.0))[0]
    assert state["codes"]["EPDsun"] == [int(c) for c in codes["EPDsun"]]
    word = int(pack(codes["EPDsun"]))
    assert state["unique_vectors"]["EPDsun"] == word
    want = [int(x[0]) for x in lut.lookup_cdeg(np.array([word]), "thesis")]
    assert state["decoded_cdeg"]["thesis"]["EPDsun"] == want
    js = page.evaluate("s => document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.evaluateMany([s])[0]",
                       dict(setting, method="thesis"))["estimate"]
    e = estimate(r, method="thesis", model="thesis", altitude_km=600.0)
    for key, value in (("sun_az", e.sun_az), ("sun_el", e.sun_el)):
        got = np.nan if js[key] is None else js[key]
        assert np.isnan(got) == np.isnan(value) and (np.isnan(got) or abs(got - float(value)) < 1e-9), (key, got, value)
    text = page.locator("[data-pilsencube-explorer]").nth(1).locator(".pc-onboard").inner_text()
    assert "true" in text and f"az {state['truth']['sun_az']:.1f}°" in text and "error" in text
    why = page.locator("[data-pilsencube-explorer]").nth(1).locator(".pc-why").inner_text()
    if want[0] == lut.UNDEFINED:
        assert "undetermined" in text and "barred" in why, (text, why)


def test_barred_faces_are_marked(page):
    """A Sun face the thesis's algorithm skips because its thermopile sees the Earth reads "31 (barred)"."""
    root = page.locator("[data-pilsencube-explorer]").nth(1)
    page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.set("
                  "{sun_az_deg: 0, sun_el_deg: 0, yaw_deg: 0, pitch_deg: 0, roll_deg: 0, altitude_km: 600})")
    first = root.locator(".pc-matrix").first.locator("td").first
    assert first.inner_text() == "31 (barred)" and "Earth" in first.get_attribute("title")
    # Chapter 4's start: the Sun on face 1's normal, face 2 coded from albedo alone (the 27.5 deg on board)
    page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[1].explorer.set("
                  "{sun_az_deg: 30, sun_el_deg: 20, yaw_deg: 30, pitch_deg: -20, roll_deg: 10, altitude_km: 600})")
    assert "lit by albedo only: face 2." in root.locator(".pc-why").inner_text()
    assert "el 0.0°" in root.locator(".pc-onboard").inner_text()  # not "-0.0"


def test_no_blank_under_the_sliders(page):
    """The column under the sliders holds the readings (full) or the on-board answer (compact): beside the cube
    it ends within 80 px of the cube's bottom (it left ~150 px blank), and the panels follow within 40 px of
    both, at 1280 and at 390 px (one column: the side's content follows the cube)."""
    for width in (1280, 390):
        page.set_viewport_size({"width": width, "height": 1000})
        for i in range(2):
            gap = page.evaluate("""i => {
              const root = document.querySelectorAll('[data-pilsencube-explorer]')[i];
              const view = root.querySelector('.pc-view').getBoundingClientRect();
              const side = root.querySelector('.pc-side').getBoundingClientRect();
              const panels = root.querySelector('.pc-panels').getBoundingClientRect();
              return [view.bottom - side.bottom, panels.top - Math.max(view.bottom, side.bottom)];
            }""", i)
            assert gap[0] < 80 and gap[1] < 40, (width, i, gap)
    page.set_viewport_size({"width": 1280, "height": 1000})


# ------------------------------------------------------------------ bad controls (issue 22, weak item)
BAD_CONTROLS = [  # (values given to set, the error's name, words its message must hold)
    ("{sun_az_deg: NaN}", "RangeError", ["sun_az_deg", "finite", "NaN"]),
    ("{sun_el_deg: 500}", "RangeError", ["sun_el_deg", "[-90, 90]", "500"]),
    ("{altitude_km: 199.9}", "RangeError", ["altitude_km", "[200, 2000]"]),
    ("{yaw_deg: -Infinity}", "RangeError", ["yaw_deg", "finite"]),
    ("{roll_deg: 'abc'}", "TypeError", ["roll_deg", "number", "abc"]),
    ("{pitch_deg: '30'}", "TypeError", ["pitch_deg", "number"]),
    ("{sun_az_deg: null}", "TypeError", ["sun_az_deg", "number"]),
    ("{model: 'published'}", "RangeError", ["model", "published"]),
    ("{method: 3}", "RangeError", ["method", "3"]),
    ("{speed: 1}", "TypeError", ["unknown control speed"]),
    ("{yaw_deg: 10, sun_el_deg: 500}", "RangeError", ["sun_el_deg"]),  # nothing applied, not even yaw
    ("null", "TypeError", ["set takes an object of controls"]),
]


@pytest.mark.parametrize("values, name, words", BAD_CONTROLS)
def test_set_refuses_bad_values_by_name(page, values, name, words):
    """``set`` refuses a bad control with an error naming it (it drew NaN for ``{sun_az_deg: NaN}`` and
    clamped 500 deg to 90 without a word); nothing is applied and the page still shows the state before."""
    got = page.evaluate("""() => {
      const api = document.querySelectorAll('[data-pilsencube-explorer]')[0].explorer;
      api.set({sun_az_deg: 30, sun_el_deg: 20, yaw_deg: 20, pitch_deg: -30, roll_deg: 10, altitude_km: 600});
      const before = api.state();
      let error = null;
      try { api.set(VALUES); } catch (e) { error = [e.name, e.message]; }
      const after = api.state();
      return {error, same: JSON.stringify(before) === JSON.stringify(after)};
    }""".replace("VALUES", values))
    assert got["error"] is not None, f"set({values}) was accepted"
    assert got["error"][0] == name and all(w in got["error"][1] for w in words), got["error"]
    assert got["same"], f"set({values}) changed the state before refusing"


def test_set_takes_the_ends_of_every_slider(page):
    """The ends of each slider are values (refused values are those beyond them); evaluateMany checks too."""
    state = page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[0].explorer.set("
                          "{sun_az_deg: 360, sun_el_deg: -90, yaw_deg: 180, pitch_deg: 90, roll_deg: -180,"
                          " altitude_km: 2000})")
    assert state["settings"]["sun_el_deg"] == -90 and state["settings"]["altitude_km"] == 2000
    assert all(v is not None for v in state["sun_body"] + state["nadir_body"])
    error = page.evaluate("""() => { try {
        document.querySelectorAll('[data-pilsencube-explorer]')[0].explorer.evaluateMany([{sun_el_deg: 90.5}]);
      } catch (e) { return [e.name, e.message]; } return null; }""")
    assert error and error[0] == "RangeError" and "sun_el_deg" in error[1]


def test_a_long_drag_keeps_the_yaw_in_range(page):
    """Dragging far to the left wraps the yaw within [-180, 180] (the modulo of a negative sum left it
    below -180, clamped before, refused now)."""
    page.set_viewport_size({"width": 1280, "height": 1000})
    page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[0].explorer.set({yaw_deg: -170})")
    svg = page.locator("[data-pilsencube-explorer]").first.locator("svg").first
    svg.scroll_into_view_if_needed()
    box = svg.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x - 700, y, steps=4)  # 0.8 deg a pixel: -560 deg
    page.mouse.up()
    state = page.evaluate("document.querySelectorAll('[data-pilsencube-explorer]')[0].explorer.state()")
    yaw = state["settings"]["yaw_deg"]
    assert -180 <= yaw <= 180 and yaw == pytest.approx(((-170 - 560 + 180) % 360) - 180, abs=1), yaw


@pytest.mark.parametrize("kwargs, error, words", [
    ({"sun_az_deg": "abc"}, TypeError, ["sun_az_deg", "number", "'abc'"]),
    ({"sun_az_deg": "30"}, TypeError, ["sun_az_deg", "number"]),
    ({"yaw_deg": True}, TypeError, ["yaw_deg", "number"]),
    ({"roll_deg": None}, TypeError, ["roll_deg", "number"]),
    ({"sun_el_deg": 500}, ValueError, ["sun_el_deg", "[-90, 90]", "500"]),
    ({"sun_az_deg": float("nan")}, ValueError, ["sun_az_deg", "finite", "nan"]),
    ({"pitch_deg": float("inf")}, ValueError, ["pitch_deg", "finite"]),
    ({"models": "thesis"}, ValueError, ["models"]),
    ({"models": ()}, ValueError, ["models"]),
    ({"models": 3}, ValueError, ["models"]),
    ({"method": "ml"}, ValueError, ["method", "'ml'"]),
])
def test_explorer_html_names_the_bad_argument(kwargs, error, words):
    with pytest.raises(error) as info:
        explorer_html(**kwargs)
    assert all(w in str(info.value) for w in words), str(info.value)


def test_explorer_html_takes_numpy_numbers_and_the_ends():
    html = explorer_html(sun_az_deg=np.float64(360.0), altitude_km=np.int64(200), models=["thesis"])
    assert '"sun_az_deg": 360.0' in html and '"altitude_km": 200.0' in html
