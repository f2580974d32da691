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

/// A model of `faces` (each a quad of four corners, counter-clockwise seen from its front),
/// normals from the winding.
fn quads(faces: &[[[f32; 3]; 4]]) -> nyquist_render::obj::Model {
    use nyquist_geometry::Mesh;
    use nyquist_geometry::normals::NormalWeighting;
    use nyquist_render::glam::Vec3;
    let positions: Vec<Vec3> = faces
        .iter()
        .flatten()
        .map(|&p| Vec3::from_array(p))
        .collect();
    let indices = (0..faces.len() as u32)
        .flat_map(|f| [[4 * f, 4 * f + 1, 4 * f + 2], [4 * f, 4 * f + 2, 4 * f + 3]])
        .collect();
    let mesh = Mesh::new(positions, indices)
        .unwrap()
        .with_computed_normals(NormalWeighting::Area);
    nyquist_render::obj::Model {
        meshes: vec![(mesh, 0)],
        materials: vec![nyquist_render::Material::diffuse("m", Vec3::ONE)],
        warnings: Vec::new(),
    }
}

/// The walls of the box [-w, w] x [0, h] x [-d, d] facing inwards, without the +Z one when
/// `open`.
fn room(w: f32, h: f32, d: f32, open: bool) -> nyquist_render::obj::Model {
    let mut faces = vec![
        [[-w, 0.0, -d], [w, 0.0, -d], [w, h, -d], [-w, h, -d]], // back, facing +z
        [[-w, 0.0, d], [-w, 0.0, -d], [-w, h, -d], [-w, h, d]], // left, facing +x
        [[w, 0.0, -d], [w, 0.0, d], [w, h, d], [w, h, -d]],     // right, facing -x
        [[-w, 0.0, d], [w, 0.0, d], [w, 0.0, -d], [-w, 0.0, -d]], // floor, facing +y
        [[-w, h, -d], [w, h, -d], [w, h, d], [-w, h, d]],       // ceiling, facing -y
    ];
    if !open {
        faces.push([[w, 0.0, d], [-w, 0.0, d], [-w, h, d], [w, h, d]]); // front, facing -z
    }
    quads(&faces)
}

/// Auto-framing: a closed object and a box open to the front are seen from +Z (+Y up), the
/// open box from under its ceiling; a room closed on four sides is seen from inside, along
/// its longer axis.
#[test]
fn auto_framing_looks_from_the_front_or_from_inside_an_enclosure() {
    use nyquist_render::obj::{Framing, framing};
    let cube = {
        let mut m = room(1.0, 2.0, 1.0, false);
        m.meshes = vec![(nyquist_geometry::Mesh::cube(), 0)];
        m
    };
    assert_eq!(framing(&cube.meshes), Framing::Front);
    let s = framed_scene(cube).unwrap();
    let c = s.camera;
    assert!(c.eye.z > 1.5 && c.eye.x == 0.0 && c.eye.y > 0.0, "{c:?}");
    assert_eq!(
        (c.target, c.up),
        (
            nyquist_render::glam::Vec3::ZERO,
            nyquist_render::glam::Vec3::Y
        )
    );

    // The same model told it faces -Z or +X is seen from there, with its key light turned
    // along: the eye and the key on the same side, the key to the viewer's right.
    use nyquist_render::glam::Vec3;
    use nyquist_render::obj::{Front, framed_scene_facing};
    use nyquist_shade::LightKind;
    for (front, side, right) in [
        (Front::PosZ, Vec3::Z, Vec3::X),
        (Front::NegZ, -Vec3::Z, -Vec3::X),
        (Front::PosX, Vec3::X, -Vec3::Z),
        (Front::NegX, -Vec3::X, Vec3::Z),
    ] {
        let mut m = room(1.0, 2.0, 1.0, false);
        m.meshes = vec![(nyquist_geometry::Mesh::cube(), 0)];
        let s = framed_scene_facing(m, front).unwrap();
        let eye = s.camera.eye;
        assert!(eye.dot(side) > 1.5 && eye.y > 0.0, "{front:?}: {eye:?}");
        assert!((eye - side * eye.dot(side) - Vec3::Y * eye.y).length() < 1e-5);
        let key = s
            .lights
            .iter()
            .find_map(|l| match l.kind() {
                LightKind::Point { position, .. } => Some(position),
                _ => None,
            })
            .unwrap();
        assert!(
            key.dot(side) > 0.0 && key.dot(right) > 0.0,
            "{front:?}: {key:?}"
        );
        assert_eq!(Front::parse(front.name()), Some(front));
    }

    let open = room(1.0, 1.6, 1.0, true);
    assert_eq!(framing(&open.meshes), Framing::Front);
    let c = framed_scene(open).unwrap().camera;
    assert!(c.eye.z > 1.0 && c.eye.y <= 1.2 + 1e-5, "{c:?}");

    let closed = room(8.0, 3.0, 4.0, false);
    assert_eq!(framing(&closed.meshes), Framing::Inside);
    let c = framed_scene(closed).unwrap().camera;
    let inside = |v: f32, lo: f32, hi: f32| lo < v && v < hi;
    assert!(
        inside(c.eye.x, -8.0, 8.0) && inside(c.eye.y, 0.0, 3.0) && inside(c.eye.z, -4.0, 4.0),
        "{c:?}"
    );
    assert!(
        c.target.x < c.eye.x - 4.0,
        "looks along x, the longer axis: {c:?}"
    );
}

/// The real models, where ../shared/data has them: Sponza from inside, spot and the Cornell box
/// from the front.
#[test]
fn real_models_are_framed_by_the_rule() {
    use nyquist_render::obj::{Framing, framing};
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    for (file, want) in [
        ("sponza_dabrovic/sponza.obj", Framing::Inside),
        (
            "games101_a3/spot/spot_triangulated_good.obj",
            Framing::Front,
        ),
        ("cornell_box/mcguire/CornellBox-Sphere.obj", Framing::Front),
    ] {
        let path = data.join(file);
        if !path.exists() {
            eprintln!("skipped: {} is absent", path.display());
            continue;
        }
        let model = load_obj(&path, ColorSpace::Srgb).unwrap();
        assert_eq!(framing(&model.meshes), want, "{file}");
    }
}

/// `mtllib` without `usemtl` and faces whose winding disagrees are warnings naming the file
/// (and the line), returned beside the model; a clean file has none.
#[test]
fn mtllib_without_usemtl_and_inconsistent_winding_are_warnings() {
    let d = TempDir::new("warnings");
    d.write("m.mtl", "newmtl red\nKd 1 0 0\n");
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    let p = d.write("a.obj", format!("mtllib m.mtl\n{quad}f 1 2 3\nf 1 4 3\n"));
    let m = load_obj(&p, ColorSpace::Srgb).unwrap();
    let text: Vec<String> = m.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(m.warnings.len(), 2, "{text:?}");
    assert_eq!(
        (m.warnings[0].path.as_path(), m.warnings[0].line),
        (p.as_path(), Some(1))
    );
    assert!(text[0].contains("no usemtl"), "{text:?}");
    assert!(
        text[1].contains("1 edge is used twice in the same direction"),
        "{text:?}"
    );
    let p = d.write(
        "b.obj",
        format!("mtllib m.mtl\nusemtl red\n{quad}f 1 2 3\nf 1 3 4\n"),
    );
    assert_eq!(load_obj(&p, ColorSpace::Srgb).unwrap().warnings, Vec::new());
    // A scene file passes on the warnings of the models it loads.
    let s = d.write(
        "s.toml",
        "[camera]\neye = [0.0, 0.0, 3.0]\n[[object]]\nobj = \"a.obj\"\n",
    );
    assert_eq!(scene_file::load(&s).unwrap().warnings.len(), 2);
}

/// MTL `Ke` and a scene file's `emission` add emitted light: with no light at all, a surface
/// shows its emission, under every frequency; a negative emission is an error.
#[test]
fn mtl_ke_and_scene_file_emission_are_emitted_light() {
    use nyquist_shade::ShadingFrequency;
    let d = TempDir::new("emission");
    d.write(
        "m.mtl",
        "newmtl lamp\nKd 0 0 0\nKs 0 0 0\nKe 0.5 0.25 0.125\n",
    );
    let p = d.write(
        "lamp.obj",
        "mtllib m.mtl\nusemtl lamp\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n",
    );
    let model = load_obj(&p, ColorSpace::Srgb).unwrap();
    assert_eq!(model.materials[0].emission.to_array(), [0.5, 0.25, 0.125]);
    let s = d.write(
        "s.toml",
        "[camera]\neye = [0.0, 0.0, 3.0]\n[[material]]\nname = \"glow\"\nkd = 0.0\nks = 0.0\n\
         emission = [0.2, 0.4, 0.6]\n[[object]]\nprimitive = \"cube\"\nmaterial = \"glow\"\n",
    );
    let file = scene_file::load(&s).unwrap();
    for frequency in [
        ShadingFrequency::Phong,
        ShadingFrequency::Gouraud,
        ShadingFrequency::Flat,
    ] {
        let settings = RenderSettings {
            frequency,
            ..RenderSettings::new(16, 16)
        };
        let frame = Renderer::new(1)
            .unwrap()
            .render(&file.scene, &settings)
            .unwrap();
        let c = frame.pixels[8 * 16 + 8];
        let want = [0.2, 0.4, 0.6];
        assert!(
            (0..3).all(|i| (c[i] - want[i]).abs() < 1e-3),
            "{frequency:?}: {c:?}"
        );
    }
    let bad = d.write(
        "bad.toml",
        "[camera]\neye = [0.0, 0.0, 3.0]\n[[material]]\nname = \"glow\"\nemission = -1.0\n\
         [[object]]\nprimitive = \"cube\"\nmaterial = \"glow\"\n",
    );
    let e = scene_file::load(&bad).unwrap_err().to_string();
    assert!(
        e.contains("bad.toml:3") && e.contains("emission must be finite and >= 0"),
        "{e}"
    );
}

/// A scene file's orthographic camera: a view height, or by default what a 45-degree
/// perspective sees at the target; a height without `projection = "orthographic"`, a `fov`
/// with it, an unknown projection and a bad height are errors naming the file and line.
#[test]
fn scene_file_orthographic_camera() {
    use nyquist_render::Projection;
    let d = TempDir::new("ortho");
    let scene = |camera: &str| {
        d.write(
            "s.toml",
            format!(
                "[camera]\neye = [0.0, 0.0, 4.0]\n{camera}\n[[material]]\nname = \"m\"\n\
                 [[object]]\nprimitive = \"cube\"\nmaterial = \"m\"\n"
            ),
        )
    };
    let f = scene_file::load(&scene("projection = \"orthographic\"\nheight = 3.0")).unwrap();
    assert_eq!(
        f.scene.camera.projection,
        Projection::Orthographic { height: 3.0 }
    );
    let f = scene_file::load(&scene("projection = \"orthographic\"")).unwrap();
    let Projection::Orthographic { height } = f.scene.camera.projection else {
        panic!("{:?}", f.scene.camera);
    };
    assert!(
        (height - 8.0 * 22.5f32.to_radians().tan()).abs() < 1e-5,
        "{height}"
    );
    for (camera, message) in [
        (
            "height = 3.0",
            "height applies to projection = \"orthographic\" only",
        ),
        (
            "projection = \"orthographic\"\nfov = 30.0",
            "fov applies to a perspective camera",
        ),
        (
            "projection = \"fisheye\"",
            "projection = 'fisheye' is not perspective or orthographic",
        ),
        (
            "projection = \"orthographic\"\nheight = -1.0",
            "orthographic view height -1",
        ),
    ] {
        let e = scene_file::load(&scene(camera)).unwrap_err().to_string();
        assert!(
            e.contains("s.toml:1: [camera]") && e.contains(message),
            "{camera}: {e}"
        );
    }
}

#[test]
fn mtl_dissolve_and_transparency_set_the_opacity() {
    let d = TempDir::new("dissolve");
    d.write(
        "m.mtl",
        "newmtl half\nd 0.5\nnewmtl tr\nTr 0.25\nnewmtl both\nd 0.9\nTr 0.9\nnewmtl solid\nKd 1 1 1\n",
    );
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
               usemtl half\nf 1 2 3\nusemtl tr\nf 1 3 4\nusemtl both\nf 1 2 4\nusemtl solid\nf 2 3 4\n";
    let m = load_obj(&d.write("m.obj", obj), ColorSpace::Srgb).unwrap();
    let opacity = |name: &str| m.materials.iter().find(|x| x.name == name).unwrap().opacity;
    assert_eq!(opacity("half"), 0.5);
    assert_eq!(opacity("tr"), 0.75);
    assert_eq!(opacity("both"), 0.9, "d wins over Tr");
    assert_eq!(opacity("solid"), 1.0);
}

#[test]
fn a_scene_files_opacity_and_transparency_reach_the_frame() {
    let d = TempDir::new("opacity");
    let p = d.write(
        "s.toml",
        "[camera]\neye = [0.0, 2.0, 5.0]\n\n[render]\ntransparency = \"exact\"\n\n\
         [[material]]\nname = \"glass\"\nopacity = 0.25\n\n\
         [[object]]\nprimitive = \"plane\"\nmaterial = \"glass\"\n",
    );
    let loaded = scene_file::load(&p).unwrap();
    assert_eq!(loaded.scene.materials[0].opacity, 0.25);
    let mut s = RenderSettings::new(32, 32);
    loaded.render.apply(&mut s, &p).unwrap();
    assert_eq!(s.transparency, nyquist_render::Transparency::Exact);
    let plan = nyquist_render::plan(&loaded.scene, &s).unwrap();
    assert!(
        plan.passes.iter().any(|x| x.contains("transparent pass")),
        "{plan}"
    );
}

#[test]
fn a_scene_files_kernel_reaches_the_plan() {
    let d = TempDir::new("kernel");
    let scene = "[camera]\neye = [0.0, 0.0, 5.0]\n\n[render]\nwidth = 32\nheight = 24\n\
                 [[light]]\ntype = \"point\"\nposition = [2.0, 3.0, 4.0]\nintensity = 20.0\n\
                 [[material]]\nname = \"m\"\nkd = 0.8\n\
                 [[object]]\nprimitive = \"sphere\"\nmaterial = \"m\"\n";
    let auto = d.write("auto.toml", scene);
    let general = d.write(
        "general.toml",
        scene.replace("[render]\n", "[render]\nkernel = \"general\"\n"),
    );
    let kernel_of = |p: &std::path::Path| {
        let loaded = scene_file::load(p).unwrap();
        let mut s = RenderSettings::new(8, 8);
        loaded.render.apply(&mut s, p).unwrap();
        let plan = nyquist_render::plan(&loaded.scene, &s).unwrap().to_string();
        (s.kernel, plan.contains("fragment kernel: general"))
    };
    assert_eq!(
        kernel_of(&auto),
        (nyquist_render::KernelChoice::Auto, false)
    );
    assert_eq!(
        kernel_of(&general),
        (nyquist_render::KernelChoice::General, true)
    );
}
