"""Shared fixtures: the repository root and the ``hpopt`` command line the
Python package is checked against (the release binary cargo builds;
``HPOPT_CLI`` overrides where it is)."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def cli_path() -> Path:
    p = Path(os.environ.get("HPOPT_CLI", ROOT / "target" / "release" / "hpopt"))
    if not p.is_file():
        pytest.fail(
            f"the hpopt binary {p} is missing: build it with `cargo build --release` "
            "(or set HPOPT_CLI to its path)"
        )
    return p


class Cli:
    def __init__(self, path: Path, tmp: Path):
        self.path = path
        self.tmp = tmp

    def __call__(self, *args, out=None):
        """Runs ``hpopt ARGS --out DIR`` from the repository root; returns
        (exit code, stderr, DIR)."""
        out = out or self.tmp / "out"
        cmd = [str(self.path), *map(str, args), "--out", str(out)]
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
        return p.returncode, p.stderr, out


@pytest.fixture
def cli(tmp_path):
    return Cli(cli_path(), tmp_path)


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Relative config paths resolve from the repository root, as the CLI's do."""
    monkeypatch.chdir(ROOT)
