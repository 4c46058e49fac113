"""Time limits on exact work: a deadline that interrupts sympy wherever it is.

The exact derivation is pure Python, so a signal handler raising an exception stops it between
two bytecodes however deep in sympy it is (a polynomial gcd, a factorisation). The exception is
a BaseException, which sympy's own `except Exception` clauses do not swallow, and the timer
repeats every REPEAT seconds once it has fired, so that a bare `except:` somewhere cannot
swallow it for good. Limits nest: an inner one never outlasts the outer. Off the main thread
(where signals cannot be delivered) a limit is not enforced; the structural bounds of the
solver (field degree, parameters, terms) still are.

Seconds are the process's CPU seconds (`clock`, and a SIGPROF timer that counts them), not the
wall clock's: the work limited here is computation, which other processes on the machine slow
down in wall time but not in CPU time, so a build on a busy machine ends in the fallbacks an
idle one does. Tests replace `clock` with a clock of their own, which only a never-ending
stand-in advances, so that no real work has to finish within a time.

The deadline is a safety net, not a rule: which quantities are exact is decided by those
bounds, which give the same answer on every machine, so that builds stay reproducible; only an
input past what they foresee ends in a fallback because its time ran out.

>>> with limit(5.0):
...     remaining() <= 5.0
True
"""
from __future__ import annotations

import signal
import threading
import time
from contextlib import contextmanager

REPEAT = 0.05  # seconds between repeated alarms once a deadline has passed
DEFAULT_SECONDS = 120.0  # --budget: the exact derivation of one assignment


class OutOfTime(BaseException):
    """The current time limit ran out (a BaseException: sympy's `except Exception` lets it
    through)."""


clock = time.process_time  # the seconds limits count: this process's CPU time
_TIMER, _SIGNAL = signal.ITIMER_PROF, signal.SIGPROF  # a timer of the same CPU time

_deadlines: list[float] = []  # absolute clock() times, innermost last
_shields = 0  # how many shielded() blocks are open: an alarm inside one waits for their end


def _alarm(signum, frame):
    # Never inside this module's own bookkeeping (a limit's exit, attempt's handler): raised
    # there, it would leave a finished limit's deadline behind; the repeat comes a moment later.
    if frame is not None and frame.f_globals is globals():
        return
    if _shields == 0 and _deadlines and clock() >= min(_deadlines) - 1e-3:
        raise OutOfTime


@contextmanager
def shielded():
    """Hold a running-out back until the body ends, then raise it.  For the few C functions an
    exception raised from a signal handler corrupts: CPython 3.11's ast.parse reports it as
    `SystemError: AST constructor recursion depth mismatch` (python/cpython#106905)."""
    global _shields
    _shields += 1
    try:
        yield
    finally:
        _shields -= 1
    if _shields == 0 and _deadlines and remaining() <= 0:
        raise OutOfTime


def remaining() -> float:
    """Seconds left under the innermost limit (inf without one)."""
    return min(_deadlines) - clock() if _deadlines else float("inf")


def _arm() -> None:
    if _deadlines:
        signal.setitimer(_TIMER, max(remaining(), 1e-3), REPEAT)
    else:
        signal.setitimer(_TIMER, 0)


class limit:
    """Raise OutOfTime in the body once `seconds` have passed (None: no limit of its own).

    A class, not a generator: its __enter__ and __exit__ run in this module, where an alarm
    waits (_alarm), so a deadline is always removed with the body it bounds."""

    def __init__(self, seconds: float | None):
        self.seconds = seconds
        self.armed = False

    def __enter__(self) -> None:
        if self.seconds is None or threading.current_thread() is not threading.main_thread():
            return
        if self.seconds <= 0 or remaining() <= 0:
            raise OutOfTime
        self.outer = signal.getsignal(_SIGNAL) if not _deadlines else None
        if not _deadlines:
            signal.signal(_SIGNAL, _alarm)
        _deadlines.append(clock() + self.seconds)
        self.armed = True
        _arm()

    def __exit__(self, *exc) -> None:
        if not self.armed:
            return
        self.armed = False
        _deadlines.pop()
        if _deadlines:
            _arm()
        else:
            signal.setitimer(_TIMER, 0)
            signal.signal(_SIGNAL, self.outer)


OUT = object()  # attempt()'s default: the attempt ran out of its time


def attempt(seconds: float | None, f, *args, default=OUT, **kwargs):
    """f(*args, **kwargs) under limit(seconds), or `default` if that limit runs out; an
    enclosing limit's running out passes on (OutOfTime), since it is not this attempt's.

    >>> attempt(1.0, sum, (1, 2))
    3
    """
    try:
        with limit(seconds):
            return f(*args, **kwargs)
    except OutOfTime:
        if remaining() <= 0:
            raise
        return default
