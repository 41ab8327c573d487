#!/usr/bin/env bash
# Every test: the Rust workspace, then the Python package in a virtual environment this script
# creates (or reuses) at target/py-venv with the pinned dependencies of
# crates/samara-py/requirements-test.txt, its pytest suite, and the Python examples.
# `--python-only` skips the Rust tests; SAMARA_PY_VENV names another virtual environment.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

if [ "${1:-}" != "--python-only" ]; then
    cargo test --release --workspace
fi
# the Python tests compare against the command line's own output
cargo build --release -p samara-cli

python=${PYTHON:-python3}
venv=${SAMARA_PY_VENV:-"$root/target/py-venv"}
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
pip=("$venv/bin/python" -m pip --disable-pip-version-check -q)
"${pip[@]}" install -r crates/samara-py/requirements-test.txt
# builds the abi3 wheel with maturin (in crates/samara-py/target) and installs it
"${pip[@]}" install --force-reinstall --no-deps ./crates/samara-py

export MPLBACKEND=Agg
(cd crates/samara-py && "$venv/bin/python" -m pytest -q tests)

for example in examples/python/*.py; do
    [ -e "$example" ] || continue
    echo "example: $example"
    (cd "$root" && "$venv/bin/python" "$example" --out "$root/target/py-examples")
done
