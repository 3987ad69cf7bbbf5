"""One figure style for every ``spaceflight`` plot, and small helpers shared by the plots.

Figures are built with :class:`matplotlib.figure.Figure` on an Agg canvas, never through
``pyplot``: nothing is shown, no global figure registry fills up, and the caller's
matplotlib backend is left alone. The style is applied with
:func:`matplotlib.rc_context`, so the caller's ``rcParams`` are untouched after a call.
matplotlib is imported inside the functions only, so importing :mod:`spaceflight.plots`
stays cheap.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Resolution of the written PNG files, [dots per inch]. 150 dpi at 6.4 x 4 in gives a
#: 960 x 600 pixel image, sharp in a one-column paper figure and fast to write.
DPI = 150
#: zlib level of the PNG files (1 = fastest; 6, PIL's default, takes ~1.5x as long for
#: files ~25 % smaller).
PNG_COMPRESS_LEVEL = 1
#: Default single-panel figure size, [in].
FIGSIZE = (6.4, 4.0)
#: Colour of the trajectory line in every figure.
TRAJECTORY_COLOR = "#1f4e99"
#: Colour of the second quantity on twin axes.
SECOND_COLOR = "#c0392b"
#: Colour of constraint-limit lines.
LIMIT_COLOR = "#d35400"
#: Colour of event markers.
EVENT_COLOR = "0.35"

RC_PARAMS: Mapping[str, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": 10.0,
    "axes.titlesize": 11.0,
    "axes.labelsize": 10.0,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
    "axes.grid": True,
    "grid.color": "0.85",
    "grid.linewidth": 0.6,
    "grid.linestyle": "-",
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.6,
    "savefig.dpi": DPI,
    "figure.dpi": DPI,
    "savefig.facecolor": "white",
    "figure.facecolor": "white",
    "path.simplify": True,
    "agg.path.chunksize": 10000,
}


@contextmanager
def figure_style() -> Iterator[None]:
    """Apply :data:`RC_PARAMS` for the duration of a ``with`` block.

    Yields
    ------
    None
        Inside the block, new figures and ``savefig`` use the ``spaceflight`` style.
    """
    import matplotlib

    with matplotlib.rc_context(dict(RC_PARAMS)):
        yield


#: Fixed margins of a single-panel time-series figure (fractions of the figure). Fixed
#: margins instead of a layout engine halve the drawing time (a layout engine draws the
#: figure twice); they leave room for 6-character tick labels and a title.
MARGINS: Mapping[str, float] = {
    "left": 0.115,
    "right": 0.975,
    "bottom": 0.125,
    "top": 0.915,
    "hspace": 0.12,
}


def new_figure(
    nrows: int = 1,
    ncols: int = 1,
    figsize: tuple[float, float] = FIGSIZE,
    sharex: bool = False,
    subplot_kw: Mapping[str, Any] | None = None,
    margins: Mapping[str, float] | None = MARGINS,
) -> tuple[Figure, Any]:
    """Create a figure on an Agg canvas (no window, no ``pyplot`` state).

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes.
    figsize : tuple of float
        Width and height, [in].
    sharex : bool
        Share the x axis between panels.
    subplot_kw : mapping, optional
        Passed to :meth:`matplotlib.figure.Figure.subplots` (for example
        ``{"projection": "3d"}``).
    margins : mapping, optional
        Keyword arguments of :meth:`matplotlib.figure.Figure.subplots_adjust`; None uses
        matplotlib's constrained layout instead (slower, adapts to any label).

    Returns
    -------
    tuple
        ``(figure, axes)``; ``axes`` is one Axes or an array of them, as in
        :meth:`matplotlib.figure.Figure.subplots`.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=figsize, dpi=DPI, layout=None if margins else "constrained")
    FigureCanvasAgg(figure)
    if margins:
        figure.subplots_adjust(**margins)
    axes = figure.subplots(
        nrows, ncols, sharex=sharex, squeeze=True, subplot_kw=dict(subplot_kw or {})
    )
    return figure, axes


#: Room above the axes for a one-line title with the default pad, [pt].
TITLE_ROOM_PT = 24.0


def reserve_top(figure: Figure, height_pt: float) -> None:
    """Set a fixed-margin figure's top margin to leave ``height_pt`` above the axes.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        A figure laid out with :meth:`~matplotlib.figure.Figure.subplots_adjust` (no
        layout engine).
    height_pt : float
        Room wanted between the top of the axes and the top of the figure (title, its
        pad and any labels above the axes), [pt].
    """
    figure.subplots_adjust(top=1.0 - height_pt / 72.0 / figure.get_figheight())


def save_figure(figure: Figure, path: Path, release: bool = True) -> Path:
    """Write ``figure`` to a PNG at :data:`DPI` and (by default) release it.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : pathlib.Path
        Destination ``.png``; its directory is created when missing.
    release : bool
        Clear the figure after writing (False keeps it for reuse).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(
        path,
        dpi=DPI,
        format="png",
        metadata={"Software": "spaceflight"},
        pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL},
    )
    if release:
        figure.clear()
    return path


def add_footnote(figure: Figure, text: str, width: int = 125) -> None:
    """Write a small grey note at the bottom-left corner of a figure.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    text : str
        The note (data credits, "run stopped at ..." messages).
    width : int
        Longest line, [characters]; a longer note is wrapped onto more lines (at 6.5 pt,
        125 characters take about 6 in).
    """
    import textwrap

    text = textwrap.fill(" ".join(text.split()), width=width)
    lines = text.count("\n") + 1
    strip_in = 0.03 + 0.11 * lines  # height of the note's strip
    engine = figure.get_layout_engine()
    if engine is not None and hasattr(engine, "set") and "rect" in engine.get():
        # Keep the constrained layout clear of the note's strip at the bottom.
        fraction = strip_in / figure.get_figheight()
        engine.set(rect=(0.0, fraction, 1.0, 1.0 - fraction))
    elif engine is None:
        # Fixed margins: lift the axes by the height of the note's strip.
        figure.subplots_adjust(bottom=figure.subplotpars.bottom + strip_in / figure.get_figheight())
    figure.text(0.005, 0.005, text, fontsize=6.5, color="0.4", ha="left", va="bottom")
