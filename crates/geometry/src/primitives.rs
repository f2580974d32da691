//! Procedural primitives with exact normals and uvs: UV sphere (and the exact benchmark sphere),
//! cube, plane/grid, torus, cylinder.
//!
//! In: resolution parameters. Out: a validated [`Mesh`] with positions, unit normals and uvs,
//! triangles counter-clockwise seen from outside (from +Y for the plane), y up.
//!
//! Every vertex is computed in `f64` from its parameters and each component rounded once to `f32`,
//! so normals are the exact surface normals rounded to `f32`, and positions are the same bits on
//! every platform with a correctly rounded (or sub-ulp accurate) `sin`/`cos`. Seams (the sphere's
//! and torus's u = 1 column, the cylinder's cap rims) are separate vertices, so uvs and normals are
//! single-valued per vertex.
//!
//! Texture coordinates follow the nyquist convention (u right, v up, texel row `(1 - v) h`),
//! except [`benchmark_sphere`], which reproduces the peers' benchmark mesh bit for bit, v = 0 at
//! the north pole.

use std::f64::consts::{PI, TAU};

use nyquist_math::glam::{DVec3, Vec2, Vec3};

use crate::mesh::{Mesh, MeshError};

fn check_count(parameter: &'static str, value: u32, min: u32) -> Result<(), MeshError> {
    if value < min {
        return Err(MeshError::ParameterOutOfRange {
            parameter,
            value: f64::from(value),
            min: f64::from(min),
            max: f64::from(u32::MAX),
        });
    }
    Ok(())
}

fn check_length(parameter: &'static str, value: f32, max: f32) -> Result<(), MeshError> {
    if !(value > 0.0 && value < max) {
        return Err(MeshError::ParameterOutOfRange {
            parameter,
            value: f64::from(value),
            min: 0.0,
            max: f64::from(max),
        });
    }
    Ok(())
}

/// The vertex count of a `(a + 1) x (b + 1)` grid plus `extra`, if it fits in `u32`.
fn grid_vertex_count(a: u32, b: u32, extra: u64) -> Result<usize, MeshError> {
    let count = (u128::from(a) + 1) * (u128::from(b) + 1) + u128::from(extra);
    if count > u128::from(u32::MAX) {
        return Err(MeshError::TooManyVertices {
            count: u64::try_from(count).unwrap_or(u64::MAX),
        });
    }
    Ok(count as usize)
}

fn f32_vec(v: DVec3) -> Vec3 {
    v.as_vec3()
}

/// Which texture-coordinate convention a UV sphere uses.
#[derive(Clone, Copy)]
enum SphereV {
    /// v = r / rings: 0 at the north pole (the benchmark's).
    DownFromNorth,
    /// v = 1 - r / rings: 1 at the north pole (nyquist's v up).
    Up,
}

fn sphere(segments: u32, rings: u32, v_convention: SphereV) -> Result<Mesh, MeshError> {
    check_count("segments", segments, 3)?;
    check_count("rings", rings, 2)?;
    let count = grid_vertex_count(segments, rings, 0)?;
    let mut positions = Vec::with_capacity(count);
    let mut uvs = Vec::with_capacity(count);
    // Vertex (r, s) in f64, in exactly this order, then each component rounded once to f32.
    for r in 0..=rings {
        for s in 0..=segments {
            let v = f64::from(r) / f64::from(rings);
            let u = f64::from(s) / f64::from(segments);
            let theta = v * PI;
            let phi = u * TAU;
            let position = DVec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            );
            positions.push(f32_vec(position));
            let v_out = match v_convention {
                SphereV::DownFromNorth => v,
                SphereV::Up => 1.0 - v,
            };
            uvs.push(Vec2::new(u as f32, v_out as f32));
        }
    }
    let n_triangles = 2 * segments as usize * (rings as usize - 1);
    let mut indices = Vec::with_capacity(n_triangles);
    for r in 0..rings {
        for s in 0..segments {
            let i0 = r * (segments + 1) + s;
            let i1 = i0 + 1;
            let i2 = i0 + segments + 1;
            let i3 = i2 + 1;
            if r != rings - 1 {
                indices.push([i0, i2, i3]);
            }
            if r != 0 {
                indices.push([i0, i3, i1]);
            }
        }
    }
    // The normal is the position: the same f32 values, not renormalized.
    let normals = positions.clone();
    Mesh::new(positions, indices)?
        .with_normals(normals)?
        .with_uvs(uvs)
}

/// The benchmark sphere of the peers' `SCENES.md` section 1, bit for bit: radius 1, y up,
/// `(rings + 1) x (segments + 1)` vertices ring by ring, vertex `(r, s)` at index
/// `r (segments + 1) + s` computed in `f64` as `v = r / rings`, `u = s / segments`,
/// `theta = v pi`, `phi = u 2pi`, `position = (sin theta sin phi, cos theta, sin theta cos phi)`
/// and rounded once to `f32`; `normal = position` (the same `f32` values, not renormalized);
/// `uv = (f32(u), f32(v))`, so **v = 0 at the north pole** (texel row 0 there, without the
/// `1 - v` flip of the nyquist convention); the poles are not special-cased. Triangles, for
/// `r in 0..rings`, `s in 0..segments`: `(i0, i2, i3)` unless `r = rings - 1`, then
/// `(i0, i3, i1)` unless `r = 0`, with `i0 = r (segments + 1) + s`, `i1 = i0 + 1`,
/// `i2 = i0 + segments + 1`, `i3 = i2 + 1`: `2 segments (rings - 1)` triangles, counter-clockwise
/// from outside.
///
/// S1 is `benchmark_sphere(250, 201)`, S2 `benchmark_sphere(50, 51)`; the test
/// `tests/benchmark_sphere.rs` checks their byte sizes and CRC-32 against `SCENES.md`.
///
/// # Errors
///
/// [`MeshError::ParameterOutOfRange`] for `segments < 3` or `rings < 2`,
/// [`MeshError::TooManyVertices`] beyond `u32` indices.
///
/// ```
/// use nyquist_geometry::primitives::benchmark_sphere;
/// let s2 = benchmark_sphere(50, 51).unwrap();
/// assert_eq!((s2.vertex_count(), s2.triangle_count()), (2652, 5000));
/// assert_eq!(s2.uvs().unwrap()[0].y, 0.0); // v = 0 at the north pole
/// ```
pub fn benchmark_sphere(segments: u32, rings: u32) -> Result<Mesh, MeshError> {
    sphere(segments, rings, SphereV::DownFromNorth)
}

impl Mesh {
    /// A unit UV sphere, y up, with the vertex layout, positions, normals and triangles of
    /// [`benchmark_sphere`], but texture coordinates in the nyquist convention: `v = 1 - r / rings`
    /// (v up, 1 at the north pole). Sampled with texel row `(1 - v) h`, the texture appears exactly
    /// as on the benchmark sphere (texel row 0 at the north pole).
    ///
    /// # Errors
    ///
    /// As [`benchmark_sphere`].
    ///
    /// ```
    /// use nyquist_geometry::mesh::Mesh;
    /// let sphere = Mesh::uv_sphere(16, 8).unwrap();
    /// assert_eq!(sphere.triangle_count(), 2 * 16 * 7);
    /// assert_eq!(sphere.uvs().unwrap()[0].y, 1.0);
    /// ```
    pub fn uv_sphere(segments: u32, rings: u32) -> Result<Self, MeshError> {
        sphere(segments, rings, SphereV::Up)
    }

    /// The cube `[-1, 1]^3`: 6 faces of 4 vertices each (24 vertices, 12 triangles), face normals,
    /// uvs `[0, 1]^2` on every face, upright as seen from outside (v up the face; the side faces
    /// have v along +y).
    ///
    /// ```
    /// use nyquist_geometry::mesh::Mesh;
    /// let cube = Mesh::cube();
    /// assert_eq!((cube.vertex_count(), cube.triangle_count()), (24, 12));
    /// assert!((cube.signed_volume() - 8.0).abs() < 1e-9);
    /// ```
    #[must_use]
    pub fn cube() -> Self {
        // (normal, u axis, v axis) with u x v = normal, so (0, 1, 2) is counter-clockwise outside.
        let faces = [
            (Vec3::X, Vec3::NEG_Z, Vec3::Y),
            (Vec3::NEG_X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::X, Vec3::NEG_Z),
            (Vec3::NEG_Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
        ];
        let corners = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let mut positions = Vec::with_capacity(24);
        let mut normals = Vec::with_capacity(24);
        let mut uvs = Vec::with_capacity(24);
        let mut indices = Vec::with_capacity(12);
        for (face, (n, u_axis, v_axis)) in faces.into_iter().enumerate() {
            for uv in corners {
                positions.push(n + u_axis * (2.0 * uv.x - 1.0) + v_axis * (2.0 * uv.y - 1.0));
                normals.push(n);
                uvs.push(uv);
            }
            let base = 4 * face as u32;
            indices.push([base, base + 1, base + 2]);
            indices.push([base, base + 2, base + 3]);
        }
        Self::assemble(positions, normals, uvs, indices)
    }

    /// The square `[-1, 1]^2` in the xz plane (y = 0) facing +y, as `columns x rows` quads
    /// (2 triangles each). Vertex `(j, i)`, `j in 0..=rows`, `i in 0..=columns`, has index
    /// `j (columns + 1) + i`, `uv = (i / columns, j / rows)` and position `(2u - 1, 0, 1 - 2v)`:
    /// u along +x, v along -z (up the screen for a camera looking down -z from above).
    ///
    /// # Errors
    ///
    /// [`MeshError::ParameterOutOfRange`] for zero columns or rows,
    /// [`MeshError::TooManyVertices`] beyond `u32` indices.
    ///
    /// ```
    /// use nyquist_geometry::mesh::Mesh;
    /// let grid = Mesh::grid(4, 3).unwrap();
    /// assert_eq!((grid.vertex_count(), grid.triangle_count()), (20, 24));
    /// assert!((grid.surface_area() - 4.0).abs() < 1e-6);
    /// ```
    pub fn grid(columns: u32, rows: u32) -> Result<Self, MeshError> {
        check_count("columns", columns, 1)?;
        check_count("rows", rows, 1)?;
        let count = grid_vertex_count(columns, rows, 0)?;
        let mut positions = Vec::with_capacity(count);
        let mut uvs = Vec::with_capacity(count);
        for j in 0..=rows {
            for i in 0..=columns {
                let u = f64::from(i) / f64::from(columns);
                let v = f64::from(j) / f64::from(rows);
                positions.push(f32_vec(DVec3::new(2.0 * u - 1.0, 0.0, 1.0 - 2.0 * v)));
                uvs.push(Vec2::new(u as f32, v as f32));
            }
        }
        let stride = columns + 1;
        let mut indices = Vec::with_capacity(2 * columns as usize * rows as usize);
        for j in 0..rows {
            for i in 0..columns {
                let a = j * stride + i;
                let (b, c, d) = (a + 1, a + stride + 1, a + stride);
                indices.push([a, b, c]);
                indices.push([a, c, d]);
            }
        }
        Ok(Self::assemble(
            positions,
            vec![Vec3::Y; count],
            uvs,
            indices,
        ))
    }

    /// The plane: [`Mesh::grid`]`(1, 1)`, two triangles.
    #[must_use]
    pub fn plane() -> Self {
        Self::grid(1, 1).expect("a 1 x 1 grid is valid")
    }

    /// A torus around the y axis: tube centre circle of radius `major_radius` in the xz plane,
    /// tube radius `minor_radius`. Vertex `(i, j)` (index `i (minor_segments + 1) + j`) has
    /// `phi = 2 pi i / major_segments` around y, `theta = 2 pi j / minor_segments` around the
    /// tube, `d = (sin phi, 0, cos phi)`, position `d (R + r cos theta) + y r sin theta`, normal
    /// `d cos theta + y sin theta`, `uv = (i / major_segments, j / minor_segments)`.
    ///
    /// # Errors
    ///
    /// [`MeshError::ParameterOutOfRange`] for fewer than 3 segments either way, or unless
    /// `0 < minor_radius < major_radius` (finite); [`MeshError::TooManyVertices`].
    ///
    /// ```
    /// use nyquist_geometry::mesh::Mesh;
    /// let torus = Mesh::torus(64, 32, 1.0, 0.25).unwrap();
    /// let exact = 2.0 * std::f64::consts::PI.powi(2) * 1.0 * 0.25f64.powi(2);
    /// assert!((torus.signed_volume() - exact).abs() / exact < 0.01);
    /// ```
    pub fn torus(
        major_segments: u32,
        minor_segments: u32,
        major_radius: f32,
        minor_radius: f32,
    ) -> Result<Self, MeshError> {
        check_count("major_segments", major_segments, 3)?;
        check_count("minor_segments", minor_segments, 3)?;
        check_length("major_radius", major_radius, f32::MAX)?;
        check_length("minor_radius", minor_radius, major_radius)?;
        let count = grid_vertex_count(major_segments, minor_segments, 0)?;
        let (big_r, small_r) = (f64::from(major_radius), f64::from(minor_radius));
        let mut positions = Vec::with_capacity(count);
        let mut normals = Vec::with_capacity(count);
        let mut uvs = Vec::with_capacity(count);
        for i in 0..=major_segments {
            for j in 0..=minor_segments {
                let u = f64::from(i) / f64::from(major_segments);
                let v = f64::from(j) / f64::from(minor_segments);
                let (phi, theta) = (u * TAU, v * TAU);
                let d = DVec3::new(phi.sin(), 0.0, phi.cos());
                let normal = d * theta.cos() + DVec3::Y * theta.sin();
                positions.push(f32_vec(d * big_r + normal * small_r));
                normals.push(f32_vec(normal));
                uvs.push(Vec2::new(u as f32, v as f32));
            }
        }
        let stride = minor_segments + 1;
        let mut indices = Vec::with_capacity(2 * major_segments as usize * minor_segments as usize);
        for i in 0..major_segments {
            for j in 0..minor_segments {
                let a = i * stride + j;
                let (b, c, d) = (a + stride, a + stride + 1, a + 1);
                indices.push([a, b, c]);
                indices.push([a, c, d]);
            }
        }
        Ok(Self::assemble(positions, normals, uvs, indices))
    }

    /// A closed cylinder around the y axis from `y = -height / 2` to `height / 2`. The side has
    /// `2 (segments + 1)` vertices, `phi = 2 pi s / segments`, position
    /// `(r sin phi, y, r cos phi)`, normal `(sin phi, 0, cos phi)`, `uv = (s / segments, v)` with
    /// v = 0 at the bottom. Each cap has a centre vertex and its own rim of `segments + 1`
    /// vertices with normal +-y and planar uvs (u along +x; v along -z on the top cap, +z on the
    /// bottom one, so both read upright from outside).
    ///
    /// # Errors
    ///
    /// [`MeshError::ParameterOutOfRange`] for `segments < 3` or a radius or height that is not
    /// positive and finite; [`MeshError::TooManyVertices`].
    ///
    /// ```
    /// use nyquist_geometry::mesh::Mesh;
    /// let cylinder = Mesh::cylinder(256, 1.0, 2.0).unwrap();
    /// let exact = std::f64::consts::PI * 2.0;
    /// assert!((cylinder.signed_volume() - exact).abs() / exact < 1e-3);
    /// ```
    pub fn cylinder(segments: u32, radius: f32, height: f32) -> Result<Self, MeshError> {
        check_count("segments", segments, 3)?;
        check_length("radius", radius, f32::INFINITY)?;
        check_length("height", height, f32::INFINITY)?;
        let count = grid_vertex_count(segments, 1, 2 * (u64::from(segments) + 1) + 2)?;
        let (r, half) = (f64::from(radius), f64::from(height) / 2.0);
        let mut positions = Vec::with_capacity(count);
        let mut normals = Vec::with_capacity(count);
        let mut uvs = Vec::with_capacity(count);
        let direction = |s: u32| {
            let phi = f64::from(s) / f64::from(segments) * TAU;
            DVec3::new(phi.sin(), 0.0, phi.cos())
        };
        // The side: bottom ring, then top ring.
        for (ring, y) in [(0.0f32, -half), (1.0, half)] {
            for s in 0..=segments {
                let d = direction(s);
                positions.push(f32_vec(d * r + DVec3::Y * y));
                normals.push(f32_vec(d));
                uvs.push(Vec2::new((f64::from(s) / f64::from(segments)) as f32, ring));
            }
        }
        let stride = segments + 1;
        let mut indices = Vec::with_capacity(4 * segments as usize);
        for s in 0..segments {
            let (a, b) = (s, s + 1);
            let (c, d) = (b + stride, a + stride);
            indices.push([a, b, c]);
            indices.push([a, c, d]);
        }
        // The caps: centre, then rim, each with its own normal and planar uvs.
        for (normal, y, v_sign) in [(Vec3::Y, half, -1.0), (Vec3::NEG_Y, -half, 1.0)] {
            let centre = positions.len() as u32;
            positions.push(f32_vec(DVec3::Y * y));
            normals.push(normal);
            uvs.push(Vec2::splat(0.5));
            for s in 0..=segments {
                let d = direction(s);
                positions.push(f32_vec(d * r + DVec3::Y * y));
                normals.push(normal);
                uvs.push(Vec2::new(
                    (0.5 + 0.5 * d.x) as f32,
                    (0.5 + v_sign * 0.5 * d.z) as f32,
                ));
            }
            for s in 0..segments {
                let (rim_s, rim_next) = (centre + 1 + s, centre + 2 + s);
                if normal.y > 0.0 {
                    indices.push([centre, rim_s, rim_next]);
                } else {
                    indices.push([centre, rim_next, rim_s]);
                }
            }
        }
        Ok(Self::assemble(positions, normals, uvs, indices))
    }

    /// Builds a primitive whose arrays are valid by construction.
    fn assemble(
        positions: Vec<Vec3>,
        normals: Vec<Vec3>,
        uvs: Vec<Vec2>,
        indices: Vec<[u32; 3]>,
    ) -> Self {
        Self::new(positions, indices)
            .and_then(|mesh| mesh.with_normals(normals))
            .and_then(|mesh| mesh.with_uvs(uvs))
            .expect("procedural primitives are valid by construction")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normals::{NormalWeighting, vertex_normals};

    /// Every vertex normal is unit length and on the outer side of every incident face.
    fn check_normals_agree_with_faces(mesh: &Mesh) {
        let normals = mesh.normals().unwrap();
        for n in normals {
            assert!((n.length() - 1.0).abs() < 1e-6, "{n}");
        }
        for (t, tri) in mesh.indices().iter().enumerate() {
            let [a, b, c] = mesh.triangle(t);
            let face = (b - a).cross(c - a);
            if face.length() < 1e-12 {
                continue; // the sphere's pole triangles can be tiny
            }
            for &i in tri {
                assert!(
                    face.dot(normals[i as usize]) > 0.0,
                    "triangle {t} faces inwards at vertex {i}"
                );
            }
        }
    }

    #[test]
    fn every_primitive_is_outward_and_unit() {
        let meshes = [
            Mesh::uv_sphere(24, 12).unwrap(),
            benchmark_sphere(24, 12).unwrap(),
            Mesh::cube(),
            Mesh::grid(5, 7).unwrap(),
            Mesh::torus(24, 12, 1.0, 0.3).unwrap(),
            Mesh::cylinder(24, 0.5, 3.0).unwrap(),
        ];
        for mesh in &meshes {
            check_normals_agree_with_faces(mesh);
            assert!(
                mesh.uvs()
                    .unwrap()
                    .iter()
                    .all(|uv| uv.cmpge(Vec2::ZERO).all() && uv.cmple(Vec2::ONE).all())
            );
            assert_eq!(mesh.degenerate_triangle_count(), 0);
        }
    }

    /// The error of an inscribed polyhedron is second order in the edge length: doubling the
    /// resolution divides it by about 4 (and it is positive: the mesh is inside the surface).
    fn assert_second_order(name: &str, coarse: f64, fine: f64, exact: f64) {
        let (e_coarse, e_fine) = (exact - coarse, exact - fine);
        let ratio = e_coarse / e_fine;
        assert!(
            e_fine > 0.0 && (3.5..4.5).contains(&ratio),
            "{name}: errors {e_coarse} then {e_fine}"
        );
    }

    #[test]
    fn volumes_and_areas_converge_to_the_analytic_values() {
        let pi = std::f64::consts::PI;
        let (s1, s2) = (
            Mesh::uv_sphere(64, 32).unwrap(),
            Mesh::uv_sphere(128, 64).unwrap(),
        );
        assert_second_order(
            "sphere volume",
            s1.signed_volume(),
            s2.signed_volume(),
            4.0 / 3.0 * pi,
        );
        assert_second_order(
            "sphere area",
            s1.surface_area(),
            s2.surface_area(),
            4.0 * pi,
        );
        let (t1, t2) = (
            Mesh::torus(64, 32, 2.0, 0.5).unwrap(),
            Mesh::torus(128, 64, 2.0, 0.5).unwrap(),
        );
        assert_second_order(
            "torus volume",
            t1.signed_volume(),
            t2.signed_volume(),
            2.0 * pi * pi * 2.0 * 0.25,
        );
        assert_second_order(
            "torus area",
            t1.surface_area(),
            t2.surface_area(),
            4.0 * pi * pi * 2.0 * 0.5,
        );
        let (c1, c2) = (
            Mesh::cylinder(64, 0.5, 3.0).unwrap(),
            Mesh::cylinder(128, 0.5, 3.0).unwrap(),
        );
        let area = 2.0 * pi * 0.5 * 3.0 + 2.0 * pi * 0.25;
        assert_second_order("cylinder area", c1.surface_area(), c2.surface_area(), area);
        assert_second_order(
            "cylinder volume",
            c1.signed_volume(),
            c2.signed_volume(),
            pi * 0.25 * 3.0,
        );
        assert!((Mesh::cube().surface_area() - 24.0).abs() < 1e-9);
    }

    #[test]
    fn exact_normals_match_the_face_normals_on_flat_primitives() {
        for mesh in [Mesh::cube(), Mesh::grid(3, 2).unwrap(), Mesh::plane()] {
            let computed = vertex_normals(mesh.positions(), mesh.indices(), NormalWeighting::Area);
            for (c, e) in computed.iter().zip(mesh.normals().unwrap()) {
                assert!(c.abs_diff_eq(*e, 1e-6));
            }
        }
    }

    #[test]
    fn normals_are_the_analytic_surface_normals() {
        // Torus: the normal points from the tube's centre circle to the vertex, at distance r.
        let (big_r, r) = (1.5f32, 0.4f32);
        let torus = Mesh::torus(40, 24, big_r, r).unwrap();
        for (p, n) in torus.positions().iter().zip(torus.normals().unwrap()) {
            let centre = Vec3::new(p.x, 0.0, p.z).normalize() * big_r;
            assert!((*p - centre).abs_diff_eq(*n * r, 1e-6), "{p} {n}");
        }
        // Cylinder: radial on the side, +-y on the caps.
        let cylinder = Mesh::cylinder(30, 0.7, 2.0).unwrap();
        for (p, n) in cylinder.positions().iter().zip(cylinder.normals().unwrap()) {
            let on_cap = n.y != 0.0;
            if on_cap {
                assert_eq!(n.y.signum(), p.y.signum());
            } else {
                assert!(
                    (Vec3::new(p.x, 0.0, p.z) / 0.7).abs_diff_eq(*n, 1e-6),
                    "{p} {n}"
                );
            }
        }
        // Sphere: the normal is the position, on the unit sphere.
        let sphere = Mesh::uv_sphere(20, 10).unwrap();
        assert_eq!(sphere.normals().unwrap(), sphere.positions());
        assert!(
            sphere
                .positions()
                .iter()
                .all(|p| (p.length() - 1.0).abs() < 1e-6)
        );
    }

    #[test]
    fn parameters_out_of_range_are_rejected() {
        assert!(matches!(
            Mesh::uv_sphere(2, 8),
            Err(MeshError::ParameterOutOfRange {
                parameter: "segments",
                ..
            })
        ));
        assert!(matches!(
            benchmark_sphere(8, 1),
            Err(MeshError::ParameterOutOfRange {
                parameter: "rings",
                ..
            })
        ));
        assert!(matches!(
            Mesh::uv_sphere(u32::MAX, u32::MAX),
            Err(MeshError::TooManyVertices { .. })
        ));
        assert!(matches!(
            Mesh::grid(0, 1),
            Err(MeshError::ParameterOutOfRange { .. })
        ));
        assert!(matches!(
            Mesh::torus(8, 8, 1.0, 1.5),
            Err(MeshError::ParameterOutOfRange {
                parameter: "minor_radius",
                ..
            })
        ));
        assert!(matches!(
            Mesh::torus(8, 8, f32::NAN, 0.5),
            Err(MeshError::ParameterOutOfRange { .. })
        ));
        assert!(matches!(
            Mesh::cylinder(8, 1.0, f32::INFINITY),
            Err(MeshError::ParameterOutOfRange {
                parameter: "height",
                ..
            })
        ));
    }

    #[test]
    fn sphere_tangents_follow_u_with_the_expected_handedness() {
        // Away from the poles, t is d position / d phi = (cos phi, 0, -sin phi); with v up the
        // bitangent n x t points north (w = +1), on the benchmark sphere (v down) w = -1. Seam
        // vertices see the faces on one side only, so their tangent is that of the chord, half a
        // segment angle off; they are checked with that tolerance.
        for (mesh, handedness) in [
            (Mesh::uv_sphere(32, 16).unwrap(), 1.0),
            (benchmark_sphere(32, 16).unwrap(), -1.0),
        ] {
            let tangents = mesh.tangents().unwrap();
            for (k, t) in tangents.iter().enumerate() {
                let (r, s) = (k / 33, k % 33);
                if r == 0 || r == 16 {
                    continue;
                }
                let phi = s as f32 / 32.0 * std::f32::consts::TAU;
                let expected = Vec3::new(phi.cos(), 0.0, -phi.sin());
                let seam = s == 0 || s == 32;
                let tolerance = if seam {
                    std::f32::consts::PI / 32.0 + 0.01
                } else {
                    0.01
                };
                assert!(
                    t.truncate().angle_between(expected) < tolerance,
                    "vertex {k}: {t}"
                );
                assert_eq!(t.w, handedness, "vertex {k}");
            }
        }
    }
}
