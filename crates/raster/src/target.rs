//! Sample buffers: per-sample depth and the id of the triangle that owns the sample.
//!
//! In: a size and a sample count. Out: a [`VisibilityBuffer`], cleared, that the rasterizer fills
//! and the fragment stage reads. Storing the triangle id rather than a colour (a "visibility
//! buffer") means each visible sample is shaded exactly once, after all depth tests, and shading
//! runs eight pixels at a time whatever the triangles' sizes.
//!
//! Layout: row `y`, sample `s`, column `x` lives at `(y * samples + s) * stride + x`. Rows are
//! padded to `stride >= width + 16` so that a run of 8 or 16 lanes starting at any column stays
//! inside its row.

use crate::sample::SampleCount;
use std::fmt;

/// The id stored where no triangle covers a sample.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Why a render target could not be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetError {
    /// Width or height is zero.
    ZeroSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Width or height exceeds the guard band (16384 pixels), or the buffers would not fit in
    /// memory.
    TooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
}

impl fmt::Display for TargetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::ZeroSize { width, height } => {
                write!(f, "render target of {width}x{height} pixels has zero size")
            }
            Self::TooLarge { width, height } => write!(
                f,
                "render target of {width}x{height} pixels exceeds the 16384-pixel limit"
            ),
        }
    }
}

impl std::error::Error for TargetError {}

/// Largest width or height of a target, in pixels.
pub const MAX_TARGET_SIZE: u32 = 16384;

/// Per-sample depth and triangle ids.
#[derive(Clone, Debug)]
pub struct VisibilityBuffer {
    width: u32,
    height: u32,
    samples: SampleCount,
    stride: usize,
    pub(crate) depth: Vec<f32>,
    pub(crate) ids: Vec<u32>,
}

/// The row stride and the element count of a `width` x `height` target with `samples` per
/// pixel, or why there can be no such target.
pub(crate) fn layout(
    width: u32,
    height: u32,
    samples: SampleCount,
) -> Result<(usize, usize), TargetError> {
    if width == 0 || height == 0 {
        return Err(TargetError::ZeroSize { width, height });
    }
    if width > MAX_TARGET_SIZE || height > MAX_TARGET_SIZE {
        return Err(TargetError::TooLarge { width, height });
    }
    let stride = (width as usize + 16).next_multiple_of(8);
    let len = stride
        .checked_mul(height as usize * samples.get())
        .ok_or(TargetError::TooLarge { width, height })?;
    Ok((stride, len))
}

impl VisibilityBuffer {
    /// A `width` x `height` buffer with `samples` per pixel, cleared to depth 1.0 and no triangle.
    ///
    /// ```
    /// use nyquist_raster::{SampleCount, TargetError, VisibilityBuffer};
    /// let v = VisibilityBuffer::new(640, 480, SampleCount::X4).unwrap();
    /// assert_eq!(v.memory_bytes(), 480 * 4 * v.stride() * 8);
    /// assert!(matches!(VisibilityBuffer::new(0, 10, SampleCount::X1), Err(TargetError::ZeroSize { .. })));
    /// ```
    pub fn new(width: u32, height: u32, samples: SampleCount) -> Result<Self, TargetError> {
        let (stride, len) = layout(width, height, samples)?;
        Ok(Self {
            width,
            height,
            samples,
            stride,
            depth: vec![1.0; len],
            ids: vec![NO_TRIANGLE; len],
        })
    }

    /// Width in pixels.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// assert_eq!(VisibilityBuffer::new(3, 2, SampleCount::X1).unwrap().width(), 3);
    /// ```
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// assert_eq!(VisibilityBuffer::new(3, 2, SampleCount::X1).unwrap().height(), 2);
    /// ```
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Samples per pixel.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// assert_eq!(VisibilityBuffer::new(3, 2, SampleCount::X8).unwrap().samples(), SampleCount::X8);
    /// ```
    pub fn samples(&self) -> SampleCount {
        self.samples
    }

    /// Distance in elements between one sample row and the next.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// assert!(VisibilityBuffer::new(3, 2, SampleCount::X1).unwrap().stride() >= 3 + 8);
    /// ```
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Bytes held by the depth and id planes.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// let v = VisibilityBuffer::new(8, 1, SampleCount::X1).unwrap();
    /// // One row of 8 pixels, padded to 24 entries; a depth and an id of 4 bytes each.
    /// assert_eq!(v.memory_bytes(), 24 * 8);
    /// ```
    pub fn memory_bytes(&self) -> usize {
        self.depth.len() * 4 + self.ids.len() * 4
    }

    /// Set every sample to `depth` and no triangle.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// let mut v = VisibilityBuffer::new(2, 2, SampleCount::X2).unwrap();
    /// v.clear(0.0);
    /// assert_eq!(v.depth(1, 1, 1), 0.0);
    /// ```
    pub fn clear(&mut self, depth: f32) {
        self.depth.fill(depth);
        self.ids.fill(NO_TRIANGLE);
    }

    fn index(&self, x: u32, y: u32, s: usize) -> usize {
        assert!(x < self.width && y < self.height && s < self.samples.get());
        (y as usize * self.samples.get() + s) * self.stride + x as usize
    }

    /// Depth of sample `s` of pixel `(x, y)`.
    ///
    /// # Panics
    /// If the pixel or sample is out of range.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, VisibilityBuffer};
    /// assert_eq!(VisibilityBuffer::new(2, 2, SampleCount::X1).unwrap().depth(0, 1, 0), 1.0);
    /// ```
    pub fn depth(&self, x: u32, y: u32, s: usize) -> f32 {
        self.depth[self.index(x, y, s)]
    }

    /// The triangle that owns sample `s` of pixel `(x, y)`, or [`NO_TRIANGLE`].
    ///
    /// # Panics
    /// If the pixel or sample is out of range.
    ///
    /// ```
    /// # use nyquist_raster::{NO_TRIANGLE, SampleCount, VisibilityBuffer};
    /// assert_eq!(VisibilityBuffer::new(2, 2, SampleCount::X1).unwrap().id(1, 0, 0), NO_TRIANGLE);
    /// ```
    pub fn id(&self, x: u32, y: u32, s: usize) -> u32 {
        self.ids[self.index(x, y, s)]
    }

    /// The ids of row `y`: sample `s` of column `x` is at `[s * stride + x]`.
    ///
    /// # Panics
    /// If `y` is out of range.
    ///
    /// ```
    /// # use nyquist_raster::{NO_TRIANGLE, SampleCount, VisibilityBuffer};
    /// let v = VisibilityBuffer::new(4, 2, SampleCount::X2).unwrap();
    /// assert_eq!(v.id_row(1).len(), 2 * v.stride());
    /// ```
    pub fn id_row(&self, y: u32) -> &[u32] {
        let n = self.samples.get() * self.stride;
        &self.ids[y as usize * n..(y as usize + 1) * n]
    }

    /// Elements in one band of `rows` rows.
    pub(crate) fn band_len(&self, rows: usize) -> usize {
        rows * self.samples.get() * self.stride
    }
}
