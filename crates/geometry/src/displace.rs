//! Displacement: vertices moved along their normals by a height, normals recomputed from the
//! displaced surface, without opening cracks.
//!
//! In: a [`Mesh`] with uvs (usually refined by [`crate::tessellate`]) and a height function of
//! uv. Out: the displaced [`Mesh`], same topology.
//!
//! # Crack-free, also across seams
//!
//! Tessellation shares every new vertex between the triangles of an edge, but meshes also hold
//! *coincident* vertices: the UV sphere's seam column and its poles, a cube's corners, any
//! vertex split for its uvs or normals. Displacing those copies independently (different uv,
//! hence different heights; different normals) tears the surface open. So vertices are first
//! welded by the bits of their position; each group is moved once, by the mean of its
//! members' heights along the normalized mean of their normals, and every member gets the same
//! displaced position. Two triangles that shared an edge position before share it after.
//!
//! # Normals of the displaced surface
//!
//! The displaced triangles' angle-weighted vertex normals are computed on the welded mesh
//! (`N_after`), and so are those of the undisplaced one (`N_before`). Each vertex keeps its own
//! smooth normal `n` corrected by what displacement changed: `n' = normalize(n + N_after -
//! N_before)`. The geometric change comes from the displaced faces, while the base surface's
//! exact normals (a sphere's, say) survive coarse tessellation; a zero height leaves every
//! normal unchanged bit for bit, and a welded seam is shaded the same on both sides.

use std::collections::HashMap;

use nyquist_math::glam::{Vec2, Vec3};

use crate::mesh::{Mesh, MeshError};
use crate::normals::{NormalWeighting, vertex_normals};
use rustc_hash::FxHashMap;

/// Vertices grouped by identical position bits: each vertex's group, and the group count.
fn weld(positions: &[Vec3]) -> (Vec<u32>, usize) {
    let mut groups: FxHashMap<[u32; 3], u32> =
        FxHashMap::with_capacity_and_hasher(positions.len(), Default::default());
    let mut of = Vec::with_capacity(positions.len());
    for p in positions {
        // -0.0 and 0.0 are the same point.
        let key = (*p + Vec3::ZERO).to_array().map(f32::to_bits);
        let next = groups.len() as u32;
        of.push(*groups.entry(key).or_insert(next));
    }
    let count = groups.len();
    (of, count)
}

/// The same mesh with every cluster of vertices closer than `tolerance` (relative to the
/// bounding box's largest side) moved onto one position, the first of the cluster, bit for bit.
///
/// Procedural and loaded meshes hold copies of a vertex that are meant to coincide but differ in
/// the last bits (the UV sphere's seam is at `sin(2 pi)`, about `-2.4e-16`, instead of 0).
/// Tessellation decides splits and places midpoints bit-exactly, and [`displace`] welds by
/// bits, so snap first: then copies stay identical through both and no crack can open.
/// Clusters are found through a hash grid of cell `tolerance * extent` (each point checks the
/// 27 cells around it), in vertex order, so the result is deterministic.
///
/// ```
/// use nyquist_geometry::displace::{edge_use_by_position, snap_coincident};
/// use nyquist_geometry::mesh::Mesh;
/// let sphere = Mesh::uv_sphere(16, 8).unwrap();
/// assert!(edge_use_by_position(&sphere).values().any(|&n| n != 2)); // the seam's copies differ
/// let snapped = snap_coincident(&sphere, 1e-6);
/// assert!(edge_use_by_position(&snapped).values().all(|&n| n == 2));
/// ```
#[must_use]
pub fn snap_coincident(mesh: &Mesh, tolerance: f32) -> Mesh {
    let positions = mesh.positions();
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let extent = (hi - lo).max_element();
    let cell = tolerance.abs() * extent;
    if !(cell > 0.0 && cell.is_finite()) {
        return mesh.clone();
    }
    let cell_of = |p: Vec3| ((p - lo) / cell).floor().as_ivec3();
    let mut grid: FxHashMap<[i32; 3], Vec<u32>> =
        FxHashMap::with_capacity_and_hasher(positions.len(), Default::default());
    let mut snapped = positions.to_vec();
    for (i, &p) in positions.iter().enumerate() {
        let c = cell_of(p);
        let mut found = None;
        'search: for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let key = [c.x + dx, c.y + dy, c.z + dz];
                    for &j in grid.get(&key).map_or(&[][..], Vec::as_slice) {
                        if snapped[j as usize].distance(p) <= cell {
                            found = Some(j);
                            break 'search;
                        }
                    }
                }
            }
        }
        match found {
            Some(j) => snapped[i] = snapped[j as usize],
            None => grid.entry(c.to_array()).or_default().push(i as u32),
        }
    }
    let (_, normals, uvs, colors, indices) = mesh.clone().into_parts();
    let mut out = Mesh::new(snapped, indices).expect("positions moved within the mesh's bounds");
    // The attribute arrays were valid for the same vertex count.
    if let Some(n) = normals {
        out = out.with_normals(n).expect("unchanged normals");
    }
    if let Some(uv) = uvs {
        out = out.with_uvs(uv).expect("unchanged uvs");
    }
    if let Some(c) = colors {
        out = out.with_colors(c).expect("unchanged colors");
    }
    out
}

/// The mesh displaced by `height(uv)` along its normals (computed from the faces if it has
/// none), with normals recomputed as the module docs describe. Non-finite heights count as 0.
/// Vertices are welded by their position bits: [`snap_coincident`] first a mesh whose copies
/// only nearly coincide.
///
/// # Errors
///
/// [`MeshError::LengthMismatch`] with [`crate::mesh::Attribute::Uv`] when the mesh has no uvs
/// (`found: 0`); [`MeshError::NonFinite`] if displacement overflows a coordinate.
///
/// ```
/// use nyquist_geometry::displace::displace;
/// use nyquist_geometry::mesh::Mesh;
/// // A constant height of 0.5 on the unit sphere: radius 1.5, same normals.
/// let sphere = Mesh::uv_sphere(32, 16).unwrap();
/// let out = displace(&sphere, |_| 0.5).unwrap();
/// assert!(out.positions().iter().all(|p| (p.length() - 1.5).abs() < 1e-5));
/// assert_eq!(out.triangle_count(), sphere.triangle_count());
/// ```
pub fn displace(mesh: &Mesh, height: impl Fn(Vec2) -> f32) -> Result<Mesh, MeshError> {
    let Some(uvs) = mesh.uvs() else {
        return Err(MeshError::LengthMismatch {
            attribute: crate::mesh::Attribute::Uv,
            expected: mesh.vertex_count(),
            found: 0,
        });
    };
    let positions = mesh.positions();
    let normals = match mesh.normals() {
        Some(n) => n.to_vec(),
        None => vertex_normals(positions, mesh.indices(), NormalWeighting::Angle),
    };
    let (group_of, groups) = weld(positions);

    // Mean height and mean normal direction per group.
    let mut sum_h = vec![0.0f64; groups];
    let mut sum_n = vec![Vec3::ZERO; groups];
    let mut count = vec![0u32; groups];
    for (i, &g) in group_of.iter().enumerate() {
        let h = height(uvs[i]);
        sum_h[g as usize] += if h.is_finite() { f64::from(h) } else { 0.0 };
        sum_n[g as usize] += normals[i].normalize_or_zero();
        count[g as usize] += 1;
    }
    let mut welded_before = vec![Vec3::ZERO; groups];
    let mut welded_after = vec![Vec3::ZERO; groups];
    for (i, &g) in group_of.iter().enumerate() {
        let g = g as usize;
        welded_before[g] = positions[i];
        let h = (sum_h[g] / f64::from(count[g])) as f32;
        welded_after[g] = if h == 0.0 {
            positions[i]
        } else {
            positions[i] + sum_n[g].normalize_or_zero() * h
        };
    }
    let welded_indices: Vec<[u32; 3]> = mesh
        .indices()
        .iter()
        .map(|t| t.map(|i| group_of[i as usize]))
        .collect();
    let n_before = vertex_normals(&welded_before, &welded_indices, NormalWeighting::Angle);
    let n_after = vertex_normals(&welded_after, &welded_indices, NormalWeighting::Angle);

    let mut out_positions = Vec::with_capacity(positions.len());
    let mut out_normals = Vec::with_capacity(positions.len());
    for (i, &g) in group_of.iter().enumerate() {
        let g = g as usize;
        out_positions.push(welded_after[g]);
        let delta = n_after[g] - n_before[g];
        let n = normals[i];
        out_normals.push(if delta == Vec3::ZERO {
            n
        } else {
            (n.normalize_or_zero() + delta)
                .try_normalize()
                .unwrap_or(n_after[g])
        });
    }
    let mut out = Mesh::new(out_positions, mesh.indices().to_vec())?
        .with_normals(out_normals)?
        .with_uvs(uvs.to_vec())?;
    if let Some(c) = mesh.colors() {
        out = out.with_colors(c.to_vec())?;
    }
    Ok(out)
}

/// Edges of `mesh` keyed by their endpoints' position bits, with how many triangles use each:
/// a closed surface without cracks uses every edge exactly twice, whatever its vertex copies.
///
/// ```
/// use nyquist_geometry::displace::edge_use_by_position;
/// use nyquist_geometry::mesh::Mesh;
/// // The cube's faces have their own corner vertices, at the same positions: closed.
/// let uses = edge_use_by_position(&Mesh::cube());
/// assert!(uses.values().all(|&n| n == 2));
/// ```
pub fn edge_use_by_position(mesh: &Mesh) -> HashMap<([u32; 3], [u32; 3]), u32> {
    let key = |i: u32| {
        (mesh.positions()[i as usize] + Vec3::ZERO)
            .to_array()
            .map(f32::to_bits)
    };
    let mut uses = HashMap::new();
    for &[a, b, c] in mesh.indices() {
        for (x, y) in [(a, b), (b, c), (c, a)] {
            let (kx, ky) = (key(x), key(y));
            if kx == ky {
                continue; // a degenerate edge
            }
            *uses.entry((kx.min(ky), kx.max(ky))).or_insert(0) += 1;
        }
    }
    uses
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tessellate::{AdaptiveOptions, subdivide_adaptive};

    #[test]
    fn zero_height_keeps_positions_and_normals_bit_for_bit() {
        let sphere = Mesh::uv_sphere(24, 12).unwrap();
        let out = displace(&sphere, |_| 0.0).unwrap();
        assert_eq!(out.positions(), sphere.positions());
        assert_eq!(out.normals(), sphere.normals());
    }

    #[test]
    fn adaptive_tessellation_then_displacement_is_watertight() {
        // Strongly varying edge lengths on screen (a perspective-like projection that magnifies
        // x > 0), so neighbours are subdivided to different depths; heights that differ across
        // the seam (u = 0 vs u = 1) and around the poles.
        let sphere = snap_coincident(&Mesh::uv_sphere(12, 6).unwrap(), 1e-6);
        let project = |p: Vec3| Some(Vec2::new(p.x, p.y) * 40.0 * (2.0 + p.x).powi(3));
        let fine = subdivide_adaptive(
            sphere,
            project,
            AdaptiveOptions {
                max_edge_px: 12.0,
                max_levels: 6,
            },
        )
        .unwrap();
        let out = displace(&fine, |uv| {
            0.2 * (uv.x * 7.0).sin() * (uv.y * 5.0).cos() + 0.1 * uv.x
        })
        .unwrap();
        let uses = edge_use_by_position(&out);
        let bad: Vec<_> = uses.iter().filter(|(_, n)| **n != 2).collect();
        assert!(bad.is_empty(), "{} open or over-used edges", bad.len());
        assert!(out.normals().unwrap().iter().all(|n| n.is_normalized()));
    }

    #[test]
    fn in_view_tessellation_refines_past_the_eye_and_stays_watertight() {
        use crate::tessellate::subdivide_adaptive_in_view;
        // The plane's far half (z < 0) is "behind the eye": its corners do not project.
        let project = |p: Vec3| (p.z > -0.2).then(|| Vec2::new(p.x, p.z) * 200.0 + 200.0);
        let options = AdaptiveOptions {
            max_edge_px: 8.0,
            max_levels: 8,
        };
        let window = (Vec2::ZERO, Vec2::splat(400.0));
        let plain = subdivide_adaptive(Mesh::plane(), project, options).unwrap();
        let seen =
            subdivide_adaptive_in_view(Mesh::plane(), project, window, 16.0, options).unwrap();
        assert!(
            seen.triangle_count() > 10 * plain.triangle_count(),
            "{} vs {}",
            seen.triangle_count(),
            plain.triangle_count()
        );
        let out = displace(&seen, |uv| 0.1 * (uv.x * 40.0).sin() * (uv.y * 30.0).cos()).unwrap();
        // An open plane: interior edges twice, the four border lines once.
        let uses = edge_use_by_position(&out);
        assert!(uses.values().all(|&n| n == 1 || n == 2));
        let on_border = |k: &[u32; 3]| {
            let p = Vec3::from_array(k.map(f32::from_bits));
            p.x.abs() == 1.0 || p.z.abs() == 1.0
        };
        for ((a, b), n) in &uses {
            if *n == 1 {
                assert!(on_border(a) && on_border(b), "a crack inside the plane");
            }
        }
    }

    #[test]
    fn welded_corners_move_together() {
        // The cube's faces have separate corner vertices with different normals.
        let out = displace(&Mesh::cube(), |_| 0.5).unwrap();
        assert!(edge_use_by_position(&out).values().all(|&n| n == 2));
        let corner = out
            .positions()
            .iter()
            .find(|p| p.x > 1.0 && p.y > 1.0 && p.z > 1.0)
            .unwrap();
        assert!(corner.abs_diff_eq(Vec3::ONE * (1.0 + 0.5 / 3f32.sqrt()), 1e-6));
    }

    #[test]
    fn a_mesh_without_uvs_is_an_error() {
        let tri = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]).unwrap();
        assert!(displace(&tri, |_| 1.0).is_err());
    }
}
