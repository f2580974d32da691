//! Vertex normals from face normals, as the course notes define them: `N_v = sum w_i N_i / |sum w_i N_i|`.
//!
//! In: positions and triangles (counter-clockwise from the front). Out: one unit normal per vertex.
//!
//! The three weightings differ in `w_i`:
//!
//! - [`NormalWeighting::Uniform`]: `w_i = 1`, every incident face counts the same (the notes'
//!   simple average). Sensitive to how the surface is triangulated: a vertex whose fan has many
//!   thin triangles on one side leans that way.
//! - [`NormalWeighting::Area`]: `w_i = area_i` (sum of the unnormalized cross products, which is
//!   also the cheapest).
//! - [`NormalWeighting::Angle`]: `w_i` = the face's angle at the vertex (Thürmer and Wüthrich
//!   1998); independent of how the fan is triangulated. Angles come from
//!   `atan2(|e1 x e2|, e1 . e2)`, accurate near 0 and pi where `acos` of the normalized dot product
//!   loses half its digits; `|e1 x e2|` is twice the face area at every corner, and the third angle
//!   is `pi` minus the other two, so a face costs two `atan2`. It is still the slowest weighting
//!   (about 10x area weighting, see the crate README).
//!
//! Zero-area faces have no normal and contribute nothing under every weighting. A vertex with no
//! (non-degenerate) face, or whose weighted normals cancel, gets the zero vector: there is no
//! right answer to invent, and a zero normal is easy to detect (`normal == Vec3::ZERO`).
//!
//! # Accuracy against the exact sphere normals
//!
//! `tests/normals_sphere.rs` compares each weighting with the exact normal `p / |p|` on a welded
//! UV sphere (one vertex per pole, no seam) as it is refined; figures are the angle between the
//! computed and the exact normal, in degrees, mean / max over all vertices (regenerate with
//! `cargo test -p nyquist-geometry --test geometry normals_sphere -- --nocapture`):
//!
//! | sphere | triangles | uniform mean / max | area mean / max | angle mean / max |
//! |---|---:|---:|---:|---:|
//! | 12 x 6 | 120 | 1.6894 / 3.7017 | 3.1841 / 5.7300 | 1.2495 / 2.0663 |
//! | 24 x 12 | 528 | 0.4292 / 1.6128 | 1.0719 / 2.6314 | 0.3671 / 0.5993 |
//! | 48 x 24 | 2208 | 0.1100 / 0.7651 | 0.3337 / 1.2680 | 0.0964 / 0.1547 |
//! | 96 x 48 | 9024 | 0.0280 / 0.3769 | 0.1002 / 0.6273 | 0.0245 / 0.0390 |
//! | 192 x 96 | 36480 | 0.0071 / 0.1877 | 0.0294 / 0.3128 | 0.0062 / 0.0097 |
//!
//! All three converge at second order in the mean; in the maximum only angle weighting does
//! (uniform and area weighting are first order there, worst on the ring next to a pole, where the
//! quad diagonals make the fan of thin triangles lopsided). Angle weighting is the default.

use nyquist_math::glam::Vec3;

/// How each incident face's normal is weighted in a vertex normal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum NormalWeighting {
    /// Every face counts the same.
    Uniform,
    /// Faces count by their area.
    Area,
    /// Faces count by their angle at the vertex (the default: independent of the triangulation).
    #[default]
    Angle,
}

/// The unit vertex normals of a triangle mesh (the zero vector for a vertex without a
/// non-degenerate face).
///
/// Indices out of range are skipped (a validated [`crate::mesh::Mesh`] never has any).
///
/// ```
/// use nyquist_geometry::normals::{vertex_normals, NormalWeighting};
/// use nyquist_math::glam::Vec3;
/// // Two faces of a "roof" meeting at a ridge.
/// let positions = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0), Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO];
/// let indices = [[0, 2, 1], [0, 1, 3]];
/// let n = vertex_normals(&positions, &indices, NormalWeighting::Angle);
/// assert!(n[0].abs_diff_eq(Vec3::Y, 1e-6)); // the ridge averages the two faces
/// assert_eq!(n[4], Vec3::ZERO);             // isolated vertex
/// ```
#[must_use]
pub fn vertex_normals(
    positions: &[Vec3],
    indices: &[[u32; 3]],
    weighting: NormalWeighting,
) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    let in_range = |tri: &&[u32; 3]| tri.iter().all(|&i| (i as usize) < positions.len());
    for tri in indices.iter().filter(in_range) {
        let Some(face) = FaceTerms::of(tri.map(|i| positions[i as usize])) else {
            continue; // zero-area face: no normal
        };
        match weighting {
            NormalWeighting::Uniform => {
                tri.iter().for_each(|&i| sums[i as usize] += face.normal);
            }
            NormalWeighting::Area => {
                tri.iter().for_each(|&i| sums[i as usize] += face.cross);
            }
            NormalWeighting::Angle => {
                for (&i, angle) in tri.iter().zip(face.angles) {
                    sums[i as usize] += face.normal * angle;
                }
            }
        }
    }
    sums.into_iter().map(Vec3::normalize_or_zero).collect()
}

/// What a non-degenerate face contributes to the normals at its corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceTerms {
    /// `(b - a) x (c - a)`: twice the area, along the normal.
    pub cross: Vec3,
    /// The unit face normal, `cross / |cross|`.
    pub normal: Vec3,
    /// The angles at the three corners, in radians.
    pub angles: [f32; 3],
}

impl FaceTerms {
    /// The terms of the triangle `[a, b, c]`, or `None` when it has zero (or non-finite) area.
    ///
    /// Every corner's `|e1 x e2|` is twice the area, so each angle is `atan2(|cross|, e1 . e2)`
    /// (accurate near 0 and pi, where `acos` of the normalized dot product is not); the third is
    /// what the first two leave of pi.
    #[must_use]
    pub fn of([a, b, c]: [Vec3; 3]) -> Option<Self> {
        let cross = (b - a).cross(c - a);
        let length = cross.length();
        if length.is_nan() || length <= 0.0 {
            return None;
        }
        let alpha = length.atan2((b - a).dot(c - a));
        let beta = length.atan2((c - b).dot(a - b));
        let gamma = (core::f32::consts::PI - alpha - beta).max(0.0);
        Some(Self {
            cross,
            normal: cross / length,
            angles: [alpha, beta, gamma],
        })
    }
}

/// The smoothing group of a face in [`crease_normals`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SmoothingGroup {
    /// Shares normals with the faces of the same group (OBJ `s 1`, `s 2`, ...; a file without
    /// `s` lines has every face in one group).
    #[default]
    Smooth,
    /// A numbered group: shares only with faces of the same number.
    Group(u32),
    /// Shares with no other face (OBJ `s off`, `s 0`): faceted.
    Faceted,
}

/// Corner normals welded by position within a crease angle: per face, the normal at each of its
/// three corners.
///
/// `faces` index `positions`, and two corners share a position only when they use the same
/// index (positions are welded by index, not by value). The corner of face `f` at position `p`
/// gets the normalized sum of `angle_g * n_g` over the faces `g` that use `p`, are in `f`'s
/// smoothing group, and lie within the crease angle of `f`: `dot(n_f, n_g) >= cos_crease` of
/// the unit face normals (`f` itself always counts). The sum runs in face order, then corner
/// order.
///
/// - `cos_crease`: the cosine of the crease angle; `-1.0` or less (180 degrees) welds every
///   face at a position, `1.0` (0 degrees) gives every corner its own face's normal, up to faces that
///   are exactly coplanar.
/// - `groups`: one [`SmoothingGroup`] per face, or `None` for one group.
/// - Zero-area faces contribute nothing; their corners get the weld over every face at the
///   position in the same group (the zero vector where there is none): they cover no pixel,
///   and the caller may give them any normal of the vertex they share.
///
/// Cost: the sum over positions of the squared number of faces there.
///
/// ```
/// use nyquist_geometry::normals::crease_normals;
/// use nyquist_math::glam::Vec3;
/// // A box corner: three faces meeting at right angles at position 0.
/// let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
/// let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2]];
/// let sharp = crease_normals(&p, &faces, None, 60f32.to_radians().cos());
/// assert_eq!(sharp[0][0], Vec3::NEG_Z); // below the crease angle: each face its own
/// let smooth = crease_normals(&p, &faces, None, -1.0);
/// assert!(smooth[0][0].abs_diff_eq(-Vec3::ONE.normalize(), 1e-6));
/// ```
#[must_use]
pub fn crease_normals(
    positions: &[Vec3],
    faces: &[[u32; 3]],
    groups: Option<&[SmoothingGroup]>,
    cos_crease: f32,
) -> Vec<[Vec3; 3]> {
    let group = |f: usize| groups.and_then(|g| g.get(f)).copied().unwrap_or_default();
    let terms: Vec<Option<FaceTerms>> = faces
        .iter()
        .map(|tri| {
            let corner = |i: u32| positions.get(i as usize).copied();
            FaceTerms::of([corner(tri[0])?, corner(tri[1])?, corner(tri[2])?])
        })
        .collect();
    // The corners at each position, in face order then corner order (a counting sort).
    let mut start = vec![0u32; positions.len() + 1];
    for tri in faces {
        for &p in tri.iter().filter(|&&p| (p as usize) < positions.len()) {
            start[p as usize + 1] += 1;
        }
    }
    for i in 0..positions.len() {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut corners = vec![0u32; start[positions.len()] as usize];
    for (f, tri) in faces.iter().enumerate() {
        for (k, &p) in tri.iter().enumerate() {
            if let Some(slot) = fill
                .get_mut(p as usize)
                .filter(|_| (p as usize) < positions.len())
            {
                corners[*slot as usize] = (3 * f + k) as u32;
                *slot += 1;
            }
        }
    }
    let shares = |f: usize, g: usize| {
        f == g
            || match (group(f), group(g)) {
                (SmoothingGroup::Faceted, _) | (_, SmoothingGroup::Faceted) => false,
                (a, b) => a == b,
            }
    };
    // 180 degrees welds every face, also those whose normals' dot rounds below -1.
    let everything = cos_crease <= -1.0;
    let mut out = vec![[Vec3::ZERO; 3]; faces.len()];
    for (f, tri) in faces.iter().enumerate() {
        for (k, &p) in tri.iter().enumerate() {
            let Some(at) = start.get(p as usize..p as usize + 2) else {
                continue;
            };
            let bucket = &corners[at[0] as usize..at[1] as usize];
            let mine = terms[f];
            let mut sum = Vec3::ZERO;
            for &c in bucket {
                let (g, kg) = (c as usize / 3, c as usize % 3);
                let Some(other) = terms[g] else { continue };
                if !shares(f, g) {
                    continue;
                }
                let within = match mine {
                    Some(m) => everything || g == f || m.normal.dot(other.normal) >= cos_crease,
                    // A zero-area face's corner: the weld over every face of its group.
                    None => true,
                };
                if within {
                    sum += other.normal * other.angles[kg];
                }
            }
            out[f][k] = sum.normalize_or_zero();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_fan_gives_the_plane_normal_for_every_weighting() {
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(0.3, 1.0, 0.0),
            Vec3::new(-1.0, 0.2, 0.0),
            Vec3::new(0.0, -1.0, 0.0),
        ];
        let indices = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]];
        for w in [
            NormalWeighting::Uniform,
            NormalWeighting::Area,
            NormalWeighting::Angle,
        ] {
            for n in vertex_normals(&positions, &indices, w) {
                assert!(n.abs_diff_eq(Vec3::Z, 1e-6), "{w:?}: {n}");
            }
        }
    }

    #[test]
    fn zero_area_faces_contribute_nothing() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 0.0, 0.0)];
        // A proper face, a collinear one and a repeated-index one sharing vertex 0.
        let indices = [[0, 1, 2], [0, 1, 3], [0, 0, 2]];
        for w in [
            NormalWeighting::Uniform,
            NormalWeighting::Area,
            NormalWeighting::Angle,
        ] {
            let n = vertex_normals(&positions, &indices, w);
            assert_eq!(n[0], Vec3::Z, "{w:?}");
            assert_eq!(n[3], Vec3::ZERO, "{w:?}: only degenerate faces");
        }
    }

    #[test]
    fn angle_weighting_ignores_fan_subdivision_where_uniform_does_not() {
        // A vertex at the corner of a 90-degree fold: one face on the floor, two thin faces that
        // together make the same wall.
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Z,
            Vec3::Y,
            Vec3::new(1.0, 1.0, 0.0),
        ];
        let one_wall = [[0, 2, 1], [0, 1, 3]];
        let split_wall = [[0, 2, 1], [0, 1, 4], [0, 4, 3]];
        let floor_and_wall = |indices: &[[u32; 3]], w| vertex_normals(&positions, indices, w)[0];
        let reference = floor_and_wall(&one_wall, NormalWeighting::Angle);
        let split = floor_and_wall(&split_wall, NormalWeighting::Angle);
        // The split wall still spans 90 degrees at the vertex, so the angle-weighted normal is the same.
        assert!(split.abs_diff_eq(reference, 1e-6));
        let uniform = floor_and_wall(&split_wall, NormalWeighting::Uniform);
        assert!(uniform.angle_between(reference) > 0.1);
    }
}
