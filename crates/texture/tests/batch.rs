//! `batch::sample8_rgb` equals `Texture2D::sample` lane by lane, to the bit, for every sampler
//! the fast form covers and for some it hands to the scalar path.

use nyquist_math::glam::{Vec2, Vec4};
use nyquist_texture::batch::sample8_rgb;
use nyquist_texture::{
    Cubic, Derivatives, Image2D, LodControl, MipFilter, Sampler, TexelFormat, Texture2D, VAxis,
    WrapMode,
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
        Sampler::trilinear()
            .with_wrap(WrapMode::ClampToBorder)
            .with_border(Vec4::new(-0.0, f32::INFINITY, f32::NAN, 1.0)),
        Sampler::nearest_mip().with_wrap(WrapMode::MirroredRepeat),
        Sampler {
            lod: LodControl {
                bias: 0.75,
                min_lod: 0.5,
                max_lod: 3.25,
            },
            v_axis: VAxis::Down,
            ..Sampler::trilinear()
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
        // To the bit, NaN included (a NaN border colour passes through unchanged).
        let got = [c[0][k], c[1][k], c[2][k]].map(f32::to_bits);
        let want = [one.x, one.y, one.z].map(f32::to_bits);
        assert_eq!(got, want, "lane {k} of {sampler:?} at {:?}, {dk:?}", uv[k]);
    }
}

fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => -3.0f32..3.0,
        1 => -5000.0f32..5000.0,
        1 => prop::sample::select(vec![
            f32::NAN,
            f32::INFINITY,
            1e9,
            -1e12,
            0.0,
            1.0,
            // Near the end of the fast address range (2^21 texels) for a side of 64.
            32_767.99,
            -32_767.99,
            32_768.01,
        ]),
    ]
}

fn derivative() -> impl Strategy<Value = f32> {
    prop_oneof![
        6 => -0.05f32..0.05,
        3 => -2.0f32..2.0,
        1 => prop::sample::select(vec![
            0.0,
            -0.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1e-30,
            1e-40,
            -3e38,
            1e30,
        ]),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn lanes_equal_the_scalar_sampler(
        uv in prop::array::uniform8((coordinate(), coordinate())),
        d in prop::array::uniform8(prop::array::uniform4(derivative())),
        size in prop::sample::select(vec![(64u32, 64u32), (37, 20), (1, 9), (1, 1), (128, 2), (3, 5)]),
        format in prop::sample::select(vec![
            TexelFormat::Rgba8Srgb,
            TexelFormat::Rgba8Unorm,
            TexelFormat::Rgba16F,
        ]),
    ) {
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

/// The 2x2 footprints of a coherent run, through every level of power-of-two and odd
/// textures, with the pyramids renderers build: the lanes share a level, straddle two, or
/// cross texel and wrap edges, and lambda lands exactly on levels.
#[test]
fn coherent_runs_through_every_level_match() {
    let textures = [
        texture(128, 128, TexelFormat::Rgba8Unorm),
        Texture2D::with_mip_filter(
            texture(64, 16, TexelFormat::Rgba8Srgb).image().clone(),
            MipFilter::Box8Rounded,
        )
        .unwrap(),
        texture(37, 20, TexelFormat::Rgba8Srgb),
        texture(1, 1, TexelFormat::Rgba8Unorm),
        texture(64, 32, TexelFormat::Rgba16F),
        texture(19, 7, TexelFormat::Rgba16F),
    ];
    let mut seed = 0x9e37_79b9u32;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed as f32 / u32::MAX as f32
    };
    for tex in &textures {
        for round in 0..400 {
            let (u0, v0) = (next() * 6.0 - 3.0, next() * 6.0 - 3.0);
            let step = (next() - 0.5) * 0.05;
            // A footprint from a tenth of a texel to the whole texture and beyond, growing or
            // shrinking along the run; powers of two land exactly on a level.
            let size = if round % 5 == 0 {
                (1 << (round % 9)) as f32 / tex.width() as f32
            } else {
                (next() * 14.0 - 4.0).exp2() / tex.width() as f32
            };
            let grow = 1.0 + (next() - 0.5) * 0.6;
            let uv: [(f32, f32); 8] =
                std::array::from_fn(|k| (u0 + step * k as f32, v0 - 0.3 * step * k as f32));
            let d: [[f32; 4]; 8] = std::array::from_fn(|k| {
                let r = size * grow.powi(k as i32);
                [r, 0.1 * r, -0.2 * r, 0.7 * r]
            });
            for s in samplers() {
                check(tex, &s, &uv, &d);
            }
        }
    }
}

/// A 16-bit float texture holding every class of half (zeros, subnormals, normals of both
/// signs, the largest, infinities, NaN): its lanes decode each texel as the scalar fetch does.
#[test]
fn every_kind_of_half_decodes_as_the_scalar_sampler_does() {
    let values = [
        0.0,
        -0.0,
        5.96e-8,
        -3.0e-5,
        6.1e-5,
        0.5,
        -2.75,
        65504.0,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
        1.0e-7,
    ];
    let n = values.len() as u32;
    let img = Image2D::from_fn(n, n, TexelFormat::Rgba16F, |x, y| {
        Vec4::new(
            values[x as usize],
            values[y as usize],
            values[((x + y) % n) as usize],
            1.0,
        )
    })
    .unwrap();
    let tex = Texture2D::new(img);
    let mut point = Sampler::bilinear();
    point.addressing.wrap_s = WrapMode::ClampToEdge;
    point.addressing.wrap_t = WrapMode::ClampToEdge;
    for y in 0..n {
        for x0 in (0..n).step_by(8) {
            // Texel centres, and points between texels (where infinities and NaN blend).
            for offset in [0.5, 0.75] {
                let uv: [(f32, f32); 8] = std::array::from_fn(|k| {
                    let x = (x0 + k as u32).min(n - 1) as f32 + offset;
                    (x / n as f32, (y as f32 + 0.5) / n as f32)
                });
                for s in [&point, &Sampler::trilinear()] {
                    check(&tex, s, &uv, &[[0.0; 4]; 8]);
                }
            }
        }
    }
}
