//! Prefilter, then sample: the box at rate r is the ordered-grid average, the three
//! convolution methods agree, and prefiltering beats one sample per pixel against the exact
//! area on nyquist-raster's edge scenes.

use nyquist_raster::reference::{FlatScene, ImageError};
use nyquist_raster::resolve::{resolve_box, shade_ssaa};
use nyquist_raster::{RasterState, Rasterizer, SampleCount, VisibilityBuffer};
use nyquist_render::prefilter::{
    ConvolutionMethod, PixelFilter, PrefilterError, coverage_at_rate, pixel_kernel,
    prefilter_and_sample,
};

const METHODS: [ConvolutionMethod; 3] = [
    ConvolutionMethod::Separable,
    ConvolutionMethod::Fft,
    ConvolutionMethod::AtCentres,
];

/// A deterministic noise plane in [0, 1).
fn noise(len: usize) -> Vec<f32> {
    let mut x = 0x2545_f491_u32;
    (0..len)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            (x >> 8) as f32 / (1u32 << 24) as f32
        })
        .collect()
}

#[test]
fn box_prefilter_is_the_block_average_by_every_method() {
    for rate in [1u32, 2, 3, 4, 5] {
        let (w, h) = (7u32, 5u32);
        let (fw, r) = ((w * rate) as usize, rate as usize);
        let fine = noise(fw * (h * rate) as usize);
        for method in METHODS {
            let out = prefilter_and_sample(&fine, rate, w, h, PixelFilter::Box, method).unwrap();
            for y in 0..h as usize {
                for x in 0..w as usize {
                    let mut sum = 0.0f64;
                    for j in 0..r {
                        for i in 0..r {
                            sum += f64::from(fine[(y * r + j) * fw + x * r + i]);
                        }
                    }
                    let mean = sum / (r * r) as f64;
                    let got = f64::from(out[y * w as usize + x]);
                    assert!(
                        (got - mean).abs() < 1e-5,
                        "rate {rate}, {method:?}, pixel ({x}, {y}): {got} vs {mean}"
                    );
                }
            }
        }
    }
}

#[test]
fn tent_methods_agree_and_keep_constants_at_the_border() {
    let (w, h, rate) = (6u32, 4u32, 4u32);
    let len = (w * h * rate * rate) as usize;
    let fine = noise(len);
    let reference = prefilter_and_sample(
        &fine,
        rate,
        w,
        h,
        PixelFilter::Tent,
        ConvolutionMethod::Separable,
    )
    .unwrap();
    for method in METHODS {
        let out = prefilter_and_sample(&fine, rate, w, h, PixelFilter::Tent, method).unwrap();
        for (a, b) in out.iter().zip(&reference) {
            assert!((a - b).abs() < 1e-5, "{method:?}: {a} vs {b}");
        }
        // A constant plane stays constant, border pixels included (clamped reads).
        let flat =
            prefilter_and_sample(&vec![0.3; len], rate, w, h, PixelFilter::Tent, method).unwrap();
        assert!(
            flat.iter().all(|v| (v - 0.3).abs() < 1e-6),
            "{method:?}: {flat:?}"
        );
    }
    for rate in 1..9 {
        let (k, _) = pixel_kernel(PixelFilter::Tent, rate);
        let taps = k.taps();
        let sum: f32 = taps.iter().sum();
        assert!((sum - 1.0).abs() < 1e-6, "rate {rate}: {taps:?}");
        // Symmetric about the pixel centre, two pixels wide.
        assert!(
            taps.iter()
                .zip(taps.iter().rev())
                .all(|(a, b)| (a - b).abs() < 1e-7)
        );
        assert!(taps.len() as u32 <= 2 * rate);
    }
}

#[test]
fn bad_rates_and_sizes_are_errors() {
    let fine = vec![0.0; 16];
    assert_eq!(
        prefilter_and_sample(&fine, 0, 2, 2, PixelFilter::Box, ConvolutionMethod::Fft),
        Err(PrefilterError::Rate(0))
    );
    assert!(matches!(
        prefilter_and_sample(&fine, 2, 3, 2, PixelFilter::Box, ConvolutionMethod::Fft),
        Err(PrefilterError::Size {
            expected: 24,
            got: 16,
            ..
        })
    ));
    assert!(
        prefilter_and_sample(&[], 1, 0, 0, PixelFilter::Box, ConvolutionMethod::Separable).is_err()
    );
    let mut raster = Rasterizer::new(1).unwrap();
    let huge = FlatScene::fan(9000, 10, 4);
    assert!(matches!(
        coverage_at_rate(&huge, 2, &mut raster),
        Err(PrefilterError::Size { .. })
    ));
    assert_eq!(
        coverage_at_rate(&huge, 65, &mut raster),
        Err(PrefilterError::Rate(65))
    );
}

/// One sample per pixel through nyquist-raster, the baseline.
fn one_sample(scene: &FlatScene, raster: &mut Rasterizer) -> Vec<f32> {
    let mut vis = VisibilityBuffer::new(scene.width, scene.height, SampleCount::X1).unwrap();
    raster.draw(
        &mut vis,
        &scene.vertices,
        &scene.triangles,
        &RasterState::default(),
    );
    let bg = scene.background;
    let shaded = shade_ssaa(&vis, [bg; 3], |id, _, _| [scene.values[id as usize]; 3]);
    resolve_box(&shaded.image).iter().map(|p| p[0]).collect()
}

#[test]
fn prefiltering_beats_one_sample_against_the_exact_area() {
    let mut raster = Rasterizer::new(1).unwrap();
    for (name, scene) in [
        ("slivers", FlatScene::slivers(64, 64, 16)),
        ("fan", FlatScene::fan(64, 64, 32)),
        ("checkerboard", FlatScene::checkerboard(64, 64, 5.3, 0.37)),
    ] {
        let exact = scene.exact_image();
        let e1 = ImageError::measure(&one_sample(&scene, &mut raster), &exact);
        let mut last = e1;
        for rate in [2, 4, 8] {
            let fine = coverage_at_rate(&scene, rate, &mut raster).unwrap();
            let img = prefilter_and_sample(
                &fine,
                rate,
                scene.width,
                scene.height,
                PixelFilter::Box,
                ConvolutionMethod::AtCentres,
            )
            .unwrap();
            let e = ImageError::measure(&img, &exact);
            assert!(
                e.rmse < last.rmse,
                "{name}, rate {rate}: {e:?} after {last:?}"
            );
            last = e;
        }
        // 64 samples per pixel, box: at least 4x less RMSE than one sample.
        assert!(last.rmse * 4.0 < e1.rmse, "{name}: 1x {e1:?}, 8x8 {last:?}");
        // The tent trades blur for aliasing: against a box reference it still beats 1x.
        let fine = coverage_at_rate(&scene, 4, &mut raster).unwrap();
        let tent = prefilter_and_sample(
            &fine,
            4,
            scene.width,
            scene.height,
            PixelFilter::Tent,
            ConvolutionMethod::Separable,
        )
        .unwrap();
        let et = ImageError::measure(&tent, &exact);
        assert!(et.rmse < e1.rmse, "{name}: tent {et:?}, 1x {e1:?}");
    }
}

#[test]
fn tiny_images_never_read_outside() {
    for (w, h) in [(1u32, 1u32), (1, 3), (4, 1)] {
        for rate in 1..=5u32 {
            let fine = noise((w * h * rate * rate) as usize);
            for filter in [PixelFilter::Box, PixelFilter::Tent] {
                for method in METHODS {
                    let out = prefilter_and_sample(&fine, rate, w, h, filter, method).unwrap();
                    assert_eq!(out.len(), (w * h) as usize);
                    // A weighted mean of values in [0, 1).
                    assert!(
                        out.iter().all(|v| (-1e-6..1.0 + 1e-6).contains(v)),
                        "{out:?}"
                    );
                }
            }
        }
    }
}
