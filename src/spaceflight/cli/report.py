"""Terminal reports of the CLI: rich tables for case lists, run summaries and targeting.

Only the CLI prints; these functions take plain data (the ``summary.json`` dictionary,
lists of pairs) and a :class:`rich.console.Console`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

__all__ = [
    "FINAL_COLUMNS",
    "MAX_COLUMNS",
    "format_value",
    "print_cases",
    "print_mapping",
    "print_outputs",
    "print_summary",
]

#: Columns whose final value is shown, in this order, when the trajectory has them.
FINAL_COLUMNS: tuple[str, ...] = (
    "time_s",
    "altitude_m",
    "velocity_mps",
    "mach",
    "flight_path_angle_deg",
    "heading_deg",
    "latitude_deg",
    "longitude_deg",
    "range_km",
    "mass_kg",
    "nutation_angle_deg",
    "omega_x_radps",
    "omega_y_radps",
    "omega_z_radps",
    "x",
    "y",
    "z",
    "jacobi_constant",
)
#: Columns whose maximum is shown, when the trajectory has them.
MAX_COLUMNS: tuple[str, ...] = (
    "altitude_m",
    "velocity_mps",
    "mach",
    "dynamic_pressure_Pa",
    "heat_flux_W_m2",
    "load_factor_g",
    "nutation_angle_deg",
    "pointing_error_deg",
)
_STANDARD_KEYS = {"case", "events", "final", "max", "min", "constraints", "failure", "warnings"}
_FALLBACK_COLUMNS = 10


def format_value(value: Any) -> str:
    """Numbers to 6 significant digits, None to an em dash, anything else with str()."""
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, float)):
        return f"{value:.6g}"
    return escape(str(value))


def print_cases(console: Console, cases: Sequence[tuple[str, str]]) -> None:
    """Print the shipped cases as a two-column table (name, description)."""
    if not cases:
        console.print("no shipped cases found")
        return
    table = Table(title="shipped cases", show_lines=False)
    table.add_column("name", style="bold", no_wrap=True)
    table.add_column("description")
    for name, description in cases:
        table.add_row(escape(name), escape(description))
    console.print(table)


def _key_columns(summary: Mapping[str, Any]) -> list[str]:
    final = summary.get("final", {}) or {}
    maxima = summary.get("max", {}) or {}
    chosen = [c for c in FINAL_COLUMNS if c in final]
    chosen += [c for c in MAX_COLUMNS if c in maxima and c not in chosen]
    if len(chosen) <= 1:
        chosen += [c for c in list(final)[:_FALLBACK_COLUMNS] if c not in chosen]
    return chosen


def print_summary(console: Console, summary: Mapping[str, Any], kind: str = "") -> None:
    """Print a run summary: events, final and peak values, constraints, study keys.

    Parameters
    ----------
    console : rich.console.Console
        Where to print.
    summary : mapping
        The ``summary.json`` dictionary of a result.
    kind : str, optional
        Case kind, shown in the title.
    """
    title = f"case {summary.get('case', '?')}" + (f" ({kind})" if kind else "")
    console.print(f"[bold]{title}[/bold]")
    events = summary.get("events", []) or []
    if events:
        table = Table(title="events")
        table.add_column("event")
        table.add_column("time_s", justify="right")
        for event in events:
            table.add_row(format_value(event.get("name")), format_value(event.get("time_s")))
        console.print(table)
    columns = _key_columns(summary)
    if columns:
        final, maxima = summary.get("final", {}) or {}, summary.get("max", {}) or {}
        table = Table(title="trajectory")
        table.add_column("column")
        table.add_column("final", justify="right")
        table.add_column("max", justify="right")
        for column in columns:
            table.add_row(
                escape(column), format_value(final.get(column)), format_value(maxima.get(column))
            )
        console.print(table)
    constraints = summary.get("constraints", []) or []
    if constraints:
        table = Table(title="constraints")
        for header in ("constraint", "limit", "peak", "satisfied"):
            table.add_column(header, justify="left" if header == "constraint" else "right")
        for item in constraints:
            ok = bool(item.get("satisfied"))
            table.add_row(
                format_value(item.get("name")),
                format_value(item.get("limit")),
                format_value(item.get("max")),
                "[green]yes[/green]" if ok else "[red]NO[/red]",
            )
        console.print(table)
    extras = _study_scalars(summary)
    if extras:
        print_mapping(console, "study results", extras.items())
    warnings = summary.get("warnings") or []
    for warning in [warnings] if isinstance(warnings, str) else warnings:
        console.print(f"[yellow]warning:[/yellow] {escape(str(warning))}")


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _study_scalars(summary: Mapping[str, Any]) -> dict[str, Any]:
    """Study-specific scalar keys, with one level of nested tables flattened (``a.b``)."""
    out: dict[str, Any] = {}
    for key, value in summary.items():
        if key in _STANDARD_KEYS:
            continue
        if _is_scalar(value):
            out[key] = value
        elif isinstance(value, Mapping):
            out.update({f"{key}.{k}": v for k, v in value.items() if _is_scalar(v)})
    return out


def print_mapping(console: Console, title: str, items: Iterable[tuple[str, Any]]) -> None:
    """Print ``(name, value)`` pairs as a two-column table."""
    table = Table(title=title)
    table.add_column("name")
    table.add_column("value", justify="right")
    for name, value in items:
        table.add_row(escape(str(name)), format_value(value))
    console.print(table)


def print_outputs(console: Console, paths: Iterable[Path]) -> None:
    """List the files written, one per line."""
    paths = list(paths)
    if paths:
        console.print("wrote: " + ", ".join(str(p) for p in paths))
