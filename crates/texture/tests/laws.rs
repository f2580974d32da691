//! Property tests of the laws every filter must obey (proptest; each prints its inputs on failure).

use nyquist_texture::filter::{Addressing, bilinear};
use nyquist_texture::glam::{Vec2, Vec4};
use nyquist_texture::mipmap::level_size;
use nyquist_texture::sat::SummedAreaTable;
use nyquist_texture::{
    Cubic, Derivatives, Image2D, Sampler, TexelFormat, Texture2D, VAxis, WrapMode,
};
use proptest::prelude::*;

fn all_samplers() -> Vec<Sampler> {
    let mut v = vec![
        Sampler::nearest(),
        Sampler::bilinear(),
        Sampler::bicubic(Cubic::CatmullRom),
        Sampler::bicubic(Cubic::BSpline),
        Sampler::nearest_mip(),
        Sampler::trilinear(),
        Sampler::ripmap(),
        Sampler::summed_area(),
        Sampler::ewa(),
    ];
    v.extend([2.0, 4.0, 8.0, 16.0].map(Sampler::anisotropic));
    v
}

fn wrap_mode() -> impl Strategy<Value = WrapMode> {
    prop_oneof![
        Just(WrapMode::Repeat),
        Just(WrapMode::MirroredRepeat),
        Just(WrapMode::ClampToEdge),
        Just(WrapMode::ClampToBorder)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Every filter of a constant texture returns the constant (relative tolerance 1e-5), for any
    /// size, position, footprint and wrap mode (the border colour is the same constant).
    #[test]
    fn constant_texture_gives_the_constant(
        w in 1u32..24, h in 1u32..24, c in prop::array::uniform4(0.0f32..4.0),
        u in -3.0f32..3.0, v in -3.0f32..3.0,
        d in prop::array::uniform4(-0.5f32..0.5), mode in wrap_mode(),
    ) {
        let c = Vec4::from_array(c);
        let tex = Texture2D::new(Image2D::from_fn(w, h, TexelFormat::Rgba32F, |_, _| c).unwrap());
        let d = Derivatives { dudx: d[0], dvdx: d[1], dudy: d[2], dvdy: d[3] };
        for s in all_samplers() {
            let s = s.with_wrap(mode).with_border(c);
            let got = tex.sample(&s, Vec2::new(u, v), d);
            let err = (got - c).abs().max_element();
            prop_assert!(err <= 1e-5 * (1.0 + c.abs().max_element()), "{s:?}: {got} != {c}");
        }
    }

    /// Bilinear reproduces a linear ramp exactly between texel centres (to f32 rounding).
    #[test]
    fn bilinear_reproduces_a_linear_ramp(
        w in 2u32..40, h in 2u32..40, a in -2.0f32..2.0, b in -2.0f32..2.0, c0 in -5.0f32..5.0,
        fx in 0.0f32..1.0, fy in 0.0f32..1.0,
    ) {
        let img = Image2D::from_fn(w, h, TexelFormat::Rgba32F, |x, y| {
            Vec4::splat(c0 + a * (x as f32 + 0.5) + b * (y as f32 + 0.5))
        }).unwrap();
        // A point between the first and last texel centres.
        let x = 0.5 + fx * (w as f32 - 1.0);
        let y = 0.5 + fy * (h as f32 - 1.0);
        let st = Vec2::new(x / w as f32, y / h as f32);
        let got = bilinear(&img, st, &Addressing::uniform(WrapMode::ClampToEdge)).x;
        let want = c0 + a * x + b * y;
        prop_assert!((got - want).abs() < 1e-4 * (1.0 + want.abs()), "{got} != {want}");
    }

    /// Every level of the pyramid has the mean of the base (exact-area box, any size).
    #[test]
    fn pyramid_preserves_the_mean(w in 1u32..40, h in 1u32..40, seed in any::<u64>()) {
        let mut state = seed | 1;
        let img = Image2D::from_fn(w, h, TexelFormat::Rgba32F, |_, _| {
            state ^= state << 13; state ^= state >> 7; state ^= state << 17;
            Vec4::splat((state % 1000) as f32 / 1000.0)
        }).unwrap();
        let mean = img.mean();
        let tex = Texture2D::new(img);
        for l in 1..tex.level_count() {
            let level = tex.level(l);
            prop_assert_eq!((level.width(), level.height()), level_size(w, h, l));
            let m = level.mean();
            prop_assert!((m - mean).abs().max_element() < 1e-5, "level {l}: {m} vs {mean}");
        }
    }

    /// EWA with an isotropic footprint (any rotation of an orthogonal equal-length pair) is an
    /// isotropic truncated Gaussian: the same value for every rotation, equal to a brute-force
    /// radial weighting of the level it reads.
    #[test]
    fn ewa_of_an_isotropic_footprint_is_an_isotropic_gaussian(
        angle in 0.0f32..std::f32::consts::TAU, level in 0usize..3, s in 0.2f32..0.8, t in 0.2f32..0.8,
    ) {
        let n = 64u32;
        let img = Image2D::from_fn(n, n, TexelFormat::Rgba32F, |x, y| {
            Vec4::splat(((x * 7 + y * 13) % 17) as f32 / 17.0)
        }).unwrap();
        let tex = Texture2D::new(img);
        let r = (1u32 << level) as f32 / n as f32;  // lod = log2(r * n) = level, no blend
        let (sn, cs) = angle.sin_cos();
        let d = Derivatives::from_vectors(Vec2::new(cs, sn) * r, Vec2::new(-sn, cs) * r);
        let sampler = Sampler { v_axis: VAxis::Down, ..Sampler::ewa() };
        let got = tex.sample(&sampler, Vec2::new(s, t), d).x;
        // Brute force: weight exp(-2 q) - exp(-2) for q = |p - c|^2 / (r_l^2 + 1) < 1.
        let lv = tex.level(level);
        let rl = r * lv.width() as f32;
        let (cx, cy) = (s * lv.width() as f32 - 0.5, t * lv.height() as f32 - 0.5);
        let (mut sum, mut wsum) = (0.0f64, 0.0f64);
        for y in -8i64..(lv.height() as i64 + 8) {
            for x in -8i64..(lv.width() as i64 + 8) {
                let q = ((x as f32 - cx).powi(2) + (y as f32 - cy).powi(2)) / (rl * rl + 1.0);
                if q < 1.0 {
                    let w = f64::from((-2.0 * q).exp() - (-2.0f32).exp());
                    let (wx, wy) = (x.rem_euclid(lv.width() as i64) as u32, y.rem_euclid(lv.height() as i64) as u32);
                    sum += w * f64::from(lv.fetch(wx, wy).x);
                    wsum += w;
                }
            }
        }
        let want = (sum / wsum) as f32;
        prop_assert!((got - want).abs() < 2e-4, "angle {angle} level {level}: {got} vs {want}");
    }

    /// SAT box sums equal brute-force sums for random rectangles.
    #[test]
    fn sat_matches_brute_force(w in 1u32..50, h in 1u32..50, r in prop::array::uniform4(0u32..60)) {
        let img = Image2D::from_fn(w, h, TexelFormat::Rgba8Unorm, |x, y| {
            Vec4::splat(((x * 31 + y * 17) % 256) as f32 / 255.0)
        }).unwrap();
        let sat = SummedAreaTable::new(&img);
        let (x0, x1) = (r[0].min(r[1]), r[0].max(r[1]));
        let (y0, y1) = (r[2].min(r[3]), r[2].max(r[3]));
        let mut want = 0.0f64;
        for y in y0..y1.min(h) {
            for x in x0..x1.min(w) {
                want += f64::from(img.fetch(x, y).x);
            }
        }
        let got = sat.box_sum(x0, y0, x1, y1)[0];
        prop_assert!((got - want).abs() < 1e-9 * (1.0 + want), "{got} vs {want}");
    }
}

/// Wrap modes at the exact border, s = 0 and s = 1, for nearest and bilinear.
#[test]
fn wrap_modes_are_exact_at_the_borders() {
    let img = Image2D::from_fn(4, 1, TexelFormat::R32F, |x, _| {
        Vec4::splat([1.0, 2.0, 3.0, 4.0][x as usize])
    })
    .unwrap();
    let tex = Texture2D::new(img);
    let border = Vec4::new(9.0, 9.0, 9.0, 1.0);
    let cases = [
        // mode, bilinear at s=0, nearest at s=1
        (WrapMode::Repeat, 2.5, 1.0),
        (WrapMode::MirroredRepeat, 1.0, 4.0),
        (WrapMode::ClampToEdge, 1.0, 4.0),
        (WrapMode::ClampToBorder, 5.0, 9.0),
    ];
    for (mode, at_zero, at_one) in cases {
        let bil = Sampler::bilinear().with_wrap(mode).with_border(border);
        let near = Sampler::nearest().with_wrap(mode).with_border(border);
        assert_eq!(
            tex.sample(&bil, Vec2::new(0.0, 0.5), Derivatives::ZERO).x,
            at_zero,
            "{mode:?}"
        );
        assert_eq!(
            tex.sample(&near, Vec2::new(1.0, 0.5), Derivatives::ZERO).x,
            at_one,
            "{mode:?}"
        );
        // Just inside the right edge everything reads the last texel's neighbourhood.
        assert_eq!(
            tex.sample(&near, Vec2::new(0.999, 0.5), Derivatives::ZERO)
                .x,
            4.0,
            "{mode:?}"
        );
    }
}
