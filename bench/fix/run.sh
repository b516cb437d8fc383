#!/usr/bin/env bash
# `trimule fix` of this tree against another build of it (say main's), side by side in one
# run, on generated CLSF files of 1e4, 1e5 and 1e6 GOTOs (the generator's passes cross the
# singular axis in the paper's placement): CPU, wall and peak memory by farm-bench (A/B
# ratios pair by pair), and the two outputs compared byte for byte.
#   bench/fix/run.sh BASELINE_BINARY [COUNTS...]
# e.g. git worktree add /tmp/main main && cargo build --release --manifest-path /tmp/main/Cargo.toml -p trimule-cli
#      bench/fix/run.sh /tmp/main/target/release/trimule
set -euo pipefail
baseline="$(realpath "$1")"
shift
cd "$(dirname "$0")/../.."
cargo build --quiet --release -p trimule-cli -p trimule --bin trimule --example generate_clsf
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
cp target/release/trimule "$dir/trimule"
placement="--workpiece-rotation=-1,0,0,0,1,0,0,0,-1 --workpiece-offset=0,0,1350"
for count in "${@:-10000 100000 1000000}"; do
  for n in $count; do
    target/release/examples/generate_clsf "$n" "$dir/in$n.cls"
    echo "== fix of $n GOTOs: A = this tree, B = $baseline"
    # shellcheck disable=SC2086
    farm-bench -n 5 --timeout 600 \
      --vs "$baseline -q fix $dir/in$n.cls $placement -o $dir/b$n.cls" \
      -- "$dir/trimule" -q fix "$dir/in$n.cls" $placement -o "$dir/a$n.cls"
    cmp "$dir/a$n.cls" "$dir/b$n.cls" && echo "outputs byte-identical ($(wc -c <"$dir/a$n.cls") bytes)"
  done
done
