#!/usr/bin/env bash
# trimule ik's CSV and .npy paths against NumPy, in one run (see ik_io.py). Uses the NumPy of
# bench/baseline/.venv (made on first use by bench/baseline/run.sh's requirements).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="$here/../baseline/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet -r "$here/../baseline/requirements.txt"
fi
cargo build --quiet --release -p trimule-cli --manifest-path "$here/../../Cargo.toml"
"$venv/bin/python" "$here/ik_io.py" "$@"
