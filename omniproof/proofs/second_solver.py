"""The second solver: cvc5 re-checks every obligation from its standard SMT-LIB text (Sec. 2.2, 3.2 proofs).

:func:`cvc5_check` parses the very text that :func:`omniproof.proofs.smtlib.to_smtlib` produced (and that
``verify --report`` writes to ``DIR/smt/``) with cvc5's own SMT-LIB parser (``cvc5.InputParser``) and answers
its ``(check-sat)``, in a fresh ``cvc5.Solver`` each time.  ``unsat`` means the obligation is proved, ``sat``
that it has a counterexample, anything else (budget spent, incompleteness of the nonlinear procedure, a parse
error) that cvc5 did not decide.

Budget.  cvc5's own limit is a *resource* limit (``rlimit-per``, counted in cvc5's deterministic resource
units), so that the same text gets the same answer on a fast or a loaded machine (stored notebook outputs
print it); a generous wall-clock limit (``tlimit-per``) only guards against a runaway check.  Two
configurations are tried in turn, each with its own budget, until one decides (:data:`CVC5_CONFIGS`):
``nl-rlv=always`` (relevance filtering of nonlinear lemmas; decides most obligations here in a fraction of a
second) and cvc5's defaults.  Fast mode (:func:`omniproof.util.config.pick`) gives the first configuration a
small budget and skips the second: fewer obligations are decided by cvc5, and each result says so.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from ..util.config import pick

__all__ = [
    "SecondSolverResult",
    "cvc5_check",
    "cvc5_available",
    "cvc5_version",
    "cvc5_budgets",
    "CVC5_CONFIGS",
    "CVC5_TIMEOUT_MS",
]

#: The configurations tried in turn: (name, cvc5 options).
CVC5_CONFIGS: tuple[tuple[str, dict[str, str]], ...] = (
    ("nl-rlv=always", {"nl-rlv": "always"}),
    ("default", {}),
)
#: Resource budgets (cvc5 resource units) per configuration: full size, fast mode (0 = skip).
_RLIMITS_FULL = (150_000, 120_000)
_RLIMITS_FAST = (8_000, 0)
#: Wall-clock guard of one configuration (ms); the resource budget normally ends a check long before.
CVC5_TIMEOUT_MS = 30_000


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
    """Whether the ``cvc5`` Python package can be imported."""
    try:
        import cvc5  # noqa: F401
    except ImportError:
        return False
    return True


def cvc5_version() -> str:
    """The installed cvc5 version ("" when it is not installed)."""
    try:
        import cvc5
    except ImportError:
        return ""
    return str(getattr(cvc5, "__version__", ""))


def _check_once(cvc5, text: str, options: dict[str, str], rlimit: int, timeout_ms: int) -> tuple[str, str, int]:
    """(status, reason, resource units) of one configuration."""
    tm = cvc5.TermManager()
    solver = cvc5.Solver(tm)
    solver.setOption("rlimit-per", str(int(rlimit)))
    solver.setOption("tlimit-per", str(int(timeout_ms)))
    for key, value in options.items():
        solver.setOption(key, value)
    sm = cvc5.SymbolManager(tm)
    parser = cvc5.InputParser(solver, sm)
    parser.setStringInput(cvc5.InputLanguage.SMT_LIB_2_6, text, "obligation")
    result = None
    try:
        while True:
            cmd = parser.nextCommand()
            if cmd.isNull():
                break
            if cmd.getCommandName() == "check-sat":
                result = solver.checkSat()
            else:
                cmd.invoke(solver, sm)
    except RuntimeError as exc:  # cvc5 raises its parse and logic errors as RuntimeError
        return "error", f"cvc5 error: {exc}", 0
    stats = solver.getStatistics().get(True, True)
    used = int(stats.get("resource::resourceUnitsUsed", {}).get("value", 0))
    if result is None:
        return "error", "the script has no (check-sat)", used
    if result.isUnsat():
        return "proved", "", used
    if result.isSat():
        return "counterexample", "", used
    return "unknown", str(result.getUnknownExplanation()).rsplit(".", 1)[-1], used


def cvc5_check(
    text: str, *, budgets: tuple[int, ...] | None = None, timeout_ms: int = CVC5_TIMEOUT_MS
) -> SecondSolverResult:
    """Parse an SMT-LIB 2.6 script with cvc5 and answer its ``(check-sat)``.

    Parameters
    ----------
    text : str
        A script as written by :func:`omniproof.proofs.smtlib.to_smtlib` (it sets its own logic).
    budgets : tuple of int, optional
        Resource budget per configuration of :data:`CVC5_CONFIGS` (default :func:`cvc5_budgets`; 0 skips one).
    timeout_ms : int
        Wall-clock guard per configuration (ms).

    Returns
    -------
    SecondSolverResult
        The first decisive answer; ``unknown`` with each configuration's reason when none decides.
    """
    t0 = time.perf_counter()
    try:
        import cvc5
    except ImportError:
        return SecondSolverResult("unavailable", 0.0, "the cvc5 package is not installed")
    budgets = cvc5_budgets() if budgets is None else tuple(budgets)
    reasons, spent = [], 0
    for (name, options), rlimit in zip(CVC5_CONFIGS, budgets, strict=False):
        if rlimit <= 0:
            continue
        status, reason, used = _check_once(cvc5, text, options, rlimit, timeout_ms)
        spent += used
        if status in ("proved", "counterexample"):
            return SecondSolverResult(status, time.perf_counter() - t0, "", name, spent)
        if status == "error":
            return SecondSolverResult("unknown", time.perf_counter() - t0, reason, "", spent)
        reasons.append(f"{name}: {reason} (budget {rlimit})")
    return SecondSolverResult("unknown", time.perf_counter() - t0, "; ".join(reasons), "", spent)
