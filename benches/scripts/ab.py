#!/usr/bin/env python3
"""ab.py ROUNDS 'args' BIN1 BIN2 ... : interleaved runs; per binary, all timed frames pooled;
prints p10, p25 and median of frame times (ms).

A binary may carry environment variables before it, `VAR=value:BIN` (for example
`NYQUIST_SIMD=avx2:target/release/nyquist`), so one binary at two settings is compared in
the same interleaved run."""
import os, subprocess, sys, statistics


def parse(spec):
    env = dict(os.environ)
    if ':' in spec and '=' in spec.split(':', 1)[0]:
        assignment, spec = spec.split(':', 1)
        name, value = assignment.split('=', 1)
        env[name] = value
    return spec, env


rounds = int(sys.argv[1]); args = sys.argv[2].split(); specs = sys.argv[3:]
pool = {s: [] for s in specs}
for r in range(rounds):
    for s in (specs if r % 2 == 0 else specs[::-1]):
        binary, env = parse(s)
        out = subprocess.run([binary, 'bench', *args, '--out', 'none'],
                             capture_output=True, text=True, env=env).stdout
        line = [l for l in out.splitlines() if l.startswith('RESULT ')][0]
        fr = [float(x) for x in line.split('frames_ms=')[1].split()[0].split(',')]
        pool[s] += fr
for s, v in pool.items():
    v.sort(); n = len(v)
    print(f'{s:32s} p10 {v[n//10]:7.2f}  p25 {v[n//4]:7.2f}  median {statistics.median(v):7.2f}  (n={n})')
