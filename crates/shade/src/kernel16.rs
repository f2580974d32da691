//! [`PointBlinnPhong`] on sixteen lanes with AVX-512, for a renderer's hot loop on CPUs that
//! have it (x86-64 only; detect it at run time).
//!
//! In: positions, normals and albedos of 16 fragments as `__m512` registers (structure of
//! arrays). Out: 16 linear RGB colours, each lane equal to [`PointBlinnPhong::shade_one`] on
//! that fragment to the bit.
//!
//! The arithmetic is that of `kernel.rs`, operation for operation and in the same order, with
//! intrinsics in place of the `[f32; N]` loops. Both give the same bits because every step is
//! a correctly rounded IEEE operation (add, multiply, divide, square root; no fused
//! multiply-add, no reciprocal estimate) and the selects and clamps treat NaN as `f32::max`
//! and `f32::min` do. Why explicit intrinsics rather than the generic kernel at `N = 16`: LLVM
//! compiles the `[f32; 16]` loops into pairs of 256-bit halves joined and split by shuffles,
//! which lost to the 8-lane code (ARCHITECTURE.md, "Sixteen lanes").
//!
//! The functions are safe `#[target_feature(enable = "avx512f")]` functions: a caller that
//! has AVX-512F enabled calls them directly; any other caller must check the CPU first
//! (`is_x86_feature_detected!("avx512f")`) and call them in `unsafe`.

use core::arch::x86_64::{
    __m512, __mmask16, _CMP_GT_OQ, _mm512_add_ps, _mm512_cmp_ps_mask, _mm512_div_ps,
    _mm512_mask_mul_ps, _mm512_maskz_mov_ps, _mm512_max_ps, _mm512_min_ps, _mm512_mul_ps,
    _mm512_set1_ps, _mm512_setzero_ps, _mm512_sqrt_ps, _mm512_sub_ps,
};

use crate::PointBlinnPhong;

/// Three lanes of vectors: x, y and z of 16 fragments.
pub type Vec3x16 = [__m512; 3];

/// A [`PointBlinnPhong`] whose exponent is evaluated by repeated squaring, ready for 16 lanes
/// ([`PointBlinnPhong::sixteen_lanes`]).
///
/// ```
/// use nyquist_shade::PointBlinnPhong;
/// let kernel = PointBlinnPhong::benchmark_scene();
/// assert!(kernel.sixteen_lanes().is_some());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointBlinnPhong16 {
    light_position: [f32; 3],
    intensity: f32,
    eye: [f32; 3],
    ambient: f32,
    specular: f32,
    /// Bit `i` of `p / 2` (rounded down) as a lane mask, all lanes or none:
    /// `(N.H)^p = q^(p/2)` for `q = (N.H)^2`.
    bit_masks: [__mmask16; 8],
    /// Whether `p` is odd, which multiplies in `sqrt(q)`.
    odd: bool,
}

impl PointBlinnPhong {
    /// This kernel for 16 lanes at a time, or `None` when its exponent is not an integer
    /// evaluated by repeated squaring (see [`crate::SpecularExponent::uses_repeated_squaring`]),
    /// whose `exp2(p log2 x)` has no 16-lane form here.
    pub fn sixteen_lanes(&self) -> Option<PointBlinnPhong16> {
        let e = self.exponent.squaring_exponent()?;
        debug_assert!(e / 2 < 1 << 8, "SpecularExponent::MAX_SQUARING is 256");
        Some(PointBlinnPhong16 {
            light_position: self.light_position.to_array(),
            intensity: self.intensity,
            eye: self.eye.to_array(),
            ambient: self.ambient,
            specular: self.specular,
            bit_masks: std::array::from_fn(|i| if (e / 2) >> i & 1 == 1 { 0xffff } else { 0 }),
            odd: e % 2 == 1,
        })
    }
}

#[target_feature(enable = "avx512f")]
#[inline]
fn dot(a: Vec3x16, b: Vec3x16) -> __m512 {
    _mm512_add_ps(
        _mm512_add_ps(_mm512_mul_ps(a[0], b[0]), _mm512_mul_ps(a[1], b[1])),
        _mm512_mul_ps(a[2], b[2]),
    )
}

/// `x` where `condition > 0`, else 0 (a NaN condition gives 0).
#[target_feature(enable = "avx512f")]
#[inline]
fn where_positive(x: __m512, condition: __m512) -> __m512 {
    _mm512_maskz_mov_ps(
        _mm512_cmp_ps_mask::<_CMP_GT_OQ>(condition, _mm512_setzero_ps()),
        x,
    )
}

/// `1 / sqrt(x)`.
#[target_feature(enable = "avx512f")]
#[inline]
fn recip_sqrt(x: __m512) -> __m512 {
    _mm512_div_ps(_mm512_set1_ps(1.0), _mm512_sqrt_ps(x))
}

/// `f32::max(x, c)` for a constant `c` that is not NaN: `vmaxps` returns its second operand
/// when either is NaN, which is then `c`, as `f32::max` gives.
#[target_feature(enable = "avx512f")]
#[inline]
fn max_c(x: __m512, c: f32) -> __m512 {
    _mm512_max_ps(x, _mm512_set1_ps(c))
}

/// `f32::min(x, c)` for a constant `c` that is not NaN (as [`max_c`]).
#[target_feature(enable = "avx512f")]
#[inline]
fn min_c(x: __m512, c: f32) -> __m512 {
    _mm512_min_ps(x, _mm512_set1_ps(c))
}

impl PointBlinnPhong16 {
    /// Shades 16 fragments: lane `i` equals [`PointBlinnPhong::shade_one`] on fragment `i`, to
    /// the bit (the module docs say why).
    ///
    /// # Safety
    /// Safe to call from code compiled with AVX-512F. Elsewhere the call is `unsafe`, and
    /// sound once `is_x86_feature_detected!("avx512f")` is true.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub fn shade(&self, p: Vec3x16, n: Vec3x16, albedo: Vec3x16) -> Vec3x16 {
        let splat3 = |v: [f32; 3]| v.map(|c| _mm512_set1_ps(c));
        let sub3 = |a: Vec3x16, b: Vec3x16| [0, 1, 2].map(|c| _mm512_sub_ps(a[c], b[c]));
        let mul = _mm512_mul_ps;
        let add = _mm512_add_ps;
        // The unnormalized vectors and their reciprocal lengths (kernel.rs says why).
        let lv = sub3(splat3(self.light_position), p);
        let vv = sub3(splat3(self.eye), p);
        let d2 = dot(lv, lv);
        let v2 = dot(vv, vv);
        let n2 = dot(n, n);
        let rl = recip_sqrt(d2);
        let rv = where_positive(recip_sqrt(v2), v2);
        let rn = where_positive(recip_sqrt(n2), n2);
        let nl = mul(mul(dot(n, lv), rn), rl);
        let t = add(nl, mul(mul(dot(n, vv), rn), rv));
        let two = _mm512_set1_ps(2.0);
        let s = add(
            add(mul(mul(d2, rl), rl), mul(mul(v2, rv), rv)),
            mul(mul(mul(dot(lv, vv), rl), rv), two),
        );
        let cos2 = where_positive(_mm512_div_ps(mul(t, t), s), t);

        let a = where_positive(
            min_c(_mm512_div_ps(_mm512_set1_ps(self.intensity), d2), f32::MAX),
            d2,
        );
        let ndl = max_c(nl, 0.0);
        let spec = where_positive(self.pow_of_square(cos2), ndl);

        let lit = add(_mm512_set1_ps(self.ambient), mul(ndl, a));
        let highlight = mul(mul(spec, _mm512_set1_ps(self.specular)), a);
        albedo.map(|c| min_c(add(mul(max_c(c, 0.0), lit), highlight), f32::MAX))
    }

    /// `q^(p/2)` by repeated squaring after clamping `q` to [0, 1] (NaN to 0), as
    /// `SpecularExponent::pow_of_square`: the bits of `p / 2` from the lowest.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn pow_of_square(&self, q: __m512) -> __m512 {
        let q = min_c(max_c(q, 0.0), 1.0);
        // A fixed run of squarings with no branch: bit `i` multiplies `q^(2^i)` in where
        // it is set (a mask of all lanes or none), the same products in the same order as the
        // loop over the set bits. `p / 2 <= 128` has at most 8 bits.
        let mut result = _mm512_set1_ps(1.0);
        let mut power = q;
        for (i, &mask) in self.bit_masks.iter().enumerate() {
            result = _mm512_mask_mul_ps(result, mask, result, power);
            if i + 1 < self.bit_masks.len() {
                power = _mm512_mul_ps(power, power);
            }
        }
        if self.odd {
            result = _mm512_mul_ps(result, _mm512_sqrt_ps(q));
        }
        result
    }
}
