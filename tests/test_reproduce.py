import collections
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import pilsencube as pc
from pilsencube import thesis_data as td
from pilsencube.cli import main
from pilsencube.reproduce import (ERRATUM_PATTERN, GROUPS, _record, c1_sun_column_on_tps_curve, c3_elevation_from_bins,
                                  d4_kelvin_offset_C, group_of, summary, tps_sun_discrimination)

ERRATA = Path(__file__).resolve().parents[1] / "book" / "errata.md"


@pytest.fixture(scope="module")
def records():
    return {r.name: r for r in pc.reproduce()}


def test_record_names_and_count(records):
    assert len(records) == len(pc.reproduce())  # names are unique
    assert len(records) >= 280
    c1 = [n for n in records if re.fullmatch(r"C\.1/(EPD|BPW) (sun|albedo)/\d+", n)]
    assert len(c1) == 76
    for det in ("EPD", "BPW"):
        for src in ("sun", "albedo"):
            for angle in range(0, 91, 5):
                assert f"C.1/{det} {src}/{angle}" in records
    assert sum(n.startswith("D.6.5/kvatps/") for n in records) == len(td.KVATPS_THRESHOLDS_C)
    assert sum(n.startswith("C.3/") for n in records) == 20
    assert any(n.startswith("D.2/") for n in records) and any(n.startswith("D.3/") for n in records)
    for name in records:
        group_of(name)  # every record belongs to a thesis source
    assert set(r["records"] for r in summary(records.values()).values()) and len(GROUPS) >= 15


def test_record_fields(records):
    for r in records.values():
        assert set(r.as_dict()) == {"name", "thesis", "value", "unit", "rel_error", "note", "source", "agrees"}
        assert r.source, r.name
        assert math.isfinite(r.thesis), r.name


def test_scripts_within_001_degC(records):
    assert abs(records["D.2/TPS Earth face-on"].value - 13.91) < 0.01
    assert abs(records["D.3/TPS Sun face-on"].value + 234.13) < 0.01
    for angle in range(0, 91, 5):
        r = records[f"D.6.5/kvatps/{angle}"]
        assert abs(r.value - r.thesis) < 1e-4 and r.agrees


def test_every_off_record_says_why_and_names_its_erratum(records):
    for r in records.values():
        if not r.agrees:
            assert r.note, r.name
        if r.note:
            assert ERRATUM_PATTERN.search(r.note), r.name
            assert len(r.note) > 40, r.name


def test_no_two_notes_are_the_same(records):
    counts = collections.Counter(r.note for r in records.values() if r.note)
    assert [note for note, n in counts.items() if n > 1] == []


def test_notes_without_a_specific_cause_are_refused():
    with pytest.raises(ValueError, match="no note"):
        _record("x/off", 1.0, 2.0, "1", "nowhere")
    with pytest.raises(ValueError, match="names no erratum"):
        _record("x/off", 1.0, 2.0, "1", "nowhere", "a typo")


def test_every_cited_erratum_exists_and_is_numbered():
    text = ERRATA.read_text()
    labels = re.findall(r"^\(erratum-e(\d+)\)=$", text, flags=re.M)
    assert labels == [str(i) for i in range(1, len(labels) + 1)]
    cited = {m for r in pc.reproduce() for m in ERRATUM_PATTERN.findall(r.note)}
    assert cited <= {f"E{n}" for n in labels}
    for n in labels:  # each entry in the summary table
        assert re.search(rf"^\| \{{ref\}}`E{n} <erratum-e{n}>`", text, flags=re.M), n


def test_table_c3_is_the_print_against_the_quantiser_bins(records):
    # The printed table, transcribed, is not generated from the package's formula.
    assert td.C3_PRINTED[0] == ("10011", 0.0) and td.C3_PRINTED[-1] == ("00000", 90.0)
    derived = c3_elevation_from_bins()
    assert derived[0] == pytest.approx(90.0) and derived[19] == pytest.approx(0.0)
    for bits, printed in td.C3_PRINTED:
        r = records[f"C.3/{bits}"]
        assert r.thesis == printed and r.agrees and abs(r.value - printed) < 0.05


def test_table_c3_check_can_fail():
    assert not _record("C.3/x", 87.5, c3_elevation_from_bins()[2], "deg", "Table C.3", "see erratum E1",
                       atol=0.05).agrees


def test_table_c2_within_01_db_or_with_a_note(records):
    c2 = [r for n, r in records.items() if n.startswith("C.2/")]
    assert len(c2) == 108
    off = {r.name for r in c2 if not r.agrees}
    assert off == {"C.2/EPD sun NEP/10", "C.2/BPW albedo/25", "C.2/BPW sun/30"}
    assert sum(r.agrees for r in c2) == 105


def test_chapter4_numbers(records):
    names = ["eq4.2/EPD BPW bandwidth", "eq4.2/TPS bandwidth", "eq4.8/BPW noise", "eq4.10/BPW albedo SNR",
             "ch4.1/EPD two impedances", "ch4.1/EPD NEP", "ch4.1/BPW NEP", "ch4.1/TPS 0 deg"]
    for name in names:
        assert abs(records[name].rel_error) < 0.005, name
    tps35 = records["ch4.1/TPS 35 deg"]  # printed to two digits: 48 uV, agreement computed like the others
    assert round(tps35.value * 1e6) == 48 and tps35.agrees
    assert records["ch4.1/noise voltage divisor of 16-sample averaging"].value == pytest.approx(4.0, rel=1e-3)
    assert not records["ch4.2/LTspice BPW noise"].agrees
    assert records["ch4.2/TPS angle error from 1 K near normal incidence"].agrees


def test_chapter2_and_5_numbers(records):
    assert records["ch2/Sun effective temperature (Stefan-Boltzmann)"].value == pytest.approx(5777, abs=1)
    assert records["sec5.1/fewest faces the Earth lights"].value == 5
    assert records["sec5.1/most faces the Sun lights"].value == 3
    assert records["sec5.2/TvisEarth read off D.4 as H(90)"].agrees
    assert not records["sec5.2/TPS Earth at 90 deg (TvisEarth)"].agrees
    assert records["sec5.3.2/[30, 50]/azimuth by the rules"].agrees
    assert records["sec5.3.2/[30, 50]/azimuth of the direction the angles define"].value == pytest.approx(51.07,
                                                                                                         abs=0.01)
    assert math.isnan(records["sec5.3.2/[43, 60]/azimuth of the direction the angles define"].value)


def test_not_reproducible_records_are_nan_with_a_reason(records):
    nan = [r for r in records.values() if math.isnan(r.value)]
    assert nan and all(not r.agrees and "see erratum" in r.note for r in nan)
    assert {"ch6/Sun error on face 3, at least", "ch6/Sun error on face 3, at most"} <= {r.name for r in nan}


def test_bpw_30_deg_typo_is_table_c1s():
    fit = c1_sun_column_on_tps_curve("BPW")
    assert fit["face_on_A"] == pytest.approx(1.166e-3, rel=1e-3)
    assert fit["predicted_A"][6] == pytest.approx(0.898e-3, rel=2e-3)  # kvabpwsun's and Table C.2's value
    ratio = np.delete(fit["ratio"][:-1], 6)
    assert np.all(np.abs(ratio - 1) < 0.005) and abs(fit["ratio"][6] - 1) > 0.03


def test_d4_kelvin_offset_is_not_a_constant_015():
    angle, offset = d4_kelvin_offset_C()
    assert offset[0] < 0.01 and offset[90] > 0.1 and np.all(offset <= 0.15 + 1e-12)


def test_sun_discrimination_fails_in_the_physical_model():
    out = tps_sun_discrimination(n=400)
    assert out["physical_sun_undetermined"] > 0.9 > out["thesis_sun_undetermined"]
    assert -202.4 < out["physical_threshold_C"] < 0


def test_rel_error_definition(records):
    r = records["C.1/BPW sun/0"]
    assert r.rel_error == pytest.approx((r.value - r.thesis) / r.thesis)
    assert records["C.1/EPD sun/90"].rel_error == 0.0  # both exactly zero


def test_cli_json(capsys):
    assert main(["reproduce", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data) == len(pc.reproduce())
    assert data[0]["name"].startswith("ch2/") and not math.isnan(data[0]["value"])


def test_cli_table(capsys):
    assert main(["reproduce"]) == 0
    out = capsys.readouterr().out
    assert "D.3/TPS Sun face-on" in out and out.count("\n") == len(pc.reproduce()) + 1


def test_cli_unknown_command_exits_nonzero():
    with pytest.raises(SystemExit) as exc:
        main(["frobnicate"])
    assert exc.value.code != 0


def test_errata_e4_states_the_epd_albedo_shortfall_the_records_give(records):
    # The summary row and the entry quote one number: how far Table C.1's EPD albedo falls below the model.
    text = (Path(__file__).resolve().parents[1] / "book" / "errata.md").read_text()
    ratios = [r.thesis / r.value for name, r in records.items() if name.startswith("C.1/EPD albedo/")]
    shortfall = round(100 * (1 - min(ratios)))
    stated = re.findall(r"EPD albedo up to (\d+) % below|currents up to (\d+) % below", text)
    assert len(stated) == 2, stated
    assert {int(a or b) for a, b in stated} == {shortfall}, (stated, shortfall)


def test_the_split_of_sunlight_is_compared_as_the_thesis_states_it(records):
    # A share 22 % below the thesis's "10 %" is not marked as agreeing (erratum E26).
    uv = records["ch2/UV share of the solar spectrum"]
    assert abs(uv.rel_error) > 0.05 and not uv.agrees and "E26" in uv.note
