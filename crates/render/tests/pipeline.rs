//! End-to-end laws of the pipeline: perspective-correct interpolation through near-plane
//! clipping, MSAA coverage, SSAA against MSAA, reversed and 24-bit depth.

use nyquist_geometry::Mesh;
use nyquist_raster::DepthFormat;
use nyquist_render::glam::{Affine3A, Mat4, Vec3, Vec4};
use nyquist_render::{Antialias, Camera, Material, RenderSettings, Renderer, Scene, Shader};
use std::sync::Arc;

/// A 20 x 20 plane at y = 0 whose vertex colors are a linear function of position, seen by a
/// camera 1 unit above it whose near plane cuts through the plane's near triangles.
fn colored_plane() -> (Scene, impl Fn(Vec3) -> Vec3) {
    let color = |p: Vec3| Vec3::new((p.x + 10.0) / 20.0, (p.z + 10.0) / 20.0, 0.5);
    let positions = vec![
        Vec3::new(-10.0, 0.0, 10.0),
        Vec3::new(10.0, 0.0, 10.0),
        Vec3::new(10.0, 0.0, -10.0),
        Vec3::new(-10.0, 0.0, -10.0),
    ];
    let colors = positions.iter().map(|&p| color(p)).collect();
    let mesh = Mesh::new(positions, vec![[0, 1, 2], [0, 2, 3]])
        .unwrap()
        .with_colors(colors)
        .unwrap();
    let camera = Camera::look_at(Vec3::new(0.5, 1.0, 0.0), Vec3::new(0.0, 0.0, -5.0), Vec3::Y)
        .with_frustum(70f32.to_radians(), 0.5, 100.0);
    let mut s = Scene::new(camera);
    let m = s.add_material(Material::diffuse("vc", Vec3::ONE));
    s.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    (s, color)
}

#[test]
fn attributes_are_perspective_correct_through_near_plane_clipping() {
    let (scene, color) = colored_plane();
    let (w, h) = (48u32, 40u32);
    let settings = RenderSettings {
        shader: Shader::Unlit,
        ..RenderSettings::new(w, h)
    };
    let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    assert!(
        frame.stats.rasterized > 2,
        "the near triangles were clipped: {:?}",
        frame.stats
    );
    let view = Mat4::from(scene.camera.view().unwrap());
    let proj = scene.camera.projection(w as f32 / h as f32, false).unwrap();
    let inv = (proj * view).inverse();
    let (mut checked, mut worst) = (0, 0.0f32);
    for j in 0..h {
        for i in 0..w {
            // The ray through the pixel centre, intersected with y = 0.
            let ndc_x = (i as f32 + 0.5) / w as f32 * 2.0 - 1.0;
            let ndc_y = 1.0 - (j as f32 + 0.5) / h as f32 * 2.0;
            let a = inv * Vec4::new(ndc_x, ndc_y, 0.0, 1.0);
            let b = inv * Vec4::new(ndc_x, ndc_y, 1.0, 1.0);
            let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
            let t = a.y / (a.y - b.y);
            let px = frame.pixels[(j * w + i) as usize];
            if !(0.0..=1.0).contains(&t) {
                assert_eq!(px[3], 0.0, "pixel ({i}, {j}) sees the sky");
                continue;
            }
            let hit = a + (b - a) * t;
            if hit.x.abs() > 9.9 || hit.z.abs() > 9.9 {
                continue; // too close to the plane's edge to say
            }
            let want = color(hit);
            let got = Vec3::new(px[0], px[1], px[2]);
            worst = worst.max((got - want).abs().max_element());
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked}");
    assert!(worst < 2e-3, "worst color error {worst}");
}

fn triangle_scene() -> Scene {
    let mut s = Scene::new(Camera::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        Vec3::Y,
    ));
    let m = s.add_material(Material::diffuse("white", Vec3::ONE));
    let tri = Mesh::new(
        vec![
            Vec3::new(-1.0, -0.9, 0.0),
            Vec3::new(1.1, -0.7, 0.0),
            Vec3::new(-0.2, 1.0, 0.0),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap();
    s.add_object(Arc::new(tri), Affine3A::IDENTITY, m);
    s.background = Vec3::ZERO;
    s
}

#[test]
fn msaa_alpha_is_coverage_and_ssaa_agrees_on_a_constant_color() {
    let scene = triangle_scene();
    let mut r = Renderer::new(1).unwrap();
    let base = RenderSettings {
        shader: Shader::Unlit,
        ..RenderSettings::new(24, 24)
    };
    for n in [2, 4, 8, 16] {
        let msaa = r.render(&scene, &base.with_samples(n).unwrap()).unwrap();
        let ssaa = r
            .render(
                &scene,
                &RenderSettings {
                    antialias: Antialias::Ssaa,
                    ..base.with_samples(n).unwrap()
                },
            )
            .unwrap();
        let mut partial = 0;
        for (a, b) in msaa.pixels.iter().zip(&ssaa.pixels) {
            assert_eq!(
                a, b,
                "{n} samples: a constant color resolves the same either way"
            );
            // White on black: the resolved value is the covered fraction.
            assert!((a[0] - a[3]).abs() < 1e-6);
            let k = a[3] * n as f32;
            assert!((k - k.round()).abs() < 1e-4, "alpha is a multiple of 1/{n}");
            partial += usize::from(a[3] > 0.0 && a[3] < 1.0);
        }
        assert!(partial > 10, "{n} samples: edges are antialiased");
    }
}

#[test]
fn depth_formats_and_reversed_depth_give_the_same_picture() {
    let scene = nyquist_render::default_scene::scene().unwrap();
    let mut r = Renderer::new(2).unwrap();
    let base = RenderSettings::new(40, 30);
    let reference = r.render(&scene, &base).unwrap();
    for (format, reversed) in [(DepthFormat::Float32, true), (DepthFormat::Unorm24, false)] {
        let s = RenderSettings {
            depth_format: format,
            reversed_depth: reversed,
            ..base
        };
        let f = r.render(&scene, &s).unwrap();
        let differ = f
            .pixels
            .iter()
            .zip(&reference.pixels)
            .filter(|(a, b)| (0..3).any(|c| (a[c] - b[c]).abs() > 1e-3))
            .count();
        assert!(
            differ <= 6,
            "{format:?} reversed={reversed}: {differ} pixels differ"
        );
    }
}

#[test]
fn the_frame_keeps_a_depth_image_only_when_asked_and_the_pixels_agree_either_way() {
    let (scene, _) = colored_plane();
    let mut r = Renderer::new(2).unwrap();
    for samples in [1, 4] {
        let base = RenderSettings {
            shader: Shader::Unlit,
            ..RenderSettings::new(40, 30).with_samples(samples).unwrap()
        };
        let transient = r.render(&scene, &base).unwrap();
        assert!(transient.depth.is_empty());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("depth.png");
        assert!(transient.write_depth_png(&path).is_err());
        assert!(!path.exists());
        let kept = RenderSettings {
            depth_image: true,
            ..base
        };
        let with_depth = r.render(&scene, &kept).unwrap();
        assert_eq!(with_depth.depth.len(), 40 * 30);
        assert!(with_depth.depth.iter().any(|z| z.is_finite()));
        with_depth.write_depth_png(&path).unwrap();
        assert_eq!(transient.pixels, with_depth.pixels, "{samples} samples");
        // A recycled buffer gives the same frame as a fresh one.
        r.recycle(with_depth);
        assert_eq!(r.render(&scene, &base).unwrap().pixels, transient.pixels);
    }
}
