//! FXAA against the exact-area antialiased version of the same edges, and its invariants.

use nyquist_render::post::{FxaaPreset, FxaaSettings, PostError, fxaa, luma};

/// Area of the unit pixel [px, px+1) x [py, py+1) where a x + b y + c <= 0 (Sutherland-Hodgman
/// against one half-plane, then the shoelace formula).
fn covered_area(px: f64, py: f64, (a, b, c): (f64, f64, f64)) -> f64 {
    let square = [
        (px, py),
        (px + 1.0, py),
        (px + 1.0, py + 1.0),
        (px, py + 1.0),
    ];
    let f = |(x, y): (f64, f64)| a * x + b * y + c;
    let mut poly = Vec::new();
    for i in 0..4 {
        let (p, q) = (square[i], square[(i + 1) % 4]);
        let (fp, fq) = (f(p), f(q));
        if fp <= 0.0 {
            poly.push(p);
        }
        if (fp < 0.0) != (fq < 0.0) && fp != fq {
            let t = fp / (fp - fq);
            poly.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
        }
    }
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            p.0 * q.1 - q.0 * p.1
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

/// A white half-plane on black: one sample per pixel centre, and the exact-area version.
fn edge_images(w: usize, h: usize, line: (f64, f64, f64)) -> (Vec<[f32; 4]>, Vec<[f32; 4]>) {
    let mut aliased = Vec::new();
    let mut exact = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
            let inside = line.0 * cx + line.1 * cy + line.2 <= 0.0;
            let v = if inside { 1.0 } else { 0.0 };
            aliased.push([v, v, v, 1.0]);
            let a = covered_area(x as f64, y as f64, line) as f32;
            exact.push([a, a, a, 1.0]);
        }
    }
    (aliased, exact)
}

fn rmse(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    let sum: f32 = a
        .iter()
        .zip(b)
        .map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).powi(2)).sum::<f32>())
        .sum();
    (sum / (3 * a.len()) as f32).sqrt()
}

/// Lines through the 64 x 48 image: nearly horizontal, nearly vertical, diagonal, and a steep
/// one, each as a x + b y + c <= 0 (inside = white).
fn lines() -> Vec<(f64, f64, f64)> {
    let through = |(x0, y0): (f64, f64), (x1, y1): (f64, f64)| {
        let (a, b) = (y1 - y0, x0 - x1);
        (a, b, -(a * x0 + b * y0))
    };
    vec![
        through((0.0, 20.3), (64.0, 27.1)),
        through((30.2, 0.0), (36.9, 48.0)),
        through((0.0, 3.0), (64.0, 45.0)),
        through((10.0, 48.0), (40.0, 0.0)),
    ]
}

#[test]
fn fxaa_moves_aliased_edges_towards_exact_area() {
    let (w, h) = (64, 48);
    for line in lines() {
        let (aliased, exact) = edge_images(w, h, line);
        let before = rmse(&aliased, &exact);
        for preset in [FxaaPreset::P10, FxaaPreset::P12, FxaaPreset::P39] {
            let settings = FxaaSettings {
                preset,
                ..FxaaSettings::default()
            };
            let after = rmse(&fxaa(&aliased, w, h, &settings).unwrap(), &exact);
            assert!(
                after < 0.8 * before,
                "line {line:?}, {preset:?}: RMSE {after} after FXAA, {before} before"
            );
        }
    }
}

#[test]
fn fxaa_leaves_constant_images_unchanged() {
    for (w, h) in [(1, 1), (1, 7), (9, 1), (16, 16)] {
        for c in [
            [0.0, 0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0, 1.0],
            [0.3, 0.9, 0.1, 0.5],
        ] {
            let img = vec![c; w * h];
            assert_eq!(fxaa(&img, w, h, &FxaaSettings::default()).unwrap(), img);
        }
    }
}

#[test]
fn fxaa_output_stays_within_the_input_range_and_size() {
    // Every output is a bilinear mix of input pixels, so it stays in the input's range; edges
    // touching the image border read nothing outside (clamped addressing).
    let (w, h) = (23, 17);
    let img: Vec<[f32; 4]> = (0..w * h)
        .map(|i| {
            let v = if (i * 7919) % 5 < 2 { 1.0 } else { 0.0 };
            [v, 1.0 - v, 0.5 * v, 1.0]
        })
        .collect();
    let out = fxaa(
        &img,
        w,
        h,
        &FxaaSettings {
            preset: FxaaPreset::P39,
            ..FxaaSettings::default()
        },
    )
    .unwrap();
    assert_eq!(out.len(), w * h);
    for p in &out {
        assert!(
            p.iter().all(|v| (0.0..=1.0).contains(v) && v.is_finite()),
            "{p:?}"
        );
    }
    assert_ne!(out, img, "a noisy image has edges to blend");
}

#[test]
fn fxaa_rejects_wrong_sizes() {
    let img = vec![[0.0; 4]; 6];
    assert_eq!(
        fxaa(&img, 4, 2, &FxaaSettings::default()),
        Err(PostError::SizeMismatch {
            width: 4,
            height: 2,
            expected: 8,
            got: 6
        })
    );
    assert!(fxaa(&[], 0, 0, &FxaaSettings::default()).is_err());
}

#[test]
fn luma_is_perceptual() {
    assert_eq!(luma([1.0, 1.0, 1.0, 1.0]), 1.0);
    // Linear 0.25 grey is perceptual 0.5 (gamma 2).
    assert!((luma([0.25, 0.25, 0.25, 1.0]) - 0.5).abs() < 1e-6);
    assert_eq!(luma([-1.0, 0.0, 0.0, 1.0]), 0.0);
}
