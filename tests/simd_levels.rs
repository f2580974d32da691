//! The SIMD level does not change a single bit of the image: the `nyquist` binary run with
//! `NYQUIST_SIMD=portable`, with `NYQUIST_SIMD=avx2` and with the CPU's best level writes the
//! same PNG bytes, for the benchmark scenes (untextured, textured, 4x MSAA) and the default
//! scene (textured, anisotropic filtering, 4x MSAA, environment-free lit shading). Each level
//! is its own process, as the level is chosen once per process.

use std::path::Path;
use std::process::Command;

/// The PNG bytes that `nyquist ARGS --out|-o FILE` writes with `NYQUIST_SIMD` set to `level`
/// (`None`: unset, the CPU's best level).
fn png(dir: &Path, level: Option<&str>, args: &[&str], out_flag: &str) -> Vec<u8> {
    let file = dir.join(format!(
        "{}-{}.png",
        level.unwrap_or("native"),
        args.join("_")
    ));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_nyquist"));
    cmd.args(args).arg(out_flag).arg(&file);
    match level {
        Some(l) => cmd.env("NYQUIST_SIMD", l),
        None => cmd.env_remove("NYQUIST_SIMD"),
    };
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{level:?} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::read(&file).unwrap()
}

#[test]
fn every_simd_level_writes_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let bench = |extra: &[&'static str]| {
        let mut a = vec!["bench", "--frames", "1", "--warmup", "0", "--threads", "2"];
        a.extend_from_slice(extra);
        a
    };
    let cases: [(Vec<&str>, &str); 4] = [
        (bench(&["--scene", "S1"]), "--out"),
        (bench(&["--scene", "S1", "--textured"]), "--out"),
        (bench(&["--scene", "S1-4x"]), "--out"),
        (
            vec![
                "render",
                "--width",
                "192",
                "--height",
                "108",
                "--threads",
                "2",
            ],
            "-o",
        ),
    ];
    for (args, out_flag) in &cases {
        let native = png(dir.path(), None, args, out_flag);
        assert!(native.len() > 1000, "{args:?}");
        for level in ["portable", "avx2"] {
            assert!(
                png(dir.path(), Some(level), args, out_flag) == native,
                "{level} differs from the CPU's best level: {args:?}"
            );
        }
    }
}
