"""Packaging (issue 7): LICENSE, py.typed, CITATION.cff (CFF 1.2.0, citing omniproof and the paper),
ranges in pyproject.toml and pins in constraints.txt, and the CI step that pip-installs a clone."""

from __future__ import annotations

import datetime
import re
import tomllib
from pathlib import Path

import yaml

import omniproof

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
# The paper's title as README.md states it (first paragraph, in italics).
PAPER_TITLE = " ".join(re.search(r"\*(Trajectory[^*]+)\*", (ROOT / "README.md").read_text()).group(1).split())

# CFF 1.2.0 (citation-file-format.github.io): required keys, and the keys allowed at the root.
CFF_REQUIRED = {"cff-version", "message", "title", "authors"}
CFF_ROOT_KEYS = {
    "abstract", "authors", "cff-version", "commit", "contact", "date-released", "doi", "identifiers", "keywords",
    "license", "license-url", "message", "preferred-citation", "references", "repository", "repository-artifact",
    "repository-code", "title", "type", "url", "version",
}  # fmt: skip
CFF_REFERENCE_REQUIRED = {"type", "title", "authors"}
# The reference keys that would state authorship, venue or date: none may be invented.
VENUE_KEYS = {"year", "month", "journal", "conference", "publisher", "volume", "issue", "doi", "date-published", "url"}


def _cff() -> dict:
    return yaml.safe_load((ROOT / "CITATION.cff").read_text())


def _check_authors(authors) -> None:
    assert isinstance(authors, list) and authors
    for a in authors:
        assert isinstance(a, dict) and (a.get("name") or a.get("family-names")), a


def test_license_is_mit_and_referenced_from_pyproject():
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License") and "Copyright (c) 2026 the omniproof contributors" in text
    assert 'THE SOFTWARE IS PROVIDED "AS IS"' in text
    assert PYPROJECT["project"]["license"] == "MIT" and PYPROJECT["project"]["license-files"] == ["LICENSE"]


def test_py_typed_is_package_data():
    assert (Path(omniproof.__file__).parent / "py.typed").is_file()
    assert "py.typed" in PYPROJECT["tool"]["setuptools"]["package-data"]["omniproof"]


def test_citation_cff_cites_omniproof():
    """CFF 1.2.0 required keys and types; version and license agree with the package."""
    cff = _cff()
    assert CFF_REQUIRED <= set(cff) and set(cff) <= CFF_ROOT_KEYS, set(cff) - CFF_ROOT_KEYS
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert isinstance(cff["message"], str) and "omniproof" in cff["title"]
    _check_authors(cff["authors"])
    assert cff["authors"] == [{"name": "the omniproof contributors"}]
    assert cff["version"] == omniproof.__version__ and cff["license"] == PYPROJECT["project"]["license"]
    datetime.date.fromisoformat(cff["date-released"])  # a string in YYYY-MM-DD form
    assert "repository-code" not in cff  # not known here: left out rather than guessed


def test_citation_cff_cites_the_paper_without_inventing_authors_venue_or_year():
    """The paper's text gives title, abstract and keywords only; the entry says so (notes)."""
    (ref,) = _cff()["references"]
    assert CFF_REFERENCE_REQUIRED <= set(ref)
    assert ref["title"] == PAPER_TITLE
    assert ref["type"] == "generic" and ref["authors"] == [{"name": "anonymous"}]
    assert not VENUE_KEYS & set(ref), VENUE_KEYS & set(ref)
    assert "names no authors, no venue" in " ".join(ref["notes"].split())
    assert ref["abstract"].startswith("In this paper, a trajectory tracking controller based on kinematics")
    assert "time-varying feedback control" in ref["keywords"]


def _name(req: str) -> str:
    return re.split(r"[\s\[<>=!~;]", req, maxsplit=1)[0].lower().replace("_", "-")


def test_runtime_dependencies_are_ranges_and_constraints_pin_them():
    """pyproject.toml: ranges (no ==); constraints.txt: one exact pin per runtime dependency."""
    deps = PYPROJECT["project"]["dependencies"]
    assert not [d for d in deps if "==" in d]
    pins = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, version = line.partition("==")
            pins[_name(name)] = version
    assert all(pins.get(_name(d)) for d in deps), [d for d in deps if not pins.get(_name(d))]


def test_ci_runs_the_pip_smoke_test_then_the_readme_test_command():
    run = (ROOT / ".ci" / "run").read_text()
    assert "tools/pip_smoke.py" in run
    assert run.rstrip().splitlines()[-1] == "exec python3 tasks.py test"
