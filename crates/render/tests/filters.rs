//! Every texture filter by name, through the renderer: a checkered plane seen at a grazing
//! angle, each filter against a supersampled reference of the same plane (bilinear lookups at
//! 4 x 4 times the size with 16x SSAA: 256 samples a pixel), with stated bounds; what each
//! filter builds; the scene file's and the setting's errors.

use nyquist_geometry::Mesh;
use nyquist_render::glam::{Affine3A, Vec2, Vec3};
use nyquist_render::reference::supersampled;
use nyquist_render::{
    Camera, Material, RenderSettings, Renderer, Scene, Shader, TextureFilter, default_scene, plan,
    scene_file,
};
use nyquist_texture::Prefilter;
use std::sync::Arc;

const W: u32 = 96;
const H: u32 = 54;

/// A 24 x 24 plane at y = 0 from z = 1 to z = -23, its checker repeating every 2 units, seen
/// from 1 unit above looking 6 degrees down: magnified at the bottom rows, minified up to tens
/// of texels a pixel near the horizon, anisotropic throughout.
fn plane_scene() -> Scene {
    let texture = Arc::new(
        default_scene::checker(128, 8, Vec3::splat(0.8), Vec3::splat(0.05)).expect("checker"),
    );
    let (x0, x1, z0, z1) = (-12.0f32, 12.0, 1.0, -23.0);
    let uv = |x: f32, z: f32| Vec2::new((x - x0) / 2.0, (z0 - z) / 2.0);
    let corners = [(x0, z0), (x1, z0), (x1, z1), (x0, z1)];
    let mesh = Mesh::new(
        corners.map(|(x, z)| Vec3::new(x, 0.0, z)).to_vec(),
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .and_then(|m| m.with_normals(vec![Vec3::Y; 4]))
    .and_then(|m| m.with_uvs(corners.map(|(x, z)| uv(x, z)).to_vec()))
    .expect("plane");
    let camera = Camera::look_at(Vec3::new(0.0, 1.0, 1.0), Vec3::new(0.0, 0.0, -8.0), Vec3::Y);
    let mut scene = Scene::new(camera);
    let m = scene.add_material(Material::diffuse("checker", Vec3::ONE).with_kd_texture(texture));
    scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    scene
}

fn settings(filter: TextureFilter) -> RenderSettings {
    RenderSettings {
        shader: Shader::Unlit,
        filter,
        threads: 2,
        ..RenderSettings::new(W, H)
    }
}

/// RMSE of the red channel over the pixels the reference sees the plane in (not the
/// background, black both ways) and below `max_row`.
fn rmse(image: &[[f32; 4]], reference: &[[f32; 4]], max_row: u32) -> f64 {
    let mut sum = 0.0f64;
    let mut n = 0usize;
    for (k, (p, q)) in image.iter().zip(reference).enumerate() {
        if (k as u32) / W >= max_row || q[0] <= 0.0 {
            continue;
        }
        sum += f64::from(p[0] - q[0]).powi(2);
        n += 1;
    }
    assert!(n > 1000, "{n} pixels compared");
    (sum / n as f64).sqrt()
}

#[test]
fn every_filter_renders_within_its_bound_of_the_supersampled_plane() {
    let scene = plane_scene();
    let mut renderer = Renderer::new(2).unwrap();
    let reference =
        supersampled(&mut renderer, &scene, &settings(TextureFilter::Bilinear), 4).unwrap();
    // The largest RMSE each filter may have: about 1.4 times today's figure (nearest 0.194,
    // bilinear 0.182, bicubic 0.189, the GL mip modes 0.104 / 0.074 / 0.097 / 0.071, ripmap and
    // SAT 0.051, aniso 2 to 16 0.041 to 0.027, EWA 0.048).
    let bounds: [(TextureFilter, f64); 14] = [
        (TextureFilter::Nearest, 0.27),
        (TextureFilter::Bilinear, 0.26),
        (TextureFilter::Bicubic, 0.27),
        (TextureFilter::NearestMipNearest, 0.15),
        (TextureFilter::LinearMipNearest, 0.11),
        (TextureFilter::NearestMipLinear, 0.14),
        (TextureFilter::Trilinear, 0.1),
        (TextureFilter::Ripmap, 0.075),
        (TextureFilter::SummedArea, 0.075),
        (TextureFilter::Anisotropic(2), 0.06),
        (TextureFilter::Anisotropic(4), 0.045),
        (TextureFilter::Anisotropic(8), 0.04),
        (TextureFilter::Anisotropic(16), 0.04),
        (TextureFilter::Ewa, 0.07),
    ];
    let mut errors = Vec::new();
    for (filter, bound) in bounds {
        let frame = renderer.render(&scene, &settings(filter)).unwrap();
        assert!(
            frame.pixels.iter().flatten().all(|v| v.is_finite()),
            "{filter:?}"
        );
        let e = rmse(&frame.pixels, &reference, H);
        eprintln!("{:<24} RMSE {e:.4} (bound {bound})", format!("{filter:?}"));
        assert!(e <= bound, "{filter:?}: RMSE {e:.4} over {bound}");
        errors.push((filter, e));
    }
    let get = |f: TextureFilter| errors.iter().find(|e| e.0 == f).unwrap().1;
    // The course's overblur, and what fixes it: every filter that reads a prefiltered
    // structure beats the base level's aliasing, and more probes never hurt.
    for f in [
        TextureFilter::Trilinear,
        TextureFilter::Ripmap,
        TextureFilter::SummedArea,
        TextureFilter::Anisotropic(16),
        TextureFilter::Ewa,
    ] {
        assert!(get(f) < get(TextureFilter::Bilinear), "{f:?}");
    }
    assert!(get(TextureFilter::Anisotropic(16)) < get(TextureFilter::Trilinear));
    assert!(get(TextureFilter::Anisotropic(16)) <= get(TextureFilter::Anisotropic(2)) + 1e-6);
}

#[test]
fn each_filter_builds_what_it_reads_and_the_plan_says_so() {
    let scene = plane_scene();
    for (filter, prefilter) in [
        (TextureFilter::Nearest, Prefilter::None),
        (TextureFilter::Bicubic, Prefilter::None),
        (TextureFilter::NearestMipNearest, Prefilter::MipPyramid),
        (TextureFilter::Ripmap, Prefilter::Ripmap),
        (TextureFilter::SummedArea, Prefilter::SummedAreaTable),
        (TextureFilter::Anisotropic(4), Prefilter::MipPyramid),
    ] {
        let p = plan(&scene, &settings(filter)).unwrap();
        assert_eq!(p.textures[0].prefilter, prefilter, "{filter:?}\n{p}");
        let text = p.to_string();
        if prefilter != Prefilter::None {
            assert!(text.contains(prefilter.name()), "{filter:?}\n{text}");
        }
    }
}

#[test]
fn every_name_parses_and_max_anisotropy_applies_only_to_aniso() {
    for f in TextureFilter::ALL {
        assert_eq!(TextureFilter::parse(f.name()), Some(f));
    }
    let s = |n| TextureFilter::Anisotropic(16).with_max_anisotropy(n);
    assert_eq!(s(1).unwrap(), TextureFilter::Anisotropic(1));
    assert!(s(0).is_err() && s(17).is_err());
    let e = TextureFilter::Ewa.with_max_anisotropy(4).unwrap_err();
    assert!(e.to_string().contains("aniso"), "{e}");
}

fn scene_settings(render: &str) -> Result<RenderSettings, String> {
    let dir = std::env::temp_dir().join(format!("nyquist-filters-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("s{}.toml", render.len()));
    let text = format!(
        "[camera]\neye = [0.0, 1.0, 3.0]\n\n[render]\n{render}\n\n[[material]]\nname = \"m\"\n\n\
         [[object]]\nprimitive = \"plane\"\nmaterial = \"m\"\n"
    );
    std::fs::write(&path, text).unwrap();
    let mut s = RenderSettings::new(8, 8);
    let result = scene_file::load(&path)
        .and_then(|file| file.render.apply(&mut s, &path))
        .map_err(|e| e.to_string());
    let _ = std::fs::remove_file(&path);
    result.map(|()| s)
}

#[test]
fn scene_files_name_every_filter_and_the_anisotropy_limit() {
    let s = scene_settings("filter = \"sat\"").unwrap();
    assert_eq!(s.filter, TextureFilter::SummedArea);
    let s = scene_settings("filter = \"nearest-mipmap-linear\"").unwrap();
    assert_eq!(s.filter, TextureFilter::NearestMipLinear);
    let s = scene_settings("filter = \"aniso\"\nmax_aniso = 4").unwrap();
    assert_eq!(s.filter, TextureFilter::Anisotropic(4));
    let e = scene_settings("filter = \"trilinear\"\nmax_aniso = 4").unwrap_err();
    assert!(e.contains("max_aniso") && e.contains(":4"), "{e}");
    let e = scene_settings("filter = \"cubic\"").unwrap_err();
    assert!(e.contains("ripmap") && e.contains("sat"), "{e}");
}
