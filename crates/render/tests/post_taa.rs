//! TAA building blocks: the Halton jitter, reprojection, and the clamped history blend.

use nyquist_render::post::{PostError, halton, reproject, taa_jitter, taa_resolve};

#[test]
fn halton_is_the_radical_inverse() {
    let base2: Vec<f32> = (1..=7).map(|i| halton(i, 2)).collect();
    assert_eq!(base2, [0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]);
    let base3: Vec<f32> = (1..=5).map(|i| halton(i, 3)).collect();
    let expected = [1.0 / 3.0, 2.0 / 3.0, 1.0 / 9.0, 4.0 / 9.0, 7.0 / 9.0];
    for (a, b) in base3.iter().zip(expected) {
        assert!((a - b).abs() < 1e-6, "{base3:?}");
    }
    assert_eq!(halton(5, 1), 0.0);
}

#[test]
fn jitter_cycles_stay_in_the_pixel_and_average_near_its_centre() {
    for period in [4, 8, 16] {
        let points: Vec<[f32; 2]> = (0..period).map(|f| taa_jitter(f, period)).collect();
        assert!(points.iter().flatten().all(|v| (-0.5..0.5).contains(v)));
        // Distinct points, repeated after one period.
        for (i, p) in points.iter().enumerate() {
            assert!(points[..i].iter().all(|q| q != p));
        }
        assert_eq!(taa_jitter(period, period), points[0]);
        // Low discrepancy: the mean is within 1 / period of the centre on both axes.
        for axis in 0..2 {
            let mean = points.iter().map(|p| p[axis]).sum::<f32>() / period as f32;
            assert!(
                mean.abs() <= 1.0 / period as f32,
                "period {period}: mean {mean}"
            );
        }
    }
    assert_eq!(taa_jitter(3, 0), taa_jitter(0, 1));
}

/// The white half-plane 0.31 x + y <= 9.7, sampled once per pixel at the jittered position.
fn edge_frame(w: usize, h: usize, jitter: [f32; 2]) -> Vec<[f32; 4]> {
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let (sx, sy) = (x as f32 + 0.5 + jitter[0], y as f32 + 0.5 + jitter[1]);
            let v = if 0.31 * sx + sy - 9.7 <= 0.0 {
                1.0
            } else {
                0.0
            };
            out.push([v, v, v, 1.0]);
        }
    }
    out
}

fn rmse(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    let s: f32 = a.iter().zip(b).map(|(p, q)| (p[0] - q[0]).powi(2)).sum();
    (s / a.len() as f32).sqrt()
}

#[test]
fn accumulating_jittered_frames_converges_towards_the_supersampled_edge() {
    let (w, h) = (32, 20);
    // Reference: 16 x 16 stratified samples per pixel.
    let mut reference = vec![[0.0f32, 0.0, 0.0, 1.0]; w * h];
    for j in 0..16 {
        for i in 0..16 {
            let offset = [(i as f32 + 0.5) / 16.0 - 0.5, (j as f32 + 0.5) / 16.0 - 0.5];
            for (r, s) in reference.iter_mut().zip(edge_frame(w, h, offset)) {
                r[0] += s[0] / 256.0;
            }
        }
    }
    let aliased = edge_frame(w, h, [0.0, 0.0]);
    let static_motion = vec![[0.0f32, 0.0]; w * h];
    let mut history = aliased.clone();
    for frame in 0..64 {
        let current = edge_frame(w, h, taa_jitter(frame, 16));
        let reprojected = reproject(&history, &static_motion, w, h).unwrap();
        history = taa_resolve(&current, &reprojected, w, h, 0.1).unwrap();
    }
    let before = rmse(&aliased, &reference);
    let after = rmse(&history, &reference);
    assert!(after < 0.5 * before, "TAA RMSE {after}, 1x {before}");
}

#[test]
fn neighbourhood_clamping_removes_a_ghost() {
    // History holds a white object; the current frame has none anywhere near: the clamped
    // history cannot be brighter than the current neighbourhood, so no ghost survives even with
    // a small alpha.
    let (w, h) = (8, 8);
    let current = vec![[0.1, 0.1, 0.1, 1.0]; w * h];
    let mut history = current.clone();
    history[3 * w + 3] = [1.0, 1.0, 1.0, 1.0];
    let reprojected = reproject(&history, &vec![[0.0, 0.0]; w * h], w, h).unwrap();
    let out = taa_resolve(&current, &reprojected, w, h, 0.1).unwrap();
    assert!(
        out.iter().all(|p| (p[0] - 0.1).abs() < 1e-6),
        "{:?}",
        out[3 * w + 3]
    );
    // Without clamping (a neighbourhood that allows it) the history does carry over: a current
    // frame with a bright neighbour keeps 90 % of the history.
    let mut bright = current.clone();
    bright[3 * w + 4] = [1.0, 1.0, 1.0, 1.0];
    let out = taa_resolve(&bright, &reprojected, w, h, 0.1).unwrap();
    assert!((out[3 * w + 3][0] - (0.1 * 0.1 + 0.9 * 1.0)).abs() < 1e-6);
}

#[test]
fn reprojection_follows_motion_and_marks_disocclusions() {
    let (w, h) = (4, 1);
    let history = vec![[0.0; 4], [1.0; 4], [2.0; 4], [3.0; 4]];
    // Everything moved one pixel right: pixel x reads the history at x - 1.
    let motion = vec![[1.0, 0.0]; 4];
    let r = reproject(&history, &motion, w, h).unwrap();
    assert_eq!(r[0], None);
    assert_eq!(r[1..], [Some([0.0; 4]), Some([1.0; 4]), Some([2.0; 4])]);
    // Without history the current colour is kept.
    let current = vec![[5.0; 4]; 4];
    assert_eq!(taa_resolve(&current, &r, w, h, 0.1).unwrap()[0], [5.0; 4]);
    assert!(matches!(
        reproject(&history, &motion[..3], w, h),
        Err(PostError::SizeMismatch { .. })
    ));
}
