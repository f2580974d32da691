//! Latitude-longitude (equirectangular, "spherical") environment maps, and conversion to and
//! from cube maps.
//!
//! In: a direction (y up) and its derivatives. Out: linear RGBA.
//!
//! Mapping: theta = acos(y / |r|) from +Y (row 0 is the north pole), phi = atan2(x, -z)
//! (phi = 0 looks down -Z, the camera's forward axis, and grows towards +X);
//! s = 1/2 + phi / (2 pi), t = theta / pi. s repeats, t clamps.
//!
//! The map's distortion: a texel spans d(phi) * (cos theta0 - cos theta1) steradians, which
//! goes to zero at the poles, so a pole row squeezes the whole horizon into one texel's height
//! and footprints there are hugely anisotropic (ds/dx blows up as 1/sin theta). The tests show
//! the ratio of largest to smallest texel solid angle growing with the resolution, while a cube
//! map's stays below 3 sqrt(3).

use crate::cube::CubeMap;
use crate::lod::{Derivatives, LodControl};
use crate::{Image2D, Sampler, TexelFormat, Texture2D, TextureError, VAxis, WrapMode};
use nyquist_math::glam::{Vec2, Vec3, Vec4};
use std::f32::consts::{PI, TAU};

/// (s, t) of a direction; `None` for a zero or non-finite direction.
///
/// theta and phi come from [`acos_poly`] and [`atan2_poly`], branch-free polynomials (so that
/// eight lanes of [`LatLongMap::sample8_rgb`] are eight lanes of arithmetic, not eight calls
/// into libm) within 5e-7 radians of the exact angles, 1.5e-7 in s and 2e-7 in t: two or three
/// f32 steps of s and t near 1/2 (`tests/env.rs` measures them against f64).
///
/// ```
/// use nyquist_math::glam::Vec3;
/// use nyquist_texture::latlong::direction_to_st;
/// let st = direction_to_st(Vec3::new(0.0, 0.0, -1.0)).unwrap();
/// assert!((st.x - 0.5).abs() < 1e-6 && (st.y - 0.5).abs() < 1e-6);
/// assert!(direction_to_st(Vec3::ZERO).is_none());
/// ```
pub fn direction_to_st(r: Vec3) -> Option<Vec2> {
    let (valid, st) = st_lane(r);
    valid.then_some(st)
}

/// [`direction_to_st`] without the branch: whether the direction has (s, t), and (s, t)
/// computed regardless (meaningless when it has not).
#[inline(always)]
fn st_lane(r: Vec3) -> (bool, Vec2) {
    let len = r.length();
    let valid = len > 0.0 && len.is_finite();
    let theta = acos_poly((r.y / len).clamp(-1.0, 1.0));
    let phi = atan2_poly(r.x, -r.z);
    (valid, Vec2::new(0.5 + phi / TAU, theta / PI))
}

/// acos(a) for a in [-1, 1], within 5e-7 radians (4 f32 steps at pi/2): `sqrt(1 - |a|)` times the degree-7
/// polynomial of Abramowitz and Stegun 4.4.46 (2e-8 in exact arithmetic), reflected about
/// pi/2 for negative `a`. A NaN gives NaN.
#[inline(always)]
// The constant term is the fit's 1.5707963050, the f32 one step below pi/2: not pi/2.
#[allow(clippy::approx_constant)]
pub fn acos_poly(a: f32) -> f32 {
    let x = a.abs();
    let p = ((((((-1.262_491_1e-3 * x + 6.670_09e-3) * x - 1.708_812_5e-2) * x + 3.089_188e-2)
        * x
        - 5.017_430_5e-2)
        * x
        + 8.897_899e-2)
        * x
        - 2.145_988e-1)
        * x
        + 1.570_796_3;
    let r = (1.0 - x).sqrt() * p;
    if a < 0.0 { PI - r } else { r }
}

/// atan2(y, x) in [-pi, pi], within 4e-7 radians, with libm's signs at zeros (the sign of
/// `y` and of `x` decide the quadrant, +-0 included): the ratio of the smaller to the larger
/// magnitude, reduced above tan(pi/8) by atan(a) = pi/4 + atan((a - 1) / (a + 1)), and
/// Cephes' degree-9 odd polynomial for atan on [-tan(pi/8), tan(pi/8)]. Both zero gives +-0
/// or +-pi, as libm does; a NaN gives NaN.
#[inline(always)]
pub fn atan2_poly(y: f32, x: f32) -> f32 {
    use std::f32::consts::{FRAC_PI_2, FRAC_PI_4};
    let (ax, ay) = (x.abs(), y.abs());
    let (lo, hi) = (ax.min(ay), ax.max(ay));
    let a = if hi > 0.0 { lo / hi } else { lo };
    let big = a > 0.414_213_57;
    let z = if big { (a - 1.0) / (a + 1.0) } else { a };
    let z2 = z * z;
    let p = (((8.053_744_5e-2 * z2 - 1.387_768_6e-1) * z2 + 1.997_771_1e-1) * z2 - 3.333_295e-1)
        * z2
        * z
        + z;
    let mut r = if big { FRAC_PI_4 + p } else { p };
    if ay > ax {
        r = FRAC_PI_2 - r;
    }
    if x.is_sign_negative() {
        r = PI - r;
    }
    if x.is_nan() || y.is_nan() {
        f32::NAN
    } else {
        r.copysign(y)
    }
}

/// The unit direction of (s, t): the inverse of [`direction_to_st`].
pub fn st_to_direction(st: Vec2) -> Vec3 {
    let (phi, theta) = ((st.x - 0.5) * TAU, st.y * PI);
    let (sp, cp) = phi.sin_cos();
    let (st_, ct) = theta.sin_cos();
    Vec3::new(st_ * sp, ct, -st_ * cp)
}

/// d(s, t) for a change `dd` of direction `r` (non-finite results, at the poles, become a
/// full-width footprint along s).
#[inline(always)]
pub fn st_derivative(r: Vec3, dd: Vec3) -> Vec2 {
    let len = r.length();
    let (n, dn) = (r / len, (dd - r / len * (r / len).dot(dd)) / len);
    // phi = atan2(x, -z): dphi = (-z dx + x dz) / (x^2 + z^2).
    let rho2 = n.x * n.x + n.z * n.z;
    let dphi = (-n.z * dn.x + n.x * dn.z) / rho2;
    // theta = acos(y): dtheta = -dy / sqrt(1 - y^2).
    let dtheta = -dn.y / rho2.sqrt();
    let d = Vec2::new(dphi / TAU, dtheta / PI);
    let finite = d.x.is_finite() && d.y.is_finite();
    Vec2::new(
        if finite { d.x } else { 1.0 },
        if finite { d.y } else { 0.0 },
    )
}

/// A latitude-longitude environment map (any w x h; 2:1 is usual).
#[derive(Clone, Debug)]
pub struct LatLongMap {
    texture: Texture2D,
}

impl LatLongMap {
    /// Wraps an image whose row 0 is the north pole (+Y).
    pub fn new(image: Image2D) -> Self {
        Self {
            texture: Texture2D::new(image),
        }
    }

    /// A w x h map of a function of the direction through each texel centre.
    pub fn from_fn(
        width: u32,
        height: u32,
        format: TexelFormat,
        mut f: impl FnMut(Vec3) -> Vec4,
    ) -> Result<Self, TextureError> {
        let img = Image2D::from_fn(width, height, format, |x, y| {
            f(st_to_direction(Vec2::new(
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            )))
        })?;
        Ok(Self::new(img))
    }

    /// The underlying texture.
    pub fn texture(&self) -> &Texture2D {
        &self.texture
    }

    /// The sampler the filtered lookups use under `lod`: trilinear, repeat in s, clamp in t,
    /// v down (rows from the north pole).
    pub fn sampler(lod: &LodControl) -> Sampler {
        let mut s = Sampler {
            v_axis: VAxis::Down,
            lod: *lod,
            ..Sampler::trilinear()
        };
        s.addressing.wrap_s = WrapMode::Repeat;
        s.addressing.wrap_t = WrapMode::ClampToEdge;
        s
    }

    /// Trilinear lookup by direction with footprint from `ddx`, `ddy` (zeros: point sample).
    /// A zero or NaN direction reads (s, t) = (0.5, 0.5), straight ahead.
    pub fn sample(&self, dir: Vec3, ddx: Vec3, ddy: Vec3, lod: &LodControl) -> Vec4 {
        let Some(st) = direction_to_st(dir) else {
            return self
                .texture
                .sample(&Self::sampler(lod), Vec2::splat(0.5), Derivatives::ZERO);
        };
        let d = Derivatives::from_vectors(st_derivative(dir, ddx), st_derivative(dir, ddy));
        self.texture.sample(&Self::sampler(lod), st, d)
    }

    /// [`LatLongMap::sample`]'s RGB for eight directions, given as `x`, `y` and `z` lanes,
    /// with the same footprint vectors `ddx`, `ddy`: lane `k` is `sample(dir_k, ddx, ddy,
    /// lod).truncate()` to the bit, filtered by [`crate::batch::sample8_rgb`].
    ///
    /// ```
    /// use nyquist_texture::glam::{Vec3, Vec4};
    /// use nyquist_texture::{LatLongMap, LodControl, TexelFormat};
    /// let map = LatLongMap::from_fn(32, 16, TexelFormat::Rgba16F, |d| d.abs().extend(1.0)).unwrap();
    /// let (dx, dy) = (Vec3::new(0.01, 0.0, 0.0), Vec3::new(0.0, -0.01, 0.0));
    /// let dirs = [[0.3; 8], std::array::from_fn(|k| k as f32 * 0.1 - 0.4), [-1.0; 8]];
    /// let c = map.sample8_rgb(&dirs, dx, dy, &LodControl::default());
    /// let one = map.sample(Vec3::new(0.3, 0.2, -1.0), dx, dy, &LodControl::default());
    /// assert_eq!([c[0][6], c[1][6], c[2][6]], [one.x, one.y, one.z]);
    /// ```
    #[inline]
    pub fn sample8_rgb(
        &self,
        dir: &[[f32; 8]; 3],
        ddx: Vec3,
        ddy: Vec3,
        lod: &LodControl,
    ) -> [[f32; 8]; 3] {
        let mut s = [0.5f32; 8];
        let mut t = [0.5f32; 8];
        // du/dx, dv/dx, du/dy, dv/dy: zero (a point sample) for a direction with no (s, t).
        let mut d = [[0.0f32; 8]; 4];
        // Every lane computes everything; the ones without (s, t) keep the defaults (selects,
        // not branches, so the loop is lane arithmetic).
        for k in 0..8 {
            let r = Vec3::new(dir[0][k], dir[1][k], dir[2][k]);
            let (valid, st) = st_lane(r);
            let (a, b) = (st_derivative(r, ddx), st_derivative(r, ddy));
            if valid {
                (s[k], t[k]) = (st.x, st.y);
                (d[0][k], d[1][k], d[2][k], d[3][k]) = (a.x, a.y, b.x, b.y);
            }
        }
        crate::batch::sample8_rgb(&self.texture, &Self::sampler(lod), &s, &t, &d)
    }

    /// Solid angle of texel row `j` of an h-row map, per texel of a w-column row (steradians).
    pub fn texel_solid_angle(width: u32, height: u32, j: u32) -> f64 {
        let (t0, t1) = (
            f64::from(j) / f64::from(height),
            f64::from(j + 1) / f64::from(height),
        );
        let dphi = std::f64::consts::TAU / f64::from(width);
        dphi * ((t0 * std::f64::consts::PI).cos() - (t1 * std::f64::consts::PI).cos())
    }

    /// Converts a cube map: each texel the average of `k` x `k` point samples of the cube.
    pub fn from_cube(
        cube: &CubeMap,
        width: u32,
        height: u32,
        k: u32,
    ) -> Result<Self, TextureError> {
        let k = k.max(1);
        let lod = LodControl::default();
        let img = Image2D::from_fn(width, height, TexelFormat::Rgba32F, |x, y| {
            let mut sum = Vec4::ZERO;
            for sy in 0..k {
                for sx in 0..k {
                    let s = (x as f32 + (sx as f32 + 0.5) / k as f32) / width as f32;
                    let t = (y as f32 + (sy as f32 + 0.5) / k as f32) / height as f32;
                    sum += cube.sample(
                        st_to_direction(Vec2::new(s, t)),
                        Vec3::ZERO,
                        Vec3::ZERO,
                        &lod,
                    );
                }
            }
            sum / (k * k) as f32
        })?;
        Ok(Self::new(img))
    }

    /// Converts to a cube map of `size` faces: each texel the average of `k` x `k` point samples.
    pub fn to_cube(&self, size: u32, k: u32) -> Result<CubeMap, TextureError> {
        let k = k.max(1);
        let lod = LodControl::default();
        let faces = crate::cube::CubeFace::ALL.map(|face| {
            Image2D::from_fn(size, size, TexelFormat::Rgba32F, |x, y| {
                let mut sum = Vec4::ZERO;
                for sy in 0..k {
                    for sx in 0..k {
                        let sc =
                            2.0 * (x as f32 + (sx as f32 + 0.5) / k as f32) / size as f32 - 1.0;
                        let tc =
                            2.0 * (y as f32 + (sy as f32 + 0.5) / k as f32) / size as f32 - 1.0;
                        sum += self.sample(face.direction(sc, tc), Vec3::ZERO, Vec3::ZERO, &lod);
                    }
                }
                sum / (k * k) as f32
            })
        });
        let [a, b, c, d, e, f] = faces;
        CubeMap::new([a?, b?, c?, d?, e?, f?])
    }
}
