//! Spectra: known transforms, Parseval, and the notes' observation that box filters of growing
//! size shrink the spectrum.

use nyquist_math::glam::Vec4;
use nyquist_texture::convolve::{Boundary, Separable, convolve_image_separable};
use nyquist_texture::spectrum::Spectrum;
use nyquist_texture::{Image2D, TexelFormat};

fn noise(w: u32, h: u32) -> Image2D {
    Image2D::from_fn(w, h, TexelFormat::Rgba32F, |x, y| {
        let n =
            (x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663)).wrapping_mul(2_654_435_761);
        Vec4::new(
            (n >> 8) as f32 / (1u32 << 24) as f32,
            ((n >> 4) & 0xff) as f32 / 255.0,
            (n & 0xff) as f32 / 255.0,
            1.0,
        )
    })
    .unwrap()
}

#[test]
fn parseval_holds_on_odd_sizes() {
    // sum |F|^2 / (w h)^2 = mean of the squared samples (Parseval, with our 1 / (w h) scale).
    let (w, h) = (21, 15);
    let plane: Vec<f32> = (0..w * h)
        .map(|i| ((i * 37) % 11) as f32 / 11.0 - 0.3)
        .collect();
    let s = Spectrum::of_plane(&plane, w, h).unwrap();
    let energy = s.energy_above(-1.0);
    let mean_sq = plane.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>() / (w * h) as f64;
    assert!(
        (energy - mean_sq).abs() < 1e-5 * mean_sq,
        "{energy} vs {mean_sq}"
    );
    // The DC bin sits at (w / 2, h / 2) and holds the mean.
    let mean = plane.iter().sum::<f32>() / (w * h) as f32;
    assert!((s.magnitude()[(h / 2) * w + w / 2] - mean.abs()).abs() < 1e-5);
}

#[test]
fn a_diagonal_cosine_has_two_peaks() {
    let img = Image2D::from_fn(40, 30, TexelFormat::R32F, |x, y| {
        let phase = std::f32::consts::TAU * (3.0 * x as f32 / 40.0 + 5.0 * y as f32 / 30.0);
        Vec4::splat(phase.cos())
    })
    .unwrap();
    let s = Spectrum::of_image(&img);
    // R32F expands to (r, r, r, 1): luminance = r.
    for (fx, fy) in [(3, 5), (-3, -5)] {
        assert!(
            (s.at(fx, fy) - 0.5).abs() < 1e-4,
            "{fx},{fy}: {}",
            s.at(fx, fy)
        );
    }
    let rest: f32 = s.magnitude().iter().sum::<f32>() - s.at(3, 5) - s.at(-3, -5);
    assert!(rest < 1e-3, "{rest}");
}

fn energies_after_boxes(img: &Image2D, cutoff: f32) -> Vec<f64> {
    (1..=9)
        .map(|width| {
            let filtered = convolve_image_separable(
                img,
                &Separable::box_filter(width).unwrap(),
                Boundary::Wrap,
            );
            Spectrum::of_image(&filtered).energy_above(cutoff)
        })
        .collect()
}

fn assert_falling(energies: &[f64], what: &str) {
    for (i, pair) in energies.windows(2).enumerate() {
        assert!(
            pair[1] < pair[0],
            "{what}: box {} leaves {}, not less than box {}'s {} (all: {energies:?})",
            i + 2,
            pair[1],
            i + 1,
            pair[0]
        );
    }
}

#[test]
fn growing_box_filters_shrink_the_spectrum() {
    // An impulse has a flat spectrum, so its filtered spectrum is the box's own response,
    // |sin(pi f b) / (b sin(pi f))| per axis: its energy above every cutoff falls strictly as the
    // width b grows from 1 to 9 (even at 0.4 cycles per sample, where sidelobes make the steps
    // small: 2.13 -> 2.04 (x 1/64^2) from width 7 to 8). Wrap boundary: the filtered image stays
    // periodic, as the DFT assumes.
    let impulse = Image2D::from_fn(64, 64, TexelFormat::Rgba32F, |x, y| {
        Vec4::splat(if (x, y) == (32, 32) { 1.0 } else { 0.0 })
    })
    .unwrap();
    for cutoff in [0.125, 0.25, 0.3, 0.4] {
        assert_falling(
            &energies_after_boxes(&impulse, cutoff),
            &format!("impulse, cutoff {cutoff}"),
        );
    }
    // Noise: the same in expectation; one noise image's spectrum fluctuates, so near the corners
    // neighbouring widths can swap (seen at 0.4 between widths 7 and 8). Below 0.25 the margins
    // are large.
    let img = noise(64, 64);
    for cutoff in [0.125, 0.25] {
        assert_falling(
            &energies_after_boxes(&img, cutoff),
            &format!("noise, cutoff {cutoff}"),
        );
    }
}

#[test]
fn log_image_maps_the_peak_to_white_and_the_floor_to_black() {
    let s = Spectrum::of_image(&noise(16, 16));
    let img = s.to_image(3.0);
    let texels = img.to_linear();
    let max = texels.iter().map(|t| t.x).fold(0.0f32, f32::max);
    assert!((max - 1.0).abs() < 1e-6);
    assert!(texels.iter().all(|t| (0.0..=1.0).contains(&t.x)));
    // A constant image has only DC: one white pixel at the centre, the rest black.
    let flat = Image2D::from_fn(8, 8, TexelFormat::Rgba32F, |_, _| Vec4::splat(0.5)).unwrap();
    let picture = Spectrum::of_image(&flat).to_image(4.0);
    assert_eq!(picture.fetch(4, 4).x, 1.0);
    assert!(picture.to_linear().iter().filter(|t| t.x > 0.0).count() == 1);
}
