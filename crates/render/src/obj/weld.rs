//! Computed normals welded by the OBJ file's position index, within a crease angle.
//!
//! tobj's single-index meshes have one vertex per `(v, vt, vn)` triple of a mesh and forget
//! which `v` line each came from, so a normal computed per mesh vertex shows a seam wherever
//! the file splits a position (a uv seam, an `o` / `g` / `usemtl` boundary). This module reads
//! the faces again, as tobj reads them, to recover the position index of every vertex; then
//! every corner of a mesh without normals gets the angle-weighted normal of the faces of the
//! whole file that use the same `v` line, lie within the crease angle of its own face and are
//! in its smoothing group ([`nyquist_geometry::normals::crease_normals`]). A vertex whose
//! corners get different normals (a crease runs through it) is split into one vertex per
//! normal; the triangles stay.

use nyquist_geometry::normals::{FaceTerms, SmoothingGroup, crease_normals};
use nyquist_math::glam::{Vec2, Vec3};
use std::collections::HashMap;

/// A face corner as the file names it: zero-based `v`, `vt`, `vn` (`None` where absent).
type Corner = (u32, Option<u32>, Option<u32>);

/// One mesh as tobj builds it from the file: its triangles' corners and smoothing groups.
#[derive(Debug, Default)]
pub(super) struct ScannedMesh {
    corners: Vec<[Corner; 3]>,
    groups: Vec<SmoothingGroup>,
}

/// The faces of an OBJ file, split into meshes as tobj 4.0 splits them (`single_index`,
/// `triangulate`): a new mesh at every `o` / `g` and at every `usemtl` that changes the material,
/// once the current one has faces; quads and polygons fanned from their first corner; meshes
/// without triangles left out.
#[derive(Debug, Default)]
pub(super) struct Scan {
    meshes: Vec<ScannedMesh>,
    /// The number of `v` lines.
    positions: usize,
    /// Whether the file has `s` lines (smoothing groups).
    has_groups: bool,
}

/// Reads the faces of `text` (already checked by the loader's line pass). `mtl_names` are the
/// material names of each `mtllib` line's file, in the order of those lines: tobj numbers
/// materials as it loads them, and `usemtl` compares those numbers.
pub(super) fn scan(text: &str, mtl_names: &[Vec<String>]) -> Scan {
    let mut out = Scan::default();
    let (mut vt_count, mut vn_count) = (0i64, 0i64);
    let mut mat_map: HashMap<&str, usize> = HashMap::new();
    let (mut loaded, mut libs) = (0usize, mtl_names.iter());
    let mut material: Option<usize> = None;
    let mut group = SmoothingGroup::Smooth;
    let mut labels: HashMap<String, u32> = HashMap::new();
    let mut current = ScannedMesh::default();
    // tobj's test for "the current mesh has faces" also counts points and lines.
    let mut has_faces = false;
    let pop = |current: &mut ScannedMesh, out: &mut Scan| {
        let mesh = std::mem::take(current);
        if !mesh.corners.is_empty() {
            out.meshes.push(mesh);
        }
    };
    for raw in text.lines() {
        let mut words = raw.split_whitespace();
        match words.next() {
            Some("v") => out.positions += 1,
            Some("vt") => vt_count += 1,
            Some("vn") => vn_count += 1,
            Some("f" | "l") => {
                let counts = [out.positions as i64, vt_count, vn_count];
                let corners: Vec<Corner> = words
                    .map(|w| {
                        let mut ix = [None; 3];
                        for (slot, part) in w.split('/').take(3).enumerate() {
                            if let Ok(x) = part.parse::<i64>() {
                                let i = if x < 0 { counts[slot] + x } else { x - 1 };
                                ix[slot] = u32::try_from(i).ok();
                            }
                        }
                        (ix[0].unwrap_or(0), ix[1], ix[2])
                    })
                    .collect();
                has_faces = true;
                for k in 1..corners.len().saturating_sub(1) {
                    current
                        .corners
                        .push([corners[0], corners[k], corners[k + 1]]);
                    current.groups.push(group);
                }
            }
            Some("s") => {
                let label = words.next().unwrap_or("off").to_ascii_lowercase();
                let label = label.parse::<i64>().map_or(label, |n| n.to_string());
                out.has_groups = true;
                group = if label == "off" || label == "0" {
                    SmoothingGroup::Faceted
                } else {
                    let next = labels.len() as u32;
                    SmoothingGroup::Group(*labels.entry(label).or_insert(next))
                };
            }
            Some("o" | "g") if has_faces => {
                pop(&mut current, &mut out);
                has_faces = false;
            }
            Some("mtllib") => {
                if let Some(names) = libs.next() {
                    for (i, name) in names.iter().enumerate() {
                        mat_map.insert(name, loaded + i);
                    }
                    loaded += names.len();
                }
            }
            Some("usemtl") => {
                let name = raw.split_once(' ').map_or("", |(_, n)| n.trim());
                if !name.is_empty() {
                    let new = mat_map.get(name).copied();
                    if new != material && has_faces {
                        pop(&mut current, &mut out);
                        has_faces = false;
                    }
                    material = new;
                }
            }
            _ => {}
        }
    }
    pop(&mut current, &mut out);
    out
}

/// A mesh's vertices and triangles as the loader built them from tobj, and what welding
/// gives it back.
pub(super) struct MeshData {
    /// Positions per vertex.
    pub positions: Vec<Vec3>,
    /// Texture coordinates per vertex, if every vertex has one.
    pub uvs: Option<Vec<Vec2>>,
    /// Vertex colors, if the file has them.
    pub colors: Option<Vec<Vec3>>,
    /// The file's normals, if every vertex has one; `None`: computed here.
    pub normals: Option<Vec<Vec3>>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
}

/// Gives every mesh of `meshes` without normals its welded normals (see the module docs),
/// splitting vertices where a crease runs through them. `meshes` are tobj's meshes of the file
/// in order, without the empty ones; `scan` the same file read by [`scan`].
///
/// Returns `false`, and changes nothing, if the two readings of the file disagree (they read
/// the same text by the same rules, so this is a defect to report, not a case to handle).
pub(super) fn weld(meshes: &mut [MeshData], scan: &Scan, cos_crease: f32) -> bool {
    if meshes.len() != scan.meshes.len() {
        return false;
    }
    // tobj numbers a mesh's vertices by the first use of each (v, vt, vn) triple.
    let mut v_index: Vec<Vec<u32>> = Vec::with_capacity(meshes.len());
    for (m, s) in meshes.iter().zip(&scan.meshes) {
        if m.indices.len() != s.corners.len() {
            return false;
        }
        let mut seen: HashMap<Corner, u32> = HashMap::new();
        let mut of_vertex = Vec::with_capacity(m.positions.len());
        for (tri, corners) in m.indices.iter().zip(&s.corners) {
            for (&i, &c) in tri.iter().zip(corners) {
                let next = seen.len() as u32;
                if *seen.entry(c).or_insert(next) != i {
                    return false;
                }
                if i == next {
                    of_vertex.push(c.0);
                }
            }
        }
        if of_vertex.len() != m.positions.len() {
            return false;
        }
        v_index.push(of_vertex);
    }
    // The file's positions, by `v` line, and every face of the file in file order.
    let mut positions = vec![Vec3::ZERO; scan.positions];
    let mut faces = Vec::new();
    let mut groups = Vec::new();
    for ((m, s), vi) in meshes.iter().zip(&scan.meshes).zip(&v_index) {
        for (i, &p) in vi.iter().enumerate() {
            let Some(slot) = positions.get_mut(p as usize) else {
                return false;
            };
            *slot = m.positions[i];
        }
        faces.extend(m.indices.iter().map(|t| t.map(|i| vi[i as usize])));
        groups.extend_from_slice(&s.groups);
    }
    let groups = scan.has_groups.then_some(&groups[..]);
    let corner_normals = crease_normals(&positions, &faces, groups, cos_crease);
    let mut first_face = 0;
    for m in meshes.iter_mut() {
        let count = m.indices.len();
        let normals = &corner_normals[first_face..first_face + count];
        first_face += count;
        if m.normals.is_none() {
            split_by_normal(m, normals);
        }
    }
    true
}

/// Sets the normals of `m` from its corners' `normals`, splitting each vertex whose corners
/// differ into one vertex per distinct normal (in order of first use). The corners of
/// zero-area faces, which cover no pixel, take another corner's normal of their vertex.
fn split_by_normal(m: &mut MeshData, normals: &[[Vec3; 3]]) {
    let proper: Vec<bool> = m
        .indices
        .iter()
        .map(|t| FaceTerms::of(t.map(|i| m.positions[i as usize])).is_some())
        .collect();
    let mut of_vertex: Vec<Option<Vec3>> = vec![None; m.positions.len()];
    for ((tri, corners), _) in m
        .indices
        .iter()
        .zip(normals)
        .zip(&proper)
        .filter(|(_, p)| **p)
    {
        for (&i, &n) in tri.iter().zip(corners) {
            of_vertex[i as usize].get_or_insert(n);
        }
    }
    let corner = |f: usize, k: usize| {
        if proper[f] {
            normals[f][k]
        } else {
            of_vertex[m.indices[f][k] as usize].unwrap_or(normals[f][k])
        }
    };
    let bits = |n: Vec3| n.to_array().map(f32::to_bits);
    let needs_split = (0..m.indices.len()).any(|f| {
        (0..3).any(|k| {
            let i = m.indices[f][k] as usize;
            of_vertex[i].is_some_and(|n| bits(n) != bits(corner(f, k)))
        })
    });
    if !needs_split {
        let mut normals: Vec<Vec3> = of_vertex.iter().map(|n| n.unwrap_or_default()).collect();
        // Vertices only on zero-area faces: their corners' weld.
        for (f, tri) in m.indices.iter().enumerate() {
            for (k, &i) in tri.iter().enumerate() {
                if of_vertex[i as usize].is_none() {
                    normals[i as usize] = corner(f, k);
                }
            }
        }
        m.normals = Some(normals);
        return;
    }
    let mut new_index: HashMap<(u32, [u32; 3]), u32> = HashMap::new();
    let mut source: Vec<u32> = Vec::new();
    let mut new_normals: Vec<Vec3> = Vec::new();
    let mut indices = Vec::with_capacity(m.indices.len());
    for f in 0..m.indices.len() {
        let mut tri = [0u32; 3];
        for (k, slot) in tri.iter_mut().enumerate() {
            let (i, n) = (m.indices[f][k], corner(f, k));
            *slot = *new_index.entry((i, bits(n))).or_insert_with(|| {
                source.push(i);
                new_normals.push(n);
                (source.len() - 1) as u32
            });
        }
        indices.push(tri);
    }
    m.positions = pick(&m.positions, &source);
    m.colors = m.colors.as_deref().map(|c| pick(c, &source));
    m.uvs = m.uvs.as_deref().map(|uv| pick(uv, &source));
    m.normals = Some(new_normals);
    m.indices = indices;
}

/// `values` at each index of `source`.
fn pick<T: Copy>(values: &[T], source: &[u32]) -> Vec<T> {
    source.iter().map(|&i| values[i as usize]).collect()
}
