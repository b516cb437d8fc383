#!/usr/bin/python3
"""Largest distance between the planned tool tip and the programmed polyline of a GOTO-only
file, recomputed outside trimule's library: the plan's joint trajectory (CSV, 10 ms) is
interpolated linearly at 1 ms within each cutting move's time window, `trimule fk` gives the
tips in {R0}, the plan's placement maps them to the part frame (r_w = R r_0 + d), and the
distance to the straight lines between consecutive GOTOs is taken by brute force.

usage: fk_deviation.py TRIMULE FILE PLAN.json TRAJECTORY.csv
"""
import json, subprocess, sys, io
import numpy as np

trimule, cls, plan_json, traj_csv = sys.argv[1:5]
pts = []
for line in open(cls):
    if line.upper().startswith("GOTO/"):
        v = [float(x) for x in line[5:].split(",")]
        pts.append(v[:3])
pts = np.array(pts)
plan = json.load(open(plan_json))
R = np.array(plan["placement"]["rotation"])
d = np.array(plan["placement"]["offset_mm"] if "offset_mm" in plan["placement"] else plan["placement"]["offset"])
traj = np.genfromtxt(traj_csv, delimiter=",", names=True)
t = traj["t"]
cols = ["q1", "q2", "q3", "theta4", "theta5"]
times = []
for m in plan["moves"]:
    a, b = m["start_s"], m["end_s"]
    times.append(np.arange(a, b + 1e-9, 0.001))
times = np.concatenate(times)
q = np.column_stack([np.interp(times, t, traj[c]) for c in cols])
buf = io.StringIO()
buf.write(",".join(cols) + "\n")
np.savetxt(buf, q, delimiter=",", fmt="%.17g")
out = subprocess.run([trimule, "fk", "-"], input=buf.getvalue(), capture_output=True, text=True, check=True).stdout
fk = np.genfromtxt(io.StringIO(out), delimiter=",", names=True)
tips = np.column_stack([fk["x"], fk["y"], fk["z"]]) @ R.T + d
a, b = pts[:-1], pts[1:]
ab = b - a
L2 = np.maximum((ab * ab).sum(1), 1e-300)
worst = 0.0
for p in tips:
    s = np.clip(((p - a) * ab).sum(1) / L2, 0.0, 1.0)
    dist = np.sqrt((((a + ab * s[:, None]) - p) ** 2).sum(1)).min()
    worst = max(worst, dist)
length = np.sqrt(L2).sum()
print(f"{cls}: {len(tips)} instants at 1 ms; largest distance from the GOTO polyline {worst:.3g} mm; polyline length {length:.4f} mm")
