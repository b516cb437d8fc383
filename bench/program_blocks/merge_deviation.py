"""The tip deviation of a joint program from the trajectory it was merged from, recomputed
without trimule's own measure: the program's blocks interpolated again at every sample
time, `trimule fk` of both. Usage: merge_deviation.py TRIMULE TRAJECTORY.csv PROGRAM.ngc"""
import re, subprocess, sys
import numpy as np
T = sys.argv[1]; traj, prog = sys.argv[2], sys.argv[3]
d = np.loadtxt(traj, delimiter=',', skiprows=1)
t, q = d[:, 0], d[:, 1:]
# Blocks: end joints and durations.
ends = []; cur = None
for line in open(prog):
    line = re.sub(r'\(.*?\)', '', line).strip()
    if 'G01' in line and 'U' in line:
        w = dict(re.findall(r'([UVWCAF])(-?[0-9.]+)', line))
        ends.append(('move', [float(w[k]) for k in 'UVWCA'], 60.0 / float(w['F'])))
    elif 'G04' in line:
        ends.append(('dwell', None, float(re.search(r'P([0-9.]+)', line).group(1))))
# Rebuild the program's joint values at the sample times.
start = q[0].copy(); start[3:] = np.degrees(start[3:])
times = [0.0]; vals = [start]
for kind, v, dt in ends:
    times.append(times[-1] + dt); vals.append(vals[-1] if kind == 'dwell' else np.array(v))
times = np.array(times); vals = np.array(vals)
prog_q = np.column_stack([np.interp(t, times, vals[:, j]) for j in range(5)])
prog_q[:, 3:] = np.radians(prog_q[:, 3:])
def fk(joints):
    txt = 'q1,q2,q3,theta4,theta5\n' + '\n'.join(','.join(repr(x) for x in r) for r in joints)
    out = subprocess.run([T, 'fk', '-'], input=txt, capture_output=True, text=True, check=True).stdout
    return np.loadtxt(out.splitlines()[1:], delimiter=',')[:, :3]
a, b = fk(q), fk(prog_q)
dev = np.linalg.norm(a - b, axis=1)
jd = np.abs(q - prog_q); jd[:, 3:] = np.degrees(jd[:, 3:])
print(f"{len(ends)} blocks, {len(t)} samples, end time {times[-1]:.4f} vs {t[-1]:.4f}; max joint diff legs {jd[:, :3].max():.2e} mm wrist {jd[:, 3:].max():.2e} deg; max tip deviation {dev.max():.5f} mm at t={t[dev.argmax()]:.2f}")
