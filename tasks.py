#!/usr/bin/env python3
"""omniproof's two-command entry point; it needs only Python >= 3.11 and pip.

    python3 tasks.py verify [ARGS]   set up .venv if needed, then run `omniproof verify ARGS`
    python3 tasks.py test            set up .venv if needed, then lint and run the whole test suite
                                     (unit tests and strict nbval over every notebook)
    python3 tasks.py notebooks       re-execute every notebook and store its outputs
    python3 tasks.py run ARGS        any `omniproof` subcommand (reproduce, montecarlo, bench)

Set-up creates ``.venv`` inside the checkout and installs the package with its pinned dependencies
(``constraints.txt``); it is redone only when pyproject.toml or constraints.txt change.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
PY = BIN / "python"
STAMP = VENV / ".install-stamp"


def _digest() -> str:
    h = hashlib.sha256()
    for name in ("pyproject.toml", "constraints.txt"):
        h.update((ROOT / name).read_bytes())
    return h.hexdigest()


def _run(cmd: list[str], env: dict[str, str] | None = None) -> int:
    return subprocess.call(cmd, cwd=ROOT, env=env)


def setup() -> None:
    """Create .venv and install omniproof[dev,dask] with the pinned constraints, if not done already.

    The dask extra is for the test suite (montecarlo --dask is tested on a local cluster); a plain
    ``pip install omniproof`` stays without it.
    """
    if sys.version_info < (3, 11):  # noqa: UP036 - tasks.py may be run by an older python3
        sys.exit(f"tasks.py: Python >= 3.11 is required; this is {sys.version.split()[0]}")
    if not PY.exists():
        print("tasks.py: creating .venv", file=sys.stderr)
        if _run([sys.executable, "-m", "venv", str(VENV)]) != 0:
            sys.exit("tasks.py: could not create .venv (is the venv module installed?)")
    digest = _digest()
    if STAMP.exists() and STAMP.read_text() == digest:
        return
    print("tasks.py: installing omniproof and its pinned dependencies into .venv", file=sys.stderr)
    pip = [str(PY), "-m", "pip", "install", "--disable-pip-version-check", "-q"]
    if _run(pip + ["--upgrade", "pip"]) != 0:
        sys.exit("tasks.py: pip upgrade failed")
    if _run(pip + ["-c", "constraints.txt", "-e", ".[dev,dask]"]) != 0:
        sys.exit("tasks.py: installing the dependencies failed")
    STAMP.write_text(digest)


def test_env() -> dict[str, str]:
    """Environment for tests and notebook execution: fast mode, stable kernel cell names, inline figures."""
    env = dict(os.environ)
    env["IPYKERNEL_CELL_NAME"] = "<IPY-INPUT>"
    env.pop("MPLBACKEND", None)
    env["PYTHONHASHSEED"] = "0"
    env.setdefault("TQDM_DISABLE", "1")
    env["OMNIPROOF_FAST"] = "1"  # tests and stored notebook outputs use the fast sizes
    return env


def main(argv: list[str]) -> int:
    if not argv or argv[0] in {"-h", "--help"}:
        print(__doc__)
        return 0 if argv else 2
    cmd, rest = argv[0], argv[1:]
    if cmd not in {"verify", "test", "notebooks", "run", "setup"}:
        print(f"tasks.py: unknown command {cmd!r}; use verify, test, notebooks, run or setup", file=sys.stderr)
        return 2
    setup()
    if cmd == "setup":
        return 0
    if cmd == "verify":
        return _run([str(BIN / "omniproof"), "verify", *rest])
    if cmd == "run":
        return _run([str(BIN / "omniproof"), *rest])
    env = test_env()
    if cmd == "notebooks":
        return _run([str(PY), "tools/notebooks.py", "execute", *rest], env=env)
    # test: lint, then the whole suite (unit tests + strict nbval over every notebook).
    for lint in (["check", "."], ["format", "--check", "."]):
        if _run([str(BIN / "ruff"), *lint]) != 0:
            print(f"tasks.py: ruff {' '.join(lint)} failed", file=sys.stderr)
            return 1
    pytest = [str(PY), "-m", "pytest", "-ra", "--strict-markers", "--durations=15"]
    pytest += ["--nbval", "--nbval-current-env", "--nbval-sanitize-with", "notebooks/sanitize.cfg"]
    return _run(pytest + ["tests", "notebooks", *rest], env=env)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
