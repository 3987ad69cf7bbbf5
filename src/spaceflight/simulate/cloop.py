"""The compiled integration loop: the model's Functions and the C driver in one library.

:func:`build_library` code-generates the step, carried-state, events, single-step and
outputs Functions of a system (``casadi.CodeGenerator``), appends the driver of
:mod:`spaceflight.simulate.driver_c`, compiles the whole with the system C compiler and
caches the shared library by a hash of its source (the directory and mechanism of
:mod:`spaceflight.simulate.codegen`). :class:`CompiledLoop` calls it through ``ctypes``
with NumPy buffers: one call per integration (a single run) or per block of runs (a
batch; ``ctypes`` releases the GIL, so blocks run on several threads). The same library
also serves the Functions to CasADi (``casadi.external``) for sampling and peaks.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import subprocess
import tempfile
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import casadi as ca
import numpy as np

from spaceflight.simulate import driver_c
from spaceflight.simulate.codegen import cache_dir, compile_shared, compiler
from spaceflight.simulate.loop import (
    BATCH_EVENT_SLOTS,
    COUNTERS,
    LoopConfig,
    RawBatch,
    RawRun,
    raw_from_state,
)

FLAGS = ("-O3",)
_NAMES = ("step", "step_y", "carry", "events", "single", "outputs", "sample")
_I64 = np.ctypeslib.ndpointer(np.int64, flags="C_CONTIGUOUS")
_F64 = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")


def _renamed(fn: ca.Function, name: str) -> ca.Function:
    """``fn`` under another name, with dense outputs (the driver reads them densely)."""
    sym = ca.SX if fn.is_a("SXFunction") else ca.MX
    args = [sym.sym(fn.name_in(i), fn.sparsity_in(i)) for i in range(fn.n_in())]
    outs = [ca.densify(o) for o in fn.call(args)]
    return ca.Function(name, args, outs, fn.name_in(), fn.name_out())


def sample_keeps_events(sample: ca.Function, events: ca.Function) -> bool:
    """True when no event function depends on a state the zero-order hold's ``sample``
    may change (structurally: the state components ``sample`` does not return as they
    are, against the events' Jacobian sparsity), so the events at a step's end need no
    re-evaluation after the sampling."""
    if not sample.is_a("SXFunction"):
        return False  # no structural comparison of MX graphs: re-evaluate
    nx = sample.size1_in(1)
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", nx), ca.SX.sym("p", sample.size1_in(2))
    held = ca.densify(sample(t, x, p))
    changed = {i for i in range(nx) if not ca.is_equal(held[i], x[i])}
    return changed.isdisjoint(events.sparsity_jac(1, 0).get_col())


def build_library(functions: dict[str, ca.Function | None]) -> Path | None:
    """Generate, compile and cache the driver library of one system.

    Parameters
    ----------
    functions : dict
        ``step``, ``step_y``, ``carry`` (None when the method carries no state),
        ``events``, ``single``, ``outputs`` and ``sample`` (None when continuous)
        (:func:`spaceflight.simulate.engine.method_functions`).

    Returns
    -------
    pathlib.Path or None
        The shared library, or None when there is no C compiler, compilation is
        disabled (``SPACEFLIGHT_NO_CODEGEN``/``SPACEFLIGHT_NO_COMPILE``) or it failed.
    """
    if os.environ.get("SPACEFLIGHT_NO_CODEGEN") or os.environ.get("SPACEFLIGHT_NO_COMPILE"):
        return None
    cc = compiler()
    if cc is None:
        return None
    fns = [_renamed(functions[n], f"sfl_{n}") for n in _NAMES if functions.get(n) is not None]
    has_carry = functions.get("carry") is not None
    has_sample = functions.get("sample") is not None
    defines = '#define SFL_EXPORT __attribute__((visibility("default")))\n'
    if has_carry:
        defines += "#define SFL_HAS_CARRY 1\n"
    if has_sample:
        defines += "#define SFL_HAS_SAMPLE 1\n"
        if sample_keeps_events(functions["sample"], functions["events"]):
            defines += "#define SFL_SAMPLE_KEEPS_EVENTS 1\n"
    digest = hashlib.sha256(
        "\n".join([f.serialize() for f in fns] + [defines, driver_c.SOURCE, " ".join(FLAGS)])
        .encode()
    ).hexdigest()[:20]
    name = f"sfl_loop_{digest}"
    library = cache_dir() / f"{name}.so"
    if library.exists():
        return library
    try:
        with tempfile.TemporaryDirectory() as tmp:
            gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
            for f in fns:
                gen.add(f)
            gen.generate(tmp + os.sep)
            source = Path(tmp) / f"{name}.c"
            source.write_text(source.read_text() + defines + driver_c.SOURCE)
            compile_shared(cc, source, library, FLAGS, link=("-Wl,-Bsymbolic",), timeout=900)
        return library
    except (OSError, subprocess.SubprocessError):
        return None


class CompiledLoop:
    """ctypes front of one driver library.

    Parameters
    ----------
    library : pathlib.Path
        From :func:`build_library`.
    """

    def __init__(self, library: Path) -> None:
        self.library = library
        lib = ctypes.CDLL(str(library))
        lib.sfl_run.restype = ctypes.c_int
        lib.sfl_run.argtypes = [
            _I64, _F64, _F64, ctypes.c_longlong, _F64, _F64, _I64, ctypes.c_longlong, _F64,
            ctypes.c_longlong, _I64, _F64, ctypes.c_longlong, _I64, _F64,
        ]
        lib.sfl_batch.restype = ctypes.c_int
        lib.sfl_batch.argtypes = [
            _I64, _F64, ctypes.c_longlong, ctypes.c_longlong, _F64, _F64, _F64,
            ctypes.c_longlong, _I64, _F64, _I64, _F64, _F64,
        ]
        self._lib = lib

    def external(self, name: str) -> ca.Function:
        """One of the library's model Functions (``"single"``, ``"outputs"``, ...) for
        CasADi."""
        return ca.external(f"sfl_{name}", str(self.library))

    def run(
        self,
        cfg: LoopConfig,
        x0: np.ndarray,
        p0: np.ndarray,
        t0: float,
        progress: Callable[[float], None] | None = None,
        capacity: int = 4096,
    ) -> RawRun:
        """One integration with its full history.

        Parameters
        ----------
        cfg : LoopConfig
        x0 : numpy.ndarray (nx,)
            Initial state, SI.
        p0 : numpy.ndarray (np,)
            Parameters.
        t0 : float
            Initial time, [s].
        progress : callable, optional
            ``progress(t)`` every 1024 step attempts, t in [s].
        capacity : int
            History points per call (the driver pauses and is resumed when it is full).
        """
        o = cfg.offsets()
        state = np.zeros(cfg.state_size)
        state[o["t"]], state[o["h"]] = t0, cfg.floats[7]
        state[o["x"] : o["x"] + cfg.nx] = x0
        state[o["p"] : o["p"] + cfg.np] = p0
        ht, hx = np.empty(capacity), np.empty(capacity * cfg.nx)
        hseg = np.empty(capacity, dtype=np.int64)
        sp = np.empty(64 * cfg.np)
        eidx, et = np.empty(64, dtype=np.int64), np.empty(64)
        counts = np.zeros(3, dtype=np.int64)
        peaks = np.zeros(2 * max(len(cfg.refine), 1))
        times, states, segs, params, events = [], [], [], [], []
        while True:
            status = self._lib.sfl_run(
                cfg.ints, cfg.floats, state, capacity, ht, hx, hseg, 64, sp, 64, eidx, et,
                1024 if progress is not None else 0, counts, peaks,
            )
            if status < 0:
                raise MemoryError("the integration driver could not allocate its work arrays")
            n, ns_, ne_ = (int(v) for v in counts)
            times.append(ht[:n].copy())
            states.append(hx[: n * cfg.nx].reshape(n, cfg.nx).copy())
            segs.append(hseg[:n].copy())
            params.extend(sp[k * cfg.np : (k + 1) * cfg.np].copy() for k in range(ns_))
            events.extend((int(eidx[k]), float(et[k])) for k in range(ne_))
            if status == driver_c.DONE:
                break
            if progress is not None:
                progress(float(state[o["t"]]))
        return RawRun(
            times=np.concatenate(times),
            states=np.concatenate(states),
            segment=np.concatenate(segs),
            parameters=params,
            events=events,
            peaks=peaks[: 2 * len(cfg.refine)].reshape(-1, 2),
            **raw_from_state(cfg, state),
        )

    def batch(
        self,
        cfg: LoopConfig,
        x0: np.ndarray,
        p0: np.ndarray,
        threads: int,
        progress: Callable[[int, int], None] | None = None,
        block: int = 64,
    ) -> RawBatch:
        """M integrations from t = 0 without histories, in blocks over ``threads``.

        Runs whose events overflow the per-run event slots are left to the caller
        (``end`` = -1).
        """
        m = x0.shape[0]
        ss = cfg.state_size
        x0 = np.ascontiguousarray(x0, dtype=float)
        p0 = np.ascontiguousarray(p0, dtype=float)
        states = np.zeros((m, ss))
        cap = BATCH_EVENT_SLOTS
        eidx = np.zeros((m, cap), dtype=np.int64)
        et = np.zeros((m, cap))
        n_ev = np.zeros(m, dtype=np.int64)
        nref = len(cfg.refine)
        peaks = np.zeros((m, 2 * max(nref, 1)))
        yend = np.zeros((m, max(cfg.ny, 1)))
        done = [0]
        lock = threading.Lock()

        def work(i0: int) -> None:
            i1 = min(i0 + block, m)
            code = self._lib.sfl_batch(cfg.ints, cfg.floats, i0, i1, x0, p0, states, cap,
                                       eidx, et, n_ev, peaks, yend)
            if code < 0:
                raise MemoryError("the integration driver could not allocate its work arrays")
            with lock:  # progress() is called from the worker threads one at a time
                done[0] += i1 - i0
                if progress is not None:
                    progress(done[0], m)

        starts = range(0, m, block)
        if threads > 1 and m > block:
            with ThreadPoolExecutor(threads) as pool:
                list(pool.map(work, starts))
        else:
            for i0 in starts:
                work(i0)
        o = cfg.offsets()
        cnt = states[:, o["cnt"] : o["cnt"] + len(COUNTERS)]

        def counter(name: str) -> np.ndarray:
            return cnt[:, COUNTERS.index(name)].copy()

        end = counter("end").astype(int)
        end[counter("status") != driver_c.DONE] = -1
        return RawBatch(
            end_time=states[:, o["t"]].copy(),
            end_state=states[:, o["x"] : o["x"] + cfg.nx].copy(),
            end_parameters=states[:, o["p"] : o["p"] + cfg.np].copy(),
            end=end,
            fail=counter("fail").astype(int),
            fail_time=counter("fail_time"),
            fail_step=counter("fail_step"),
            fail_event=counter("fail_event").astype(int),
            events=[
                [(int(eidx[i, k]), float(et[i, k])) for k in range(int(n_ev[i]))]
                for i in range(m)
            ],
            peaks=peaks[:, : 2 * nref].reshape(m, nref, 2),
            ymax=states[:, o["ymax"] : o["ymax"] + cfg.ny].copy(),
            tmax=states[:, o["tmax"] : o["tmax"] + cfg.ny].copy(),
            end_outputs=yend[:, : cfg.ny],
            rejected=counter("rejected").astype(int),
        )
