"""Shared fixtures: the published benchmark files and the `trlb` command of the checkout."""

import os
import shutil
from pathlib import Path

import pytest

#: The checkout's root (crates/trlb-py/tests -> root).
ROOT = Path(__file__).resolve().parents[3]


def benchmarks() -> Path:
    """`../shared/benchmarks/` beside the checkout (or $TRLB_BENCHMARKS); fails loudly when missing."""
    path = Path(os.environ.get("TRLB_BENCHMARKS", ROOT.parent / "shared" / "benchmarks"))
    if not (path / "trlb").is_dir() or not (path / "hetetoro").is_dir():
        pytest.fail(
            f"the shared benchmark files are missing: expected {path}/trlb and {path}/hetetoro "
            "(../shared/benchmarks beside the checkout, or set TRLB_BENCHMARKS)",
            pytrace=False,
        )
    return path


def trlb_pair(density: str, n: int, first: int = 0, kind: str = "disks") -> tuple:
    """Start and goal files of a published TRLB pair, `first` and `first + 1` of a cell."""
    cell = benchmarks() / "trlb" / kind / f"D={density}" / f"n={n}"
    return (cell / f"{first}_{n}_{density}.json", cell / f"{first + 1}_{n}_{density}.json")


@pytest.fixture(scope="session")
def bench() -> Path:
    return benchmarks()


@pytest.fixture(scope="session")
def cli() -> str:
    """The `trlb` binary: $TRLB_CLI, else target/{debug,release}/trlb of the checkout, else PATH."""
    candidates = [os.environ.get("TRLB_CLI")]
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    candidates += [str(target / "debug" / "trlb"), str(target / "release" / "trlb"), shutil.which("trlb")]
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return c
    pytest.fail(
        "the trlb command is needed to compare messages with the CLI: build it "
        "(cargo build -p trlb-cli) or set TRLB_CLI",
        pytrace=False,
    )
