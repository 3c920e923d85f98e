#!/usr/bin/env python3
"""CI step: README "Install with pip", done for real in a fresh virtual environment.

    python3 tools/pip_smoke.py          # clone, venv, pip install, run; prints the seconds of each step
    python3 tools/pip_smoke.py --keep   # keep the temporary directory (its path is printed)

1. ``git clone`` of this checkout's committed HEAD into a temporary directory;
2. ``python3 -m venv`` there and ``pip install -c constraints.txt <clone>`` (a normal, non-editable
   install: pip builds a wheel, so this also checks what the wheel holds);
3. from a directory outside the clone: ``omniproof --version``, ``omniproof verify --list`` (one line per
   claim of ``expected-verdicts.json``) and ``omniproof verify --fast --only <quick ids> --expect
   <clone>/expected-verdicts.json``; ``import omniproof`` must resolve into the venv's site-packages, with
   ``py.typed`` next to it and the LICENSE in the distribution's metadata.

Exits 1 (naming the step) if any step fails.  Standard library only, so that it runs before any set-up.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Claims that each take well under a second in fast mode: a z3 proof, two text checks, a sympy identity.
QUICK_IDS = ("eq5", "sec2.3-desired-values", "eq8", "sec3.1-sinc")


class SmokeError(Exception):
    """A step failed."""


def _run(step: str, cmd: list[str], *, cwd: Path, env: dict[str, str]) -> str:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    secs = time.perf_counter() - t0
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-15:])
        raise SmokeError(f"{step} failed (exit {proc.returncode}): {' '.join(cmd)}\n{tail}")
    print(f"pip_smoke: {step}: ok ({secs:.1f} s)", flush=True)
    return proc.stdout


def smoke(work: Path) -> None:
    """Run every step in ``work`` (an empty directory); SmokeError on the first failure."""
    env = {k: v for k, v in os.environ.items() if k not in {"PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME"}}
    env |= {"TQDM_DISABLE": "1", "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    env.pop("OMNIPROOF_FAST", None)  # --fast is passed explicitly below
    clone, venv, outside = work / "omniproof", work / "venv", work / "elsewhere"
    outside.mkdir()
    _run("git clone", ["git", "clone", "--quiet", str(ROOT), str(clone)], cwd=work, env=env)
    _run("python3 -m venv", [sys.executable, "-m", "venv", str(venv)], cwd=work, env=env)
    bindir = venv / ("Scripts" if os.name == "nt" else "bin")
    py, cli = bindir / "python", bindir / "omniproof"
    pip = [str(py), "-m", "pip", "install", "-q"]
    _run(
        "pip install -c constraints.txt <clone>",
        pip + ["-c", str(clone / "constraints.txt"), str(clone)],
        cwd=work,
        env=env,
    )

    version = _run("omniproof --version", [str(cli), "--version"], cwd=outside, env=env).strip()
    probe = (
        "import importlib.metadata as m, json, sysconfig, omniproof; from pathlib import Path; "
        "d = m.distribution('omniproof'); "
        "print(json.dumps({'file': omniproof.__file__, 'purelib': sysconfig.get_paths()['purelib'], "
        "'version': omniproof.__version__, 'licenses': [str(f) for f in d.files if 'LICENSE' in str(f)], "
        "'py_typed': (Path(omniproof.__file__).parent / 'py.typed').is_file()}))"
    )
    info = json.loads(_run("import omniproof", [str(py), "-c", probe], cwd=outside, env=env))
    if version != f"omniproof {info['version']}":
        raise SmokeError(f"omniproof --version printed {version!r}; the package says {info['version']!r}")
    purelib = Path(info["purelib"]).resolve()
    if purelib not in Path(info["file"]).resolve().parents:
        raise SmokeError(f"import omniproof resolved to {info['file']}, not into the venv's {purelib}")
    if not info["py_typed"]:
        raise SmokeError("py.typed is not installed next to omniproof/__init__.py")
    if not info["licenses"]:
        raise SmokeError("the installed distribution's metadata holds no LICENSE file")

    expected = clone / "expected-verdicts.json"
    listed = _run("omniproof verify --list", [str(cli), "verify", "--list"], cwd=outside, env=env).splitlines()
    ids = list(json.loads(expected.read_text()))
    if [line.split()[0] for line in listed] != ids:
        raise SmokeError("verify --list does not list the claims of expected-verdicts.json, in order")
    cmd = [str(cli), "verify", "--fast", "--only", *QUICK_IDS, "--expect", str(expected)]
    _run(f"omniproof verify --fast --only {' '.join(QUICK_IDS)} --expect", cmd, cwd=outside, env=env)
    print(f"pip_smoke: {version} installed from a clone into a fresh venv; {len(ids)} claims listed", flush=True)


def main(argv: list[str]) -> int:
    keep = "--keep" in argv
    if set(argv) - {"--keep"}:
        print("usage: python3 tools/pip_smoke.py [--keep]", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    work = Path(tempfile.mkdtemp(prefix="omniproof-pip-smoke-"))
    try:
        smoke(work)
    except SmokeError as exc:
        print(f"pip_smoke: {exc}", file=sys.stderr)
        return 1
    finally:
        if keep:
            print(f"pip_smoke: kept {work}", file=sys.stderr)
        else:
            shutil.rmtree(work, ignore_errors=True)
    print(f"pip_smoke: done in {time.perf_counter() - t0:.0f} s (wall)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
