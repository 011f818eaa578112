"""On-board look-up tables (Karel 2013, sec. 5.3.5, Table C.3) and their C99 export.

The azimuth needs two faces, one of the X pair (1 or 3) and one of the Y pair (2 or 4): a 32 x 32 table
indexed by their two 5-bit codes holds the angle within the quadrant of faces 1 and 2, and the face pair
maps it to the others by the cube's symmetry (1-2: T, 3-2: 180 - T, 3-4: 180 + T, 1-4: 360 - T). The
elevation needs one face, 5 or 6: a 20-entry table (Table C.3) and a sign. Angles are integer
centi-degrees; ``UNDEFINED`` (-32768) where nothing is lit, a code is invalid (20-30) or more than three
faces are lit (no single source lights more: ``0x00000000``, every face at code 0, is not a reading).
"""
import numpy as np

from . import thesis_data as td
from .quantize import CODE_UNLIT, CODE_UNUSED, N_STATES, bin_center_deg, face_plane_angle_deg

#: The angle of a word that determines none (no face lit, or not a valid unique vector), centi-deg.
UNDEFINED = -32768
#: The azimuth rules of :func:`azimuth_table_deg`: the thesis's (sec. 5.3.2) and the two-cosine one.
RULES = ("thesis", "vector")


def _lit(code):
    return np.asarray(code) < CODE_UNLIT


def _valid(code):
    code = np.asarray(code)
    return (code < N_STATES) | (code == CODE_UNUSED)


def azimuth_table_deg(rule="thesis"):
    """The 32 x 32 quadrant table T[code_x, code_y], deg (NaN undefined).

    Parameters
    ----------
    rule : {"thesis", "vector"}
        ``"thesis"``: sec. 5.3.2: T = beta(code_y) = 90 - bin centre when both faces are lit, 90 with only
        the Y face, 0 with only the X face. ``"vector"``: T = atan2(cos theta_y, cos theta_x) from both
        bin centres.

    Returns
    -------
    ndarray, shape (32, 32)
        Azimuth within the quadrant of faces 1 and 2, deg, indexed by the X face's code and the Y
        face's; NaN where neither face is lit or a code is invalid (20-30).

    Raises
    ------
    ValueError
        If ``rule`` is not one of :data:`RULES`.

    References
    ----------
    Karel 2013, sec. 5.3.2 (the azimuth rules) and sec. 5.3.5 (the 2^10-entry table).

    Examples
    --------
    >>> import pilsencube as pc
    >>> table = pc.lut.azimuth_table_deg()
    >>> table.shape, float(table[5, 6]), float(table[19, 4])
    ((32, 32), 62.5, 90.0)
    >>> round(float(pc.lut.azimuth_table_deg("vector")[5, 6]), 2)
    43.83
    """
    if rule not in RULES:
        raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
    cx, cy = np.meshgrid(np.arange(32), np.arange(32), indexing="ij")
    lx, ly = _lit(cx), _lit(cy)
    if rule == "thesis":
        t = np.where(lx & ly, face_plane_angle_deg(np.clip(cy, 0, CODE_UNLIT)), np.where(ly, 90.0, 0.0))
    else:
        cos_x = np.where(lx, np.cos(np.radians(bin_center_deg(np.clip(cx, 0, CODE_UNLIT)))), 0.0)
        cos_y = np.where(ly, np.cos(np.radians(bin_center_deg(np.clip(cy, 0, CODE_UNLIT)))), 0.0)
        t = np.degrees(np.arctan2(cos_y, cos_x))
    return np.where((lx | ly) & _valid(cx) & _valid(cy), t, np.nan)


def elevation_table_deg():
    """Table C.3: elevation of codes 0...19 of face 5 (face 6: the negative), deg.

    Returns
    -------
    ndarray, shape (20,)
        90 deg minus each code's bin centre (:func:`pilsencube.quantize.face_plane_angle_deg`), deg.

    References
    ----------
    Karel 2013, Table C.3 and sec. 5.3.5.

    Examples
    --------
    >>> import pilsencube as pc
    >>> table = pc.lut.elevation_table_deg()
    >>> table.shape, table[:3].tolist(), float(table[-1])
    ((20,), [90.0, 87.5, 82.5], 0.0)
    """
    return face_plane_angle_deg(np.arange(N_STATES))


def to_cdeg(deg):
    """Degrees to integer centi-degrees, UNDEFINED for NaN.

    Parameters
    ----------
    deg : float or array_like
        Angles, deg; NaN for undefined.

    Returns
    -------
    ndarray of int32
        ``round(100 * deg)``, centi-deg, the shape of ``deg``; :data:`UNDEFINED` (-32768) for NaN.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> pc.lut.to_cdeg([12.34, -2.5, np.nan]).tolist()
    [1234, -250, -32768]
    """
    deg = np.asarray(deg, dtype=float)
    return np.where(np.isnan(deg), UNDEFINED, np.round(np.nan_to_num(deg) * 100)).astype(np.int32)


def lookup_cdeg(vector, rule="thesis"):
    """Azimuth and elevation of unique vectors through the tables, as the satellite would, centi-deg.

    Parameters
    ----------
    vector : int or array_like of int
        32-bit words as the processor holds them, 0 ... 2^32 - 1 (the unique vector of
        :func:`pilsencube.quantize.pack` in bits 29-0).
    rule : {"thesis", "vector"}
        The azimuth table used (:func:`azimuth_table_deg`).

    Returns
    -------
    az_cdeg, el_cdeg : ndarray of int32
        Azimuth in [0, 36000) and elevation in [-9000, 9000], centi-deg, the shape of ``vector``.
        UNDEFINED where undetermined (azimuth: no side face lit; both: no face lit, or more than three
        faces lit, which no single source makes) and where the word is not a valid unique vector (bit 30
        or 31 set, or a face with code 20-30): a bit flip never yields a plausible angle.
        :func:`c_header`'s functions return the same for every word.

    Raises
    ------
    ValueError
        If ``vector`` is not of an integer type or a word is outside 0 ... 2^32 - 1.

    References
    ----------
    Karel 2013, sec. 5.3.2 (the face-pair rules) and sec. 5.3.5 (the tables).

    Examples
    --------
    Faces 1 and 2 lit (codes 5 and 6: 20-25 and 25-30 deg from their normals), face 5 at code 9:

    >>> import pilsencube as pc
    >>> word = pc.quantize.pack([5, 6, 31, 31, 9, 31])
    >>> az, el = pc.lut.lookup_cdeg(word)
    >>> f"az {az / 100:.2f} deg, el {el / 100:.2f} deg"
    'az 62.50 deg, el 47.50 deg'
    >>> [int(a) for a in pc.lut.lookup_cdeg(1 << 31)]  # bit 31 set: not a unique vector
    [-32768, -32768]
    """
    words = np.asarray(vector)
    if not np.issubdtype(words.dtype, np.integer):
        raise ValueError(f"vector must be integers, got {words.dtype}")
    if np.any((words < 0) | (words >= 1 << 32)):
        raise ValueError("vector must be a 32-bit word (0 ... 0xFFFFFFFF)")
    words = words.astype(np.int64)
    codes = (words[..., None] >> (5 * np.arange(5, -1, -1))) & 0b11111
    # More than three faces lit (one of each opposite pair at most): no single source, e.g. 0x00000000.
    valid = (words < 1 << 30) & np.all(_valid(codes), axis=-1) & (np.sum(_lit(codes), axis=-1) <= 3)
    table = to_cdeg(azimuth_table_deg(rule))
    x_is_3 = ~_lit(codes[..., 0]) & _lit(codes[..., 2])
    y_is_4 = ~_lit(codes[..., 1]) & _lit(codes[..., 3])
    cx = np.where(x_is_3, codes[..., 2], codes[..., 0])
    cy = np.where(y_is_4, codes[..., 3], codes[..., 1])
    # Unused (31) and unlit (19) read the same in the table.
    t = table[np.where(cx == CODE_UNUSED, CODE_UNLIT, cx), np.where(cy == CODE_UNUSED, CODE_UNLIT, cy)].astype(np.int32)
    az = np.where(x_is_3, np.where(y_is_4, 18000 + t, 18000 - t), np.where(y_is_4, 36000 - t, t)) % 36000
    az = np.where(t == UNDEFINED, UNDEFINED, az)
    el_table = to_cdeg(elevation_table_deg())
    lit5, lit6 = _lit(codes[..., 4]), _lit(codes[..., 5])
    el = np.where(lit5, el_table[np.clip(codes[..., 4], 0, 19)],
                  np.where(lit6, -el_table[np.clip(codes[..., 5], 0, 19)], 0))
    none = ~np.any(_lit(codes), axis=-1)
    az, el = np.where(valid, az, UNDEFINED), np.where(valid & ~none, el, UNDEFINED)
    return az.astype(np.int32), el.astype(np.int32)


def memory_bytes():
    """Flash taken by the two tables (int16), bytes.

    Returns
    -------
    dict
        ``azimuth_table`` (32 x 32 entries) and ``elevation_table`` (20 entries), bytes.

    References
    ----------
    Karel 2013, sec. 5.3.5 (the table sizes).

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.lut.memory_bytes()
    {'azimuth_table': 2048, 'elevation_table': 40}
    """
    return {"azimuth_table": 32 * 32 * 2, "elevation_table": N_STATES * 2}


def c_header(rule="thesis", tvis_earth_C=td.TVIS_EARTH_C):
    """A self-contained C99 header: the two tables and lookup functions on the 30-bit unique vector.

    Parameters
    ----------
    rule : {"thesis", "vector"}
        The azimuth table exported (:func:`azimuth_table_deg`).
    tvis_earth_C : float
        The face split's thermopile threshold, deg C, exported as ``PC_TVIS_EARTH_CDEGC``
        (centi-degrees): the thesis's -202.4, or the repaired on-board algorithm's
        (``pilsencube.attitude.onboard.earth_threshold_C``; ``pilsencube lut --rule vector`` uses it).

    Returns
    -------
    str
        The header's text: ``pc_azimuth_lut`` (1024 int16), ``pc_elevation_lut`` (20 int16) and the
        inline functions ``pc_azimuth_cdeg`` and ``pc_elevation_cdeg``, which return what
        :func:`lookup_cdeg` returns for every 32-bit word.

    Raises
    ------
    ValueError
        If ``tvis_earth_C`` is not finite or is below absolute zero (-273.15 deg C).

    References
    ----------
    Karel 2013, sec. 5.3.5 and Table C.3.

    Examples
    --------
    >>> import pilsencube as pc
    >>> header = pc.lut.c_header()
    >>> "#define PC_TVIS_EARTH_CDEGC (-20240)" in header, "pc_azimuth_lut[1024]" in header
    (True, True)
    """
    if not np.isfinite(tvis_earth_C) or tvis_earth_C < -273.15:
        raise ValueError(f"tvis_earth_C must be a temperature above absolute zero, got {tvis_earth_C!r}")
    az = to_cdeg(azimuth_table_deg(rule)).ravel()
    el = to_cdeg(elevation_table_deg())

    def rows(values, per_line=16):
        items = [f"{int(v)}" for v in values]
        return ",\n".join("    " + ", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line))

    return f"""/* PilsenCUBE attitude look-up tables, rule "{rule}" (Karel 2013, sec. 5.3.5, Table C.3).
 * Generated by pilsencube.lut.c_header(); do not edit. Angles in integer centi-degrees.
 * Unique vector: six 5-bit codes, face 1 in bits 29-25 ... face 6 in bits 4-0; codes 0-18 lit,
 * 19 not lit (at or below the 90 deg value), 31 not used, 20-30 invalid. A word with an invalid code,
 * with bit 30 or 31 set, or with more than three faces lit (no single source lights more, e.g.
 * 0x00000000: every face at code 0) gives PC_UNDEFINED for both angles.
 */
#ifndef PILSENCUBE_LUT_H
#define PILSENCUBE_LUT_H

#include <stdint.h>

/* Where the two tables live. With gcc and most 32-bit toolchains `static const` data goes to flash
 * (.rodata). On an 8051 such as the ADuC842 `const` alone does not choose the memory: the compiler puts
 * the tables where its memory model puts data (internal or external RAM, copied from flash at start-up)
 * unless they are qualified for code memory. Define PC_CODE_MEMORY to that qualifier, e.g.
 * -DPC_CODE_MEMORY=__code for SDCC (Keil C51: code). Default: empty (standard C99). */
#ifndef PC_CODE_MEMORY
#define PC_CODE_MEMORY
#endif

#define PC_CODE_UNLIT 19u
#define PC_CODE_UNUSED 31u
#define PC_UNDEFINED (-32768)
/* Face split: a thermopile reading above this sees the Earth (centi-degrees Celsius). */
#define PC_TVIS_EARTH_CDEGC ({int(round(tvis_earth_C * 100))})

/* Angle within the quadrant of faces 1 and 2, index (code_x << 5) | code_y. */
static PC_CODE_MEMORY const int16_t pc_azimuth_lut[1024] = {{
{rows(az)}
}};

/* Table C.3: elevation of codes 0-19 of face 5 (face 6: negative). */
static PC_CODE_MEMORY const int16_t pc_elevation_lut[20] = {{
{rows(el, 10)}
}};

static inline uint32_t pc_code(uint32_t vector, unsigned face)
{{
    return (vector >> (5u * (6u - face))) & 31u;
}}

static inline int pc_lit(uint32_t code)
{{
    return code < PC_CODE_UNLIT;
}}

/* A valid unique vector: bits 30-31 clear, every code 0-19 or 31, at most three faces lit. */
static inline int pc_valid(uint32_t vector)
{{
    unsigned face, lit = 0u;
    if (vector >> 30) {{
        return 0;
    }}
    for (face = 1u; face <= 6u; ++face) {{
        uint32_t code = pc_code(vector, face);
        if (code > PC_CODE_UNLIT && code != PC_CODE_UNUSED) {{
            return 0;
        }}
        lit += (unsigned)pc_lit(code);
    }}
    return lit <= 3u;
}}

static inline uint32_t pc_table_code(uint32_t code)
{{
    return code == PC_CODE_UNUSED ? PC_CODE_UNLIT : code;
}}

/* Azimuth in centi-degrees [0, 36000), or PC_UNDEFINED when no side face is lit or the word is not valid. */
static inline int32_t pc_azimuth_cdeg(uint32_t vector)
{{
    int x_is_3 = !pc_lit(pc_code(vector, 1u)) && pc_lit(pc_code(vector, 3u));
    int y_is_4 = !pc_lit(pc_code(vector, 2u)) && pc_lit(pc_code(vector, 4u));
    uint32_t cx = pc_table_code(pc_code(vector, x_is_3 ? 3u : 1u));
    uint32_t cy = pc_table_code(pc_code(vector, y_is_4 ? 4u : 2u));
    int32_t t = pc_azimuth_lut[(cx << 5) | cy];
    int32_t az;
    if (t == PC_UNDEFINED || !pc_valid(vector)) {{
        return PC_UNDEFINED;
    }}
    if (x_is_3) {{
        az = y_is_4 ? 18000 + t : 18000 - t;
    }} else {{
        az = y_is_4 ? 36000 - t : t;
    }}
    return az % 36000;
}}

/* Elevation in centi-degrees from face 5 (+) or 6 (-), 0 if neither is lit; PC_UNDEFINED if no face is
 * or the word is not valid. */
static inline int32_t pc_elevation_cdeg(uint32_t vector)
{{
    unsigned face;
    uint32_t c5 = pc_code(vector, 5u), c6 = pc_code(vector, 6u);
    int any = 0;
    for (face = 1u; face <= 6u; ++face) {{
        any |= pc_lit(pc_code(vector, face));
    }}
    if (!any || !pc_valid(vector)) {{
        return PC_UNDEFINED;
    }}
    if (pc_lit(c5)) {{
        return pc_elevation_lut[c5];
    }}
    if (pc_lit(c6)) {{
        return -pc_elevation_lut[c6];
    }}
    return 0;
}}

#endif /* PILSENCUBE_LUT_H */
"""
