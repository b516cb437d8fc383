#!/usr/bin/env bash
# What merging the joint program's blocks does to the tool tip, per reference file and merge
# tolerance: plan's own report (standard error says when it merged less than asked) beside an
# independent recomputation (merge_deviation.py, forward kinematics by `trimule fk`).
# Usage: bench/program_blocks/run.sh [TRIMULE] (default target/debug/trimule); needs NumPy.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
trimule="${1:-$here/../../target/debug/trimule}"
data="$here/../../../shared/data"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for file in nx-ust_a.cls goto-pathdata2.txt goto-tool_path_data3.txt; do
  for tolerance in 0.001 0.0001; do
    "$trimule" -q plan "$data/$file" --program-tolerance "$tolerance" \
      --trajectory "$tmp/t.csv" --program "$tmp/p.ngc" > /dev/null 2> "$tmp/err" || true
    echo "$file, --program-tolerance $tolerance: $(grep -o 'merged within [0-9.e-]*' "$tmp/err" || echo 'merged as asked')"
    /usr/bin/python3 "$here/merge_deviation.py" "$trimule" "$tmp/t.csv" "$tmp/p.ngc"
  done
done
