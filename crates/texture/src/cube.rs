//! Cube maps: six square faces addressed by a direction, with face selection exactly as
//! `ARB_texture_cube_map` and Vulkan give it, seamless filtering across face edges, and a
//! filter footprint from the direction's screen-space derivatives.
//!
//! In: a direction r (any length but zero) and optionally dr/dx, dr/dy. Out: linear RGBA.
//!
//! Face selection by the major axis ma (the component of largest magnitude):
//!
//! | face | ma | sc | tc |
//! |---|---|---|---|
//! | +X | rx | -rz | -ry |
//! | -X | rx | +rz | -ry |
//! | +Y | ry | +rx | +rz |
//! | -Y | ry | +rx | -rz |
//! | +Z | rz | +rx | -ry |
//! | -Z | rz | -rx | -ry |
//!
//! s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2, with t addressing the face's rows downwards.
//! Ties (two or three components of equal magnitude, where the specifications leave the choice
//! to the implementation) go to X before Y before Z, and a zero component counts as positive:
//! the result is deterministic and continuous with both neighbours, since on a tie both faces
//! map the direction to the same edge point.
//!
//! Seamless filtering: a bilinear tap that falls outside the face is re-projected: its texel
//! centre on the face's plane, extended past the edge, is a direction, and that direction
//! selects the neighbouring face and texel. At the cube's corners the missing fourth texel is
//! one of its three neighbours' (GPUs average the three; the difference is one texel's weight).

use crate::filter::{Addressing, texel_space};
use crate::lod::LodControl;
use crate::mipmap::level_count;
use crate::wrap::texel_index;
use crate::{Image2D, MipFilter, Texture2D, TextureError};
use nyquist_math::glam::{Vec2, Vec3, Vec4};

/// One face of a cube map, in the specifications' order (the layer index).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CubeFace {
    /// +X (layer 0).
    PosX,
    /// -X (layer 1).
    NegX,
    /// +Y (layer 2).
    PosY,
    /// -Y (layer 3).
    NegY,
    /// +Z (layer 4).
    PosZ,
    /// -Z (layer 5).
    NegZ,
}

impl CubeFace {
    /// The six faces in layer order.
    pub const ALL: [Self; 6] = [
        Self::PosX,
        Self::NegX,
        Self::PosY,
        Self::NegY,
        Self::PosZ,
        Self::NegZ,
    ];

    /// Layer index 0..6.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// (sc, tc, |ma|) of a vector for this face: the table's linear maps (|ma| taken with the
    /// face's sign, so it is linear too and may be negative for vectors behind the face).
    #[inline]
    pub fn project(self, r: Vec3) -> (f32, f32, f32) {
        match self {
            Self::PosX => (-r.z, -r.y, r.x),
            Self::NegX => (r.z, -r.y, -r.x),
            Self::PosY => (r.x, r.z, r.y),
            Self::NegY => (r.x, -r.z, -r.y),
            Self::PosZ => (r.x, -r.y, r.z),
            Self::NegZ => (-r.x, -r.y, -r.z),
        }
    }

    /// The direction through face coordinates (sc, tc) in [-1, 1] (or beyond, on the face's
    /// extended plane): the inverse of [`Self::project`] with |ma| = 1.
    ///
    /// ```
    /// use nyquist_texture::cube::{CubeFace, select_face};
    /// let d = CubeFace::NegY.direction(0.25, -0.5);
    /// let (face, st) = select_face(d).unwrap();
    /// assert_eq!(face, CubeFace::NegY);
    /// assert!((st.x - 0.625).abs() < 1e-6 && (st.y - 0.25).abs() < 1e-6);
    /// ```
    pub fn direction(self, sc: f32, tc: f32) -> Vec3 {
        match self {
            Self::PosX => Vec3::new(1.0, -tc, -sc),
            Self::NegX => Vec3::new(-1.0, -tc, sc),
            Self::PosY => Vec3::new(sc, 1.0, tc),
            Self::NegY => Vec3::new(sc, -1.0, -tc),
            Self::PosZ => Vec3::new(sc, -tc, 1.0),
            Self::NegZ => Vec3::new(-sc, -tc, -1.0),
        }
    }
}

/// The face a direction selects and its (s, t) in [0, 1]; `None` for a zero-length or
/// non-finite direction.
///
/// ```
/// use nyquist_math::glam::Vec3;
/// use nyquist_texture::cube::{CubeFace, select_face};
/// assert_eq!(select_face(Vec3::new(0.0, 0.0, -2.0)).unwrap().0, CubeFace::NegZ);
/// assert_eq!(select_face(Vec3::new(1.0, 1.0, 0.0)).unwrap().0, CubeFace::PosX); // tie: X first
/// assert!(select_face(Vec3::ZERO).is_none());
/// ```
pub fn select_face(r: Vec3) -> Option<(CubeFace, Vec2)> {
    if !r.is_finite() {
        return None;
    }
    let a = r.abs();
    let face = if a.x >= a.y && a.x >= a.z {
        if r.x >= 0.0 {
            CubeFace::PosX
        } else {
            CubeFace::NegX
        }
    } else if a.y >= a.z {
        if r.y >= 0.0 {
            CubeFace::PosY
        } else {
            CubeFace::NegY
        }
    } else if r.z >= 0.0 {
        CubeFace::PosZ
    } else {
        CubeFace::NegZ
    };
    let (sc, tc, ma) = face.project(r);
    if ma <= 0.0 {
        return None;
    }
    Some((
        face,
        Vec2::new((sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5),
    ))
}

/// Six square faces of one size, each with its own (lazily built) mip pyramid.
#[derive(Clone, Debug)]
pub struct CubeMap {
    faces: [Texture2D; 6],
    size: u32,
}

impl CubeMap {
    /// A cube map from six faces in layer order (+X, -X, +Y, -Y, +Z, -Z), each row 0 at t = 0.
    pub fn new(faces: [Image2D; 6]) -> Result<Self, TextureError> {
        let size = faces[0].width();
        for (face, img) in faces.iter().enumerate() {
            if img.width() != size || img.height() != size {
                return Err(TextureError::CubeFaceSize {
                    face,
                    width: img.width(),
                    height: img.height(),
                    size,
                });
            }
        }
        Ok(Self {
            faces: faces.map(Texture2D::new),
            size,
        })
    }

    /// A cube map of `size` x `size` faces from a function of the direction (through each
    /// texel centre), stored in `format`.
    pub fn from_fn(
        size: u32,
        format: crate::TexelFormat,
        mut f: impl FnMut(Vec3) -> Vec4,
    ) -> Result<Self, TextureError> {
        let mut faces = Vec::with_capacity(6);
        for face in CubeFace::ALL {
            faces.push(Image2D::from_fn(size, size, format, |x, y| {
                let sc = 2.0 * (x as f32 + 0.5) / size as f32 - 1.0;
                let tc = 2.0 * (y as f32 + 0.5) / size as f32 - 1.0;
                f(face.direction(sc, tc).normalize())
            })?);
        }
        let faces: [Image2D; 6] = faces.try_into().expect("six faces were pushed");
        Self::new(faces)
    }

    /// Face size in texels.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// One face's texture.
    pub fn face(&self, face: CubeFace) -> &Texture2D {
        &self.faces[face.index()]
    }

    /// The faces' mip filter (always the linear-light box).
    pub fn mip_filter(&self) -> MipFilter {
        MipFilter::Box
    }

    /// Seamless bilinear at `level` around (face, st).
    fn bilinear_seamless(&self, face: CubeFace, st: Vec2, level: usize) -> Vec4 {
        let img = self.faces[face.index()].level(level);
        let n = img.width();
        let p = texel_space(img, st) - 0.5;
        let (i0, j0) = (texel_index(p.x), texel_index(p.y));
        let (a, b) = (
            (p.x - i0 as f32).clamp(0.0, 1.0),
            (p.y - j0 as f32).clamp(0.0, 1.0),
        );
        let tap = |i: i64, j: i64| self.texel_seamless(face, i, j, n, level);
        let top = tap(i0, j0).lerp(tap(i0 + 1, j0), a);
        let bottom = tap(i0, j0 + 1).lerp(tap(i0 + 1, j0 + 1), a);
        top.lerp(bottom, b)
    }

    /// Texel (i, j) of a face at a level of size n, following the edge onto the neighbour face
    /// when it lies outside.
    fn texel_seamless(&self, face: CubeFace, i: i64, j: i64, n: u32, level: usize) -> Vec4 {
        let inside = |k: i64| (0..i64::from(n)).contains(&k);
        if inside(i) && inside(j) {
            return self.faces[face.index()]
                .level(level)
                .fetch(i as u32, j as u32);
        }
        let sc = 2.0 * (i as f32 + 0.5) / n as f32 - 1.0;
        let tc = 2.0 * (j as f32 + 0.5) / n as f32 - 1.0;
        let (other, st) = select_face(face.direction(sc, tc)).unwrap_or((face, Vec2::splat(0.5)));
        let img = self.faces[other.index()].level(level);
        let clamp = |x: f32| (texel_index(x * n as f32)).clamp(0, i64::from(n) - 1) as u32;
        img.fetch(clamp(st.x), clamp(st.y))
    }

    /// Trilinear, seamless, with lambda from the direction's derivatives `ddx`, `ddy` (pass
    /// zeros for a point sample). A zero or NaN direction reads the +Z face's centre.
    ///
    /// ```
    /// use nyquist_math::glam::{Vec3, Vec4};
    /// use nyquist_texture::{TexelFormat, cube::CubeMap};
    /// let sky = CubeMap::from_fn(16, TexelFormat::Rgba32F, |d| Vec4::new(d.y.max(0.0), 0.0, 0.0, 1.0)).unwrap();
    /// let up = sky.sample(Vec3::Y, Vec3::ZERO, Vec3::ZERO, &Default::default());
    /// assert!(up.x > 0.95);
    /// ```
    pub fn sample(&self, dir: Vec3, ddx: Vec3, ddy: Vec3, lod: &LodControl) -> Vec4 {
        let Some((face, st)) = select_face(dir) else {
            return self.bilinear_seamless(CubeFace::PosZ, Vec2::splat(0.5), 0);
        };
        let (dst_dx, dst_dy) = (
            face_derivative(face, dir, ddx),
            face_derivative(face, dir, ddy),
        );
        let n = self.size as f32;
        let rho = (dst_dx * n).length().max((dst_dy * n).length());
        let lambda = lod.apply(rho.log2());
        let last = (level_count(self.size, self.size) - 1) as f32;
        let l = if lambda.is_nan() {
            0.0
        } else {
            lambda.clamp(0.0, last)
        };
        let d1 = l.floor();
        let c1 = self.bilinear_seamless(face, st, d1 as usize);
        let frac = l - d1;
        if frac == 0.0 {
            return c1;
        }
        c1.lerp(self.bilinear_seamless(face, st, d1 as usize + 1), frac)
    }

    /// The addressing the faces use internally (clamp: the seams are handled explicitly).
    pub fn addressing(&self) -> Addressing {
        Addressing::uniform(crate::WrapMode::ClampToEdge)
    }
}

/// d(s, t) on `face` for a change `dd` of direction `r`: from s = (sc / ma + 1) / 2,
/// ds = (dsc * ma - sc * dma) / (2 ma^2), and the same for t. Non-finite results become 0.
pub fn face_derivative(face: CubeFace, r: Vec3, dd: Vec3) -> Vec2 {
    let (sc, tc, ma) = face.project(r);
    let (dsc, dtc, dma) = face.project(dd);
    let k = 0.5 / (ma * ma);
    let d = Vec2::new((dsc * ma - sc * dma) * k, (dtc * ma - tc * dma) * k);
    if d.is_finite() { d } else { Vec2::ZERO }
}

/// Solid angle of the face region [x0, x1] x [y0, y1] in face coordinates [-1, 1]^2, exactly:
/// the integral of 1 / (1 + x^2 + y^2)^(3/2), whose antiderivative is atan(xy / sqrt(1 + x^2 + y^2)).
pub fn face_solid_angle(x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    let area = |x: f64, y: f64| (x * y).atan2((1.0 + x * x + y * y).sqrt());
    area(x1, y1) - area(x0, y1) - area(x1, y0) + area(x0, y0)
}
