"""Check a drawn figure for clipped and colliding text, from matplotlib's own layout.

:func:`layout_problems` draws the figure and reads the window extent
(:meth:`matplotlib.artist.Artist.get_window_extent`, in pixels) of every visible text:
titles, the figure title, axis labels and offset texts, tick labels, texts and
annotations, legends and figure notes. It reports

- text that reaches outside the figure (clipped in the PNG);
- an annotation (a label pointing at data) that reaches outside its axes;
- two labels that overlap (titles, axis labels, texts, annotations, legends), a label
  over a tick label, or two tick labels of one axis over each other;
- a text drawn in an opaque box inside the axes (it hides the data behind it).

The figure tests run it on every figure the shipped cases write; it is plain code, so
it also serves anyone adding a figure.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.backend_bases import RendererBase
    from matplotlib.figure import Figure
    from matplotlib.transforms import Bbox

__all__ = ["TextBox", "layout_problems", "text_boxes"]

#: Overlap or overhang below this many pixels is ignored (anti-aliasing, rounding).
TOLERANCE_PX = 1.0


@dataclass(frozen=True)
class TextBox:
    """One drawn text and where it is.

    Attributes
    ----------
    role : str
        ``"title"``, ``"axis label"``, ``"tick label"``, ``"text"``, ``"annotation"``,
        ``"legend"`` or ``"figure text"``.
    text : str
        The string (a legend's entries joined by ``" | "``).
    bbox : matplotlib.transforms.Bbox
        Window extent, [px].
    owner : int
        Index of the axes in ``figure.axes`` it belongs to (-1: the figure).
    group : str
        Tick labels: which axis they label (``"0:x"``); empty otherwise.
    slanted : bool
        Rotated by an angle that is not a multiple of 90 deg (3-D axis labels): its
        window extent is the upright box around the slanted text, much larger than the
        text, so it is checked for clipping (conservative) but not for overlaps.
    """

    role: str
    text: str
    bbox: Bbox
    owner: int
    group: str = ""
    slanted: bool = False


def _box(role: str, artist: Any, renderer: RendererBase, owner: int, group: str = "") -> TextBox:
    rotation = float(artist.get_rotation()) % 90.0 if hasattr(artist, "get_rotation") else 0.0
    return TextBox(
        role,
        artist.get_text(),
        artist.get_window_extent(renderer),
        owner,
        group,
        slanted=min(rotation, 90.0 - rotation) > 0.5,
    )


def _shown(artist: Any) -> bool:
    text = getattr(artist, "get_text", lambda: "x")()
    return bool(artist.get_visible() and str(text).strip())


def _axes_axes(axes: Axes) -> list[tuple[str, Any]]:
    names = [("x", axes.xaxis), ("y", axes.yaxis)]
    if hasattr(axes, "zaxis"):
        names.append(("z", axes.zaxis))
    return names


def _tick_labels(axis: Any) -> Iterator[Any]:
    """The major tick labels the last draw showed (ticks inside the view interval).

    Read without recomputing the ticks: recomputing would move the labels of 3-D axes
    back to 2-D positions.
    """
    locations = axis.get_majorticklocs()
    low, high = sorted(axis.get_view_interval())
    slack = 1e-9 * max(abs(low), abs(high), 1.0)
    for location, tick in zip(locations, axis.get_major_ticks(len(locations)), strict=False):
        if low - slack <= location <= high + slack:
            for label in (tick.label1, tick.label2):
                if _shown(label):
                    yield label


def _axes_boxes(axes: Axes, index: int, renderer: RendererBase) -> Iterator[TextBox]:
    from matplotlib.text import Annotation

    for title in (axes.title, axes._left_title, axes._right_title):  # noqa: SLF001
        if _shown(title):
            yield _box("title", title, renderer, index)
    if not axes.axison:  # axis("off"): no axis labels or ticks are drawn
        names: list[tuple[str, Any]] = []
    else:
        names = _axes_axes(axes)
    for name, axis in names:
        for label in (axis.label, axis.get_offset_text()):
            if _shown(label):
                yield _box("axis label", label, renderer, index)
        for label in _tick_labels(axis):
            yield _box("tick label", label, renderer, index, f"{index}:{name}")
    for text in axes.texts:
        if _shown(text):
            role = "annotation" if isinstance(text, Annotation) else "text"
            yield _box(role, text, renderer, index)
    legend = axes.get_legend()
    if legend is not None and legend.get_visible():
        entries = " | ".join(t.get_text() for t in legend.get_texts())
        yield TextBox("legend", entries, legend.get_window_extent(renderer), index)


def text_boxes(figure: Figure, renderer: RendererBase | None = None) -> list[TextBox]:
    """Every visible text of a drawn figure with its window extent.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        A figure that has been drawn (``figure.canvas.draw()``).
    renderer : matplotlib.backend_bases.RendererBase, optional
        The renderer of the last draw; the canvas's by default.

    Returns
    -------
    list of TextBox
    """
    renderer = renderer or figure.canvas.get_renderer()
    boxes: list[TextBox] = []
    for index, axes in enumerate(figure.axes):
        if axes.get_visible():
            boxes.extend(_axes_boxes(axes, index, renderer))
    suptitle = getattr(figure, "_suptitle", None)
    if suptitle is not None and _shown(suptitle):
        boxes.append(
            TextBox("title", suptitle.get_text(), suptitle.get_window_extent(renderer), -1)
        )
    for text in figure.texts:
        if _shown(text) and text is not suptitle:
            boxes.append(
                TextBox("figure text", text.get_text(), text.get_window_extent(renderer), -1)
            )
    for legend in figure.legends:
        if legend.get_visible():
            entries = " | ".join(t.get_text() for t in legend.get_texts())
            boxes.append(TextBox("legend", entries, legend.get_window_extent(renderer), -1))
    return boxes


def _overlap(a: Bbox, b: Bbox) -> bool:
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return width > TOLERANCE_PX and height > TOLERANCE_PX


def _outside(inner: Bbox, outer: Bbox) -> float:
    """How far ``inner`` reaches outside ``outer``, [px] (0 when inside)."""
    return max(
        outer.x0 - inner.x0, inner.x1 - outer.x1, outer.y0 - inner.y0, inner.y1 - outer.y1, 0.0
    )


def _collisions(boxes: list[TextBox]) -> Iterable[str]:
    upright = [b for b in boxes if not b.slanted]
    labels = [b for b in upright if b.role != "tick label"]
    ticks = [b for b in upright if b.role == "tick label"]
    for i, a in enumerate(labels):
        for b in labels[i + 1 :]:
            if _overlap(a.bbox, b.bbox):
                yield f"{a.role} {a.text!r} overlaps {b.role} {b.text!r}"
        for b in ticks:
            if _overlap(a.bbox, b.bbox):
                yield f"{a.role} {a.text!r} overlaps tick label {b.text!r}"
    for i, a in enumerate(ticks):
        for b in ticks[i + 1 :]:
            if a.group == b.group and _overlap(a.bbox, b.bbox):
                yield f"tick labels {a.text!r} and {b.text!r} overlap"


def _boxed_texts(figure: Figure) -> Iterable[str]:
    for axes in figure.axes:
        for text in axes.texts:
            patch = text.get_bbox_patch()
            if _shown(text) and patch is not None and patch.get_visible():
                if patch.get_facecolor()[3] > 0.0 and patch.get_fill():
                    yield f"text {text.get_text()!r} sits in an opaque box over the data"


def layout_problems(figure: Figure, draw: bool = True) -> list[str]:
    """Clipped, colliding or data-hiding text in a figure (empty: the layout is clean).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure, as it will be saved (same dpi).
    draw : bool
        Draw the figure first (``figure.canvas.draw()``) so that every position is final;
        False when it has just been drawn.

    Returns
    -------
    list of str
        One sentence per problem, naming the texts.
    """
    from matplotlib.text import Annotation

    if draw:
        figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    boxes = text_boxes(figure, renderer)
    problems: list[str] = []
    for box in boxes:
        overhang = _outside(box.bbox, figure.bbox)
        if overhang > TOLERANCE_PX:
            problems.append(
                f"{box.role} {box.text!r} is clipped: {overhang:.0f} px outside the figure"
            )
    for index, axes in enumerate(figure.axes):
        for text in axes.texts:
            if isinstance(text, Annotation) and _shown(text):
                overhang = _outside(text.get_window_extent(renderer), axes.bbox)
                if overhang > TOLERANCE_PX:
                    problems.append(
                        f"annotation {text.get_text()!r} reaches {overhang:.0f} px outside "
                        f"its axes ({index})"
                    )
    problems.extend(_collisions(boxes))
    problems.extend(_boxed_texts(figure))
    return problems
