import shutil
import subprocess
import sys

import numpy as np
import pytest

from pilsencube import lut
from pilsencube import quantize as q
from pilsencube import thesis_data as td
from pilsencube.attitude.thesis import azel_from_codes
from pilsencube.cli import main

C_PROGRAM = r"""
#include <stdio.h>
#include "pilsencube_lut.h"

int main(void)
{
    unsigned i;
    unsigned long v;
    for (i = 0; i < 1024u; ++i) {
        printf("%d\n", (int)pc_azimuth_lut[i]);
    }
    for (i = 0; i < 20u; ++i) {
        printf("%d\n", (int)pc_elevation_lut[i]);
    }
    while (scanf("%lx", &v) == 1) {
        printf("%ld %ld\n", (long)pc_azimuth_cdeg((uint32_t)v), (long)pc_elevation_cdeg((uint32_t)v));
    }
    return 0;
}
"""


def _random_vectors(rng, n):
    codes = rng.integers(0, 20, size=(n, 6))
    codes[rng.random((n, 6)) < 0.4] = q.CODE_UNUSED
    return q.pack(codes), codes


def test_tables_are_generated_from_the_rules():
    el = lut.elevation_table_deg()
    np.testing.assert_allclose(el, td.C3_ELEVATION_DEG)
    az = lut.azimuth_table_deg("thesis")
    assert az.size <= 1024
    np.testing.assert_allclose(az[5, :19], q.face_plane_angle_deg(np.arange(19)))  # both lit: beta(code_y)
    assert az[19, 7] == 90 and az[7, 19] == 0 and np.isnan(az[19, 19]) and np.isnan(az[25, 3])
    assert np.nanmax(lut.azimuth_table_deg("vector")) <= 90


@pytest.mark.parametrize("rule", lut.RULES)
def test_lookup_matches_the_algorithm(rule, rng):
    vectors, codes = _random_vectors(rng, 5000)
    az, el = lut.lookup_cdeg(vectors, rule)
    source = np.sum(codes < q.CODE_UNLIT, axis=-1) <= 3  # more: no single source, undetermined
    assert np.all(az[~source] == lut.UNDEFINED) and np.all(el[~source] == lut.UNDEFINED)
    if rule == "thesis":  # the rules on the codes, undetermined too where more than three faces are lit
        ref_az, ref_el = azel_from_codes(codes)
        np.testing.assert_array_equal(az, lut.to_cdeg(ref_az))
        np.testing.assert_array_equal(el, lut.to_cdeg(ref_el))
    else:
        assert np.all((az == lut.UNDEFINED) | ((az >= 0) & (az < 36000)))


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc (Debian's build-essential)")
@pytest.mark.parametrize("rule", lut.RULES)
def test_c_header_compiles_and_matches_python(tmp_path, rule, rng):
    header = tmp_path / "pilsencube_lut.h"
    assert main(["lut", "--c", str(header), "--rule", rule]) == 0
    source = tmp_path / "check.c"
    source.write_text(C_PROGRAM)
    exe = tmp_path / "check"
    subprocess.run(["gcc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-I", str(tmp_path), str(source),
                    "-o", str(exe)], check=True, capture_output=True, text=True)
    vectors, _ = _random_vectors(rng, 3000)
    run = subprocess.run([str(exe)], input="\n".join(f"{int(v):x}" for v in vectors), capture_output=True, text=True,
                         check=True)
    lines = run.stdout.split("\n")
    np.testing.assert_array_equal(np.array(lines[:1024], dtype=int), lut.to_cdeg(lut.azimuth_table_deg(rule)).ravel())
    np.testing.assert_array_equal(np.array(lines[1024:1044], dtype=int), lut.to_cdeg(lut.elevation_table_deg()))
    c_results = np.array([line.split() for line in lines[1044:] if line], dtype=int)
    az, el = lut.lookup_cdeg(vectors, rule)
    np.testing.assert_array_equal(c_results[:, 0], az)
    np.testing.assert_array_equal(c_results[:, 1], el)


EXHAUSTIVE_PROGRAM = r"""
#include <stdio.h>
#include "pilsencube_lut.h"

/* Every 30-bit word against Python's exports: the azimuth of each (c1, c2, c3, c4) with faces 5 and 6
 * unused, the elevation of each (c5, c6) with faces 1-4 unused (row 0) or a side face lit (row 1). Python
 * computes both, and the test checks it against this factorisation on random words; here each word
 * must give exactly that, or PC_UNDEFINED when a code is 20-30 or more than three faces are lit.
 * The words are walked as (faces 1-4) x (faces 5, 6), each half's validity and lit count found once.
 * Bits 30-31: a stride of words. */
static int32_t az_ref[1u << 20];
static int32_t el_ref[2][1024];
static unsigned char low_ok[4][1024]; /* [faces 1-4 lit][c5, c6]: valid and at most three lit in all */

static int valid_codes(unsigned long v, unsigned faces)
{
    unsigned face;
    for (face = 0; face < faces; ++face) {
        unsigned long c = (v >> (5u * face)) & 31u;
        if (c >= 20u && c <= 30u) return 0;
    }
    return 1;
}

static unsigned lit_count(unsigned long v, unsigned faces)
{
    unsigned face, n = 0;
    for (face = 0; face < faces; ++face) n += ((v >> (5u * face)) & 31u) < 19u;
    return n;
}

static unsigned long check(unsigned long v, long az, long el, unsigned long bad)
{
    long c_az = pc_azimuth_cdeg((uint32_t)v), c_el = pc_elevation_cdeg((uint32_t)v);
    if (c_az == az && c_el == el) return 0;
    if (bad < 5) printf("0x%08lX %ld %ld\n", v, c_az, c_el);
    return 1;
}

int main(int argc, char **argv)
{
    unsigned long hi, lo, v, bad = 0, high;
    unsigned lit;
    FILE *f = fopen(argv[argc - 1], "rb");
    if (!f || fread(az_ref, sizeof az_ref, 1, f) != 1 || fread(el_ref, sizeof el_ref, 1, f) != 1) return 2;
    fclose(f);
    for (lit = 0; lit < 4u; ++lit)
        for (lo = 0; lo < 1024u; ++lo) low_ok[lit][lo] = valid_codes(lo, 2u) && lit + lit_count(lo, 2u) <= 3u;
    for (hi = 0; hi < (1ul << 20); ++hi) {
        unsigned hi_lit = lit_count(hi, 4u);
        int hi_ok = valid_codes(hi, 4u) && hi_lit <= 3u;
        const unsigned char *ok = low_ok[hi_ok ? hi_lit : 0];
        const int32_t *el = el_ref[hi_lit > 0];
        int32_t az = az_ref[hi];
        unsigned long n = 0;
        for (lo = 0; lo < 1024u; ++lo) { /* branch-free: the count only */
            uint32_t w = (uint32_t)((hi << 10) | lo);
            int good = hi_ok & ok[lo];
            n += (pc_azimuth_cdeg(w) != (good ? az : PC_UNDEFINED))
                 | (pc_elevation_cdeg(w) != (good ? el[lo] : PC_UNDEFINED));
        }
        for (lo = 0; n && lo < 1024u; ++lo) { /* a mismatch: again, word by word, to print the first few */
            int good = hi_ok & ok[lo];
            bad += check((hi << 10) | lo, good ? az : PC_UNDEFINED, good ? el[lo] : PC_UNDEFINED, bad);
        }
    }
    for (high = 1; high < 4; ++high)
        for (v = 0; v < (1ul << 30); v += 4099u) bad += check(v | (high << 30), PC_UNDEFINED, PC_UNDEFINED, bad);
    printf("mismatches %lu\n", bad);
    return 0;
}
"""


def _factorised_tables(rule):
    """Python's azimuth of every (c1..c4) (faces 5, 6 unused) and elevation of every (c5, c6)."""
    words = np.arange(1 << 20, dtype=np.int64)
    az, _ = lut.lookup_cdeg((words << 10) | 0x3FF, rule)
    low = np.arange(1024, dtype=np.int64)
    el = np.stack([lut.lookup_cdeg((0xFFFFF << 10) | low, rule)[1], lut.lookup_cdeg((0x7FFF << 10) | low, rule)[1]])
    return az.astype(np.int32), el.astype(np.int32)


@pytest.mark.parametrize("rule", lut.RULES)
def test_python_lookup_is_the_factorised_tables(rule, rng):
    az_ref, el_ref = _factorised_tables(rule)
    words = rng.integers(0, 1 << 32, 200000, dtype=np.int64)
    words[:100000] = q.pack(rng.choice(np.r_[np.arange(20), [31] * 24], size=(100000, 6)))
    words[50000:100000] ^= np.int64(1) << rng.integers(0, 32, 50000)  # one bit flipped
    codes = (words[:, None] >> (5 * np.arange(5, -1, -1))) & 31
    valid = (words < 1 << 30) & np.all((codes < 20) | (codes == 31), axis=-1)
    source = np.sum(codes < 19, axis=-1) <= 3  # more faces lit: no single source
    assert 0.3 < valid.mean() < 0.7 and 0.2 < (valid & source).mean() and (valid & ~source).mean() > 0.05
    valid &= source
    side_lit = np.any(codes[:, :4] < 19, axis=-1).astype(int)
    az, el = lut.lookup_cdeg(words, rule)
    np.testing.assert_array_equal(az, np.where(valid, az_ref[(words >> 10) & 0xFFFFF], lut.UNDEFINED))
    np.testing.assert_array_equal(el, np.where(valid, el_ref[side_lit, words & 1023], lut.UNDEFINED))
    assert lut.lookup_cdeg(np.array([0x33F2FD5F]), rule)[0][0] == lut.UNDEFINED  # face 1 code 25: a bit flip


@pytest.fixture(scope="module")
def exhaustive_walks(tmp_path_factory):
    """The walk over every word, compiled once per rule and started for both rules at once (two processes:
    a CI machine's two cores); each test waits for its rule's answer."""
    runs = {}
    for rule in lut.RULES:
        folder = tmp_path_factory.mktemp(f"walk_{rule}")
        (folder / "pilsencube_lut.h").write_text(lut.c_header(rule))
        (folder / "walk.c").write_text(EXHAUSTIVE_PROGRAM)
        az_ref, el_ref = _factorised_tables(rule)
        (folder / "ref.bin").write_bytes(az_ref.astype("<i4").tobytes() + el_ref.astype("<i4").tobytes())
        exe = folder / "walk"
        subprocess.run(["gcc", "-std=c99", "-pedantic", "-O3", "-Wall", "-Wextra", "-Werror", "-I", str(folder),
                        str(folder / "walk.c"), "-o", str(exe)], check=True, capture_output=True, text=True)
        runs[rule] = subprocess.Popen([str(exe), str(folder / "ref.bin")], stdout=subprocess.PIPE, text=True)
    yield runs
    for run in runs.values():
        if run.poll() is None:
            run.kill()
            run.wait()


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc (Debian's build-essential)")
@pytest.mark.parametrize("rule", lut.RULES)
def test_c_header_agrees_with_python_on_every_vector(exhaustive_walks, rule):
    stdout, _ = exhaustive_walks[rule].communicate(timeout=600)
    assert exhaustive_walks[rule].returncode == 0 and stdout.strip().endswith("mismatches 0"), stdout


WORDS_NO_SOURCE = {int(q.pack(codes)): text for codes, text in (
    ([0] * 6, "every face at code 0"), ([0, 0, 0, 0, 0, 31], "faces 1-5 at code 0"),
    ([2, 2, 2, 2, 4, 31], "faces 1-4 at code 2, face 5 at code 4"), ([7, 31, 7, 31, 3, 3], "1, 3, 5, 6 lit"))}


@pytest.mark.parametrize("word", sorted(WORDS_NO_SOURCE))
@pytest.mark.parametrize("rule", lut.RULES)
def test_more_than_three_faces_lit_is_undetermined(word, rule, capsys):
    """No single source lights more than three faces (one of each opposite pair): the look-up answers
    UNDEFINED for both angles, as ``pilsencube decode`` says "undetermined" (it answered 90 deg / 90 deg
    for 0x00000000). The words the on-board procedure makes have at most three lit faces: unchanged."""
    assert np.sum(q.unpack(word) < q.CODE_UNLIT) > 3, WORDS_NO_SOURCE[word]
    az, el = lut.lookup_cdeg(word, rule)
    assert (int(az), int(el)) == (lut.UNDEFINED, lut.UNDEFINED), WORDS_NO_SOURCE[word]
    assert main(["decode", "--json", f"0x{word:08X}", "--rule", rule]) == 0
    import json

    record = json.loads(capsys.readouterr().out)[0]
    assert record["azimuth_deg"] is None and record["elevation_deg"] is None and record["note"]


def test_three_faces_lit_still_decode():
    """The boundary: three faces lit (one of each pair) is a reading, and decodes."""
    word = int(q.pack([5, 6, 31, 31, 9, 31]))
    assert [int(a) for a in lut.lookup_cdeg(word)] == [6250, 4750]
    assert lut.lookup_cdeg(int(q.pack([0, 0, 19, 19, 0, 19])))[1] != lut.UNDEFINED


def test_onboard_estimates_unchanged_for_simulated_scenes(rng):
    """Every unique vector thesis_codes makes has at most three lit faces, so the on-board decoding of
    simulated scenes is what it was (the extra rule only refuses words no scene makes)."""
    from pilsencube import Scene
    from pilsencube.attitude.thesis import thesis_codes
    from pilsencube.scene import simulate

    sun, nadir = rng.normal(size=(2, 2000, 3))
    scene = Scene(sun=sun / np.linalg.norm(sun, axis=-1, keepdims=True),
                  nadir=nadir / np.linalg.norm(nadir, axis=-1, keepdims=True), altitude_km=np.full(2000, 600.0))
    for model in ("thesis", "physical"):
        codes = thesis_codes(simulate(scene, model=model), q.quantizers_for(model, altitude_km=600.0))[0]
        for name, c in codes.items():
            assert np.all(np.sum(np.asarray(c) < q.CODE_UNLIT, axis=-1) <= 3), (model, name)


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc (Debian's build-essential)")
def test_c_header_says_undetermined_for_every_face_at_code_0(tmp_path):
    header = tmp_path / "pilsencube_lut.h"
    header.write_text(lut.c_header("thesis"))
    (tmp_path / "check.c").write_text(C_PROGRAM)
    subprocess.run(["gcc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-I", str(tmp_path),
                    str(tmp_path / "check.c"), "-o", str(tmp_path / "check")], check=True, capture_output=True)
    words = sorted(WORDS_NO_SOURCE)
    run = subprocess.run([str(tmp_path / "check")], input="\n".join(f"{w:x}" for w in words), capture_output=True,
                         text=True, check=True)
    answers = [line.split() for line in run.stdout.split("\n")[1044:] if line]
    assert answers == [[str(lut.UNDEFINED)] * 2] * len(words)


def test_memory_fits_the_aduc842():
    total = sum(lut.memory_bytes().values())
    assert total == 2048 + 40
    assert total < 62 * 1024


def test_decode_the_issue_example(capsys):
    vector = q.pack(np.array([6, 12, 31, 31, 19, 31]))
    assert main(["decode", f"{int(vector):x}"]) == 0
    out = capsys.readouterr().out
    assert "azimuth 32.5°" in out and "elevation 0.0°" in out


def test_decode_json(capsys):
    assert main(["decode", "--json", "0x0CCFFE7F", "3FFFFFFF"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data[0]["azimuth_deg"] == 32.5 and data[0]["elevation_deg"] == 0.0
    assert data[1]["azimuth_deg"] is None and data[1]["codes"] == [31] * 6


@pytest.mark.parametrize("bad, message", [("zz", "not a hexadecimal"), ("0x40000000", "more than 30 bits"),
                                          ("0x0CCFFE74", "code 20"), ("", "not a hexadecimal")])
def test_decode_rejects_malformed_input(bad, message, capsys):
    assert main(["decode", bad]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_decode_cli_exit_code_and_no_traceback():
    run = subprocess.run([sys.executable, "-m", "pilsencube.cli", "decode", "nothex"], capture_output=True, text=True)
    assert run.returncode == 2 and "Traceback" not in run.stderr and "not a hexadecimal" in run.stderr


def test_lut_cli_reports_unwritable_path(tmp_path, capsys):
    assert main(["lut", "--c", str(tmp_path / "missing" / "x.h")]) == 2
    assert "cannot write" in capsys.readouterr().err


def test_header_carries_the_face_split_threshold(tmp_path):
    from pilsencube.attitude.onboard import earth_threshold_C

    assert "#define PC_TVIS_EARTH_CDEGC (-20240)" in lut.c_header("thesis")
    assert main(["lut", "--c", str(tmp_path / "v.h"), "--rule", "vector"]) == 0
    assert f"#define PC_TVIS_EARTH_CDEGC ({round(earth_threshold_C() * 100)})" in (tmp_path / "v.h").read_text()
    with pytest.raises(ValueError, match="tvis_earth_C"):
        lut.c_header("thesis", tvis_earth_C=-300.0)
