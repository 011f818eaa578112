"""The interactive cube explorer: rotate the cube, see the 18 readings, the codes and the estimates.

The reference frame has the Earth straight below (nadir = -Z_ref) and the Sun at ``sun_az_deg``,
``sun_el_deg``. The cube's attitude is intrinsic Z-Y-X (yaw, pitch, roll):
``Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True)`` maps body axes into the reference
frame, so a body-frame vector is ``R.inv().apply(v_ref)``.
"""
import numpy as np

from . import plotting
from .attitude import estimate as estimate_attitude
from .earth import angular_radius_deg
from .electronics import THESIS_ELECTRONICS
from .attitude.thesis import thesis_codes
from .geometry import EXPLORER_SLIDERS, FACE_NORMALS, angle_between_deg, body_vectors, vector_to_azel
from .quantize import pack, quantizers_for
from .scene import Scene, simulate

SLIDERS = EXPLORER_SLIDERS


def body_scene(sun_az_deg, sun_el_deg, yaw_deg, pitch_deg, roll_deg, altitude_km):
    """The scene in the body frame for the explorer's controls and the rotation body -> reference.

    See :func:`pilsencube.geometry.body_vectors`; any argument may be an array (a batch of settings).

    Parameters
    ----------
    sun_az_deg, sun_el_deg : float or array_like
        The Sun's azimuth and elevation in the reference frame (nadir = -Z_ref), deg; elevation within
        [-90, 90].
    yaw_deg, pitch_deg, roll_deg : float or array_like
        The cube's intrinsic Z-Y-X attitude, deg.
    altitude_km : float or array_like
        Altitude above the mean Earth radius, km. All six broadcast.

    Returns
    -------
    scene : pilsencube.Scene
        ``sun`` and ``nadir`` as body-frame unit vectors, shape (..., 3), and ``altitude_km``.
    rotation : scipy.spatial.transform.Rotation
        Body -> reference; one rotation for scalar input, else one per setting (flattened).

    Raises
    ------
    ValueError
        From :func:`pilsencube.geometry.body_vectors` (an angle not a finite real number, ``sun_el_deg``
        outside [-90, 90], shapes that do not broadcast) or from the Scene (a bad altitude).

    Examples
    --------
    >>> from pilsencube.widgets import body_scene
    >>> scene, rotation = body_scene(30.0, 20.0, 0.0, 0.0, 0.0, 600.0)  # unrotated
    >>> scene.sun.round(3).tolist(), scene.nadir.tolist(), float(scene.altitude_km)
    ([0.814, 0.47, 0.342], [0.0, 0.0, -1.0], 600.0)
    >>> body_scene([0.0, 90.0], 0.0, 0.0, 0.0, 0.0, 600.0)[0].sun.shape  # two
    (2, 3)
    """
    sun, nadir, rotation = body_vectors(sun_az_deg, sun_el_deg, yaw_deg, pitch_deg, roll_deg)
    return Scene(sun=sun, nadir=nadir, altitude_km=altitude_km), rotation


class CubeExplorer:
    """ipywidgets + matplotlib explorer of one scene.

    Attributes
    ----------
    controls : dict
        Name -> widget: ``sun_az_deg``, ``sun_el_deg``, ``yaw_deg``, ``pitch_deg``, ``roll_deg``,
        ``altitude_km`` (sliders: values outside their range are clamped by the widget), ``model``
        ("thesis" / "physical"), ``electronics`` (realistic ADC readout on/off), ``method``
        ("thesis" / "vector").
    scene : pilsencube.Scene
        The current scene in the body frame (one scene).
    readings : pilsencube.Readings
        Its simulated readings (18 of them: three detectors on six faces).
    estimate : pilsencube.Estimate
        The estimate from those readings; ``scene``, ``readings`` and ``estimate`` are updated before a
        control's callback returns.
    rotation : scipy.spatial.transform.Rotation
        The current attitude, body -> reference.
    figure : matplotlib.figure.Figure
        The cube (body frame) and the codes above, the three detectors' bars below; 6.9 in wide.
    widget : ipywidgets.Widget
        The container to display.

    Parameters
    ----------
    seed : int
        Seed of the noise generator (realistic electronics).
    **values
        Initial control values, by the names of ``controls`` (sliders in deg and km).

    Raises
    ------
    ValueError
        For a control name that is not one of ``controls``.

    Examples
    --------
    The Sun straight in front of face 1, the cube unrotated: the estimate finds it exactly.

    >>> import matplotlib.pyplot as plt
    >>> from pilsencube.geometry import angle_between_deg
    >>> from pilsencube.widgets import CubeExplorer
    >>> explorer = CubeExplorer(model="thesis", sun_az_deg=0.0, sun_el_deg=0.0,
    ...                         yaw_deg=0.0, pitch_deg=0.0, roll_deg=0.0)
    >>> error = angle_between_deg(explorer.estimate.sun_vector, explorer.scene.sun)
    >>> f"Sun error {float(error):.1f} deg"
    'Sun error 0.0 deg'
    >>> len(explorer.figure.axes)  # the cube, the code table, three bar charts
    5
    >>> plt.close(explorer.figure)
    """

    def __init__(self, seed=0, **values):
        import ipywidgets as w
        import matplotlib.pyplot as plt

        self.rng = np.random.default_rng(seed)
        self.controls = {name: w.FloatSlider(value=d, min=lo, max=hi, step=st, description=name,
                                             continuous_update=False, style={"description_width": "90px"})
                         for name, (lo, hi, st, d) in SLIDERS.items()}
        self.controls["model"] = w.Dropdown(options=["thesis", "physical"], value="physical", description="model")
        self.controls["electronics"] = w.Checkbox(value=False, description="realistic electronics")
        self.controls["method"] = w.Dropdown(options=["thesis", "vector", "least_squares"], value="vector",
                                             description="estimator")
        unknown = set(values) - set(self.controls)
        if unknown:
            raise ValueError(f"unknown controls {sorted(unknown)}; expected some of {sorted(self.controls)}")
        for name, value in values.items():
            self.controls[name].value = value
        self._interactive = "widget" in plt.get_backend().lower() or "ipympl" in plt.get_backend().lower()
        with plt.ioff():
            self.figure = plt.figure(figsize=(plotting.BOOK_WIDTH_IN, 6.4), dpi=80)  # the book's column
        self._build_figure()
        self.output = w.Output()
        self.text = w.HTML()
        box = w.VBox(list(self.controls.values()), layout=w.Layout(width="330px"))
        view = self.figure.canvas if self._interactive else self.output
        self.widget = w.HBox([box, w.VBox([view, self.text])])
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
        self.update()

    # ------------------------------------------------------------------ computation
    def values(self):
        """The controls' current values.

        Returns
        -------
        dict
            Control name -> value: the sliders' floats (deg, km), ``model`` and ``method`` (str),
            ``electronics`` (bool).

        Examples
        --------
        >>> import matplotlib.pyplot as plt
        >>> from pilsencube.widgets import CubeExplorer
        >>> explorer = CubeExplorer(model="thesis", altitude_km=800.0)
        >>> explorer.values()["altitude_km"], explorer.values()["method"]
        (800.0, 'vector')
        >>> plt.close(explorer.figure)
        """
        return {name: c.value for name, c in self.controls.items()}

    def compute(self):
        """Recompute ``scene``, ``readings`` and ``estimate`` from the controls (no drawing).

        Returns
        -------
        None
            The results are set on the explorer (``scene``, ``rotation``, ``readings``, ``estimate``).

        Examples
        --------
        >>> import matplotlib.pyplot as plt
        >>> from pilsencube.widgets import CubeExplorer
        >>> explorer = CubeExplorer(model="thesis")
        >>> explorer.controls["altitude_km"].value = 1000.0  # recomputes, redraws
        >>> explorer.compute()  # the same, without the drawing
        >>> float(explorer.scene.altitude_km), explorer.readings.tps_C.shape
        (1000.0, (6,))
        >>> plt.close(explorer.figure)
        """
        v = self.values()
        self.scene, self.rotation = body_scene(v["sun_az_deg"], v["sun_el_deg"], v["yaw_deg"], v["pitch_deg"],
                                               v["roll_deg"], v["altitude_km"])
        electronics = THESIS_ELECTRONICS if v["electronics"] else None
        self.readings = simulate(self.scene, model=v["model"], noise=electronics, rng=self.rng if electronics else None)
        self.estimate = estimate_attitude(self.readings, method=v["method"], model=v["model"],
                                          altitude_km=v["altitude_km"])

    def update(self):
        """Recompute from the controls and redraw (what a control's change triggers).

        Returns
        -------
        None
            :meth:`compute`, then :meth:`draw`.

        Examples
        --------
        >>> import matplotlib.pyplot as plt
        >>> from pilsencube.widgets import CubeExplorer
        >>> explorer = CubeExplorer(model="thesis")
        >>> explorer.update()
        >>> "estimator: vector" in explorer.code_text.get_text()
        True
        >>> plt.close(explorer.figure)
        """
        self.compute()
        self.draw()

    def _on_change(self, change):
        self.update()

    # ------------------------------------------------------------------ drawing
    def _build_figure(self):
        fig = self.figure
        # The cube and the codes above, the three detectors' bars below: fits the book's column at full size.
        grid = fig.add_gridspec(2, 1, height_ratios=[1.45, 1], hspace=0.12, left=0.09, right=0.99, top=1.0,
                                bottom=0.08)
        top = grid[0].subgridspec(1, 2, width_ratios=[1, 1.1], wspace=0.0)
        bottom = grid[1].subgridspec(1, 3, wspace=0.55)
        self.ax_cube = fig.add_subplot(top[0], projection="3d")
        plotting.draw_cube(self.ax_cube, title="cube (body frame)", view=(20, -40))
        self.ax_cube.set_xlabel("X", labelpad=2)
        self.ax_cube.set_ylabel("Y", labelpad=2)
        self.ax_cube.set_zlabel("")  # Z's ticks and label would run into the codes beside it
        for axis in (self.ax_cube.xaxis, self.ax_cube.yaxis, self.ax_cube.zaxis):
            axis.set_ticks([-1, 0, 1])
        self.ax_cube.set_zticklabels([])
        self.cube_faces = self.ax_cube.collections[0]
        self.sun_line, = self.ax_cube.plot([0, 0], [0, 0], [0, 0], color="orange", lw=2.5, label="Sun")
        self.nadir_line, = self.ax_cube.plot([0, 0], [0, 0], [0, 0], color="tab:blue", lw=2.5, label="nadir")
        self.earth_ring, = self.ax_cube.plot([0], [0], [0], color="tab:blue", lw=1, alpha=0.6, label="Earth's edge")
        self.ax_cube.legend(loc="upper left", bbox_to_anchor=(-0.12, 1.0), fontsize="x-small")
        self.ax_bars = [fig.add_subplot(bottom[i]) for i in range(3)]
        self.ax_codes = fig.add_subplot(top[1])
        self.ax_codes.axis("off")
        self.bars = []
        for ax, (label, color) in zip(self.ax_bars, (("EPD (µA)", "tab:purple"), ("BPW (mA)", "tab:green"),
                                                     ("TPS (°C)", "tab:red"))):
            self.bars.append(ax.bar(np.arange(1, 7), np.zeros(6), color=color))
            ax.set_ylabel(label)
            ax.set_xticks(range(1, 7))
            ax.set_xlabel("face")
        self.code_text = self.ax_codes.text(0.1, 0.92, "", family="monospace", fontsize=8.5, va="top",
                                            transform=self.ax_codes.transAxes)

    def draw(self):
        """Redraw the figure and the summary table from the current ``scene``, ``readings``, ``estimate``.

        The faces are coloured by what lights them (the Sun, albedo, the Earth's infrared), the Sun and
        nadir drawn as arrows with the Earth's edge, the bars set to the 18 readings (EPD in uA, BPW in
        mA, TPS in deg C), the code table rewritten; then shown in the widget's output (nothing outside
        a notebook).

        Returns
        -------
        None

        Examples
        --------
        >>> import matplotlib.pyplot as plt
        >>> from pilsencube.widgets import CubeExplorer
        >>> explorer = CubeExplorer(model="thesis")
        >>> explorer.draw()
        >>> [ax.get_ylabel() for ax in explorer.ax_bars]
        ['EPD (µA)', 'BPW (mA)', 'TPS (°C)']
        >>> plt.close(explorer.figure)
        """
        r, s = self.readings, self.scene
        brightest = max(r.bpw_A.max(), 1e-12)
        sun_faces = np.clip(s.sun @ FACE_NORMALS.T, 0, None) * (~s.eclipsed)
        sun_share = np.where(sun_faces > 0, r.bpw_A / brightest, 0.0)
        albedo_share = np.where(sun_faces > 0, 0.0, r.bpw_A / brightest)
        ir_share = np.clip((r.tps_C + 273.15) / 300.0, 0, 1) ** 4
        self.cube_faces.set_facecolor(plotting.face_colors(sun_share, albedo_share, 0.6 * ir_share))
        for line, vec in ((self.sun_line, s.sun), (self.nadir_line, s.nadir)):
            end = 1.4 * np.asarray(vec) / np.linalg.norm(vec)
            line.set_data_3d([0, end[0]], [0, end[1]], [0, end[2]])
        self.sun_line.set_alpha(0.25 if bool(s.eclipsed) else 1.0)
        ring = plotting.earth_edge(s.nadir, float(angular_radius_deg(float(s.altitude_km))))
        self.earth_ring.set_data_3d(*ring.T)
        for bars, values in zip(self.bars, (r.epd_A * 1e6, r.bpw_A * 1e3, r.tps_C)):
            for bar, v in zip(bars, values):
                bar.set_height(v)
            bar_ax = bars[0].axes
            lo, hi = min(0.0, float(values.min())), max(0.0, float(values.max()))
            bar_ax.set_ylim(lo - 0.05 * (hi - lo + 1e-9), hi + 0.05 * (hi - lo + 1e-9))
        self.code_text.set_text(self._code_table())
        self.text.value = self._summary_html()
        self._show()

    def codes(self):
        """The thesis's five code matrices for the current readings (whatever the estimator).

        Returns
        -------
        dict
            Name (``EPDsun``, ``EPDalbedo``, ``BPWsun``, ``BPWalbedo``, ``TPSalbedo``) -> six 5-bit codes,
            faces 1-6 (0-19; 31: not used), the estimate's own where it has them, else the thesis
            quantisers' at the explorer's model and altitude.

        References
        ----------
        Karel 2013, sec. 5.3.4 (the 5-deg quantisation into 20 states, the unique vector's codes).

        Examples
        --------
        >>> import matplotlib.pyplot as plt
        >>> from pilsencube.widgets import CubeExplorer
        >>> explorer = CubeExplorer(model="thesis")
        >>> codes = explorer.codes()
        >>> sorted(codes), len(codes["EPDsun"])
        (['BPWalbedo', 'BPWsun', 'EPDalbedo', 'EPDsun', 'TPSalbedo'], 6)
        >>> plt.close(explorer.figure)
        """
        if self.estimate.codes:
            return self.estimate.codes
        v = self.values()
        return thesis_codes(self.readings, quantizers_for(v["model"], altitude_km=v["altitude_km"]))[0]

    def _code_table(self):
        lines = ["thesis codes, faces 1-6", "(31 = not used)    unique vector", ""]
        for name, codes in self.codes().items():
            lines.append(f"{name:10s} " + " ".join(f"{int(c):2d}" for c in codes))
            lines.append(f"{'':10s} 0x{int(pack(codes)):08X}")
        e, s = self.estimate, self.scene
        lines += ["", f"estimator: {self.values()['method']}", "az, el  true         estimated   error"]
        for body, true_vec, az, el, est_vec in (("Sun", s.sun, e.sun_az, e.sun_el, e.sun_vector),
                                                ("Earth", s.nadir, e.earth_az, e.earth_el, e.earth_vector)):
            taz, tel = vector_to_azel(true_vec)
            err = float(angle_between_deg(est_vec, true_vec))
            lines.append(f"{body:5s} {_column(taz)},{_column(tel)} {_column(az)},{_column(el)} {_column(err)}°")
        if bool(s.eclipsed):
            lines.append("(Sun in eclipse)")
        return "\n".join(lines)

    def _summary_html(self):
        e, s = self.estimate, self.scene
        rows = []

        def fmt(x):
            return "—" if not np.isfinite(x) else f"{float(x):.1f}°"

        for body, true_vec, az, el, est_vec in (("Sun", s.sun, e.sun_az, e.sun_el, e.sun_vector),
                                                ("Earth", s.nadir, e.earth_az, e.earth_el, e.earth_vector)):
            taz, tel = vector_to_azel(true_vec)
            err = angle_between_deg(est_vec, true_vec)
            rows.append(f"<tr><td>{body}</td><td>{fmt(taz)}, {fmt(tel)}</td><td>{fmt(az)}, {fmt(el)}</td>"
                        f"<td>{fmt(err)}</td></tr>")
        eclipse = " (Sun in eclipse)" if bool(s.eclipsed) else ""
        return ("<table><tr><th></th><th>true az, el</th><th>estimated az, el</th><th>error</th></tr>"
                + "".join(rows) + f"</table>{eclipse}")

    def _show(self):
        if self._interactive:
            self.figure.canvas.draw_idle()
            return
        from IPython import get_ipython
        from IPython.display import clear_output, display

        if get_ipython() is None:  # a plain script: nothing to display into
            return
        with self.output:
            clear_output(wait=True)
            display(self.figure)



def _column(deg):
    """An angle for the figure's estimate table: 5 characters, "—" where undetermined."""
    return "  —  " if not np.isfinite(deg) else f"{float(deg):5.1f}"


def explorer_experiment(explorer, **values):
    """Set some of an explorer's controls, as a reader would, and report what it then shows.

    Parameters
    ----------
    explorer : CubeExplorer
        The explorer to drive (its controls are changed).
    **values
        Control name -> value (see ``CubeExplorer.controls``; sliders in deg and km).

    Returns
    -------
    dict
        ``"Sun [az, el]"`` and ``"yaw, pitch, roll"`` (deg, as text), ``"model / estimator"``, and the
        angular errors ``"Sun error (°)"``, ``"Earth error (°)"`` (deg, rounded to 0.1, or
        ``"undetermined"``).

    Raises
    ------
    ValueError
        For a control name that is not one of ``explorer.controls``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from pilsencube.widgets import CubeExplorer, explorer_experiment
    >>> explorer = CubeExplorer(model="thesis", sun_el_deg=0.0, yaw_deg=0.0,
    ...                         pitch_deg=0.0, roll_deg=0.0)
    >>> row = explorer_experiment(explorer, sun_az_deg=0.0)  # in front of face 1
    >>> row["Sun [az, el]"], row["Sun error (°)"], row["Earth error (°)"]
    ('[0, 0]', 0.0, 0.0)
    >>> plt.close(explorer.figure)
    """
    unknown = set(values) - set(explorer.controls)
    if unknown:
        raise ValueError(f"unknown controls {sorted(unknown)}; expected some of {sorted(explorer.controls)}")
    # Each change recomputes as a reader's would (the noise draws included); the figure, which depends on the
    # last state alone, is drawn once at the end (a draw costs ~0.1 s, the recomputation a few ms).
    explorer.draw = lambda: None
    try:
        for name, value in values.items():
            explorer.controls[name].value = value
    finally:
        del explorer.draw
    explorer.draw()
    e, s = explorer.estimate, explorer.scene
    errors = {body: float(angle_between_deg(est, true))
              for body, est, true in (("Sun", e.sun_vector, s.sun), ("Earth", e.earth_vector, s.nadir))}
    v = explorer.values()
    row = {"Sun [az, el]": f"[{v['sun_az_deg']:.0f}, {v['sun_el_deg']:.0f}]",
           "yaw, pitch, roll": f"{v['yaw_deg']:.0f}, {v['pitch_deg']:.0f}, {v['roll_deg']:.0f}",
           "model / estimator": f"{v['model']} / {v['method']}"}
    for body, err in errors.items():
        row[f"{body} error (°)"] = round(err, 1) if np.isfinite(err) else "undetermined"
    return row


def explorer_latency_ms(changes=40, **values):
    """Time what one control change of a :class:`CubeExplorer` costs: recompute, then redraw.

    The yaw slider is stepped ``changes`` times; the figure is drawn on its own canvas (no notebook
    display), so the times are those of the computation and of matplotlib's rendering.

    Parameters
    ----------
    changes : int
        Number of control changes timed.
    **values
        Initial control values of the explorer (e.g. ``model="thesis"``, ``method="vector"``).

    Returns
    -------
    dict
        ``"change_ms"``: time of each control change (recompute and redraw), ms; ``"compute_ms"``:
        time of the recomputation alone (scene, readings, estimate) at the same setting, ms. Arrays
        of length ``changes``.

    Examples
    --------
    One change (a redraw of the figure takes most of it; the times depend on the machine):

    >>> from pilsencube.widgets import explorer_latency_ms
    >>> times = explorer_latency_ms(changes=1, model="thesis")
    >>> change, compute = times["change_ms"], times["compute_ms"]
    >>> change.shape, bool(compute[0] < change[0])
    ((1,), True)
    """
    import time

    import matplotlib.pyplot as plt

    explorer = CubeExplorer(**values)
    explorer._show = explorer.figure.canvas.draw  # what a redraw costs, without a notebook
    change, compute = [], []
    try:
        for i in range(changes):
            start = time.perf_counter()
            explorer.controls["yaw_deg"].value = float(-170 + 8.5 * i)  # triggers compute() and draw()
            change.append(time.perf_counter() - start)
            start = time.perf_counter()
            explorer.compute()
            compute.append(time.perf_counter() - start)
    finally:
        plt.close(explorer.figure)
    return {"change_ms": 1e3 * np.array(change), "compute_ms": 1e3 * np.array(compute)}
