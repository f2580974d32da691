#!/usr/bin/env python3
"""same_frames.py BIN_A BIN_B: render every `nyquist bench` configuration (S1, S1-4x and S2,
untextured and textured, textured S1 with --filter nearest; 1 and 2 threads) with both binaries
and count the pixels that differ. For changes meant to keep every bit: exit status 1 if any
frame differs. Needs numpy and Pillow."""
import subprocess, sys, tempfile, os
import numpy as np
from PIL import Image

CONFIGS = [["--scene", "S1"], ["--scene", "S1", "--textured"], ["--scene", "S1-4x"],
           ["--scene", "S1-4x", "--textured"], ["--scene", "S2"], ["--scene", "S2", "--textured"],
           ["--scene", "S1", "--textured", "--filter", "nearest"]]

def frame(binary, args, threads, path):
    subprocess.run([binary, "bench", *args, "--threads", str(threads), "--frames", "1",
                    "--out", path], check=True, capture_output=True)
    return np.asarray(Image.open(path).convert("RGB")).astype(int)

def main():
    a, b = sys.argv[1], sys.argv[2]
    differing = 0
    with tempfile.TemporaryDirectory() as tmp:
        for args in CONFIGS:
            for threads in (1, 2):
                fa = frame(a, args, threads, os.path.join(tmp, "a.png"))
                fb = frame(b, args, threads, os.path.join(tmp, "b.png"))
                d = np.abs(fa - fb).max(axis=2) if fa.shape == fb.shape else None
                n = fa.shape[0] * fa.shape[1] if d is None else int((d > 0).sum())
                top = "size differs" if d is None else f"max {int(d.max())}"
                print(f"{' '.join(args):40s} threads {threads}: {n} differing px, {top}")
                differing += n
    sys.exit(1 if differing else 0)

if __name__ == "__main__":
    main()
