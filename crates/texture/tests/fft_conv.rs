//! FFT convolution equals direct convolution within the stated tolerance:
//! |fft - direct| <= 1e-5 * sum|k| * max|s| * log2(nx * ny), nx, ny the transform sizes.

use nyquist_math::glam::Vec4;
use nyquist_texture::convolve::{
    Boundary, Kernel1D, Kernel2D, Separable, convolve_1d, convolve_2d, convolve_image,
};
use nyquist_texture::fft::{fft_convolve_1d, fft_convolve_2d, fft_convolve_image, fft_size};
use nyquist_texture::{Image2D, TexelFormat};
use proptest::prelude::*;

fn tolerance(k: &[f32], s: &[f32], n: usize) -> f32 {
    let sum_k: f32 = k.iter().map(|t| t.abs()).sum();
    let max_s = s.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    1e-5 * sum_k * max_s.max(1e-3) * (n.max(2) as f32).log2()
}

fn boundary_strategy() -> impl Strategy<Value = Boundary> {
    prop_oneof![
        Just(Boundary::Zero),
        Just(Boundary::Clamp),
        Just(Boundary::Wrap),
        Just(Boundary::Mirror)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn fft_2d_matches_direct(
        (w, h, plane) in (1usize..40, 1usize..40).prop_flat_map(|(w, h)| {
            (Just(w), Just(h), prop::collection::vec(-4.0f32..4.0, w * h))
        }),
        (kw, kh, taps, cx, cy) in (1usize..12, 1usize..12).prop_flat_map(|(w, h)| {
            (Just(w), Just(h), prop::collection::vec(-1.0f32..1.0, w * h), 0..w, 0..h)
        }),
        boundary in boundary_strategy(),
    ) {
        let k = Kernel2D::with_centre(kw, kh, taps, cx, cy).unwrap();
        let direct = convolve_2d(&plane, w, h, &k, boundary).unwrap();
        let fast = fft_convolve_2d(&plane, w, h, &k, boundary).unwrap();
        let n = fft_size(w + kw - 1) * fft_size(h + kh - 1);
        let tol = tolerance(k.taps(), &plane, n);
        for (i, (a, b)) in direct.iter().zip(&fast).enumerate() {
            prop_assert!((a - b).abs() <= tol,
                "sample {} of {}x{}: direct {} fft {} tol {} kernel {:?} {:?}", i, w, h, a, b, tol, k, boundary);
        }
    }

    #[test]
    fn fft_1d_matches_direct(
        signal in prop::collection::vec(-4.0f32..4.0, 1..200),
        taps in prop::collection::vec(-1.0f32..1.0, 1..40),
        boundary in boundary_strategy(),
    ) {
        let k = Kernel1D::new(taps).unwrap();
        let direct = convolve_1d(&signal, &k, boundary);
        let fast = fft_convolve_1d(&signal, &k, boundary);
        let tol = tolerance(k.taps(), &signal, fft_size(signal.len() + k.len() - 1));
        for (i, (a, b)) in direct.iter().zip(&fast).enumerate() {
            prop_assert!((a - b).abs() <= tol, "sample {}: {} vs {} tol {}", i, a, b, tol);
        }
    }
}

#[test]
fn fft_image_matches_direct_on_every_channel() {
    // Two channels share a complex transform: check the pairing keeps them apart.
    let img = Image2D::from_fn(37, 23, TexelFormat::Rgba32F, |x, y| {
        Vec4::new(
            (x as f32 * 0.3).sin(),
            (y as f32 * 0.7).cos(),
            ((x * y) % 7) as f32 / 7.0,
            if (x + y) % 2 == 0 { 1.0 } else { 0.0 },
        )
    })
    .unwrap();
    let k = Separable::gaussian(3.0).unwrap().to_kernel2d();
    for boundary in [
        Boundary::Zero,
        Boundary::Clamp,
        Boundary::Wrap,
        Boundary::Mirror,
    ] {
        let direct = convolve_image(&img, &k, boundary).to_linear();
        let fast = fft_convolve_image(&img, &k, boundary).to_linear();
        let worst = direct
            .iter()
            .zip(&fast)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0, f32::max);
        assert!(worst < 2e-5, "{boundary:?}: {worst}");
    }
}

#[test]
fn fft_sizes_are_smooth() {
    for n in 1..500 {
        let m = fft_size(n);
        assert!(m >= n);
        let mut r = m;
        for p in [2, 3, 5] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        assert_eq!(r, 1, "{n} -> {m}");
    }
}
