//! `batch::sample8_rgb` equals `Texture2D::sample` lane by lane, to the bit, for every sampler
//! the fast form covers and for some it hands to the scalar path.

use nyquist_math::glam::{Vec2, Vec4};
use nyquist_texture::batch::sample8_rgb;
use nyquist_texture::{
    Cubic, Derivatives, Image2D, Sampler, TexelFormat, Texture2D, VAxis, WrapMode,
};
use proptest::prelude::*;

fn texture(width: u32, height: u32, format: TexelFormat) -> Texture2D {
    let img = Image2D::from_fn(width, height, format, |x, y| {
        let h = (x.wrapping_mul(2_654_435_761) ^ y.wrapping_mul(40_503)) % 1024;
        Vec4::new(
            h as f32 / 1023.0,
            (x % 7) as f32 / 6.0,
            (y % 5) as f32 / 4.0,
            1.0,
        )
    })
    .unwrap();
    Texture2D::new(img)
}

fn samplers() -> Vec<Sampler> {
    let border = Vec4::new(0.25, 0.5, 0.75, 1.0);
    vec![
        Sampler::bilinear(),
        Sampler::trilinear(),
        Sampler::nearest_mip(),
        Sampler::anisotropic(16.0),
        Sampler::anisotropic(4.0).with_wrap(WrapMode::MirroredRepeat),
        Sampler::trilinear().with_wrap(WrapMode::ClampToEdge),
        Sampler::anisotropic(8.0)
            .with_wrap(WrapMode::ClampToBorder)
            .with_border(border),
        Sampler {
            v_axis: VAxis::Down,
            ..Sampler::anisotropic(16.0)
        },
        // Not in the fast form: the scalar path lane by lane.
        Sampler::nearest(),
        Sampler::bicubic(Cubic::CatmullRom),
        Sampler::ewa(),
    ]
}

fn check(tex: &Texture2D, sampler: &Sampler, uv: &[(f32, f32); 8], d: &[[f32; 4]; 8]) {
    let u = uv.map(|p| p.0);
    let v = uv.map(|p| p.1);
    let lanes: [[f32; 8]; 4] = std::array::from_fn(|i| std::array::from_fn(|k| d[k][i]));
    let c = sample8_rgb(tex, sampler, &u, &v, &lanes);
    for k in 0..8 {
        let dk = Derivatives {
            dudx: d[k][0],
            dvdx: d[k][1],
            dudy: d[k][2],
            dvdy: d[k][3],
        };
        let one = tex.sample(sampler, Vec2::new(u[k], v[k]), dk);
        let got = [c[0][k], c[1][k], c[2][k]].map(f32::to_bits);
        let want = [one.x, one.y, one.z].map(f32::to_bits);
        assert_eq!(got, want, "lane {k} of {sampler:?} at {:?}, {dk:?}", uv[k]);
    }
}

fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => -3.0f32..3.0,
        1 => -5000.0f32..5000.0,
        1 => prop::sample::select(vec![f32::NAN, f32::INFINITY, 1e9, -1e12, 0.0, 1.0]),
    ]
}

fn derivative() -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => -0.05f32..0.05,
        3 => -2.0f32..2.0,
        1 => prop::sample::select(vec![0.0, f32::NAN, f32::INFINITY, 1e-30]),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn lanes_equal_the_scalar_sampler(
        uv in prop::array::uniform8((coordinate(), coordinate())),
        d in prop::array::uniform8(prop::array::uniform4(derivative())),
        size in prop::sample::select(vec![(64u32, 64u32), (37, 20), (1, 9)]),
        srgb in any::<bool>(),
    ) {
        let format = if srgb { TexelFormat::Rgba8Srgb } else { TexelFormat::Rgba8Unorm };
        let tex = texture(size.0, size.1, format);
        for s in samplers() {
            check(&tex, &s, &uv, &d);
        }
    }
}

/// A coherent run of pixels on a plane towards the horizon: lanes with different probe counts
/// and levels in one batch, as a renderer sends them.
#[test]
fn plane_to_the_horizon_matches() {
    let tex = texture(64, 64, TexelFormat::Rgba8Srgb);
    let other = texture(48, 40, TexelFormat::Rgba16F);
    for row in 0..200 {
        let depth = 1.0 + row as f32 * 0.37;
        let uv: [(f32, f32); 8] = std::array::from_fn(|k| (k as f32 * 0.05 * depth, depth));
        let d: [[f32; 4]; 8] =
            std::array::from_fn(|k| [0.05 * depth, 0.0, 0.001 * k as f32, 0.05 * depth * depth]);
        for s in samplers() {
            check(&tex, &s, &uv, &d);
            check(&other, &s, &uv, &d);
        }
    }
}
