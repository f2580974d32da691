//! The benchmark's 1x shading on sixteen lanes with AVX-512F, detected at run time: the
//! crate's only `unsafe`.
//!
//! In: a row of triangle ids and the triangles' records. Out: the row's pixels, the same bits
//! as the 8-lane path in `benchmark.rs` (its safe twin, which the tests compare it with), in
//! groups of 16; the caller shades what is left of the row (under 16 pixels) with 8 lanes.
//!
//! Why a second path: with 16 lanes per instruction this CPU does the shading's arithmetic
//! about twice as fast per lane as with AVX2's 8 (benches/README.md), but LLVM does not get
//! there from the 8-lane loops or from the same loops at 16 lanes (ARCHITECTURE.md,
//! "Sixteen lanes"). So the 16-lane path is written with intrinsics, operation for operation
//! the 8-lane arithmetic: the interpolation and the level of detail here, the filter in
//! `nyquist_texture::fast`, the lighting in [`PointBlinnPhong16`]. Every operation is a
//! correctly rounded IEEE one in the same order, so the lanes give the same bits.
//!
//! The records reach the lanes by broadcasts, one distinct triangle of the group at a time
//! ([`record_fields`]), where the 8-lane path transposes eight records at a time: loads run on
//! the load ports, while transposes would take the shuffle port that the arithmetic needs.
//! Groups are shaded two at a time, each step for both before the next (`shade_pair`).
//!
//! `unsafe` here: the one call from the band job (compiled for AVX2) into the AVX-512 row,
//! after [`Sixteen::detect`]; the load of the id row, its store into an array, and the store
//! of 16 pixels, from and to references of the right size.
#![allow(unsafe_code)]

use core::arch::x86_64::{
    __m512, __m512i, __mmask16, _CMP_UNORD_Q, _mm512_add_ps, _mm512_and_si512, _mm512_castps_si512,
    _mm512_castsi512_ps, _mm512_cmp_ps_mask, _mm512_cmpeq_epi32_mask, _mm512_cmpge_epu32_mask,
    _mm512_cvtepi32_ps, _mm512_div_ps, _mm512_loadu_si512, _mm512_mask_cmpeq_epi32_mask,
    _mm512_mask_mov_epi32, _mm512_mask_mov_ps, _mm512_max_ps, _mm512_min_ps, _mm512_mul_ps,
    _mm512_or_si512, _mm512_set1_epi32, _mm512_set1_ps, _mm512_setr_ps, _mm512_setzero_ps,
    _mm512_slli_epi32, _mm512_srli_epi32, _mm512_storeu_si512, _mm512_sub_epi32, _mm512_sub_ps,
};

use nyquist_raster::{NO_TRIANGLE, ShadeRow};
use nyquist_shade::{PointBlinnPhong, PointBlinnPhong16};
use nyquist_texture::fast::MipChain8;

use super::{
    ALBEDO, BACKGROUND, BACKGROUND_BITS, Shading, V_LEN, V_N, V_ORIGIN, V_Q, V_UV, Varyings,
};

/// The fields an untextured record uses: everything before the (u, v) planes.
const V_UNTEXTURED_USED: usize = V_UV;
/// The fields a textured record uses: up to the end of the two (u, v) planes.
const V_TEXTURED_USED: usize = V_UV + 6;
const _: () = assert!(V_TEXTURED_USED <= V_LEN);

/// The first `N` fields of lane `k`'s record, `records[ids[k]]`, as `N` registers: field
/// `f` of every lane in register `f`.
///
/// A row of 16 pixels covers few triangles (S1's 826,739 covered pixels show about 50,000
/// front-facing triangles, some 16 pixels each, so a handful per group), so the fields are
/// broadcast, triangle by triangle, into the lanes that show it: `N` one-float loads per
/// distinct triangle, where a gather per field costs 16 loads whatever the lanes hold. The
/// gathers were most of the shading's time on AMD Zen 4, and finishing with gathers after a
/// few triangles was slower than broadcasting to the end (benches/README.md, rejected designs).
#[target_feature(enable = "avx512f")]
#[inline]
fn record_fields<const N: usize>(records: &[Varyings], ids: __m512i) -> [__m512; N] {
    let mut lane_ids = [0u32; 16];
    // SAFETY: `lane_ids` is 64 writable bytes; the store is unaligned.
    unsafe { _mm512_storeu_si512(lane_ids.as_mut_ptr().cast(), ids) };
    let mut field = [_mm512_setzero_ps(); N];
    let mut pending: __mmask16 = 0xffff;
    while pending != 0 {
        let id = lane_ids[pending.trailing_zeros() as usize];
        let lanes = _mm512_mask_cmpeq_epi32_mask(pending, ids, _mm512_set1_epi32(id as i32));
        let record = &records[id as usize].0;
        for (f, x) in field.iter_mut().enumerate() {
            *x = _mm512_mask_mov_ps(*x, lanes, _mm512_set1_ps(record[f]));
        }
        pending &= !lanes;
    }
    field
}

/// The 16-lane path's kernel, made only where the CPU has AVX-512F: holding one is the proof
/// that the `#[target_feature]` code may run.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sixteen {
    kernel: PointBlinnPhong16,
}

impl Sixteen {
    /// `Some` when this CPU has AVX-512F, `NYQUIST_SIMD` is neither `portable` nor `avx2`,
    /// and `kernel` has a 16-lane form.
    pub(super) fn detect(kernel: &PointBlinnPhong) -> Option<Self> {
        let forced = std::env::var("NYQUIST_SIMD").is_ok_and(|v| v == "portable" || v == "avx2");
        if forced || !std::is_x86_feature_detected!("avx512f") {
            return None;
        }
        Some(Self {
            kernel: kernel.sixteen_lanes()?,
        })
    }
}

/// Three registers of lanes.
type V3 = [__m512; 3];

#[target_feature(enable = "avx512f")]
#[inline]
fn splat(x: f32) -> __m512 {
    _mm512_set1_ps(x)
}

/// `f32::max(a, b)` lane by lane, NaN included: `vmaxps` returns `b` when either is NaN, so
/// lanes where `b` is NaN take `a`.
#[target_feature(enable = "avx512f")]
#[inline]
fn max_num(a: __m512, b: __m512) -> __m512 {
    _mm512_mask_mov_ps(
        _mm512_max_ps(a, b),
        _mm512_cmp_ps_mask::<_CMP_UNORD_Q>(b, b),
        a,
    )
}

/// `log2_lanes` of `benchmark.rs`, the same steps.
#[target_feature(enable = "avx512f")]
#[inline]
fn log2_16(x: __m512) -> __m512 {
    let bits = _mm512_castps_si512(x);
    let exponent = _mm512_sub_epi32(
        _mm512_and_si512(_mm512_srli_epi32::<23>(bits), _mm512_set1_epi32(0xff)),
        _mm512_set1_epi32(127),
    );
    let m = _mm512_castsi512_ps(_mm512_or_si512(
        _mm512_and_si512(bits, _mm512_set1_epi32(0x007f_ffff)),
        _mm512_set1_epi32(0x3f80_0000),
    ));
    let one = splat(1.0);
    let s = _mm512_div_ps(_mm512_sub_ps(m, one), _mm512_add_ps(m, one));
    let s2 = _mm512_mul_ps(s, s);
    let term = |c: f32, rest: __m512| _mm512_add_ps(splat(c), _mm512_mul_ps(s2, rest));
    let series = _mm512_mul_ps(
        s,
        term(
            2.885_39,
            term(
                0.961_796_7,
                term(0.577_078, term(0.412_198_57, splat(0.320_598_9))),
            ),
        ),
    );
    _mm512_add_ps(_mm512_cvtepi32_ps(exponent), series)
}

/// `unorm8_bits` of `benchmark.rs` on 16 lanes.
#[target_feature(enable = "avx512f")]
#[inline]
fn unorm8_16(c: __m512) -> __m512i {
    let c = _mm512_min_ps(_mm512_max_ps(c, _mm512_setzero_ps()), splat(1.0));
    let biased = _mm512_add_ps(_mm512_mul_ps(c, splat(255.0)), splat(8_388_608.0));
    _mm512_and_si512(_mm512_castps_si512(biased), _mm512_set1_epi32(0xff))
}

impl Shading<'_> {
    /// Shade the first `out.len() / 16 * 16` pixels of a 1x row on 16 lanes and return how
    /// many that is: 0 without [`Sixteen`], or with more records than 32-bit ids number;
    /// fewer when a group holds an id that is not a triangle of the draw (which the
    /// 8-lane path then reports). `TEXTURED` selects the trilinear checkerboard (with
    /// `texture`) or the constant albedo.
    #[inline(always)]
    pub(super) fn row_1x_sixteen<const TEXTURED: bool>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        out: &mut [[u8; 4]],
        texture: Option<&MipChain8>,
    ) -> usize {
        let Some(sixteen) = self.sixteen else {
            return 0;
        };
        if (TEXTURED && texture.is_none()) || u32::try_from(row.triangles().len()).is_err() {
            return 0;
        }
        // SAFETY: `sixteen` exists, so `Sixteen::detect` found AVX-512F on this CPU.
        unsafe { self.row_1x_avx512::<TEXTURED>(&sixteen.kernel, row, out, texture) }
    }

    #[target_feature(enable = "avx512f")]
    fn row_1x_avx512<const TEXTURED: bool>(
        &self,
        kernel: &PointBlinnPhong16,
        row: &ShadeRow<'_, Varyings>,
        out: &mut [[u8; 4]],
        texture: Option<&MipChain8>,
    ) -> usize {
        let ids = row.sample_ids(0);
        let whole = out.len() / 16 * 16;
        let none = _mm512_set1_epi32(NO_TRIANGLE as i32);
        // Compared as unsigned: the bits of a count below 2^32.
        let count = _mm512_set1_epi32(row.triangles().len() as u32 as i32);
        // Groups to shade are taken two at a time, each step for both before the next (see
        // `shade_pair`); `waiting` holds the first of a pair until the second comes.
        let mut waiting: Option<Group<'_>> = None;
        for (x, px) in (0..whole).step_by(16).zip(out.chunks_exact_mut(16)) {
            let lane: &[u32; 16] = ids[x..x + 16]
                .try_into()
                .expect("x + 16 <= width <= stride");
            // SAFETY: `lane` is 64 readable bytes; the load is unaligned.
            let id = unsafe { _mm512_loadu_si512(lane.as_ptr().cast()) };
            let background = _mm512_cmpeq_epi32_mask(id, none);
            if background == 0xffff {
                px.fill(BACKGROUND);
                continue;
            }
            // Background lanes borrow the first covered lane's triangle, and are overwritten.
            let any = _mm512_set1_epi32(lane[(!background).trailing_zeros() as usize] as i32);
            let id = _mm512_mask_mov_epi32(id, background, any);
            if _mm512_cmpge_epu32_mask(id, count) != 0 {
                if let Some(first) = waiting.take() {
                    self.shade_group::<TEXTURED>(kernel, row, first, texture);
                }
                return x;
            }
            let group = Group {
                ids: id,
                background,
                x,
                out: px.try_into().expect("chunks of 16"),
            };
            match waiting.take() {
                None => waiting = Some(group),
                Some(first) => self.shade_pair::<TEXTURED>(kernel, row, [first, group], texture),
            }
        }
        if let Some(first) = waiting {
            self.shade_group::<TEXTURED>(kernel, row, first, texture);
        }
        whole
    }

    /// Shade one group: [`Shading::inputs16`], the albedo, the lighting and the store.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn shade_group<const TEXTURED: bool>(
        &self,
        kernel: &PointBlinnPhong16,
        row: &ShadeRow<'_, Varyings>,
        group: Group<'_>,
        texture: Option<&MipChain8>,
    ) {
        let inputs = self.inputs16::<TEXTURED>(row, group.ids, group.x, texture);
        let albedo = albedo16::<TEXTURED>(&inputs, texture);
        store16(group, kernel.shade(inputs.p, inputs.n, albedo));
    }

    /// Shade two groups, each step for both before the next: the interpolation of both, then
    /// both albedos, then both lightings. One group's chain of dependent steps (records,
    /// `1/q`, the texel fetches, the square roots and divisions of the lighting) is longer
    /// than the core's window of instructions reaches, so alone it leaves the units idle
    /// while it waits; the other group's independent steps, next in the program, fill them.
    /// The same operations on the same lanes as [`Shading::shade_group`] twice, so the same
    /// bits.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn shade_pair<const TEXTURED: bool>(
        &self,
        kernel: &PointBlinnPhong16,
        row: &ShadeRow<'_, Varyings>,
        [a, b]: [Group<'_>; 2],
        texture: Option<&MipChain8>,
    ) {
        let ia = self.inputs16::<TEXTURED>(row, a.ids, a.x, texture);
        let ib = self.inputs16::<TEXTURED>(row, b.ids, b.x, texture);
        let albedo_a = albedo16::<TEXTURED>(&ia, texture);
        let albedo_b = albedo16::<TEXTURED>(&ib, texture);
        let ca = kernel.shade(ia.p, ia.n, albedo_a);
        let cb = kernel.shade(ib.p, ib.n, albedo_b);
        store16(a, ca);
        store16(b, cb);
    }

    /// The shading inputs of 16 pixels at row `row.y`, columns `x .. x + 16`, lane `k` on
    /// triangle `ids[k]` (each below `row.triangles().len()`).
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn inputs16<const TEXTURED: bool>(
        &self,
        row: &ShadeRow<'_, Varyings>,
        ids: __m512i,
        x: usize,
        texture: Option<&MipChain8>,
    ) -> Inputs16 {
        let field = if TEXTURED {
            record_fields::<V_TEXTURED_USED>(row.triangles(), ids)
        } else {
            let f = record_fields::<V_UNTEXTURED_USED>(row.triangles(), ids);
            let mut all = [_mm512_setzero_ps(); V_TEXTURED_USED];
            all[..V_UNTEXTURED_USED].copy_from_slice(&f);
            all
        };
        let g = |f: usize| field[f];
        let (add, sub, mul) = (_mm512_add_ps, _mm512_sub_ps, _mm512_mul_ps);

        // The offsets from the planes' origin and w, as `Shading::interpolate`.
        let y = row.y as f32 + 0.5;
        let lanes = _mm512_setr_ps(
            0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0,
        );
        let xk = add(splat(x as f32 + 0.5), lanes);
        let dx = sub(xk, g(V_ORIGIN));
        let dy = sub(splat(y), g(V_ORIGIN + 1));
        let plane = |at: usize| add(add(g(at), mul(g(at + 1), dx)), mul(g(at + 2), dy));
        let w = _mm512_div_ps(splat(1.0), plane(V_Q));
        let lerp = |at: usize| mul(plane(at), w);
        let rays = &self.rays;
        let p: V3 = [0, 1, 2].map(|c| {
            let d = rays.d0[c] + rays.dy[c] * y;
            add(
                splat(rays.origin[c]),
                mul(w, add(splat(d), mul(splat(rays.dx[c]), xk))),
            )
        });
        let n: V3 = [0, 1, 2].map(|c| lerp(V_N + 3 * c));
        let zero = _mm512_setzero_ps();
        let (st, lambda) = match texture {
            Some(tex) if TEXTURED => {
                // `Textured::albedo`: (u, v), their analytic derivatives, lambda.
                let st = [0, 1].map(|c| lerp(V_UV + 3 * c));
                let size = [tex.width() as f32, tex.height() as f32];
                let len2 = [0, 1].map(|axis| {
                    let dq = g(V_Q + 1 + axis);
                    let d = [0, 1].map(|c| {
                        let du = sub(g(V_UV + 3 * c + 1 + axis), mul(st[c], dq));
                        mul(mul(du, w), splat(size[c]))
                    });
                    add(mul(d[0], d[0]), mul(d[1], d[1]))
                });
                (st, mul(splat(0.5), log2_16(max_num(len2[0], len2[1]))))
            }
            _ => ([zero; 2], zero),
        };
        Inputs16 { p, n, st, lambda }
    }
}

/// One group of 16 pixels to shade: its ids (background lanes on a covered lane's
/// triangle), which lanes are background, its first column and its pixels.
struct Group<'a> {
    ids: __m512i,
    background: __mmask16,
    x: usize,
    out: &'a mut [[u8; 4]; 16],
}

/// What the shading of 16 lanes reads: world position, normal and, textured, (u, v) and
/// lambda (zero untextured).
struct Inputs16 {
    p: V3,
    n: V3,
    st: [__m512; 2],
    lambda: __m512,
}

/// The lanes' albedo: the trilinear checkerboard, or the constant albedo.
#[target_feature(enable = "avx512f")]
#[inline]
fn albedo16<const TEXTURED: bool>(inputs: &Inputs16, texture: Option<&MipChain8>) -> V3 {
    match texture {
        Some(tex) if TEXTURED => {
            tex.sample_trilinear16_rgb(inputs.st[0], inputs.st[1], inputs.lambda)
        }
        _ => ALBEDO.to_array().map(|c| splat(c)),
    }
}

/// The lit colour `c` of a group packed to 8 bits, the background where its lanes are, and
/// stored to its pixels.
#[target_feature(enable = "avx512f")]
#[inline]
fn store16(group: Group<'_>, c: V3) {
    let Group {
        background, out, ..
    } = group;
    let packed = _mm512_or_si512(
        _mm512_or_si512(_mm512_set1_epi32(0xff00_0000u32 as i32), unorm8_16(c[0])),
        _mm512_or_si512(
            _mm512_slli_epi32::<8>(unorm8_16(c[1])),
            _mm512_slli_epi32::<16>(unorm8_16(c[2])),
        ),
    );
    let packed = _mm512_mask_mov_epi32(
        packed,
        background,
        _mm512_set1_epi32(BACKGROUND_BITS as i32),
    );
    // SAFETY: `out` is 16 pixels of 4 bytes, 64 writable bytes; the store is unaligned.
    unsafe { _mm512_storeu_si512(out.as_mut_ptr().cast(), packed) };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::benchmark::{BenchScene, Benchmark};
    use core::arch::x86_64::{_mm512_loadu_ps, _mm512_storeu_ps};
    use nyquist_math::glam::Vec3;

    /// The 16-lane kernel on lanes from memory, back to memory.
    #[target_feature(enable = "avx512f")]
    fn shade_lanes(k: &PointBlinnPhong16, input: &[[[f32; 16]; 3]; 3]) -> [[f32; 16]; 3] {
        // SAFETY: every array is 16 floats, 64 bytes, read and written unaligned.
        let load = |a: &[f32; 16]| unsafe { _mm512_loadu_ps(a.as_ptr()) };
        let [p, n, albedo] = input.map(|v| [0, 1, 2].map(|c| load(&v[c])));
        let c = k.shade(p, n, albedo);
        let mut out = [[0.0f32; 16]; 3];
        for (o, c) in out.iter_mut().zip(c) {
            // SAFETY: as above.
            unsafe { _mm512_storeu_ps(o.as_mut_ptr(), c) };
        }
        out
    }

    fn sixteen() -> Option<Sixteen> {
        let s = Sixteen::detect(&PointBlinnPhong::benchmark_scene());
        if s.is_none() {
            eprintln!("skipped: this CPU has no AVX-512F (or NYQUIST_SIMD disables it)");
        }
        s
    }

    /// Each lane of the 16-lane kernel equals `shade_one`, to the bit, on the sphere and on
    /// the hard cases: zero and NaN normals, a point at the light, at the eye, behind the
    /// surface, huge and tiny coordinates, NaN and negative albedo.
    #[test]
    fn sixteen_lane_kernel_is_shade_one_to_the_bit() {
        let Some(s) = sixteen() else { return };
        let scalar = PointBlinnPhong::benchmark_scene();
        let mut cases: Vec<[Vec3; 3]> = Vec::new();
        let mut seed = 0x9e37_79b9u32;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32 * 2.0 - 1.0
        };
        for _ in 0..4000 {
            let p = Vec3::new(next(), next(), next()).normalize_or_zero();
            let n = p + 0.05 * Vec3::new(next(), next(), next());
            let albedo = Vec3::new(next(), next(), next()).abs();
            cases.push([p, n, albedo]);
        }
        let light = Vec3::new(2.0, 2.0, 3.0);
        let eye = Vec3::new(0.0, 0.0, 2.730_950_6);
        for [p, n, albedo] in [
            [Vec3::Z, Vec3::ZERO, Vec3::ONE],
            [Vec3::Z, Vec3::NAN, Vec3::ONE],
            [light, Vec3::Z, Vec3::ONE],
            [eye, Vec3::Z, Vec3::ONE],
            [Vec3::Z, -Vec3::Z, Vec3::ONE],
            [Vec3::splat(1e30), Vec3::X, Vec3::ONE],
            [Vec3::splat(1e-30), Vec3::splat(1e-30), Vec3::ONE],
            [Vec3::Z, Vec3::Z, Vec3::new(f32::NAN, -1.0, 0.5)],
            [Vec3::NAN, Vec3::Z, Vec3::ONE],
        ] {
            cases.push([p, n, albedo]);
        }
        for chunk in cases.chunks(16) {
            let mut input = [[[0.0f32; 16]; 3]; 3];
            for (k, case) in chunk.iter().enumerate() {
                for (v, vec) in input.iter_mut().zip(case) {
                    for c in 0..3 {
                        v[c][k] = vec[c];
                    }
                }
            }
            // SAFETY: `sixteen()` found AVX-512F on this CPU.
            let out = unsafe { shade_lanes(&s.kernel, &input) };
            for (k, [p, n, albedo]) in chunk.iter().enumerate() {
                let one = scalar.shade_one(*p, *n, *albedo);
                for c in 0..3 {
                    assert_eq!(
                        out[c][k].to_bits(),
                        one[c].to_bits(),
                        "p {p} n {n} albedo {albedo} channel {c}: {} against {}",
                        out[c][k],
                        one[c]
                    );
                }
            }
        }
    }

    /// `record_fields` gives lane `k` the fields of `records[ids[k]]` whatever the lanes
    /// hold: one triangle in all lanes, two, four, five, 16 distinct, the last record, and
    /// lanes out of order.
    #[test]
    fn record_fields_are_each_lanes_record() {
        if sixteen().is_none() {
            return;
        }
        let records: Vec<Varyings> = (0..40)
            .map(|t| Varyings(std::array::from_fn(|f| (t * 100 + f) as f32 + 0.25)))
            .collect();
        let mut cases: Vec<[u32; 16]> = vec![
            [7; 16],
            std::array::from_fn(|k| [3, 9][k / 8]),
            std::array::from_fn(|k| (k % 4) as u32 * 5),
            std::array::from_fn(|k| (k % 5) as u32 + 20),
            std::array::from_fn(|k| k as u32 * 2),
            std::array::from_fn(|k| 39 - k as u32 % 3),
        ];
        let mut seed = 12345u32;
        for _ in 0..50 {
            cases.push(std::array::from_fn(|_| {
                seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (seed >> 16) % 40 % (1 + seed % 16)
            }));
        }
        #[target_feature(enable = "avx512f")]
        fn fields(records: &[Varyings], ids: &[u32; 16]) -> [[f32; 16]; V_TEXTURED_USED] {
            // SAFETY: `ids` is 64 readable bytes, `out` rows 64 writable bytes.
            let id = unsafe { _mm512_loadu_si512(ids.as_ptr().cast()) };
            let got = record_fields::<V_TEXTURED_USED>(records, id);
            let mut out = [[0.0f32; 16]; V_TEXTURED_USED];
            for (o, g) in out.iter_mut().zip(got) {
                // SAFETY: as above.
                unsafe { _mm512_storeu_ps(o.as_mut_ptr(), g) };
            }
            out
        }
        for ids in cases {
            // SAFETY: `sixteen()` found AVX-512F on this CPU.
            let got = unsafe { fields(&records, &ids) };
            for (f, lanes) in got.iter().enumerate() {
                for (k, &x) in lanes.iter().enumerate() {
                    assert_eq!(x, records[ids[k] as usize].0[f], "ids {ids:?} field {f}");
                }
            }
        }
    }

    /// Frames shaded on 16 lanes equal the 8-lane frames bit for bit, untextured and
    /// trilinear, at 1 and 2 threads, and in the benchmark's own textured frame (S1: small
    /// triangles, and groups minified in some lanes, which read a second level).
    #[test]
    fn sixteen_lane_frames_are_the_eight_lane_frames() {
        if sixteen().is_none() {
            return;
        }
        let configs = [
            (BenchScene::S2, false, 1),
            (BenchScene::S2, false, 2),
            (BenchScene::S2, true, 1),
            (BenchScene::S2, true, 2),
            (BenchScene::S1, true, 2),
        ];
        for (scene, textured, threads) in configs {
            let mut b = Benchmark::new(scene, textured, threads).unwrap();
            assert!(b.sixteen.is_some());
            b.frame().unwrap();
            let wide = b.pixels().to_vec();
            b.sixteen = None;
            b.frame().unwrap();
            let narrow = b.pixels();
            let differing = wide.iter().zip(narrow).filter(|(a, b)| a != b).count();
            assert_eq!(
                differing, 0,
                "{scene:?} textured {textured}, {threads} threads: {differing} pixels differ"
            );
            assert!(wide.iter().any(|&p| p != BACKGROUND));
        }
    }
}
