//! Transparency through the renderer (`RenderSettings::transparency`), against an independent
//! reference: every sample's ray intersected with every triangle in f64, the hits composited
//! far to near with "over". The exact mode matches it; the sorted mode matches it where
//! whole-triangle order is right and is wrong where surfaces intersect or overlap cyclically.

use nyquist_geometry::Mesh;
use nyquist_raster::SampleCount;
use nyquist_render::glam::{Affine3A, DVec3, Vec3};
use nyquist_render::{
    Camera, Frame, Material, OutputFormat, RenderError, RenderSettings, Renderer, Scene, Shader,
    Transparency, plan, transparency_scene,
};
use nyquist_texture::{ColorSpace, Image2D, Texture2D};
use std::sync::Arc;

const W: u32 = 192;
const H: u32 = 96;

fn settings(transparency: Transparency, samples: u32) -> RenderSettings {
    RenderSettings {
        shader: Shader::Unlit,
        transparency,
        threads: 2,
        ..RenderSettings::new(W, H).with_samples(samples).unwrap()
    }
}

/// The ray of window point `(x, y)` of a `w x h` image of `camera` (origin, looking down -z,
/// +y up, as every scene here is set up): its direction.
fn ray(camera: &Camera, w: u32, h: u32, x: f64, y: f64) -> DVec3 {
    assert_eq!(camera.eye, Vec3::ZERO);
    let k = (f64::from(camera.fovy) / 2.0).tan();
    let aspect = f64::from(w) / f64::from(h);
    let nx = 2.0 * x / f64::from(w) - 1.0;
    let ny = 1.0 - 2.0 * y / f64::from(h);
    DVec3::new(nx * k * aspect, ny * k, -1.0)
}

/// Distance along `d` from the origin to triangle `t`, if the ray hits it (Moller-Trumbore).
fn hit(d: DVec3, t: [DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-14 {
        return None;
    }
    let s = -t[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let dist = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && dist > 0.0).then_some(dist)
}

/// The reference image: per sample, every hit (colour `kd`, alpha the opacity) composited far
/// to near over the background; samples averaged per pixel.
fn reference(scene: &Scene, samples: SampleCount) -> Vec<Vec3> {
    let tris: Vec<([DVec3; 3], usize)> = scene
        .objects
        .iter()
        .enumerate()
        .flat_map(|(k, o)| {
            let p = o.mesh.positions();
            o.mesh.indices().iter().map(move |t| {
                let v = t.map(|i| o.transform.transform_point3(p[i as usize].as_dvec3()));
                (v, k)
            })
        })
        .collect();
    let n = samples.get();
    let mut out = Vec::with_capacity((W * H) as usize);
    for y in 0..H {
        for x in 0..W {
            let mut sum = Vec3::ZERO;
            for s in 0..n {
                let (sx, sy) = samples.position(s);
                let d = ray(
                    &scene.camera,
                    W,
                    H,
                    f64::from(x) + f64::from(sx),
                    f64::from(y) + f64::from(sy),
                );
                let mut hits: Vec<(f64, usize)> = tris
                    .iter()
                    .filter_map(|&(t, k)| hit(d, t).map(|dist| (dist, k)))
                    .collect();
                hits.sort_by(|a, b| b.0.total_cmp(&a.0));
                // A ray through an edge two triangles of one surface share hits the surface
                // once.
                hits.dedup_by(|a, b| a.1 == b.1 && (a.0 - b.0).abs() < 1e-9 * a.0);
                let mut c = scene.background;
                for (_, k) in hits {
                    let m = &scene.materials[scene.objects[k].material];
                    c = m.kd * m.opacity + c * (1.0 - m.opacity);
                }
                sum += c;
            }
            out.push(sum / n as f32);
        }
    }
    out
}

/// RMSE over the colour channels, and the fraction of pixels off by more than 1/255.
fn error(frame: &Frame, reference: &[Vec3]) -> (f64, f64) {
    let mut se = 0.0f64;
    let mut off = 0usize;
    for (p, r) in frame.pixels.iter().zip(reference) {
        let d = Vec3::new(p[0], p[1], p[2]) - *r;
        se += f64::from(d.length_squared());
        off += usize::from(d.abs().max_element() > 1.0 / 255.0);
    }
    let n = reference.len() as f64;
    ((se / (3.0 * n)).sqrt(), off as f64 / n)
}

fn bits(frame: &Frame) -> Vec<u32> {
    frame.pixels.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn exact_transparency_matches_the_ray_traced_composite() {
    let scene = transparency_scene::scene().unwrap();
    let mut r = Renderer::new(2).unwrap();
    for samples in [1, 4] {
        let s = settings(Transparency::Exact, samples);
        let frame = r.render(&scene, &s).unwrap();
        let (rmse, off) = error(&frame, &reference(&scene, s.samples));
        // Measured: 1 sample, no pixel off; 4 samples RMSE 0.00053, 0.011% of pixels off by
        // more than 1/255 (edge samples: the rasterizer snaps vertices to 1/256 pixel).
        assert!(
            rmse < 1e-3 && off < 3e-4,
            "{samples}x: RMSE {rmse}, {off} off"
        );
    }
}

#[test]
fn sorted_transparency_is_wrong_where_surfaces_intersect_or_overlap_cyclically() {
    let scene = transparency_scene::scene().unwrap();
    let mut r = Renderer::new(2).unwrap();
    let s = settings(Transparency::Sorted, 4);
    let sorted = r.render(&scene, &s).unwrap();
    let reference = reference(&scene, s.samples);
    let (rmse, off) = error(&sorted, &reference);
    let exact = r.render(&scene, &settings(Transparency::Exact, 4)).unwrap();
    let (exact_rmse, _) = error(&exact, &reference);
    // Measured: RMSE 0.032, 2.1% of pixels off by more than 1/255.
    assert!(
        rmse > 0.02 && rmse > 20.0 * exact_rmse && off > 0.015,
        "sorted: RMSE {rmse}, {off} off"
    );
    // Both halves are wrong somewhere: the sticks (left) and the intersecting quads (right).
    let wrong_in = |x0: u32, x1: u32| {
        (0..H)
            .flat_map(|y| (x0..x1).map(move |x| (y * W + x) as usize))
            .filter(|&i| {
                let p = sorted.pixels[i];
                (Vec3::new(p[0], p[1], p[2]) - reference[i])
                    .abs()
                    .max_element()
                    > 0.05
            })
            .count()
    };
    assert!(wrong_in(0, W / 2) > 0 && wrong_in(W / 2, W) > 20);
}

/// Three half-transparent squares facing the camera at depths 3, 4 and 5, overlapping on
/// screen, submitted nearest first, over an opaque one at depth 6.
fn layered() -> Scene {
    let mut scene = Scene::new(
        Camera::look_at(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y).with_frustum(
            60f32.to_radians(),
            0.1,
            100.0,
        ),
    );
    for (i, (depth, colour, opacity)) in [
        (3.0f32, Vec3::X, 0.5f32),
        (4.0, Vec3::Y, 0.25),
        (5.0, Vec3::Z, 0.75),
        (6.0, Vec3::splat(0.5), 1.0),
    ]
    .into_iter()
    .enumerate()
    {
        let o = 0.3 * i as f32 - 0.45;
        let half = if i == 3 { 1.2 } else { 0.6 };
        let corners = [(-half, -half), (half, -half), (half, half), (-half, half)];
        let mesh = Mesh::new(
            corners
                .map(|(x, y)| Vec3::new((x + o) * depth / 3.0, (y + o) * depth / 3.0, -depth))
                .to_vec(),
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap();
        let m = scene
            .add_material(Material::diffuse(&format!("square {i}"), colour).with_opacity(opacity));
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    }
    scene
}

#[test]
fn layered_surfaces_sort_right_and_both_modes_agree_to_the_bit() {
    let scene = layered();
    let mut r = Renderer::new(2).unwrap();
    for samples in [1, 4] {
        let sorted = r
            .render(&scene, &settings(Transparency::Sorted, samples))
            .unwrap();
        let exact = r
            .render(&scene, &settings(Transparency::Exact, samples))
            .unwrap();
        assert_eq!(bits(&sorted), bits(&exact), "{samples}x");
        let (rmse, off) = error(
            &exact,
            &reference(&scene, SampleCount::new(samples).unwrap()),
        );
        // Measured: no pixel off at 1 and 4 samples.
        assert!(
            rmse < 1e-3 && off < 3e-4,
            "{samples}x: RMSE {rmse}, {off} off"
        );
    }
}

#[test]
fn threads_and_the_8_bit_output_do_not_change_the_composite() {
    let scene = transparency_scene::scene().unwrap();
    for mode in [Transparency::Sorted, Transparency::Exact] {
        let s = settings(mode, 4);
        let one = Renderer::new(1).unwrap().render(&scene, &s).unwrap();
        let two = Renderer::new(2).unwrap().render(&scene, &s).unwrap();
        assert_eq!(bits(&one), bits(&two), "{mode:?}");
        let rgba8 = Renderer::new(2)
            .unwrap()
            .render(
                &scene,
                &RenderSettings {
                    output: OutputFormat::Rgba8,
                    ..s
                },
            )
            .unwrap();
        assert_eq!(rgba8.to_rgba8(s.color), one.to_rgba8(s.color), "{mode:?}");
    }
}

#[test]
fn an_opaque_scene_has_no_transparent_pass() {
    let mut scene = layered();
    for m in &mut scene.materials {
        m.opacity = 1.0;
    }
    let s = settings(Transparency::Exact, 4);
    let p = plan(&scene, &s).unwrap();
    assert!(!p.passes.iter().any(|x| x.contains("transparent")), "{p}");
    let mut r = Renderer::new(2).unwrap();
    let exact = r.render(&scene, &s).unwrap();
    let sorted = r
        .render(&scene, &settings(Transparency::Sorted, 4))
        .unwrap();
    assert_eq!(bits(&exact), bits(&sorted));
    // With one transparent object the plan says so, and keeps the samples for it.
    scene.materials[0].opacity = 0.5;
    let p = plan(&scene, &s).unwrap();
    assert!(
        p.passes
            .iter()
            .any(|x| x.contains("transparent pass (1 object(s): square 0)")),
        "{p}"
    );
    assert!(
        p.buffers[0].name.contains("transparent pass reads it"),
        "{p}"
    );
}

#[test]
fn a_diffuse_texture_with_alpha_cuts_holes_in_its_surface() {
    // A 2x2 texture: alpha 0 in the left column, 255 in the right.
    let texels = vec![
        [200, 30, 30, 0],
        [30, 200, 30, 255],
        [30, 30, 200, 0],
        [200, 200, 30, 255],
    ];
    let tex = Texture2D::new(Image2D::from_rgba8(2, 2, texels, ColorSpace::Linear).unwrap());
    assert!(!tex.is_opaque());
    let mut scene = layered();
    let textured = Material::diffuse("cut-out", Vec3::ONE).with_kd_texture(Arc::new(tex));
    scene.materials[0] = textured;
    let plane = Mesh::plane();
    scene.objects[0].mesh = Arc::new(plane);
    scene.objects[0].transform = (Affine3A::from_translation(Vec3::new(0.0, 0.0, -2.0))
        * Affine3A::from_rotation_x(std::f32::consts::FRAC_PI_2))
    .as_daffine3();
    let s = RenderSettings {
        filter: nyquist_render::TextureFilter::Nearest,
        ..settings(Transparency::Sorted, 1)
    };
    let p = plan(&scene, &s).unwrap();
    assert!(p.passes.iter().any(|x| x.contains("cut-out")), "{p}");
    let with = Renderer::new(1).unwrap().render(&scene, &s).unwrap();
    scene.objects.remove(0);
    let without = Renderer::new(1).unwrap().render(&scene, &s).unwrap();
    // Where the texture's alpha is 0 the image is the one without the plane; where it is 1 the
    // texel's colour. The plane covers the middle of the image, its texel columns split at
    // x = W/2 (u runs along x).
    let at = |f: &Frame, x: u32, y: u32| f.pixels[(y * W + x) as usize];
    for y in [H / 2 - 10, H / 2 + 10] {
        let (left, right) = (W / 2 - 10, W / 2 + 10);
        assert_eq!(
            at(&with, left, y),
            at(&without, left, y),
            "hole at ({left}, {y})"
        );
        let c = at(&with, right, y);
        assert!(
            c[1] > 0.75 && c[2] < 0.2,
            "opaque texel at ({right}, {y}): {c:?}"
        );
    }
}

#[test]
fn the_fragment_budget_is_an_error_not_an_allocation() {
    let scene = transparency_scene::scene().unwrap();
    let s = RenderSettings {
        transparency_budget: 16 * 100,
        ..settings(Transparency::Exact, 4)
    };
    let e = Renderer::new(1).unwrap().render(&scene, &s).unwrap_err();
    assert!(matches!(e, RenderError::Limit(_)), "{e}");
    assert!(e.to_string().contains("transparent pass"), "{e}");
}

#[test]
fn lit_transparent_surfaces_take_the_general_kernel_and_keep_their_lighting() {
    let mut scene = layered();
    scene
        .lights
        .push(nyquist_shade::Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::splat(20.0)).unwrap());
    let s = RenderSettings {
        shader: Shader::BlinnPhong,
        ..settings(Transparency::Exact, 4)
    };
    let p = plan(&scene, &s).unwrap();
    assert!(!p.kernel.is_point_light(), "{}", p.kernel);
    let f = Renderer::new(2).unwrap().render(&scene, &s).unwrap();
    // The front square's centre: half its lit red over what is behind.
    let c = f.pixels[((H / 2) * W + W / 2) as usize];
    assert!(c.iter().all(|v| v.is_finite()) && c[0] > c[2], "{c:?}");
}
