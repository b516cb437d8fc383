#!/usr/bin/env bash
# check, fix and plan (text and JSON summaries, and fix's and plan's written files) of every
# CLSF/CSV fixture, every file of ../shared/data and generated CLSF files, by two builds, compared
# byte for byte: a speed change must not change a single output.
#   bench/fix/compare.sh OLD_TRIMULE NEW_TRIMULE [EXTRA_FILES...]
set -uo pipefail
old="$(realpath "$1")"; new="$(realpath "$2")"; shift 2
cd "$(dirname "$0")/../.."
dir="$(mktemp -d)"; trap 'rm -rf "$dir"' EXIT
files=(crates/trimule/tests/fixtures/*/*.cls crates/trimule/tests/fixtures/*/*.csv ../shared/data/*.cls ../shared/data/*.clsf ../shared/data/*.txt "$@")
paper="--workpiece-rotation=-1,0,0,0,1,0,0,0,-1 --workpiece-offset=0,0,1350"
same=0; differ=0
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  f="$(realpath "$f")"
  for place in auto paper; do
    opts=""; [ "$place" = paper ] && opts="$paper"
    for cmd in check fix plan; do
      for fmt in text json; do
        for b in old new; do
          bin="${!b}"; o="$dir/$b"; rm -rf "$o"; mkdir -p "$o"
          case $cmd in
            check) args=(check "$f" --format "$fmt") ;;
            fix) args=(fix "$f" --format "$fmt" -o "$o/out") ;;
            plan) args=(plan "$f" --format "$fmt" --program "$o/prog" --trajectory "$o/traj.csv") ;;
          esac
          # shellcheck disable=SC2086
          (cd "$o" && timeout 300 "$bin" -q "${args[@]}" $opts >stdout 2>stderr; echo "exit $?" >>stdout)
          sed -i "s#$o#OUT#g" "$o/stdout" "$o/stderr"
        done
        if diff -r "$dir/old" "$dir/new" >/dev/null; then same=$((same + 1)); else
          differ=$((differ + 1)); echo "DIFFER: $cmd $fmt $place $f"; diff -r "$dir/old" "$dir/new" | head -5; fi
      done
    done
  done
done
echo "$same identical, $differ different"
