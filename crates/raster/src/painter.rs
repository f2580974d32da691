//! The painter's algorithm: the baseline the z-buffer replaces.
//!
//! In: triangles and a sort key. Out: the triangles drawn back to front with the depth test off
//! ([`DepthFunc::Always`]), so that nearer triangles paint over farther ones, and the
//! permutation that maps the visibility buffer's ids back to the caller's triangles.
//!
//! Sorting whole triangles by one depth each is what the painter's algorithm can do, and what
//! it gets wrong: when triangles overlap cyclically (A over B over C over A), or interpenetrate,
//! no order of whole triangles is right, and a correct painter must split them (Newell, Newell &
//! Sancha 1972). The z-buffer decides per sample and needs no sort; the tests show a cyclic
//! overlap that every one of the painter's orders gets wrong and the z-buffer gets right.
//!
//! Depth convention: larger `z` is farther, as with [`DepthFunc::Less`] and the buffer cleared
//! to 1.0. For reversed depth, pass [`SortKey::reversed`] keys.

use crate::depth::DepthFunc;
use crate::rasterizer::{DrawStats, RasterState, Rasterizer};
use crate::setup::WindowVertex;
use crate::target::{NO_TRIANGLE, VisibilityBuffer};

/// The one depth a triangle is sorted by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SortKey {
    /// The mean of the three vertex depths (the centroid's depth).
    #[default]
    Centroid,
    /// The farthest vertex depth (the first test of Newell, Newell & Sancha).
    Farthest,
}

impl SortKey {
    /// The key of a triangle whose vertex depths are `z`: larger is drawn earlier.
    ///
    /// ```
    /// use nyquist_raster::painter::SortKey;
    /// assert_eq!(SortKey::Centroid.key([0.0, 0.3, 0.6]), 0.3);
    /// assert_eq!(SortKey::Farthest.key([0.0, 0.3, 0.6]), 0.6);
    /// ```
    pub fn key(self, z: [f32; 3]) -> f32 {
        match self {
            Self::Centroid => (z[0] + z[1] + z[2]) / 3.0,
            Self::Farthest => z[0].max(z[1]).max(z[2]),
        }
    }

    /// The key for reversed depth (smaller `z` is farther): the negated key of negated depths.
    ///
    /// ```
    /// use nyquist_raster::painter::SortKey;
    /// assert_eq!(SortKey::Farthest.reversed([0.2, 0.5, 0.9]), -0.2);
    /// ```
    pub fn reversed(self, z: [f32; 3]) -> f32 {
        self.key(z.map(|v| -v))
    }
}

/// The back-to-front order of `triangles`: indices sorted by decreasing key, ties kept in
/// submission order. Triangles with an index out of range sort last (the rasterizer skips
/// them).
///
/// ```
/// use nyquist_raster::WindowVertex;
/// use nyquist_raster::painter::{SortKey, back_to_front};
/// let v: Vec<_> = [0.1, 0.9, 0.5].iter().map(|&z| WindowVertex::new(0.0, 0.0, z, 1.0)).collect();
/// let order = back_to_front(&v, &[[0, 0, 0], [1, 1, 1], [2, 2, 2]], SortKey::Centroid);
/// assert_eq!(order, vec![1, 2, 0]);
/// ```
pub fn back_to_front(vertices: &[WindowVertex], triangles: &[[u32; 3]], key: SortKey) -> Vec<u32> {
    back_to_front_in(vertices, triangles, key, false)
}

/// [`back_to_front`] for depth `reversed` or not (reversed: larger `z` is nearer, the keys of
/// [`SortKey::reversed`]).
///
/// ```
/// use nyquist_raster::WindowVertex;
/// use nyquist_raster::painter::{SortKey, back_to_front_in};
/// let v: Vec<_> = [0.1, 0.9, 0.5].iter().map(|&z| WindowVertex::new(0.0, 0.0, z, 1.0)).collect();
/// let order = back_to_front_in(&v, &[[0, 0, 0], [1, 1, 1], [2, 2, 2]], SortKey::Centroid, true);
/// assert_eq!(order, vec![0, 2, 1]);
/// ```
pub fn back_to_front_in(
    vertices: &[WindowVertex],
    triangles: &[[u32; 3]],
    key: SortKey,
    reversed: bool,
) -> Vec<u32> {
    let keys: Vec<f32> = triangles
        .iter()
        .map(|t| {
            let z = t.map(|i| vertices.get(i as usize).map_or(f32::NAN, |v| v.z));
            let k = if reversed {
                key.reversed(z)
            } else {
                key.key(z)
            };
            if k.is_nan() { f32::NEG_INFINITY } else { k }
        })
        .collect();
    let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
    order.sort_by(|&a, &b| keys[b as usize].total_cmp(&keys[a as usize]));
    order
}

/// The result of a painter's draw.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PainterDraw {
    /// The order the triangles were drawn in: `order[id]` is the caller's index of the triangle
    /// the visibility buffer calls `id`.
    pub order: Vec<u32>,
    /// The rasterizer's statistics.
    pub stats: DrawStats,
}

impl PainterDraw {
    /// The caller's triangle index for a visibility-buffer id ([`NO_TRIANGLE`] stays so).
    ///
    /// ```
    /// use nyquist_raster::{DrawStats, NO_TRIANGLE, painter::PainterDraw};
    /// let d = PainterDraw { order: vec![2, 0, 1], stats: DrawStats::default() };
    /// assert_eq!(d.original(0), 2);
    /// assert_eq!(d.original(NO_TRIANGLE), NO_TRIANGLE);
    /// ```
    pub fn original(&self, id: u32) -> u32 {
        if id == NO_TRIANGLE {
            NO_TRIANGLE
        } else {
            self.order[id as usize]
        }
    }
}

/// Draw `triangles` with the painter's algorithm: sorted back to front by `key`, depth test off
/// (the state's depth function is replaced by [`DepthFunc::Always`]; culling, scissor and the
/// write mask are kept).
///
/// ```
/// use nyquist_raster::*;
/// use nyquist_raster::painter::{SortKey, draw_painter};
/// let mut r = Rasterizer::new(1).unwrap();
/// let mut vis = VisibilityBuffer::new(8, 8, SampleCount::X1).unwrap();
/// let tri = |z| [(0.0, 0.0), (8.0, 0.0), (0.0, 8.0)].map(|(x, y)| WindowVertex::new(x, y, z, 1.0));
/// let v = [tri(0.2), tri(0.8)].concat();
/// // Submitted near first; the painter draws the far one first, so the near one shows.
/// let d = draw_painter(&mut r, &mut vis, &v, &[[0, 1, 2], [3, 4, 5]], &RasterState::default(),
///     SortKey::Centroid);
/// assert_eq!(d.original(vis.id(0, 0, 0)), 0);
/// ```
pub fn draw_painter(
    raster: &mut Rasterizer,
    target: &mut VisibilityBuffer,
    vertices: &[WindowVertex],
    triangles: &[[u32; 3]],
    state: &RasterState,
    key: SortKey,
) -> PainterDraw {
    let order = back_to_front(vertices, triangles, key);
    let sorted: Vec<[u32; 3]> = order.iter().map(|&i| triangles[i as usize]).collect();
    let state = RasterState {
        depth_func: DepthFunc::Always,
        ..*state
    };
    let stats = raster.draw(target, vertices, &sorted, &state);
    PainterDraw { order, stats }
}
