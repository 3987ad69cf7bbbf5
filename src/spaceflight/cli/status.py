"""Exit statuses of the ``spaceflight`` command."""

from __future__ import annotations

__all__ = ["EXIT_FAILURE", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_USAGE"]

#: Success.
EXIT_OK = 0
#: A physics failure, targeting that did not converge, or writing that failed part-way
#: (disk full); the outputs computed are still written when possible.
EXIT_FAILURE = 1
#: An input error: case file, command-line option, output folder (message, no traceback).
EXIT_USAGE = 2
#: An unexpected error inside spaceflight (a bug): one line, ``--debug`` for the traceback.
EXIT_INTERNAL = 3
#: Interrupted by Ctrl-C (SIGINT).
EXIT_INTERRUPTED = 130
