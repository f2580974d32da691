#!/usr/bin/env python3
"""ab.py ROUNDS 'args' BIN1 BIN2 ... : interleaved runs; per binary, all timed frames pooled;
prints p10, p25 and median of frame times (ms)."""
import subprocess, sys, statistics
rounds = int(sys.argv[1]); args = sys.argv[2].split(); bins = sys.argv[3:]
pool = {b: [] for b in bins}
for r in range(rounds):
    for b in (bins if r % 2 == 0 else bins[::-1]):
        out = subprocess.run([b, 'bench', *args, '--out', 'none'], capture_output=True, text=True).stdout
        line = [l for l in out.splitlines() if l.startswith('RESULT ')][0]
        fr = [float(x) for x in line.split('frames_ms=')[1].split()[0].split(',')]
        pool[b] += fr
for b, v in pool.items():
    v.sort(); n = len(v)
    print(f'{b:32s} p10 {v[n//10]:7.2f}  p25 {v[n//4]:7.2f}  median {statistics.median(v):7.2f}  (n={n})')
