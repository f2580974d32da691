//! Reference frames by heavy supersampling, and their comparison with a frame: the ground
//! truth for scenes without an analytic one (textured, lit, with an environment), used by the
//! FXAA and TAA measurements.
//!
//! In: a scene, the settings of the frame to judge. Out: the same view rendered at `factor`
//! times the resolution with 16 supersamples per fine pixel (every sample shaded), averaged
//! over each pixel's `factor x factor` fine pixels: `16 factor^2` samples per pixel, box
//! filtered, linear RGBA.

use crate::error::RenderError;
use crate::pipeline::Renderer;
use crate::scene::Scene;
use crate::settings::{Antialias, PostProcess, RenderSettings};
use nyquist_raster::reference::ImageError;

/// The box average of each `factor x factor` block of a `(factor W) x (factor H)` image.
///
/// ```
/// use nyquist_render::reference::downsample_box;
/// let fine = vec![[1.0, 0.0, 0.0, 1.0], [0.0; 4], [0.0; 4], [1.0, 1.0, 1.0, 1.0]];
/// assert_eq!(downsample_box(&fine, 1, 1, 2).unwrap(), [[0.5, 0.25, 0.25, 0.5]]);
/// ```
///
/// # Errors
/// [`RenderError::Size`] when the lengths do not match or a size is zero.
pub fn downsample_box(
    fine: &[[f32; 4]],
    width: u32,
    height: u32,
    factor: u32,
) -> Result<Vec<[f32; 4]>, RenderError> {
    let (w, h, f) = (width as usize, height as usize, factor as usize);
    if w == 0 || h == 0 || f == 0 || fine.len() != w * h * f * f {
        return Err(RenderError::Size { width, height });
    }
    let fw = w * f;
    let scale = 1.0 / (f * f) as f32;
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f32; 4];
            for j in 0..f {
                for p in &fine[(y * f + j) * fw + x * f..][..f] {
                    for c in 0..4 {
                        sum[c] += p[c];
                    }
                }
            }
            out.push(sum.map(|v| v * scale));
        }
    }
    Ok(out)
}

/// The reference for a frame of `scene` under `settings`: rendered at `factor` times the size
/// with 16x SSAA, no post-process and the linear f32 output (everything else, the jitter
/// included, as in `settings`), then box-downsampled.
///
/// # Errors
/// Those of [`Renderer::render`] (a fine size beyond the rasterizer's limit among them).
pub fn supersampled(
    renderer: &mut Renderer,
    scene: &Scene,
    settings: &RenderSettings,
    factor: u32,
) -> Result<Vec<[f32; 4]>, RenderError> {
    let factor = factor.max(1);
    let fine = RenderSettings {
        width: settings.width.saturating_mul(factor),
        height: settings.height.saturating_mul(factor),
        antialias: Antialias::Ssaa,
        post: PostProcess::None,
        jitter: settings.jitter.map(|j| j * factor as f32),
        output: crate::settings::OutputFormat::Linear,
        ..settings.with_samples(16)?
    };
    let frame = renderer.render(scene, &fine)?;
    downsample_box(&frame.pixels, settings.width, settings.height, factor)
}

/// The error of `image` against `reference` over the RGB channels, each clamped to `[0, 1]`
/// first (what an 8-bit display can show), in linear light: RMSE, PSNR (peak 1), max.
/// With `mask`, only the pixels where it is true count.
///
/// # Panics
/// If the lengths differ (a caller's bug).
pub fn rgb_error(image: &[[f32; 4]], reference: &[[f32; 4]], mask: Option<&[bool]>) -> ImageError {
    assert_eq!(image.len(), reference.len(), "image sizes differ");
    let keep = |i: usize| mask.is_none_or(|m| m.get(i).copied().unwrap_or(false));
    let clamp = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    let mut a = Vec::new();
    let mut b = Vec::new();
    for (i, (p, q)) in image.iter().zip(reference).enumerate() {
        if keep(i) {
            for c in 0..3 {
                a.push(clamp(p[c]));
                b.push(f64::from(clamp(q[c])));
            }
        }
    }
    ImageError::measure(&a, &b)
}
