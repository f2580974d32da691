//! Tessellation: uniform midpoint subdivision and adaptive subdivision by screen-space edge length.
//!
//! In: a [`Mesh`]. Out: a finer [`Mesh`] of the same surface (every attribute interpolated to the
//! edge midpoints, normals renormalized), ready for displacement mapping.
//!
//! # Crack-free by construction
//!
//! Everything a new vertex depends on is a function of the *edge* alone, never of the triangle:
//!
//! - A midpoint is `(a + b) * 0.5` for every attribute. Float addition is commutative, so the
//!   edge walked `a -> b` by one triangle and `b -> a` by its neighbour gives the same bits, even
//!   when the two triangles are in different meshes (patches).
//! - In adaptive mode the decision to split an edge is `|s(a) - s(b)| > max_edge_px`, with `s` the
//!   caller's projection to window space: again a function of the two endpoints only, symmetric
//!   bit for bit. Each triangle is then split according to which of its edges split (into 2, 3 or
//!   4 triangles), so neighbours always agree on the vertices of their shared edge: no
//!   T-junctions, no cracks once the new vertices are displaced.
//! - Within one mesh, midpoints are shared through an edge map keyed by the sorted index pair, so
//!   the output stays indexed and watertight.

use nyquist_math::glam::{Vec2, Vec3};

use crate::mesh::{Mesh, MeshError};
use rustc_hash::FxHashMap;

/// The most uniform subdivision levels (each multiplies the triangle count by 4).
pub const MAX_UNIFORM_LEVELS: u32 = 4;

/// The most passes of adaptive subdivision (each halves the edges that are still too long).
pub const MAX_ADAPTIVE_LEVELS: u32 = 16;

/// The vertex arrays of a mesh being refined, with the edge map that shares midpoints.
struct Refiner {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
    colors: Option<Vec<Vec3>>,
    midpoints: FxHashMap<(u32, u32), u32>,
}

impl Refiner {
    /// The refiner of `mesh`, with room for `midpoints` new vertices.
    fn new(mesh: Mesh, midpoints: usize) -> (Self, Vec<[u32; 3]>) {
        let (positions, normals, uvs, colors, indices) = mesh.into_parts();
        (
            Self {
                positions,
                normals,
                uvs,
                colors,
                midpoints: FxHashMap::with_capacity_and_hasher(midpoints, Default::default()),
            },
            indices,
        )
    }

    /// The index of the midpoint of edge `(a, b)`, created on first use.
    fn midpoint(&mut self, a: u32, b: u32) -> Result<u32, MeshError> {
        let key = (a.min(b), a.max(b));
        if let Some(&m) = self.midpoints.get(&key) {
            return Ok(m);
        }
        let index =
            u32::try_from(self.positions.len()).map_err(|_| MeshError::TooManyVertices {
                count: self.positions.len() as u64 + 1,
            })?;
        let (a, b) = (a as usize, b as usize);
        self.positions
            .push((self.positions[a] + self.positions[b]) * 0.5);
        if let Some(normals) = &mut self.normals {
            normals.push(((normals[a] + normals[b]) * 0.5).normalize_or_zero());
        }
        if let Some(uvs) = &mut self.uvs {
            uvs.push((uvs[a] + uvs[b]) * 0.5);
        }
        if let Some(colors) = &mut self.colors {
            colors.push((colors[a] + colors[b]) * 0.5);
        }
        self.midpoints.insert(key, index);
        Ok(index)
    }

    fn finish(self, indices: Vec<[u32; 3]>) -> Result<Mesh, MeshError> {
        let mut mesh = Mesh::new(self.positions, indices)?;
        if let Some(normals) = self.normals {
            mesh = mesh.with_normals(normals)?;
        }
        if let Some(uvs) = self.uvs {
            mesh = mesh.with_uvs(uvs)?;
        }
        if let Some(colors) = self.colors {
            mesh = mesh.with_colors(colors)?;
        }
        Ok(mesh)
    }
}

/// Splits every triangle into 4 at its edge midpoints, `levels` times (0 to
/// [`MAX_UNIFORM_LEVELS`]): `4^levels` times the triangles.
///
/// # Errors
///
/// [`MeshError::ParameterOutOfRange`] for `levels > 4`; [`MeshError::TooManyVertices`] if the
/// result would need more than `u32` indices.
///
/// ```
/// use nyquist_geometry::mesh::Mesh;
/// use nyquist_geometry::tessellate::subdivide_uniform;
/// let cube = subdivide_uniform(Mesh::cube(), 2).unwrap();
/// assert_eq!(cube.triangle_count(), 12 * 16);
/// assert!((cube.signed_volume() - 8.0).abs() < 1e-6); // flat faces stay flat
/// ```
pub fn subdivide_uniform(mesh: Mesh, levels: u32) -> Result<Mesh, MeshError> {
    if levels > MAX_UNIFORM_LEVELS {
        return Err(MeshError::ParameterOutOfRange {
            parameter: "levels",
            value: f64::from(levels),
            min: 0.0,
            max: f64::from(MAX_UNIFORM_LEVELS),
        });
    }
    let mut mesh = mesh;
    for _ in 0..levels {
        // A closed mesh has 3/2 edges per triangle.
        let edges = mesh.triangle_count() * 3 / 2;
        let (mut refiner, indices) = Refiner::new(mesh, edges);
        let mut out = Vec::with_capacity(indices.len() * 4);
        for [a, b, c] in indices {
            let (ab, bc, ca) = (
                refiner.midpoint(a, b)?,
                refiner.midpoint(b, c)?,
                refiner.midpoint(c, a)?,
            );
            out.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        mesh = refiner.finish(out)?;
    }
    Ok(mesh)
}

/// Options of [`subdivide_adaptive`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveOptions {
    /// Edges longer than this on screen, in pixels, are split. Positive and finite.
    pub max_edge_px: f32,
    /// The most passes (1 to [`MAX_ADAPTIVE_LEVELS`]); each pass halves the edges still too long.
    pub max_levels: u32,
}

impl Default for AdaptiveOptions {
    fn default() -> Self {
        Self {
            max_edge_px: 8.0,
            max_levels: 8,
        }
    }
}

/// Splits edges until each is at most `options.max_edge_px` long on screen (or
/// `options.max_levels` passes have run).
///
/// `project` maps an object-space position to window space (pixels), or returns `None` when it
/// cannot (behind the eye); an edge with an endpoint that does not project is not split, since
/// clipping will cut it anyway. Each pass splits the flagged edges at their midpoints and splits
/// each triangle into 2, 3 or 4 according to how many of its edges were flagged (with two, the
/// remaining quadrilateral is cut along its shorter diagonal). See the module docs for why this
/// is crack-free.
///
/// # Errors
///
/// [`MeshError::ParameterOutOfRange`] for a non-positive or non-finite `max_edge_px` or
/// `max_levels` outside `1..=16`; [`MeshError::TooManyVertices`].
///
/// ```
/// use nyquist_geometry::mesh::Mesh;
/// use nyquist_geometry::tessellate::{subdivide_adaptive, AdaptiveOptions};
/// use nyquist_math::glam::Vec2;
/// // An orthographic "projection" of the xz plane at 100 px per unit: edges of 200 px.
/// let project = |p: nyquist_math::glam::Vec3| Some(Vec2::new(p.x, p.z) * 100.0);
/// let options = AdaptiveOptions { max_edge_px: 30.0, max_levels: 8 };
/// let fine = subdivide_adaptive(Mesh::plane(), project, options).unwrap();
/// assert!(fine.triangle_count() > 2);
/// ```
pub fn subdivide_adaptive<F>(
    mesh: Mesh,
    project: F,
    options: AdaptiveOptions,
) -> Result<Mesh, MeshError>
where
    F: Fn(Vec3) -> Option<Vec2>,
{
    refine_adaptive(mesh, project, options, |_, _| false, false)
}

/// [`subdivide_adaptive`] that leaves alone edges lying entirely off screen, and refines those
/// that pass beside the eye: an edge whose two endpoints are both beyond the same side of the
/// window rectangle `lo..hi` (pixels), widened by `margin`, or both behind the eye (`project`
/// gives `None`), is never split; an edge with one endpoint behind the eye and one in front is
/// split (it runs from the near plane's neighbourhood outwards, where its visible part is the
/// longest on screen), so a large plane reaching behind the camera is refined where it is seen.
///
/// This never leaves a visible triangle unrefined for lack of an off-screen edge's split: if all
/// three of a triangle's edges are skipped, each pair of its vertices shares an outside side, and
/// since left/right and top/bottom exclude each other, all three share one; the whole triangle
/// lies beyond that side. The skip test, like the length test, is a function of the two
/// endpoints only (and symmetric), so the result stays crack-free.
///
/// # Errors
///
/// As [`subdivide_adaptive`].
///
/// ```
/// use nyquist_geometry::mesh::Mesh;
/// use nyquist_geometry::tessellate::{subdivide_adaptive, subdivide_adaptive_in_view, AdaptiveOptions};
/// use nyquist_math::glam::{Vec2, Vec3};
/// // A 200 x 200 px plane of which the window sees only the quarter x, y in [0, 100].
/// let project = |p: Vec3| Some(Vec2::new(p.x, p.z) * 100.0);
/// let options = AdaptiveOptions { max_edge_px: 10.0, max_levels: 8 };
/// let all = subdivide_adaptive(Mesh::grid(8, 8).unwrap(), project, options).unwrap();
/// let seen = subdivide_adaptive_in_view(Mesh::grid(8, 8).unwrap(), project, (Vec2::ZERO, Vec2::splat(100.0)), 0.0, options).unwrap();
/// assert!(seen.triangle_count() * 2 < all.triangle_count());
/// ```
pub fn subdivide_adaptive_in_view<F>(
    mesh: Mesh,
    project: F,
    window: (Vec2, Vec2),
    margin: f32,
    options: AdaptiveOptions,
) -> Result<Mesh, MeshError>
where
    F: Fn(Vec3) -> Option<Vec2>,
{
    let (lo, hi) = (
        window.0 - Vec2::splat(margin),
        window.1 + Vec2::splat(margin),
    );
    let off_screen = move |a: Vec2, b: Vec2| {
        (a.x < lo.x && b.x < lo.x)
            || (a.x > hi.x && b.x > hi.x)
            || (a.y < lo.y && b.y < lo.y)
            || (a.y > hi.y && b.y > hi.y)
    };
    refine_adaptive(mesh, project, options, off_screen, true)
}

/// The adaptive loop: split edges longer than `options.max_edge_px` unless `skip` says the
/// edge (its two projected endpoints) does not matter; an edge with exactly one endpoint that
/// does not project is split when `split_half_projected`.
fn refine_adaptive<F, S>(
    mesh: Mesh,
    project: F,
    options: AdaptiveOptions,
    skip: S,
    split_half_projected: bool,
) -> Result<Mesh, MeshError>
where
    F: Fn(Vec3) -> Option<Vec2>,
    S: Fn(Vec2, Vec2) -> bool,
{
    if !(options.max_edge_px > 0.0 && options.max_edge_px.is_finite()) {
        return Err(MeshError::ParameterOutOfRange {
            parameter: "max_edge_px",
            value: f64::from(options.max_edge_px),
            min: 0.0,
            max: f64::from(f32::MAX),
        });
    }
    if !(1..=MAX_ADAPTIVE_LEVELS).contains(&options.max_levels) {
        return Err(MeshError::ParameterOutOfRange {
            parameter: "max_levels",
            value: f64::from(options.max_levels),
            min: 1.0,
            max: f64::from(MAX_ADAPTIVE_LEVELS),
        });
    }
    let mut mesh = mesh;
    for _ in 0..options.max_levels {
        let screen: Vec<Option<Vec2>> = mesh.positions().iter().map(|&p| project(p)).collect();
        let too_long = |a: u32, b: u32| match (screen[a as usize], screen[b as usize]) {
            (Some(sa), Some(sb)) => sa.distance(sb) > options.max_edge_px && !skip(sa, sb),
            (None, None) => false,
            _ => split_half_projected,
        };
        let flags: Vec<[bool; 3]> = mesh
            .indices()
            .iter()
            .map(|&[a, b, c]| [too_long(a, b), too_long(b, c), too_long(c, a)])
            .collect();
        if flags.iter().all(|f| f == &[false; 3]) {
            break;
        }
        // Each flagged interior edge is flagged by both of its triangles.
        let flagged = flags.iter().flatten().filter(|&&f| f).count();
        let (mut refiner, indices) = Refiner::new(mesh, flagged / 2 + 1);
        let mut out = Vec::with_capacity(indices.len() * 2);
        for (tri, flag) in indices.into_iter().zip(flags) {
            split_triangle(&mut refiner, tri, flag, &mut out)?;
        }
        mesh = refiner.finish(out)?;
    }
    Ok(mesh)
}

/// Splits one triangle according to which of its edges (`ab`, `bc`, `ca`) are split.
fn split_triangle(
    refiner: &mut Refiner,
    tri: [u32; 3],
    split: [bool; 3],
    out: &mut Vec<[u32; 3]>,
) -> Result<(), MeshError> {
    let count = split.iter().filter(|&&s| s).count();
    // Rotate the corners so that the pattern starts at a fixed edge: for one split edge, it is ab;
    // for two, the unsplit one is ca. Rotation keeps the winding.
    let rotation = match count {
        1 => split.iter().position(|&s| s).unwrap_or(0),
        2 => (split.iter().position(|&s| !s).unwrap_or(0) + 1) % 3,
        _ => 0,
    };
    let [a, b, c] = [
        tri[rotation],
        tri[(rotation + 1) % 3],
        tri[(rotation + 2) % 3],
    ];
    match count {
        0 => out.push([a, b, c]),
        1 => {
            let ab = refiner.midpoint(a, b)?;
            out.extend([[a, ab, c], [ab, b, c]]);
        }
        2 => {
            let (ab, bc) = (refiner.midpoint(a, b)?, refiner.midpoint(b, c)?);
            out.push([ab, b, bc]);
            // The quadrilateral a, ab, bc, c: cut along the shorter diagonal.
            let p = |i: u32| refiner.positions[i as usize];
            if p(a).distance_squared(p(bc)) <= p(ab).distance_squared(p(c)) {
                out.extend([[a, ab, bc], [a, bc, c]]);
            } else {
                out.extend([[a, ab, c], [ab, bc, c]]);
            }
        }
        _ => {
            let (ab, bc, ca) = (
                refiner.midpoint(a, b)?,
                refiner.midpoint(b, c)?,
                refiner.midpoint(c, a)?,
            );
            out.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_levels_multiply_triangles_by_four() {
        for levels in 0..=4 {
            let mesh = subdivide_uniform(Mesh::plane(), levels).unwrap();
            assert_eq!(mesh.triangle_count(), 2 * 4usize.pow(levels));
            let side = (1u32 << levels) as usize + 1;
            assert_eq!(
                mesh.vertex_count(),
                side * side,
                "shared midpoints: a regular grid"
            );
        }
        assert!(matches!(
            subdivide_uniform(Mesh::plane(), 5),
            Err(MeshError::ParameterOutOfRange { .. })
        ));
    }

    #[test]
    fn adaptive_rejects_bad_options() {
        let project = |p: Vec3| Some(p.truncate());
        for options in [
            AdaptiveOptions {
                max_edge_px: 0.0,
                max_levels: 4,
            },
            AdaptiveOptions {
                max_edge_px: f32::NAN,
                max_levels: 4,
            },
            AdaptiveOptions {
                max_edge_px: 1.0,
                max_levels: 0,
            },
            AdaptiveOptions {
                max_edge_px: 1.0,
                max_levels: 17,
            },
        ] {
            assert!(
                subdivide_adaptive(Mesh::plane(), project, options).is_err(),
                "{options:?}"
            );
        }
    }

    #[test]
    fn attributes_are_interpolated_at_midpoints() {
        let mesh = subdivide_uniform(Mesh::plane(), 1).unwrap();
        for (p, uv) in mesh.positions().iter().zip(mesh.uvs().unwrap()) {
            // The plane maps uv linearly to position: (2u - 1, 0, 1 - 2v).
            assert!(p.abs_diff_eq(Vec3::new(2.0 * uv.x - 1.0, 0.0, 1.0 - 2.0 * uv.y), 1e-6));
        }
        assert!(mesh.normals().unwrap().iter().all(|&n| n == Vec3::Y));
    }
}
