#!/usr/bin/env bash
# NumPy/SciPy baseline against trimule, in one run. Installs NumPy and SciPy from PyPI into
# bench/baseline/.venv on first use. Arguments: number of poses, number of spline points.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
  "$here/.venv/bin/pip" install --quiet -r "$here/requirements.txt"
fi
"$here/.venv/bin/python" "$here/baseline.py" "$@"
