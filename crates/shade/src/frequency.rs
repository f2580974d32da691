//! Shading frequency, as the course teaches it: how often the model is evaluated.
//!
//! In: a triangle's vertex positions and normals, and per fragment its (perspective-correct)
//! barycentric weights `(b0, b1, b2)`, `b0 + b1 + b2 = 1`, from the rasterizer. Out: the
//! fragment's color.
//!
//! - [`ShadingFrequency::Flat`]: once per triangle, with the face normal at the centroid.
//! - [`ShadingFrequency::Gouraud`]: once per vertex, with the vertex normal; colors are
//!   interpolated across the triangle.
//! - [`ShadingFrequency::Phong`]: once per fragment, with the vertex normals interpolated and
//!   renormalized there (the renormalization is what keeps highlights round: a linear blend of
//!   unit vectors is shorter than 1 between them).
//!
//! The renderer calls [`ShadingFrequency::prepare`] once per triangle and
//! [`TriangleShading::shade`] per fragment; or, for Phong shading in its batched hot loop,
//! [`ShadingTriangle::fragment`] (or its own structure-of-arrays interpolation) followed by
//! [`crate::shade_batch`]. Positions, normals, lights and the eye must share one space.
//!
//! Gouraud shading with a texture (kd per pixel): [`ShadingTriangle::vertex_light_sums`] once
//! per triangle, then per pixel [`LightSums::interpolate`] and [`LightSums::color`] with
//! `material.with_diffuse(texel)`; lighting per vertex, texture per pixel.

use nyquist_math::glam::Vec3;

use crate::light::LightSet;
use crate::material::Material;
use crate::model::{Fragment, LightSums, light_sums, shade};

/// How often the reflection model is evaluated across a triangle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShadingFrequency {
    /// One color per triangle, from the face normal.
    Flat,
    /// One color per vertex, interpolated.
    Gouraud,
    /// One color per fragment, from the interpolated and renormalized normal.
    #[default]
    Phong,
}

/// The unit normal of the triangle `a, b, c`, facing the side from which the vertices run
/// counter-clockwise (`(b - a) x (c - a)`, normalized); zero for a degenerate triangle.
///
/// ```
/// use nyquist_shade::face_normal;
/// use nyquist_shade::glam::Vec3;
/// assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::Y), Vec3::Z);
/// assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::X * 2.0), Vec3::ZERO);
/// ```
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    // Scale the edges by their largest component first: the cross product of short edges
    // underflows (1e-25 edges give 1e-50), that of long ones overflows.
    let (e1, e2) = (b - a, c - a);
    let largest = e1.abs().max_element().max(e2.abs().max_element());
    if largest > 0.0 && largest.is_finite() {
        (e1 / largest).cross(e2 / largest).normalize_or_zero()
    } else {
        Vec3::ZERO
    }
}

/// `b0 v0 + b1 v1 + b2 v2`: a vertex attribute at barycentric weights `bary`.
///
/// ```
/// use nyquist_shade::interpolate;
/// use nyquist_shade::glam::Vec3;
/// let v = interpolate([Vec3::X, Vec3::Y, Vec3::Z], Vec3::new(0.5, 0.25, 0.25));
/// assert_eq!(v, Vec3::new(0.5, 0.25, 0.25));
/// ```
pub fn interpolate(values: [Vec3; 3], bary: Vec3) -> Vec3 {
    values[0] * bary.x + values[1] * bary.y + values[2] * bary.z
}

/// The Phong-shading normal: the vertex normals interpolated at `bary`, then renormalized
/// (zero if they cancel).
///
/// ```
/// use nyquist_shade::interpolate_normal;
/// use nyquist_shade::glam::Vec3;
/// let n = interpolate_normal([Vec3::X, Vec3::Y, Vec3::Y], Vec3::new(0.5, 0.5, 0.0));
/// assert!((n.length() - 1.0).abs() < 1e-6);
/// ```
pub fn interpolate_normal(normals: [Vec3; 3], bary: Vec3) -> Vec3 {
    interpolate(normals, bary).normalize_or_zero()
}

/// A triangle as the shading stage sees it: vertex positions and vertex normals.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShadingTriangle {
    /// Vertex positions, counter-clockwise seen from the front.
    pub positions: [Vec3; 3],
    /// Vertex normals (any length).
    pub normals: [Vec3; 3],
}

impl ShadingTriangle {
    /// The face normal used by flat shading: [`face_normal`] of the positions, flipped if it
    /// points away from the vertex normals (so that a mesh with inconsistent winding still
    /// shades its front); the mean vertex normal if the triangle is degenerate.
    pub fn flat_normal(&self) -> Vec3 {
        let [a, b, c] = self.positions;
        let geometric = face_normal(a, b, c);
        let mean = (self.normals[0] + self.normals[1] + self.normals[2]).normalize_or_zero();
        if geometric == Vec3::ZERO {
            mean
        } else if geometric.dot(mean) < 0.0 {
            -geometric
        } else {
            geometric
        }
    }

    /// The centroid, where flat shading evaluates the model.
    pub fn centroid(&self) -> Vec3 {
        interpolate(self.positions, Vec3::splat(1.0 / 3.0))
    }

    /// The Phong-shading fragment at `bary`: interpolated position, interpolated and
    /// renormalized normal.
    pub fn fragment(&self, bary: Vec3) -> Fragment {
        Fragment {
            position: interpolate(self.positions, bary),
            normal: interpolate_normal(self.normals, bary),
        }
    }

    /// The [`LightSums`] at each vertex, for Gouraud shading with per-pixel coefficients:
    /// interpolate them with [`LightSums::interpolate`] and finish with [`LightSums::color`].
    pub fn vertex_light_sums(
        &self,
        material: &Material,
        lights: &LightSet,
        eye: Vec3,
    ) -> [LightSums; 3] {
        core::array::from_fn(|i| {
            let fragment = Fragment {
                position: self.positions[i],
                normal: self.normals[i],
            };
            light_sums(material, lights, eye, fragment)
        })
    }

    /// Gouraud shading's vertex colors: the model at each vertex with its own normal.
    pub fn vertex_colors(&self, material: &Material, lights: &LightSet, eye: Vec3) -> [Vec3; 3] {
        core::array::from_fn(|i| {
            let fragment = Fragment {
                position: self.positions[i],
                normal: self.normals[i],
            };
            shade(material, lights, eye, fragment)
        })
    }
}

/// What a triangle needs per fragment under a given frequency, prepared once per triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TriangleShading {
    /// Flat: the one color of the whole triangle.
    Flat(Vec3),
    /// Gouraud: the three vertex colors.
    Gouraud([Vec3; 3]),
    /// Phong: the triangle itself, shaded per fragment.
    Phong(ShadingTriangle),
}

impl ShadingFrequency {
    /// Does the per-triangle work of this frequency: shades the centroid (flat) or the vertices
    /// (Gouraud), or keeps the triangle for per-fragment shading (Phong).
    ///
    /// ```
    /// use nyquist_shade::{Light, LightSet, Material, ShadingFrequency, ShadingTriangle, TriangleShading};
    /// use nyquist_shade::glam::Vec3;
    /// let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
    /// let lights = LightSet::new(&[Light::directional(-Vec3::Z, Vec3::ONE).unwrap()]);
    /// let tri = ShadingTriangle {
    ///     positions: [Vec3::ZERO, Vec3::X, Vec3::Y],
    ///     normals: [Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::Z],
    /// };
    /// let eye = Vec3::new(0.0, 0.0, 5.0);
    /// let flat = ShadingFrequency::Flat.prepare(&material, &lights, eye, &tri);
    /// // Flat shading ignores the vertex normals' tilt: full Lambert everywhere.
    /// assert_eq!(flat.shade(&material, &lights, eye, Vec3::new(0.0, 1.0, 0.0)), Vec3::ONE);
    /// let gouraud = ShadingFrequency::Gouraud.prepare(&material, &lights, eye, &tri);
    /// let at_v1 = gouraud.shade(&material, &lights, eye, Vec3::new(0.0, 1.0, 0.0));
    /// assert!((at_v1.x - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
    /// ```
    pub fn prepare(
        self,
        material: &Material,
        lights: &LightSet,
        eye: Vec3,
        triangle: &ShadingTriangle,
    ) -> TriangleShading {
        match self {
            Self::Flat => {
                let fragment = Fragment {
                    position: triangle.centroid(),
                    normal: triangle.flat_normal(),
                };
                TriangleShading::Flat(shade(material, lights, eye, fragment))
            }
            Self::Gouraud => {
                TriangleShading::Gouraud(triangle.vertex_colors(material, lights, eye))
            }
            Self::Phong => TriangleShading::Phong(*triangle),
        }
    }
}

impl TriangleShading {
    /// The color of the fragment at barycentric weights `bary` (perspective-correct ones for a
    /// perspective view). `material`, `lights` and `eye` are read only in Phong mode and must
    /// be the ones given to [`ShadingFrequency::prepare`].
    pub fn shade(&self, material: &Material, lights: &LightSet, eye: Vec3, bary: Vec3) -> Vec3 {
        match self {
            Self::Flat(color) => *color,
            Self::Gouraud(colors) => interpolate(*colors, bary),
            Self::Phong(triangle) => shade(material, lights, eye, triangle.fragment(bary)),
        }
    }

    /// The frequency this was prepared for.
    pub fn frequency(&self) -> ShadingFrequency {
        match self {
            Self::Flat(_) => ShadingFrequency::Flat,
            Self::Gouraud(_) => ShadingFrequency::Gouraud,
            Self::Phong(_) => ShadingFrequency::Phong,
        }
    }
}
