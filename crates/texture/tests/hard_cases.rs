//! The hard cases: tiny and odd sizes, absurd derivatives and coordinates, eccentric
//! ellipses, precision of large sums, files that are missing or corrupt, and laziness.

use nyquist_texture::glam::{Vec2, Vec4};
use nyquist_texture::mipmap::{level_count, level_size, storage_overhead};
use nyquist_texture::sat::SummedAreaTable;
use nyquist_texture::{
    ColorSpace, Cubic, Derivatives, Image2D, MipFilter, Sampler, TexelFormat, Texture2D,
    TextureError, VAxis, WrapMode,
};

fn samplers() -> Vec<Sampler> {
    let mut v = vec![
        Sampler::nearest(),
        Sampler::bilinear(),
        Sampler::bicubic(Cubic::BSpline),
        Sampler::nearest_mip(),
        Sampler::trilinear(),
        Sampler::ripmap(),
        Sampler::summed_area(),
        Sampler::ewa(),
    ];
    v.extend([2.0, 16.0].map(Sampler::anisotropic));
    v
}

/// A texture with values in [0.25, 0.75]: every non-ringing filter must stay inside.
fn gradient(w: u32, h: u32) -> Texture2D {
    let img = Image2D::from_fn(w, h, TexelFormat::Rgba32F, |x, y| {
        let f = (x as f32 + 2.0 * y as f32) / (w as f32 + 2.0 * h as f32);
        Vec4::new(0.25 + 0.5 * f, 0.5, 0.75 - 0.5 * f, 1.0)
    })
    .unwrap();
    Texture2D::new(img)
}

#[test]
fn absurd_inputs_give_values_inside_the_texture_range() {
    let odd = [
        f32::NAN,
        f32::INFINITY,
        -f32::INFINITY,
        1e7,
        -1e7,
        1e30,
        0.0,
        0.5,
        1.0,
    ];
    let derivs = [0.0, 1e-30, 1e6, f32::NAN, f32::INFINITY, -1e6];
    for (w, h) in [(1, 1), (1, 7), (7, 1), (5, 3), (16, 16)] {
        let tex = gradient(w, h);
        for sampler in samplers() {
            for mode in [
                WrapMode::Repeat,
                WrapMode::MirroredRepeat,
                WrapMode::ClampToEdge,
            ] {
                let s = sampler.with_wrap(mode);
                for &u in &odd {
                    for &v in &[0.3, f32::NAN, 1e7] {
                        for &d in &derivs {
                            let dd = Derivatives {
                                dudx: d,
                                dvdx: 0.0,
                                dudy: 0.0,
                                dvdy: d * 0.5,
                            };
                            let c = tex.sample(&s, Vec2::new(u, v), dd);
                            assert!(
                                c.is_finite()
                                    && c.x >= 0.2499
                                    && c.x <= 0.7501
                                    && (c.y - 0.5).abs() < 1e-5,
                                "{w}x{h} {s:?} uv=({u},{v}) d={d}: {c}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn mip_levels_of_odd_and_one_wide_sizes() {
    assert_eq!(level_count(1, 1), 1);
    assert_eq!(level_count(1, 9), 4);
    assert_eq!(level_size(1, 9, 3), (1, 1));
    assert_eq!(level_size(640, 480, 9), (1, 1));
    assert_eq!(level_size(640, 480, 3), (80, 60));
    let tex = gradient(1, 9);
    assert_eq!(tex.level(1).width(), 1);
    assert_eq!(tex.level(1).height(), 4);
    assert_eq!(tex.level(99).height(), 1);
    // 1x1: one level, and asking for more returns the base.
    let one = gradient(1, 1);
    assert_eq!(one.level_count(), 1);
    assert_eq!(one.level(3).texel_count(), 1);
}

/// An odd-size pyramid is the exact-area box: a 3-wide image's next level is the mean of all
/// three columns (the naive 2x2 box would drop the last one).
#[test]
fn odd_sizes_use_every_texel() {
    let img = Image2D::from_fn(3, 1, TexelFormat::R32F, |x, _| {
        Vec4::splat([0.0, 0.0, 3.0][x as usize])
    })
    .unwrap();
    let tex = Texture2D::new(img);
    assert!((tex.level(1).fetch(0, 0).x - 1.0).abs() < 1e-6);
    // 5 -> 2: weights (0.4, 0.4, 0.2) and (0.2, 0.4, 0.4).
    let img = Image2D::from_fn(5, 1, TexelFormat::R32F, |x, _| Vec4::splat(x as f32)).unwrap();
    let tex = Texture2D::new(img);
    assert!((tex.level(1).fetch(0, 0).x - 0.8).abs() < 1e-6);
    assert!((tex.level(1).fetch(1, 0).x - 3.2).abs() < 1e-6);
}

/// Mip storage: (4^L - 1) / 3 / 4^(L - 1) for square powers of two, tending to 4/3; and the
/// bytes actually allocated agree.
#[test]
fn mip_overhead_is_four_thirds() {
    for l in 1..=11u32 {
        let n = 1u32 << (l - 1);
        let want = (4f64.powi(l as i32) - 1.0) / 3.0 / 4f64.powi(l as i32 - 1);
        assert!((storage_overhead(n, n) - want).abs() < 1e-12);
    }
    assert!((storage_overhead(1024, 1024) - 4.0 / 3.0).abs() < 1e-6);
    for (w, h) in [(640, 480), (1000, 1000), (37, 29)] {
        assert!(storage_overhead(w, h) < 4.0 / 3.0 + 1e-9, "{w}x{h}");
    }
    let tex = Texture2D::new(
        Image2D::from_rgba8(256, 256, vec![[7; 4]; 65536], ColorSpace::Srgb).unwrap(),
    );
    let base = tex.allocated_bytes();
    tex.build_mips();
    let ratio = tex.allocated_bytes() as f64 / base as f64;
    assert!((ratio - storage_overhead(256, 256)).abs() < 1e-9, "{ratio}");
}

/// Pyramids, ripmaps and SATs exist only once a filter needs them.
#[test]
fn structures_are_built_lazily() {
    let tex = gradient(64, 64);
    let minify = Derivatives {
        dudx: 0.1,
        dvdx: 0.0,
        dudy: 0.0,
        dvdy: 0.1,
    };
    tex.sample(&Sampler::bilinear(), Vec2::new(0.3, 0.3), minify);
    tex.sample(
        &Sampler::trilinear(),
        Vec2::new(0.3, 0.3),
        Derivatives::ZERO,
    ); // magnified
    assert!(!tex.mips_built());
    assert_eq!(tex.allocated_bytes(), tex.image().byte_size());
    tex.sample(&Sampler::trilinear(), Vec2::new(0.3, 0.3), minify);
    assert!(tex.mips_built());
}

#[test]
fn box8_rounded_needs_eight_bit_powers_of_two() {
    let f32_img = Image2D::from_fn(4, 4, TexelFormat::Rgba32F, |_, _| Vec4::ONE).unwrap();
    let err = Texture2D::with_mip_filter(f32_img, MipFilter::Box8Rounded).unwrap_err();
    assert!(
        matches!(err, TextureError::UnsupportedMipFilter { .. }),
        "{err}"
    );
    let img = Image2D::from_rgba8(
        2,
        2,
        vec![
            [0, 1, 255, 3],
            [1, 1, 255, 3],
            [1, 2, 254, 3],
            [1, 1, 254, 3],
        ],
        ColorSpace::Linear,
    )
    .unwrap();
    let tex = Texture2D::with_mip_filter(img, MipFilter::Box8Rounded).unwrap();
    // (a + b + c + d + 2) >> 2 per channel: (3+2)>>2 = 1, (5+2)>>2 = 1, (1018+2)>>2 = 255, 3.
    assert_eq!(tex.level(1).rgba8().unwrap()[0], [1, 1, 255, 3]);
}

/// SAT box sums over a 1024x1024 texture equal brute force to 1e-9 relative, where the same
/// table in f32 is off by far more: the precision problem the f64 table exists to solve.
#[test]
fn sat_precision_on_a_large_texture() {
    let n = 1024u32;
    let mut state = 12345u64;
    let img = Image2D::from_fn(n, n, TexelFormat::Rgba8Unorm, |_, _| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        Vec4::splat((state >> 56) as f32 / 255.0)
    })
    .unwrap();
    let sat = SummedAreaTable::new(&img);
    // The same table in f32, one channel.
    let stride = n as usize + 1;
    let mut f32_table = vec![0.0f32; stride * stride];
    for y in 0..n as usize {
        let mut row = 0.0f32;
        for x in 0..n as usize {
            row += img.fetch(x as u32, y as u32).x;
            f32_table[(y + 1) * stride + x + 1] = f32_table[y * stride + x + 1] + row;
        }
    }
    let mut worst_f32 = 0.0f64;
    for (x0, y0, x1, y1) in [
        (1000, 1000, 1003, 1002),
        (0, 0, 1024, 1024),
        (511, 17, 900, 1023),
        (1020, 1020, 1024, 1024),
    ] {
        let mut brute = 0.0f64;
        for y in y0..y1 {
            for x in x0..x1 {
                brute += f64::from(img.fetch(x, y).x);
            }
        }
        let got = sat.box_sum(x0, y0, x1, y1)[0];
        assert!(
            (got - brute).abs() <= 1e-9 * brute.max(1.0),
            "f64 SAT {got} vs {brute}"
        );
        let at = |x: u32, y: u32| f64::from(f32_table[y as usize * stride + x as usize]);
        let f32_sum = at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
        worst_f32 = worst_f32.max((f32_sum - brute).abs() / brute.max(1.0));
    }
    assert!(
        worst_f32 > 1e-3,
        "the f32 table was accurate after all: {worst_f32}"
    );
}

/// Repeat-wrapped SAT boxes across the border equal a brute-force wrapped sum.
#[test]
fn sat_repeat_across_the_border() {
    let img = Image2D::from_fn(8, 4, TexelFormat::R32F, |x, y| {
        Vec4::splat((x * 3 + y * 5) as f32)
    })
    .unwrap();
    let sat = SummedAreaTable::new(&img);
    let got = sat.box_average(-3.0, 2.0, 5.0, 7.0, [true, true]).x;
    let mut brute = 0.0;
    for y in 2..7 {
        for x in -3i32..5 {
            brute += img.fetch(x.rem_euclid(8) as u32, (y % 4) as u32).x;
        }
    }
    assert!(
        (got - brute / 40.0).abs() < 1e-5,
        "{got} vs {}",
        brute / 40.0
    );
}

/// Trilinear's overblur at grazing angles ("Mipmap limitations"): horizontal stripes seen
/// through a footprint 16 texels long along s and 1 along t. The ideal average keeps the full
/// contrast (the stripes do not vary along s); trilinear takes the level of the long axis and
/// washes them out, anisotropic x16 and EWA keep them.
#[test]
fn trilinear_overblurs_at_grazing_angles() {
    let n = 256u32;
    let img = Image2D::from_fn(n, n, TexelFormat::Rgba32F, |_, y| {
        Vec4::splat(((y / 4) % 2) as f32)
    })
    .unwrap();
    let tex = Texture2D::new(img);
    let d = Derivatives {
        dudx: 16.0 / n as f32,
        dvdx: 0.0,
        dudy: 0.0,
        dvdy: 1.0 / n as f32,
    };
    let contrast = |s: &Sampler| {
        let s = Sampler {
            v_axis: VAxis::Down,
            ..*s
        };
        let bright = tex.sample(&s, Vec2::new(0.4, 6.0 / n as f32), d).x; // centre of a 1 stripe
        let dark = tex.sample(&s, Vec2::new(0.4, 2.0 / n as f32), d).x; // centre of a 0 stripe
        bright - dark
    };
    let tri = contrast(&Sampler::trilinear());
    let aniso = contrast(&Sampler::anisotropic(16.0));
    let ewa = contrast(&Sampler {
        max_anisotropy: 16.0,
        ..Sampler::ewa()
    });
    assert!(tri < 0.1, "trilinear contrast {tri}");
    assert!(aniso > 0.7, "anisotropic contrast {aniso}");
    assert!(ewa > 0.5, "EWA contrast {ewa}");
}

/// Extremely eccentric ellipses: the EWA eccentricity clamp makes a 1e6:1 footprint cost and
/// look like a maxAniso:1 one (the minor axis is lengthened, documented in `ewa`).
#[test]
fn eccentric_ellipses_are_clamped() {
    let tex = gradient(64, 64);
    let s = Sampler::ewa();
    let major = Vec2::new(0.25, 0.0);
    let thin = tex.sample(
        &s,
        Vec2::new(0.5, 0.5),
        Derivatives::from_vectors(major, Vec2::new(0.0, 0.25e-6)),
    );
    let clamped = tex.sample(
        &s,
        Vec2::new(0.5, 0.5),
        Derivatives::from_vectors(major, Vec2::new(0.0, 0.25 / 8.0)),
    );
    assert!(
        (thin - clamped).abs().max_element() < 1e-6,
        "{thin} vs {clamped}"
    );
}

#[test]
#[cfg(feature = "image")]
fn missing_and_corrupt_files_are_named_in_the_error() {
    let dir = std::env::temp_dir().join(format!("nyquist-texture-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.png");
    match Texture2D::load(&missing, ColorSpace::Srgb) {
        Err(e @ TextureError::Io { .. }) => assert!(e.to_string().contains("missing.png"), "{e}"),
        other => panic!("expected an Io error, got {other:?}"),
    }
    let corrupt = dir.join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nthis is not a png").unwrap();
    match Texture2D::load(&corrupt, ColorSpace::Srgb) {
        Err(e @ TextureError::Decode { .. }) => {
            assert!(e.to_string().contains("corrupt.png"), "{e}");
        }
        other => panic!("expected a Decode error, got {other:?}"),
    }
    // And a real round trip through PNG.
    let img = Image2D::from_rgba8(
        3,
        2,
        (0..6).map(|i| [i * 40, 255 - i * 40, 7, 255]).collect(),
        ColorSpace::Srgb,
    )
    .unwrap();
    let path = dir.join("ok.png");
    img.save(&path).unwrap();
    let back = Image2D::load(&path, ColorSpace::Srgb).unwrap();
    assert_eq!(back.rgba8(), img.rgba8());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn formats_round_trip_through_fetch() {
    let c = Vec4::new(0.25, 0.5, 0.75, 1.0);
    for format in [
        TexelFormat::Rgba8Srgb,
        TexelFormat::Rgba8Unorm,
        TexelFormat::Rgba16F,
        TexelFormat::Rgba32F,
    ] {
        let img = Image2D::from_fn(2, 2, format, |_, _| c).unwrap();
        assert!(
            (img.fetch(1, 1) - c).abs().max_element() < 3e-3,
            "{format:?}"
        );
    }
    let r = Image2D::from_fn(2, 2, TexelFormat::R8, |_, _| c).unwrap();
    assert!(
        (r.fetch(0, 0) - Vec4::new(0.25, 0.25, 0.25, 1.0))
            .abs()
            .max_element()
            < 3e-3
    );
    assert!(matches!(
        Image2D::from_r32f(0, 3, vec![]),
        Err(TextureError::ZeroSize { .. })
    ));
    assert!(matches!(
        Image2D::from_r8(2, 2, vec![0; 3]),
        Err(TextureError::SizeMismatch { .. })
    ));
}
