#!/usr/bin/env python3
"""vseuc.py ROUNDS NYQUIST_BIN EUC_BENCH_BIN [--nearest] : interleaved run medians, nyquist against
euc-bench (20 frames each), for S1 untextured and textured at 1 and 2 threads. EUC_BENCH_BIN is
the peers' x86-64-v3 build, $WORK/euc-bench/target/v3/release/euc-bench after run_all.sh. With
--nearest, a third row per thread count times nyquist's textured frame with `--filter nearest`
(euc's own sampler: the like-for-like ratio) against the same euc runs. Runs in a temporary
directory, because euc-bench writes out.png into its working directory."""
import subprocess, sys, statistics, re, os
import tempfile
rounds = int(sys.argv[1]); nyq = os.path.abspath(sys.argv[2]); euc = os.path.abspath(sys.argv[3])
nearest = '--nearest' in sys.argv[4:]
os.chdir(tempfile.mkdtemp())
def med(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True).stdout
    line = [l for l in out.splitlines() if l.startswith('RESULT ')][0]
    return float(re.search(r'median_ms=([0-9.]+)', line).group(1))
for tex in (False, True):
    for t in (1, 2):
        common = ['--scene', 'S1', '--threads', str(t), '--frames', '20']
        runs = {'nyquist': [nyq, 'bench', *common, '--out', 'none'] + (['--textured'] if tex else [])}
        if tex and nearest:
            runs['nyquist nearest'] = runs['nyquist'] + ['--filter', 'nearest']
        runs['euc-v3'] = [euc, *common] + (['--texture'] if tex else [])
        times = {k: [] for k in runs}
        for r in range(rounds):
            order = list(runs) if r % 2 == 0 else list(runs)[::-1]
            for k in order:
                times[k].append(med(runs[k]))
        m = {k: statistics.median(v) for k, v in times.items()}
        label = f"S1 {'textured' if tex else 'untextured'} {t}t"
        for k in runs:
            if k != 'euc-v3':
                print(f"{label}: {k} {m[k]:.2f} ms, euc-v3 {m['euc-v3']:.2f} ms, euc/nyquist {m['euc-v3']/m[k]:.2f}x  (runs {sorted(times[k])})", flush=True)
        print(f"{label}: euc-v3 runs {sorted(times['euc-v3'])}", flush=True)
