"""CZML export of a trajectory, for viewing in CesiumJS (https://cesium.com).

A CZML document is a JSON array of packets. The one written here has two: the
``"document"`` packet (CZML version and a clock spanning the run) and one entity whose
``position`` is the time-tagged list ``[t, longitude, latitude, height, ...]`` in
``cartographicDegrees`` (seconds after ``epoch``; degrees; metres), drawn as a point with
a trailing path. Load it with ``Cesium.CzmlDataSource.load("trajectory.czml")``.

Cesium reads the height above the WGS-84 ellipsoid; a run on a spherical Earth writes
its altitude above the sphere, which Cesium then shows above the ellipsoid (up to 21 km
off in absolute position, not in the shape of the trajectory).

References
----------
Cesium, "CZML Guide" and "CZML Structure", https://github.com/AnalyticalGraphicsInc/czml-writer/wiki
(packet, ``cartographicDegrees``, ``epoch``, ``clock`` and ``path`` properties).
"""

from __future__ import annotations

import json
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from spaceflight.io.results import json_safe

if TYPE_CHECKING:
    import pandas as pd

    from spaceflight.simulate.result import Result

#: Default epoch of ``time_s = 0`` when the run has none: J2000.0 (2000-01-01 12:00 TT,
#: written as UTC here; Cesium only needs a consistent time axis).
DEFAULT_EPOCH = datetime(2000, 1, 1, 12, 0, 0, tzinfo=UTC)

_COLUMNS = ("time_s", "longitude_deg", "latitude_deg", "altitude_m")


def _iso(moment: datetime) -> str:
    return moment.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


def trajectory_to_czml(
    trajectory: pd.DataFrame, name: str, epoch: datetime = DEFAULT_EPOCH
) -> list[dict[str, Any]]:
    """Build the CZML packets of a trajectory.

    Parameters
    ----------
    trajectory : pandas.DataFrame
        Needs ``time_s`` [s], ``longitude_deg``, ``latitude_deg`` [deg] and
        ``altitude_m`` [m], with strictly increasing time; rows with a non-finite value
        are dropped.
    name : str
        Entity name and id.
    epoch : datetime.datetime
        UTC time of ``time_s = 0`` (must be timezone-aware).

    Returns
    -------
    list of dict
        ``[document_packet, entity_packet]``.

    Raises
    ------
    ValueError
        If a column is missing, fewer than two finite rows remain, time does not
        increase, or ``epoch`` is naive.
    """
    if epoch.tzinfo is None:
        raise ValueError(f"epoch={epoch!r} is naive; allowed: a timezone-aware datetime")
    missing = [c for c in _COLUMNS if c not in trajectory.columns]
    if missing:
        raise ValueError(f"trajectory lacks column(s) {missing}; CZML needs {list(_COLUMNS)}")
    data = trajectory.loc[:, list(_COLUMNS)].to_numpy(dtype=float)
    data = data[np.all(np.isfinite(data), axis=1)]
    if data.shape[0] < 2:
        raise ValueError(f"trajectory has {data.shape[0]} finite row(s); CZML needs at least 2")
    if np.any(np.diff(data[:, 0]) <= 0.0):
        raise ValueError("trajectory time_s must increase strictly for CZML")
    start = epoch + timedelta(seconds=float(data[0, 0]))
    stop = epoch + timedelta(seconds=float(data[-1, 0]))
    interval = f"{_iso(start)}/{_iso(stop)}"
    document = {
        "id": "document",
        "name": name,
        "version": "1.0",
        "clock": {"interval": interval, "currentTime": _iso(start), "multiplier": 10},
    }
    entity = {
        "id": name,
        "name": name,
        "availability": interval,
        "position": {
            "epoch": _iso(epoch),
            "interpolationAlgorithm": "LAGRANGE",
            "interpolationDegree": 3,
            "cartographicDegrees": data.ravel().tolist(),
        },
        "point": {"pixelSize": 8, "color": {"rgba": [255, 80, 40, 255]}},
        "path": {
            "leadTime": 0,
            "trailTime": float(data[-1, 0] - data[0, 0]),
            "width": 2,
            "material": {"solidColor": {"color": {"rgba": [31, 78, 153, 255]}}},
        },
    }
    return [document, entity]


def write_czml(result: Result, path: Path | str, epoch: datetime = DEFAULT_EPOCH) -> Path:
    """Write a result's trajectory as a CZML file.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        A result with a point-mass trajectory (see :func:`trajectory_to_czml`).
    path : pathlib.Path or str
        Destination ``.czml`` file; its directory is created when missing.
    epoch : datetime.datetime
        UTC time of ``time_s = 0``.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    packets = trajectory_to_czml(result.trajectory, result.case_name, epoch)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(json_safe(packets), allow_nan=False), encoding="utf-8")
    return out
