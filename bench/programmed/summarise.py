#!/usr/bin/python3
"""One line per file and binary from measure.sh's plan JSON: programmed length (the sum of the
moves' length_mm: main's is the spline's), largest fit deviation and plan's deviation from the
programmed path (issue 13's binary; main's max_deviation_mm is against its own spline, and only
with --simulate), cycle time, exit code.  usage: summarise.py OUTDIR"""
import json, sys, glob, os, re
out = sys.argv[1]
codes = {}
for line in open(os.path.join(out, "..", "measure.log")):
    m = re.match(r"(\S+) (main|new) exit (\d+)", line)
    if m:
        codes[(m[1], m[2])] = int(m[3])
for path in sorted(glob.glob(os.path.join(out, "*.json"))):
    name, tag = os.path.basename(path).rsplit(".", 2)[:2]
    try:
        v = json.load(open(path))
    except Exception as e:
        print(f"{name} {tag}: no JSON ({e}); exit {codes.get((name, tag))}")
        continue
    moves = v["moves"]
    length = sum(m["length_mm"] for m in moves)
    fit = max((m.get("fit_deviation", {}).get("tip_mm", 0.0) for m in moves), default=0.0)
    dev = max((m["max_deviation_mm"] or 0.0 for m in moves), default=0.0)
    slow = min((m.get("feed_scale", 1.0) for m in moves), default=1.0)
    print(f"{name} {tag}: {len(moves)} stretches, length {length:.3f} mm, fit deviation {fit:.3g} mm, "
          f"plan's deviation {dev:.3g} mm, slowest feed scale {slow:.3f}, cycle {v['cycle_time_s']:.2f} s, "
          f"within tolerance {v.get('within_tolerance')}, complete {v.get('complete')}, limit violations {v['limit_violations']}, exit {codes.get((name, tag))}")
