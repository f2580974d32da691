//! What a frame produces: the linear RGBA f32 image (or its 8-bit encoding), its depth, and writers for 8-bit sRGB PNG
//! (atomically: a temporary file renamed into place) and the depth debug image.

use crate::error::RenderError;
use crate::pipeline::FrameTimes;
use crate::plan::Plan;
use crate::settings::ColorMode;
use nyquist_raster::DrawStats;
use nyquist_shade::color::{Encoding, to_unorm8};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A rendered frame.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Linear RGBA, row 0 at the top; alpha is the covered fraction of the pixel's samples.
    /// Empty for a frame rendered to 8 bits ([`crate::OutputFormat::Rgba8`]).
    pub pixels: Vec<[f32; 4]>,
    /// RGBA8, row 0 at the top, encoded as the settings' [`ColorMode`] says when the frame was
    /// rendered to 8 bits ([`crate::OutputFormat::Rgba8`]); alpha 255. Empty otherwise.
    pub rgba8: Vec<[u8; 4]>,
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
    /// alpha is 255 (the background fills uncovered pixels). A frame rendered to 8 bits
    /// returns its own bytes, encoded when it was rendered (`mode` applies to f32 frames).
    pub fn to_rgba8(&self, mode: ColorMode) -> Vec<u8> {
        if !self.rgba8.is_empty() {
            return self.rgba8.iter().flatten().copied().collect();
        }
        let enc = encoding(mode);
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for p in &self.pixels {
            out.extend_from_slice(&rgba8(*p, enc));
        }
        out
    }

    /// Pixels in the frame, whichever its format.
    pub fn pixel_count(&self) -> usize {
        self.pixels.len().max(self.rgba8.len())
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

    /// Write the depth debug image as a PNG, atomically; an error for a frame rendered
    /// without [`crate::RenderSettings::depth_image`], which has no depth.
    pub fn write_depth_png(&self, path: &Path) -> Result<(), RenderError> {
        if self.depth.len() != self.pixel_count() {
            return Err(RenderError::Write {
                path: path.to_owned(),
                message:
                    "the frame has no depth image (render it with RenderSettings::depth_image)"
                        .into(),
            });
        }
        write_png_atomically(path, self.width, self.height, &self.depth_rgba8())
    }
}

/// The 8-bit encoding of a colour mode.
pub(crate) fn encoding(mode: ColorMode) -> Encoding {
    match mode {
        ColorMode::Managed => Encoding::Srgb,
        ColorMode::Course => Encoding::Linear,
    }
}

/// A linear RGBA pixel in 8 bits, alpha 255.
#[inline]
pub(crate) fn rgba8(p: [f32; 4], enc: Encoding) -> [u8; 4] {
    [
        to_unorm8(p[0], enc),
        to_unorm8(p[1], enc),
        to_unorm8(p[2], enc),
        255,
    ]
}

/// Write RGBA8 pixels as a PNG next to `path` under a temporary name, then rename it into
/// place, so a failure never leaves a half-written file ([`PendingOutputs`] with one file).
pub fn write_png_atomically(
    path: &Path,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), RenderError> {
    let mut out = PendingOutputs::new();
    out.stage_png(path, width, height, rgba)?;
    out.commit()
}

/// The temporary files staged and not yet renamed or removed, for [`remove_temp_files`].
static TEMP_FILES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temp_files() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMP_FILES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Remove every temporary file staged by a [`PendingOutputs`] of this process and not yet
/// committed, and keep any from being committed after: for a signal handler, which then ends
/// the process (holding the lock, so that no rename can follow).
pub fn remove_temp_files() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    let mut files = temp_files();
    for f in files.drain(..) {
        let _ = std::fs::remove_file(f);
    }
    files
}

/// Output files committed all or nothing: each is written (and synced to disk) under a
/// temporary name `.NAME.<pid>.tmp` in its own directory by [`PendingOutputs::stage_png`]; only
/// [`PendingOutputs::commit`] renames them into place, so that a failure before it (or a
/// dropped value) leaves every previous output as it was and removes the temporary files. A
/// temporary file left by an earlier process (killed outright) is simply overwritten or
/// ignored.
///
/// ```
/// use nyquist_render::output::PendingOutputs;
/// let dir = std::env::temp_dir().join(format!("nyquist-doc-pending-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let mut out = PendingOutputs::new();
/// out.stage_png(&dir.join("a.png"), 1, 1, &[0, 0, 0, 255]).unwrap();
/// assert!(out.stage_png(&dir.join("no/such/dir/b.png"), 1, 1, &[0; 4]).is_err());
/// drop(out); // a failure: nothing is renamed, the temporary file is gone
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
#[derive(Debug, Default)]
pub struct PendingOutputs {
    /// (temporary file, final path), in staging order.
    staged: Vec<(PathBuf, PathBuf)>,
}

impl PendingOutputs {
    /// Nothing staged.
    pub fn new() -> Self {
        Self::default()
    }

    /// Encode RGBA8 `rgba` as a PNG into the temporary file of `path` and sync it to disk.
    pub fn stage_png(
        &mut self,
        path: &Path,
        width: u32,
        height: u32,
        rgba: &[u8],
    ) -> Result<(), RenderError> {
        use image::ImageEncoder;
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
        // Registered before it exists, so that a signal never leaves it behind.
        temp_files().push(tmp.clone());
        self.staged.push((tmp.clone(), path.to_owned()));
        let file = std::fs::File::create(&tmp).map_err(|e| fail(e.to_string()))?;
        let mut writer = std::io::BufWriter::new(file);
        image::codecs::png::PngEncoder::new(&mut writer)
            .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
            .map_err(|e| fail(e.to_string()))?;
        let file = writer
            .into_inner()
            .map_err(|e| fail(e.error().to_string()))?;
        file.sync_all().map_err(|e| fail(e.to_string()))
    }

    /// Rename every staged file into place, in staging order, syncing each directory. If a
    /// rename fails, the files not yet renamed are removed.
    pub fn commit(mut self) -> Result<(), RenderError> {
        let mut registry = temp_files();
        while !self.staged.is_empty() {
            let (tmp, path) = self.staged.remove(0);
            registry.retain(|f| f != &tmp);
            if let Err(e) = std::fs::rename(&tmp, &path) {
                let _ = std::fs::remove_file(&tmp);
                drop(registry);
                return Err(RenderError::Write {
                    path,
                    message: e.to_string(),
                });
            }
            let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
            if let Ok(d) = std::fs::File::open(dir.unwrap_or(Path::new("."))) {
                let _ = d.sync_all();
            }
        }
        Ok(())
    }
}

impl Drop for PendingOutputs {
    /// Remove the temporary files not committed.
    fn drop(&mut self) {
        if self.staged.is_empty() {
            return;
        }
        let mut registry = temp_files();
        for (tmp, _) in self.staged.drain(..) {
            registry.retain(|f| f != &tmp);
            let _ = std::fs::remove_file(&tmp);
        }
    }
}
