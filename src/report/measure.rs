//! Timing (the median of timed runs after untimed warm-up runs) and image error (linear and
//! 8-bit sRGB), shared by every experiment.

use super::{ErrorFigures, ReportError};
use crate::render::reference::rgb_error;
use crate::render::{Frame, RenderSettings, Renderer, Scene};
use crate::shade::color::{Encoding, to_unorm8};
use std::time::Instant;

/// How each method is timed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Timing {
    /// Untimed runs first (pyramids built, buffers allocated, caches warm).
    pub(crate) warmup: u32,
    /// Timed runs at least; the median is reported.
    pub(crate) runs: u32,
    /// Further timed runs while the timed runs add up to less than this many milliseconds (at
    /// most [`MAX_RUNS`] in all), so that frames of a fraction of a millisecond get a median
    /// of many.
    pub(crate) min_total_ms: f64,
}

/// The most timed runs of one method.
pub(crate) const MAX_RUNS: usize = 1000;

impl Timing {
    /// Whether another timed run is due after `times`.
    fn more(&self, times: &[f64]) -> bool {
        let total: f64 = times.iter().sum();
        times.len() < self.runs.max(1) as usize
            || (total < self.min_total_ms && times.len() < MAX_RUNS)
    }
}

/// The median of `times` (0 for none).
pub(crate) fn median(times: &[f64]) -> f64 {
    let mut sorted = times.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => sorted[n / 2],
        _ => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// Run `f` `timing.warmup` times untimed, then `timing.runs` times timed; the median time in
/// milliseconds and the last run's result.
pub(crate) fn time_median<T>(
    timing: Timing,
    mut f: impl FnMut() -> Result<T, ReportError>,
) -> Result<(f64, T), ReportError> {
    for _ in 0..timing.warmup {
        f()?;
    }
    let mut times = Vec::new();
    let mut last = None;
    while timing.more(&times) {
        let t = Instant::now();
        let out = f()?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(out);
    }
    let last = last.ok_or_else(|| ReportError::Measure("no timed run".into()))?;
    Ok((median(&times), last))
}

/// [`time_median`] of [`Renderer::render`], recycling each frame's buffers into the next as an
/// interactive program would: the median frame time and the last frame.
pub(crate) fn time_frames(
    renderer: &mut Renderer,
    timing: Timing,
    scene: &Scene,
    settings: &RenderSettings,
) -> Result<(f64, Frame), ReportError> {
    for _ in 0..timing.warmup {
        let frame = renderer.render(scene, settings)?;
        renderer.recycle(frame);
    }
    let mut times = Vec::new();
    let mut last: Option<Frame> = None;
    while timing.more(&times) {
        if let Some(previous) = last.take() {
            renderer.recycle(previous);
        }
        let t = Instant::now();
        let frame = renderer.render(scene, settings)?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        last = Some(frame);
    }
    let last = last.ok_or_else(|| ReportError::Measure("no timed frame".into()))?;
    Ok((median(&times), last))
}

/// PSNR in dB of `rmse` for a signal peak of `peak`; `None` when exact.
fn psnr(rmse: f64, peak: f64) -> Option<f64> {
    (rmse > 0.0).then(|| 20.0 * (peak / rmse).log10())
}

/// The error of an RGBA `image` against `reference` over RGB, where `mask` (if any) is true:
/// in linear light with each channel clamped to `[0, 1]` (nyquist-render's `rgb_error`), and
/// after both are sRGB-encoded to 8 bits as a PNG stores them.
pub(crate) fn image_error(
    image: &[[f32; 4]],
    reference: &[[f32; 4]],
    mask: Option<&[bool]>,
) -> ErrorFigures {
    let linear = rgb_error(image, reference, mask);
    let mut sq = 0.0f64;
    let mut n = 0usize;
    for (i, (p, q)) in image.iter().zip(reference).enumerate() {
        if mask.is_some_and(|m| !m.get(i).copied().unwrap_or(false)) {
            continue;
        }
        for c in 0..3 {
            let d = f64::from(to_unorm8(p[c], Encoding::Srgb))
                - f64::from(to_unorm8(q[c], Encoding::Srgb));
            sq += d * d;
        }
        n += 1;
    }
    let rmse8 = (sq / (3 * n).max(1) as f64).sqrt();
    ErrorFigures {
        rmse: linear.rmse,
        psnr_db: psnr(linear.rmse, 1.0),
        max: linear.max,
        rmse_srgb8: Some(rmse8),
        psnr_srgb8_db: psnr(rmse8, 255.0),
        compared: n,
    }
}

/// The error of a plane of values against an f64 reference (no clamping, no encoding).
pub(crate) fn plane_error(values: &[f32], reference: &[f64]) -> ErrorFigures {
    let e = crate::raster::reference::ImageError::measure(values, reference);
    ErrorFigures {
        rmse: e.rmse,
        psnr_db: psnr(e.rmse, 1.0),
        max: e.max,
        rmse_srgb8: None,
        psnr_srgb8_db: None,
        compared: values.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(&[]), 0.0);
    }

    #[test]
    fn short_runs_are_repeated_up_to_the_minimum_total() {
        let t = Timing {
            warmup: 0,
            runs: 3,
            min_total_ms: 10.0,
        };
        assert!(t.more(&[5.0, 5.0]));
        assert!(!t.more(&[5.0, 5.0, 5.0]));
        assert!(t.more(&[1.0; 9]));
        assert!(!t.more(&[1.0; 10]));
        assert!(!t.more(&vec![0.0; MAX_RUNS]));
    }

    #[test]
    fn image_error_in_linear_and_srgb8() {
        let a = [[0.5, 0.5, 0.5, 1.0], [1.0, 1.0, 1.0, 1.0]];
        let b = [[0.5, 0.5, 0.5, 1.0], [0.0, 0.0, 0.0, 1.0]];
        let e = image_error(&a, &b, None);
        // One pixel of two wrong by 1 in every channel.
        assert!((e.rmse - 0.5f64.sqrt()).abs() < 1e-9, "{e:?}");
        assert_eq!(e.max, 1.0);
        assert!((e.rmse_srgb8.unwrap() - 255.0 * 0.5f64.sqrt()).abs() < 1e-9);
        let masked = image_error(&a, &b, Some(&[true, false]));
        assert_eq!(
            (masked.rmse, masked.psnr_db, masked.compared),
            (0.0, None, 1)
        );
    }
}
