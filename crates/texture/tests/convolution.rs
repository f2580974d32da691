//! Direct convolution: the course's example, the boundary modes, separable = dense, and the
//! laws of low-, high- and band-pass filters.

use nyquist_math::glam::Vec4;
use nyquist_texture::convolve::{
    Boundary, ConvolveError, Kernel1D, Kernel2D, Separable, band_pass_image, convolve_1d,
    convolve_1d_valid, convolve_2d, convolve_image, convolve_image_separable, convolve_separable,
    high_pass_image,
};
use nyquist_texture::{Image2D, TexelFormat};
use proptest::prelude::*;

const SIGNAL: [f32; 10] = [1.0, 3.0, 5.0, 3.0, 7.0, 1.0, 3.0, 8.0, 6.0, 4.0];
/// The notes' result: the outputs centred on samples 1 to 8 (the valid part).
const NOTES: [f32; 8] = [3.0, 4.0, 4.5, 4.5, 3.0, 3.75, 6.25, 6.0];

fn course_filter() -> Kernel1D {
    Kernel1D::new(vec![0.25, 0.5, 0.25]).unwrap()
}

#[test]
fn course_example_is_the_valid_part() {
    // Every value is a sum of quarters of small integers: exact in f32.
    assert_eq!(convolve_1d_valid(&SIGNAL, &course_filter()), NOTES);
}

#[test]
fn course_example_every_boundary_agrees_inside_and_differs_at_the_ends() {
    // (first, last) output under each boundary, by hand:
    // zero:   (0 + 2 + 3) / 4,   (6 + 8 + 0) / 4
    // clamp:  (1 + 2 + 3) / 4,   (6 + 8 + 4) / 4
    // wrap:   (4 + 2 + 3) / 4,   (6 + 8 + 1) / 4
    // mirror: (1 + 2 + 3) / 4,   (6 + 8 + 4) / 4 (the edge sample repeated, as clamp for radius 1)
    let ends = [
        (Boundary::Zero, 1.25, 3.5),
        (Boundary::Clamp, 1.5, 4.5),
        (Boundary::Wrap, 2.25, 3.75),
        (Boundary::Mirror, 1.5, 4.5),
    ];
    for (boundary, first, last) in ends {
        let out = convolve_1d(&SIGNAL, &course_filter(), boundary);
        let mut expected = vec![first];
        expected.extend(NOTES);
        expected.push(last);
        assert_eq!(out, expected, "{boundary:?}");
    }
}

#[test]
fn mirror_differs_from_clamp_for_wider_kernels() {
    let k = Kernel1D::new(vec![1.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
    // out[x] = s[x + 2]: past the end, mirror reads s[9], s[8]; clamp reads s[9] twice.
    let mirror = convolve_1d(&SIGNAL, &k, Boundary::Mirror);
    let clamp = convolve_1d(&SIGNAL, &k, Boundary::Clamp);
    assert_eq!(&mirror[8..], [4.0, 6.0]);
    assert_eq!(&clamp[8..], [4.0, 4.0]);
}

#[test]
fn kernels_wider_than_the_signal_never_read_outside() {
    let s = [1.0, 2.0];
    let k = Kernel1D::box_filter(9).unwrap();
    for boundary in [
        Boundary::Zero,
        Boundary::Clamp,
        Boundary::Wrap,
        Boundary::Mirror,
    ] {
        let out = convolve_1d(&s, &k, boundary);
        assert_eq!(out.len(), 2);
        assert!(out.iter().all(|v| v.is_finite()), "{boundary:?}: {out:?}");
    }
    // Wrap: the 9 samples around x = 0 are five of s[0] and four of s[1], around x = 1 the
    // other way round.
    let wrap = convolve_1d(&s, &k, Boundary::Wrap);
    assert!((wrap[0] - 13.0 / 9.0).abs() < 1e-6 && (wrap[1] - 14.0 / 9.0).abs() < 1e-6);
    assert!(convolve_1d_valid(&s, &k).is_empty());
}

#[test]
fn convolution_flips_the_kernel() {
    // A kernel [0, 0, 1] centred on tap 1 gives out[x] = s[x + 1 - 2] = s[x - 1]: a shift right.
    let k = Kernel1D::new(vec![0.0, 0.0, 1.0]).unwrap();
    let out = convolve_1d(&[1.0, 2.0, 3.0], &k, Boundary::Zero);
    assert_eq!(out, [0.0, 1.0, 2.0]);
}

#[test]
fn invalid_kernels_and_planes_are_errors() {
    assert_eq!(Kernel1D::new(vec![]), Err(ConvolveError::EmptyKernel));
    assert_eq!(
        Kernel1D::new(vec![1.0, f32::NAN]),
        Err(ConvolveError::NonFiniteTap { index: 1 })
    );
    assert!(matches!(
        Kernel1D::with_centre(vec![1.0], 1),
        Err(ConvolveError::CentreOutside { centre: 1, len: 1 })
    ));
    assert!(matches!(
        Kernel1D::gaussian(0.0),
        Err(ConvolveError::InvalidSigma(_))
    ));
    assert!(matches!(
        Kernel1D::gaussian(f32::NAN),
        Err(ConvolveError::InvalidSigma(_))
    ));
    assert_eq!(Kernel1D::box_filter(0), Err(ConvolveError::ZeroWidthBox));
    assert!(matches!(
        Kernel2D::new(2, 2, vec![1.0; 3]),
        Err(ConvolveError::KernelSizeMismatch {
            expected: 4,
            got: 3,
            ..
        })
    ));
    let k = Kernel2D::new(1, 1, vec![1.0]).unwrap();
    assert!(matches!(
        convolve_2d(&[1.0; 5], 2, 3, &k, Boundary::Zero),
        Err(ConvolveError::PlaneSizeMismatch {
            expected: 6,
            got: 5,
            ..
        })
    ));
    assert!(convolve_2d(&[], 0, 0, &k, Boundary::Zero).is_err());
}

/// A direct per-sample reference of the definition, through `Boundary::index`.
fn reference_2d(plane: &[f32], w: usize, h: usize, k: &Kernel2D, boundary: Boundary) -> Vec<f32> {
    let (cx, cy) = k.centre();
    let mut out = vec![0.0f64; w * h];
    for y in 0..h {
        for x in 0..w {
            let mut sum = 0.0f64;
            for j in 0..k.height() {
                for i in 0..k.width() {
                    let sy = boundary.index(y as i64 + cy as i64 - j as i64, h);
                    let sx = boundary.index(x as i64 + cx as i64 - i as i64, w);
                    if let (Some(sx), Some(sy)) = (sx, sy) {
                        sum +=
                            f64::from(k.taps()[j * k.width() + i]) * f64::from(plane[sy * w + sx]);
                    }
                }
            }
            out[y * w + x] = sum;
        }
    }
    out.into_iter().map(|v| v as f32).collect()
}

fn boundary_strategy() -> impl Strategy<Value = Boundary> {
    prop_oneof![
        Just(Boundary::Zero),
        Just(Boundary::Clamp),
        Just(Boundary::Wrap),
        Just(Boundary::Mirror)
    ]
}

fn plane_strategy() -> impl Strategy<Value = (usize, usize, Vec<f32>)> {
    (1usize..12, 1usize..12)
        .prop_flat_map(|(w, h)| (Just(w), Just(h), prop::collection::vec(-1.0f32..1.0, w * h)))
}

fn kernel_strategy() -> impl Strategy<Value = Kernel2D> {
    (1usize..8, 1usize..8)
        .prop_flat_map(|(w, h)| {
            (
                Just(w),
                Just(h),
                prop::collection::vec(-1.0f32..1.0, w * h),
                0..w,
                0..h,
            )
        })
        .prop_map(|(w, h, taps, cx, cy)| Kernel2D::with_centre(w, h, taps, cx, cy).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The padded fast path equals the definition, for any sizes (kernels wider than the plane
    /// included), centres and boundaries: |error| <= 1e-5 * sum |k| (inputs in [-1, 1]).
    #[test]
    fn dense_matches_definition(
        (w, h, plane) in plane_strategy(),
        k in kernel_strategy(),
        boundary in boundary_strategy(),
    ) {
        let fast = convolve_2d(&plane, w, h, &k, boundary).unwrap();
        let slow = reference_2d(&plane, w, h, &k, boundary);
        let tol = 1e-5 * k.taps().iter().map(|t| t.abs()).sum::<f32>().max(1.0);
        for (i, (a, b)) in fast.iter().zip(&slow).enumerate() {
            prop_assert!((a - b).abs() <= tol, "sample {}: {} vs {} ({:?})", i, a, b, k);
        }
    }

    /// Two 1D passes equal the dense outer product.
    #[test]
    fn separable_matches_dense(
        (w, h, plane) in plane_strategy(),
        hx in prop::collection::vec(-1.0f32..1.0, 1..8),
        vy in prop::collection::vec(-1.0f32..1.0, 1..8),
        boundary in boundary_strategy(),
    ) {
        let sep = Separable {
            horizontal: Kernel1D::new(hx).unwrap(),
            vertical: Kernel1D::new(vy).unwrap(),
        };
        let a = convolve_separable(&plane, w, h, &sep, boundary).unwrap();
        let b = convolve_2d(&plane, w, h, &sep.to_kernel2d(), boundary).unwrap();
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            prop_assert!((x - y).abs() <= 1e-4, "sample {}: {} vs {}", i, x, y);
        }
    }

    /// 1D convolution is 2D convolution of a one-row plane.
    #[test]
    fn one_d_is_a_row(
        signal in prop::collection::vec(-1.0f32..1.0, 1..20),
        taps in prop::collection::vec(-1.0f32..1.0, 1..9),
        boundary in boundary_strategy(),
    ) {
        let k1 = Kernel1D::new(taps.clone()).unwrap();
        let k2 = Kernel2D::new(taps.len(), 1, taps).unwrap();
        let a = convolve_1d(&signal, &k1, boundary);
        let b = convolve_2d(&signal, signal.len(), 1, &k2, boundary).unwrap();
        prop_assert_eq!(a, b);
    }
}

fn noise_image(w: u32, h: u32) -> Image2D {
    Image2D::from_fn(w, h, TexelFormat::Rgba32F, |x, y| {
        let v = |s: u32| {
            let n = (x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663) ^ s)
                .wrapping_mul(2_654_435_761);
            (n >> 8) as f32 / (1u32 << 24) as f32
        };
        Vec4::new(v(1), v(2), v(3), v(4))
    })
    .unwrap()
}

fn max_abs_diff(a: &Image2D, b: &Image2D) -> f32 {
    a.to_linear()
        .iter()
        .zip(b.to_linear())
        .map(|(x, y)| (*x - y).abs().max_element())
        .fold(0.0, f32::max)
}

#[test]
fn low_pass_keeps_constants_and_the_mean() {
    let grey = Image2D::from_fn(9, 7, TexelFormat::Rgba32F, |_, _| Vec4::splat(0.3)).unwrap();
    for boundary in [Boundary::Clamp, Boundary::Wrap, Boundary::Mirror] {
        let g = convolve_image_separable(&grey, &Separable::gaussian(2.0).unwrap(), boundary);
        assert!(max_abs_diff(&g, &grey) < 1e-6, "{boundary:?}");
    }
    // Under wrap a normalised kernel keeps the image's mean exactly (up to rounding).
    let img = noise_image(16, 12);
    let blurred =
        convolve_image_separable(&img, &Separable::box_filter(5).unwrap(), Boundary::Wrap);
    assert!((blurred.mean() - img.mean()).abs().max_element() < 1e-5);
    // And it lowers the variance.
    let var = |i: &Image2D| {
        let m = i.mean().x;
        i.to_linear().iter().map(|t| (t.x - m).powi(2)).sum::<f32>()
    };
    assert!(var(&blurred) < 0.5 * var(&img));
}

#[test]
fn high_pass_is_identity_minus_low_pass() {
    let img = noise_image(13, 11);
    let low = Separable::gaussian(1.2).unwrap();
    for boundary in [
        Boundary::Zero,
        Boundary::Clamp,
        Boundary::Wrap,
        Boundary::Mirror,
    ] {
        let fast = high_pass_image(&img, &low, boundary);
        let dense = convolve_image(&img, &Kernel2D::high_pass(&low.to_kernel2d()), boundary);
        assert!(max_abs_diff(&fast, &dense) < 1e-5, "{boundary:?}");
        // Low + high = the image.
        let lp = convolve_image_separable(&img, &low, boundary);
        let sum = Image2D::from_linear(
            13,
            11,
            TexelFormat::Rgba32F,
            &lp.to_linear()
                .iter()
                .zip(fast.to_linear())
                .map(|(a, b)| *a + b)
                .collect::<Vec<_>>(),
        )
        .unwrap();
        assert!(max_abs_diff(&sum, &img) < 1e-5);
    }
    // A high-pass of a constant is zero (away from a zero boundary).
    let grey = Image2D::from_fn(8, 8, TexelFormat::Rgba32F, |_, _| Vec4::splat(0.7)).unwrap();
    let hp = high_pass_image(&grey, &low, Boundary::Clamp);
    assert!(hp.to_linear().iter().all(|t| t.abs().max_element() < 1e-6));
}

#[test]
fn band_pass_is_the_difference_of_two_low_passes() {
    let img = noise_image(12, 12);
    let narrow = Separable::gaussian(0.8).unwrap();
    let wide = Separable::gaussian(2.5).unwrap();
    let fast = band_pass_image(&img, &narrow, &wide, Boundary::Mirror);
    let dense = convolve_image(
        &img,
        &Kernel2D::band_pass(&narrow.to_kernel2d(), &wide.to_kernel2d()),
        Boundary::Mirror,
    );
    assert!(max_abs_diff(&fast, &dense) < 1e-5);
    // Band-pass kernels sum to zero: constants vanish.
    let k = Kernel2D::band_pass(&narrow.to_kernel2d(), &wide.to_kernel2d());
    assert!(k.taps().iter().sum::<f32>().abs() < 1e-5);
}

#[test]
fn images_of_any_format_convolve_in_linear_light() {
    // An sRGB 8-bit image is decoded to linear before filtering: the mean of black and white
    // columns is linear 0.5, not sRGB 0.5 (0.214 linear).
    let stripes = Image2D::from_fn(4, 2, TexelFormat::Rgba8Srgb, |x, _| {
        Vec4::new((x % 2) as f32, (x % 2) as f32, (x % 2) as f32, 1.0)
    })
    .unwrap();
    let out = convolve_image_separable(
        &stripes,
        &Separable {
            horizontal: Kernel1D::box_filter(2).unwrap(),
            vertical: Kernel1D::identity(),
        },
        Boundary::Wrap,
    );
    assert_eq!(out.format(), TexelFormat::Rgba32F);
    assert!((out.fetch(1, 0).x - 0.5).abs() < 1e-6);
    assert!((out.fetch(1, 0).w - 1.0).abs() < 1e-6);
}
