//! Post-process antialiasing and jitter inside the renderer: FXAA from `RenderSettings::post`
//! against the exact-area image of nyquist-raster's edge scenes, the TOML and plan wiring, and
//! the sub-pixel jitter of the projection.

use nyquist_raster::reference::{FlatScene, ImageError};
use nyquist_render::flat::scene_from_flat;
use nyquist_render::post::{FxaaSettings, fxaa};
use nyquist_render::{PostProcess, RenderError, RenderSettings, Renderer, Shader};

fn settings(flat: &FlatScene, samples: u32, post: PostProcess) -> RenderSettings {
    RenderSettings {
        shader: Shader::Unlit,
        post,
        threads: 1,
        ..RenderSettings::new(flat.width, flat.height)
            .with_samples(samples)
            .unwrap()
    }
}

fn grey(pixels: &[[f32; 4]]) -> Vec<f32> {
    pixels.iter().map(|p| p[0]).collect()
}

fn render(flat: &FlatScene, s: &RenderSettings) -> Vec<[f32; 4]> {
    Renderer::new(1)
        .unwrap()
        .render(&scene_from_flat(flat).unwrap(), s)
        .unwrap()
        .pixels
}

fn scenes() -> Vec<(&'static str, FlatScene)> {
    vec![
        ("slivers", FlatScene::slivers(64, 64, 16)),
        ("fan", FlatScene::fan(64, 64, 32)),
        ("checkerboard", FlatScene::checkerboard(64, 64, 5.3, 0.37)),
    ]
}

#[test]
fn renderer_fxaa_reduces_edge_error_and_is_the_post_pass() {
    let fxaa_on = PostProcess::Fxaa(FxaaSettings::default());
    for (name, flat) in scenes() {
        let exact = flat.exact_image();
        let plain = render(&flat, &settings(&flat, 1, PostProcess::None));
        let with_fxaa = render(&flat, &settings(&flat, 1, fxaa_on));
        // The post pass is exactly FXAA of the resolved linear image.
        let (w, h) = (flat.width as usize, flat.height as usize);
        assert_eq!(
            with_fxaa,
            fxaa(&plain, w, h, &FxaaSettings::default()).unwrap()
        );
        let e1 = ImageError::measure(&grey(&plain), &exact);
        let ef = ImageError::measure(&grey(&with_fxaa), &exact);
        println!("{name}: 1x {e1:?}, FXAA {ef:?}");
        assert!(ef.rmse < 0.85 * e1.rmse, "{name}: 1x {e1:?}, FXAA {ef:?}");
    }
}

#[test]
fn the_flat_scene_renders_as_the_rasterizer_sees_it() {
    // More samples through the whole renderer approach the exact image as in raster's table.
    let flat = FlatScene::checkerboard(48, 40, 4.7, 0.21);
    let exact = flat.exact_image();
    let e1 = ImageError::measure(
        &grey(&render(&flat, &settings(&flat, 1, PostProcess::None))),
        &exact,
    );
    let e16 = ImageError::measure(
        &grey(&render(&flat, &settings(&flat, 16, PostProcess::None))),
        &exact,
    );
    assert!(e16.rmse * 3.0 < e1.rmse, "1x {e1:?}, 16x {e16:?}");
    assert!(e16.max < 0.3, "{e16:?}");
}

#[test]
fn jitter_moves_the_image_by_that_many_pixels() {
    // Rendering with jitter j equals rendering the scene moved by j (f32 rounding aside: the
    // snapped positions may differ by one 1/256 step, so compare the coverage error instead of
    // the bits).
    let base = FlatScene::checkerboard(40, 32, 6.1, 0.3);
    let j = [0.375f32, -0.25];
    let mut moved = base.clone();
    for v in &mut moved.vertices {
        v.x += j[0];
        v.y += j[1];
    }
    let s = RenderSettings {
        jitter: j,
        ..settings(&base, 1, PostProcess::None)
    };
    let jittered = grey(&render(&base, &s));
    let expected = grey(&render(&moved, &settings(&moved, 1, PostProcess::None)));
    let differing = jittered
        .iter()
        .zip(&expected)
        .filter(|(a, b)| a != b)
        .count();
    assert!(differing <= 2, "{differing} pixels differ");
    let unjittered = grey(&render(&base, &settings(&base, 1, PostProcess::None)));
    assert!(
        unjittered
            .iter()
            .zip(&expected)
            .filter(|(a, b)| a != b)
            .count()
            > 20
    );
    for bad in [[f32::NAN, 0.0], [0.0, 1.5]] {
        let s = RenderSettings { jitter: bad, ..s };
        let err = Renderer::new(1)
            .unwrap()
            .render(&scene_from_flat(&base).unwrap(), &s)
            .unwrap_err();
        assert!(matches!(err, RenderError::Jitter(_)), "{err}");
    }
}

#[test]
fn post_is_named_in_the_plan_and_parsed_from_toml() {
    let flat = FlatScene::fan(16, 16, 8);
    let scene = scene_from_flat(&flat).unwrap();
    let s = settings(&flat, 4, PostProcess::parse("fxaa-39").unwrap());
    let plan = nyquist_render::plan(&scene, &s).unwrap();
    assert!(plan.passes.iter().any(|p| p.contains("FXAA")), "{plan}");
    let plain = nyquist_render::plan(&scene, &settings(&flat, 4, PostProcess::None)).unwrap();
    assert!(!plain.passes.iter().any(|p| p.contains("FXAA")));

    let dir = std::env::temp_dir().join(format!("nyquist-post-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("scene.toml");
    let body = |post: &str| {
        format!(
            "[camera]\neye = [0.0, 0.0, 3.0]\n[render]\npost = \"{post}\"\n\
             [[material]]\nname = \"m\"\n[[object]]\nprimitive = \"cube\"\nmaterial = \"m\"\n"
        )
    };
    std::fs::write(&file, body("fxaa")).unwrap();
    let loaded = nyquist_render::scene_file::load(&file).unwrap();
    let mut s = RenderSettings::new(8, 8);
    loaded.render.apply(&mut s, &file).unwrap();
    assert_eq!(s.post, PostProcess::Fxaa(FxaaSettings::default()));
    std::fs::write(&file, body("smaa")).unwrap();
    let loaded = nyquist_render::scene_file::load(&file).unwrap();
    let err = loaded.render.apply(&mut s, &file).unwrap_err();
    assert!(err.to_string().contains("post = 'smaa'"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
