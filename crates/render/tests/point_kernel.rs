//! The plan's point-light kernel: which scenes get it, and that it draws what the general kernel
//! draws. The benchmark scenes are ordinary scenes, so they are the test scenes here.

use nyquist_render::bench_scene::{BACKGROUND, BenchScene};
use nyquist_render::glam::Vec3;
use nyquist_render::{
    Frame, KernelChoice, OutputFormat, RenderSettings, Renderer, SampleFormat, Scene, plan,
};
use nyquist_shade::Light;

fn render(scene: &Scene, settings: &RenderSettings, threads: usize) -> Frame {
    Renderer::new(threads)
        .unwrap()
        .render(scene, settings)
        .unwrap()
}

fn rgba8(frame: &Frame, settings: &RenderSettings) -> Vec<[u8; 4]> {
    frame
        .to_rgba8(settings.color)
        .chunks(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect()
}

/// The same settings with the general kernel asked for.
fn general(settings: &RenderSettings) -> RenderSettings {
    RenderSettings {
        kernel: KernelChoice::General,
        ..*settings
    }
}

/// `scene` lit besides by a coloured directional light and a coloured point light, in front of
/// the default scene's sky (an environment map): the default scene's kinds of light.
fn sunlit(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.lights
        .push(Light::directional(Vec3::new(0.6, -1.0, -0.4), Vec3::new(0.5, 0.45, 0.4)).unwrap());
    s.lights
        .push(Light::point(Vec3::new(-2.0, 1.0, 2.0), Vec3::new(3.0, 2.0, 1.0)).unwrap());
    let sky = nyquist_render::default_scene::sky().unwrap();
    s.environment = Some(nyquist_render::EnvironmentMap::LatLong(
        std::sync::Arc::new(sky),
    ));
    s
}

#[test]
fn the_benchmark_scenes_get_the_point_light_kernel_and_others_do_not() {
    for b in [BenchScene::S1, BenchScene::S1x4, BenchScene::S2] {
        let (scene, settings) = b.scene(false).unwrap();
        let p = plan(&scene, &settings).unwrap();
        assert!(p.kernel.is_point_light(), "{b:?}: {}", p.kernel);
        let general = plan(&scene, &general(&settings)).unwrap();
        assert!(!general.kernel.is_point_light());
        assert!(general.kernel.to_string().contains("as the settings ask"));
    }
    let (textured, settings) = BenchScene::S2.scene(true).unwrap();
    assert!(plan(&textured, &settings).unwrap().kernel.is_point_light());
    // A constant ka beside a textured kd, a constant ka that is not kd, and several point
    // lights: still the point-light kernel, which says so.
    let mut own_ka = textured.clone();
    own_ka.materials[0].ka_texture = None;
    kernel_says(
        &own_ka,
        &settings,
        true,
        "1 textured material, a constant ka of its own",
    );
    let mut other = textured.clone();
    other.materials[0].ka_texture = Some(checker());
    kernel_says(&other, &settings, false, "different textures");
    let (scene, settings) = BenchScene::S2.scene(false).unwrap();
    let two = busier(&scene, 1);
    let own = "3 point lights, 1 untextured material, a constant ka of its own";
    kernel_says(&two, &settings, true, own);
    let own = "2 untextured materials, a grey or coloured ks, a constant ka of its own";
    kernel_says(&two_materials(&two, false), &settings, true, own);
    let mut mixed = two_materials(&two, false);
    mixed.materials[1].kd_texture = Some(checker());
    kernel_says(
        &mixed,
        &settings,
        true,
        "1 textured and 1 untextured materials, a grey or coloured ks",
    );
    let mut many = scene;
    for i in 0..8 {
        many.lights
            .push(Light::point(Vec3::splat(i as f32), Vec3::splat(1.0)).unwrap());
    }
    kernel_says(&many, &settings, false, "more than 8 lights");
    // Directional and coloured lights, and an environment map behind.
    let sun = sunlit(&BenchScene::S2.scene(false).unwrap().0);
    kernel_says(
        &sun,
        &settings,
        true,
        "2 point and 1 directional light (2 coloured), 1 untextured material, ka = kd, \
         the environment map behind",
    );
}

/// The plan gives `scene` the point-light kernel (or not, `point` false) and says `what`.
fn kernel_says(scene: &Scene, settings: &RenderSettings, point: bool, what: &str) {
    let kernel = plan(scene, settings).unwrap().kernel;
    assert_eq!(kernel.is_point_light(), point, "{kernel}");
    assert!(kernel.to_string().contains(what), "{kernel}");
}

/// Another texture than the scene's (a different `Arc`).
fn checker() -> std::sync::Arc<nyquist_texture::Texture2D> {
    let texture = nyquist_render::default_scene::checker(8, 2, Vec3::ONE, Vec3::ZERO).unwrap();
    std::sync::Arc::new(texture)
}

/// `scene` with a second object of a second material in front of the first (a small sphere
/// over the big one's upper left, so that runs of pixels cross from one material to the other),
/// with a coloured ks: a textured one (another texture, and a ka of its own) when `textured`.
fn two_materials(scene: &Scene, textured: bool) -> Scene {
    use nyquist_render::Material;
    let mut s = scene.clone();
    let glossy = s.add_material(Material {
        ks: Vec3::new(0.5, 0.3, 0.1),
        shininess: 12.0,
        kd_texture: textured.then(checker),
        ..Material::diffuse("glossy", Vec3::new(0.2, 0.5, 0.9))
    });
    let ball = std::sync::Arc::new(nyquist_geometry::Mesh::uv_sphere(32, 16).unwrap());
    let at = nyquist_math::affine3::translation(Vec3::new(-0.3, 0.35, 1.3))
        * nyquist_math::affine3::scale(Vec3::splat(0.3));
    s.add_object(ball, at, glossy);
    s
}

/// `scene` with two more point lights (one behind the sphere's left side, one low on the right,
/// grey but of different intensities) and, for `own_ka` 1, an ambient coefficient of its own
/// (`ka != kd`, and for a textured albedo no ka texture).
fn busier(scene: &Scene, own_ka: u32) -> Scene {
    let mut s = scene.clone();
    s.lights
        .push(Light::point(Vec3::new(-3.0, 0.5, 1.0), Vec3::splat(4.0)).unwrap());
    s.lights
        .push(Light::point(Vec3::new(1.5, -2.0, 2.0), Vec3::splat(2.5)).unwrap());
    if own_ka == 1 {
        let m = &mut s.materials[0];
        m.ka = Vec3::new(0.05, 0.02, 0.01);
        m.ka_texture = None;
    }
    s
}

/// SCENES.md section 7: llvmpipe and euc both cover 163,027 pixels of S2, and so does the
/// renderer (coverage is exact: the same window positions, the same fill rule).
#[test]
fn s2_covers_the_pixels_llvmpipe_covers() {
    let (scene, settings) = BenchScene::S2.scene(false).unwrap();
    let frame = render(&scene, &settings, 2);
    let covered = rgba8(&frame, &settings)
        .iter()
        .filter(|&&p| p != BACKGROUND)
        .count();
    assert_eq!(covered, 163_027);
}

/// Both kernels evaluate the same formula in different orders of operations: at 8 bits they
/// agree to 1 level on all but a few pixels, and never differ by more than 2, at 1x and at 4x.
/// (A wrong normal, position or light term moves whole regions by many levels.)
#[test]
fn the_point_light_kernel_draws_what_the_general_kernel_draws() {
    let cases = [
        (1, false, None),
        (4, false, None),
        (1, true, None),
        (4, true, None),
    ];
    // Three point lights and an ambient coefficient of the material's own, or the albedo's;
    // a second material with a coloured ks, textured or not, beside a textured or untextured
    // first one.
    let busy = [
        (1, false, Some(1)),
        (4, true, Some(1)),
        (1, true, Some(0)),
        (1, false, Some(2)),
        (4, false, Some(2)),
        (1, true, Some(3)),
        (4, true, Some(3)),
        (1, true, Some(2)),
        (4, false, Some(3)),
        // 4: coloured and directional lights, an environment map behind.
        (1, false, Some(4)),
        (4, true, Some(4)),
    ];
    for (samples, textured, lights) in cases.into_iter().chain(busy) {
        let (scene, settings) = BenchScene::S2.scene(textured).unwrap();
        // 2 and 3: own ka and a second object of another material, untextured or textured.
        let scene = match lights {
            Some(4) => sunlit(&scene),
            Some(k @ 2..) => two_materials(&busier(&scene, 1), k == 3),
            Some(own_ka) => busier(&scene, own_ka),
            None => scene,
        };
        assert!(plan(&scene, &settings).unwrap().kernel.is_point_light());
        let settings = settings.with_samples(samples).unwrap();
        let point = rgba8(&render(&scene, &settings, 2), &settings);
        let general = rgba8(&render(&scene, &general(&settings), 2), &settings);
        if let Some(2..=3) = lights {
            // The small ball is in view, in front of the big sphere.
            let (s2, _) = BenchScene::S2.scene(textured).unwrap();
            let without = rgba8(&render(&busier(&s2, 1), &settings, 2), &settings);
            let ball = point
                .iter()
                .zip(&without)
                .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 30))
                .count();
            assert!(
                ball > 2000,
                "{samples}x {textured}: {ball} pixels of the ball"
            );
        }
        let mut worst = 0;
        let mut off = 0;
        for (a, b) in point.iter().zip(&general) {
            let d = (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap();
            worst = worst.max(d);
            off += usize::from(d > 0);
        }
        assert!(
            worst <= 2,
            "{samples}x {textured} {lights:?}: worst difference {worst}"
        );
        assert!(
            off * 1000 < point.len(),
            "{samples}x {textured} {lights:?}: {off} of {} pixels differ",
            point.len()
        );
    }
}

/// The point-light kernel's frames are the same bits at any thread count, with or without a
/// depth image (frame-sized buffer or transient bands), in both sample formats and both output
/// formats.
#[test]
fn point_light_frames_do_not_depend_on_threads_or_storage() {
    for (textured, format) in [
        (false, SampleFormat::Unorm8),
        (false, SampleFormat::Float),
        (true, SampleFormat::Unorm8),
    ] {
        for samples in [1, 4] {
            let (scene, settings) = BenchScene::S2.scene(textured).unwrap();
            let mut settings = settings.with_samples(samples).unwrap();
            settings.sample_format = format;
            for output in [OutputFormat::Rgba8, OutputFormat::Linear] {
                settings.output = output;
                settings.depth_image = false;
                let one = render(&scene, &settings, 1);
                assert!(one.pixel_count() > 0);
                let two = render(&scene, &settings, 2);
                let what = format!("{format:?} {output:?} {samples}x");
                assert_eq!(one.pixels, two.pixels, "{what}: threads");
                assert_eq!(one.rgba8, two.rgba8, "{what}: threads");
                settings.depth_image = true;
                let kept = render(&scene, &settings, 2);
                assert_eq!(one.pixels, kept.pixels, "{what}: storage");
                assert_eq!(one.rgba8, kept.rgba8, "{what}: storage");
            }
        }
    }
}

/// With 8-bit samples every pixel holds an exact 8-bit value, and a frame written with them is
/// the f32 frame rounded per sample: the same at 1x except for rounding ties, and within one
/// level at 4x.
#[test]
fn unorm8_samples_are_the_f32_samples_rounded() {
    let (scene, settings) = BenchScene::S2.scene(false).unwrap();
    for samples in [1, 4] {
        let mut settings = settings.with_samples(samples).unwrap();
        settings.output = OutputFormat::Linear;
        let unorm = render(&scene, &settings, 2);
        assert_eq!(unorm.pixels.len(), 640 * 480);
        for p in &unorm.pixels {
            for &c in &p[..3] {
                let b = (c * 255.0).round();
                assert!(
                    (c * 255.0 - b).abs() < 1e-3,
                    "{c} is not a multiple of 1/255"
                );
            }
        }
        settings.sample_format = SampleFormat::Float;
        let float = render(&scene, &settings, 2);
        let (a, b) = (rgba8(&unorm, &settings), rgba8(&float, &settings));
        let worst = a
            .iter()
            .zip(&b)
            .map(|(a, b)| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap())
            .max()
            .unwrap();
        assert!(worst <= 1, "{samples}x: {worst}");
    }
}

/// An 8-bit frame written by the bands is the linear frame encoded afterwards, to the bit: for
/// the point-light kernel (linear encoding) and for the general kernel on the default scene
/// (sRGB), at 1x and 4x.
#[test]
fn rgba8_output_is_the_linear_frame_encoded() {
    let (bench, bench_settings) = BenchScene::S2.scene(true).unwrap();
    let default = nyquist_render::default_scene::scene().unwrap();
    let default_settings = RenderSettings::new(160, 90);
    for (scene, settings) in [(&bench, bench_settings), (&default, default_settings)] {
        for samples in [1, 4] {
            let mut settings = settings.with_samples(samples).unwrap();
            settings.output = OutputFormat::Linear;
            let linear = render(scene, &settings, 2);
            settings.output = OutputFormat::Rgba8;
            let encoded = render(scene, &settings, 2);
            assert!(encoded.pixels.is_empty());
            assert_eq!(
                encoded.to_rgba8(settings.color),
                linear.to_rgba8(settings.color),
                "{samples}x {:?}",
                settings.color
            );
        }
    }
}

/// A run of pixels across materials is shaded once per material, each pass on its own
/// material's lanes: every pixel of the combined frame is the bits of the frame of its object
/// alone. The small sphere lies wholly in front of the big one, so each frame's covered pixels
/// are the same triangles' in the combined frame, where runs along the small sphere's outline
/// cross from one textured material to the other (and from the textured to the untextured).
#[test]
fn a_run_across_materials_is_each_lane_as_its_own_material_shades_it() {
    for textured in [true, false] {
        let (big, mut settings) = BenchScene::S2.scene(true).unwrap();
        settings.output = OutputFormat::Linear;
        let both = two_materials(&big, textured);
        let mut small = both.clone();
        small.objects.remove(0);
        assert!(plan(&both, &settings).unwrap().kernel.is_point_light());
        let combined = render(&both, &settings, 1);
        let (big_alone, small_alone) = (render(&big, &settings, 1), render(&small, &settings, 1));
        let mut compared = [0usize; 2];
        for (i, c) in combined.pixels.iter().enumerate() {
            let (s, b) = (small_alone.pixels[i], big_alone.pixels[i]);
            let want = if s[3] > 0.0 {
                compared[0] += 1;
                s
            } else if b[3] > 0.0 {
                compared[1] += 1;
                b
            } else {
                continue;
            };
            assert_eq!(
                c.map(f32::to_bits),
                want.map(f32::to_bits),
                "pixel {i}, textured {textured}"
            );
        }
        assert!(compared[0] > 1000 && compared[1] > 10_000, "{compared:?}");
    }
}
