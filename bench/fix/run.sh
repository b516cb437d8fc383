#!/usr/bin/env bash
# `trimule fix` of this tree against another build of it (say main's), side by side in one
# run, on generated CLSF files of 1e4, 1e5 and 1e6 GOTOs (the generator's passes cross the
# singular axis in the paper's placement): CPU (user + system), wall and peak memory of each
# by /usr/bin/time, the two builds run in turn (A B A B ...) so that a drift of the machine's
# speed falls on both; the medians of RUNS (default 7) pairs and the median of the pairs'
# CPU ratios; and the two outputs compared byte for byte.
#   bench/fix/run.sh BASELINE_BINARY [COUNTS...]     (RUNS=11 bench/fix/run.sh ... for more)
# e.g. git worktree add /tmp/main main && cargo build --release --manifest-path /tmp/main/Cargo.toml -p trimule-cli
#      bench/fix/run.sh /tmp/main/target/release/trimule
set -euo pipefail
baseline="$(realpath "$1")"
shift
runs="${RUNS:-7}"
cd "$(dirname "$0")/../.."
cargo build --quiet --release -p trimule-cli -p trimule --bin trimule --example generate_clsf
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
cp target/release/trimule "$dir/trimule"
placement=(--workpiece-rotation=-1,0,0,0,1,0,0,0,-1 --workpiece-offset=0,0,1350)
# One run of build $1 on $2 GOTOs, its figures appended to $dir/$3.
timed() {
  /usr/bin/time -f "%U %S %e %M" -o "$dir/time" "$1" -q fix "$dir/in$2.cls" "${placement[@]}" \
    -o "$dir/$3$2.cls" >/dev/null 2>&1 || true
  tail -n 1 "$dir/time" >>"$dir/$3"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
printf '%-8s %-5s %8s %8s %9s %8s\n' gotos build "cpu s" "wall s" "peak MiB" "A/B cpu"
for count in "${@:-10000 100000 1000000}"; do
  for n in $count; do
    target/release/examples/generate_clsf "$n" "$dir/in$n.cls"
    rm -f "$dir/a" "$dir/b"
    timed "$dir/trimule" "$n" a && timed "$baseline" "$n" b && rm -f "$dir/a" "$dir/b" # warm-up
    for _ in $(seq "$runs"); do
      timed "$dir/trimule" "$n" a
      timed "$baseline" "$n" b
    done
    ratio="$(paste "$dir/a" "$dir/b" | awk '{ print ($1 + $2) / ($5 + $6) }' | median)"
    for build in a b; do
      cpu="$(awk '{ print $1 + $2 }' "$dir/$build" | median)"
      wall="$(awk '{ print $3 }' "$dir/$build" | median)"
      peak="$(awk '{ print $4 / 1024 }' "$dir/$build" | median)"
      label=A; [ "$build" = b ] && label=B
      printf '%-8d %-5s %8.3f %8.3f %9.1f %8s\n' "$n" "$label" "$cpu" "$wall" "$peak" \
        "$([ "$build" = a ] && printf '%.3f' "$ratio" || echo)"
    done
    if cmp -s "$dir/a$n.cls" "$dir/b$n.cls"; then
      echo "outputs byte-identical ($(wc -c <"$dir/a$n.cls") bytes)"
    else
      echo "outputs DIFFER: $(cmp "$dir/a$n.cls" "$dir/b$n.cls" | sed "s#$dir/##g")"
    fi
  done
done
echo "A = this tree, B = $baseline; medians of $runs runs each"
