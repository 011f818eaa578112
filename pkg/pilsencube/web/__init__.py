"""The kernel-free explorer for the published book: an ES module, its CSS and the package's model data.

``explorer_html()`` returns one self-contained HTML fragment (for :class:`IPython.display.HTML`): the
JavaScript, the CSS and the model data (JSON, :mod:`pilsencube.web.data`) are inlined, so it works offline
in a static page, and several explorers on one page are independent (the data is parsed once per page).
The reference frame is :class:`pilsencube.widgets.CubeExplorer`'s: nadir = -Z_ref, the Sun at
``sun_az_deg``/``sun_el_deg``, and ``Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True)`` maps
body into reference.

Test contract: the root element carries ``data-pilsencube-explorer``; ``element.explorer.set({...})`` takes
``sun_az_deg``, ``sun_el_deg``, ``yaw_deg``, ``pitch_deg``, ``roll_deg``, ``altitude_km``, ``model``,
``method`` and ``element.explorer.state()`` returns the body vectors, the 18 readings, the codes, the unique
vectors, the estimate and the eclipse (NaN as null). A bad control is refused, never clamped, with an error
naming it: ``set`` throws a TypeError (not a number: a string, null) or a RangeError (NaN, infinite, beyond
the slider's ends, an unknown model or method) and applies none of the values; :func:`explorer_html` raises
TypeError or ValueError.
"""
import html
import itertools
import json
from importlib import resources

from .data import SLIDERS, model_data_json

CONTROLS = tuple(SLIDERS) + ("model", "method")
MODELS = ("thesis", "physical")
METHODS = ("thesis", "vector")
_counter = itertools.count()


def asset(name):
    """Text of a file shipped with this package (``explorer.js``, ``explorer.css``).

    Parameters
    ----------
    name : str
        The file's name inside ``pilsencube/web``.

    Returns
    -------
    str
        Its text (UTF-8).

    Raises
    ------
    FileNotFoundError
        If the package ships no such file.

    Examples
    --------
    >>> from pilsencube.web import asset
    >>> asset("explorer.js").splitlines()[0][:40]
    '// PilsenCUBE explorer without a kernel:'
    """
    return resources.files(__package__).joinpath(name).read_text(encoding="utf-8")


def explorer_html(compact=False, models=None, **initial_values):
    """A self-contained HTML fragment with a live explorer of the cube.

    Parameters
    ----------
    compact : bool
        ``True``: the cube, the sliders and the unique vector only (the principles chapter); the data
        holds only the initial model (default ``"thesis"``).
    models : sequence of {"thesis", "physical"}, optional
        The forward models the reader can choose between (default: both; compact: the initial one).
    **initial_values
        Initial controls: ``sun_az_deg``, ``sun_el_deg``, ``yaw_deg``, ``pitch_deg``, ``roll_deg`` (deg),
        ``altitude_km``, ``model`` ("thesis" / "physical"), ``method`` ("thesis" / "vector"). Numbers
        within the sliders' ranges (:data:`pilsencube.geometry.EXPLORER_SLIDERS`): a string, a bool or
        NaN raises TypeError / ValueError naming the control, a value beyond a slider's end ValueError.

    Returns
    -------
    str
        ``<div data-pilsencube-explorer>`` with its ``<style>``, the data (``<script type="application/json">``)
        and an inline ES module that mounts the explorer.

    Raises
    ------
    TypeError
        For a slider value that is not a number (a string, even "30", a bool, None), naming the control.
    ValueError
        For an unknown control, a slider value that is not finite or outside its range
        (:data:`pilsencube.geometry.EXPLORER_SLIDERS`), an unknown ``method``, ``models`` that is not a
        non-empty sequence of model names, or a ``model`` that is not among ``models``.

    Examples
    --------
    The compact explorer carries the thesis model's data only, so it is small and quick to make (the
    full one, with the physical model's tables, takes seconds and half a megabyte):

    >>> from pilsencube.web import explorer_html
    >>> fragment = explorer_html(compact=True, sun_az_deg=45.0)
    >>> fragment.startswith("<div"), fragment.count("data-pilsencube-explorer")
    (True, 1)
    >>> len(fragment) < 200_000  # characters
    True
    >>> explorer_html(compact=True, sun_el_deg=95.0)
    Traceback (most recent call last):
    ...
    ValueError: sun_el_deg must be ...within [-90, 90], got 95.0
    """
    unknown = set(initial_values) - set(CONTROLS)
    if unknown:
        raise ValueError(f"unknown controls {sorted(unknown)}; expected some of {list(CONTROLS)}")
    for name in SLIDERS:
        if name in initial_values:
            lo, hi = SLIDERS[name][:2]
            value = initial_values[name]
            try:  # a number: not a string (not even "30"), not a bool
                if isinstance(value, (str, bytes, bool)) or getattr(getattr(value, "dtype", None), "kind", "") == "b":
                    raise TypeError
                number = float(value)
            except (TypeError, ValueError):
                raise TypeError(f"{name} must be a number, got {value!r}") from None
            if not lo <= number <= hi:  # NaN and infinities too; refused, never clamped
                raise ValueError(f"{name} must be a finite number within [{lo:g}, {hi:g}], got {value!r}")
            initial_values[name] = number
    if initial_values.get("method", "vector") not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {initial_values['method']!r}")
    if models is None:
        models = (initial_values.get("model", "thesis"),) if compact else MODELS
    else:
        names = _names(models)
        if not names or not all(isinstance(m, str) and m in MODELS for m in names):
            raise ValueError(f"models must be a non-empty sequence of some of {MODELS}, got {models!r}")
        models = names
    models = tuple(m for m in MODELS if m in set(models))
    if not models or initial_values.get("model", models[-1]) not in models:
        raise ValueError(f"model must be one of {models or MODELS}, got {initial_values.get('model')!r}")
    initial_values.setdefault("model", "physical" if "physical" in models else models[0])
    uid = f"pilsencube-explorer-{next(_counter)}-{id(initial_values):x}"
    data = model_data_json(models)
    module = asset("explorer.js")
    options = json.dumps({"compact": bool(compact)})
    init = json.dumps(initial_values)
    return f"""<div id="{uid}" class="pc-explorer" data-pilsencube-explorer>
<style>{asset("explorer.css")}</style>
<noscript>The explorer needs JavaScript.</noscript>
<script type="application/json" class="pc-data">{data}</script>
<script type="module">
{module}
const root = document.getElementById({json.dumps(uid)});
mount(root, root.querySelector("script.pc-data").textContent, {init}, {options});
</script>
</div>"""


def _names(value):
    """``value`` as a tuple, or None if it is a string or not iterable."""
    if isinstance(value, str):
        return None
    try:
        return tuple(value)
    except TypeError:
        return None


def explorer_page(*explorers, title="PilsenCUBE explorer"):
    """A complete HTML page around ``explorers`` (fragments from :func:`explorer_html`), for tests and benchmarks.

    Parameters
    ----------
    *explorers : str
        HTML fragments, placed in the body one after another.
    title : str, optional
        The page's title (HTML-escaped here).

    Returns
    -------
    str
        An HTML5 document (``<!doctype html>``, UTF-8).

    Examples
    --------
    >>> from pilsencube.web import explorer_page
    >>> page = explorer_page("<p>one</p>", "<p>two</p>", title="Faces & codes")
    >>> page[:15], "<title>Faces &amp; codes</title>" in page
    ('<!doctype html>', True)
    """
    body = "\n".join(explorers)
    return (f"<!doctype html><html lang=en><head><meta charset=utf-8><title>{html.escape(title)}</title></head>"
            f"<body>{body}</body></html>")


__all__ = ["explorer_html", "explorer_page", "asset"]
