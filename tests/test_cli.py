"""The command line (issue 7): --version, plain help texts with every default shown, exit codes in the
help, ``verify --list`` and ``verify --expect / --write-expected``."""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import tomllib
from pathlib import Path

import pytest

import omniproof
from omniproof.claims import registry
from omniproof.cli import build_parser, main
from omniproof.cli.main import HelpFormatter

ROOT = Path(__file__).resolve().parents[1]
EXPECTED = ROOT / "expected-verdicts.json"
# Quick claims (each well under a second in fast mode): a solver proof, two text checks, an identity.
QUICK = ["eq5", "sec2.3-desired-values", "eq8", "sec3.1-sinc"]
# Options whose absence means "do not do that": they have no default to show.
NO_DEFAULT = {"--only", "--report", "--expect", "--write-expected", "--merge", "--replay"}


def _parsers() -> list[tuple[str, argparse.ArgumentParser]]:
    top = build_parser()
    out = [("omniproof", top)]
    for action in top._actions:
        if isinstance(action, argparse._SubParsersAction):
            out += sorted(action.choices.items())
    return out


def _help_of(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    return parser._get_formatter()._expand_help(action)


def missing_defaults(parser: argparse.ArgumentParser) -> list[str]:
    """Options with a default (not None, not False) whose help does not show it, and value-taking options
    (other than NO_DEFAULT) whose help names no default."""
    bad = []
    for a in parser._actions:
        if not a.option_strings or isinstance(a, argparse._HelpAction | argparse._VersionAction):
            continue
        text = _help_of(parser, a) if a.help else ""
        has_default = a.default not in (None, False, argparse.SUPPRESS)
        takes_value = a.nargs != 0
        if (has_default or (takes_value and a.option_strings[0] not in NO_DEFAULT)) and "(default: " not in text:
            bad.append(a.option_strings[0])
    return bad


def test_version_is_single_sourced(capsys):
    """`omniproof --version` prints omniproof.__version__; pyproject takes the version from the same place."""
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"omniproof {omniproof.__version__}" == "omniproof 0.1.0"
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    attr = project["tool"]["setuptools"]["dynamic"]["version"]["attr"]
    module, name = attr.rsplit(".", 1)
    assert getattr(importlib.import_module(module), name) == omniproof.__version__
    assert importlib.metadata.version("omniproof") == omniproof.__version__


def test_python_m_omniproof_runs_the_cli():
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "omniproof", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"omniproof {omniproof.__version__}"


@pytest.mark.parametrize(("name", "parser"), _parsers(), ids=[n for n, _ in _parsers()])
def test_help_has_no_markup_and_shows_every_default(name, parser):
    text = parser.format_help()
    for markup in ("``", ":func:", ":mod:", ":class:", ":data:", ":meth:", "**"):
        assert markup not in text, (name, markup)
    assert missing_defaults(parser) == [], name


def test_the_default_check_can_fail():
    """A parser whose help hides a default is reported (the check above is not vacuous)."""
    p = argparse.ArgumentParser(formatter_class=argparse.HelpFormatter)
    p.add_argument("--robots", type=int, default=5, help="robots")
    p.add_argument("--flag", action="store_true", help="a flag")
    p.add_argument("--level", type=int, help="a level, default hidden")
    assert missing_defaults(p) == ["--robots", "--level"]
    q = argparse.ArgumentParser(formatter_class=HelpFormatter)
    q.add_argument("--robots", type=int, default=5, help="robots")
    assert missing_defaults(q) == [] and "(default: 5)" in q.format_help()


@pytest.mark.parametrize("argv", [["--help"], ["verify", "--help"]])
def test_exit_codes_are_in_the_help(argv, capsys):
    assert main(argv) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "exit codes" in text
    for code in ("0 ", "1 a check crashed", "2 bad input", "130 interrupted"):
        assert code in text, code


def test_montecarlo_help_names_the_modes_and_the_claims_seed(capsys):
    """The default seed is the claims' (omniproof.claims.montecarlo.SEED), and the help says so."""
    from omniproof.claims.montecarlo import SEED

    assert main(["montecarlo", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert f"(default: {SEED}, the seed of the claims" in text
    for group in ("mode (at most one; default: a campaign)", "campaign and --kt-probe", "campaign only"):
        assert group in text
    assert "[--kt-probe | --merge FILE [FILE ...] | --replay JSON|FILE]" in text


def test_bench_help_explains_its_words(capsys):
    assert main(["bench", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    words = ("plain ", "plain_bare 'bare' numpy", "fast ", "kink ", "kink refinement", "tight reference")
    words += ("worst pose error", "subset", "accuracy horizon", "robot-steps per second", "robot-seconds per second")
    for word in words:
        assert word in text, word


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["bench", "--proofs", "--robots", "4"], "--robots applies to the simulation benchmark only"),
        (["bench", "--repeat", "2"], "--repeat applies to --proofs only"),
        (["verify", "--bogus"], "unrecognized arguments"),
        (["verify", "--expect"], "expected one argument"),
    ],
)
def test_bad_input_is_one_line_exit_2(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


# --------------------------------------------------------------------------------------------------
# verify --list
# --------------------------------------------------------------------------------------------------


def test_verify_list_prints_every_claim_and_runs_none(monkeypatch, capsys):
    import omniproof.cli.verify as verify

    monkeypatch.setattr(verify, "run_claims", lambda *a, **k: pytest.fail("--list ran a check"))
    assert main(["verify", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    reg = registry()
    assert [line.split()[0] for line in lines] == list(reg)
    starts = {line.index(c.method, len(c.id)) for line, c in zip(lines, reg.values(), strict=True)}
    assert len(starts) == 1, "method column is not aligned"
    for line, c in zip(lines, reg.values(), strict=True):
        assert line.split()[1] == c.section and line.endswith(" ".join(c.statement.split()))
    assert not any("`" in line or "**" in line for line in lines)  # no markup
    assert main(["verify", "--list", "--only", "eq14", "eq1"]) == 0
    assert [x.split()[0] for x in capsys.readouterr().out.splitlines()] == ["eq14", "eq1"]


# --------------------------------------------------------------------------------------------------
# verify --expect / --write-expected (the library side: tests/test_expected_verdicts.py)
# --------------------------------------------------------------------------------------------------


def test_expect_with_only_compares_just_those_ids_against_the_repository_file(capsys):
    assert main(["verify", "--fast", "--only", *QUICK, "--expect", str(EXPECTED)]) == 0
    assert f"every verdict matches {EXPECTED} ({len(QUICK)} claims)" in capsys.readouterr().out


def test_expect_a_changed_verdict_exits_1_and_names_the_claim(tmp_path, capsys):
    """A file that says eq8 (printed t -> 0; corrected, README claims table) is verified must fail."""
    data = json.loads(EXPECTED.read_text())
    assert data["eq8"] == "corrected"
    data["eq8"] = "verified"
    changed = tmp_path / "changed.json"
    changed.write_text(json.dumps(data))
    assert main(["verify", "--fast", "--only", *QUICK, "--expect", str(changed)]) == 1
    err = capsys.readouterr().err
    assert "eq8: verified -> corrected" in err
    assert f"omniproof verify --fast --write-expected {changed}" in err
    assert "eq5" not in err  # unchanged claims are not named


def test_expect_a_claim_missing_from_the_file_is_new(tmp_path, capsys):
    partial = tmp_path / "partial.json"
    partial.write_text(json.dumps({"eq5": "corrected"}))
    assert main(["verify", "--fast", "--only", "eq5", "eq8", "--expect", str(partial), "--json"]) == 1
    out = capsys.readouterr()
    assert [r["id"] for r in json.loads(out.out)] == ["eq5", "eq8"]  # --json output unchanged
    assert f"eq8: new claim, not in {partial}" in out.err and "--write-expected" in out.err


def test_write_expected_is_stable_and_with_only_keeps_the_other_entries(tmp_path, capsys):
    target = tmp_path / "v.json"
    assert main(["verify", "--fast", "--only", "sec3.1-sinc", "eq5", "--write-expected", str(target)]) == 0
    text = target.read_text()
    assert text == '{\n  "eq5": "corrected",\n  "sec3.1-sinc": "verified"\n}\n'  # registry order, newline
    target.write_text(json.dumps({"zz-other": "refuted", "eq5": "refuted"}))
    assert main(["verify", "--fast", "--only", "eq5", "--write-expected", str(target)]) == 0
    assert json.loads(target.read_text()) == {"eq5": "corrected", "zz-other": "refuted"}
    assert main(["verify", "--fast", "--only", "eq5", "--expect", str(target)]) == 0
    capsys.readouterr()


def test_write_expected_skips_the_file_when_a_check_crashes(monkeypatch, tmp_path, capsys):
    import omniproof.claims as claims

    def boom():
        raise RuntimeError("deliberate")

    reg = dict(claims._REGISTRY)
    reg["eq-crash"] = claims.Claim("eq-crash", "0", "a check that crashes", "sampling", (), boom)
    monkeypatch.setattr(claims, "_REGISTRY", reg)
    target = tmp_path / "v.json"
    assert main(["verify", "--only", "eq-crash", "--write-expected", str(target)]) == 1
    assert not target.exists() and "not written" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("content", "needle"),
    [
        (None, "does not exist"),
        ("{not json", "is not valid JSON"),
        ('["eq5"]', "must hold a JSON object"),
        ('{"eq5": "true"}', "verdict of 'eq5' must be one of verified, corrected, refuted, inconclusive"),
    ],
)
def test_expect_a_missing_or_malformed_file_is_bad_input(content, needle, tmp_path, monkeypatch, capsys):
    import omniproof.cli.verify as verify

    monkeypatch.setattr(verify, "run_claims", lambda *a, **k: pytest.fail("checks ran before the file was read"))
    path = tmp_path / "e.json"
    if content is not None:
        path.write_text(content)
    assert main(["verify", "--only", "eq5", "--expect", str(path)]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1


def test_write_expected_into_a_missing_directory_is_bad_input(tmp_path, capsys):
    assert main(["verify", "--only", "eq5", "--write-expected", str(tmp_path / "no" / "v.json")]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and err.count("\n") == 1


def test_every_command_of_the_readme_parses():
    """README "Other commands" and "Use in your CI": each `omniproof ...` line is accepted by today's parser
    (parsed only, nothing runs), so the documented invocations keep working."""
    import re
    import shlex

    readme = (ROOT / "README.md").read_text()
    cmds = re.findall(r"^python3 tasks\.py (?:run|verify) ?(.*)$", readme, re.M)
    verify = re.findall(r"^python3 tasks\.py verify ?(.*)$", readme, re.M)
    argvs = [shlex.split(c.split("#")[0].split(">")[0]) for c in cmds]
    argvs = [["verify", *a] if c in verify else a for a, c in zip(argvs, cmds, strict=True)]
    argvs += [shlex.split(c)[1:] for c in re.findall(r"^\s*- run: (omniproof .*)$", readme, re.M)]
    assert len(argvs) >= 12 and ["montecarlo", "--kt-probe", "--json"] in argvs
    parser = build_parser()
    for argv in argvs:
        if argv == ["--version"]:
            continue
        args = parser.parse_args(argv)
        assert callable(args.func), argv
