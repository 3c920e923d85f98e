"""The second solver: cvc5 re-checks every obligation from its standard SMT-LIB text (Sec. 2.2, 3.2 proofs).

:func:`cvc5_check` parses the very text that :func:`omniproof.proofs.smtlib.to_smtlib` produced (and that
``verify --report`` writes to ``DIR/smt/``) with cvc5's own SMT-LIB parser (``cvc5.InputParser``) and answers
its ``(check-sat)``, in a fresh ``cvc5.Solver`` each time.  ``unsat`` means the obligation is proved, ``sat``
that it has a counterexample, anything else (budget spent, incompleteness of the nonlinear procedure, a parse
error) that cvc5 did not decide.

Budget.  cvc5's own limit is a *resource* limit (``rlimit-per``, counted in cvc5's deterministic resource
units), so that the same text gets the same answer on a fast or a loaded machine (stored notebook outputs
print it).  cvc5 does not always honour its limits (a nonlinear check was seen running 100 s past a 30 s
``tlimit-per``), so the checks run in a separate worker process (``_cvc5_worker.py``) that is killed and
restarted when one overruns a hard wall-clock limit (:data:`CVC5_WALL_SECONDS`; the answer is then
``unknown``, and says so).  Two configurations are tried in turn, each with its own budget, until one decides
(:data:`CVC5_CONFIGS`): ``nl-rlv=always`` (relevance filtering of nonlinear lemmas; decides most obligations
here in a fraction of a second) and cvc5's defaults.  Fast mode (:func:`omniproof.util.config.pick`) gives
the first configuration a small budget and skips the second: fewer obligations are decided by cvc5, and each
result says so.
"""

from __future__ import annotations

import atexit
import importlib.util
import json
import select
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from ..util.config import pick

__all__ = [
    "SecondSolverResult",
    "cvc5_check",
    "cvc5_available",
    "cvc5_version",
    "cvc5_budgets",
    "CVC5_CONFIGS",
    "CVC5_TIMEOUT_MS",
    "CVC5_WALL_SECONDS",
    "CVC5_WALL_SECONDS_FAST",
    "stop_worker",
]

#: The configurations tried in turn: (name, cvc5 options).
CVC5_CONFIGS: tuple[tuple[str, dict[str, str]], ...] = (
    ("nl-rlv=always", {"nl-rlv": "always"}),
    ("default", {}),
)
#: Resource budgets (cvc5 resource units) per configuration: full size, fast mode (0 = skip).
_RLIMITS_FULL = (150_000, 120_000)
_RLIMITS_FAST = (8_000, 0)
#: cvc5's own time limit of one configuration (ms); the resource budget normally ends a check long before.
CVC5_TIMEOUT_MS = 10_000
#: Hard wall-clock limit of one configuration (s): past it the worker process is killed (full size, fast mode).
CVC5_WALL_SECONDS = 12.0
CVC5_WALL_SECONDS_FAST = 4.0


def cvc5_budgets() -> tuple[int, ...]:
    """Resource budget of each configuration of :data:`CVC5_CONFIGS` (smaller in fast mode; 0 = not run)."""
    return pick(_RLIMITS_FULL, _RLIMITS_FAST)


@dataclass(frozen=True)
class SecondSolverResult:
    """cvc5's answer to one obligation.

    Attributes
    ----------
    status : str
        ``"proved"`` (unsat), ``"counterexample"`` (sat), ``"unknown"`` (not decided) or ``"unavailable"``
        (cvc5 is not installed).
    seconds : float
        Wall time of parsing and checking, over all configurations tried.
    reason : str
        Why cvc5 did not decide (per configuration), or the parse error.
    config : str
        The configuration that decided ("" when none did).
    resources : int
        cvc5 resource units spent, over all configurations tried.
    """

    status: str
    seconds: float
    reason: str = ""
    config: str = ""
    resources: int = 0


def cvc5_available() -> bool:
    """Whether the ``cvc5`` Python package is installed."""
    return importlib.util.find_spec("cvc5") is not None


def cvc5_version() -> str:
    """The installed cvc5 version ("" when it is not installed)."""
    try:
        import cvc5
    except ImportError:
        return ""
    return str(getattr(cvc5, "__version__", ""))


_WORKER_SCRIPT = Path(__file__).with_name("_cvc5_worker.py")


class _Worker:
    """One long-lived cvc5 process (``_cvc5_worker.py``); killed and restarted when a check overruns."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen | None = None

    def _start(self) -> subprocess.Popen:
        if self.proc is None or self.proc.poll() is not None:
            self.proc = subprocess.Popen(
                [sys.executable, str(_WORKER_SCRIPT)],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
                bufsize=1,
            )
        return self.proc

    def stop(self) -> None:
        """End the worker process (if running)."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self.proc = None

    def ask(self, request: dict, wall_seconds: float) -> dict | None:
        """The worker's answer, or None when it did not answer within ``wall_seconds`` (it is then killed)."""
        proc = self._start()
        assert proc.stdin is not None and proc.stdout is not None
        try:
            proc.stdin.write(json.dumps(request) + "\n")
            proc.stdin.flush()
        except (BrokenPipeError, OSError):
            self.stop()
            return {"status": "error", "reason": "the cvc5 worker died", "resources": 0}
        ready, _, _ = select.select([proc.stdout], [], [], wall_seconds)
        if not ready:
            self.stop()
            return None
        line = proc.stdout.readline()
        if not line:
            self.stop()
            return {"status": "error", "reason": "the cvc5 worker died", "resources": 0}
        return json.loads(line)


_WORKER = _Worker()
atexit.register(_WORKER.stop)


def stop_worker() -> None:
    """End the cvc5 worker process now (it is started again by the next check; it also ends at exit)."""
    _WORKER.stop()


def cvc5_check(
    text: str,
    *,
    budgets: tuple[int, ...] | None = None,
    timeout_ms: int = CVC5_TIMEOUT_MS,
    wall_seconds: float | None = None,
) -> SecondSolverResult:
    """Parse an SMT-LIB 2.6 script with cvc5 and answer its ``(check-sat)``.

    Parameters
    ----------
    text : str
        A script as written by :func:`omniproof.proofs.smtlib.to_smtlib` (it sets its own logic).
    budgets : tuple of int, optional
        Resource budget per configuration of :data:`CVC5_CONFIGS` (default :func:`cvc5_budgets`; 0 skips one).
    timeout_ms : int
        cvc5's own time limit per configuration (``tlimit-per``, ms).
    wall_seconds : float, optional
        Hard limit per configuration: the worker process is killed past it (cvc5 does not always honour its
        own limits).  Default :data:`CVC5_WALL_SECONDS` (fast mode :data:`CVC5_WALL_SECONDS_FAST`).

    Returns
    -------
    SecondSolverResult
        The first decisive answer; ``unknown`` with each configuration's reason when none decides.
    """
    t0 = time.perf_counter()
    if not cvc5_available():
        return SecondSolverResult("unavailable", 0.0, "the cvc5 package is not installed")
    budgets = cvc5_budgets() if budgets is None else tuple(budgets)
    wall = pick(CVC5_WALL_SECONDS, CVC5_WALL_SECONDS_FAST) if wall_seconds is None else wall_seconds
    reasons, spent = [], 0
    for (name, options), rlimit in zip(CVC5_CONFIGS, budgets, strict=False):
        if rlimit <= 0:
            continue
        request = {"text": text, "options": options, "rlimit": int(rlimit), "tlimit": int(timeout_ms)}
        answer = _WORKER.ask(request, wall)
        if answer is None:
            reasons.append(f"{name}: killed after {wall:g} s wall clock (cvc5 overran its limits)")
            continue
        status, reason, used = answer["status"], answer["reason"], int(answer["resources"])
        spent += used
        if status in ("proved", "counterexample"):
            return SecondSolverResult(status, time.perf_counter() - t0, "", name, spent)
        if status == "error":
            return SecondSolverResult("unknown", time.perf_counter() - t0, reason, "", spent)
        reasons.append(f"{name}: {reason} (budget {rlimit})")
    return SecondSolverResult("unknown", time.perf_counter() - t0, "; ".join(reasons), "", spent)
