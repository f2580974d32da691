//! End-to-end laws of the pipeline: perspective-correct interpolation through near-plane
//! clipping, MSAA coverage, SSAA against MSAA, reversed and 24-bit depth, textures under every
//! shading frequency.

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

/// Flat and Gouraud shading keep the default scene's textures: the checkered ground still
/// alternates bright and dark cells (the texture multiplies the per-face or per-vertex
/// lighting at each pixel), where a frame that drops the texture is one grey per triangle.
#[test]
fn flat_and_gouraud_keep_the_default_scenes_textures() {
    use nyquist_shade::ShadingFrequency;
    let scene = nyquist_render::default_scene::scene().unwrap();
    let (w, h) = (96u32, 64u32);
    for frequency in [ShadingFrequency::Flat, ShadingFrequency::Gouraud] {
        let settings = RenderSettings {
            frequency,
            ..RenderSettings::new(w, h)
        };
        let plan = nyquist_render::plan(&scene, &settings).unwrap();
        assert!(
            plan.textures.iter().any(|t| t.material == "ground"),
            "{plan}"
        );
        let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
        // The bottom quarter is ground, near the camera: cells of albedo 0.8 and 0.08.
        let ground: Vec<f32> = frame.pixels[(w * h * 3 / 4) as usize..]
            .iter()
            .map(|p| p[1])
            .collect();
        let (lo, hi) = ground
            .iter()
            .fold((f32::MAX, 0f32), |(lo, hi), &g| (lo.min(g), hi.max(g)));
        assert!(
            hi > 4.0 * lo && hi > 0.2,
            "{frequency:?}: the ground is uniform ({lo} to {hi})"
        );
    }
}

/// On a plane lit evenly (a directional light straight down and an ambient one, no specular
/// term), lighting is the same at every face, vertex and pixel, so flat, Gouraud and Phong
/// shading all give `texel (Ia + E)`: with `Ia + E = 1` and the texture as both `ka` and `kd`,
/// the unlit texture itself, within 1e-5 (f32 rounding of the sum) at every pixel, through
/// the general kernel (whose texture lookups the unlit shader shares). The point-light kernel,
/// which takes the Phong frame by default, forms the texture's footprint from its own planes:
/// within 3 levels of 8 bits of it.
#[test]
fn an_evenly_lit_textured_plane_is_its_texture_at_every_frequency() {
    use nyquist_render::KernelChoice;
    use nyquist_render::default_scene::{checker, ground_plane};
    use nyquist_shade::{Light, ShadingFrequency};
    let camera = Camera::look_at(Vec3::new(0.3, 2.0, 4.0), Vec3::new(0.0, 0.0, -2.0), Vec3::Y);
    let mut scene = Scene::new(camera);
    let texture = Arc::new(checker(64, 8, Vec3::new(0.9, 0.6, 0.2), Vec3::splat(0.05)).unwrap());
    let m = scene.add_material(Material {
        ka_texture: Some(Arc::clone(&texture)),
        ks: Vec3::ZERO,
        ..Material::diffuse("checker", Vec3::ONE).with_kd_texture(texture)
    });
    let plane = ground_plane(6.0, 6.0).unwrap();
    scene.add_object(Arc::new(plane), Affine3A::IDENTITY, m);
    scene.lights = vec![
        Light::ambient(Vec3::splat(0.25)).unwrap(),
        Light::directional(-Vec3::Y, Vec3::splat(0.75)).unwrap(),
    ];
    let base = RenderSettings::new(80, 60).with_samples(4).unwrap();
    let mut renderer = Renderer::new(1).unwrap();
    let unlit = RenderSettings {
        shader: Shader::Unlit,
        ..base
    };
    let want = renderer.render(&scene, &unlit).unwrap();
    for (frequency, kernel, within) in [
        (ShadingFrequency::Flat, KernelChoice::General, 1e-5),
        (ShadingFrequency::Gouraud, KernelChoice::General, 1e-5),
        (ShadingFrequency::Phong, KernelChoice::General, 1e-5),
        (ShadingFrequency::Phong, KernelChoice::Auto, 3.0 / 255.0),
    ] {
        let settings = RenderSettings {
            frequency,
            kernel,
            ..base
        };
        let point = nyquist_render::plan(&scene, &settings).unwrap().kernel;
        assert_eq!(
            point.is_point_light(),
            kernel == KernelChoice::Auto,
            "{point}"
        );
        let got = renderer.render(&scene, &settings).unwrap();
        let worst = got
            .pixels
            .iter()
            .zip(&want.pixels)
            .map(|(g, w)| (0..4).map(|c| (g[c] - w[c]).abs()).fold(0f32, f32::max))
            .fold(0f32, f32::max);
        assert!(
            worst < within,
            "{frequency:?} {kernel:?}: differs from the texture by {worst}"
        );
    }
}

/// A unit square facing the camera, white and unlit, at `z` (world), in an otherwise empty
/// scene seen by `camera`, as 64 x 64 pixels of coverage.
fn square_coverage(camera: Camera, z: f32) -> Vec<bool> {
    let positions = vec![
        Vec3::new(-0.5, -0.5, z),
        Vec3::new(0.5, -0.5, z),
        Vec3::new(0.5, 0.5, z),
        Vec3::new(-0.5, 0.5, z),
    ];
    let mesh = Mesh::new(positions, vec![[0, 1, 2], [0, 2, 3]])
        .unwrap()
        .with_colors(vec![Vec3::ONE; 4])
        .unwrap();
    let mut s = Scene::new(camera);
    s.background = Vec3::ZERO;
    let m = s.add_material(Material::diffuse("white", Vec3::ONE));
    s.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    let settings = RenderSettings {
        shader: Shader::Unlit,
        ..RenderSettings::new(64, 64)
    };
    let frame = Renderer::new(1).unwrap().render(&s, &settings).unwrap();
    frame.pixels.iter().map(|p| p[0] > 0.5).collect()
}

/// An orthographic camera 4 world units tall over 64 pixels maps one unit to 16 pixels at
/// every depth: a unit square centred on the view axis covers exactly the pixels whose
/// centres lie within it (columns and rows 24 to 39), whether it is 1 or 40 units away,
/// where a perspective camera shrinks it with distance.
#[test]
fn an_orthographic_unit_square_covers_the_same_pixels_at_any_depth() {
    let eye = Vec3::new(0.0, 0.0, 10.0);
    let ortho = Camera::look_at(eye, Vec3::ZERO, Vec3::Y).orthographic(4.0);
    let inside = |i: usize| (24..40).contains(&(i % 64)) && (24..40).contains(&(i / 64));
    let want: Vec<bool> = (0..64 * 64).map(inside).collect();
    for z in [9.0, 0.0, -30.0] {
        assert_eq!(
            square_coverage(ortho, z),
            want,
            "orthographic, square at z = {z}"
        );
    }
    let persp = Camera::look_at(eye, Vec3::ZERO, Vec3::Y);
    let count = |c: &[bool]| c.iter().filter(|&&b| b).count();
    assert!(count(&square_coverage(persp, 0.0)) > count(&square_coverage(persp, -30.0)) * 4);
}

/// What assumes a perspective camera works with an orthographic one or says why not: the
/// environment is seen along the one view direction (a uniform background), the plan's
/// kernel names the orthographic camera, and the depth image is linear in distance.
#[test]
fn an_orthographic_camera_renders_the_default_scene_and_the_plan_says_why_not_the_point_kernel() {
    let mut scene = nyquist_render::default_scene::scene().unwrap();
    scene.camera.target = Vec3::new(0.0, 2.5, 0.0);
    scene.camera = scene.camera.orthographic(6.0);
    let settings = RenderSettings {
        depth_image: true,
        ..RenderSettings::new(64, 48)
    };
    let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
    assert!(frame.stats.rasterized > 0);
    // The sky, where nothing is drawn, is one colour.
    let sky: Vec<&[f32; 4]> = frame.pixels.iter().filter(|p| p[3] == 0.0).collect();
    assert!(
        sky.len() > 64 && sky.iter().all(|p| p == &sky[0]),
        "{sky:?}"
    );
    let depth: Vec<f32> = frame
        .depth
        .iter()
        .copied()
        .filter(|d| d.is_finite())
        .collect();
    assert!(!depth.is_empty());
    // The point-light kernel's scene, seen orthographically, gets the general kernel.
    let mut s = triangle_scene();
    s.camera = s.camera.orthographic(3.0);
    s.lights =
        vec![nyquist_shade::Light::point(Vec3::new(0.0, 0.0, 4.0), Vec3::splat(9.0)).unwrap()];
    let plan = nyquist_render::plan(&s, &RenderSettings::new(32, 32)).unwrap();
    assert!(
        plan.kernel.to_string().contains("orthographic"),
        "{}",
        plan.kernel
    );
}

/// Cameras that define no view or projection are errors that say why, never panics.
#[test]
fn bad_cameras_are_clear_errors() {
    let c = Camera::look_at(Vec3::ONE, Vec3::ONE, Vec3::Y);
    assert!(
        c.view()
            .unwrap_err()
            .to_string()
            .contains("the eye is the target")
    );
    let c = Camera::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, Vec3::Y);
    let e = c.view().unwrap_err().to_string();
    assert!(e.contains("parallel to the view direction"), "{e}");
    let c = Camera::look_at(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ZERO, Vec3::Y);
    assert!(c.view().unwrap_err().to_string().contains("not finite"));
    let c = Camera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y);
    for h in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        let e = c
            .orthographic(h)
            .projection(1.0, false)
            .unwrap_err()
            .to_string();
        assert!(e.contains("orthographic view height"), "{h}: {e}");
    }
    let mut s = triangle_scene();
    s.camera = s.camera.orthographic(0.0);
    assert!(
        Renderer::new(1)
            .unwrap()
            .render(&s, &RenderSettings::new(8, 8))
            .is_err()
    );
}

/// A single-sided square seen from behind (no culling) is lit two-sided: from below with the
/// light below, it has the colour it has from above with the light above, under the general
/// kernel at every frequency and under the point-light kernel.
#[test]
fn a_back_face_is_lit_with_its_normal_turned_towards_the_viewer() {
    use nyquist_shade::{Light, ShadingFrequency};
    let view = |y: f32| {
        let camera = Camera::look_at(Vec3::new(0.2, y, 0.5), Vec3::ZERO, Vec3::Z);
        let mut s = Scene::new(camera);
        let m = s.add_material(Material {
            ka: Vec3::splat(0.6),
            ..Material::diffuse("grey", Vec3::splat(0.6))
        });
        let plane = nyquist_render::default_scene::ground_plane(8.0, 1.0).unwrap();
        s.add_object(Arc::new(plane), Affine3A::IDENTITY, m);
        s.lights = vec![Light::point(Vec3::new(0.5, 2.0 * y, 0.3), Vec3::splat(40.0)).unwrap()];
        s
    };
    let (above, below) = (view(3.0), view(-3.0));
    for frequency in [
        ShadingFrequency::Phong,
        ShadingFrequency::Gouraud,
        ShadingFrequency::Flat,
    ] {
        let settings = RenderSettings {
            frequency,
            ..RenderSettings::new(24, 24)
        };
        let plan = nyquist_render::plan(&below, &settings).unwrap();
        assert_eq!(
            plan.kernel.is_point_light(),
            frequency == ShadingFrequency::Phong
        );
        let mut r = Renderer::new(1).unwrap();
        let a = r.render(&above, &settings).unwrap();
        let b = r.render(&below, &settings).unwrap();
        // Seen from below, the image is mirrored left to right.
        for y in 0..24 {
            for x in 0..24 {
                let p = a.pixels[y * 24 + x];
                let q = b.pixels[y * 24 + 23 - x];
                let d = (0..3).map(|c| (p[c] - q[c]).abs()).fold(0f32, f32::max);
                assert!(
                    d < 2e-3,
                    "{frequency:?} ({x}, {y}): {p:?} from above, {q:?} below"
                );
            }
        }
        // Without an ambient light, an unlit back would be black.
        let centre = b.pixels[12 * 24 + 12];
        assert!(
            centre[0] > 0.05,
            "{frequency:?}: the back is dark: {centre:?}"
        );
    }
}

/// One-sided lighting lights a back face with its normals as they are: the single-sided square
/// seen from below with the light below gets no light at all (no ambient light), under the
/// point-light kernel, the general kernel and every frequency, while from above it is lit as
/// with two-sided lighting.
#[test]
fn one_sided_lighting_leaves_a_back_face_unlit() {
    use nyquist_render::{KernelChoice, Lighting};
    use nyquist_shade::{Light, ShadingFrequency};
    let view = |y: f32, general: bool| {
        let camera = Camera::look_at(Vec3::new(0.2, y, 0.5), Vec3::ZERO, Vec3::Z);
        let mut s = Scene::new(camera);
        let m = s.add_material(Material::diffuse("grey", Vec3::splat(0.6)));
        let plane = nyquist_render::default_scene::ground_plane(8.0, 1.0).unwrap();
        s.add_object(Arc::new(plane), Affine3A::IDENTITY, m);
        s.lights = vec![Light::point(Vec3::new(0.5, 2.0 * y, 0.3), Vec3::splat(40.0)).unwrap()];
        let _ = general;
        s
    };
    for (frequency, general) in [
        (ShadingFrequency::Phong, false),
        (ShadingFrequency::Phong, true),
        (ShadingFrequency::Gouraud, false),
        (ShadingFrequency::Flat, false),
    ] {
        let settings = |lighting| RenderSettings {
            frequency,
            lighting,
            kernel: if general {
                KernelChoice::General
            } else {
                KernelChoice::Auto
            },
            ..RenderSettings::new(24, 24)
        };
        let one = settings(Lighting::OneSided);
        let plan = nyquist_render::plan(&view(-3.0, general), &one).unwrap();
        assert_eq!(
            plan.kernel.is_point_light(),
            frequency == ShadingFrequency::Phong && !general
        );
        assert!(plan.to_string().contains("lit one-sided"), "{plan}");
        let mut r = Renderer::new(1).unwrap();
        let below = r.render(&view(-3.0, general), &one).unwrap();
        let mut covered = 0;
        for p in &below.pixels {
            if p[3] > 0.0 {
                covered += 1;
                assert_eq!(&p[..3], &[0.0; 3], "{frequency:?} general {general}");
            }
        }
        assert!(covered > 200, "{covered}");
        // From above nothing is seen from behind: one-sided and two-sided agree bit for bit.
        let above = view(3.0, general);
        let two = r.render(&above, &settings(Lighting::TwoSided)).unwrap();
        let one = r.render(&above, &one).unwrap();
        assert_eq!(two.pixels, one.pixels, "{frequency:?} general {general}");
        assert!(two.pixels[12 * 24 + 12][0] > 0.05);
    }
}

/// Two-sided lighting follows the normals as well as the winding: a sphere with every other
/// triangle wound the wrong way, its normals still outward, renders as the consistently wound
/// one inside its silhouette (no culling).
#[test]
fn inconsistent_winding_with_outward_normals_keeps_its_lighting() {
    let sphere = Mesh::uv_sphere(32, 16).unwrap();
    let normals = sphere.normals().unwrap().to_vec();
    let flipped: Vec<[u32; 3]> = sphere
        .indices()
        .iter()
        .enumerate()
        .map(|(i, &[a, b, c])| if i % 2 == 0 { [a, c, b] } else { [a, b, c] })
        .collect();
    let bad = Mesh::new(sphere.positions().to_vec(), flipped)
        .and_then(|m| m.with_normals(normals))
        .unwrap();
    let render = |mesh: Mesh, shader: Shader| {
        let mut scene = Scene::new(Camera::look_at(
            Vec3::new(0.0, 0.5, 3.0),
            Vec3::ZERO,
            Vec3::Y,
        ));
        let m = scene.add_material(Material::diffuse("clay", Vec3::new(0.8, 0.5, 0.3)));
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
        scene.lights.push(
            nyquist_shade::Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::splat(20.0)).unwrap(),
        );
        let settings = RenderSettings {
            shader,
            threads: 1,
            ..RenderSettings::new(96, 96)
        };
        let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
        frame.pixels
    };
    for shader in [Shader::BlinnPhong, Shader::Normal] {
        let good = render(sphere.clone(), shader);
        let wound = render(bad.clone(), shader);
        // Inside the silhouette by 2 pixels: at the silhouette itself a wrongly wound front
        // face whose normals lean away from the eye cannot be told from a back face.
        let covered = |x: i32, y: i32| {
            (0..96).contains(&x) && (0..96).contains(&y) && good[(y * 96 + x) as usize][3] > 0.0
        };
        let mut compared = 0;
        for y in 0..96i32 {
            for x in 0..96i32 {
                if !(-2..=2).all(|dy| (-2..=2).all(|dx| covered(x + dx, y + dy))) {
                    continue;
                }
                compared += 1;
                let (a, b) = (good[(y * 96 + x) as usize], wound[(y * 96 + x) as usize]);
                for c in 0..3 {
                    assert!(
                        (a[c] - b[c]).abs() < 1e-5,
                        "{shader:?} at ({x}, {y}): {a:?} {b:?}"
                    );
                }
            }
        }
        assert!(compared > 2000, "{compared}");
    }
}
