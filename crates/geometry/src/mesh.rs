//! An indexed triangle mesh whose invariants hold by construction.
//!
//! In: vertex arrays (positions, and optionally normals, uvs, colors) and triangles as index
//! triples. Out: a [`Mesh`], or a [`MeshError`] saying exactly what is wrong and where.
//!
//! Invariants of every `Mesh`: all attribute arrays have one entry per position; every index is
//! below the vertex count; every value is finite; the vertex count fits in `u32`. Zero-area
//! triangles are allowed (they are legal input and the rasterizer covers nothing with them); use
//! [`Mesh::degenerate_triangle_count`] to find them.

use nyquist_math::glam::{Vec2, Vec3};
use thiserror::Error;

use crate::normals::{NormalWeighting, vertex_normals};
use crate::tangent::vertex_tangents;

/// A per-vertex array of a mesh, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Attribute {
    /// Vertex positions.
    Position,
    /// Vertex normals.
    Normal,
    /// Texture coordinates.
    Uv,
    /// Vertex colors.
    Color,
}

impl core::fmt::Display for Attribute {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Position => "position",
            Self::Normal => "normal",
            Self::Uv => "uv",
            Self::Color => "color",
        })
    }
}

/// Why a mesh, or a primitive's parameters, was rejected.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MeshError {
    /// A triangle refers to a vertex that does not exist.
    #[error(
        "triangle {triangle} corner {corner} has index {index}, but there are only {vertex_count} vertices"
    )]
    IndexOutOfRange {
        /// The triangle's position in the index list.
        triangle: usize,
        /// Which of its corners (0, 1 or 2).
        corner: usize,
        /// The offending index.
        index: u32,
        /// The number of vertices.
        vertex_count: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("{attribute} of vertex {vertex} is not finite")]
    NonFinite {
        /// Which array.
        attribute: Attribute,
        /// Which vertex.
        vertex: usize,
    },
    /// An attribute array does not have one entry per position.
    #[error("{attribute} array has {found} entries, expected one per vertex ({expected})")]
    LengthMismatch {
        /// Which array.
        attribute: Attribute,
        /// The number of positions.
        expected: usize,
        /// The array's length.
        found: usize,
    },
    /// More vertices than a `u32` index can address.
    #[error("{count} vertices do not fit in u32 indices")]
    TooManyVertices {
        /// The vertex count that was asked for.
        count: u64,
    },
    /// A procedural primitive or tessellation parameter is out of its range.
    #[error("{parameter} = {value} is out of range (allowed {min}..={max})")]
    ParameterOutOfRange {
        /// The parameter's name.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// The smallest allowed value.
        min: f64,
        /// The largest allowed value.
        max: f64,
    },
}

/// An indexed triangle mesh: positions, optional normals, uvs and colors, and triangles.
///
/// Triangles are counter-clockwise seen from the front (outside), the convention of the procedural
/// primitives and of OBJ files.
///
/// ```
/// use nyquist_geometry::mesh::{Mesh, MeshError};
/// use nyquist_math::glam::Vec3;
/// let mesh = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]).unwrap();
/// assert_eq!(mesh.triangle_count(), 1);
/// let bad = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 3]]);
/// assert!(matches!(bad, Err(MeshError::IndexOutOfRange { triangle: 0, corner: 2, index: 3, .. })));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
    colors: Option<Vec<Vec3>>,
    indices: Vec<[u32; 3]>,
}

fn check_finite<T: Copy>(
    values: &[T],
    attribute: Attribute,
    is_finite: impl Fn(T) -> bool,
) -> Result<(), MeshError> {
    match values.iter().position(|&v| !is_finite(v)) {
        Some(vertex) => Err(MeshError::NonFinite { attribute, vertex }),
        None => Ok(()),
    }
}

impl Mesh {
    /// A mesh from positions and triangles, validated: every index in range, every position finite,
    /// at most `u32::MAX` vertices.
    ///
    /// # Errors
    ///
    /// [`MeshError::TooManyVertices`], [`MeshError::NonFinite`] (the first bad vertex) or
    /// [`MeshError::IndexOutOfRange`] (the first bad corner).
    pub fn new(positions: Vec<Vec3>, indices: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let vertex_count = positions.len();
        if u32::try_from(vertex_count).is_err() {
            return Err(MeshError::TooManyVertices {
                count: vertex_count as u64,
            });
        }
        check_finite(&positions, Attribute::Position, Vec3::is_finite)?;
        for (triangle, tri) in indices.iter().enumerate() {
            for (corner, &index) in tri.iter().enumerate() {
                if index as usize >= vertex_count {
                    return Err(MeshError::IndexOutOfRange {
                        triangle,
                        corner,
                        index,
                        vertex_count,
                    });
                }
            }
        }
        Ok(Self {
            positions,
            normals: None,
            uvs: None,
            colors: None,
            indices,
        })
    }

    fn check_attribute<T: Copy>(
        &self,
        values: &[T],
        attribute: Attribute,
        is_finite: impl Fn(T) -> bool,
    ) -> Result<(), MeshError> {
        if values.len() != self.positions.len() {
            return Err(MeshError::LengthMismatch {
                attribute,
                expected: self.positions.len(),
                found: values.len(),
            });
        }
        check_finite(values, attribute, is_finite)
    }

    /// With these vertex normals (one per vertex, finite; they need not be unit length).
    ///
    /// # Errors
    ///
    /// [`MeshError::LengthMismatch`] or [`MeshError::NonFinite`].
    pub fn with_normals(mut self, normals: Vec<Vec3>) -> Result<Self, MeshError> {
        self.check_attribute(&normals, Attribute::Normal, Vec3::is_finite)?;
        self.normals = Some(normals);
        Ok(self)
    }

    /// With these texture coordinates (one per vertex, finite; u right, v up).
    ///
    /// # Errors
    ///
    /// [`MeshError::LengthMismatch`] or [`MeshError::NonFinite`].
    pub fn with_uvs(mut self, uvs: Vec<Vec2>) -> Result<Self, MeshError> {
        self.check_attribute(&uvs, Attribute::Uv, Vec2::is_finite)?;
        self.uvs = Some(uvs);
        Ok(self)
    }

    /// With these vertex colors (one per vertex, finite, linear RGB).
    ///
    /// # Errors
    ///
    /// [`MeshError::LengthMismatch`] or [`MeshError::NonFinite`].
    pub fn with_colors(mut self, colors: Vec<Vec3>) -> Result<Self, MeshError> {
        self.check_attribute(&colors, Attribute::Color, Vec3::is_finite)?;
        self.colors = Some(colors);
        Ok(self)
    }

    /// The same mesh with normals computed from its faces (see [`vertex_normals`]), replacing any
    /// it had.
    #[must_use]
    pub fn with_computed_normals(mut self, weighting: NormalWeighting) -> Self {
        self.normals = Some(vertex_normals(&self.positions, &self.indices, weighting));
        self
    }

    /// Per-vertex tangents `(t, handedness)` from positions, normals and uvs (see
    /// [`vertex_tangents`]); `None` without normals or uvs.
    #[must_use]
    pub fn tangents(&self) -> Option<Vec<nyquist_math::glam::Vec4>> {
        Some(vertex_tangents(
            &self.positions,
            self.normals.as_deref()?,
            self.uvs.as_deref()?,
            &self.indices,
        ))
    }

    /// Per-vertex `[dP/du, dP/dv]`, the unnormalized tangent frame (see
    /// [`crate::tangent::vertex_uv_derivatives`]); `None` without uvs. Normals are computed from
    /// the faces (angle-weighted) when the mesh has none.
    #[must_use]
    pub fn uv_derivatives(&self) -> Option<Vec<[Vec3; 2]>> {
        let uvs = self.uvs.as_deref()?;
        let computed;
        let normals = match self.normals.as_deref() {
            Some(n) => n,
            None => {
                computed = vertex_normals(&self.positions, &self.indices, NormalWeighting::Angle);
                &computed[..]
            }
        };
        Some(crate::tangent::vertex_uv_derivatives(
            &self.positions,
            normals,
            uvs,
            &self.indices,
        ))
    }

    /// Vertex positions.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Vertex normals, if any.
    #[must_use]
    pub fn normals(&self) -> Option<&[Vec3]> {
        self.normals.as_deref()
    }

    /// Texture coordinates, if any.
    #[must_use]
    pub fn uvs(&self) -> Option<&[Vec2]> {
        self.uvs.as_deref()
    }

    /// Vertex colors, if any.
    #[must_use]
    pub fn colors(&self) -> Option<&[Vec3]> {
        self.colors.as_deref()
    }

    /// Triangles as index triples.
    #[must_use]
    pub fn indices(&self) -> &[[u32; 3]] {
        &self.indices
    }

    /// The number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// The three positions of triangle `i`.
    ///
    /// # Panics
    ///
    /// When `i >= triangle_count()`.
    #[must_use]
    pub fn triangle(&self, i: usize) -> [Vec3; 3] {
        self.indices[i].map(|k| self.positions[k as usize])
    }

    /// The number of triangles with exactly zero area (repeated indices, coincident or collinear
    /// positions in `f32`).
    #[must_use]
    pub fn degenerate_triangle_count(&self) -> usize {
        (0..self.triangle_count())
            .filter(|&i| {
                let [a, b, c] = self.triangle(i);
                (b - a).cross(c - a) == Vec3::ZERO
            })
            .count()
    }

    /// The total surface area.
    #[must_use]
    pub fn surface_area(&self) -> f64 {
        (0..self.triangle_count())
            .map(|i| {
                let [a, b, c] = self.triangle(i).map(Vec3::as_dvec3);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }

    /// The signed enclosed volume by the divergence theorem (`sum a . (b x c) / 6`): positive for a
    /// closed mesh whose triangles are counter-clockwise seen from outside.
    #[must_use]
    pub fn signed_volume(&self) -> f64 {
        (0..self.triangle_count())
            .map(|i| {
                let [a, b, c] = self.triangle(i).map(Vec3::as_dvec3);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Takes the mesh apart: `(positions, normals, uvs, colors, indices)`.
    #[must_use]
    #[allow(clippy::type_complexity)]
    pub fn into_parts(
        self,
    ) -> (
        Vec<Vec3>,
        Option<Vec<Vec3>>,
        Option<Vec<Vec2>>,
        Option<Vec<Vec3>>,
        Vec<[u32; 3]>,
    ) {
        (
            self.positions,
            self.normals,
            self.uvs,
            self.colors,
            self.indices,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> Mesh {
        Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]).unwrap()
    }

    #[test]
    fn rejects_non_finite_positions_with_the_vertex() {
        let err = Mesh::new(vec![Vec3::ZERO, Vec3::new(0.0, f32::NAN, 0.0)], vec![]).unwrap_err();
        assert_eq!(
            err,
            MeshError::NonFinite {
                attribute: Attribute::Position,
                vertex: 1
            }
        );
        assert_eq!(err.to_string(), "position of vertex 1 is not finite");
    }

    #[test]
    fn rejects_bad_attributes() {
        assert_eq!(
            tri().with_uvs(vec![Vec2::ZERO; 2]).unwrap_err(),
            MeshError::LengthMismatch {
                attribute: Attribute::Uv,
                expected: 3,
                found: 2
            }
        );
        assert_eq!(
            tri()
                .with_normals(vec![Vec3::Z, Vec3::Z, Vec3::INFINITY])
                .unwrap_err(),
            MeshError::NonFinite {
                attribute: Attribute::Normal,
                vertex: 2
            }
        );
        assert_eq!(
            tri().with_colors(vec![Vec3::ONE; 4]).unwrap_err(),
            MeshError::LengthMismatch {
                attribute: Attribute::Color,
                expected: 3,
                found: 4
            }
        );
        let ok = tri().with_uvs(vec![Vec2::ZERO, Vec2::X, Vec2::Y]).unwrap();
        assert_eq!(ok.uvs().map(<[Vec2]>::len), Some(3));
    }

    #[test]
    fn reports_degenerate_triangles_area_and_volume() {
        let mesh = Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X * 2.0],
            vec![[0, 1, 2], [0, 1, 3], [2, 2, 2]],
        )
        .unwrap();
        assert_eq!(mesh.degenerate_triangle_count(), 2);
        assert!((mesh.surface_area() - 0.5).abs() < 1e-12);
        assert_eq!(mesh.signed_volume(), 0.0);
    }
}
