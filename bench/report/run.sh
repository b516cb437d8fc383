#!/usr/bin/env bash
# Issue 31's figures for the report of the generated 20,000-GOTO hard program: the CPU and wall
# time of `trimule report` against `trimule check` of the same file, in turn in the same run
# (farm-bench's pairs when it is installed, else /usr/bin/time), the page's size, and the time
# headless Chromium takes to draw it (draw_time.py).
#   bench/report/run.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs="${1:-3}"
cargo build --quiet --release -p trimule-cli -p trimule --example hard_program
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
target/release/examples/hard_program 20000 450 3 4 "$dir/hard.cls" >/dev/null
placement=(--workpiece-rotation=-1,0,0,0,1,0,0,0,-1 --workpiece-offset=0,0,1350)
report=(target/release/trimule --quiet report "$dir/hard.cls" "${placement[@]}" -o "$dir/hard.html")
# check exits 3 on the program's singular domains: its status is not the figure.
check="sh -c 'target/release/trimule --quiet check $dir/hard.cls ${placement[*]} >/dev/null; exit 0'"
if command -v farm-bench >/dev/null; then
  farm-bench -n "$runs" --timeout 3600 --vs "$check" -- "${report[@]}"
else
  for k in $(seq "$runs"); do
    /usr/bin/time -f "check  %e s wall %U s user %S s sys" sh -c "$check" 2>&1 | tail -n 1
    /usr/bin/time -f "report %e s wall %U s user %S s sys" "${report[@]}" 2>&1 | tail -n 1
  done
fi
"${report[@]}"
python3 bench/report/draw_time.py "$dir/hard.html" "$runs"
