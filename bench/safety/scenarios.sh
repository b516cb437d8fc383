#!/usr/bin/env bash
# Issue 14's adversarial scenarios against the built binary: exit status, wall time, peak
# memory (/usr/bin/time -v) and what was left on disk, one markdown row each.
#
#   bench/safety/scenarios.sh [BINARY] > table.md
#
# BINARY defaults to target/debug/trimule of the worktree (the dev profile is optimised).
# Needs root for the tmpfs scenario (skipped otherwise, with a row that says so).
set -u
WT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${1:-$WT/target/debug/trimule}
FIX=$WT/crates/trimule/tests/fixtures/clsf
ARC=$FIX/paper_arc.cls
P=(--workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1350)
D=$(mktemp -d /tmp/issue14-scen.XXXXXX)
trap 'umount "$D/full" 2>/dev/null; rm -rf "$D"' EXIT

echo "| scenario | command (abridged) | exit | time s | peak MiB | result |"
echo "|---|---|---|---|---|---|"

# run NAME SHORT LIMIT_S -- command...: one row; stdout/stderr kept in $D/NAME.{out,err}.
run() {
  local name=$1 short=$2 limit=$3; shift 4
  /usr/bin/time -v -o "$D/$name.time" timeout "$limit" "$@" >"$D/$name.out" 2>"$D/$name.err"
  local code=$?
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$D/$name.time")
  rss=$(awk -F': ' '/Maximum resident set size/{printf "%.0f", $2/1024}' "$D/$name.time")
  # m:ss.ss -> seconds
  wall=$(echo "$wall" | awk -F: '{ if (NF==3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
  LAST_CODE=$code
  ROW="| $name | \`$short\` | $code | $wall | $rss |"
}
# The first line of a file, for the result column (pipes escaped).
first() { head -c 300 "$1" | head -n "${2:-1}" | tr '\n' ' ' | sed 's/|/\\|/g'; }

# --- data safety ---------------------------------------------------------------------------
cp "$ARC" "$D/x.cls"
run fix_in_place "fix x.cls -o x.cls" 30 -- "$BIN" -q fix "$D/x.cls" "${P[@]}" -o "$D/x.cls"
echo "$ROW $(grep -c . "$D/x.cls") lines, ends with $(tail -n1 "$D/x.cls") |"

# Full disk: a 64 KiB tmpfs holding a 44 KiB file; the staged copy cannot fit beside it.
mkdir -p "$D/full"
if mount -t tmpfs -o size=64k tmpfs "$D/full" 2>/dev/null; then
  for _ in $(seq 7); do cat "$ARC"; done >"$D/full/x.cls"
  before=$(sha256sum <"$D/full/x.cls")
  run full_disk "fix x.cls -o x.cls (64 KiB tmpfs)" 30 -- "$BIN" -q fix "$D/full/x.cls" "${P[@]}" -o "$D/full/x.cls"
  after=$(sha256sum <"$D/full/x.cls")
  same=$([ "$before" = "$after" ] && echo "input unchanged" || echo "INPUT CHANGED")
  echo "$ROW $same; left: $(ls -A "$D/full" | tr '\n' ' '); $(first "$D/full_disk.err") |"
  umount "$D/full"
else
  echo "| full_disk | (no tmpfs: not root) | - | - | - | skipped |"
fi

# kill -9 at several moments of fix X -o X on a large file (1.25 MB, about 3 s with its
# fsync): X is the old file or the new one, never a mix or a truncation.
for _ in $(seq 200); do cat "$ARC"; done >"$D/big.cls"
"$BIN" -q fix "$D/big.cls" "${P[@]}" -o "$D/big-fixed.cls" >/dev/null 2>&1
old=$(sha256sum <"$D/big.cls"); new=$(sha256sum <"$D/big-fixed.cls")
results=""
for delay in 0.05 0.2 0.5 1.0 1.5 2.0 2.5 3.0 4.0 6.0; do
  cp "$D/big.cls" "$D/k.cls"
  "$BIN" -q fix "$D/k.cls" "${P[@]}" -o "$D/k.cls" >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  h=$(sha256sum <"$D/k.cls")
  if [ "$h" = "$old" ]; then results+="$delay s: old; "
  elif [ "$h" = "$new" ]; then results+="$delay s: new; "
  else results+="$delay s: CORRUPT; "; fi
done
echo "| kill_9_during_fix | \`fix big.cls -o big.cls; kill -9\` (10 delays) | - | - | - | $results temp files left: $(ls -A "$D" | grep -c '^\.k\.cls\..*\.tmp$') |"

# kill -9 during plan --trajectory T --program N (50 copies of the arc): the pair is both old
# or both new (the renames follow each other; a kill between them is a window of microseconds).
for _ in $(seq 50); do cat "$ARC"; done >"$D/mid.cls"
start=$(date +%s.%N)
"$BIN" -q plan "$D/mid.cls" "${P[@]}" --trajectory "$D/new.csv" --program "$D/new.nc" >/dev/null 2>&1
took=$(echo "$(date +%s.%N) - $start" | bc)
results=""
for f in 0.1 0.3 0.5 0.7 0.8 0.9 0.95 1.0 1.1 1.5; do
  echo old >"$D/pt.csv"; echo old >"$D/pp.nc"
  "$BIN" -q plan "$D/mid.cls" "${P[@]}" --trajectory "$D/pt.csv" --program "$D/pp.nc" >/dev/null 2>&1 &
  pid=$!
  sleep "$(echo "$took * $f" | bc)"; kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  t=$(cmp -s "$D/pt.csv" "$D/new.csv" && echo new || { [ "$(cat "$D/pt.csv")" = old ] && echo old || echo CORRUPT; })
  n=$(cmp -s "$D/pp.nc" "$D/new.nc" && echo new || { [ "$(cat "$D/pp.nc")" = old ] && echo old || echo CORRUPT; })
  results+="$f: $t/$n; "
done
printf '| kill_9_during_plan | `plan mid.cls --trajectory --program; kill -9 at a fraction of its %.1f s` | - | - | - | %s |\n' "$took" "$results"

echo "stale" >"$D/t.csv"
run unwritable_program "plan --trajectory t.csv --program missing/p.nc" 60 -- "$BIN" -q plan "$ARC" "${P[@]}" --trajectory "$D/t.csv" --program "$D/missing/p.nc"
echo "$ROW t.csv: $(cat "$D/t.csv"); $(first "$D/unwritable_program.err") |"

# --- unsafe output reported as fine --------------------------------------------------------
rm -f "$D/s.csv" "$D/s.nc"
run plan_beyond_stroke "plan (part 1950 mm away) --trajectory --program" 60 -- "$BIN" -q plan "$ARC" --workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1950 --trajectory "$D/s.csv" --program "$D/s.nc"
echo "$ROW files: $(ls "$D"/s.* 2>/dev/null | wc -l); $(first "$D/plan_beyond_stroke.err") |"

run period_1e9 "plan --period 1e9" 30 -- "$BIN" -q plan "$ARC" "${P[@]}" --period 1e9 --program "$D/p.nc"
echo "$ROW $(first "$D/period_1e9.err") |"

printf 'x,y,z,wx,wy,wz\n0,10,1350,1,1,1\n0,10,1350,1e155,1e155,1e155\n0,10,1350,1e-300,1e-300,1e-300\n' >"$D/axes.csv"
run ik_axes_1e155 "ik: axes (1,1,1), 1e155 x3, 1e-300 x3" 30 -- "$BIN" ik "$D/axes.csv"
rows=$(tail -n +2 "$D/ik_axes_1e155.out" | sort -u | wc -l)
echo "$ROW $rows distinct row(s) of joints for the three axes |"

printf 'x,y,z,i,j,k\n0,0,0,0,0,1e308\n1,0,0,0,0,1\n' >"$D/axis1e308.csv"
run clsf_axis_1e308 "check (CSV axis 0,0,1e308)" 30 -- "$BIN" -q check "$D/axis1e308.csv"
echo "$ROW $(first "$D/clsf_axis_1e308.err") |"

printf 'q1,q2,q3,theta4,theta5\n5000,5000,5000,0,0.5\n' >"$D/legs.csv"
run fk_5000_legs "fk 5000,5000,5000" 30 -- "$BIN" fk "$D/legs.csv"
echo "$ROW $(first "$D/fk_5000_legs.err") |"

for eps in 10 1e-300 0.5 1e-6; do
  run "check_eps_$eps" "check --eps-threshold $eps" 30 -- "$BIN" -q check "$ARC" "${P[@]}" --eps-threshold "$eps"
  echo "$ROW $(first "$D/check_eps_$eps.err") $(first "$D/check_eps_$eps.out") |" | cut -c1-400
done
run fix_eps_1e-300 "fix --eps-threshold 1e-300" 30 -- "$BIN" -q fix "$ARC" "${P[@]}" --eps-threshold 1e-300 -o "$D/e.cls"
echo "$ROW $(first "$D/fix_eps_1e-300.err") |"

# --- unbounded work ------------------------------------------------------------------------
sed 's/FEDRAT\/MMPM,1200.0000/FEDRAT\/MMPM,0.06/' "$ARC" >"$D/slow.cls"
run fedrat_0.06_check "check (FEDRAT/MMPM,0.06)" 60 -- "$BIN" -q check "$D/slow.cls" "${P[@]}"
echo "$ROW $(first "$D/fedrat_0.06_check.err") |" | cut -c1-500
run fedrat_0.06_plan "plan (FEDRAT/MMPM,0.06)" 60 -- "$BIN" -q plan "$D/slow.cls" "${P[@]}" --program "$D/slow.nc"
echo "$ROW nc written: $([ -e "$D/slow.nc" ] && echo yes || echo no) |"

run paper_samples_1e8 "paper --samples 100000000" 30 -- "$BIN" -q paper --samples 100000000
echo "$ROW $(first "$D/paper_samples_1e8.err") |"
run paper_accel_1e-9 "paper --accel 1e-9" 30 -- "$BIN" -q paper --accel 1e-9
echo "$ROW $(first "$D/paper_accel_1e-9.err") |"

printf 'x,y,z,i,j,k\n0,0,0,0,0,1\n1e308,0,0,0,0,1\n2,0,0,0,0,1\n' >"$D/far.csv"
run x_1e308_check "check (CSV point x = 1e308)" 60 -- "$BIN" -q check "$D/far.csv"
echo "$ROW $(first "$D/x_1e308_check.out") $(first "$D/x_1e308_check.err") |" | cut -c1-500
run x_1e308_plan "plan (CSV point x = 1e308)" 60 -- "$BIN" -q plan "$D/far.csv" --program "$D/far.nc"
echo "$ROW $(first "$D/x_1e308_plan.err") |" | cut -c1-500

for c in check fix plan; do
  out=(); [ "$c" = fix ] && out=(-o "$D/o20.cls"); [ "$c" = plan ] && out=(--program "$D/o20.nc")
  run "offset_1e20_$c" "$c --workpiece-offset 0,0,1e20" 60 -- "$BIN" -q "$c" "$ARC" --workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1e20 "${out[@]}"
  echo "$ROW $(first "$D/offset_1e20_$c.err") $(first "$D/offset_1e20_$c.out") |" | cut -c1-500
done

for opt in "--samples-per-mm 1e9" "--samples-per-span 1000000000" "--period 1e-6"; do
  n=$(echo "$opt" | tr -d ' -' | cut -c1-20)
  # shellcheck disable=SC2086
  run "opt_$n" "plan $opt" 30 -- "$BIN" -q plan "$ARC" "${P[@]}" $opt
  echo "$ROW $(first "$D/opt_$n.err") |"
done
run paper_sim_period "paper --sim-period 1e-7" 30 -- "$BIN" -q paper --sim-period 1e-7
echo "$ROW $(first "$D/paper_sim_period.err") |"
run threads_1e6 "--threads 1000000 check" 30 -- "$BIN" -q --threads 1000000 check "$ARC" "${P[@]}"
echo "$ROW $(first "$D/threads_1e6.err") |"

# 20,000 short moves: a rapid and three GOTOs each, 0.4 mm of cut.
{
  echo "TOOL PATH/SHORT,TOOL,EM10"; echo "FEDRAT/MMPM,1200.0000"
  awk 'BEGIN{for(k=0;k<20000;k++){x=k%100; y=int(k/100)*0.5;
    printf "RAPID\nGOTO/%.4f,%.4f,5.0000,0.0,0.1,0.9949874\n", x, y;
    for(d=0; d<=0.4; d+=0.2) printf "GOTO/%.4f,%.4f,0.0000,0.0,0.1,0.9949874\n", x+d, y}}'
  echo "END-OF-PATH"
} >"$D/short.cls"
run short_moves_20000 "plan (20,000 short moves, $(du -h "$D/short.cls" | cut -f1))" 600 -- "$BIN" -q plan "$D/short.cls" --program "$D/short.nc"
echo "$ROW $(tail -n1 "$D/short_moves_20000.out" | cut -c1-120) |"

{
  echo "TOOL PATH/SAME,TOOL,EM10"; echo "GOTO/1,0,0,0,0.1,0.9949874"
  awk 'BEGIN{for(k=0;k<1000000;k++) print "GOTO/0.0000,0.0000,0.0000,0.0000000,0.1000000,0.9949874"}'
  echo "END-OF-PATH"
} >"$D/same.cls"
run same_point_1e6 "check (10^6 identical points, $(du -h "$D/same.cls" | cut -f1))" 300 -- "$BIN" -q check "$D/same.cls"
echo "$ROW stdout $(wc -c <"$D/same_point_1e6.out") bytes, 'turns in place': $(grep -c 'turns in place' "$D/same_point_1e6.out") |"

# --- messages and input guards -------------------------------------------------------------
run dev_zero "check /dev/zero" 30 -- "$BIN" -q check /dev/zero
echo "$ROW $(first "$D/dev_zero.err") |"

"$BIN" ik "$D/axes.csv" >/dev/null 2>&1
for _ in $(seq 1000); do echo "0,10,1350,0,0,1"; done | sed '1i x,y,z,wx,wy,wz' >"$D/many.csv"
/usr/bin/time -v -o "$D/pipe.time" bash -c "'$BIN' ik '$D/many.csv' 2>'$D/pipe.err' | head -c 20 >/dev/null; echo \${PIPESTATUS[0]} >'$D/pipe.code'"
echo "| closed_pipe | \`ik many.csv \| head -c 20\` | $(cat "$D/pipe.code") | - | - | stderr: '$(first "$D/pipe.err")' |"

printf '\xef\xbb\xbfx,y,z,wx,wy,wz\n0,10,1350,0,0,1\n' >"$D/bom.csv"
run ik_bom "ik (UTF-8 BOM)" 30 -- "$BIN" ik "$D/bom.csv"
echo "$ROW joints: $(sed -n 2p "$D/ik_bom.out" | cut -c1-60) $(first "$D/ik_bom.err") |"

run rotation_det_minus_1 "check --workpiece-rotation 1,0,0,0,1,0,0,0,-1" 30 -- "$BIN" -q check "$ARC" --workpiece-rotation 1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1350
echo "$ROW $(first "$D/rotation_det_minus_1.err") |"
run rotation_scaled "check --workpiece-rotation 2,0,0,0,2,0,0,0,2" 30 -- "$BIN" -q check "$ARC" --workpiece-rotation 2,0,0,0,2,0,0,0,2 --workpiece-offset 0,0,1350
echo "$ROW $(first "$D/rotation_scaled.err") |"
run offset_inf "check --workpiece-offset 0,0,inf" 30 -- "$BIN" -q check "$ARC" --workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,inf
echo "$ROW $(first "$D/offset_inf.err") |"

# A domain the correction may not clear: files written and marked, exit 3 (issue 12).
run plan_domain_left "plan --max-rotation 5e-4 --program" 60 -- "$BIN" -q plan "$ARC" "${P[@]}" --max-rotation 5e-4 --program "$D/left.nc"
echo "$ROW nc: $(grep -c INCOMPLETE "$D/left.nc" 2>/dev/null) INCOMPLETE line(s); $(first "$D/plan_domain_left.err") |"
run plan_clean "plan --program --trajectory" 60 -- "$BIN" -q plan "$ARC" "${P[@]}" --program "$D/ok.nc" --trajectory "$D/ok.csv"
echo "$ROW $(grep -c '^N' "$D/ok.nc") blocks; $(tail -n1 "$D/plan_clean.out" | cut -c1-100) |"
