//! Elliptically weighted average filtering (Greene and Heckbert 1986), following pbrt-v4's
//! `MIPMap::Filter` / `MIPMap::EWA` (Pharr, Jakob and Humphreys, "Physically Based Rendering",
//! 4th ed., section 10.4.4), rewritten here in texel units.
//!
//! In: a footprint (two derivative vectors, the ellipse's conjugate semi-axes). Out: the
//! Gaussian-weighted average of the texels inside the ellipse, blended between two levels.
//!
//! 1. *Order the axes*: `dst0` is the longer vector, `dst1` the shorter (lengths in base texels).
//! 2. *Clamp the eccentricity*: if |dst0| > maxAniso * |dst1|, `dst1` is lengthened to
//!    |dst0| / maxAniso, so that the filter never visits more than about maxAniso texels along
//!    the major axis at its level (the ellipse gets blurrier across, never more costly).
//!    A zero-length minor axis falls back to bilinear at level 0, as pbrt does.
//! 3. *Level of detail from the minor axis*: lod = max(0, log2|dst1|); the two levels floor(lod)
//!    and floor(lod) + 1 are each filtered and blended by the fraction. At or past the last
//!    level the answer is the last level's texel.
//! 4. *Ellipse coefficients* in the level's texel units: A = dt0^2 + dt1^2 + 1,
//!    B = -2 (ds0 dt0 + ds1 dt1), C = ds0^2 + ds1^2 + 1, all divided by F = AC - B^2/4. The "+1"
//!    widens the ellipse by one texel, convolving it with the reconstruction filter, so even a
//!    tiny footprint covers some texel centres.
//! 5. *Scan the bounding box* and weight each texel inside (r^2 = A ds^2 + B ds dt + C dt^2 < 1)
//!    by exp(-alpha r^2) - exp(-alpha), alpha = 2: a Gaussian truncated to zero at the edge.
//!    pbrt reads the weight from a 128-entry table; here it is computed directly.

use crate::Image2D;
use crate::Texture2D;
use crate::filter::{Addressing, bilinear};
use crate::sampler::Sampler;
use crate::texture::StFootprint;
use crate::wrap::sanitize;
use nyquist_math::glam::{Vec2, Vec4};

/// Gaussian falloff of the EWA weights (pbrt's `alpha`).
pub const ALPHA: f32 = 2.0;

/// Largest number of texels scanned per axis of the bounding box at one level: a guard that
/// only binds for extreme inputs, since the eccentricity clamp keeps the box near
/// 2 * maxAniso texels.
const MAX_SCAN: i64 = 256;

/// The EWA weight of squared radius `r2` (0 at r2 = 1).
#[inline]
pub fn weight(r2: f32) -> f32 {
    (-ALPHA * r2).exp() - (-ALPHA).exp()
}

/// The EWA lookup.
pub(crate) fn sample(tex: &Texture2D, sampler: &Sampler, fp: &StFootprint) -> Vec4 {
    let texels = Vec2::new(tex.width() as f32, tex.height() as f32);
    // 1. Order the axes (compared in base texels).
    let (mut dst0, mut dst1) = (fp.dx, fp.dy);
    if (dst0 * texels).length_squared() < (dst1 * texels).length_squared() {
        std::mem::swap(&mut dst0, &mut dst1);
    }
    let longer = (dst0 * texels).length();
    let mut shorter = (dst1 * texels).length();
    // 2. Clamp the eccentricity.
    let max_aniso = sampler.anisotropy_limit();
    if shorter * max_aniso < longer && shorter > 0.0 {
        let scale = longer / (shorter * max_aniso);
        dst1 *= scale;
        shorter *= scale;
    }
    if shorter == 0.0 || !shorter.is_finite() && !longer.is_finite() {
        return bilinear(tex.image(), fp.st, &sampler.addressing);
    }
    // 3. Level of detail from the minor axis.
    let last = tex.level_count() - 1;
    let lod = sampler.lod.apply(shorter.log2()).max(0.0);
    if lod >= last as f32 {
        return bilinear(tex.level(last), fp.st, &sampler.addressing);
    }
    let ilod = lod.floor() as usize;
    let c0 = ewa_level(tex.level(ilod), fp.st, dst0, dst1, &sampler.addressing);
    let frac = lod - ilod as f32;
    if frac == 0.0 {
        return c0;
    }
    c0.lerp(
        ewa_level(tex.level(ilod + 1), fp.st, dst0, dst1, &sampler.addressing),
        frac,
    )
}

/// EWA over one level: `st` and the axes in normalized coordinates.
fn ewa_level(level: &Image2D, st: Vec2, dst0: Vec2, dst1: Vec2, addr: &Addressing) -> Vec4 {
    // Convert to this level's texel units (texel centres at integers after the -0.5).
    let res = Vec2::new(level.width() as f32, level.height() as f32);
    let s = sanitize(st.x) * res.x - 0.5;
    let t = sanitize(st.y) * res.y - 0.5;
    let (d0, d1) = (dst0 * res, dst1 * res);
    // 4. Ellipse coefficients.
    let mut a = d0.y * d0.y + d1.y * d1.y + 1.0;
    let mut b = -2.0 * (d0.x * d0.y + d1.x * d1.y);
    let mut c = d0.x * d0.x + d1.x * d1.x + 1.0;
    let inv_f = 1.0 / (a * c - b * b * 0.25);
    a *= inv_f;
    b *= inv_f;
    c *= inv_f;
    // The ellipse's bounding box.
    let det = -b * b + 4.0 * a * c;
    let inv_det = 1.0 / det;
    let (u_sqrt, v_sqrt) = ((det * c).max(0.0).sqrt(), (a * det).max(0.0).sqrt());
    let half_s = (2.0 * inv_det * u_sqrt).min(MAX_SCAN as f32);
    let half_t = (2.0 * inv_det * v_sqrt).min(MAX_SCAN as f32);
    if !(half_s.is_finite() && half_t.is_finite()) {
        return bilinear(level, st, addr);
    }
    let (s0, s1) = ((s - half_s).ceil() as i64, (s + half_s).floor() as i64);
    let (t0, t1) = ((t - half_t).ceil() as i64, (t + half_t).floor() as i64);
    // 5. Scan and weight.
    let mut sum = Vec4::ZERO;
    let mut sum_weights = 0.0f32;
    for it in t0..=t1 {
        let tt = it as f32 - t;
        for is in s0..=s1 {
            let ss = is as f32 - s;
            let r2 = a * ss * ss + b * ss * tt + c * tt * tt;
            if r2 < 1.0 {
                let w = weight(r2);
                sum += w * addr.texel(level, is, it);
                sum_weights += w;
            }
        }
    }
    if sum_weights > 0.0 {
        sum / sum_weights
    } else {
        bilinear(level, st, addr)
    }
}
