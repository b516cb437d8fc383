#!/usr/bin/env bash
# Issue 14's and issue 28's adversarial scenarios against the built binary: exit status, wall
# time, peak memory (/usr/bin/time -v) and what was left on disk, one markdown row each.
#
#   bench/safety/scenarios.sh [BINARY] > table.md
#   SCENARIOS=edges bench/safety/scenarios.sh [BINARY]   # issue 28's alone (what CI runs)
#
# BINARY defaults to target/debug/trimule of the worktree (the dev profile is optimised).
# Needs root for the tmpfs scenario and the devices (skipped otherwise, with a row that says
# so); devices are made in a private mount namespace (unshare -m, a tmpfs over /dev), so that
# nothing of the machine's /dev can be replaced. Issue 28's rows end in PASS or FAIL, and the
# script exits 1 when one FAILs.
set -u
WT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=$(realpath "${1:-$WT/target/debug/trimule}")
FIX=$WT/crates/trimule/tests/fixtures/clsf
ARC=$FIX/paper_arc.cls
P=(--workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1350)
D=$(mktemp -d /tmp/issue14-scen.XXXXXX)
trap 'umount "$D/full" 2>/dev/null; rm -rf "$D"' EXIT

echo "| scenario | command (abridged) | exit | time s | peak MiB | result |"
echo "|---|---|---|---|---|---|"
FAILED=0

# run NAME SHORT LIMIT_S -- command...: one row; stdout/stderr kept in $D/NAME.{out,err}.
run() {
  local name=$1 short=${2//|/\\|} limit=$3; shift 4
  /usr/bin/time -v -o "$D/$name.time" timeout "$limit" "$@" >"$D/$name.out" 2>"$D/$name.err"
  local code=$?
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/{print $2}' "$D/$name.time")
  rss=$(awk -F': ' '/Maximum resident set size/{printf "%.0f", $2/1024}' "$D/$name.time")
  # m:ss.ss -> seconds
  wall=$(echo "$wall" | awk -F: '{ if (NF==3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
  LAST_CODE=$code LAST_WALL=$wall
  ROW="| $name | \`$short\` | $code | $wall | $rss |"
}
# The first line of a file, for the result column (pipes escaped).
first() { head -c 300 "$1" | head -n "${2:-1}" | tr '\n' ' ' | sed 's/|/\\|/g'; }

if [ "${SCENARIOS:-all}" != edges ]; then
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
fi

# --- issue 28: nothing broken at the edges ------------------------------------------------
# verdict NAME OK DETAIL: a checked row (OK is a shell test, run by eval).
verdict() {
  local name=$1 ok=$2 detail=$3
  if eval "$ok"; then echo "$ROW $detail; PASS |"; else echo "$ROW $detail; FAIL |"; FAILED=1; fi
}
E=$D/edges; mkdir -p "$E"
cp "$ARC" "$E/x.cls"

# Devices, FIFOs and /dev/stdout as outputs, in a private mount namespace with a tmpfs /dev
# of its own: written in place, never replaced.
if [ "$(id -u)" = 0 ] && unshare -m true 2>/dev/null; then
  cat >"$E/devices.sh" <<EOS
set -u
mount -t tmpfs tmpfs /dev && mknod -m 666 /dev/null c 1 3 && mknod -m 666 /dev/full c 1 7 || exit 9
ln -s /proc/self/fd /dev/fd; ln -s /proc/self/fd/1 /dev/stdout; ln -s /proc/self/fd/2 /dev/stderr
"$BIN" -q fix "$E/x.cls" ${P[*]} -o /dev/null >/dev/null 2>&1; a=\$?
"$BIN" -q plan "$E/x.cls" ${P[*]} --program /dev/null --trajectory /dev/null >/dev/null 2>&1; b=\$?
bytes=\$("$BIN" -q fix "$E/x.cls" ${P[*]} -o /dev/stdout 2>/dev/null | grep -c END-OF-PATH)
mkfifo /dev/fifo; (cat /dev/fifo >"$E/fifo.out" &); "$BIN" -q fix "$E/x.cls" ${P[*]} -o /dev/fifo >/dev/null 2>&1; c=\$?
sleep 0.3
echo "\$a \$b \$c \$bytes \$(stat -c %F /dev/null | tr ' ' _) \$(stat -c %F /dev/stdout | tr ' ' _) \$(stat -c %F /dev/fifo | tr ' ' _) \$(grep -c END-OF-PATH "$E/fifo.out")"
EOS
  run devices_in_place "fix/plan -o /dev/null, /dev/stdout (a pipe), a FIFO (private /dev)" 120 -- unshare -m bash "$E/devices.sh"
  read -r a b c piped null stdout fifo fifoout <"$D/devices_in_place.out"
  verdict devices "[ \"$a $b $c $piped $null $stdout $fifo $fifoout\" = '0 0 0 1 character_special_file symbolic_link fifo 1' ]" \
    "exits $a $b $c; END-OF-PATH through the pipe: $piped, the FIFO: $fifoout; /dev/null $null, /dev/stdout $stdout, FIFO $fifo"
else
  echo "| devices_in_place | (not root, or no unshare) | - | - | - | skipped |"
fi

# Standard output by name: -, for plan and report as for fix.
run dash_outputs "plan --program - ; --trajectory - ; report -o -" 120 -- bash -c "cd '$E' && '$BIN' -q plan x.cls ${P[*]} --program - 2>/dev/null | head -c 2 && '$BIN' -q plan x.cls ${P[*]} --trajectory - 2>/dev/null | head -c 2 && '$BIN' -q report x.cls ${P[*]} -o - 2>/dev/null | head -c 9"
verdict dash "[ \"\$(cat '$D/dash_outputs.out')\" = '%
t,<!DOCTYPE' ] && [ ! -e '$E/-' ]" "stdout '$(first "$D/dash_outputs.out" 2)', no file named -"

# Outputs that name inputs or each other: refused before any work.
"$BIN" config init "$E/r.toml" >/dev/null 2>&1
ln -f "$E/x.cls" "$E/hard.cls"
before=$(sha256sum <"$E/x.cls")
codes=""
for args in "plan x.cls --program x.cls" "plan x.cls --trajectory hard.cls" "report x.cls -o x.cls" \
            "--robot r.toml plan x.cls --trajectory r.toml" "plan x.cls --program o --trajectory o"; do
  # shellcheck disable=SC2086
  (cd "$E" && "$BIN" -q $args ${P[*]} >/dev/null 2>>"$E/clash.err"); codes+="$? "
done
run clashes "plan x --program x; --trajectory (hard link of x); report x -o x; --robot r --trajectory r; --program o --trajectory o" 10 -- true
verdict clashes "[ '$codes' = '1 1 1 1 1 ' ] && [ \"\$(sha256sum <'$E/x.cls')\" = '$before' ] && [ ! -e '$E/o' ] && grep -q trimule '$E/r.toml'" \
  "exits $codes; x.cls and r.toml unchanged; $(grep -c 'name' "$E/clash.err") refusals naming both"
(cd "$E" && "$BIN" -q fix x.cls ${P[*]} -o x.cls >/dev/null 2>&1); fixed=$?
run fix_rewrites_its_input "fix x.cls -o x.cls" 10 -- true
verdict fix_x_x "[ $fixed = 0 ] && grep -q 'trimule placement' '$E/x.cls'" "exit $fixed, the input rewritten"
cp "$ARC" "$E/x.cls"

# Standard error full or closed: the exit status the work earned, never 101.
run stderr_full "fix ... -o out 2>/dev/full" 30 -- bash -c "'$BIN' fix '$ARC' ${P[*]} -o '$E/full.cls' >/dev/null 2>/dev/full"
verdict stderr_full "[ $LAST_CODE = 0 ] && grep -q END-OF-PATH '$E/full.cls'" "output written"
run stderr_closed_pipe "(sleep 0.3; exec plan ...) 2>&1 | true" 60 -- bash -c "( sleep 0.3; exec '$BIN' plan '$ARC' ${P[*]} --program '$E/pp.nc' ) 2>&1 | true; exit \${PIPESTATUS[0]}"
verdict stderr_pipe "[ $LAST_CODE = 0 ]" "plan's status kept"
run stderr_error_pipe "check nonexistent.cls 2>&1 | true" 30 -- bash -c "'$BIN' check '$E/nonexistent.cls' 2>&1 | true; exit \${PIPESTATUS[0]}"
verdict stderr_error "[ $LAST_CODE = 1 ]" "the error's status kept"
run stderr_closed "fix ... 2>&-" 30 -- bash -c "'$BIN' fix '$ARC' ${P[*]} -o '$E/closed.cls' >/dev/null 2>&-"
verdict stderr_closed "[ $LAST_CODE = 0 ]" "output written"

# The same bytes for any --threads: 400 moves of 10 GOTOs, corners and a turning axis.
awk 'BEGIN{print "TOOL PATH/GEN,TOOL,EM10"; print "FEDRAT/MMPM,1200.0000";
  for(m=0;m<400;m++){print "RAPID"; for(k=0;k<10;k++){x=(k*3.0)%40; y=m*0.5; z=(k?0:5); a=0.1+0.05*sin(m+k);
  printf "GOTO/%.4f,%.4f,%.4f,0.0,%.7f,%.7f\n", x, y, z, sin(a), cos(a)}} print "END-OF-PATH"}' >"$E/gen.cls"
for t in 1 2 3; do
  run "threads_$t" "--threads $t plan gen.cls (400 moves) --program --trajectory" 300 -- "$BIN" -q --threads "$t" plan "$E/gen.cls" --program "$E/g$t.nc" --trajectory "$E/g$t.csv"
  sed "s/g$t\./g./g" "$D/threads_$t.out" >"$E/g$t.summary"
  echo "$ROW $(wc -l <"$E/g$t.nc") program lines |"
done
run threads_compared "cmp outputs of --threads 1, 2, 3" 10 -- true
verdict threads "cmp -s '$E/g1.nc' '$E/g2.nc' && cmp -s '$E/g1.nc' '$E/g3.nc' && cmp -s '$E/g1.csv' '$E/g3.csv' && cmp -s '$E/g1.summary' '$E/g3.summary'" "programs, trajectories and summaries byte-identical"

# Kills in the last step: SIGTERM, SIGINT and SIGKILL near the end of a plan that writes
# about 40 MB; the targets are old or new, and nothing (SIGKILL: nothing named) is left.
for _ in $(seq 2); do cat "$E/gen.cls"; done >"$E/mid.cls"
start=$(date +%s.%N)
"$BIN" -q plan "$E/mid.cls" --program "$E/new.nc" --trajectory "$E/new.csv" >/dev/null 2>&1
took=$(echo "$(date +%s.%N) - $start" | bc)
results=""; left=0
for sig in TERM INT KILL; do
  for f in 0.93 0.99; do
    echo old >"$E/kt.csv"; echo old >"$E/kp.nc"
    "$BIN" -q plan "$E/mid.cls" --program "$E/kp.nc" --trajectory "$E/kt.csv" >/dev/null 2>&1 &
    pid=$!
    sleep "$(echo "$took * $f" | bc)"; kill -"$sig" "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
    t=$(cmp -s "$E/kt.csv" "$E/new.csv" && echo new || { [ "$(cat "$E/kt.csv")" = old ] && echo old || echo CORRUPT; })
    n=$(cmp -s "$E/kp.nc" "$E/new.nc" && echo new || { [ "$(cat "$E/kp.nc")" = old ] && echo old || echo CORRUPT; })
    results+="$sig@$f:$t/$n "
    left=$((left + $(ls -A "$E" | grep -c '\.tmp$')))
  done
done
ROW="| kills_in_the_last_step | \`plan mid.cls; kill -TERM/-INT/-KILL at 0.9-1.0 of its $(printf %.1f "$took") s\` | - | - | - |"
verdict kills "[ $left = 0 ] && ! echo '$results' | grep -q CORRUPT && ! echo '$results' | grep -q 'new/old\|old/new'" "$results; temporary files left: $left"

# Long NURBS: one curve of 10^5 knots (3.8 MB) checked in linear time.
python3 - "$E/nurbs.cls" <<'EOPY'
import math, sys
m = 100000
with open(sys.argv[1], "w") as f:
    f.write("TOOL PATH/N,TOOL,EM10\nFEDRAT/MMPM,1200\nGOTO/0,0,0,0,0,1\nNURBS/\nKNOT/")
    ks = [f"{(k + 1) / m:.7f}" for k in range(m)]
    f.write(",$\n".join(",".join(ks[i:i + 6]) for i in range(0, m, 6)) + "\n")
    for k in range(m + 2):
        f.write(f"CNTRL/{0.002 * (k + 1):.4f},{0.5 * math.sin(k * 0.1):.4f},0\n")
    f.write("END-OF-PATH\n")
EOPY
run nurbs_1e5_knots "check (one NURBS of 10^5 knots, $(du -h "$E/nurbs.cls" | cut -f1))" 120 -- "$BIN" -q check "$E/nurbs.cls"
# Bounded work, not a timing: exit 0 within the run's 120 s timeout (34 s on a loaded machine).
verdict nurbs "[ $LAST_CODE = 0 ]" "$(tail -n1 "$D/nurbs_1e5_knots.out" | cut -c1-40)"
# Work a cap bounds before it is taken (the fuzz targets' slowest inputs): a curve from a
# corrupt GOTO beyond any reach, a joint rapid and a schedule's check at 1 % of the limits
# and 0.1 ms under a cap of 20,000 samples.
printf 'FEDRAT/MMPM,600\nGOTO/8.9e27,0,0\nNURBS/\nKNOT/0.02\nCNTRL/28,-3,1\nCNTRL/34,-1,0.5\nCNTRL/38,0,0\nGOTO/38,0,0\nEND-OF-PATH\n' >"$E/far_curve.cls"
run far_curve "check (a NURBS from a GOTO at 8.9e27 mm)" 10 -- "$BIN" -q check "$E/far_curve.cls"
verdict far_curve "[ $LAST_CODE = 1 ] && grep -q 'line 3.*beyond any machine' '$D/far_curve.err'" "$(first "$D/far_curve.err" | cut -c1-100)"
SLOW=(--period 1e-4 --limit-fraction 0.01 --max-samples 20000)
printf 'x,y,z,i,j,k\n3,0,0,0,0.2,9\n3,0,0,0,0.6,1\n' >"$E/turn.csv"
run rapid_cap "plan (a rapid of 2.1e6 samples, cap 2e4)" 10 -- "$BIN" -q plan "$E/turn.csv" "${SLOW[@]}"
verdict rapid_cap "[ $LAST_CODE = 1 ] && grep -q 'joint rapid to it takes' '$D/rapid_cap.err'" "$(first "$D/rapid_cap.err" | cut -c1-100)"
printf 'x,y,z,i,j,k\n2,0,0,0,20,9\n3,0,5,0,0,1\n' >"$E/slow.csv"
run check_cap "plan (a schedule's check of 3.2e6 samples, cap 2e4)" 10 -- "$BIN" -q plan "$E/slow.csv" "${SLOW[@]}" --default-feed 607 --accel 2.16e4
verdict check_cap "[ $LAST_CODE = 1 ] && grep -q 'checked every' '$D/check_cap.err'" "$(first "$D/check_cap.err" | cut -c1-100)"

# Absurd robot configurations: refused at load, naming the key.
toml_case() { # NAME FROM TO KEY
  sed "s/$2/$3/" "$E/r.toml" >"$E/$1.toml"
  run "toml_$1" "--robot ($3) plan" 30 -- "$BIN" -q --robot "$E/$1.toml" plan "$ARC" "${P[@]}" --program "$E/toml.nc"
  verdict "toml_$1" "[ $LAST_CODE = 1 ] && grep -q '$4 = ' '$D/toml_$1.err' && [ ! -e '$E/toml.nc' ]" "$(first "$D/toml_$1.err" | cut -c1-160)"
}
toml_case iterations "max_iterations = 30" "max_iterations = 18446744073709551615" forward_kinematics.max_iterations
toml_case tolerance "tolerance_mm = 1e-10" "tolerance_mm = 1e-300" forward_kinematics.tolerance_mm
toml_case fk_4_49 "tolerance_mm = 1e-10" "tolerance_mm = 4.49" forward_kinematics.tolerance_mm
toml_case height "height_mm = 300.0" "height_mm = 1e300" workspace.height_mm
toml_case radius "radius_mm = 600.0" "radius_mm = 1e-300" workspace.radius_mm
sed -e 's/^# \[workpiece\]/[workpiece]/' -e 's/^# rotation/rotation/' -e 's/^# offset_mm = .*/offset_mm = [0.0, 0.0, 1.8e19]/' "$E/r.toml" >"$E/offset.toml"
run toml_offset "--robot (offset_mm 1.8e19) plan" 30 -- "$BIN" -q --robot "$E/offset.toml" plan "$ARC" --program "$E/toml.nc"
verdict toml_offset "[ $LAST_CODE = 1 ] && grep -q 'workpiece.offset_mm = ' '$D/toml_offset.err'" "$(first "$D/toml_offset.err" | cut -c1-160)"
# A rotation with a tiny entry: the program's header still reads back as the configuration.
sed -e 's/^# \[workpiece\]/[workpiece]/' -e 's/^# rotation = .*/rotation = [[-1.0, 1e-300, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]/' -e 's/^# offset_mm/offset_mm/' "$E/r.toml" >"$E/tiny.toml"
run header_toml "--robot (a rotation entry 1e-300) plan --program" 60 -- "$BIN" -q --robot "$E/tiny.toml" plan "$ARC" --program "$E/tiny.nc"
sed -n 's/^(  \(.*\))$/\1/p' "$E/tiny.nc" >"$E/tiny-header.toml"
run header_reads_back "config show of the header's configuration" 10 -- "$BIN" --robot "$E/tiny-header.toml" config show
verdict header "[ $LAST_CODE = 0 ] && grep -q '1e-300' '$E/tiny-header.toml'" "the header's lines read back as TOML: $(grep -c . "$E/tiny-header.toml") lines"

# ik --format json of 6x10^6 rows (108 MB) streamed under a 1 GiB address space.
awk 'BEGIN{print "x,y,z,wx,wy,wz"; for(k=0;k<6000000;k++) printf "%d,10,1350,0,0.%d,1\n", k%7, k%10}' >"$E/poses.csv"
run ik_json_6e6 "ik (6x10^6 rows, $(du -h "$E/poses.csv" | cut -f1)) --format json > file (ulimit -v 1 GiB)" 600 -- bash -c "ulimit -v 1048576; exec '$BIN' ik '$E/poses.csv' --format json >'$E/joints.json'"
verdict ik_json "[ $LAST_CODE = 0 ] && [ \"\$(tail -n 2 '$E/joints.json' | tr -d '\n')\" = '  }]' ]" "$(du -h "$E/joints.json" | cut -f1) of JSON"
# The same rows as .npy through a pipe: spooled to a temporary file, not held (480 MB of
# results: held, they took 504 MB resident), in half that address space on two threads.
run ik_npy_pipe_6e6 "ik (6x10^6 rows) --format npy | wc -c (ulimit -v 512 MiB)" 600 -- bash -c "set -o pipefail; ulimit -v 524288; RAYON_NUM_THREADS=2 '$BIN' ik '$E/poses.csv' --format npy | wc -c"
verdict ik_npy_pipe "[ $LAST_CODE = 0 ] && [ \"\$(cat '$D/ik_npy_pipe_6e6.out')\" = 480000256 ]" "$(cat "$D/ik_npy_pipe_6e6.out") bytes through the pipe"
rm -f "$E/poses.csv" "$E/joints.json"

# What a SIGKILL between the commit's link and rename leaves (.NAME.XXXXXX.tmp) is removed by
# the next run to that target; a file of another pattern beside it is kept.
echo old >"$E/st.cls"; echo left >"$E/.st.cls.Ab12Cd.tmp"; echo mine >"$E/.st.cls.notes"
run stale_temporary "fix x.cls -o st.cls (beside a .st.cls.Ab12Cd.tmp)" 30 -- "$BIN" -q fix "$ARC" "${P[@]}" -o "$E/st.cls"
verdict stale_temporary "[ $LAST_CODE = 0 ] && [ ! -e '$E/.st.cls.Ab12Cd.tmp' ] && [ -e '$E/.st.cls.notes' ] && grep -q END-OF-PATH '$E/st.cls'" "left beside it: $(cd "$E" && ls -A | grep '^\.st\.' | tr '\n' ' ')"

# Options that could not work.
run period_0_5_ms "plan --period 5e-4" 60 -- "$BIN" -q plan "$ARC" "${P[@]}" --period 5e-4
verdict period "[ $LAST_CODE = 0 ]" "$(tail -n1 "$D/period_0_5_ms.out" | cut -c1-60)"
run max_samples_1e10 "--max-samples 1e10 check" 60 -- "$BIN" -q --max-samples 1e10 check "$ARC" "${P[@]}"
verdict max_samples "[ $LAST_CODE = 3 ] && grep -q 'singular domain' '$D/max_samples_1e10.out'" "read: the arc checked (its singular domain found, exit 3)"
sed 's/FEDRAT\/MMPM,1200.0000/FEDRAT\/MMPM,0/' "$ARC" >"$E/zero.cls"
run fedrat_zero "plan (FEDRAT/MMPM,0)" 60 -- "$BIN" -q plan "$E/zero.cls" "${P[@]}" --program "$E/zero.nc"
verdict fedrat_zero "[ $LAST_CODE = 1 ] && grep -q 'line [0-9]*.*a feed of 0' '$D/fedrat_zero.err'" "$(first "$D/fedrat_zero.err" | cut -c1-120)"
printf '$$ a comment\n$$ another\n' >"$E/comments.cls"
run comments_only "plan (a file of comments only)" 30 -- "$BIN" -q plan "$E/comments.cls" --program "$E/comments.nc"
verdict comments "[ $LAST_CODE = 1 ] && [ ! -e '$E/comments.nc' ]" "$(first "$D/comments_only.err" | cut -c1-100)"

# Other outputs: a dangling link stays one, a read-only file is refused, a failed --linuxcnc
# leaves no new directory (a tmpfs too small for its files).
ln -sf nowhere.cls "$E/dangling.cls"
run dangling_link "fix -o dangling-link" 30 -- "$BIN" -q fix "$ARC" "${P[@]}" -o "$E/dangling.cls"
verdict dangling "[ -L '$E/dangling.cls' ] && grep -q END-OF-PATH '$E/nowhere.cls'" "a link to $(readlink "$E/dangling.cls")"
echo kept >"$E/ro.cls"; chmod 444 "$E/ro.cls"
run read_only "fix -o (0444 file)" 30 -- "$BIN" -q fix "$ARC" "${P[@]}" -o "$E/ro.cls"
verdict read_only "[ $LAST_CODE = 1 ] && [ \"\$(cat '$E/ro.cls')\" = kept ]" "$(first "$D/read_only.err" | cut -c1-100)"
if [ "$(id -u)" = 0 ] && unshare -m true 2>/dev/null; then
  run linuxcnc_full "plan --linuxcnc (a new directory on a full 4 KiB tmpfs)" 60 -- unshare -m bash -c "mkdir -p '$E/small' && mount -t tmpfs -o size=4k tmpfs '$E/small' && head -c 3000 /dev/zero >'$E/small/fill' && '$BIN' -q plan '$ARC' ${P[*]} --linuxcnc '$E/small/lc'; c=\$?; ls -A '$E/small' >'$E/small.left'; exit \$c"
  verdict linuxcnc "[ $LAST_CODE = 1 ] && [ \"\$(cat '$E/small.left')\" = fill ]" "left on the tmpfs: $(tr '\n' ' ' <"$E/small.left")"
else
  echo "| linuxcnc_full | (not root) | - | - | - | skipped |"
fi

# Words.
printf 'GOTO/0,0,0,0,0,1\nGOTO/0,0,900,0,0,1\nGOTO/50,0,900,0,0,1\nGOTO/50,50,900,0,0,1\nGOTO/0,50,900,0,0,1\n' >"$E/far.cls"
run words_unreachable "plan (3 GOTOs out of reach at corners)" 30 -- "$BIN" -q plan "$E/far.cls" "${P[@]}"
verdict unreachable "grep -q '3 CAM points out of reach, on lines 3, 4, 5;' '$D/words_unreachable.err'" "$(first "$D/words_unreachable.err" | cut -c1-90)"
printf 'GOTO/0,0,0,0,0,1\nGOTO/0.04,0,0,0,0,1\nRAPID\nGOTO/20,0,0,0,0,1\n' >"$E/short.cls"
run words_short "check (a move of 0.04 mm, a move of one point)" 30 -- "$BIN" -q check "$E/short.cls" "${P[@]}"
verdict short "! grep -q '0\.0 mm programmed' '$D/words_short.out' && grep -q '0.04 mm programmed' '$D/words_short.out'" "$(grep -o '([^)]*programmed[^)]*)\|(1 point[^)]*)' "$D/words_short.out" | tr '\n' ' ')"
big=1$(printf '0%.0s' $(seq 300))
printf 'TOOL PATH/A,TOOL,EM10\nFEDRAT/MMPM,%s\nINTOL/%s\nGOTO/0,0,0,0,0,1\nGOTO/10,0,0,0,0,1\nEND-OF-PATH\n' "$big" "$big" >"$E/huge.cls"
run words_300_digits "check (FEDRAT and INTOL of 301 digits)" 30 -- "$BIN" -q check "$E/huge.cls" "${P[@]}"
verdict digits "! grep -q '0000000000' '$D/words_300_digits.out' '$D/words_300_digits.err'" "$(grep -o 'feed [^)]*' "$D/words_300_digits.out" | head -1)"
printf 'x,y,z,i,j,k\n0,0,0,0,0,1\n1e308,0,0,0,0,1\n' >"$E/far.csv"
run words_internal "check / plan (CSV point x = 1e308)" 30 -- bash -c "'$BIN' -q check '$E/far.csv'; '$BIN' -q plan '$E/far.csv'"
verdict internal "! grep -qi 'invalid setting\|seed is not finite\|after 0 iterations\|NaN\|inf mm\|pose is not finite' '$D/words_internal.err'" "$(first "$D/words_internal.err" | cut -c1-120)"
printf 'GOTO/0,0,0,0,0,1\nGOTO/10,0,0,0,0,1\n' | iconv -f UTF-8 -t UTF-16 >"$E/utf16.cls"
run words_utf16 "check (a UTF-16 file)" 30 -- "$BIN" -q check "$E/utf16.cls"
verdict utf16 "grep -q 'UTF-16' '$D/words_utf16.err' && grep -q iconv '$D/words_utf16.err'" "$(first "$D/words_utf16.err" | cut -c1-100)"

exit "$FAILED"