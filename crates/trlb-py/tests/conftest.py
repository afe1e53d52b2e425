"""Shared fixtures: the corpus, the published benchmark files and the `trlb` command of the checkout."""

import os
import shutil
from pathlib import Path

import pytest

#: The checkout's root (crates/trlb-py/tests -> root).
ROOT = Path(__file__).resolve().parents[3]


#: The project's own corpus (made by tests/corpus/make.py), with the published folders' layout.
CORPUS = ROOT / "tests" / "corpus"


def published_root() -> Path:
    """Where the published benchmark files are looked for: $TRLB_BENCHMARKS, else ../shared/benchmarks."""
    return Path(os.environ.get("TRLB_BENCHMARKS", ROOT.parent / "shared" / "benchmarks"))


def benchmarks() -> Path:
    """The published files; a skip saying why when they are missing (a failure under
    TRLB_REQUIRE_BENCHMARKS=1, which .ci/run sets)."""
    path = published_root()
    if not (path / "trlb").is_dir() or not (path / "hetetoro").is_dir():
        why = f"the published benchmark files are not at {path} (expected trlb/ and hetetoro/; set TRLB_BENCHMARKS=DIR)"
        if os.environ.get("TRLB_REQUIRE_BENCHMARKS") == "1":
            pytest.fail(f"TRLB_REQUIRE_BENCHMARKS=1 but {why}", pytrace=False)
        pytest.skip(why)
    return path


def trlb_pair(density: str, n: int, first: int = 0, kind: str = "disks", root: Path = CORPUS) -> tuple:
    """Start and goal files of a TRLB-style pair, `first` and `first + 1` of a cell of `root`
    (the corpus unless told; `benchmarks()` for the published files)."""
    cell = root / "trlb" / kind / f"D={density}" / f"n={n}"
    return (cell / f"{first}_{n}_{density}.json", cell / f"{first + 1}_{n}_{density}.json")


@pytest.fixture(scope="session")
def bench() -> Path:
    return benchmarks()


@pytest.fixture(params=["corpus", "published"])
def source(request) -> Path:
    """Each test using it runs over the corpus, and over the published files when found."""
    return CORPUS if request.param == "corpus" else benchmarks()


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
