#!/usr/bin/env bash
# ik from Python (the package, installed into bench/python/.venv) against `trimule ik` and
# NumPy's vectorised IK, in one run: bench.py. Usage: bench/python/run.sh [N]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet -r "$here/../baseline/requirements.txt"
fi
MATURIN_NO_INSTALL_RUST=1 "$venv/bin/pip" install --quiet "$root/crates/trimule-py"
cargo build --quiet --release -p trimule-cli --manifest-path "$root/Cargo.toml"
cargo build --quiet --release -p trimule --example baseline_timings --manifest-path "$root/Cargo.toml"
"$venv/bin/python" "$here/bench.py" "$root/target/release/trimule" \
  "$root/target/release/examples/baseline_timings" "$@"
