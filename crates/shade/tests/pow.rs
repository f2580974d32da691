//! Accuracy of the two `x^p` methods against `f64::powf` on the same `f32` inputs.
//!
//! The error is measured relative to the exact value, over cosines `x` spread so that `x^p`
//! covers [2^-100, 1] (below that no 8-bit pixel can see it), plus an absolute error over all
//! of [0, 1]. Run with `--nocapture` to print the table that the crate README quotes.

use nyquist_shade::SpecularExponent;
use nyquist_shade::pow::{pow_exp2_log2, pow_repeated_squaring};

/// Max relative error (where x^p >= 2^-100) and max absolute error over [0, 1].
fn errors(p: f64, pow: impl Fn(f32) -> f32) -> (f64, f64) {
    let mut max_rel = 0.0f64;
    let mut max_abs = 0.0f64;
    // x from 2^(-100/p) to 1: the range where x^p >= 2^-100, sampled densely in log x.
    let x_min = (2f64).powf(-100.0 / p.max(1.0));
    let steps = 200_000;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        let x = (x_min.ln() * (1.0 - t)).exp() as f32;
        let exact = f64::from(x).powf(p);
        let got = f64::from(pow(x));
        max_rel = max_rel.max(((got - exact) / exact).abs());
        max_abs = max_abs.max((got - exact).abs());
    }
    for i in 0..=steps {
        let x = i as f32 / steps as f32;
        let exact = f64::from(x).powf(p);
        max_abs = max_abs.max((f64::from(pow(x)) - exact).abs());
    }
    (max_rel, max_abs)
}

#[test]
fn both_methods_are_accurate_and_the_table_is_printed() {
    println!("| p | repeated squaring: max rel | max abs | exp2/log2: max rel | max abs |");
    println!("|---:|---:|---:|---:|---:|");
    let ulp = f64::from(f32::EPSILON) / 2.0; // half an ulp, 2^-24
    for p in [1u32, 2, 5, 10, 32, 150, 256, 1000, 1024, 4096, 10_000] {
        let (sq_rel, sq_abs) = errors(f64::from(p), |x| pow_repeated_squaring(x, p));
        let (ex_rel, ex_abs) = errors(f64::from(p), |x| pow_exp2_log2(x, p as f32));
        println!("| {p} | {sq_rel:.2e} | {sq_abs:.2e} | {ex_rel:.2e} | {ex_abs:.2e} |");
        // Repeated squaring: each squaring doubles the error so far and adds half an ulp,
        // bounded by (2^(bits) - 1) half-ulps with bits = the bit length of p.
        let bits = 32 - p.leading_zeros();
        assert!(
            sq_rel <= f64::from((1u32 << bits) - 1) * ulp * 1.01,
            "squaring p={p}: {sq_rel:e}"
        );
        // exp2/log2: about 2 ln2 |y| half-ulps for y = p log2 x in [-100, 0], plus the polynomials.
        assert!(ex_rel < 2e-5, "exp2/log2 p={p}: {ex_rel:e}");
        // x^p <= 1, so the absolute error of squaring is below its relative bound.
        assert!(
            ex_abs < 2e-7 && sq_abs <= sq_rel,
            "p={p}: {ex_abs:e} {sq_abs:e}"
        );
    }
    for p in [0.5f32, 1.5, 7.3, 150.5, 2000.25] {
        let (ex_rel, ex_abs) = errors(f64::from(p), |x| pow_exp2_log2(x, p));
        println!("| {p} | - | - | {ex_rel:.2e} | {ex_abs:.2e} |");
        assert!(
            ex_rel < 2e-5 && ex_abs < 2e-7,
            "exp2/log2 p={p}: {ex_rel:e} {ex_abs:e}"
        );
    }
}

#[test]
fn the_exponent_type_uses_the_method_it_reports() {
    for p in [0.0f32, 1.0, 150.0, 256.0, 257.0, 1e4, 2.5] {
        let e = SpecularExponent::new(p).unwrap();
        for x in [0.0f32, 0.3, 0.9, 0.999, 1.0] {
            let expected = if e.uses_repeated_squaring() {
                pow_repeated_squaring(x, p as u32)
            } else {
                pow_exp2_log2(x, p)
            };
            assert_eq!(e.pow(x), expected, "p={p} x={x}");
        }
    }
}

#[test]
fn subnormal_bases_keep_their_weight_for_small_exponents() {
    let x = 1e-40f32; // subnormal
    let exact = f64::from(x).powf(0.1);
    let got = f64::from(pow_exp2_log2(x, 0.1));
    assert!(((got - exact) / exact).abs() < 1e-6, "{got} vs {exact}");
}

/// `pow_of_square(q)` is `q^(p/2)`, within the bound of the method it uses: repeated squaring
/// of `q` by `p/2` (times a correctly rounded `sqrt(q)` for odd `p`), or exp2/log2.
#[test]
fn the_power_of_a_square_is_as_accurate_as_the_power() {
    let ulp = f64::from(f32::EPSILON) / 2.0;
    for p in [
        0.0f32, 1.0, 2.0, 5.0, 32.0, 149.0, 150.0, 256.0, 257.0, 1e4, 7.3, 150.5,
    ] {
        let e = SpecularExponent::new(p).unwrap();
        let half = f64::from(p) / 2.0;
        let q_min = (2f64).powf(-100.0 / half.max(1.0));
        let mut max_rel = 0.0f64;
        for i in 0..=100_000 {
            let t = f64::from(i) / 100_000.0;
            let q = (q_min.ln() * (1.0 - t)).exp() as f32;
            let exact = f64::from(q).powf(half);
            let got = f64::from(e.pow_of_square(q));
            max_rel = max_rel.max(((got - exact) / exact).abs());
        }
        let bound = if e.uses_repeated_squaring() {
            let k = p as u32 / 2;
            let bits = 32 - k.leading_zeros();
            // The squarings' bound, plus a rounded square root and its product when p is odd.
            (f64::from((1u32 << bits) - 1) + 2.0 * f64::from(p as u32 % 2)) * ulp * 1.01
        } else {
            2e-5
        };
        assert!(max_rel <= bound, "p={p}: {max_rel:e} > {bound:e}");
    }
    let e = SpecularExponent::integer(150);
    assert_eq!(e.pow_of_square(0.0), 0.0);
    assert_eq!(e.pow_of_square(f32::NAN), 0.0);
    assert_eq!(e.pow_of_square(1.5), 1.0);
    assert_eq!(SpecularExponent::integer(0).pow_of_square(0.0), 1.0);
}
