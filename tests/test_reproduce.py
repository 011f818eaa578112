import json
import math

import pytest

import pilsencube as pc
from pilsencube import thesis_data as td
from pilsencube.cli import main


@pytest.fixture(scope="module")
def records():
    return {r.name: r for r in pc.reproduce()}


def test_record_names_and_count(records):
    c1 = [n for n in records if n.startswith("C.1/")]
    assert len(c1) == 76
    for det in ("EPD", "BPW"):
        for src in ("sun", "albedo"):
            for angle in range(0, 91, 5):
                assert f"C.1/{det} {src}/{angle}" in records
    assert sum(n.startswith("D.4/") for n in records) == len(td.KVATPS_THRESHOLDS_C)
    assert any(n.startswith("D.2/") for n in records) and any(n.startswith("D.3/") for n in records)


def test_scripts_within_001_degC(records):
    d2 = next(r for n, r in records.items() if n.startswith("D.2/"))
    d3 = next(r for n, r in records.items() if n.startswith("D.3/"))
    assert abs(d2.value - 13.91) < 0.01 and abs(d3.value + 234.13) < 0.01
    for angle in range(0, 91, 5):
        r = records[f"D.4/{angle}"]
        assert abs(r.value - r.thesis) < 1e-4


def test_every_record_off_by_more_than_5_percent_says_why(records):
    for r in records.values():
        assert set(r.as_dict()) == {"name", "thesis", "value", "unit", "rel_error", "note"}
        if r.name.startswith("C.2/") or r.name == "ch4.1/TPS 35 deg":
            continue  # their own rules, below
        if not abs(r.rel_error) <= 0.05:
            assert len(r.note) > 20, r.name
        else:
            assert r.note == ""


def test_table_c2_within_01_db_or_with_a_note(records):
    c2 = [r for n, r in records.items() if n.startswith("C.2/")]
    assert len(c2) == 108
    for r in c2:
        if abs(r.value - r.thesis) > 0.1:
            assert r.note, r.name
    flagged = {r.name for r in c2 if r.note}
    assert {"C.2/EPD sun NEP/10", "C.2/BPW albedo/25", "C.2/BPW sun/30"} <= flagged
    assert sum(abs(r.value - r.thesis) <= 0.1 for r in c2) >= 105


def test_chapter4_numbers_within_half_a_percent(records):
    names = ["eq4.2/EPD BPW bandwidth", "eq4.2/TPS bandwidth", "eq4.8/BPW noise", "eq4.10/BPW albedo SNR",
             "ch4.1/EPD two impedances", "ch4.1/EPD NEP", "ch4.1/BPW NEP", "ch4.1/TPS 0 deg"]
    for name in names:
        assert abs(records[name].rel_error) < 0.005, name
    tps35 = records["ch4.1/TPS 35 deg"]  # printed to two digits: 48 uV
    assert round(tps35.value * 1e6) == 48 and "two digits" in tps35.note


def test_rel_error_definition(records):
    r = records["C.1/BPW sun/0"]
    assert r.rel_error == pytest.approx((r.value - r.thesis) / r.thesis)
    assert records["C.1/EPD sun/90"].rel_error == 0.0  # both exactly zero


def test_cli_json(capsys):
    assert main(["reproduce", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data) == len(pc.reproduce())
    assert data[0]["name"] == "C.1/EPD sun/0" and not math.isnan(data[0]["value"])


def test_cli_table(capsys):
    assert main(["reproduce"]) == 0
    out = capsys.readouterr().out
    assert "D.3/TPS Sun face-on" in out and out.count("\n") == len(pc.reproduce()) + 1


def test_cli_unknown_command_exits_nonzero():
    with pytest.raises(SystemExit) as exc:
        main(["frobnicate"])
    assert exc.value.code != 0
