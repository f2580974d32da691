//! What a frame produces: the linear RGBA f32 image, its depth, and writers for 8-bit sRGB PNG
//! (atomically: a temporary file renamed into place) and the depth debug image.

use crate::error::RenderError;
use crate::pipeline::FrameTimes;
use crate::plan::Plan;
use crate::settings::ColorMode;
use nyquist_raster::DrawStats;
use nyquist_shade::color::{Encoding, to_unorm8};
use std::path::Path;

/// A rendered frame.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGBA, row 0 at the top; alpha is the covered fraction of the pixel's samples.
    pub pixels: Vec<[f32; 4]>,
    /// Window-space depth of sample 0 per pixel (0 near, 1 far; reversed when asked), NaN
    /// where no triangle was drawn; empty unless [`crate::RenderSettings::depth_image`].
    pub depth: Vec<f32>,
    /// What happened to the triangles.
    pub stats: DrawStats,
    /// The plan the frame followed.
    pub plan: Plan,
    /// Time per stage.
    pub times: FrameTimes,
}

impl Frame {
    /// 8-bit RGBA: sRGB-encoded ([`ColorMode::Managed`]) or as is ([`ColorMode::Course`]);
    /// alpha is 255 (the background fills uncovered pixels).
    pub fn to_rgba8(&self, mode: ColorMode) -> Vec<u8> {
        let enc = match mode {
            ColorMode::Managed => Encoding::Srgb,
            ColorMode::Course => Encoding::Linear,
        };
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for p in &self.pixels {
            out.extend_from_slice(&[
                to_unorm8(p[0], enc),
                to_unorm8(p[1], enc),
                to_unorm8(p[2], enc),
                255,
            ]);
        }
        out
    }

    /// The depth as a grey image: nearest drawn depth white, farthest black, background black.
    pub fn depth_rgba8(&self) -> Vec<u8> {
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        for &z in self.depth.iter().filter(|z| z.is_finite()) {
            lo = lo.min(z);
            hi = hi.max(z);
        }
        let span = if hi > lo { hi - lo } else { 1.0 };
        let mut out = Vec::with_capacity(self.depth.len() * 4);
        for &z in &self.depth {
            let g = if z.is_finite() {
                (255.0 * (1.0 - (z - lo) / span) * 0.9 + 25.0) as u8
            } else {
                0
            };
            out.extend_from_slice(&[g, g, g, 255]);
        }
        out
    }

    /// Write the image as an 8-bit PNG, atomically.
    pub fn write_png(&self, path: &Path, mode: ColorMode) -> Result<(), RenderError> {
        write_png_atomically(path, self.width, self.height, &self.to_rgba8(mode))
    }

    /// Write the depth debug image as a PNG, atomically.
    pub fn write_depth_png(&self, path: &Path) -> Result<(), RenderError> {
        write_png_atomically(path, self.width, self.height, &self.depth_rgba8())
    }
}

/// Write RGBA8 pixels as a PNG next to `path` under a temporary name, then rename it into
/// place, so a failure never leaves a half-written file.
pub fn write_png_atomically(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), RenderError> {
    let fail = |message: String| RenderError::Write {
        path: path.to_owned(),
        message,
    };
    let name = path
        .file_name()
        .ok_or_else(|| fail("the path names no file".into()))?;
    let tmp = path.with_file_name(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = image::save_buffer_with_format(
        &tmp,
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
        image::ImageFormat::Png,
    )
    .map_err(|e| fail(e.to_string()))
    .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| fail(e.to_string())));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
