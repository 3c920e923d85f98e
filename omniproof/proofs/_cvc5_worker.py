"""The cvc5 worker process of :mod:`omniproof.proofs.second_solver` (run as a script, not imported).

It reads one JSON request per line on stdin, ``{"text": SMT-LIB script, "options": {...}, "rlimit": int,
"tlimit": int}``, parses the script with cvc5's own SMT-LIB parser in a fresh ``cvc5.Solver``, answers its
``(check-sat)`` and writes one JSON line ``{"status", "reason", "resources"}`` on stdout.  cvc5 does not
always honour its own limits (a nonlinear check can run far past ``tlimit-per``), so the parent kills this
process when a check overruns a hard wall-clock limit and starts a new one.
"""

from __future__ import annotations

import json
import sys

__all__ = ["check", "main"]


def check(text: str, options: dict[str, str], rlimit: int, tlimit: int) -> dict:
    """One check: ``status`` in proved / counterexample / unknown / error, ``reason``, ``resources`` spent."""
    import cvc5

    tm = cvc5.TermManager()
    solver = cvc5.Solver(tm)
    solver.setOption("rlimit-per", str(int(rlimit)))
    solver.setOption("tlimit-per", str(int(tlimit)))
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
        return {"status": "error", "reason": f"cvc5 error: {exc}", "resources": 0}
    stats = solver.getStatistics().get(True, True)
    used = int(stats.get("resource::resourceUnitsUsed", {}).get("value", 0))
    if result is None:
        return {"status": "error", "reason": "the script has no (check-sat)", "resources": used}
    if result.isUnsat():
        return {"status": "proved", "reason": "", "resources": used}
    if result.isSat():
        return {"status": "counterexample", "reason": "", "resources": used}
    reason = str(result.getUnknownExplanation()).rsplit(".", 1)[-1]
    return {"status": "unknown", "reason": reason, "resources": used}


def main() -> None:
    """Serve requests until stdin closes."""
    for line in sys.stdin:
        req = json.loads(line)
        try:
            out = check(req["text"], req.get("options", {}), req["rlimit"], req["tlimit"])
        except Exception as exc:  # noqa: BLE001 - any failure is an answer, never a dead worker
            out = {"status": "error", "reason": f"{type(exc).__name__}: {exc}", "resources": 0}
        sys.stdout.write(json.dumps(out) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
