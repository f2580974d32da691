//! Convolution: nyquist-texture's direct dense, direct separable and FFT convolution of one
//! noise plane by Gaussian kernels of growing width, against the direct sum in f64.
//!
//! The kernel of width `w` is a Gaussian of `sigma = w / 6` cut to `w` taps and normalised
//! (f32 taps); its 2D form is the outer product. The boundary wraps (periodic), which the
//! reference computes by indices modulo the size, written here.

use super::measure::{plane_error, time_median};
use super::{Bench, Config, Experiment, GroundTruth, Measurement, PlotKind, ReportError, Study};
use crate::texture::convolve::{Boundary, Kernel1D, Separable, convolve_2d, convolve_separable};
use crate::texture::fft::fft_convolve_2d;

fn widths(config: &Config) -> &'static [usize] {
    if config.quick {
        &[3, 9, 21]
    } else {
        &[3, 5, 9, 15, 21, 31, 45, 63]
    }
}

fn side(config: &Config) -> usize {
    if config.quick { 64 } else { 256 }
}

/// The three methods.
const METHODS: [&str; 3] = ["direct 2D", "separable", "FFT"];

pub(super) fn measurement_count(config: &Config) -> usize {
    widths(config).len() * (METHODS.len() + 1)
}

/// A deterministic hash noise in `[0, 1)`.
fn plane(side: usize) -> Vec<f32> {
    (0..side * side)
        .map(|i| ((i as u32).wrapping_mul(2_654_435_761) >> 8) as f32 / (1u32 << 24) as f32)
        .collect()
}

/// The wrapped convolution of the `side x side` `plane` by the outer product of `taps` with
/// itself (centre tap `len / 2`), summed in f64.
fn direct_f64(plane: &[f32], side: usize, taps: &[f32]) -> Vec<f64> {
    let n = side as i64;
    let c = (taps.len() / 2) as i64;
    let k: Vec<f64> = taps.iter().map(|&t| f64::from(t)).collect();
    let mut out = vec![0.0; side * side];
    for y in 0..n {
        for x in 0..n {
            let mut sum = 0.0;
            for (j, kj) in k.iter().enumerate() {
                let sy = (y + c - j as i64).rem_euclid(n) as usize;
                let row = &plane[sy * side..(sy + 1) * side];
                for (i, ki) in k.iter().enumerate() {
                    let sx = (x + c - i as i64).rem_euclid(n) as usize;
                    sum += kj * ki * f64::from(row[sx]);
                }
            }
            out[(y * n + x) as usize] = sum;
        }
    }
    out
}

pub(super) fn run(bench: &mut Bench<'_>) -> Result<Study, ReportError> {
    let side = side(&bench.config);
    let input = plane(side);
    let fail = |e: crate::texture::convolve::ConvolveError| ReportError::Measure(e.to_string());
    let mut measurements = Vec::new();
    for &width in widths(&bench.config) {
        bench.step(&format!("convolution: the f64 reference, width {width}"));
        let kernel = Kernel1D::gaussian_of_width(width).map_err(fail)?;
        let reference = direct_f64(&input, side, kernel.taps());
        let separable = Separable::symmetric(kernel);
        let dense = separable.to_kernel2d();
        for method in METHODS {
            bench.step(&format!("convolution: {method}, width {width}"));
            let (ms, out, function) = match method {
                "direct 2D" => {
                    let (ms, out) = time_median(bench.timing, || {
                        convolve_2d(&input, side, side, &dense, Boundary::Wrap).map_err(fail)
                    })?;
                    (ms, out, super::function_name(&convolve_2d))
                }
                "separable" => {
                    let (ms, out) = time_median(bench.timing, || {
                        convolve_separable(&input, side, side, &separable, Boundary::Wrap)
                            .map_err(fail)
                    })?;
                    (ms, out, super::function_name(&convolve_separable))
                }
                _ => {
                    let (ms, out) = time_median(bench.timing, || {
                        fft_convolve_2d(&input, side, side, &dense, Boundary::Wrap).map_err(fail)
                    })?;
                    (ms, out, super::function_name(&fft_convolve_2d))
                }
            };
            measurements.push(Measurement {
                method: format!("{method} {width}"),
                family: method.to_owned(),
                function,
                time_ms: ms,
                error: plane_error(&out, &reference),
                parameter: Some(width as f64),
            });
        }
    }
    let findings = findings(&measurements);
    Ok(Study {
        id: "convolution".to_owned(),
        experiment: Experiment::Convolution,
        title: "Convolution: direct against FFT".to_owned(),
        scene: format!(
            "a {side} x {side} hash-noise plane in [0, 1) convolved by square Gaussian kernels \
             (sigma = width / 6) with a periodic boundary"
        ),
        size: [side as u32, side as u32],
        ground_truth: GroundTruth {
            function: super::function_name(&direct_f64),
            description: format!(
                "the direct sum over every tap in f64 (the f32 taps widened), indices modulo \
                 {side}"
            ),
        },
        measurements,
        curves: Vec::new(),
        plot: PlotKind::TimeVsParameter,
        findings,
    })
}

/// The crossovers: the narrowest kernel from which the FFT is faster than each direct method.
fn findings(ms: &[Measurement]) -> Vec<String> {
    let time = |family: &str, width: f64| {
        ms.iter()
            .find(|m| m.family == family && m.parameter == Some(width))
            .map(|m| m.time_ms)
    };
    let mut widths: Vec<f64> = ms.iter().filter_map(|m| m.parameter).collect();
    widths.dedup();
    let mut out = Vec::new();
    for direct in ["direct 2D", "separable"] {
        let crossover = widths
            .iter()
            .find(|&&w| matches!((time("FFT", w), time(direct, w)), (Some(f), Some(d)) if f < d));
        out.push(match crossover {
            Some(w) => format!("The FFT is faster than {direct} from width {w} on."),
            None => format!("The FFT is slower than {direct} at every width measured."),
        });
    }
    let worst = ms
        .iter()
        .filter(|m| m.family == "FFT")
        .map(|m| m.error.max)
        .fold(0.0f64, f64::max);
    out.push(format!(
        "The FFT's largest error at any width is {worst:.2e}."
    ));
    out
}
