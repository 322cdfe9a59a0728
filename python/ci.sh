#!/usr/bin/env bash
# The Python bindings' CI step (issue 19): a fresh virtual environment under target/, the package
# built from ./python by pip (maturin backend, abi3 wheel), the test peers from PyPI, then pytest.
# Run from anywhere: `bash python/ci.sh`. Needs python3 (>= 3.9) with venv and pip, and cargo.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
venv=target/py-venv
rm -rf "$venv"
python3 -m venv "$venv"
py="$venv/bin/python"
# The `bks` binary the tests compare against, as `cargo test --workspace` builds it (a no-op right
# after CI's test step; `cargo build -p bks-validation` would select other features and rebuild).
cargo test --workspace --locked --no-run --quiet
export BKS_BIN="$PWD/target/debug/bks"
# The wheel: `pip install ./python` as in the README. In CI the dev profile (opt-level 2, the
# artifacts `cargo test --workspace` just built) instead of release keeps the build short;
# set BKS_PY_PROFILE=release for the benchmark build.
export MATURIN_PEP517_ARGS="--profile ${BKS_PY_PROFILE:-dev} --locked"
"$py" -m pip install --quiet --disable-pip-version-check ./python
"$py" -m pip install --quiet --disable-pip-version-check pytest numpy matplotlib control roboticstoolbox-python
echo "python bindings: venv + build + deps in $(( $(date +%s) - start )) s"
# From the repository root, so that `import bks` is the installed wheel, not python/bks.
MPLBACKEND=Agg "$py" -m pytest -q -p no:cacheprovider python/tests
echo "python bindings: done in $(( $(date +%s) - start )) s"
