//! Per-vertex tangent frames for normal and bump mapping, with handedness.
//!
//! In: positions, unit vertex normals, uvs and triangles. Out: one `Vec4` per vertex, `xyz` the
//! unit tangent `t` (the direction of increasing u, orthogonal to the normal) and `w = +-1` the
//! handedness, so that the bitangent (direction of increasing v) is `b = w * (n x t)` and the
//! tangent frame is `TBN = [t b n]`, as in glTF.
//!
//! # Method, and how it relates to `MikkTSpace`
//!
//! Per triangle, the tangent and bitangent are the derivatives `dP/du`, `dP/dv` of the linear map
//! from uv to position (Lengyel 2001): with `e1 = p1 - p0`, `e2 = p2 - p0` and uv differences
//! `(s1, t1)`, `(s2, t2)`, `T = (t2 e1 - t1 e2) / r` and `B = (s1 e2 - s2 e1) / r`,
//! `r = s1 t2 - s2 t1`. As `MikkTSpace` does, each corner projects them into the tangent plane of
//! the vertex normal, normalizes them and weights them by the corner angle; the vertex tangent is
//! the normalized sum, and the handedness is the sign of `(n x t) . B_sum`.
//!
//! Documented difference from `MikkTSpace`: `MikkTSpace` *splits* a vertex whose corners disagree
//! (mirrored uv charts meeting at the vertex, opposite handedness), giving each group its own
//! tangent, whereas here one vertex has one tangent, so at a mirror seam the averaged tangent is
//! wrong for one side. `MikkTSpace`'s exact output is only needed to read normal maps baked by
//! tools that use it; nyquist's bump and displacement maps are height maps, and its meshes split
//! seams into separate vertices already (the UV sphere's seam column), so the simpler per-vertex
//! frame is exact where it is used. Triangles with a degenerate uv mapping (`r = 0`) contribute
//! nothing; a vertex left without any tangent gets an arbitrary unit vector orthogonal to its
//! normal and `w = +1`.

use nyquist_math::glam::{Vec2, Vec3, Vec4};

/// Per-vertex tangents `(t.x, t.y, t.z, handedness)`; see the module docs.
///
/// Triangles with an index out of range, or attribute slices shorter than `positions`, are
/// skipped (a validated [`crate::mesh::Mesh`] has neither).
///
/// ```
/// use nyquist_geometry::tangent::vertex_tangents;
/// use nyquist_math::glam::{Vec2, Vec3, Vec4};
/// // A quad in the xy plane facing +z with u along +x and v along +y: t = +x, b = +y = n x t.
/// let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
/// let uv = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
/// let t = vertex_tangents(&p, &[Vec3::Z; 4], &uv, &[[0, 1, 2], [0, 2, 3]]);
/// assert!(t.iter().all(|t| t.abs_diff_eq(Vec4::new(1.0, 0.0, 0.0, 1.0), 1e-6)));
/// ```
#[must_use]
pub fn vertex_tangents(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[Vec2],
    indices: &[[u32; 3]],
) -> Vec<Vec4> {
    let mut tangent_sums = vec![Vec3::ZERO; positions.len()];
    let mut bitangent_sums = vec![Vec3::ZERO; positions.len()];
    for face in uv_faces(positions, normals, uvs, indices) {
        for (i, angle) in face.corners {
            let n = normals[i];
            let in_plane = |v: Vec3| (v - n * n.dot(v)).normalize_or_zero();
            tangent_sums[i] += in_plane(face.dpdu) * angle;
            bitangent_sums[i] += in_plane(face.dpdv) * angle;
        }
    }
    tangent_sums
        .into_iter()
        .zip(bitangent_sums)
        .enumerate()
        .map(|(i, (t_sum, b_sum))| {
            let n = normals.get(i).copied().unwrap_or(Vec3::ZERO);
            let t = (t_sum - n * n.dot(t_sum)).normalize_or_zero();
            if t == Vec3::ZERO {
                let fallback = if n == Vec3::ZERO {
                    Vec3::X
                } else {
                    n.normalize().any_orthonormal_vector()
                };
                return fallback.extend(1.0);
            }
            let handedness = if n.cross(t).dot(b_sum) < 0.0 {
                -1.0
            } else {
                1.0
            };
            t.extend(handedness)
        })
        .collect()
}

/// Per-vertex derivatives of position with respect to the texture coordinates, `[dP/du, dP/dv]`,
/// projected into the tangent plane of the vertex normal and *not* normalized: the tangent frame
/// with its scale, which bump mapping needs to turn a height slope per unit of u into a slope
/// per unit of length on the surface.
///
/// Per triangle the derivatives are those of the linear map from uv to position (the `T` and
/// `B` of the module docs); each corner adds them, projected into its vertex's tangent plane and
/// weighted by the corner angle, and the vertex value is the weighted mean (so a uniformly
/// parametrized surface gets its exact derivatives back). The handedness is implicit:
/// `n . (dP/du x dP/dv)` is negative for a mirrored uv chart. Triangles with a degenerate uv
/// mapping contribute nothing; a vertex without any contribution gets `[0, 0]`, which bump
/// mapping reads as "no frame, leave the normal alone". Out-of-range triangles and short
/// attribute slices are skipped as in [`vertex_tangents`].
///
/// ```
/// use nyquist_geometry::tangent::vertex_uv_derivatives;
/// use nyquist_math::glam::{Vec2, Vec3};
/// // A 2 x 4 quad in the xy plane whose uvs span [0, 1]^2: dP/du = 2 x, dP/dv = 4 y.
/// let p = [Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0), Vec3::new(2.0, 4.0, 0.0), Vec3::new(0.0, 4.0, 0.0)];
/// let uv = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
/// let d = vertex_uv_derivatives(&p, &[Vec3::Z; 4], &uv, &[[0, 1, 2], [0, 2, 3]]);
/// assert!(d.iter().all(|[du, dv]| du.abs_diff_eq(Vec3::X * 2.0, 1e-5) && dv.abs_diff_eq(Vec3::Y * 4.0, 1e-5)));
/// ```
#[must_use]
pub fn vertex_uv_derivatives(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: &[Vec2],
    indices: &[[u32; 3]],
) -> Vec<[Vec3; 2]> {
    let mut sums = vec![[Vec3::ZERO; 2]; positions.len()];
    let mut weights = vec![0.0f32; positions.len()];
    for face in uv_faces(positions, normals, uvs, indices) {
        for (i, angle) in face.corners {
            let n = normals[i].normalize_or_zero();
            let in_plane = |v: Vec3| v - n * n.dot(v);
            sums[i][0] += in_plane(face.dpdu) * angle;
            sums[i][1] += in_plane(face.dpdv) * angle;
            weights[i] += angle;
        }
    }
    sums.into_iter()
        .zip(weights)
        .map(|(s, w)| {
            if w > 0.0 {
                [s[0] / w, s[1] / w]
            } else {
                [Vec3::ZERO; 2]
            }
        })
        .collect()
}

/// One triangle's share of the per-vertex frames: its uv derivatives dP/du and dP/dv, and per
/// corner the vertex index and the corner's angle (the weight of angle-weighted averaging).
struct UvFace {
    dpdu: Vec3,
    dpdv: Vec3,
    corners: [(usize, f32); 3],
}

/// The triangles with valid indices, a non-degenerate uv mapping and finite derivatives.
fn uv_faces<'a>(
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    indices: &'a [[u32; 3]],
) -> impl Iterator<Item = UvFace> + 'a {
    let n_vertices = positions.len().min(normals.len()).min(uvs.len());
    indices.iter().filter_map(move |tri| {
        if !tri.iter().all(|&i| (i as usize) < n_vertices) {
            return None;
        }
        let [i0, i1, i2] = tri.map(|i| i as usize);
        let (p0, p1, p2) = (positions[i0], positions[i1], positions[i2]);
        let (e1, e2) = (p1 - p0, p2 - p0);
        let (d1, d2) = (uvs[i1] - uvs[i0], uvs[i2] - uvs[i0]);
        let r = d1.x * d2.y - d2.x * d1.y;
        if !(r != 0.0 && r.is_finite()) {
            return None; // degenerate uv mapping
        }
        let dpdu = (e1 * d2.y - e2 * d1.y) / r;
        let dpdv = (e2 * d1.x - e1 * d2.x) / r;
        if !(dpdu.is_finite() && dpdv.is_finite()) {
            return None;
        }
        let angle = |q: Vec3, s: Vec3| q.cross(s).length().atan2(q.dot(s));
        Some(UvFace {
            dpdu,
            dpdv,
            corners: [
                (i0, angle(p1 - p0, p2 - p0)),
                (i1, angle(p2 - p1, p0 - p1)),
                (i2, angle(p0 - p2, p1 - p2)),
            ],
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad_tangents(uv: [Vec2; 4]) -> Vec<Vec4> {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        vertex_tangents(&p, &[Vec3::Z; 4], &uv, &[[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn mirrored_u_flips_tangent_and_handedness() {
        let t = quad_tangents([Vec2::X, Vec2::ZERO, Vec2::Y, Vec2::ONE]);
        for t in t {
            assert!(t.abs_diff_eq(Vec4::new(-1.0, 0.0, 0.0, -1.0), 1e-6), "{t}");
        }
    }

    #[test]
    fn rotated_uvs_rotate_the_tangent() {
        // u along +y, v along -x: t = +y, b = -x = n x t, so w = +1.
        let t = quad_tangents([
            Vec2::ZERO,
            Vec2::new(0.0, -1.0),
            Vec2::new(1.0, -1.0),
            Vec2::X,
        ]);
        for t in t {
            assert!(t.abs_diff_eq(Vec4::new(0.0, 1.0, 0.0, 1.0), 1e-6), "{t}");
        }
    }

    #[test]
    fn uv_derivatives_keep_scale_and_mirroring() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let idx = [[0, 1, 2], [0, 2, 3]];
        // u mirrored and halved: dP/du = -2 x, and n . (dP/du x dP/dv) < 0 (left-handed chart).
        let uv = [
            Vec2::new(0.5, 0.0),
            Vec2::ZERO,
            Vec2::new(0.0, 1.0),
            Vec2::new(0.5, 1.0),
        ];
        for [du, dv] in vertex_uv_derivatives(&p, &[Vec3::Z; 4], &uv, &idx) {
            assert!(du.abs_diff_eq(Vec3::X * -2.0, 1e-5), "{du}");
            assert!(dv.abs_diff_eq(Vec3::Y, 1e-5), "{dv}");
            assert!(Vec3::Z.dot(du.cross(dv)) < 0.0);
        }
        // Zero-area uv triangles give no frame at all.
        let flat = vertex_uv_derivatives(&p, &[Vec3::Z; 4], &[Vec2::ONE; 4], &idx);
        assert!(flat.iter().all(|d| *d == [Vec3::ZERO; 2]));
    }

    #[test]
    fn degenerate_uvs_fall_back_to_an_orthonormal_vector() {
        let t = quad_tangents([Vec2::ZERO; 4]);
        for t in t {
            assert!(t.truncate().is_normalized());
            assert!(t.truncate().dot(Vec3::Z).abs() < 1e-6);
            assert_eq!(t.w, 1.0);
        }
    }
}
