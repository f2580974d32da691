//! `nyquist bench --scene-file`: the contract of SCENES.md section 10 (one `RESULT` line with
//! exactly F frame times, the frame written where `--out` says and nowhere else) on a small
//! procedural scene, and the image it writes is `nyquist render`'s.

use std::path::Path;
use std::process::Command;

const SCENE: &str = r#"
[camera]
eye = [0.0, 1.0, 4.0]
fov = 45.0

[render]
width = 48
height = 32
samples = 1
color = "course"
background = [0.1, 0.1, 0.12]

[[light]]
type = "ambient"
intensity = 0.2

[[light]]
type = "point"
position = [2.0, 3.0, 3.0]
intensity = 20.0

[[material]]
name = "m"
kd = [0.8, 0.5, 0.3]
checker = { size = 16, cells = 4, a = [0.9, 0.9, 0.9], b = [0.2, 0.2, 0.2] }

[[object]]
primitive = "sphere"
material = "m"

[[object]]
obj = "tri.obj"
translate = [0.0, -1.0, 0.0]
"#;

const OBJ: &str = "v -3 0 -3\nv 3 0 -3\nv 0 0 3\nf 1 3 2\n";

fn nyquist(args: &[&str], dir: &Path) -> (String, String, bool) {
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        out.status.success(),
    )
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn one_result_line_with_every_frame_and_the_frame_nyquist_render_draws() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), SCENE).unwrap();
    std::fs::write(dir.path().join("tri.obj"), OBJ).unwrap();
    for samples in ["1", "4"] {
        let (stdout, stderr, ok) = nyquist(
            &[
                "bench",
                "--scene-file",
                "s.toml",
                "--samples",
                samples,
                "--threads",
                "2",
                "--frames",
                "3",
                "--out",
                "b.png",
            ],
            dir.path(),
        );
        assert!(ok, "{stderr}");
        let results: Vec<&str> = stdout
            .lines()
            .filter(|l| l.starts_with("RESULT "))
            .collect();
        assert_eq!(results.len(), 1, "{stdout}");
        let fields: Vec<(&str, &str)> = results[0]
            .split_whitespace()
            .skip(1)
            .map(|f| f.split_once('=').unwrap())
            .collect();
        assert_eq!(
            fields[..3].iter().map(|f| f.0).collect::<Vec<_>>(),
            ["median_ms", "min_ms", "frames_ms"]
        );
        let frames: Vec<f64> = fields[2].1.split(',').map(|t| t.parse().unwrap()).collect();
        assert_eq!(frames.len(), 3);
        assert!(frames.iter().all(|t| t.is_finite() && *t > 0.0));
        let min: f64 = fields[1].1.parse().unwrap();
        assert!(frames.iter().all(|&t| t >= min));
        assert!(fields.contains(&("samples", samples)), "{fields:?}");

        let (_, stderr, ok) = nyquist(
            &["render", "s.toml", "--samples", samples, "-o", "r.png"],
            dir.path(),
        );
        assert!(ok, "{stderr}");
        let bench = image::open(dir.path().join("b.png")).unwrap().to_rgb8();
        let render = image::open(dir.path().join("r.png")).unwrap().to_rgb8();
        assert_eq!(bench.dimensions(), (48, 32));
        assert!(
            bench == render,
            "{samples} samples: bench and render differ"
        );
    }
    assert_eq!(files(dir.path()), ["b.png", "r.png", "s.toml", "tri.obj"]);
}

#[test]
fn out_none_writes_nothing_and_a_scene_and_a_file_are_not_both_taken() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), SCENE).unwrap();
    std::fs::write(dir.path().join("tri.obj"), OBJ).unwrap();
    let (stdout, stderr, ok) = nyquist(
        &[
            "bench",
            "--scene-file",
            "s.toml",
            "--frames",
            "1",
            "--out",
            "none",
        ],
        dir.path(),
    );
    assert!(ok, "{stderr}");
    assert_eq!(
        stdout.lines().filter(|l| l.starts_with("RESULT ")).count(),
        1
    );
    assert_eq!(files(dir.path()), ["s.toml", "tri.obj"]);
    let (_, _, ok) = nyquist(
        &["bench", "--scene", "S2", "--scene-file", "s.toml"],
        dir.path(),
    );
    assert!(!ok, "--scene and --scene-file together");
    let (_, stderr, ok) = nyquist(&["bench", "--scene-file", "absent.toml"], dir.path());
    assert!(!ok);
    assert!(stderr.contains("absent.toml"), "{stderr}");
}

/// `bench --scene default` times the image `nyquist render --width 1920 --height 1080` writes.
#[test]
fn the_default_scene_benchmark_draws_what_render_draws() {
    let dir = tempfile::tempdir().unwrap();
    let (stdout, stderr, ok) = nyquist(
        &[
            "bench",
            "--scene",
            "default",
            "--frames",
            "1",
            "--warmup",
            "0",
            "--threads",
            "2",
            "--out",
            "b.png",
        ],
        dir.path(),
    );
    assert!(ok, "{stderr}");
    assert!(stdout.contains("samples=4 threads=2"), "{stdout}");
    let (_, stderr, ok) = nyquist(
        &[
            "render", "--width", "1920", "--height", "1080", "-o", "r.png",
        ],
        dir.path(),
    );
    assert!(ok, "{stderr}");
    let bench = image::open(dir.path().join("b.png")).unwrap().to_rgb8();
    let render = image::open(dir.path().join("r.png")).unwrap().to_rgb8();
    assert_eq!(bench.dimensions(), (1920, 1080));
    assert!(bench == render, "bench and render differ");
}
