#!/usr/bin/env bash
# Whole-command timings of `trimule check`, `fix` and `plan` on generated CLSF files of 1e4,
# 1e5 and 1e6 GOTOs (the generator's passes cross the singular axis in the paper's placement),
# with peak memory: the scaling from 1e4 to 1e6 shows nothing is quadratic.
#   bench/pipeline.sh [COUNTS...]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --release -p trimule-cli -p trimule --example generate_clsf
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
placement=(--workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1350)
printf '%-8s %-6s %10s %12s %12s\n' gotos command seconds "us/GOTO" "peak MiB"
for n in "${@:-10000 100000 1000000}"; do
  for count in $n; do
    target/release/examples/generate_clsf "$count" "$dir/in.cls"
    for cmd in check fix plan; do
      case $cmd in
        check) args=(check "$dir/in.cls") ;;
        fix) args=(fix "$dir/in.cls" -o "$dir/out.cls") ;;
        plan) args=(plan "$dir/in.cls" --program "$dir/out.nc") ;;
      esac
      /usr/bin/time -f "%e %M" -o "$dir/time" target/release/trimule --quiet "${args[@]}" "${placement[@]}" >/dev/null || true
      read -r seconds kb < <(tail -n 1 "$dir/time")
      awk -v n="$count" -v c="$cmd" -v s="$seconds" -v kb="$kb" \
        'BEGIN { printf "%-8d %-6s %10.2f %12.2f %12.0f\n", n, c, s, 1e6 * s / n, kb / 1024 }'
    done
  done
done
