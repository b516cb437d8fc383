#!/usr/bin/env bash
# Cross-check trimule's feed schedule against toppra on the paper's corrected arc.
# Installs toppra into bench/toppra/.venv (PyPI) on first use.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
  "$here/.venv/bin/pip" install --quiet -r "$here/requirements.txt"
fi
"$here/.venv/bin/python" "$here/check.py" "$@"
