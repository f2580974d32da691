#!/usr/bin/env python3
"""vseuc.py ROUNDS NYQUIST_BIN EUC_BENCH_BIN : interleaved run medians, nyquist against euc-bench
(20 frames each), for S1 untextured and textured at 1 and 2 threads. EUC_BENCH_BIN is the
peers' x86-64-v3 build, $WORK/euc-bench/target/v3/release/euc-bench after run_all.sh. Runs in
a temporary directory, because euc-bench writes out.png into its working directory."""
import subprocess, sys, statistics, re, os
import tempfile
rounds = int(sys.argv[1]); nyq = os.path.abspath(sys.argv[2]); euc = os.path.abspath(sys.argv[3])
os.chdir(tempfile.mkdtemp())
def med(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True).stdout
    line = [l for l in out.splitlines() if l.startswith('RESULT ')][0]
    return float(re.search(r'median_ms=([0-9.]+)', line).group(1))
for tex in (False, True):
    for t in (1, 2):
        a, b = [], []
        for r in range(rounds):
            n = [nyq, 'bench', '--scene', 'S1', '--threads', str(t), '--frames', '20', '--out', 'none'] + (['--textured'] if tex else [])
            e = [euc, '--scene', 'S1', '--threads', str(t), '--frames', '20'] + (['--texture'] if tex else [])
            for c, acc in ((n, a), (e, b)) if r % 2 == 0 else ((e, b), (n, a)):
                acc.append(med(c))
        ma, mb = statistics.median(a), statistics.median(b)
        print(f"S1 {'textured' if tex else 'untextured'} {t}t: nyquist {ma:.2f} ms, euc-v3 {mb:.2f} ms, euc/nyquist {mb/ma:.2f}x  (nyquist runs {sorted(a)}, euc {sorted(b)})", flush=True)
