//! The textbook loop: for each triangle, for each covered sample, test depth, write depth, call
//! the user's fragment function.
//!
//! In: window-space vertices, index triples, a [`RasterState`] and a closure. Out: a filled
//! [`DepthBuffer`] and one [`Fragment`] per covered sample that passed the depth test (early
//! depth test: the test and the write happen before the closure runs, so the closure sees only
//! fragments that are nearer than everything drawn before them).
//!
//! This is the loop of the course notes, for users who want it, and the readable twin of the
//! [`Rasterizer`](crate::Rasterizer): it decides coverage with the same scalar reference,
//! [`TriangleSetup::covers_sample`], and depth with [`TriangleSetup::depth_at`], so its
//! coverage and depths are the visibility buffer's, bit for bit (tested). It is single-threaded
//! and calls a closure per sample: use the [`Rasterizer`](crate::Rasterizer) for speed.
//!
//! Traversal: a triangle is convex, so on each row the samples of one index that it covers are
//! one contiguous run of pixels; the loop walks the bounding box row by row and stops each
//! row's walk at the end of the run.

use crate::rasterizer::{DrawStats, RasterState};
use crate::sample::SampleCount;
use crate::setup::{PixelRect, Rejection, TriangleSetup, WindowVertex};
use crate::target::{MAX_TARGET_SIZE, TargetError, VisibilityBuffer};

/// A depth buffer for the textbook loop: one `f32` per sample, sample `s` of pixel `(x, y)` at
/// `(y * width + x) * samples + s`.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthBuffer {
    width: u32,
    height: u32,
    samples: SampleCount,
    depth: Vec<f32>,
}

impl DepthBuffer {
    /// A `width` x `height` buffer with `samples` per pixel, cleared to 1.0 (far).
    ///
    /// ```
    /// use nyquist_raster::{SampleCount, forward::DepthBuffer};
    /// let d = DepthBuffer::new(4, 3, SampleCount::X2).unwrap();
    /// assert_eq!(d.depth(3, 2, 1), 1.0);
    /// assert!(DepthBuffer::new(0, 3, SampleCount::X1).is_err());
    /// ```
    pub fn new(width: u32, height: u32, samples: SampleCount) -> Result<Self, TargetError> {
        if width == 0 || height == 0 {
            return Err(TargetError::ZeroSize { width, height });
        }
        if width > MAX_TARGET_SIZE || height > MAX_TARGET_SIZE {
            return Err(TargetError::TooLarge { width, height });
        }
        let len = (width as usize * height as usize)
            .checked_mul(samples.get())
            .ok_or(TargetError::TooLarge { width, height })?;
        Ok(Self {
            width,
            height,
            samples,
            depth: vec![1.0; len],
        })
    }

    /// A copy of the depths of a [`VisibilityBuffer`] (for example the opaque pass's, to test
    /// transparent surfaces against).
    ///
    /// ```
    /// use nyquist_raster::{SampleCount, VisibilityBuffer, forward::DepthBuffer};
    /// let mut vis = VisibilityBuffer::new(3, 2, SampleCount::X4).unwrap();
    /// vis.clear(0.25);
    /// assert_eq!(DepthBuffer::from_visibility(&vis).depth(2, 1, 3), 0.25);
    /// ```
    pub fn from_visibility(vis: &VisibilityBuffer) -> Self {
        let (w, h, samples) = (vis.width(), vis.height(), vis.samples());
        let mut depth = Vec::with_capacity(w as usize * h as usize * samples.get());
        for y in 0..h {
            for x in 0..w {
                for s in 0..samples.get() {
                    depth.push(vis.depth(x, y, s));
                }
            }
        }
        Self {
            width: w,
            height: h,
            samples,
            depth,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Samples per pixel.
    pub fn samples(&self) -> SampleCount {
        self.samples
    }

    /// Set every sample to `depth`.
    ///
    /// ```
    /// # use nyquist_raster::{SampleCount, forward::DepthBuffer};
    /// let mut d = DepthBuffer::new(2, 2, SampleCount::X1).unwrap();
    /// d.clear(0.0);
    /// assert_eq!(d.depth(1, 1, 0), 0.0);
    /// ```
    pub fn clear(&mut self, depth: f32) {
        self.depth.fill(depth);
    }

    /// Depth of sample `s` of pixel `(x, y)`.
    ///
    /// # Panics
    /// If the pixel or sample is out of range.
    pub fn depth(&self, x: u32, y: u32, s: usize) -> f32 {
        assert!(x < self.width && y < self.height && s < self.samples.get());
        self.depth[(y as usize * self.width as usize + x as usize) * self.samples.get() + s]
    }
}

/// One covered sample that passed the depth test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// Index of the triangle in the draw's triangle list.
    pub triangle: u32,
    /// Pixel column.
    pub x: u32,
    /// Pixel row.
    pub y: u32,
    /// Sample index within the pixel.
    pub sample: usize,
    /// The sample's window position (pixel plus sample offset).
    pub position: [f32; 2],
    /// The depth that was tested (and written, with the write mask on), in the state's format.
    pub depth: f32,
    /// Perspective-correct barycentrics of the sample, summing to 1: interpolate any vertex
    /// attribute `a` as `b[0] a0 + b[1] a1 + b[2] a2`.
    pub barycentrics: [f32; 3],
}

/// Draw `triangles` the textbook way into `depth`, calling `fragment` for every covered sample
/// that passes the depth test, in submission order (within a triangle: row by row, sample index
/// by sample index, left to right).
///
/// Culling, the scissor, the depth function, the write mask and the depth format come from
/// `state`, as for [`Rasterizer::draw`](crate::Rasterizer::draw). Invalid triangles are skipped
/// and counted, never a panic.
///
/// ```
/// use nyquist_raster::*;
/// use nyquist_raster::forward::{DepthBuffer, draw_forward};
/// let mut depth = DepthBuffer::new(4, 4, SampleCount::X1).unwrap();
/// let v = [WindowVertex::new(0.0, 0.0, 0.5, 1.0), WindowVertex::new(4.0, 0.0, 0.5, 1.0),
///          WindowVertex::new(0.0, 4.0, 0.5, 1.0)];
/// let mut covered = 0;
/// let stats = draw_forward(&mut depth, &v, &[[0, 1, 2]], &RasterState::default(), |f| {
///     assert!((f.barycentrics.iter().sum::<f32>() - 1.0).abs() < 1e-6);
///     covered += 1;
/// });
/// // Pixel centres strictly inside x + y < 4 (those on the hypotenuse belong to its neighbour).
/// assert_eq!((covered, stats.rasterized), (6, 1));
/// assert_eq!(depth.depth(0, 0, 0), 0.5);
/// ```
pub fn draw_forward(
    depth: &mut DepthBuffer,
    vertices: &[WindowVertex],
    triangles: &[[u32; 3]],
    state: &RasterState,
    mut fragment: impl FnMut(&Fragment),
) -> DrawStats {
    draw_forward_with_setup(depth, vertices, triangles, state, |_, f| fragment(f))
}

/// [`draw_forward`], handing each fragment its triangle's setup too (edge functions, depth and
/// interpolation planes), for a fragment stage that derives its attributes from them.
pub fn draw_forward_with_setup(
    depth: &mut DepthBuffer,
    vertices: &[WindowVertex],
    triangles: &[[u32; 3]],
    state: &RasterState,
    mut fragment: impl FnMut(&TriangleSetup, &Fragment),
) -> DrawStats {
    let full = PixelRect::new(0, 0, depth.width as i32, depth.height as i32);
    let clip = state.scissor.map_or(full, |s| s.intersect(&full));
    let samples = depth.samples;
    let n = samples.get();
    let mut stats = DrawStats {
        submitted: triangles.len(),
        ..DrawStats::default()
    };
    for (id, tri) in triangles.iter().enumerate() {
        let Some(v) = fetch(vertices, tri) else {
            stats.invalid += 1;
            continue;
        };
        let t = match TriangleSetup::new(&v, state.cull, state.front_face, clip, samples) {
            Ok(t) => t,
            Err(Rejection::Culled) => {
                stats.culled += 1;
                continue;
            }
            Err(Rejection::Degenerate) => {
                stats.degenerate += 1;
                continue;
            }
            Err(Rejection::Outside) => {
                stats.outside += 1;
                continue;
            }
            Err(Rejection::OutOfRange) => {
                stats.invalid += 1;
                continue;
            }
        };
        stats.rasterized += 1;
        let r = t.bbox;
        for y in r.y0..r.y1 {
            for s in 0..n {
                // Walk to the run of covered pixels, through it, and stop.
                let mut inside = false;
                for x in r.x0..r.x1 {
                    if !t.covers_sample(x, y, s, samples) {
                        if inside {
                            break;
                        }
                        continue;
                    }
                    inside = true;
                    let z = state.depth_format.quantize(t.depth_at(x, y, s, samples));
                    let k = (y as usize * depth.width as usize + x as usize) * n + s;
                    if !state.depth_func.passes(z, depth.depth[k]) {
                        continue;
                    }
                    if state.depth_write {
                        depth.depth[k] = z;
                    }
                    let (sx, sy) = samples.position(s);
                    let position = [x as f32 + sx, y as f32 + sy];
                    fragment(
                        &t,
                        &Fragment {
                            triangle: id as u32,
                            x: x as u32,
                            y: y as u32,
                            sample: s,
                            position,
                            depth: z,
                            barycentrics: t
                                .interp
                                .perspective_barycentrics(position[0], position[1]),
                        },
                    );
                }
            }
        }
    }
    stats
}

fn fetch(vertices: &[WindowVertex], tri: &[u32; 3]) -> Option<[WindowVertex; 3]> {
    Some([
        *vertices.get(tri[0] as usize)?,
        *vertices.get(tri[1] as usize)?,
        *vertices.get(tri[2] as usize)?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CullMode, DepthFunc};

    /// The early depth test hides the far triangle's fragments when the near one comes first.
    #[test]
    fn early_depth_test_skips_hidden_fragments() {
        let mut d = DepthBuffer::new(8, 8, SampleCount::X1).unwrap();
        let quad = |z: f32| {
            [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0))
        };
        let v = [quad(0.2), quad(0.7)].concat();
        let mut per_triangle = [0; 2];
        draw_forward(
            &mut d,
            &v,
            &[[0, 1, 2], [3, 4, 5]],
            &RasterState::default(),
            |f| {
                per_triangle[f.triangle as usize] += 1;
            },
        );
        assert_eq!(per_triangle, [28, 0]);
        // With the test off, both shade.
        let always = RasterState {
            depth_func: DepthFunc::Always,
            ..RasterState::default()
        };
        per_triangle = [0; 2];
        draw_forward(&mut d, &v, &[[0, 1, 2], [3, 4, 5]], &always, |f| {
            per_triangle[f.triangle as usize] += 1;
        });
        assert_eq!(per_triangle, [28, 28]);
    }

    #[test]
    fn invalid_and_culled_are_counted() {
        let mut d = DepthBuffer::new(8, 8, SampleCount::X1).unwrap();
        // Clockwise on screen (in y-up NDC): a back face under the default winding.
        let v = [
            WindowVertex::new(0.0, 0.0, 0.5, 1.0),
            WindowVertex::new(8.0, 0.0, 0.5, 1.0),
            WindowVertex::new(0.0, 8.0, 0.5, 1.0),
            WindowVertex::new(f32::NAN, 0.0, 0.5, 1.0),
        ];
        let state = RasterState {
            cull: CullMode::Back,
            ..RasterState::default()
        };
        let stats = draw_forward(
            &mut d,
            &v,
            &[[0, 1, 2], [0, 1, 3], [0, 1, 7]],
            &state,
            |_| {},
        );
        assert_eq!((stats.culled, stats.invalid), (1, 2));
    }
}
