//! The benchmark fast path against the general sampler, and the chain against SCENES.md.

use nyquist_texture::fast::{MipChain8, benchmark_checker};
use nyquist_texture::glam::Vec2;
use nyquist_texture::{Derivatives, MipFilter, Sampler, Texture2D, VAxis};
use proptest::prelude::*;

/// Levels 1-6 repeat the pattern with 32..1-texel squares exactly; levels 7-10 are the uniform
/// (143, 159, 199) that SCENES.md section 5 states.
#[test]
fn benchmark_chain_matches_the_scene_definition() {
    let chain = MipChain8::new(&benchmark_checker()).unwrap();
    assert_eq!(chain.level_count(), 11);
    for level in 1..=6usize {
        let square = 64 >> level;
        let size = 1024 >> level;
        for (x, y) in [
            (0, 0),
            (square, 0),
            (square - 1, square),
            (size - 1, size - 1),
            (3 * square, 5 * square),
        ] {
            let even = (x / square + y / square) % 2 == 0;
            let want = if even {
                [0xee, 0xee, 0xee, 0xff]
            } else {
                [0x30, 0x50, 0xa0, 0xff]
            };
            assert_eq!(
                chain.texel(level, x, y),
                want,
                "level {level} texel ({x}, {y})"
            );
        }
    }
    for level in 7..=10 {
        assert_eq!(
            chain.texel(level, 0, 0),
            [143, 159, 199, 255],
            "level {level}"
        );
    }
}

fn general() -> &'static Texture2D {
    static TEX: std::sync::OnceLock<Texture2D> = std::sync::OnceLock::new();
    TEX.get_or_init(|| {
        Texture2D::with_mip_filter(benchmark_checker(), MipFilter::Box8Rounded).unwrap()
    })
}

fn fast() -> &'static MipChain8 {
    static CHAIN: std::sync::OnceLock<MipChain8> = std::sync::OnceLock::new();
    CHAIN.get_or_init(|| MipChain8::new(&benchmark_checker()).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The fast path is the general trilinear sampler (v down, repeat, Box8Rounded chain), to
    /// float rounding, for any position and lambda, quads included.
    #[test]
    fn fast_path_equals_the_general_sampler(
        u in -2.0f32..3.0, v in -2.0f32..3.0, lambda in -2.0f32..12.0, du in -0.01f32..0.01,
    ) {
        let sampler = Sampler { v_axis: VAxis::Down, ..Sampler::trilinear() };
        let tex = general();
        let want = tex.sample(&sampler, Vec2::new(u, v), Derivatives {
            dudx: 2f32.powf(lambda) / 1024.0, dvdx: 0.0, dudy: 0.0, dvdy: 0.0,
        });
        let got = fast().sample_trilinear(u, v, lambda);
        for c in 0..4 {
            prop_assert!((got[c] - want[c]).abs() < 2e-5, "channel {c}: {got:?} vs {want}");
        }
        let us = [u, u + du, u, u + du];
        let vs = [v, v, v + du, v + du];
        let quad = fast().sample_quad(us, vs, lambda);
        for i in 0..4 {
            prop_assert_eq!(quad[i], fast().sample_trilinear(us[i], vs[i], lambda));
        }
    }
}

#[test]
fn fast_path_survives_any_input() {
    let chain = fast();
    for u in [
        f32::NAN,
        f32::INFINITY,
        -f32::INFINITY,
        1e7,
        -1e7,
        1e30,
        0.0,
    ] {
        for lambda in [f32::NAN, f32::INFINITY, -f32::INFINITY, 1e6, -3.0, 4.5] {
            let c = chain.sample_trilinear(u, 0.3, lambda);
            assert!(
                c.iter().all(|x| (0.0..=1.0).contains(x)),
                "u {u} lambda {lambda}: {c:?}"
            );
        }
    }
}

#[test]
fn quad_lambda_is_the_scale_factor() {
    let chain = fast();
    // A quad spanning 4 texels in u per pixel, 1 in v: lambda = 2.
    let d = 4.0 / 1024.0;
    let l = chain.lambda_from_quad(
        [0.1, 0.1 + d, 0.1, 0.1 + d],
        [0.2, 0.2, 0.2 + d / 4.0, 0.2 + d / 4.0],
    );
    assert!((l - 2.0).abs() < 1e-4, "{l}");
}
