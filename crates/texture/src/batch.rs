//! Eight lookups at a time through the general sampler, equal to [`Texture2D::sample`] to the
//! bit.
//!
//! In: a texture, a [`Sampler`], eight (u, v) and their derivatives in lanes. Out: the linear
//! RGB of each lookup, channel by channel in lanes (a shader that reads alpha calls the scalar
//! API).
//!
//! The fast form covers what renderers use most: 8-bit RGBA textures (sRGB or linear) and
//! 16-bit float RGBA ones (environment maps) under bilinear magnification and minification,
//! any mip mode, isotropic or anisotropic footprints, any wrap mode. Each lane goes through
//! exactly the IEEE operations of the scalar path, in its order, so the results are the scalar
//! ones bit for bit (tested); what changes is that the footprints, the level of detail
//! ([`crate::lod::log2`], which the scalar path uses too), the address arithmetic and the three
//! lerps run on whole lanes, and the texels are gathered. The fast form is compiled twice and
//! picked at run time (`nyquist_simd::dispatch`): with AVX2, FMA and F16C the texels of a footprint's
//! row are one pair (`vpgatherdq`) where the footprint lies inside the image, lanes on two
//! levels take one gather per level, the sRGB table is gathered, an 8-bit unorm channel
//! `c / 255` is a multiply and an exact FMA correction instead of a division, and a 16-bit
//! float texel is one 8-byte gather decoded by `vcvtph2ps`; `NYQUIST_SIMD=portable` asks
//! for the portable copy. Everything else (bicubic, other texel formats, ripmaps, summed-area
//! tables, EWA, texel coordinates beyond 2^21) takes the scalar path lane by lane, which is the
//! same function, so the results agree there too.
//!
//! Anisotropic lanes may need different probe counts: the probes are taken in rounds, lane `k`
//! taking part in the rounds below its own count, so the round count is the largest in the
//! batch. Neighbouring pixels have similar footprints, and the waste stays small.

use crate::aniso;
use crate::filter::Addressing;
use crate::format::{TexelFormat, srgb8_table};
use crate::lod::Derivatives;
use crate::sampler::{Filter, Footprint, MipMode, Sampler};
use crate::texture::{StFootprint, sanitize_derivative};
use crate::wrap::{WrapMode, sanitize, wrap_index};
use crate::{Image2D, Texture2D};
use nyquist_math::glam::Vec2;
use nyquist_simd::{Isa, Level, Task, dispatch};

/// Eight values of one quantity.
type L8 = [f32; 8];

/// floor(x) as i32 for |x| < 2^22, exactly; x is clamped to that range first (texel
/// coordinates beyond four million texels are clamped there), and NaN counts as its lower end.
///
/// No conversion instruction and no libm call: adding 1.5 * 2^23 to the clamped x leaves a float
/// in [2^23, 2^24), where the step is 1, so the sum is x rounded to an integer (to nearest) and
/// its bits minus the constant's bits are that integer. All plain float and integer lane
/// operations, so eight lanes are a handful of vector instructions.
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    const LIMIT: f32 = 4_194_303.0; // 2^22 - 1
    const MAGIC: f32 = 12_582_912.0; // 1.5 * 2^23
    // max/min rather than clamp: clamp keeps NaN.
    #[allow(clippy::manual_clamp)]
    let x = x.max(-LIMIT).min(LIMIT);
    let r = x + MAGIC;
    let nearest = (r.to_bits() as i32).wrapping_sub(MAGIC.to_bits() as i32);
    nearest - i32::from(r - MAGIC > x)
}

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
    if takes_fast_form(tex, sampler) {
        dispatch(
            Level::detect(),
            Lookup8 {
                tex,
                sampler,
                u,
                v,
                d,
            },
        )
    } else {
        other8(tex, sampler, u, v, d)
    }
}

/// Whether [`sample8_rgb`] filters `tex` under `sampler` in lanes (8-bit or half-float RGBA
/// texels under bilinear filters, isotropic or anisotropic footprints), the form that reads a
/// texture's decoded levels ([`Texture2D::build_decoded`]) when it keeps them.
pub fn takes_fast_form(tex: &Texture2D, sampler: &Sampler) -> bool {
    (tex.image().rgba8().is_some() || tex.image().rgba16f().is_some())
        && tex.image().texel_count() <= 1 << 30
        && sampler.mag_filter == Filter::Bilinear
        && sampler.min_filter == Filter::Bilinear
        && matches!(
            sampler.footprint,
            Footprint::Isotropic | Footprint::Anisotropic
        )
}

/// The lookups without a fast form: nearest texels of the base level, or the scalar API lane
/// by lane.
fn other8(tex: &Texture2D, sampler: &Sampler, u: &L8, v: &L8, d: &[L8; 4]) -> [L8; 3] {
    let nearest = sampler.mag_filter == Filter::Nearest
        && sampler.min_filter == Filter::Nearest
        && sampler.mip_mode == MipMode::None
        && sampler.footprint == Footprint::Isotropic;
    let mut out = [[0.0f32; 8]; 3];
    for k in 0..8 {
        let c = if nearest {
            // Magnified or minified, the nearest texel of the base level: no footprint needed.
            let st = sampler.v_axis.to_st(Vec2::new(u[k], v[k]));
            crate::filter::nearest(tex.image(), st, &sampler.addressing)
        } else {
            let dk = Derivatives {
                dudx: d[0][k],
                dvdx: d[1][k],
                dudy: d[2][k],
                dvdy: d[3][k],
            };
            tex.sample(sampler, Vec2::new(u[k], v[k]), dk)
        };
        (out[0][k], out[1][k], out[2][k]) = (c.x, c.y, c.z);
    }
    out
}

/// The fast form's arguments: one [`Task`], compiled once per instruction set.
#[derive(Clone, Copy)]
struct Lookup8<'a> {
    tex: &'a Texture2D,
    sampler: &'a Sampler,
    u: &'a L8,
    v: &'a L8,
    d: &'a [L8; 4],
}

impl Task for Lookup8<'_> {
    type Output = [L8; 3];

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> [L8; 3] {
        let Self {
            tex,
            sampler,
            u,
            v,
            d,
        } = self;
        // The footprint of lane `k`, as `Texture2D::sample` forms it (built where it is used,
        // so that the lanes stay in vectors).
        let axis = sampler.v_axis;
        let fp = |k: usize| StFootprint {
            st: axis.to_st(Vec2::new(u[k], v[k])),
            dx: axis
                .to_st_vector(Vec2::new(d[0][k], d[1][k]))
                .map(sanitize_derivative),
            dy: axis
                .to_st_vector(Vec2::new(d[2][k], d[3][k]))
                .map(sanitize_derivative),
        };
        if sampler.footprint == Footprint::Isotropic {
            let s: L8 = std::array::from_fn(|k| fp(k).st.x);
            let t: L8 = std::array::from_fn(|k| fp(k).st.y);
            let lambda = std::array::from_fn(|k| sampler.lod.apply(tex.lambda(&fp(k))));
            return isotropic8(isa, tex, sampler, &s, &t, &lambda);
        }
        anisotropic8(isa, tex, sampler, &std::array::from_fn(fp))
    }
}

/// Whether every lane holds the same value (without an early exit, so that it stays one
/// vector compare).
#[inline(always)]
fn all_same<T: Copy + PartialEq>(a: &[T; 8]) -> bool {
    a.iter().fold(true, |same, &x| same & (x == a[0]))
}

/// `aniso::sample`, lane by lane, its probes in rounds.
#[inline(always)]
fn anisotropic8<I: Isa>(
    isa: I,
    tex: &Texture2D,
    sampler: &Sampler,
    fp: &[StFootprint; 8],
) -> [L8; 3] {
    let s: L8 = std::array::from_fn(|k| fp[k].st.x);
    let t: L8 = std::array::from_fn(|k| fp[k].st.y);
    let limit = sampler.anisotropy_limit();
    let probes: [(u32, Vec2, f32); 8] =
        std::array::from_fn(|k| aniso::probes(&fp[k], tex.width(), tex.height(), limit));
    let lambda: L8 = std::array::from_fn(|k| sampler.lod.apply(probes[k].2));
    let rounds = probes.iter().map(|p| p.0).max().unwrap_or(1);
    if rounds == 1 {
        return isotropic8(isa, tex, sampler, &s, &t, &lambda);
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
        let c = isotropic8(isa, tex, sampler, &ps, &pt, &lambda);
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

/// `Texture2D::sample_isotropic` on eight lanes (bilinear within levels, 8-bit RGBA): the
/// level or pair of levels of each lane's lambda, and their blend.
#[inline(always)]
fn isotropic8<I: Isa>(
    isa: I,
    tex: &Texture2D,
    sampler: &Sampler,
    s: &L8,
    t: &L8,
    lambda: &L8,
) -> [L8; 3] {
    let last = (tex.level_count() - 1) as f32;
    let mut first = [0u32; 8];
    let mut second = [0u32; 8];
    let mut frac = [0.0f32; 8];
    // Magnified lanes (lambda <= 0 or NaN) read the base level alone.
    match sampler.mip_mode {
        MipMode::None => {}
        MipMode::Nearest => {
            for k in 0..8 {
                let l = lambda[k];
                // Level ceil(lambda + 1/2) - 1, at most the last.
                let d = ((l + 0.5).ceil() - 1.0).min(last);
                first[k] = if l > 0.5 { d as u32 } else { 0 };
            }
        }
        MipMode::Linear => {
            for k in 0..8 {
                let l = lambda[k].min(last);
                // `l.floor()`, exact (0 < l <= last < 2^22), without a libm call.
                let d1 = floor_i32(l);
                let minified = lambda[k] > 0.0;
                first[k] = if minified { d1 as u32 } else { 0 };
                second[k] = if minified { d1 as u32 + 1 } else { 0 };
                frac[k] = if minified { l - d1 as f32 } else { 0.0 };
            }
        }
    }
    let addr = &sampler.addressing;
    let c1 = bilinear8(isa, tex, &first, s, t, addr);
    // frac = 0 on every lane: the scalar path returns the first level alone, and so do we.
    if all_same(&frac) && frac[0] == 0.0 {
        return c1;
    }
    // A lane with frac = 0 keeps its first level's value, whatever it reads in the second:
    // let it read the level another lane reads, so that the lanes more often share one.
    let shared = (0..8).find(|&k| frac[k] != 0.0).map_or(0, |k| second[k]);
    for k in 0..8 {
        if frac[k] == 0.0 {
            second[k] = shared;
        }
    }
    let c2 = bilinear8(isa, tex, &second, s, t, addr);
    let mut out = [[0.0f32; 8]; 3];
    for ch in 0..3 {
        for k in 0..8 {
            // `c1.lerp(c2, frac)`, or c1 alone where frac = 0 (the scalar path's early return).
            let lerp = c1[ch][k] * (1.0 - frac[k]) + c2[ch][k] * frac[k];
            out[ch][k] = if frac[k] == 0.0 { c1[ch][k] } else { lerp };
        }
    }
    out
}

/// Texel coordinates below this magnitude take the fast address arithmetic (exact `floor`).
const FAST_RANGE: f32 = 2_097_152.0; // 2^21

/// The texels of an image of the fast form, one implementation per texel format so that the
/// format is decided once per lookup batch, not per gather.
trait Texels<'a>: Copy {
    /// The linear RGB of texels `at[q]` (clamped to the image) for the four corners q of
    /// each lane's footprint. `pairs`: every lane's `at[1]` is `at[0] + 1` and its `at[3]` is
    /// `at[2] + 1`, so that each row's two texels may be read as one pair.
    fn corners<I: Isa>(self, isa: I, at: &[[u32; 8]; 4], pairs: bool) -> [[L8; 3]; 4];
}

/// 8-bit RGBA texels, sRGB-encoded or linear.
#[derive(Clone, Copy)]
struct Rgba8<'a> {
    texels: &'a [[u8; 4]],
    srgb: bool,
}

impl<'a> Rgba8<'a> {
    /// The texels of `img`, an 8-bit RGBA image (another reads as one black texel).
    #[inline(always)]
    fn of(img: &'a Image2D) -> Self {
        Rgba8 {
            texels: img.rgba8().unwrap_or(&[[0; 4]]),
            srgb: img.format() == TexelFormat::Rgba8Srgb,
        }
    }
}

impl<'a> Texels<'a> for Rgba8<'a> {
    #[inline(always)]
    fn corners<I: Isa>(self, isa: I, at: &[[u32; 8]; 4], pairs: bool) -> [[L8; 3]; 4] {
        let Rgba8 { texels, srgb } = self;
        // Inside the image, the two texels of a row are neighbours in memory, read as one
        // pair.
        let t: [[u32; 8]; 4] = if pairs && texels.len() >= 2 {
            let [t00, t10] = isa.gather_pairs(texels, &at[0]);
            let [t01, t11] = isa.gather_pairs(texels, &at[2]);
            [t00, t10, t01, t11]
        } else {
            [
                isa.gather(texels, &at[0]),
                isa.gather(texels, &at[1]),
                isa.gather(texels, &at[2]),
                isa.gather(texels, &at[3]),
            ]
        };
        let lut = srgb8_table();
        let mut texel = [[[0.0f32; 8]; 3]; 4];
        for (t, texel) in t.iter().zip(texel.iter_mut()) {
            for (ch, texel) in texel.iter_mut().enumerate() {
                let mut code = [0u32; 8];
                for k in 0..8 {
                    code[k] = (t[k] >> (8 * ch)) & 0xff;
                }
                *texel = if srgb {
                    isa.lookup(lut, &code)
                } else {
                    isa.unorm8(&code)
                };
            }
        }
        texel
    }
}

/// IEEE binary16 RGBA texels.
#[derive(Clone, Copy)]
struct Rgba16F<'a>(&'a [[u16; 4]]);

impl<'a> Texels<'a> for Rgba16F<'a> {
    #[inline(always)]
    fn corners<I: Isa>(self, isa: I, at: &[[u32; 8]; 4], _pairs: bool) -> [[L8; 3]; 4] {
        let mut texel = [[[0.0f32; 8]; 3]; 4];
        for (at, texel) in at.iter().zip(texel.iter_mut()) {
            let [rg, ba] = isa.gather_halves(self.0, at);
            let mut half = [[0u32; 8]; 3];
            for k in 0..8 {
                half[0][k] = rg[k] & 0xffff;
                half[1][k] = rg[k] >> 16;
                half[2][k] = ba[k] & 0xffff;
            }
            for (texel, half) in texel.iter_mut().zip(&half) {
                *texel = isa.f16_to_f32(half);
            }
        }
        texel
    }
}

/// A level decoded to linear float RGBA ([`Texture2D::build_decoded`]): the values the stored
/// texels decode to, loaded as they are.
#[derive(Clone, Copy)]
struct Decoded<'a>(&'a [[f32; 4]]);

impl<'a> Texels<'a> for Decoded<'a> {
    #[inline(always)]
    fn corners<I: Isa>(self, isa: I, at: &[[u32; 8]; 4], _pairs: bool) -> [[L8; 3]; 4] {
        at.map(|at| isa.rgb_of_texels(self.0, &at))
    }
}

/// The image (or images) that eight lanes read, as [`bilinear8_in`] needs them.
trait Levels {
    /// Lane `k`'s image.
    fn image(&self, k: usize) -> &Image2D;
    /// [`Texels::corners`] of lane `k`'s image, for every lane.
    fn corners<I: Isa>(&self, isa: I, at: &[[u32; 8]; 4], pairs: bool) -> [[L8; 3]; 4];
}

/// One image for every lane: the common case in a coherent run of pixels, where the image's
/// constants are the same in every lane and its texels one gather's base.
struct One<'a, T>(&'a Image2D, T);

impl<'a, T: Texels<'a>> Levels for One<'a, T> {
    #[inline(always)]
    fn image(&self, _: usize) -> &Image2D {
        self.0
    }

    #[inline(always)]
    fn corners<I: Isa>(&self, isa: I, at: &[[u32; 8]; 4], pairs: bool) -> [[L8; 3]; 4] {
        self.1.corners(isa, at, pairs)
    }
}

/// An image per lane (lanes on different levels, usually two): one set of gathers per level,
/// each lane keeping its own level's texels.
struct PerLane<'a, T> {
    level: [u32; 8],
    img: [&'a Image2D; 8],
    texels: [T; 8],
}

impl<'a, T: Texels<'a>> Levels for PerLane<'a, T> {
    #[inline(always)]
    fn image(&self, k: usize) -> &Image2D {
        self.img[k]
    }

    #[inline(always)]
    fn corners<I: Isa>(&self, isa: I, at: &[[u32; 8]; 4], pairs: bool) -> [[L8; 3]; 4] {
        let mut out = [[[0.0f32; 8]; 3]; 4];
        let mut done = [false; 8];
        for k in 0..8 {
            if done[k] {
                continue;
            }
            let got = self.texels[k].corners(isa, at, pairs);
            for j in 0..8 {
                let mine = self.level[j] == self.level[k];
                for q in 0..4 {
                    for ch in 0..3 {
                        out[q][ch][j] = if mine { got[q][ch][j] } else { out[q][ch][j] };
                    }
                }
                done[j] |= mine;
            }
        }
        out
    }
}

/// `filter::bilinear` on eight lanes, lane `k` in level `level[k]` of `tex` (a texture of the
/// fast form, whose levels share the base's format): from its decoded levels where it keeps
/// them, else from the stored texels.
#[inline(always)]
fn bilinear8<I: Isa>(
    isa: I,
    tex: &Texture2D,
    level: &[u32; 8],
    s: &L8,
    t: &L8,
    addr: &Addressing,
) -> [L8; 3] {
    // The decoded levels where they hold every level the lanes read (the base alone when
    // they were made before the pyramid).
    let decoded = tex
        .decoded()
        .filter(|d| d.len() == tex.level_count() || level.iter().all(|&l| l == 0));
    if let Some(decoded) = decoded {
        let last = decoded.len() - 1;
        let of = |l: u32| Decoded(&decoded[(l as usize).min(last)]);
        bilinear8_as(isa, tex, level, s, t, addr, of)
    } else if tex.image().rgba16f().is_some() {
        let of = |l: u32| Rgba16F(tex.level(l as usize).rgba16f().unwrap_or(&[[0; 4]]));
        bilinear8_as(isa, tex, level, s, t, addr, of)
    } else {
        let of = |l: u32| Rgba8::of(tex.level(l as usize));
        bilinear8_as(isa, tex, level, s, t, addr, of)
    }
}

/// [`bilinear8`] for the texels `of(l)` of each level `l`.
#[inline(always)]
fn bilinear8_as<'a, I: Isa, T: Texels<'a>>(
    isa: I,
    tex: &'a Texture2D,
    level: &[u32; 8],
    s: &L8,
    t: &L8,
    addr: &Addressing,
    of: impl Fn(u32) -> T,
) -> [L8; 3] {
    if all_same(level) {
        let img = tex.level(level[0] as usize);
        bilinear8_in(isa, &One(img, of(level[0])), s, t, addr)
    } else {
        let img: [&Image2D; 8] = std::array::from_fn(|k| tex.level(level[k] as usize));
        let lanes = PerLane {
            level: *level,
            img,
            texels: level.map(&of),
        };
        bilinear8_in(isa, &lanes, s, t, addr)
    }
}

/// `filter::bilinear` on eight lanes, lane `k` in image `img.image(k)`.
#[inline(always)]
fn bilinear8_in<I: Isa, L: Levels>(isa: I, img: &L, s: &L8, t: &L8, addr: &Addressing) -> [L8; 3] {
    let w: [u32; 8] = std::array::from_fn(|k| img.image(k).width());
    let h: [u32; 8] = std::array::from_fn(|k| img.image(k).height());
    let mut x = [0.0f32; 8];
    let mut y = [0.0f32; 8];
    let mut in_range = true;
    for k in 0..8 {
        x[k] = sanitize(s[k]) * w[k] as f32 - 0.5;
        y[k] = sanitize(t[k]) * h[k] as f32 - 0.5;
        in_range &= x[k].abs() < FAST_RANGE && y[k].abs() < FAST_RANGE;
    }
    if !in_range {
        let mut out = [[0.0f32; 8]; 3];
        for k in 0..8 {
            let c = crate::filter::bilinear(img.image(k), Vec2::new(s[k], t[k]), addr);
            (out[0][k], out[1][k], out[2][k]) = (c.x, c.y, c.z);
        }
        return out;
    }
    let mut a = [0.0f32; 8];
    let mut b = [0.0f32; 8];
    let mut i0 = [0i32; 8];
    let mut j0 = [0i32; 8];
    let mut inside = true;
    for k in 0..8 {
        (i0[k], j0[k]) = (floor_i32(x[k]), floor_i32(y[k]));
        a[k] = (x[k] - i0[k] as f32).clamp(0.0, 1.0);
        b[k] = (y[k] - j0[k] as f32).clamp(0.0, 1.0);
        // 0 <= i0 and i0 + 1 < w, and the same along t: no wrapping.
        inside &= (i0[k] as u32) < w[k] - 1 && (j0[k] as u32) < h[k] - 1;
    }
    // The addresses of texels 00, 10, 01, 11 of each lane, and which read the border.
    let mut at = [[0u32; 8]; 4];
    let mut border = [[false; 8]; 4];
    let mut any_border = false;
    // Whether every lane's texel 10 follows its texel 00 in memory (and 11 follows 01).
    let mut pairs = inside;
    if inside {
        for k in 0..8 {
            let row = j0[k] as u32 * w[k] + i0[k] as u32;
            at[0][k] = row;
            at[1][k] = row + 1;
            at[2][k] = row + w[k];
            at[3][k] = row + w[k] + 1;
        }
    } else if let (Some((x0, x1)), Some((y0, y1))) =
        (axis8(&i0, &w, addr.wrap_s), axis8(&j0, &h, addr.wrap_t))
    {
        // Repeat or clamp to edge on each axis (tiled textures, environment maps): on whole
        // lanes, without a division.
        pairs = true;
        for k in 0..8 {
            let (r0, r1) = (y0[k] * w[k], y1[k] * w[k]);
            at[0][k] = r0 + x0[k];
            at[1][k] = r0 + x1[k];
            at[2][k] = r1 + x0[k];
            at[3][k] = r1 + x1[k];
            pairs &= x1[k] == x0[k] + 1;
        }
    } else {
        for k in 0..8 {
            // Written out rather than as `[..].map(..)`: LLVM leaves an array map's closure
            // as a call, compiled for the baseline instead of the caller's SIMD level.
            let xs = [
                wrap(i0[k], w[k], addr.wrap_s),
                wrap(i0[k] + 1, w[k], addr.wrap_s),
            ];
            let ys = [
                wrap(j0[k], h[k], addr.wrap_t),
                wrap(j0[k] + 1, h[k], addr.wrap_t),
            ];
            for (q, (xi, yi)) in [(0, 0), (1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
                match (xs[xi], ys[yi]) {
                    (Some(tx), Some(ty)) => at[q][k] = ty * w[k] + tx,
                    _ => (border[q][k], any_border) = (true, true),
                }
            }
        }
    }
    let border_rgb = [addr.border.x, addr.border.y, addr.border.z];
    // Texels 00, 10, 01, 11 of each lane, linear RGB.
    let mut texel = img.corners(isa, &at, pairs);
    if any_border {
        for (q, texel) in texel.iter_mut().enumerate() {
            for ch in 0..3 {
                for k in 0..8 {
                    if border[q][k] {
                        texel[ch][k] = border_rgb[ch];
                    }
                }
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

/// The texel columns (or rows) `i` and `i + 1` of eight lanes brought into `0..n` by `mode`
/// as [`wrap_index`] brings them, for the modes that have a lane form: repeat ([`repeat8`])
/// and clamp to edge. `None` for the others (mirrored repeat, the border).
#[inline(always)]
fn axis8(i: &[i32; 8], n: &[u32; 8], mode: WrapMode) -> Option<([u32; 8], [u32; 8])> {
    match mode {
        WrapMode::Repeat => Some(repeat8(i, n)),
        WrapMode::ClampToEdge => {
            let mut r0 = [0u32; 8];
            let mut r1 = [0u32; 8];
            for k in 0..8 {
                let last = n[k] as i32 - 1;
                r0[k] = i[k].max(0).min(last) as u32;
                r1[k] = i[k].wrapping_add(1).max(0).min(last) as u32;
            }
            Some((r0, r1))
        }
        WrapMode::MirroredRepeat | WrapMode::ClampToBorder => None,
    }
}

/// `i mod n` and `(i + 1) mod n` on eight lanes, Euclidean as [`wrap_index`] repeats, for
/// `|i| <= 2^21 + 1` (what [`FAST_RANGE`] leaves) and `1 <= n < 2^31`, without an integer
/// division: the f32 quotient `i / n` is within a quarter of the exact one, so its floor is off
/// by at most one, and one correction each way puts the remainder in `0..n`.
#[inline(always)]
fn repeat8(i: &[i32; 8], n: &[u32; 8]) -> ([u32; 8], [u32; 8]) {
    let mut r0 = [0u32; 8];
    let mut r1 = [0u32; 8];
    for k in 0..8 {
        let nk = n[k] as i32;
        let q = floor_i32(i[k] as f32 / n[k] as f32);
        let r = i[k].wrapping_sub(q.wrapping_mul(nk));
        let r = if r < 0 { r.wrapping_add(nk) } else { r };
        let r = if r >= nk { r.wrapping_sub(nk) } else { r };
        r0[k] = r as u32;
        r1[k] = if r.wrapping_add(1) == nk {
            0
        } else {
            r as u32 + 1
        };
    }
    (r0, r1)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The lane decode of binary16 equals the scalar one for all 65536 bit patterns, at every
    /// level of this CPU.
    #[test]
    fn every_half_decodes_as_the_scalar_decode() {
        #[derive(Clone)]
        struct Halves;
        impl Task for Halves {
            type Output = Vec<f32>;
            fn run<I: Isa>(self, isa: I) -> Vec<f32> {
                (0..0x1_0000u32 / 8)
                    .flat_map(|j| isa.f16_to_f32(&std::array::from_fn(|k| 8 * j + k as u32)))
                    .collect()
            }
        }
        for got in nyquist_simd::dispatch_each(Level::cpu(), Halves) {
            for (h, got) in got.iter().enumerate() {
                let want = crate::format::f16_bits_to_f32(h as u16);
                assert_eq!(got.to_bits(), want.to_bits(), "{h:#06x}");
            }
        }
    }

    /// Clamping on lanes equals `wrap_index`'s clamp to edge, and the modes without a lane
    /// form have none.
    #[test]
    fn axis8_clamps_as_wrap_index() {
        let limit = (1 << 21) + 1;
        for n in [1u32, 2, 3, 64, 1000, 1 << 30] {
            let m = n as i32;
            let cases = [-limit, -2, -1, 0, 1, m - 2, m - 1, m, m + 1, limit];
            for chunk in cases.chunks(8) {
                let mut i = [0i32; 8];
                i[..chunk.len()].copy_from_slice(chunk);
                let (r0, r1) = axis8(&i, &[n; 8], WrapMode::ClampToEdge).unwrap();
                for k in 0..8 {
                    let want = |i: i32| wrap_index(i64::from(i), n, WrapMode::ClampToEdge);
                    assert_eq!(Some(r0[k]), want(i[k]), "{} in {n}", i[k]);
                    assert_eq!(Some(r1[k]), want(i[k] + 1), "{} + 1 in {n}", i[k]);
                }
            }
        }
        for mode in [WrapMode::MirroredRepeat, WrapMode::ClampToBorder] {
            assert!(axis8(&[0; 8], &[4; 8], mode).is_none());
        }
    }

    /// The division-free repeat equals `rem_euclid` for every size class (1, odd, powers of two,
    /// near 2^24 where f32 stops holding integers, the largest side the fast form takes) at
    /// the ends of its range, around every multiple of the size in it, and at random.
    #[test]
    fn repeat8_is_the_euclidean_remainder() {
        let limit = (1 << 21) + 1;
        let sizes = [
            1u32,
            2,
            3,
            5,
            7,
            37,
            64,
            1000,
            4095,
            65_537,
            (1 << 24) - 3,
            1 << 24,
            (1 << 24) + 1,
            1 << 30,
        ];
        let mut seed = 0x2545_f491u32;
        for &n in &sizes {
            let mut cases: Vec<i32> = vec![0, 1, -1, limit, -limit, limit - 1, 1 - limit];
            let m = i64::from(n);
            let mut k = -(i64::from(limit) / m) - 1;
            while k * m <= i64::from(limit) + m && cases.len() < 20_000 {
                for d in -2..=2 {
                    let i = k * m + d;
                    if i.abs() <= i64::from(limit) {
                        cases.push(i as i32);
                    }
                }
                k += 1;
            }
            for _ in 0..2000 {
                seed ^= seed << 13;
                seed ^= seed >> 17;
                seed ^= seed << 5;
                cases.push((seed % (2 * limit as u32 + 1)) as i32 - limit);
            }
            for chunk in cases.chunks(8) {
                let mut i = [0i32; 8];
                i[..chunk.len()].copy_from_slice(chunk);
                let (r0, r1) = repeat8(&i, &[n; 8]);
                for k in 0..8 {
                    let want = i64::from(i[k]).rem_euclid(m) as u32;
                    let next = (i64::from(i[k]) + 1).rem_euclid(m) as u32;
                    assert_eq!((r0[k], r1[k]), (want, next), "{} mod {n}", i[k]);
                }
            }
        }
    }

    /// The conversion-free floor equals `f32::floor` wherever it promises to, and clamps beyond.
    #[test]
    fn floor_i32_is_floor_within_range() {
        let limit = 4_194_303.0f32;
        let mut cases = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            0.999_999_94,
            -0.999_999_94,
            limit,
        ];
        cases.extend([
            -limit,
            2_097_151.5,
            -2_097_151.5,
            1e-30,
            -1e-30,
            123.456,
            -123.456,
        ]);
        let mut x = 1.0e-3f32;
        while x < limit {
            cases.extend([x, -x, x.next_up(), -x.next_up()]);
            x *= 1.37;
        }
        for x in cases {
            assert_eq!(floor_i32(x), x.floor() as i32, "floor({x})");
        }
        assert_eq!(floor_i32(1e9), limit as i32);
        assert_eq!(floor_i32(-1e9), -limit as i32);
        assert_eq!(floor_i32(f32::INFINITY), limit as i32);
        assert_eq!(floor_i32(f32::NAN), -limit as i32);
    }
    use crate::WrapMode;
    use nyquist_math::glam::Vec4;

    /// Every instruction set this CPU has gives the scalar sampler's bits, on random texels of
    /// odd and power-of-two sizes, with coordinates, derivatives and lambdas at their edges.
    #[test]
    fn every_instruction_set_equals_the_scalar_sampler() {
        let mut seed = 0x2545_f491u32;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed
        };
        const SPECIAL: [f32; 12] = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1e30,
            -1e12,
            0.0,
            -0.0,
            1e-40,
            1.0,
            0.5,
            2_097_152.0,
            -3.0,
        ];
        let samplers = [
            Sampler::trilinear(),
            Sampler::bilinear(),
            Sampler::nearest_mip().with_wrap(WrapMode::MirroredRepeat),
            Sampler::anisotropic(16.0).with_wrap(WrapMode::ClampToEdge),
            Sampler::trilinear()
                .with_wrap(WrapMode::ClampToBorder)
                .with_border(Vec4::new(0.25, -0.0, 2.0, 1.0)),
            // A latitude-longitude map's: repeat in s, clamp in t.
            {
                let mut s = Sampler::trilinear();
                s.addressing.wrap_t = WrapMode::ClampToEdge;
                s
            },
            {
                let mut s = Sampler::anisotropic(4.0).with_wrap(WrapMode::ClampToEdge);
                s.addressing.wrap_t = WrapMode::MirroredRepeat;
                s
            },
        ];
        for (w, h, format) in [
            (256, 256, TexelFormat::Rgba8Unorm),
            (37, 20, TexelFormat::Rgba8Srgb),
            (1, 1, TexelFormat::Rgba8Srgb),
            (1, 8, TexelFormat::Rgba8Unorm),
            (33, 17, TexelFormat::Rgba16F),
        ] {
            let texels: Vec<[u8; 4]> = (0..w * h).map(|_| next().to_le_bytes()).collect();
            let tex = Texture2D::new(if format == TexelFormat::Rgba16F {
                // Finite halves from the random bytes: values in [0, 4).
                Image2D::from_fn(w, h, format, |x, y| {
                    let b = texels[(y * w + x) as usize];
                    Vec4::from_array(b.map(|c| f32::from(c) / 64.0))
                })
                .unwrap()
            } else {
                let space = match format {
                    TexelFormat::Rgba8Srgb => crate::ColorSpace::Srgb,
                    _ => crate::ColorSpace::Linear,
                };
                Image2D::from_rgba8(w, h, texels, space).unwrap()
            });
            // The same texture sampled from its decoded levels, and from a decoded base alone
            // (decoded before the pyramid was built).
            let base_only = tex.clone();
            base_only.build_decoded();
            assert_eq!(base_only.decoded().map(<[_]>::len), Some(1));
            let twin = tex.clone();
            twin.build_mips();
            twin.build_decoded();
            assert!(twin.decoded().is_some() && tex.decoded().is_none());
            for round in 0..300 {
                let mut lane = |scale: f32| -> f32 {
                    let r = next();
                    if r % 5 == 0 {
                        SPECIAL[(r / 5) as usize % SPECIAL.len()]
                    } else {
                        ((r >> 8) as f32 / (1 << 24) as f32 - 0.5) * scale
                    }
                };
                let u: L8 = std::array::from_fn(|_| lane(6.0));
                let v: L8 = std::array::from_fn(|_| lane(6.0));
                let size = (round % 12) as f32 - 3.0;
                let d: [L8; 4] =
                    std::array::from_fn(|_| std::array::from_fn(|_| lane(size.exp2() / 64.0)));
                let textures = [&tex, &twin, &base_only];
                for (sampler, tex_read) in samplers.iter().flat_map(|s| textures.map(|t| (s, t))) {
                    let task = Lookup8 {
                        tex: tex_read,
                        sampler,
                        u: &u,
                        v: &v,
                        d: &d,
                    };
                    let want = scalar_lanes(&tex, sampler, &u, &v, &d);
                    for got in nyquist_simd::dispatch_each(Level::cpu(), task) {
                        assert_eq!(
                            got.map(|c| c.map(f32::to_bits)),
                            want.map(|c| c.map(f32::to_bits)),
                            "{w}x{h} {sampler:?} u {u:?} v {v:?} d {d:?}"
                        );
                    }
                }
            }
        }
    }

    /// `Texture2D::sample` on each lane.
    fn scalar_lanes(tex: &Texture2D, sampler: &Sampler, u: &L8, v: &L8, d: &[L8; 4]) -> [L8; 3] {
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
}
