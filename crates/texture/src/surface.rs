//! Surface detail math: height maps as slopes for bump mapping, tangent-space normal maps, and
//! the perturbed normal either one gives.
//!
//! In: a [`HeightMap`] or a normal-map texel, and a tangent frame (`n`, `dP/du`, `dP/dv`). Out:
//! a [`SlopeMap`] (heights and their uv derivatives, as a texture with its own mip pyramid), and
//! world-space normals.
//!
//! # Bump mapping, done generally (Blinn 1978)
//!
//! A surface `P(u, v)` displaced along its unit normal `n` by `d(u, v)` is `P' = P + d n`. To
//! first order (dropping `d dn/du`, exact on planes), `P'_u = P_u + d_u n` and
//! `P'_v = P_v + d_v n`, so with `J = n . (P_u x P_v)` (the signed area of the uv chart, negative
//! for a mirrored chart: this is where the handedness lives)
//!
//! `N' = P'_u x P'_v = J n + d_u (n x P_v) + d_v (P_u x n)`, and `n' = normalize(n + g)` with
//! `g = (d_u (n x P_v) + d_v (P_u x n)) / J`.
//!
//! For an orthonormal, right-handed frame scaled by `|P_u| = a`, `|P_v| = b` this is the
//! course's `n' = normalize(TBN (-d_u / a, -d_v / b, 1))`: the notes' `c1`, `c2` are the inverse
//! lengths of the frame, and `d_u`, `d_v` are slopes per unit of u and v, i.e. finite
//! differences divided by the texel spacing `1 / width`, `1 / height`.
//!
//! # Why a slope map, and why it does not shimmer
//!
//! Taking `h(u + 1/w) - h(u)` on the base level under minification samples the derivative of a
//! signal far above the pixel rate: it aliases (shimmers as the surface moves). Differentiation
//! commutes with filtering, so [`SlopeMap`] stores the base level's central differences as a
//! texture and lets the same sampler, footprint and LOD that filter the colour textures filter
//! the slopes: the slope a pixel sees is the slope of the height field as filtered at that
//! pixel's mip level, the derivative of exactly what the texture filter would show.
//!
//! # Normal maps
//!
//! Tangent-space normal maps store `(n + 1) / 2`, x along `+u` (the tangent `t`), y along `+v`
//! (the bitangent `b`), z along the normal. [`NormalMapConvention::OpenGl`] ("green up") is
//! nyquist's convention (v up); [`NormalMapConvention::DirectX`] maps have y pointing down the
//! image and are flipped on read. The frame is `t = normalize(P_u - n (n . P_u))`,
//! `b = w (n x t)`, `w = sign((n x t) . P_v)`, so a mirrored chart flips `b` as glTF and
//! `MikkTSpace` do.

use crate::wrap::{WrapMode, wrap_index};
use crate::{Derivatives, HeightMap, Image2D, Sampler, Texture2D};
use nyquist_math::glam::{DVec3, Vec2, Vec3, Vec4};

/// A height, and its slopes per unit of u and v.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slope {
    /// h(u, v).
    pub height: f32,
    /// dh/du (height units per unit of u: a difference per texel times the width).
    pub du: f32,
    /// dh/dv (per unit of v, v up).
    pub dv: f32,
}

/// Heights and their uv derivatives as one RGBA32F texture: `r = h`, `g = dh/du`, `b = dh/dv`,
/// with central differences on the base level and a box pyramid built on first minified use.
///
/// ```
/// use nyquist_texture::{HeightMap, HeightSource, Image2D, Sampler, TexelFormat, Derivatives, WrapMode};
/// use nyquist_texture::surface::SlopeMap;
/// use nyquist_math::glam::{Vec2, Vec4};
/// // h = x / 8 on an 8-texel ramp: dh/du = 1 away from the wrap-around.
/// let ramp = Image2D::from_fn(8, 1, TexelFormat::R32F, |x, _| Vec4::splat(x as f32 / 8.0)).unwrap();
/// let slopes = SlopeMap::new(&HeightMap::from_image(&ramp, HeightSource::Red), WrapMode::ClampToEdge);
/// let s = slopes.sample(&Sampler::bilinear(), Vec2::new(0.5, 0.5), Derivatives::ZERO);
/// assert!((s.du - 1.0).abs() < 1e-6 && s.dv == 0.0);
/// ```
#[derive(Clone, Debug)]
pub struct SlopeMap {
    texture: Texture2D,
}

impl SlopeMap {
    /// The slope map of `heights`, differences taken with `wrap` at the borders
    /// ([`WrapMode::Repeat`] for tiling maps; clamping gives one-sided differences at the edge).
    /// A one-texel map, or any flat one, has slopes of exactly zero.
    pub fn new(heights: &HeightMap, wrap: WrapMode) -> Self {
        let img = heights.image();
        let (w, h) = (img.width(), img.height());
        let at = |x: i64, y: i64| -> f32 {
            match (wrap_index(x, w, wrap), wrap_index(y, h, wrap)) {
                (Some(x), Some(y)) => img.fetch(x, y).x,
                _ => 0.0,
            }
        };
        let mut texels = Vec::with_capacity(w as usize * h as usize);
        for y in 0..i64::from(h) {
            for x in 0..i64::from(w) {
                let c = at(x, y);
                // Central differences over two texels of spacing 1/w (resp. 1/h); rows go down
                // the image while v goes up, hence the row above minus the row below.
                let du = (at(x + 1, y) - at(x - 1, y)) * (w as f32 * 0.5);
                let dv = (at(x, y - 1) - at(x, y + 1)) * (h as f32 * 0.5);
                texels.push(Vec4::new(c, du, dv, 0.0));
            }
        }
        let image = Image2D::from_rgba32f(w, h, texels).expect("same size as a valid image");
        Self {
            texture: Texture2D::new(image),
        }
    }

    /// The RGBA32F texture (`h`, `dh/du`, `dh/dv`, 0).
    pub fn texture(&self) -> &Texture2D {
        &self.texture
    }

    /// Height and slopes at `uv` filtered by `sampler` over footprint `d`: the same filter and
    /// LOD a colour texture of this size gets.
    pub fn sample(&self, sampler: &Sampler, uv: Vec2, d: Derivatives) -> Slope {
        let c = self.texture.sample(sampler, uv, d);
        Slope {
            height: c.x,
            du: c.y,
            dv: c.z,
        }
    }
}

/// The green-channel convention of a tangent-space normal map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum NormalMapConvention {
    /// Green along +v, up the image (OpenGL, Blender, ambientCG's `NormalGL`).
    #[default]
    OpenGl,
    /// Green along -v, down the image (DirectX, Unreal, `NormalDX`): y is flipped on read.
    DirectX,
}

impl NormalMapConvention {
    /// The tangent-space normal a texel `c` (in `[0, 1]`) encodes: `2 c - 1`, y flipped for
    /// DirectX, normalized; `(0, 0, 1)` when it cannot be normalized.
    ///
    /// ```
    /// use nyquist_texture::surface::NormalMapConvention;
    /// use nyquist_math::glam::Vec3;
    /// let c = Vec3::new(0.5, 1.0, 0.5); // straight up the image
    /// assert!(NormalMapConvention::OpenGl.decode(c).abs_diff_eq(Vec3::Y, 1e-6));
    /// assert!(NormalMapConvention::DirectX.decode(c).abs_diff_eq(-Vec3::Y, 1e-6));
    /// ```
    pub fn decode(self, c: Vec3) -> Vec3 {
        let mut n = c * 2.0 - 1.0;
        if self == Self::DirectX {
            n.y = -n.y;
        }
        direction(n).unwrap_or(Vec3::Z)
    }

    /// The texel that encodes tangent-space normal `n` (the inverse of [`Self::decode`]).
    pub fn encode(self, n: Vec3) -> Vec3 {
        let mut n = n;
        if self == Self::DirectX {
            n.y = -n.y;
        }
        n * 0.5 + 0.5
    }
}

/// `v` normalized, robust to huge and infinite components: scaled by its largest component
/// first (so `1e30` does not overflow), infinite components taken as the limit direction.
/// `None` for zero, NaN, or a vector that still cannot be normalized.
///
/// ```
/// use nyquist_texture::surface::direction;
/// use nyquist_math::glam::Vec3;
/// assert_eq!(direction(Vec3::new(3e38, 0.0, 3e38)).unwrap(), Vec3::new(1.0, 0.0, 1.0).normalize());
/// assert_eq!(direction(Vec3::new(f32::INFINITY, 1.0, 0.0)).unwrap(), Vec3::X);
/// assert!(direction(Vec3::ZERO).is_none() && direction(Vec3::NAN).is_none());
/// ```
pub fn direction(v: Vec3) -> Option<Vec3> {
    if v.is_nan() {
        return None;
    }
    let v = if v.is_finite() {
        v
    } else {
        v.map(|c| if c.is_infinite() { c.signum() } else { 0.0 })
    };
    let m = v.abs().max_element();
    if m == 0.0 {
        return None;
    }
    let r = (v / m).normalize_or_zero();
    (r != Vec3::ZERO).then_some(r)
}

/// The bump-mapped normal: unit `n` perturbed by displacement slopes `d_u`, `d_v` (world
/// units of displacement per unit of u and v) on the frame `dpdu`, `dpdv`, by the formula of the
/// module docs. Computed in f64, so huge slopes tilt the normal towards the tangent plane
/// instead of overflowing (infinite ones are taken as the largest finite slope, NaN as zero).
/// Zero slopes return `n` bit for bit (a flat height map changes
/// nothing); a degenerate frame (`n . (dpdu x dpdv) = 0`: zero-area uv triangles, a mirror seam
/// averaged away) returns `n`, since there is no direction to tilt along.
///
/// ```
/// use nyquist_texture::surface::bump_normal;
/// use nyquist_math::glam::Vec3;
/// // A plane z = 0, u along x at 2 units per u: a slope of 2 per u is 45 degrees.
/// let n = bump_normal(Vec3::Z, Vec3::X * 2.0, Vec3::Y, 2.0, 0.0);
/// assert!(n.abs_diff_eq(Vec3::new(-1.0, 0.0, 1.0).normalize(), 1e-6));
/// assert_eq!(bump_normal(Vec3::Z, Vec3::X, Vec3::Y, 0.0, 0.0), Vec3::Z);
/// ```
pub fn bump_normal(n: Vec3, dpdu: Vec3, dpdv: Vec3, d_u: f32, d_v: f32) -> Vec3 {
    if d_u == 0.0 && d_v == 0.0 {
        return n;
    }
    // NaN slopes mean no information; infinite ones the steepest finite slope.
    let finite = |d: f32| {
        if d.is_nan() {
            0.0
        } else {
            f64::from(d.clamp(-f32::MAX, f32::MAX))
        }
    };
    let (d_u, d_v) = (finite(d_u), finite(d_v));
    let (nd, pu, pv) = (n.as_dvec3(), dpdu.as_dvec3(), dpdv.as_dvec3());
    let j = nd.dot(pu.cross(pv));
    let scale = pu.length() * pv.length();
    if !(j.abs() > 1e-12 * scale && j.is_finite()) {
        return n;
    }
    let g = (nd.cross(pv) * d_u + pu.cross(nd) * d_v) / j;
    let sum = nd + g;
    if !sum.is_finite() {
        return direction(g.as_vec3()).unwrap_or(n);
    }
    let m = sum.abs().max_element();
    if m == 0.0 {
        return n;
    }
    let r: DVec3 = (sum / m).normalize();
    r.as_vec3()
}

/// The tangent frame `[t, b, n]` for normal maps at a point with unit normal `n` and uv
/// derivatives `dpdu`, `dpdv` (see the module docs). A `dpdu` along `n` or zero (a degenerate
/// uv mapping) falls back to an arbitrary tangent orthogonal to `n`; a zero `dpdv` to `w = +1`.
///
/// ```
/// use nyquist_texture::surface::tangent_frame;
/// use nyquist_math::glam::Vec3;
/// // A mirrored chart (v along -y with u along +x on a +z face): the bitangent follows v.
/// let [t, b, n] = tangent_frame(Vec3::Z, Vec3::X, -Vec3::Y);
/// assert_eq!((t, b, n), (Vec3::X, -Vec3::Y, Vec3::Z));
/// ```
pub fn tangent_frame(n: Vec3, dpdu: Vec3, dpdv: Vec3) -> [Vec3; 3] {
    let t = direction(dpdu - n * n.dot(dpdu))
        .filter(|t| t.dot(n).abs() < 1e-3)
        .unwrap_or_else(|| n.any_orthonormal_vector());
    let b = n.cross(t);
    let w = if b.dot(dpdv) < 0.0 { -1.0 } else { 1.0 };
    [t, b * w, n]
}

/// The world normal a tangent-space normal `m` (decoded, unit) gives on the frame of
/// [`tangent_frame`]: `normalize(m.x t + m.y b + m.z n)`. `m = (0, 0, 1)` returns `n` bit for
/// bit.
///
/// ```
/// use nyquist_texture::surface::normal_from_tangent_space;
/// use nyquist_math::glam::Vec3;
/// let m = Vec3::new(1.0, 0.0, 1.0).normalize();
/// let w = normal_from_tangent_space(Vec3::Y, Vec3::X, Vec3::NEG_Z, m);
/// assert!(w.abs_diff_eq(Vec3::new(1.0, 1.0, 0.0).normalize(), 1e-6));
/// ```
pub fn normal_from_tangent_space(n: Vec3, dpdu: Vec3, dpdv: Vec3, m: Vec3) -> Vec3 {
    if m == Vec3::Z {
        return n;
    }
    let [t, b, n] = tangent_frame(n, dpdu, dpdv);
    direction(t * m.x + b * m.y + n * m.z).unwrap_or(n)
}

/// Bakes a height map into a tangent-space normal map (RGBA32F, `(n + 1) / 2` in `convention`),
/// for a surface on which one unit of u spans `length_u` and one unit of v spans `length_v`
/// (world units) and heights are scaled by `scale`: `n = normalize(-scale h_u / length_u,
/// -scale h_v / length_v, 1)` with the [`SlopeMap`] slopes. Where the surface's true frame has
/// other lengths, the baked map is wrong by their ratio: that is a normal map's limitation.
///
/// ```
/// use nyquist_texture::{HeightMap, HeightSource, Image2D, TexelFormat, WrapMode};
/// use nyquist_texture::surface::{bake_normal_map, NormalMapConvention};
/// use nyquist_math::glam::Vec4;
/// let flat = HeightMap::from_image(&Image2D::from_fn(4, 4, TexelFormat::R32F, |_, _| Vec4::splat(0.3)).unwrap(), HeightSource::Red);
/// let map = bake_normal_map(&flat, WrapMode::Repeat, 1.0, 1.0, 1.0, NormalMapConvention::OpenGl);
/// assert_eq!(map.fetch(1, 2), Vec4::new(0.5, 0.5, 1.0, 1.0));
/// ```
pub fn bake_normal_map(
    heights: &HeightMap,
    wrap: WrapMode,
    scale: f32,
    length_u: f32,
    length_v: f32,
    convention: NormalMapConvention,
) -> Image2D {
    let slopes = SlopeMap::new(heights, wrap);
    let img = slopes.texture().image();
    let texels = img
        .to_linear()
        .into_iter()
        .map(|s| {
            let n = direction(Vec3::new(
                -scale * s.y / length_u,
                -scale * s.z / length_v,
                1.0,
            ))
            .unwrap_or(Vec3::Z);
            convention.encode(n).extend(1.0)
        })
        .collect();
    Image2D::from_rgba32f(img.width(), img.height(), texels).expect("same size as a valid image")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{HeightSource, TexelFormat};
    use std::f32::consts::TAU;

    fn wave(w: u32, h: u32) -> HeightMap {
        let img = Image2D::from_fn(w, h, TexelFormat::R32F, |x, y| {
            let u = (x as f32 + 0.5) / w as f32;
            let v = 1.0 - (y as f32 + 0.5) / h as f32;
            Vec4::splat((TAU * u).sin() * 0.5 + (TAU * 2.0 * v).cos() * 0.25)
        })
        .unwrap();
        HeightMap::from_image(&img, HeightSource::Red)
    }

    #[test]
    fn slopes_match_the_analytic_derivative() {
        let slopes = SlopeMap::new(&wave(256, 128), WrapMode::Repeat);
        let s = Sampler::bilinear();
        for &(u, v) in &[(0.1f32, 0.2f32), (0.5, 0.5), (0.77, 0.9)] {
            let got = slopes.sample(&s, Vec2::new(u, v), Derivatives::ZERO);
            let du = 0.5 * TAU * (TAU * u).cos();
            let dv = -0.25 * 2.0 * TAU * (TAU * 2.0 * v).sin();
            assert!(
                (got.du - du).abs() < 0.01 * TAU,
                "u {u} v {v}: {} vs {du}",
                got.du
            );
            assert!(
                (got.dv - dv).abs() < 0.02 * TAU,
                "u {u} v {v}: {} vs {dv}",
                got.dv
            );
        }
    }

    #[test]
    fn minified_slopes_are_the_slopes_of_the_filtered_heights() {
        // A 4-texel-period checker of heights: on the base level the slopes are +-2 w at every
        // transition, but a pixel covering 16 texels sees their mean: nothing. Trilinear reads
        // the 16x16 level's average of the differences, which cancels.
        let img = Image2D::from_fn(64, 64, TexelFormat::R32F, |x, y| {
            Vec4::splat(((x / 2 + y / 2) % 2) as f32)
        })
        .unwrap();
        let slopes = SlopeMap::new(
            &HeightMap::from_image(&img, HeightSource::Red),
            WrapMode::Repeat,
        );
        let base = slopes.sample(
            &Sampler::nearest(),
            Vec2::new(1.5 / 64.0, 0.5),
            Derivatives::ZERO,
        );
        assert_eq!(base.du.abs(), 32.0, "the base level has steep slopes");
        let d = Derivatives {
            dudx: 16.0 / 64.0,
            dvdx: 0.0,
            dudy: 0.0,
            dvdy: 16.0 / 64.0,
        };
        for i in 0..20 {
            let uv = Vec2::new(0.013 * i as f32 + 0.1, 0.7 - 0.011 * i as f32);
            let s = slopes.sample(&Sampler::trilinear(), uv, d);
            assert!(s.du.abs() < 1e-3 && s.dv.abs() < 1e-3, "{uv}: {s:?}");
        }
    }

    #[test]
    fn one_texel_and_flat_maps_have_zero_slopes() {
        for (w, h) in [(1, 1), (5, 3)] {
            let img = Image2D::from_fn(w, h, TexelFormat::R32F, |_, _| Vec4::splat(0.7)).unwrap();
            let slopes = SlopeMap::new(
                &HeightMap::from_image(&img, HeightSource::Red),
                WrapMode::Repeat,
            );
            for t in slopes.texture().image().to_linear() {
                assert_eq!((t.y, t.z), (0.0, 0.0));
            }
        }
    }

    #[test]
    fn bump_normal_respects_handedness_and_scale() {
        // Mirrored u: dP/du = -x. A slope of +1 per u means the surface rises towards -x, so the
        // normal tilts towards +x.
        let n = bump_normal(Vec3::Z, -Vec3::X, Vec3::Y, 1.0, 0.0);
        assert!(
            n.abs_diff_eq(Vec3::new(1.0, 0.0, 1.0).normalize(), 1e-6),
            "{n}"
        );
        // Halving the frame's length doubles the tilt.
        let a = bump_normal(Vec3::Z, Vec3::X * 0.5, Vec3::Y, 0.5, 0.0);
        assert!(
            a.abs_diff_eq(Vec3::new(-1.0, 0.0, 1.0).normalize(), 1e-6),
            "{a}"
        );
        // Degenerate frames leave the normal alone.
        assert_eq!(bump_normal(Vec3::Z, Vec3::ZERO, Vec3::Y, 1.0, 1.0), Vec3::Z);
        assert_eq!(bump_normal(Vec3::Z, Vec3::X, Vec3::X, 1.0, 1.0), Vec3::Z);
    }

    #[test]
    fn huge_slopes_tilt_to_the_tangent_plane() {
        for k in [1e10f32, 1e30, f32::MAX, f32::INFINITY] {
            let n = bump_normal(Vec3::Z, Vec3::X, Vec3::Y, k, 0.0);
            assert!(n.is_finite() && n.is_normalized(), "{k}: {n}");
            assert!(n.abs_diff_eq(-Vec3::X, 1e-6), "{k}: {n}");
        }
    }

    #[test]
    fn normal_map_frames_follow_mirroring() {
        let m = Vec3::new(0.0, 1.0, 1.0).normalize(); // tilted towards +v
        let right = normal_from_tangent_space(Vec3::Z, Vec3::X, Vec3::Y, m);
        let mirrored = normal_from_tangent_space(Vec3::Z, Vec3::X, -Vec3::Y, m);
        assert!(right.abs_diff_eq(Vec3::new(0.0, 1.0, 1.0).normalize(), 1e-6));
        assert!(mirrored.abs_diff_eq(Vec3::new(0.0, -1.0, 1.0).normalize(), 1e-6));
        // No uv frame at all: still a unit normal, tilted by the map's amount.
        let lost = normal_from_tangent_space(Vec3::Z, Vec3::ZERO, Vec3::ZERO, m);
        assert!(lost.is_normalized() && (lost.dot(Vec3::Z) - m.z).abs() < 1e-6);
    }

    #[test]
    fn baked_normal_map_agrees_with_bump_normal() {
        let heights = wave(64, 64);
        let slopes = SlopeMap::new(&heights, WrapMode::Repeat);
        let map = Texture2D::new(bake_normal_map(
            &heights,
            WrapMode::Repeat,
            0.1,
            2.0,
            3.0,
            NormalMapConvention::DirectX,
        ));
        let (pu, pv) = (Vec3::X * 2.0, Vec3::Y * 3.0);
        for i in 0..16 {
            let uv = Vec2::new(i as f32 / 16.0 + 0.01, 0.3);
            let s = slopes.sample(&Sampler::nearest(), uv, Derivatives::ZERO);
            let bumped = bump_normal(Vec3::Z, pu, pv, 0.1 * s.du, 0.1 * s.dv);
            let texel = map.sample_nearest(uv).truncate();
            let mapped = normal_from_tangent_space(
                Vec3::Z,
                pu,
                pv,
                NormalMapConvention::DirectX.decode(texel),
            );
            assert!(
                bumped.abs_diff_eq(mapped, 1e-5),
                "{uv}: {bumped} vs {mapped}"
            );
        }
    }
}
