//! The table of docs/bad-input.md, run: every case there is built here (procedural files in a
//! fresh directory), run with the `nyquist` binary, and must exit with the table's status and
//! print its message. A failed run must print one line, leave the previous `out.png` as it was
//! and leave no temporary file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The files a case writes and the arguments it runs with.
struct Case {
    files: Vec<(&'static str, Vec<u8>)>,
    args: Vec<&'static str>,
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const WITH_MTL: &str = "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const SMALL: [&str; 4] = ["--width", "16", "--height", "16"];

fn obj_with_mtl(mtl: &[u8]) -> Case {
    Case {
        files: vec![("p.obj", WITH_MTL.into()), ("m.mtl", mtl.to_vec())],
        args: vec!["render", "p.obj"],
    }
}

fn obj(text: &[u8]) -> Case {
    Case {
        files: vec![("p.obj", text.to_vec())],
        args: vec!["render", "p.obj"],
    }
}

/// A scene file: `[camera]` on line 1, then `table` from line 4, then a plane.
fn toml(table: &str) -> Case {
    let text = format!(
        "[camera]\neye = [0.0, 2.0, 5.0]\n\n{table}\n\n[[object]]\nprimitive = \"plane\"\nmaterial = \"m\"\n"
    );
    let text = if table.contains("[[material]]") {
        text
    } else {
        format!("{text}\n[[material]]\nname = \"m\"\n")
    };
    Case {
        files: vec![("s.toml", text.into_bytes())],
        args: vec!["render", "s.toml"],
    }
}

fn args(list: &[&'static str]) -> Case {
    Case {
        files: Vec::new(),
        args: list.to_vec(),
    }
}

/// CRC-32 (ISO-HDLC), for PNG chunks.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// The header of an 8-bit greyscale PNG of `w x h` and no pixel data: the size alone must be
/// refused.
fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        out.extend((data.len() as u32).to_be_bytes());
        let body = [kind, data].concat();
        out.extend(&body);
        out.extend(crc32(&body).to_be_bytes());
    };
    let ihdr = [&w.to_be_bytes()[..], &h.to_be_bytes(), &[8, 0, 0, 0, 0]].concat();
    chunk(b"IHDR", &ihdr);
    // A zlib stream of nothing: the decoder reads up to the first IDAT before it reports a size.
    chunk(b"IDAT", &[0x78, 0x9C, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(b"IEND", &[]);
    out
}

fn textured(texture: (&'static str, Vec<u8>), extra: &[&'static str]) -> Case {
    let mut c = toml("[[material]]\nname = \"m\"\nkd_texture = \"tex.png\"");
    let mut c2 = c.files.remove(0);
    c2.1 = String::from_utf8(c2.1)
        .unwrap()
        .replace("tex.png", texture.0)
        .into_bytes();
    c.files = vec![c2, texture];
    c.args.extend(extra);
    c
}

/// A black `w x h` RGB PNG.
fn png(w: u32, h: u32) -> Vec<u8> {
    let mut img = Vec::new();
    image::RgbImage::new(w, h)
        .write_to(&mut std::io::Cursor::new(&mut img), image::ImageFormat::Png)
        .unwrap();
    img
}

/// A scene whose `[environment]` names six cube faces, with the faces `faces` (name, width,
/// height) written beside it.
fn cube_faces(faces: &[(&'static str, u32, u32)]) -> Case {
    let mut c = toml(
        "[environment]\ncube = [\"px.png\", \"nx.png\", \"py.png\", \"ny.png\", \"pz.png\", \"nz.png\"]",
    );
    c.files
        .extend(faces.iter().map(|&(name, w, h)| (name, png(w, h))));
    c
}

const FACES: [&str; 6] = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"];

fn case(name: &str) -> Case {
    let mut c = match name {
        "mtl-ka-one" => obj_with_mtl(b"newmtl a\nKa 0\n"),
        "mtl-kd-two" => obj_with_mtl(b"newmtl a\nKd 1 1\n"),
        "mtl-kd-bare" => obj_with_mtl(b"newmtl a\nKd\n"),
        "mtl-kd-nan" => obj_with_mtl(b"newmtl a\nKd nan 1 1\n"),
        "mtl-ks-inf" => obj_with_mtl(b"newmtl a\nKs inf 0 0\n"),
        "mtl-ns-word" => obj_with_mtl(b"newmtl a\nNs shiny\n"),
        "mtl-latin1" => obj_with_mtl(b"newmtl caf\xe9\n"),
        "mtl-missing" => obj(WITH_MTL.as_bytes()),
        "obj-latin1" => obj(b"v 0 0 0\nv 1 0 0\nv 0 1 0\no caf\xe9\nf 1 2 3\n"),
        "obj-latin1-comment" => obj(&[b"# caf\xe9\n", TRIANGLE.as_bytes()].concat()),
        "obj-bom" => {
            let mut c = obj_with_mtl(b"newmtl a\nKd 1 0 0\n");
            c.files[0].1 = [b"\xEF\xBB\xBF", WITH_MTL.as_bytes()].concat();
            c
        }
        "obj-huge" => obj(b"v 0 0 0\nv 1e19 0 0\nv 0 1 0\nf 1 2 3\n"),
        "obj-nan" => obj(b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        "obj-face-two" => obj(b"v 0 0 0\nv 1 0 0\nf 1 2\n"),
        "obj-face-one" => obj(b"v 0 0 0\nv 1 0 0\nf 1\n"),
        "obj-index" => obj(b"v 0 0 0\nf 1 2 3\n"),
        "obj-no-faces" => obj(b"v 0 0 0\n"),
        "toml-syntax" => Case {
            files: vec![("s.toml", b"[camera]\neye = [0.0, 2.0,\n".to_vec())],
            args: vec!["render", "s.toml"],
        },
        "toml-unknown-key" => Case {
            files: vec![(
                "s.toml",
                b"[camera]\neye = [0.0, 2.0, 5.0]\neyes = 1\n".to_vec(),
            )],
            args: vec!["render", "s.toml"],
        },
        "toml-bom" => {
            let mut c = toml("");
            c.files[0].1.splice(0..0, *b"\xEF\xBB\xBF");
            c
        }
        "toml-latin1" => {
            let mut c = toml("");
            c.files[0]
                .1
                .splice(0..0, *b"# ok\n# caf\xe9\nfoo = \"caf\xe9\"\n");
            c
        }
        "toml-camera" => Case {
            files: vec![(
                "s.toml",
                b"[camera]\neye = [0.0, 0.0, 0.0]\n[[object]]\nprimitive = \"cube\"\n".to_vec(),
            )],
            args: vec!["render", "s.toml"],
        },
        "toml-camera-near" => Case {
            files: vec![(
                "s.toml",
                b"[camera]\neye = [0.0, 0.0, 5.0]\nnear = 0.0\n".to_vec(),
            )],
            args: vec!["render", "s.toml"],
        },
        "toml-camera-huge" => Case {
            files: vec![("s.toml", b"[camera]\neye = [1e19, 0.0, 5.0]\n".to_vec())],
            args: vec!["render", "s.toml"],
        },
        "toml-samples" => toml("[render]\nsamples = 3"),
        "toml-width" => toml("[render]\nwidth = 0"),
        "toml-max-edge" => toml("[render]\nmax_edge_px = 0.0"),
        "toml-background-nan" => toml("[render]\nbackground = [nan, 0.0, 0.0]"),
        "toml-shininess-nan" => toml("[[material]]\nname = \"m\"\nshininess = nan"),
        "toml-light-huge" => {
            toml("[[light]]\ntype = \"point\"\nposition = [1e19, 0.0, 0.0]\nintensity = 1.0")
        }
        "toml-checker-huge" => toml("[[material]]\nname = \"m\"\nchecker = { size = 100000 }"),
        "toml-checker-budget" => {
            let mut c = toml("[[material]]\nname = \"m\"\nchecker = { size = 4096 }");
            c.args.extend(["--max-memory", "64M"]);
            c
        }
        "png-huge" => textured(
            ("big.png", png_header(16384, 16384)),
            &["--max-memory", "1G"],
        ),
        "png-corrupt" => textured(("bad.png", b"not an image".to_vec()), &[]),
        "env-face-missing" => {
            cube_faces(&FACES[..5].iter().map(|&f| (f, 4, 4)).collect::<Vec<_>>())
        }
        "env-face-sizes" => cube_faces(
            &FACES
                .iter()
                .map(|&f| if f == "py.png" { (f, 8, 8) } else { (f, 4, 4) })
                .collect::<Vec<_>>(),
        ),
        "env-face-not-square" => cube_faces(
            &FACES
                .iter()
                .map(|&f| if f == "nz.png" { (f, 4, 2) } else { (f, 4, 4) })
                .collect::<Vec<_>>(),
        ),
        "env-strip-aspect" => {
            let mut c = toml("[environment]\ncube_strip = \"strip.png\"");
            c.files.push(("strip.png", png(4, 20)));
            c
        }
        "env-two-kinds" => {
            let mut c = toml("[environment]\nlatlong = \"sky.png\"\ncube_strip = \"strip.png\"");
            c.files.push(("sky.png", png(8, 4)));
            c
        }
        "env-cube" => {
            let mut c = toml(
                "[environment]\ncube_strip = \"strip.png\"\n\n[[material]]\nname = \"m\"\nreflect = 0.8",
            );
            c.files.push(("strip.png", png(4, 24)));
            c
        }
        "frame-huge" => args(&[
            "render",
            "--width",
            "16384",
            "--height",
            "16384",
            "--samples",
            "1",
            "--max-memory",
            "1G",
        ]),
        "output-is-model" => {
            let mut c = obj(TRIANGLE.as_bytes());
            c.args.extend(["-o", "p.obj"]);
            c
        }
        "output-is-texture" => {
            let mut img = Vec::new();
            image::GrayImage::new(4, 4)
                .write_to(&mut std::io::Cursor::new(&mut img), image::ImageFormat::Png)
                .unwrap();
            textured(("tex.png", img), &["--depth", "tex.png"])
        }
        "outputs-same" => args(&["render", "--normals", "out.png"]),
        "depth-unwritable" => args(&["render", "--depth", "nodir/d.png"]),
        "stale-temp" => Case {
            files: vec![(".out.png.1.tmp", b"stale".to_vec())],
            args: vec!["render"],
        },
        "threads-huge" => args(&["render", "--threads", "100000"]),
        "threads-negative" => args(&["render", "--threads", "-1"]),
        "width-negative" => args(&["render", "--width", "-1"]),
        "samples-huge" => args(&["render", "--samples", "4294967295"]),
        "max-edge-negative" => args(&["render", "--max-edge-px", "-1"]),
        "max-memory-bad" => args(&["render", "--max-memory", "lots"]),
        "camera-eye-two" => args(&["render", "--eye", "1,2"]),
        "camera-eye-nan" => args(&["render", "--eye", "nan,0,0"]),
        "camera-fov" => args(&["render", "--fov", "180"]),
        "camera-ortho-zero" => args(&["render", "--ortho", "0"]),
        "camera-fov-ortho" => args(&["render", "--fov", "30", "--ortho", "2"]),
        "camera-eye-target" => args(&["render", "--eye", "0,1,0", "--target", "0,1,0"]),
        "camera-up-parallel" => args(&["render", "--eye", "0,5,0", "--target", "0,0,0"]),
        "camera-flags" => args(&[
            "render", "--eye", "-1,2,5", "--target", "0,0.5,0", "--fov", "60",
        ]),
        "camera-ortho" => args(&["render", "--ortho", "4"]),
        "front-bad" => args(&["render", "--front", "up"]),
        "front-toml" => {
            let mut c = toml("");
            c.args.extend(["--front", "-z"]);
            c
        }
        "front-default-scene" => args(&["render", "--front", "-z"]),
        "front-obj" => {
            let mut c = obj(TRIANGLE.as_bytes());
            c.args.extend(["--front", "-z"]);
            c
        }
        "toml-ortho-fov" => Case {
            files: vec![(
                "s.toml",
                b"[camera]\neye = [0.0, 0.0, 5.0]\nprojection = \"orthographic\"\nfov = 30.0\n\
                  [[object]]\nprimitive = \"cube\"\n"
                    .to_vec(),
            )],
            args: vec!["render", "s.toml"],
        },
        "bench-frames" => args(&["bench", "--scene", "S1", "--frames", "4294967295"]),
        "bench-warmup" => args(&["bench", "--scene", "S1", "--warmup", "4294967295"]),
        "bench-threads-zero" => args(&["bench", "--scene", "S1", "--threads", "0"]),
        "bench-scene-unknown" => args(&["bench", "--scene", "S3"]),
        "bench-default-textured" => args(&["bench", "--scene", "default", "--textured"]),
        "max-aniso-not-aniso" => args(&["render", "--filter", "trilinear", "--max-aniso", "4"]),
        "max-aniso-huge" => args(&["render", "--max-aniso", "17"]),
        "toml-max-aniso" => toml("[render]\nfilter = \"ewa\"\nmax_aniso = 4"),
        "filter-unknown" => args(&["render", "--filter", "cubic"]),
        "visibility-unknown" => args(&["render", "--visibility", "a-buffer"]),
        "toml-visibility" => toml("[render]\nvisibility = \"sorted\""),
        "lighting-unknown" => args(&["render", "--lighting", "both"]),
        "toml-lighting" => toml("[render]\nlighting = \"double\""),
        "kernel-unknown" => args(&["render", "--kernel", "fast"]),
        "toml-kernel" => toml("[render]\nkernel = \"fast\""),
        "transparency-unknown" => args(&["render", "--transparency", "oit"]),
        "toml-transparency" => toml("[render]\ntransparency = \"weighted\""),
        "toml-opacity" => toml("[[material]]\nname = \"m\"\nopacity = 1.5"),
        "mtl-d-range" => obj_with_mtl(b"newmtl a\nd 1.5\n"),
        "mtl-tr-nan" => obj_with_mtl(b"newmtl a\nTr nan\n"),
        other => panic!(
            "docs/bad-input.md names case `{other}`, which tests/bad_input.rs does not build"
        ),
    };
    if c.args.first() == Some(&"render") && !c.args.contains(&"--width") {
        c.args.extend(SMALL);
    }
    c
}

/// The table's rows: case, exit status, message.
fn table() -> Vec<(String, i32, String)> {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/bad-input.md"))
            .unwrap();
    doc.lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").map(str::trim).collect();
            assert_eq!(cells.len(), 4, "a row has case, input, exit, message: {l}");
            let unquote = |s: &str| {
                s.strip_prefix('`')
                    .and_then(|s| s.strip_suffix('`'))
                    .unwrap()
                    .to_owned()
            };
            (
                unquote(cells[0]),
                cells[2].parse().unwrap(),
                unquote(cells[3]),
            )
        })
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("nyquist-bad-input-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const PREVIOUS: &[u8] = b"the previous output";

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.unwrap().file_name().into_string().ok())
        .filter(|n| n.ends_with(".tmp") && n != ".out.png.1.tmp")
        .collect()
}

#[test]
fn every_row_of_the_table_holds() {
    let rows = table();
    assert!(rows.len() > 40, "the table has {} rows", rows.len());
    let mut seen = BTreeMap::new();
    for (name, exit, message) in rows {
        assert!(
            seen.insert(name.clone(), ()).is_none(),
            "case `{name}` twice"
        );
        let c = case(&name);
        let dir = scratch(&name);
        for (file, bytes) in &c.files {
            std::fs::write(dir.join(file), bytes).unwrap();
        }
        std::fs::write(dir.join("out.png"), PREVIOUS).unwrap();
        let out = run(&dir, &c.args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(exit), "{name}: stderr {stderr}");
        if exit == 0 {
            assert!(stdout.contains(&message), "{name}: stdout {stdout}");
            assert_ne!(
                std::fs::read(dir.join("out.png")).unwrap(),
                PREVIOUS,
                "{name}"
            );
        } else {
            let first = stderr.lines().next().unwrap_or_default();
            assert!(first.contains(&message), "{name}: stderr {stderr}");
            if exit == 1 {
                assert_eq!(stderr.lines().count(), 1, "{name}: {stderr}");
                assert!(first.starts_with("nyquist: "), "{name}: {stderr}");
            } else {
                assert!(first.starts_with("error: "), "{name}: {stderr}");
            }
            assert_eq!(
                std::fs::read(dir.join("out.png")).unwrap(),
                PREVIOUS,
                "{name}"
            );
        }
        assert_eq!(temp_files(&dir), Vec::<String>::new(), "{name}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// The byte-order mark is dropped, so the first line's `mtllib` is read: the triangle is the
/// material's red, not the default grey.
#[test]
fn a_byte_order_mark_does_not_hide_the_first_line() {
    let c = case("obj-bom");
    let dir = scratch("bom-red");
    for (file, bytes) in &c.files {
        std::fs::write(dir.join(file), bytes).unwrap();
    }
    let out = run(
        &dir,
        &[
            "render", "p.obj", "--shader", "unlit", "--width", "32", "--height", "32",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(dir.join("out.png")).unwrap().into_rgba8();
    let red = img
        .pixels()
        .filter(|p| p[0] > 200 && p[1] < 30 && p[2] < 30)
        .count();
    assert!(red > 50, "{red} red pixels");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// SIGTERM while outputs are staged: exit 1, temporary files removed, the previous image
/// kept. The signal is sent once a temporary file exists (polled, not timed).
#[test]
fn a_signal_removes_the_temporary_files() {
    let dir = scratch("signal");
    std::fs::write(dir.join("out.png"), PREVIOUS).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args([
            "render",
            "--width",
            "640",
            "--height",
            "480",
            "--samples",
            "16",
            "--ssaa",
        ])
        .args(["--normals", "n.png"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let staged = loop {
        if !temp_files(&dir).is_empty() {
            break true;
        }
        if child.try_wait().unwrap().is_some() {
            break false;
        }
        std::thread::yield_now();
    };
    assert!(staged, "the render ended before a temporary file was seen");
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    assert_eq!(temp_files(&dir), Vec::<String>::new());
    assert_eq!(std::fs::read(dir.join("out.png")).unwrap(), PREVIOUS);
    assert!(!dir.join("n.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
