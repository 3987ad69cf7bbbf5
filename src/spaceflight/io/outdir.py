"""An output folder written by one run at a time, all or nothing.

:class:`OutputFolder` is a context manager around one run's result files:

1. **Lock.** Entering takes an exclusive lock on ``DIR/.spaceflight.lock`` (``flock``,
   released by the operating system if the process dies, so a killed run never leaves
   a stale lock). A folder another run is writing into is refused at once with
   :class:`~spaceflight.io.errors.OutputError`, before any work is done.
2. **Stage.** Every file is written into a private staging folder inside ``DIR``
   (``DIR/.spaceflight-staging-<pid>-<n>``, same file system, so that moving a file
   into place is an atomic rename). A failure part-way (disk full, Ctrl-C while
   plotting) leaves ``DIR`` exactly as it was.
3. **Commit.** :meth:`OutputFolder.commit` removes the previous run's files (those its
   ``summary.json`` lists, the known result names and the whole ``plots/`` folder),
   renames the new files into place and writes ``summary.json`` last, listing the
   files it belongs to. A folder with ``summary.json`` therefore always holds one
   complete, consistent set; SIGINT is held back during the few renames.

Files that no spaceflight run writes (the user's own) are never touched. Leftover
staging folders of killed runs are removed when the lock is next taken.
"""

from __future__ import annotations

import contextlib
import errno
import itertools
import json
import os
import shutil
import signal
import threading
from collections.abc import Iterator, Sequence
from pathlib import Path
from types import TracebackType

from spaceflight.io.errors import OutputError

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - Windows: no advisory locks, run unlocked
    fcntl = None  # type: ignore[assignment]

__all__ = ["LOCK_FILE", "RESULT_NAMES", "SUMMARY_FILE", "OutputFolder"]

LOCK_FILE = ".spaceflight.lock"
SUMMARY_FILE = "summary.json"
_STAGING_PREFIX = ".spaceflight-staging-"
#: Names a spaceflight run writes at the top of an output folder (cleared on commit).
RESULT_NAMES: tuple[str, ...] = (
    "trajectory.csv",
    "summary.json",
    "runs.csv",
    "statistics.csv",
    "plots",
    "bodies",
)
_counter = itertools.count()


def _describe(error: OSError) -> str:
    return error.strerror or str(error)


def _usage_error(path: str, error: OSError) -> OutputError:
    if error.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        return OutputError(path, f"not writable ({_describe(error)}); choose another folder")
    if error.errno in (errno.ENOTDIR, errno.EEXIST):
        return OutputError(path, "a part of the path is a file, not a folder")
    if error.errno in (errno.ENOSPC, errno.EDQUOT):
        return OutputError(path, f"cannot be used: {_describe(error)}", usage=False)
    return OutputError(path, f"cannot be used: {_describe(error)}")


class OutputFolder:
    """Exclusive, all-or-nothing writing of one run's files into ``path``.

    Parameters
    ----------
    path : str or pathlib.Path
        The output folder; created with its parents when missing.

    Examples
    --------
    >>> with OutputFolder("out/run") as folder:          # doctest: +SKIP
    ...     frame.to_csv(folder.stage("trajectory.csv"))
    ...     folder.commit(summary_text)
    """

    def __init__(self, path: str | Path) -> None:
        text = str(path)
        if not text.strip():
            raise OutputError(text, "an empty name is not a folder; give a folder path")
        self.path = Path(path)
        self._shown = text
        self._lock_fd: int | None = None
        self._staging: Path | None = None
        self.committed: dict[str, Path] = {}

    # --- entering: check, create, lock, clean, stage ------------------------------------

    def __enter__(self) -> OutputFolder:
        if self.path.exists() and not self.path.is_dir():
            raise OutputError(self._shown, "is a file, not a folder; choose another --out")
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise _usage_error(self._shown, error) from None
        if not os.access(self.path, os.W_OK | os.X_OK):
            raise OutputError(self._shown, "not writable; choose another folder")
        self._lock()
        try:
            self._remove_stale_staging()
            self._staging = self.path / f"{_STAGING_PREFIX}{os.getpid()}-{next(_counter)}"
            self._staging.mkdir()
        except OSError as error:
            self._unlock()
            raise _usage_error(self._shown, error) from None
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        try:
            if self._staging is not None:
                shutil.rmtree(self._staging, ignore_errors=True)
                self._staging = None
        finally:
            self._unlock()

    def _lock(self) -> None:
        if fcntl is None:  # pragma: no cover
            return
        lock_path = self.path / LOCK_FILE
        while True:
            try:
                fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as error:
                raise _usage_error(self._shown, error) from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                holder = os.read(fd, 64).decode(errors="replace").strip() or "?"
                os.close(fd)
                raise OutputError(
                    self._shown,
                    f"another spaceflight run (process {holder}) is writing into it; "
                    "wait for it to finish or choose another folder",
                ) from None
            # the holder may have removed the file between our open and flock: retry
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(lock_path))
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._lock_fd = fd

    def _unlock(self) -> None:
        if self._lock_fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path / LOCK_FILE)
        os.close(self._lock_fd)  # closing releases the flock
        self._lock_fd = None

    def _remove_stale_staging(self) -> None:
        for entry in self.path.glob(_STAGING_PREFIX + "*"):
            shutil.rmtree(entry, ignore_errors=True)

    # --- staging -----------------------------------------------------------------------

    @property
    def staging(self) -> Path:
        """The private folder files are written into before :meth:`commit`."""
        if self._staging is None:
            raise RuntimeError("OutputFolder is not entered (use it in a with statement)")
        return self._staging

    def stage(self, name: str) -> Path:
        """The staging path of the result file ``name`` (relative, ``/`` separated)."""
        target = self.staging / name
        target.parent.mkdir(parents=True, exist_ok=True)
        return target

    def staged_files(self) -> list[str]:
        """Relative names of the files staged so far, sorted (``plots/x.png``)."""
        return sorted(
            p.relative_to(self.staging).as_posix() for p in self.staging.rglob("*") if p.is_file()
        )

    # --- commit ------------------------------------------------------------------------

    def _previous_run(self) -> dict | None:
        """The summary of the spaceflight run the folder holds (an object with "case")."""
        try:
            data = json.loads((self.path / SUMMARY_FILE).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return data if isinstance(data, dict) and "case" in data else None

    @staticmethod
    def _previous_files(summary: dict) -> list[str]:
        """Top-level names of the previous run's files: its summary's list and known names."""
        names = set(RESULT_NAMES)
        listed = summary.get("files", [])
        for name in listed if isinstance(listed, list) else []:
            parts = Path(str(name)).parts
            if parts and ".." not in parts and not Path(str(name)).is_absolute():
                names.add(parts[0])
        return sorted(names)

    def _aside(self, name: str) -> Path:
        """A free name to keep a file that no spaceflight run wrote: NAME.before-spaceflight."""
        for count in itertools.count():
            suffix = ".before-spaceflight" + (f"-{count}" if count else "")
            candidate = self.path / (name + suffix)
            if not candidate.exists():
                return candidate
        raise AssertionError("unreachable")

    def commit(self, summary_text: str | None = None) -> dict[str, Path]:
        """Replace the folder's previous result files by the staged ones, summary last.

        Parameters
        ----------
        summary_text : str, optional
            The ``summary.json`` text, written after every other file is in place.
            Build it with :meth:`staged_files` to list the files it belongs to.

        Returns
        -------
        dict of str to pathlib.Path
            Relative name -> final path of every file written (summary included).

        Raises
        ------
        OutputError
            If writing the summary or moving a file fails (``usage`` False).
        """
        staged = self.staged_files()
        if summary_text is not None:
            try:
                self.stage(SUMMARY_FILE).write_text(summary_text, encoding="utf-8")
            except OSError as error:
                raise OutputError(
                    self._shown, f"writing {SUMMARY_FILE} failed: {_describe(error)}", usage=False
                ) from None
        with _sigint_held():
            try:
                self._swap(staged, summary_text is not None)
            except OSError as error:
                raise OutputError(
                    self._shown, f"moving the result files into place failed: {_describe(error)}",
                    usage=False,
                ) from None
        self.committed = {name: self.path / name for name in staged}
        if summary_text is not None:
            self.committed[SUMMARY_FILE] = self.path / SUMMARY_FILE
        return dict(self.committed)

    def _swap(self, staged: Sequence[str], with_summary: bool) -> None:
        """Clear the previous run's files, move the staged ones in, the summary last.

        A previous spaceflight run (its ``summary.json`` names a case) is removed: its
        listed files, the known result names and ``plots/``. Files that no spaceflight
        run wrote are never removed: one in the way is renamed NAME.before-spaceflight.
        """
        old = self.staging / ".previous"
        old.mkdir(exist_ok=True)
        summary = self.path / SUMMARY_FILE
        tops = sorted({Path(name).parts[0] for name in staged})
        previous = self._previous_run()
        if previous is not None:
            os.replace(summary, old / SUMMARY_FILE)  # the folder stops claiming a full set
            for name in self._previous_files(previous):
                current = self.path / name
                if name != SUMMARY_FILE and (current.exists() or current.is_symlink()):
                    os.replace(current, old / name)
        else:
            for name in [*tops, *([SUMMARY_FILE] if with_summary else [])]:
                current = self.path / name
                if current.exists() or current.is_symlink():
                    os.replace(current, self._aside(name))
        for top in tops:
            os.replace(self.staging / top, self.path / top)
        if with_summary:
            os.replace(self.staging / SUMMARY_FILE, summary)


@contextlib.contextmanager
def _sigint_held() -> Iterator[None]:
    """Hold SIGINT back (delivered afterwards) while a few renames run."""
    if not hasattr(signal, "pthread_sigmask") or threading.current_thread() is not (
        threading.main_thread()
    ):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)
