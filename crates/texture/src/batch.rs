//! Eight lookups at a time through the general sampler, equal to [`Texture2D::sample`] to the
//! bit.
//!
//! In: a texture, a [`Sampler`], eight (u, v) and their derivatives in lanes. Out: the linear
//! RGB of each lookup, channel by channel in lanes (a shader that reads alpha calls the scalar
//! API).
//!
//! The fast form covers what renderers use most: 8-bit RGBA textures (sRGB or linear) under
//! bilinear magnification and minification, any mip mode, isotropic or anisotropic footprints,
//! any wrap mode. Each lane goes through exactly the IEEE operations of the scalar path, in its
//! order, so the results are the scalar ones bit for bit (tested); what changes is that the
//! address arithmetic and the three lerps run on whole lanes, and the per-texel work is a load
//! and a table lookup instead of a call through the format dispatch. Everything else (bicubic,
//! other texel formats, ripmaps, summed-area tables, EWA, texel coordinates beyond 2^21) takes
//! the scalar path lane by lane, which is the same function, so the results agree there too.
//!
//! Anisotropic lanes may need different probe counts: the probes are taken in rounds, lane `k`
//! taking part in the rounds below its own count, so the round count is the largest in the
//! batch. Neighbouring pixels have similar footprints, and the waste stays small.

use crate::aniso;
use crate::fast::floor_i32;
use crate::filter::Addressing;
use crate::format::{TexelFormat, srgb8_table};
use crate::lod::Derivatives;
use crate::sampler::{Filter, Footprint, MipMode, Sampler};
use crate::texture::{StFootprint, sanitize_derivative};
use crate::wrap::{WrapMode, sanitize, wrap_index};
use crate::{Image2D, Texture2D};
use nyquist_math::glam::Vec2;

/// Eight values of one quantity.
type L8 = [f32; 8];

/// Eight texture lookups: lane `k` is `tex.sample(sampler, (u[k], v[k]), d[k]).truncate()`, to
/// the bit, as three channel arrays.
///
/// `d` holds the derivatives as lanes in the order du/dx, dv/dx, du/dy, dv/dy.
///
/// ```
/// use nyquist_texture::glam::{Vec2, Vec4};
/// use nyquist_texture::{Derivatives, Image2D, Sampler, TexelFormat, Texture2D, batch::sample8_rgb};
/// let img = Image2D::from_fn(16, 16, TexelFormat::Rgba8Srgb, |x, y| {
///     Vec4::new(x as f32 / 15.0, y as f32 / 15.0, 0.5, 1.0)
/// })
/// .unwrap();
/// let tex = Texture2D::new(img);
/// let s = Sampler::anisotropic(16.0);
/// let u: [f32; 8] = std::array::from_fn(|k| 0.1 * k as f32);
/// let v = [0.3; 8];
/// let d = [[0.2; 8], [0.0; 8], [0.0; 8], [0.01; 8]];
/// let c = sample8_rgb(&tex, &s, &u, &v, &d);
/// let one = tex.sample(&s, Vec2::new(u[5], v[5]), Derivatives { dudx: 0.2, dvdx: 0.0, dudy: 0.0, dvdy: 0.01 });
/// assert_eq!([c[0][5], c[1][5], c[2][5]], [one.x, one.y, one.z]);
/// ```
#[inline]
pub fn sample8_rgb(tex: &Texture2D, sampler: &Sampler, u: &L8, v: &L8, d: &[L8; 4]) -> [L8; 3] {
    let fast = tex.image().rgba8().is_some()
        && sampler.mag_filter == Filter::Bilinear
        && sampler.min_filter == Filter::Bilinear
        && matches!(
            sampler.footprint,
            Footprint::Isotropic | Footprint::Anisotropic
        );
    if !fast {
        let nearest = sampler.mag_filter == Filter::Nearest
            && sampler.min_filter == Filter::Nearest
            && sampler.mip_mode == MipMode::None
            && sampler.footprint == Footprint::Isotropic;
        if nearest {
            // Magnified or minified, the nearest texel of the base level: no footprint needed.
            let mut out = [[0.0f32; 8]; 3];
            for k in 0..8 {
                let st = sampler.v_axis.to_st(Vec2::new(u[k], v[k]));
                let c = crate::filter::nearest(tex.image(), st, &sampler.addressing);
                (out[0][k], out[1][k], out[2][k]) = (c.x, c.y, c.z);
            }
            return out;
        }
        return scalar(tex, sampler, u, v, d);
    }
    // The footprint of each lane, as `Texture2D::sample` forms it.
    let axis = sampler.v_axis;
    let fp: [StFootprint; 8] = std::array::from_fn(|k| StFootprint {
        st: axis.to_st(Vec2::new(u[k], v[k])),
        dx: axis
            .to_st_vector(Vec2::new(d[0][k], d[1][k]))
            .map(sanitize_derivative),
        dy: axis
            .to_st_vector(Vec2::new(d[2][k], d[3][k]))
            .map(sanitize_derivative),
    });
    let s: L8 = std::array::from_fn(|k| fp[k].st.x);
    let t: L8 = std::array::from_fn(|k| fp[k].st.y);
    if sampler.footprint == Footprint::Isotropic {
        let lambda = std::array::from_fn(|k| sampler.lod.apply(tex.lambda(&fp[k])));
        return isotropic8(tex, sampler, &s, &t, &lambda);
    }
    // Anisotropic: `aniso::sample`, lane by lane, its probes in rounds.
    let limit = sampler.anisotropy_limit();
    let probes: [(u32, Vec2, f32); 8] =
        std::array::from_fn(|k| aniso::probes(&fp[k], tex.width(), tex.height(), limit));
    let lambda: L8 = std::array::from_fn(|k| sampler.lod.apply(probes[k].2));
    let rounds = probes.iter().map(|p| p.0).max().unwrap_or(1);
    if rounds == 1 {
        return isotropic8(tex, sampler, &s, &t, &lambda);
    }
    let mut single = [[0.0f32; 8]; 3];
    let mut sum = [[0.0f32; 8]; 3];
    for i in 0..rounds {
        let mut ps = s;
        let mut pt = t;
        for k in 0..8 {
            let (n, major, _) = probes[k];
            if n > 1 {
                let offset = (i as f32 + 0.5) / n as f32 - 0.5;
                let p = fp[k].st + major * offset;
                (ps[k], pt[k]) = (p.x, p.y);
            }
        }
        let c = isotropic8(tex, sampler, &ps, &pt, &lambda);
        for k in 0..8 {
            let n = probes[k].0;
            for ch in 0..3 {
                if n == 1 && i == 0 {
                    single[ch][k] = c[ch][k];
                } else if i < n {
                    sum[ch][k] += c[ch][k];
                }
            }
        }
    }
    let mut out = [[0.0f32; 8]; 3];
    for k in 0..8 {
        let n = probes[k].0;
        for ch in 0..3 {
            out[ch][k] = if n == 1 {
                single[ch][k]
            } else {
                sum[ch][k] / n as f32
            };
        }
    }
    out
}

/// The scalar API lane by lane (formats and filters without a fast form).
fn scalar(tex: &Texture2D, sampler: &Sampler, u: &L8, v: &L8, d: &[L8; 4]) -> [L8; 3] {
    let mut out = [[0.0f32; 8]; 3];
    for k in 0..8 {
        let dk = Derivatives {
            dudx: d[0][k],
            dvdx: d[1][k],
            dudy: d[2][k],
            dvdy: d[3][k],
        };
        let c = tex.sample(sampler, Vec2::new(u[k], v[k]), dk);
        (out[0][k], out[1][k], out[2][k]) = (c.x, c.y, c.z);
    }
    out
}

/// `Texture2D::sample_isotropic` on eight lanes (bilinear within levels, 8-bit RGBA): the
/// level or pair of levels of each lane's lambda, and their blend.
fn isotropic8(tex: &Texture2D, sampler: &Sampler, s: &L8, t: &L8, lambda: &L8) -> [L8; 3] {
    let last = tex.level_count() - 1;
    let mut first = [0usize; 8];
    let mut second = [0usize; 8];
    let mut frac = [0.0f32; 8];
    for k in 0..8 {
        let l = lambda[k];
        if l.is_nan() || l <= 0.0 {
            continue; // magnified: the base level alone
        }
        match sampler.mip_mode {
            MipMode::None => {}
            MipMode::Nearest => {
                first[k] = if l <= 0.5 {
                    0
                } else {
                    ((l + 0.5).ceil() - 1.0).min(last as f32) as usize
                };
            }
            MipMode::Linear => {
                let l = l.min(last as f32);
                // `l.floor()`, exact (0 < l <= last < 2^22), without a libm call.
                let d1 = floor_i32(l) as f32;
                first[k] = d1 as usize;
                second[k] = d1 as usize + 1;
                frac[k] = l - d1;
            }
        }
    }
    let addr = &sampler.addressing;
    let c1 = bilinear8(tex, &first, s, t, addr);
    // frac = 0 on every lane: the scalar path returns the first level alone, and so do we.
    if frac.iter().all(|&f| f == 0.0) {
        return c1;
    }
    let c2 = bilinear8(tex, &second, s, t, addr);
    let mut out = [[0.0f32; 8]; 3];
    for ch in 0..3 {
        for k in 0..8 {
            // `c1.lerp(c2, frac)`; with frac = 0 it is c1 exactly (texels are finite and
            // non-negative), the scalar path's early return.
            out[ch][k] = c1[ch][k] * (1.0 - frac[k]) + c2[ch][k] * frac[k];
        }
    }
    out
}

/// Texel coordinates below this magnitude take the fast address arithmetic (exact `floor`).
const FAST_RANGE: f32 = 2_097_152.0; // 2^21

/// `filter::bilinear` on eight lanes, lane `k` in level `level[k]` of `tex` (8-bit RGBA).
fn bilinear8(tex: &Texture2D, level: &[usize; 8], s: &L8, t: &L8, addr: &Addressing) -> [L8; 3] {
    let srgb = tex.image().format() == TexelFormat::Rgba8Srgb;
    if level.iter().all(|&l| l == level[0]) {
        // The common case in a coherent run: one level, whose constants every lane shares.
        let img = tex.level(level[0]);
        bilinear8_in(|_| img, s, t, addr, srgb)
    } else {
        let img: [&Image2D; 8] = std::array::from_fn(|k| tex.level(level[k]));
        bilinear8_in(|k| img[k], s, t, addr, srgb)
    }
}

/// `filter::bilinear` on eight lanes, lane `k` in image `img(k)`.
#[inline(always)]
fn bilinear8_in<'a>(
    img: impl Fn(usize) -> &'a Image2D,
    s: &L8,
    t: &L8,
    addr: &Addressing,
    srgb: bool,
) -> [L8; 3] {
    let mut x = [0.0f32; 8];
    let mut y = [0.0f32; 8];
    for k in 0..8 {
        x[k] = sanitize(s[k]) * img(k).width() as f32 - 0.5;
        y[k] = sanitize(t[k]) * img(k).height() as f32 - 0.5;
    }
    let in_range = x.iter().chain(&y).all(|c| c.abs() < FAST_RANGE);
    if !in_range {
        let mut out = [[0.0f32; 8]; 3];
        for k in 0..8 {
            let c = crate::filter::bilinear(img(k), Vec2::new(s[k], t[k]), addr);
            (out[0][k], out[1][k], out[2][k]) = (c.x, c.y, c.z);
        }
        return out;
    }
    let mut a = [0.0f32; 8];
    let mut b = [0.0f32; 8];
    let mut i0 = [0i32; 8];
    let mut j0 = [0i32; 8];
    for k in 0..8 {
        (i0[k], j0[k]) = (floor_i32(x[k]), floor_i32(y[k]));
        a[k] = (x[k] - i0[k] as f32).clamp(0.0, 1.0);
        b[k] = (y[k] - j0[k] as f32).clamp(0.0, 1.0);
    }
    // Texels 00, 10, 01, 11 of each lane, linear RGB.
    let mut texel = [[[0.0f32; 8]; 3]; 4];
    let lut = srgb8_table();
    let border = [addr.border.x, addr.border.y, addr.border.z];
    let decode = |[r, g, bl, _]: [u8; 4]| -> [f32; 3] {
        if srgb {
            [lut[r as usize], lut[g as usize], lut[bl as usize]]
        } else {
            [r, g, bl].map(|c| f32::from(c) / 255.0)
        }
    };
    for k in 0..8 {
        let im = img(k);
        let texels = im.rgba8().unwrap_or(&[]);
        let (w, h) = (im.width(), im.height());
        let xs = [i0[k], i0[k] + 1].map(|i| wrap(i, w, addr.wrap_s));
        let ys = [j0[k], j0[k] + 1].map(|j| wrap(j, h, addr.wrap_t));
        for (q, (xi, yi)) in [(0, 0), (1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
            let rgb = match (xs[xi], ys[yi]) {
                (Some(tx), Some(ty)) => {
                    let i = ty as usize * w as usize + tx as usize;
                    decode(texels.get(i).copied().unwrap_or_default())
                }
                _ => border,
            };
            for ch in 0..3 {
                texel[q][ch][k] = rgb[ch];
            }
        }
    }
    let mut out = [[0.0f32; 8]; 3];
    for ch in 0..3 {
        for k in 0..8 {
            // Vec4::lerp: `p (1 - w) + q w`.
            let lerp = |p: f32, q: f32, w: f32| p * (1.0 - w) + q * w;
            let top = lerp(texel[0][ch][k], texel[1][ch][k], a[k]);
            let bottom = lerp(texel[2][ch][k], texel[3][ch][k], a[k]);
            out[ch][k] = lerp(top, bottom, b[k]);
        }
    }
    out
}

/// [`wrap_index`] for addresses in i32, with the two common cases first: inside the image,
/// and repeat on a power-of-two side (where `i mod n` is a mask, for negative `i` too).
#[inline(always)]
fn wrap(i: i32, n: u32, mode: WrapMode) -> Option<u32> {
    if (i as u32) < n {
        return Some(i as u32);
    }
    if mode == WrapMode::Repeat && n.is_power_of_two() {
        return Some((i & (n as i32 - 1)) as u32);
    }
    wrap_index(i64::from(i), n, mode)
}
