//! OBJ/MTL, texture and scene-file loading: the accepted oddities of real files, and a clear
//! error (file and line) for each kind of bad input. Bad files are written into a temp folder.

use nyquist_render::obj::{framed_scene, load_obj};
use nyquist_render::{RenderError, RenderSettings, Renderer, scene_file};
use nyquist_texture::ColorSpace;
use std::path::{Path, PathBuf};

/// A fresh folder under the system temp dir, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("nyquist-render-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Self(p)
    }
    fn write(&self, name: &str, data: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.join(name);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).unwrap();
        }
        std::fs::write(&p, data).unwrap();
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn tiny_png(path: &Path) {
    let px = [
        255u8, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
    ];
    image::save_buffer(path, &px, 2, 2, image::ExtendedColorType::Rgba8).unwrap();
}

fn err_text(e: &RenderError) -> String {
    let mut s = e.to_string();
    let mut src = std::error::Error::source(e);
    while let Some(x) = src {
        s += &format!(" / {x}");
        src = x.source();
    }
    s
}

#[test]
fn quads_negative_indices_crlf_and_missing_normals() {
    let d = TempDir::new("quads");
    // A quad with relative indices and CRLF line endings, no normals.
    let obj = "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nf -4 -3 -2 -1\r\n";
    let p = d.write("quad.obj", obj);
    let m = load_obj(&p, ColorSpace::Srgb).unwrap();
    assert_eq!(m.meshes.len(), 1);
    let mesh = &m.meshes[0].0;
    assert_eq!(mesh.triangle_count(), 2, "the quad is triangulated");
    let n = mesh.normals().expect("normals computed");
    assert!(n.iter().all(|n| (n.z - 1.0).abs() < 1e-5), "{n:?}");
}

#[test]
fn per_face_materials_and_case_insensitive_textures_relative_to_the_mtl() {
    let d = TempDir::new("mtl");
    tiny_png(&d.0.join("Textures").join("wood.png").tap_dir());
    d.write(
        "mats/scene.mtl",
        "newmtl red\nKd 1 0 0\nnewmtl tex\nKd 1 1 1\nmap_Kd ..\\TEXTURES\\Wood.PNG\n",
    );
    let obj = "mtllib mats/scene.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
               usemtl red\nf 1/1 2/2 3/3\nusemtl tex\nf 1/1 3/3 4/4\n";
    let p = d.write("m.obj", obj);
    let m = load_obj(&p, ColorSpace::Srgb).unwrap();
    assert_eq!(m.meshes.len(), 2, "one mesh per material");
    let red = &m.materials[m.meshes[0].1];
    let tex = &m.materials[m.meshes[1].1];
    assert_eq!(red.name, "red");
    assert_eq!(red.kd.x, 1.0);
    assert!(
        tex.kd_texture.is_some(),
        "texture found despite case and backslashes"
    );
    // And it renders.
    let scene = framed_scene(m).unwrap();
    let f = Renderer::new(1)
        .unwrap()
        .render(&scene, &RenderSettings::new(16, 16))
        .unwrap();
    assert!(f.stats.rasterized >= 2);
}

trait TapDir {
    fn tap_dir(self) -> Self;
}
impl TapDir for PathBuf {
    fn tap_dir(self) -> Self {
        std::fs::create_dir_all(self.parent().unwrap()).unwrap();
        self
    }
}

#[test]
fn bad_index_names_file_and_line() {
    let d = TempDir::new("badindex");
    let p = d.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\n");
    let e = load_obj(&p, ColorSpace::Srgb).unwrap_err();
    let s = err_text(&e);
    assert!(matches!(e, RenderError::Parse { line: Some(5), .. }), "{s}");
    assert!(s.contains("bad.obj:5") && s.contains("vertex 7"), "{s}");
    let p = d.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
    assert!(err_text(&load_obj(&p, ColorSpace::Srgb).unwrap_err()).contains("zero.obj:4"));
}

#[test]
fn nan_coordinate_names_file_and_line() {
    let d = TempDir::new("nan");
    let p = d.write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
    let s = err_text(&load_obj(&p, ColorSpace::Srgb).unwrap_err());
    assert!(
        s.contains("nan.obj:2") && s.contains("not a finite number"),
        "{s}"
    );
    let p = d.write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n");
    assert!(err_text(&load_obj(&p, ColorSpace::Srgb).unwrap_err()).contains("inf.obj:3"));
}

#[test]
fn missing_texture_names_the_texture_and_the_mtl() {
    let d = TempDir::new("missingtex");
    d.write("a.mtl", "newmtl m\nmap_Kd nowhere.png\n");
    let p = d.write(
        "a.obj",
        "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n",
    );
    let e = load_obj(&p, ColorSpace::Srgb).unwrap_err();
    let s = err_text(&e);
    assert!(matches!(e, RenderError::Texture { .. }), "{s}");
    assert!(s.contains("nowhere.png") && s.contains("a.mtl"), "{s}");
}

#[test]
fn missing_mtl_and_missing_obj_are_io_errors() {
    let d = TempDir::new("missingmtl");
    let p = d.write(
        "a.obj",
        "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let s = err_text(&load_obj(&p, ColorSpace::Srgb).unwrap_err());
    assert!(s.contains("gone.mtl"), "{s}");
    let e = load_obj(&d.0.join("absent.obj"), ColorSpace::Srgb).unwrap_err();
    assert!(matches!(e, RenderError::Io { .. }) && e.to_string().contains("absent.obj"));
}

#[test]
fn corrupt_png_is_a_decode_error_naming_the_file() {
    let d = TempDir::new("corrupt");
    let mut png = Vec::new();
    tiny_png(&d.0.join("good.png"));
    png.extend_from_slice(&std::fs::read(d.0.join("good.png")).unwrap()[..20]);
    d.write("broken.png", &png);
    d.write("empty.png", b"");
    for name in ["broken.png", "empty.png"] {
        d.write("c.mtl", format!("newmtl m\nmap_Kd {name}\n"));
        let p = d.write(
            "c.obj",
            "mtllib c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n",
        );
        let s = err_text(&load_obj(&p, ColorSpace::Srgb).unwrap_err());
        assert!(s.contains(name) && s.contains("decode"), "{s}");
    }
}

#[test]
fn empty_obj_is_an_error() {
    let d = TempDir::new("empty");
    for (name, text) in [
        ("empty.obj", ""),
        ("verts.obj", "v 0 0 0\nv 1 0 0\n# no faces\n"),
    ] {
        let p = d.write(name, text);
        let s = err_text(&load_obj(&p, ColorSpace::Srgb).unwrap_err());
        assert!(s.contains(name) && s.contains("no faces"), "{s}");
    }
}

#[test]
fn zero_size_is_an_error_not_a_panic() {
    let scene = nyquist_render::default_scene::scene().unwrap();
    let mut r = Renderer::new(1).unwrap();
    for (w, h) in [(0, 10), (10, 0), (0, 0), (20_000, 1)] {
        let e = r.render(&scene, &RenderSettings::new(w, h)).unwrap_err();
        assert!(matches!(e, RenderError::Size { .. }), "{e}");
    }
    assert!(RenderSettings::new(4, 4).with_samples(0).is_err());
}

#[test]
fn scene_file_errors_have_lines_and_unknown_keys_are_rejected() {
    let d = TempDir::new("toml");
    let p = d.write(
        "s.toml",
        "[camera]\neye = [0, 0, 5]\n\n[[object]]\nprimitive = \"sphere\"\ncolour = 1\n",
    );
    let s = err_text(&scene_file::load(&p).unwrap_err());
    assert!(s.contains("s.toml:6") && s.contains("colour"), "{s}");
    let p = d.write("n.toml", "[camera]\neye = [0, 0, 5]\n");
    assert!(err_text(&scene_file::load(&p).unwrap_err()).contains("no [[object]]"));
}

#[test]
fn scene_file_with_primitives_and_an_obj_renders() {
    let d = TempDir::new("tomlok");
    d.write("tri.obj", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n");
    let p = d.write(
        "s.toml",
        r#"
[camera]
eye = [0.0, 1.0, 6.0]
[render]
width = 32
height = 24
samples = 4
shader = "phong"
[[light]]
type = "point"
position = [2.0, 4.0, 4.0]
intensity = 30.0
[[light]]
type = "ambient"
intensity = 0.2
[[material]]
name = "floor"
checker = { cells = 4 }
[[object]]
primitive = "plane"
material = "floor"
scale = 5.0
uv_scale = 5.0
[[object]]
obj = "tri.obj"
translate = [0.0, 1.0, 0.0]
"#,
    );
    let file = scene_file::load(&p).unwrap();
    let mut s = RenderSettings::new(8, 8);
    file.render.apply(&mut s, &p).unwrap();
    assert_eq!((s.width, s.height, s.samples.get()), (32, 24, 4));
    let f = Renderer::new(1).unwrap().render(&file.scene, &s).unwrap();
    assert_eq!(f.stats.rasterized, 3);
    assert!(f.pixels.iter().any(|p| p[0] > 0.05));
}

#[test]
fn png_is_written_atomically_and_a_bad_path_leaves_nothing() {
    let d = TempDir::new("png");
    let scene = nyquist_render::default_scene::scene().unwrap();
    let f = Renderer::new(1)
        .unwrap()
        .render(&scene, &RenderSettings::new(8, 8))
        .unwrap();
    let out = d.0.join("o.png");
    f.write_png(&out, nyquist_render::ColorMode::Managed)
        .unwrap();
    assert_eq!(image::open(&out).unwrap().width(), 8);
    let bad = d.0.join("no_such_dir").join("o.png");
    assert!(
        f.write_png(&bad, nyquist_render::ColorMode::Managed)
            .is_err()
    );
    assert_eq!(
        std::fs::read_dir(&d.0).unwrap().count(),
        1,
        "no temporary file left"
    );
}

#[test]
fn an_absolute_path_from_the_authors_machine_falls_back_to_the_file_name() {
    let d = TempDir::new("abs");
    tiny_png(&d.0.join("crate_1.jpg.png"));
    d.write(
        "a.mtl",
        "newmtl m\nmap_Kd C:\\Users\\someone\\Pictures\\CRATE_1.JPG.png\n",
    );
    let p = d.write(
        "a.obj",
        "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n",
    );
    let m = load_obj(&p, ColorSpace::Srgb).unwrap();
    assert!(m.materials[m.meshes[0].1].kd_texture.is_some());
}
