"""The exceptions takeoff raises.

* :class:`BadInput` — the input cannot be used as given (the command line's
  exit status 2). The message names the file, the line and the fix, exactly
  as the command line prints it. It is also a :class:`ValueError`.
* :class:`TakeoffError` — the work could not be completed for a reason that
  is not the input's (exit status 1: an output that cannot be written).

A fit that ran but whose best refinement did not converge is not an error:
its document says so (``result.status``, ``result.document["termination"]``),
as the command line's exit status 3 does. Ctrl-C raises
:class:`KeyboardInterrupt`, as anywhere in Python.
"""


class TakeoffError(Exception):
    """The work could not be completed (the command line's exit status 1)."""


class BadInput(TakeoffError, ValueError):
    """The input cannot be used as given (exit status 2); the message says
    what to fix."""


__all__ = ["TakeoffError", "BadInput"]
