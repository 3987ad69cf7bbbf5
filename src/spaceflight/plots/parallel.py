"""Render two groups of figures at once on a POSIX system (one forked child process).

Drawing and PNG encoding are single-threaded in matplotlib; a run's figure set splits
into two independent groups, so the second group is drawn in a forked child while the
parent draws the first. The child inherits the imported modules and the data (no
pickling, no re-import). Where ``fork`` is unavailable, other threads are running,
``SPACEFLIGHT_SERIAL_PLOTS`` is set, or the child fails, the groups are drawn one after
the other: same files.
"""

from __future__ import annotations

import json
import os
import threading
from collections.abc import Callable
from pathlib import Path

Group = Callable[[], list[Path]]


def render_two(first: Group, second: Group) -> list[Path]:
    """Run ``first`` here and ``second`` in a forked child; return both groups' paths.

    Parameters
    ----------
    first, second : callable
        Each draws its figures and returns the paths written.

    Returns
    -------
    list of pathlib.Path
        ``first()``'s paths followed by ``second()``'s.
    """
    # forking a process that runs other threads (a notebook kernel, a thread pool) can
    # deadlock the child on a lock another thread held: draw serially then
    if (
        not hasattr(os, "fork")
        or os.environ.get("SPACEFLIGHT_SERIAL_PLOTS")
        or threading.active_count() > 1
    ):
        return first() + second()
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # child: draw the second group, report its paths, never return
        code = 1
        try:
            os.close(read_end)
            payload = json.dumps([str(p) for p in second()]).encode()
            with os.fdopen(write_end, "wb") as pipe:
                pipe.write(payload)
            code = 0
        finally:
            os._exit(code)
    os.close(write_end)
    try:
        paths = first()
    finally:
        with os.fdopen(read_end, "rb") as pipe:
            payload = pipe.read()
        _, status = os.waitpid(pid, 0)
    if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0:
        return paths + [Path(p) for p in json.loads(payload.decode())]
    return paths + second()  # the child failed: draw the group here
