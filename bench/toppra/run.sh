#!/usr/bin/env bash
# Cross-check trimule's feed schedule against toppra: the paper's corrected arc and two
# stretches of the generated 2000-GOTO program with tool-axis corners (or the paths named).
# Installs toppra into bench/toppra/.venv (PyPI) on first use.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
  "$here/.venv/bin/pip" install --quiet -r "$here/requirements.txt"
fi
status=0
for which in "${@:-paper hard:1 hard:7}"; do
  for w in $which; do "$here/.venv/bin/python" "$here/check.py" "$w" || status=1; done
done
exit $status
