//! Transparency after the opaque pass: sorted alpha blending with the "over" operator.
//!
//! In: the opaque pass's per-sample colours ([`SampleImage`]) and depths ([`VisibilityBuffer`]),
//! and transparent triangles with a straight (non-premultiplied) linear RGBA colour each. Out:
//! the samples with the transparent triangles composited over them.
//!
//! The z-buffer keeps one surface per sample, so it cannot composite several (the course notes'
//! point). The classic fix, [`blend_sorted`]: draw the transparent triangles after the opaque
//! ones, sorted back to front by one depth per triangle, depth-tested against the opaque depths
//! but not writing depth, each sample becoming `c = a * src + (1 - a) * dst` (Porter & Duff
//! 1984, "over"), in linear light.
//!
//! ## What it gets wrong
//! One key per triangle gives one order per pair of triangles. Where two transparent triangles
//! **intersect**, each is in front on one side of the intersection line, so the sorted order is
//! wrong on one of the two sides: there the far surface is composited over the near one. (Also
//! wrong, for the same reason: cyclic overlaps, and long triangles whose centroid order differs
//! from the order where they overlap.) [`blend_per_sample`] is the exact answer (every
//! sample's fragments sorted by their own depths, an unbounded A-buffer, Carpenter 1984), used
//! as the reference; the tests show the two agree on layered surfaces and differ on exactly one
//! side of an intersection. Fixes that cost more: splitting intersecting triangles, depth
//! peeling, per-pixel linked lists, or weighted blended OIT (approximate).

use crate::depth::DepthFunc;
use crate::forward::{DepthBuffer, draw_forward};
use crate::painter::{SortKey, back_to_front};
use crate::rasterizer::{DrawStats, RasterState};
use crate::resolve::SampleImage;
use crate::setup::WindowVertex;
use crate::target::VisibilityBuffer;

/// Straight (not premultiplied) linear RGBA.
pub type Rgba = [f32; 4];

/// The "over" operator on one sample: `a * src + (1 - a) * dst`, straight alpha `src[3]`.
///
/// ```
/// use nyquist_raster::blend::over;
/// assert_eq!(over([1.0, 0.0, 0.0, 0.25], [0.0, 0.0, 1.0]), [0.25, 0.0, 0.75]);
/// ```
#[inline]
pub fn over(src: Rgba, dst: [f32; 3]) -> [f32; 3] {
    let a = src[3];
    [
        a * src[0] + (1.0 - a) * dst[0],
        a * src[1] + (1.0 - a) * dst[1],
        a * src[2] + (1.0 - a) * dst[2],
    ]
}

/// `1` when larger depth is farther (the less-family), `-1` for reversed depth, so that
/// `sign * z` grows with distance.
fn farther_sign(func: DepthFunc) -> f32 {
    if matches!(func, DepthFunc::Greater | DepthFunc::GreaterEqual) {
        -1.0
    } else {
        1.0
    }
}

/// Composite transparent `triangles` (colour `colors[i]` each) over `image`, sorted back to
/// front by centroid depth, depth-tested with `state.depth_func` against `opaque`'s depths and
/// never writing depth. Works at any sample count (shading per sample).
///
/// # Panics
/// If `image` and `opaque` differ in size or samples, or `colors` is shorter than `triangles`.
///
/// ```
/// use nyquist_raster::*;
/// use nyquist_raster::blend::blend_sorted;
/// use nyquist_raster::resolve::SampleImage;
/// let opaque = VisibilityBuffer::new(4, 4, SampleCount::X1).unwrap(); // nothing opaque
/// let mut img = SampleImage::new(4, 4, SampleCount::X1, [0.0, 0.0, 1.0]);
/// let tri = |z| [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0));
/// let v = [tri(0.2), tri(0.6)].concat();
/// // Half-transparent red nearer than half-transparent green, submitted near first.
/// let colors = [[1.0, 0.0, 0.0, 0.5], [0.0, 1.0, 0.0, 0.5]];
/// blend_sorted(&mut img, &opaque, &v, &[[0, 1, 2], [3, 4, 5]], &colors, &RasterState::default());
/// // Green first, then red over it: red 0.5, green 0.25, blue 0.25.
/// assert_eq!(img.sample(0, 0, 0), [0.5, 0.25, 0.25]);
/// ```
pub fn blend_sorted(
    image: &mut SampleImage,
    opaque: &VisibilityBuffer,
    vertices: &[WindowVertex],
    triangles: &[[u32; 3]],
    colors: &[Rgba],
    state: &RasterState,
) -> DrawStats {
    check_sizes(image, opaque, triangles, colors);
    // The painter's order under this depth convention.
    let sign = farther_sign(state.depth_func);
    let shifted: Vec<WindowVertex> = vertices
        .iter()
        .map(|v| WindowVertex {
            z: sign * v.z,
            ..*v
        })
        .collect();
    let order = back_to_front(&shifted, triangles, SortKey::Centroid);
    let sorted: Vec<[u32; 3]> = order.iter().map(|&i| triangles[i as usize]).collect();
    let mut depth = DepthBuffer::from_visibility(opaque);
    let state = RasterState {
        depth_write: false,
        ..*state
    };
    let (w, n) = (image.width() as usize, image.samples().get());
    let data = image.data_mut();
    draw_forward(&mut depth, vertices, &sorted, &state, |f| {
        let k = (f.y as usize * w + f.x as usize) * n + f.sample;
        data[k] = over(colors[order[f.triangle as usize] as usize], data[k]);
    })
}

/// The exact composite, the reference for [`blend_sorted`]: every sample's transparent
/// fragments sorted back to front by their own depths (an unbounded A-buffer), then composited
/// with "over". Correct for intersecting and cyclically overlapping surfaces; costs memory per
/// fragment.
///
/// # Panics
/// As [`blend_sorted`].
///
/// ```
/// use nyquist_raster::*;
/// use nyquist_raster::blend::{blend_per_sample, blend_sorted};
/// use nyquist_raster::resolve::SampleImage;
/// let opaque = VisibilityBuffer::new(4, 4, SampleCount::X1).unwrap();
/// let tri = |z| [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0));
/// let v = [tri(0.2), tri(0.6)].concat();
/// let colors = [[1.0, 0.0, 0.0, 0.5], [0.0, 1.0, 0.0, 0.5]];
/// let tris = [[0, 1, 2], [3, 4, 5]];
/// let mut a = SampleImage::new(4, 4, SampleCount::X1, [0.0; 3]);
/// let mut b = a.clone();
/// blend_sorted(&mut a, &opaque, &v, &tris, &colors, &RasterState::default());
/// blend_per_sample(&mut b, &opaque, &v, &tris, &colors, &RasterState::default());
/// assert_eq!(a, b); // layered, not intersecting: the sort is right
/// ```
pub fn blend_per_sample(
    image: &mut SampleImage,
    opaque: &VisibilityBuffer,
    vertices: &[WindowVertex],
    triangles: &[[u32; 3]],
    colors: &[Rgba],
    state: &RasterState,
) -> DrawStats {
    check_sizes(image, opaque, triangles, colors);
    let sign = farther_sign(state.depth_func);
    let mut depth = DepthBuffer::from_visibility(opaque);
    let state = RasterState {
        depth_write: false,
        ..*state
    };
    // (sample index, sort key, submission index, triangle).
    let mut fragments: Vec<(usize, f32, usize, u32)> = Vec::new();
    let (w, n) = (image.width() as usize, image.samples().get());
    let stats = draw_forward(&mut depth, vertices, triangles, &state, |f| {
        let k = (f.y as usize * w + f.x as usize) * n + f.sample;
        fragments.push((k, sign * f.depth, fragments.len(), f.triangle));
    });
    // Per sample, far first; equal depths keep submission order.
    fragments.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)).then(a.2.cmp(&b.2)));
    let data = image.data_mut();
    for &(k, _, _, t) in &fragments {
        data[k] = over(colors[t as usize], data[k]);
    }
    stats
}

fn check_sizes(
    image: &SampleImage,
    opaque: &VisibilityBuffer,
    triangles: &[[u32; 3]],
    colors: &[Rgba],
) {
    assert!(
        image.width() == opaque.width()
            && image.height() == opaque.height()
            && image.samples() == opaque.samples(),
        "colour and depth targets differ"
    );
    assert!(colors.len() >= triangles.len(), "a colour per triangle");
}
