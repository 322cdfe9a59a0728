"""Shared fixtures: the `bks` binary built by cargo, for comparing the bindings with the CLI."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _find_bks() -> pathlib.Path:
    env = os.environ.get("BKS_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "bks"
        if p.exists():
            return p
    raise RuntimeError("no bks binary: run `cargo build -p bks-validation --bin bks` or set BKS_BIN")


class Cli:
    """Runs the `bks` binary: `.json(...)` parses stdout; `.error(...)` returns the stderr line."""

    def __init__(self, path: pathlib.Path):
        self.path = path

    def run(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(self.path), *args], capture_output=True, text=True, cwd=ROOT)

    def json(self, *args: str) -> dict:
        r = self.run(*args, "--json")
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)

    def error(self, *args: str) -> str:
        r = self.run(*args, "--json")
        assert r.returncode == 2, (r.returncode, r.stdout)
        lines = r.stderr.splitlines()
        assert len(lines) == 1, r.stderr
        assert lines[0].startswith("bks: "), lines[0]
        return lines[0][len("bks: "):]


@pytest.fixture(scope="session")
def bks_cli() -> Cli:
    return Cli(_find_bks())


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT
