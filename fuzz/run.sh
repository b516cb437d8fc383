#!/usr/bin/env bash
# Coverage-guided fuzzing of the CLSF parser and writer, the CSV readers and the CAM settings on
# a stable toolchain: cargo-fuzz's libFuzzer build with RUSTC_BOOTSTRAP=1 (the sanitizer
# coverage flags cargo-fuzz passes are nightly-only) and --sanitizer none (no AddressSanitizer,
# which needs nightly's -Zsanitizer: the code under test is safe Rust, whose bounds and
# overflow checks, on in the -O --debug-assertions build, turn a memory error into a panic).
#
#   fuzz/run.sh TARGET SECONDS [RUNS [LIBFUZZER_FLAGS...]]   # TARGET: clsf, csv or settings
#
# The long runs (10^7 executions) cap the inputs' length: fuzz/run.sh clsf 7200 10000000
# -max_len=2048 and fuzz/run.sh settings 7200 10000000 -max_len=1024. A CLSF record is a line
# and a settings input 64 bytes and at most 64 points, so longer inputs add no new code to
# reach but cost each execution their length (the seeds go to 12.5 KB).
#
# The corpus (fuzz/corpus/TARGET, not committed) is seeded from the test fixtures; a crash is
# written to fuzz/artifacts/TARGET/ and fails the run. Needs cargo-fuzz (cargo install
# cargo-fuzz --locked) and a C++ compiler (libFuzzer is built from its source).
set -euo pipefail
cd "$(dirname "$0")"
target=$1 seconds=$2 runs=${3:-0}
fixtures=../crates/trimule/tests/fixtures
corpus=corpus/$target
mkdir -p "$corpus" "artifacts/$target"
case $target in
  clsf) find "$fixtures" -type f \( -name '*.cls' -o -name '*.clsf' -o -name '*.apt*' -o -name '*.cl' -o -name '*.ncl' -o -name '*.txt' \) -size -64k -exec cp -n {} "$corpus/" \; ;;
  csv) find "$fixtures" -type f -name '*.csv' -size -64k -exec cp -n {} "$corpus/" \;
       printf 'x,y,z,wx,wy,wz\n0,10,1350,0,0,1\n' >"$corpus/poses.csv"
       printf 'q1,q2,q3,theta4,theta5\n700,700,700,0,0.5\n' >"$corpus/joints.csv" ;;
  settings) # 64 bytes of settings, then a short CSV tool path.
       for k in 1 2 3; do
         { head -c 64 /dev/urandom; printf 'x,y,z,i,j,k\n0,0,0,0,0.1,1\n%d,0,0,0,0.2,1\n%d,5,0,0,0,1\n' "$k" "$((k * 3))"; } >"$corpus/seed$k"
       done ;;
  *) echo "unknown target $target" >&2; exit 2 ;;
esac
flags=(-max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="artifacts/$target/")
[ "$runs" -gt 0 ] && flags+=(-runs="$runs")
flags+=("${@:4}")
RUSTC_BOOTSTRAP=1 cargo fuzz run --sanitizer none -O --debug-assertions "$target" "$corpus" -- "${flags[@]}"
