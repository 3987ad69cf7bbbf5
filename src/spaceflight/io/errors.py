"""Case-file errors: every problem names the key, the value given and what is allowed.

A :class:`CaseError` holds one or more :class:`CaseIssue` entries, so that all the
problems of a case file can be reported together. Its ``str()`` is one clear line per
issue, for example::

    case file 'x.toml': guidance.bank.end_value = '80 kg': expected an angle (unit
    convertible to rad), e.g. "80 deg"

The command-line interface prints that message and exits with status 2, without a
traceback.

Exception types
---------------
Every error the package raises on purpose derives from :class:`SpaceflightError`:

:class:`CaseError` (also a :class:`ValueError`)
    A case file, case dictionary or case argument is invalid; names the key path, the
    value given and what is allowed.
:class:`OptionError` (also a :class:`ValueError`)
    A command-line option or keyword argument is out of its range; names the option,
    the value and what is allowed.
:class:`OutputError` (also an :class:`OSError`)
    An output folder cannot be used (a file, not writable, busy with another run) or
    writing into it failed (disk full); names the folder and the cause.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = [
    "NO_VALUE",
    "CaseError",
    "CaseIssue",
    "OptionError",
    "OutputError",
    "SpaceflightError",
    "format_key_path",
]


class _NoValue:
    """Marker for 'no value was given' (a missing key), distinct from ``None``."""

    def __repr__(self) -> str:
        return "<no value>"


#: Value of a :class:`CaseIssue` whose key is absent from the case file.
NO_VALUE: Any = _NoValue()

_MAX_VALUE_CHARS = 60


def format_key_path(parts: Sequence[str | int]) -> str:
    """Join key-path parts into a dotted path: ``("phases", 1, "end")`` -> ``phases[1].end``.

    Parameters
    ----------
    parts : sequence of str or int
        Table keys (str) and array indices (int), outermost first.

    Returns
    -------
    str
        The dotted key path; ``""`` for the top level.
    """
    text = ""
    for part in parts:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


def _short_repr(value: Any) -> str:
    text = repr(value)
    if len(text) > _MAX_VALUE_CHARS:
        text = text[: _MAX_VALUE_CHARS - 3] + "..."
    return text


@dataclass(frozen=True)
class CaseIssue:
    """One problem found in a case file.

    Parameters
    ----------
    key_path : str
        Dotted path of the offending key (``"guidance.bank.end_value"``); ``""`` for the
        file as a whole.
    value : Any
        The value given in the case file, or :data:`NO_VALUE` when the key is missing
        or the value is a whole table (not worth repeating).
    expected : str
        What is allowed (``'expected an angle (unit convertible to rad), e.g. "80 deg"'``).
    """

    key_path: str
    value: Any
    expected: str

    def describe(self) -> str:
        """The issue without the file name: ``key = 'value': expected ...``."""
        head = self.key_path
        if self.value is not NO_VALUE:
            head = f"{head} = {_short_repr(self.value)}" if head else _short_repr(self.value)
        return f"{head}: {self.expected}" if head else self.expected


class SpaceflightError(Exception):
    """Base of the errors that ``spaceflight`` raises on purpose (bad input, bad folder)."""


class CaseError(SpaceflightError, ValueError):
    """A case file (or case dictionary) is invalid.

    Parameters
    ----------
    key_path : str
        Dotted path of the offending key.
    value : Any
        The value given (:data:`NO_VALUE` when the key is missing).
    expected : str
        What is allowed.
    source : str, optional
        Name of the case file, used in the message (``"case file 'x.toml': ..."``).

    Attributes
    ----------
    issues : tuple of CaseIssue
        Every problem found; the first one also backs :attr:`key_path`,
        :attr:`value` and :attr:`expected`.
    source : str
        The case file name ("" when unknown).
    """

    def __init__(self, key_path: str, value: Any, expected: str, source: str = "") -> None:
        self.issues: tuple[CaseIssue, ...] = (CaseIssue(key_path, value, expected),)
        self.source = source
        super().__init__(str(self))

    @classmethod
    def from_issues(cls, issues: Iterable[CaseIssue], source: str = "") -> CaseError:
        """Build one error that reports several issues together.

        Parameters
        ----------
        issues : iterable of CaseIssue
            At least one issue.
        source : str, optional
            Name of the case file.

        Returns
        -------
        CaseError
            An error whose message lists every issue, one per line.
        """
        collected = tuple(issues)
        if not collected:
            raise ValueError("issues must hold at least one CaseIssue, got none")
        error = cls(collected[0].key_path, collected[0].value, collected[0].expected, source)
        error.issues = collected
        error.args = (str(error),)
        return error

    def with_source(self, source: str) -> CaseError:
        """Return the same issues attributed to the case file ``source``."""
        return CaseError.from_issues(self.issues, source)

    @property
    def key_path(self) -> str:
        """Dotted path of the first offending key."""
        return self.issues[0].key_path

    @property
    def value(self) -> Any:
        """Value given for the first offending key."""
        return self.issues[0].value

    @property
    def expected(self) -> str:
        """What is allowed for the first offending key."""
        return self.issues[0].expected

    def __str__(self) -> str:
        prefix = f"case file '{self.source}': " if self.source else "case: "
        if len(self.issues) == 1:
            return prefix + self.issues[0].describe()
        lines = [f"{prefix}{len(self.issues)} errors"]
        lines += [f"  {issue.describe()}" for issue in self.issues]
        return "\n".join(lines)


class OptionError(SpaceflightError, ValueError):
    """A command-line option or function argument is outside what is allowed.

    Parameters
    ----------
    option : str
        The option or argument name (``"--density"``, ``"runs"``).
    value : Any
        The value given.
    expected : str
        What is allowed (``"a number in [0, 1)"``).
    """

    def __init__(self, option: str, value: Any, expected: str) -> None:
        self.option = option
        self.value = value
        self.expected = expected
        super().__init__(f"{option} = {_short_repr(value)}: {expected}")


class OutputError(SpaceflightError, OSError):
    """An output folder cannot be used, or writing the result files into it failed.

    Parameters
    ----------
    path : str
        The output folder as given.
    problem : str
        What is wrong and what to do (``"is a file, not a folder"``).
    usage : bool, optional
        True when the folder itself is unusable (a file, not writable, busy: an input
        error, exit status 2); False when writing failed part-way (disk full: exit 1).
    what : str, optional
        What ``path`` is, for the message (``"output folder"``, ``"case file"``).
    """

    def __init__(
        self, path: str, problem: str, usage: bool = True, what: str = "output folder"
    ) -> None:
        self.path = path
        self.problem = problem
        self.usage = usage
        self.what = what
        super().__init__(f"{what} {path!r}: {problem}")

    def __str__(self) -> str:
        return f"{self.what} {self.path!r}: {self.problem}"
