"""The command line as a shell user meets it: pipes, plain-ASCII terminals, stdout for the header."""
import io
import json
import subprocess
import sys

import numpy as np
import pytest

import pilsencube as pc
from pilsencube import lut
from pilsencube import thesis_data as td
from pilsencube.attitude.onboard import earth_threshold_C
from pilsencube.attitude.thesis import azel_from_codes, thesis_codes, thesis_estimate
from pilsencube.cli import main

def test_a_closed_pipe_ends_quietly():
    vectors = " ".join(["0CCFFE7F"] * 5000)
    run = subprocess.run(f"{sys.executable} -m pilsencube.cli decode {vectors} | head -1", shell=True,
                         capture_output=True, text=True)
    assert run.stdout.startswith("0x0CCFFE7F")
    assert run.stderr == ""  # no BrokenPipeError traceback


def test_an_ascii_terminal_gets_replacement_characters(monkeypatch):
    # In-process (an interpreter start costs ~2 s): stdout as PYTHONIOENCODING=ascii makes it, strict ASCII.
    terminal = io.TextIOWrapper(io.BytesIO(), encoding="ascii", errors="strict", write_through=True)
    monkeypatch.setattr(sys, "stdout", terminal)
    assert main(["decode", "0CCFFE7F"]) == 0
    assert "azimuth 32.5?" in terminal.buffer.getvalue().decode("ascii")


def test_the_header_goes_to_stdout_with_a_dash(tmp_path, capsys):
    assert main(["lut", "--c", "-"]) == 0
    run = capsys.readouterr()
    assert run.err == ""
    assert "#include <stdint.h>" in run.out and "wrote" not in run.out
    assert main(["lut", "--c", str(tmp_path / "lut.h")]) == 0
    to_file = capsys.readouterr()
    assert to_file.out == "" and "wrote" in to_file.err
    assert (tmp_path / "lut.h").read_text() == run.out


def test_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0 and capsys.readouterr().out.strip() == f"pilsencube {pc.__version__}"


def _sun_words(scene, onboard=False):
    """The EPD's Sun codes the thesis's (or the repaired on-board) algorithm makes on the thesis's model."""
    readings = pc.simulate(scene, model="thesis")
    threshold = earth_threshold_C("thesis") if onboard else td.TVIS_EARTH_C
    codes = thesis_codes(readings, pc.quantize.quantizers_for("thesis"), threshold)[0]["EPDsun"]
    return np.asarray(codes)


def test_faces_5_and_6_both_lit_come_from_the_earths_limb():
    # On the thesis's model such Sun words come from scenes with the Earth at the limb of faces 5 and 6
    # (nadir within ~1 deg of the plane of faces 1-4, daylight below): both read the limb's albedo, and
    # their thermopiles stay below TvisEarth. The repaired on-board threshold bars them.
    rng = np.random.default_rng(7)
    n = 6000
    scene = pc.Scene(sun=pc.geometry.as_unit_vectors(rng.normal(size=(n, 3))),
                     nadir=pc.geometry.as_unit_vectors(rng.normal(size=(n, 3))))
    codes = _sun_words(scene)
    both = (codes[:, 4] < 19) & (codes[:, 5] < 19)
    assert 0.001 < both.mean() < 0.01
    assert np.all(np.abs(scene.nadir[both, 2]) < np.sin(np.radians(1.5)))
    assert np.all(np.sum(scene.sun[both] * scene.nadir[both], axis=-1) < 0)  # daylight below
    onboard = _sun_words(scene, onboard=True)
    assert not np.any((onboard[:, 4] < 19) & (onboard[:, 5] < 19))


def test_decode_reads_faces_5_and_6_both_lit_as_the_thesis_does(capsys):
    # The Sun at [0, 15] on face 1 and face 5, the Earth at the cube's horizon, [180, -0.5]:
    scene = pc.Scene(sun=pc.azel_to_vector(0.0, 15.0), nadir=pc.azel_to_vector(180.0, -0.5))
    codes = _sun_words(scene)
    assert codes[4] < 19 and codes[5] < 19
    word = f"0x{int(pc.quantize.pack(codes)):08X}"
    assert main(["decode", "--json", word]) == 0
    (record,) = json.loads(capsys.readouterr().out)
    assert "faces 5 and 6 both lit" in record["note"] and "albedo" in record["note"]
    az, el = lut.lookup_cdeg(int(word, 16))
    assert [record["azimuth_deg"], record["elevation_deg"]] == [az / 100, el / 100] == [0.0, 32.5]
    assert [record["azimuth_deg"], record["elevation_deg"]] == [float(x) for x in azel_from_codes(codes)]
    sun_epd = thesis_estimate(pc.simulate(scene, model="thesis"), model="thesis").per_detector["sun_epd"]
    assert [record["azimuth_deg"], record["elevation_deg"]] == [float(x) for x in sun_epd]
    assert main(["decode", word]) == 0
    assert "elevation 32.5°" in capsys.readouterr().out
