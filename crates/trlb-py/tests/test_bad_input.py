"""The bad-input corpus (crates/trlb-cli/tests/bad-input/, issue 10) from Python: every case of
`cases.txt` that the CLI refuses with exit code 2 or 1 raises ValueError (InvalidPlanError for
exit 1) carrying the same message, and nothing else (no crash, no other exception type)."""

import os
from dataclasses import dataclass
from pathlib import Path

import pytest

import trlb
from conftest import ROOT

CORPUS = ROOT / "crates" / "trlb-cli" / "tests" / "bad-input"


@dataclass
class Case:
    line: int
    command: str
    exit: int
    files: list
    expected: str

    def __str__(self):
        return f"cases.txt:{self.line} ({self.command} {' '.join(self.files)})"


def cases():
    out = []
    for i, line in enumerate((CORPUS / "cases.txt").read_text().splitlines(), start=1):
        if not line.strip() or line.startswith("#"):
            continue
        head, expected = line.split(" | ", 1)
        command, exit_code, *files = head.split()
        # Cases of other commands or with flags (two outputs, --seed, --time-limit) are the
        # CLI's own; their Python counterparts are tested in test_trlb.py.
        if command not in ("inspect", "solve", "check") or any(f.startswith("-") for f in files):
            continue
        out.append(Case(i, command, int(exit_code), files, expected))
    return out


# Exit 0: a valid table a planner once failed on (tolerance seams): solved, not refused.
CASES = [c for c in cases() if c.exit != 0]
VALID = [c for c in cases() if c.exit == 0]


def test_the_corpus_is_there_and_big_enough():
    assert len(CASES) >= 40, f"only {len(CASES)} cases in {CORPUS / 'cases.txt'}"


@pytest.mark.parametrize("case", VALID, ids=str)
def test_every_valid_table_of_the_corpus_is_solved_and_checks(case, monkeypatch):
    monkeypatch.chdir(CORPUS)
    inst = trlb.Instance.from_file(case.files[0])
    r = trlb.solve(inst, time_limit=5.0)
    assert r.solved, case
    assert trlb.check(inst, r.to_json())["actions"] == len(r.actions)


def without_file_prefix(expected: str, name: str) -> str:
    """The CLI prefixes plan-file errors with the file name; `trlb.check` on a text has none."""
    prefix = f"{name}: "
    return expected[len(prefix):] if expected.startswith(prefix) else expected


@pytest.mark.parametrize("case", CASES, ids=str)
def test_every_case_is_a_value_error_with_the_cli_message(case, monkeypatch):
    monkeypatch.chdir(CORPUS)  # the messages name files as cases.txt gives them
    instance_file = case.files[0]
    plan_file = case.files[1] if len(case.files) > 1 else None
    try:
        inst = trlb.Instance.from_file(instance_file)
    except ValueError as e:
        # Refused while reading the instance: the message is the CLI's, file name included.
        assert not isinstance(e, trlb.InvalidPlanError), case
        assert case.expected in str(e), f"{case}: {e}"
        assert case.exit == 2, f"{case}: the CLI exits {case.exit}, Python refused the instance: {e}"
        return
    # The instance is good, so the case is about its plan (or about solving).
    assert plan_file is not None, f"{case}: the instance was accepted ({len(inst)} objects)"
    if not Path(plan_file).exists():
        # Reading files is Python's business: open() raises FileNotFoundError, an OSError.
        with pytest.raises(OSError):
            Path(plan_file).read_text()
        return
    text = Path(plan_file).read_text(encoding="utf-8")
    with pytest.raises(ValueError) as err:
        trlb.check(inst, text)
    expected = without_file_prefix(case.expected, plan_file)
    assert expected in str(err.value), f"{case}: {err.value}"
    # Exit 1 (a well-formed plan that is invalid) is InvalidPlanError; exit 2 (not a plan) is not.
    assert isinstance(err.value, trlb.InvalidPlanError) == (case.exit == 1), f"{case}: {err.value!r}"


def test_the_good_partners_are_good(monkeypatch):
    monkeypatch.chdir(CORPUS)
    inst = trlb.Instance.from_file("good.json")
    summary = trlb.check(inst, Path("plan-good.json").read_text())
    assert summary["actions"] >= 1
    assert trlb.solve(inst, time_limit=5.0).solved


def test_an_instance_over_the_object_limit_is_refused_with_the_limit():
    objects = ",".join(
        f'{{"id": {i}, "shape": {{"kind": "disc", "radius": 0.5}}, '
        f'"start": [{1 + (i % 400) * 2.5}, {1 + (i // 400) * 2.5}, 0], '
        f'"goal": [{1 + (i % 400) * 2.5}, {1 + (i // 400) * 2.5}, 0]}}'
        for i in range(100_001)
    )
    text = f'{{"format": "trlb-instance/1", "workspace": {{"width": 1000, "height": 1000}}, "objects": [{objects}]}}'
    with pytest.raises(ValueError, match=r"instance has 100001 objects; the limit is 100000"):
        trlb.Instance.from_json(text)


def test_an_enormous_file_is_refused_before_reading(tmp_path):
    path = tmp_path / "enormous.json"
    with open(path, "wb") as f:
        f.truncate(256 * 1024 * 1024 + 1)  # sparse: no disk used
    with pytest.raises(ValueError, match=r"enormous\.json: file is \d+ bytes; the limit is \d+"):
        trlb.Instance.from_file(path)
    os.remove(path)
