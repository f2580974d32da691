//! Hard cases: drift from a million composed rotations and its repair, near-singular inverses,
//! extreme scales and angles, extreme near/far planes, degenerate cameras and decompositions,
//! and non-finite input (never a panic).

use std::f64::consts::TAU;

use nyquist_math::decompose::{DecomposeError, decompose2, decompose3, decompose3_with_reflection};
use nyquist_math::glam::{Affine2, Affine3A, DAffine3, DVec3, Mat3, Vec2, Vec3};
use nyquist_math::{
    DepthRange, ProjectionError, Viewport, affine2, affine3, look_at, look_towards, normal_matrix,
    perspective, perspective_reversed, try_look_at, try_look_towards, try_perspective, view,
};

const STEPS: usize = 1_000_000;

/// Composes `STEPS` rotations of a full turn / `STEPS` about a tilted axis: the exact product is
/// the identity. Returns the product, optionally re-orthonormalized every `renormalize_every`.
fn compose_small_rotations(renormalize_every: Option<usize>) -> Affine3A {
    let axis = Vec3::new(1.0, 2.0, 3.0);
    let step = affine3::rotation_axis(axis, (TAU / STEPS as f64) as f32).expect("nonzero axis");
    let mut m = Affine3A::IDENTITY;
    for i in 1..=STEPS {
        m = step * m;
        if renormalize_every.is_some_and(|k| i % k == 0) {
            m = affine3::reorthonormalize_affine(&m).expect("still close to a rotation");
        }
    }
    m
}

fn max_entry_error(m: &Affine3A) -> f32 {
    (Mat3::from(m.matrix3) - Mat3::IDENTITY)
        .to_cols_array()
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f32::max)
}

#[test]
fn a_million_small_rotations_drift_and_reorthonormalization_repairs_it() {
    let step = affine3::rotation_axis(Vec3::new(1.0, 2.0, 3.0), (TAU / STEPS as f64) as f32)
        .expect("nonzero axis");
    let step_ortho = affine3::orthonormality_error(&Mat3::from(step.matrix3));
    let raw = compose_small_rotations(None);
    let raw_ortho = affine3::orthonormality_error(&Mat3::from(raw.matrix3));
    let raw_angle = max_entry_error(&raw);
    let fixed = affine3::reorthonormalize_affine(&raw).expect("near a rotation");
    let fixed_ortho = affine3::orthonormality_error(&Mat3::from(fixed.matrix3));
    let periodic = compose_small_rotations(Some(1000));
    let periodic_ortho = affine3::orthonormality_error(&Mat3::from(periodic.matrix3));
    // The same in f64, for scale.
    let step64 = affine3::rotation_axis_f64(DVec3::new(1.0, 2.0, 3.0), TAU / STEPS as f64)
        .expect("nonzero axis");
    let mut m64 = DAffine3::IDENTITY;
    for _ in 0..STEPS {
        m64 = step64 * m64;
    }
    let ortho64 = {
        let l = m64.matrix3;
        let e = l.transpose() * l - glam::DMat3::IDENTITY;
        [e.x_axis, e.y_axis, e.z_axis]
            .iter()
            .map(|c| c.abs().max_element())
            .fold(0.0, f64::max)
    };
    println!(
        "1e6 rotations of 2pi/1e6: f32 |R^T R - I| = {raw_ortho:.2e}, |R - I| = {raw_angle:.2e}; \
         after reorthonormalize {fixed_ortho:.2e}; renormalized every 1000 steps {periodic_ortho:.2e}; \
         f64 |R^T R - I| = {ortho64:.2e}; the f32 step itself: {step_ortho:.2e}"
    );
    // f32 drift is real but bounded (a random walk of half-ulp errors plus the rounding of the
    // step itself) ...
    assert!(
        raw_ortho > 1e-7 && raw_ortho < 1e-2,
        "raw drift {raw_ortho:e}"
    );
    // ... and one polar step removes it, as does renormalizing as you go.
    assert!(fixed_ortho < 1e-6, "after reorthonormalize {fixed_ortho:e}");
    assert!(periodic_ortho < 1e-6, "periodic {periodic_ortho:e}");
    assert!(ortho64 < 1e-9, "f64 drift {ortho64:e}");
}

#[test]
fn reorthonormalize_finds_the_nearest_rotation() {
    // A rotation with noise: the polar factor is closer to the original than Gram-Schmidt's
    // first-axis-first answer would need to be, and exactly orthonormal.
    let r = Mat3::from(
        affine3::rotation_axis(Vec3::new(0.3, -1.0, 0.2), 0.9)
            .unwrap()
            .matrix3,
    );
    let noisy = r + Mat3::from_cols_array(&[1e-3, -2e-3, 0.0, 5e-4, 1e-3, -1e-3, 0.0, 2e-3, -5e-4]);
    let fixed = affine3::reorthonormalize(&noisy).expect("near a rotation");
    assert!(affine3::orthonormality_error(&fixed) < 1e-6);
    assert!(fixed.abs_diff_eq(r, 3e-3));
    assert!((fixed.determinant() - 1.0).abs() < 1e-6);
    // Reflections stay reflections; singular and non-finite input gives None.
    let mirror = affine3::reorthonormalize(&Mat3::from_diagonal(Vec3::new(2.0, 1.0, -1.0)))
        .expect("nonsingular");
    assert!(mirror.abs_diff_eq(Mat3::from_diagonal(Vec3::new(1.0, 1.0, -1.0)), 1e-7));
    assert_eq!(affine3::reorthonormalize(&Mat3::ZERO), None);
    assert_eq!(
        affine3::reorthonormalize(&Mat3::from_diagonal(Vec3::NAN)),
        None
    );
}

#[test]
fn near_singular_inverses_return_none_not_garbage() {
    let nearly_parallel =
        |eps: f32| Affine3A::from_mat3(Mat3::from_cols(Vec3::X, Vec3::new(1.0, eps, 0.0), Vec3::Z));
    for eps in [0.0, 1e-9, 1e-7] {
        let m = nearly_parallel(eps);
        assert_eq!(affine3::try_inverse(&m), None, "eps {eps}");
        assert_eq!(normal_matrix(&m), None, "eps {eps}");
    }
    // glam's plain inverse gives non-finite or huge entries for the same input.
    assert!(!nearly_parallel(0.0).inverse().is_finite());
    // Just above the threshold, the inverse exists and is accurate to its conditioning.
    let m = nearly_parallel(1e-4);
    let inv = affine3::try_inverse(&m).expect("conditioned enough");
    assert!((m * inv).abs_diff_eq(Affine3A::IDENTITY, 1e-3));
    // 2D likewise, and rank-1 shears.
    let flat = Affine2::from_cols_array(&[1.0, 2.0, 2.0, 4.0, 0.0, 0.0]);
    assert_eq!(affine2::try_inverse(&flat), None);
    assert_eq!(
        affine2::try_inverse(&affine2::scale_xy(1e-30, 1.0)).map(|_| ()),
        Some(())
    );
    // Non-finite input.
    assert_eq!(affine3::try_inverse(&affine3::translation(Vec3::NAN)), None);
    assert_eq!(
        affine3::try_inverse(&affine3::uniform_scale(f32::INFINITY)),
        None
    );
}

#[test]
fn extreme_scales_invert_decompose_and_transform_normals() {
    for s in [1e-20f32, 1e20] {
        let m = affine3::uniform_scale(s);
        let inv = affine3::try_inverse(&m).expect("a uniform scale is invertible at any size");
        assert!(((inv.matrix3.x_axis.x * s) - 1.0).abs() < 1e-6, "scale {s}");
        assert!((m * inv).abs_diff_eq(Affine3A::IDENTITY, 1e-6), "scale {s}");
        // The exact normal matrix is (1/s) I; normalizing its output in f32 overflows (or
        // underflows) at these scales, which is what `shading_normal_matrix` is for.
        let exact = normal_matrix(&m).expect("invertible");
        assert!((exact.y_axis.y * s - 1.0).abs() < 1e-6, "scale {s}");
        let n = affine3::shading_normal_matrix(&m).expect("invertible") * Vec3::Y;
        assert!((n.normalize() - Vec3::Y).length() < 1e-6, "scale {s}");
        let d = decompose3(&m).expect("positive uniform scale");
        assert!(
            (d.scale / s - Vec3::ONE).abs().max_element() < 1e-6,
            "scale {s}: {}",
            d.scale
        );
        assert!(d.shear.length() < 1e-6);
        let p = m.transform_point3(Vec3::new(1.0, -2.0, 3.0));
        assert!((p / s - Vec3::new(1.0, -2.0, 3.0)).length() < 1e-5);
    }
    // Mixed extremes are well conditioned column by column.
    let m = affine3::scale(Vec3::new(1e-20, 1.0, 1e20));
    let inv = affine3::try_inverse(&m).expect("orthogonal columns");
    assert!(((inv.matrix3.z_axis.z * 1e20) - 1.0).abs() < 1e-6);
    let m2 = affine2::scale_xy(1e-20, 1e20);
    assert!(affine2::try_inverse(&m2).is_some());
    let d = decompose2(&m2).expect("positive scales");
    assert!((d.scale.x / 1e-20 - 1.0).abs() < 1e-6 && (d.scale.y / 1e20 - 1.0).abs() < 1e-6);
}

#[test]
fn tiny_and_huge_angles() {
    // 1e-8 rad: cos rounds to 1 in f32 but the sine survives, relative error < 1e-7.
    let m = affine3::rotation_z(1e-8);
    let p = m.transform_point3(Vec3::X);
    assert_eq!(p.x, 1.0);
    assert!((p.y / 1e-8 - 1.0).abs() < 1e-7, "{p}");
    assert!(affine3::orthonormality_error(&Mat3::from(m.matrix3)) < 1e-7);
    let r = affine3::rotation_axis(Vec3::new(1.0, 1.0, 0.0), 1e-8).expect("axis");
    assert!(affine3::orthonormality_error(&Mat3::from(r.matrix3)) < 1e-7);
    // 1e6 rad (exact in f32): the f64 evaluation reduces the argument correctly; check against
    // an independent reduction 1e6 mod 2 pi (error ~1e-10) and against Rodrigues.
    let big = 1e6f32;
    let reduced = (f64::from(big)).rem_euclid(TAU);
    let m = affine3::rotation_z(big);
    let expected = (reduced.cos() as f32, reduced.sin() as f32);
    assert!((m.matrix3.x_axis.x - expected.0).abs() < 1e-7, "{m}");
    assert!((m.matrix3.x_axis.y - expected.1).abs() < 1e-7, "{m}");
    let rod = affine3::rotation_axis(Vec3::Z, big).expect("axis");
    assert!(rod.abs_diff_eq(m, 1e-7));
    assert!(affine3::orthonormality_error(&Mat3::from(m.matrix3)) < 1e-7);
    let m2 = affine2::rotation(big);
    assert!((m2.matrix2.x_axis.x - expected.0).abs() < 1e-7);
    // Non-finite angles give a non-finite matrix (no panic) or None where Option is returned.
    assert!(!affine3::rotation_x(f32::NAN).is_finite());
    assert_eq!(affine3::rotation_axis(Vec3::Z, f32::INFINITY), None);
}

#[test]
fn perspective_with_near_1e_minus_4_and_far_1e7() {
    let (near, far) = (1e-4f32, 1e7f32);
    let std = perspective(1.0, 1.0, near, far, DepthRange::ZeroToOne);
    let rev = perspective_reversed(1.0, 1.0, near, far, DepthRange::ZeroToOne);
    let z = |m: &glam::Mat4, d: f32| m.project_point3(Vec3::new(0.0, 0.0, -d)).z;
    assert!(z(&std, near).abs() < 1e-6 && (z(&std, far) - 1.0).abs() < 1e-6);
    assert!((z(&rev, near) - 1.0).abs() < 1e-6 && z(&rev, far).abs() < 1e-6);
    // In f32 arithmetic, reversed depth is monotone over the whole range. Standard depth is not
    // even that: beyond a few hundred units `z_clip = A z + B` with A ~ -1 and B ~ -1e-4 is
    // rounding noise, so it may step back by an ulp (seen at d ~ 521); it never does more.
    let (mut last_std, mut last_rev) = (f32::NEG_INFINITY, f32::INFINITY);
    let mut backsteps = 0;
    let mut d = near;
    while d <= far {
        let (s, r) = (z(&std, d), z(&rev, d));
        assert!(r <= last_rev, "reversed depth not monotone at {d}");
        if s < last_std {
            backsteps += 1;
            assert!(
                last_std - s <= f32::EPSILON,
                "standard depth stepped back {} at {d}",
                last_std - s
            );
        }
        last_std = last_std.max(s);
        last_rev = r;
        d *= 1.05;
    }
    println!("near 1e-4, far 1e7, f32 [0,1]: {backsteps} one-ulp backsteps in 1.05x steps");
    // Standard f32 depth cannot tell 1e6 from 2e6 here; reversed tells 1e6 from 1.001e6.
    assert_eq!(z(&std, 1e6), z(&std, 2e6));
    assert!(z(&rev, 1e6) > z(&rev, 1.001e6));
    // x and y are unaffected by the extreme planes: a point at 45 degrees off axis.
    let focal = 1.0 / 0.5f32.tan();
    for d in [1e-4f32, 1.0, 1e6] {
        let p = std.project_point3(Vec3::new(0.5 * d, -0.25 * d, -d));
        assert!(
            (p.x - 0.5 * focal).abs() < 1e-5 && (p.y + 0.25 * focal).abs() < 1e-5,
            "{p}"
        );
    }
}

#[test]
fn degenerate_cameras() {
    let eye = Vec3::new(1.0, 2.0, 3.0);
    assert_eq!(try_look_at(eye, eye, Vec3::Y), None);
    assert_eq!(try_look_towards(eye, Vec3::Y * 3.0, Vec3::Y), None);
    assert_eq!(try_look_towards(eye, Vec3::Y, -Vec3::Y), None);
    assert_eq!(try_look_towards(eye, -Vec3::Z, Vec3::ZERO), None);
    assert_eq!(try_look_towards(eye, Vec3::NAN, Vec3::Y), None);
    assert_eq!(try_look_towards(Vec3::INFINITY, -Vec3::Z, Vec3::Y), None);
    assert_eq!(
        view::try_view_rotation_f64(DVec3::X, DVec3::new(1.0, 1e-9, 0.0)),
        None
    );
    // The never-failing forms give a rigid, finite view in every case.
    let cases = [
        look_at(eye, eye, Vec3::Y),
        look_towards(eye, Vec3::Y, Vec3::Y),
        look_towards(eye, -Vec3::Z, Vec3::NAN),
        look_towards(Vec3::NAN, Vec3::X, Vec3::Y),
        look_towards(eye, Vec3::new(1.0, 1.0, 1.0), Vec3::new(2.0, 2.0, 2.0)),
    ];
    for (k, v) in cases.iter().enumerate() {
        assert!(v.is_finite(), "case {k}");
        let r = Mat3::from(v.matrix3);
        assert!(affine3::orthonormality_error(&r) < 1e-6, "case {k}: {r}");
        assert!((r.determinant() - 1.0).abs() < 1e-6, "case {k}");
    }
    // The fallback keeps the requested gaze.
    let v = look_towards(Vec3::ZERO, -Vec3::Y, Vec3::Y);
    assert!((v.transform_vector3(-Vec3::Y) + Vec3::Z).length() < 1e-6);
}

#[test]
fn decomposition_reports_singular_reflected_and_non_finite_input() {
    assert_eq!(
        decompose3(&affine3::scale(Vec3::new(1.0, 0.0, 1.0))),
        Err(DecomposeError::Singular)
    );
    assert_eq!(
        decompose3(&affine3::scale(Vec3::new(1.0, 1.0, -1.0))),
        Err(DecomposeError::Reflection)
    );
    assert_eq!(
        decompose3(&affine3::translation(Vec3::NAN)),
        Err(DecomposeError::NotFinite)
    );
    assert_eq!(
        decompose2(&affine2::reflection(Vec2::Y).unwrap()),
        Err(DecomposeError::Reflection)
    );
    assert_eq!(
        decompose2(&affine2::shear_x(f32::INFINITY)),
        Err(DecomposeError::NotFinite)
    );
    // A reflection with rotation and shear decomposes with a negative last scale and recomposes.
    let m = affine3::rotation_y(0.7)
        * affine3::scale(Vec3::new(2.0, -1.0, 3.0))
        * affine3::rotation_x(0.2);
    let d = decompose3_with_reflection(&m).expect("nonsingular");
    assert!(d.scale.z < 0.0);
    assert!(d.to_affine().abs_diff_eq(m, 1e-5));
    assert_eq!(
        DecomposeError::Singular.to_string(),
        "transform is singular"
    );
}

#[test]
fn invalid_projection_and_viewport_input_never_panics() {
    let depth = DepthRange::ZeroToOne.standard();
    let e = |fovy, aspect, near, far| try_perspective(fovy, aspect, near, far, depth).err();
    assert_eq!(e(f32::NAN, 1.0, 0.1, 1.0), Some(ProjectionError::NotFinite));
    assert_eq!(e(0.0, 1.0, 0.1, 1.0), Some(ProjectionError::FieldOfView));
    assert_eq!(
        e(std::f32::consts::PI, 1.0, 0.1, 1.0),
        Some(ProjectionError::FieldOfView)
    );
    assert_eq!(e(1.0, -1.0, 0.1, 1.0), Some(ProjectionError::Aspect));
    assert_eq!(e(1.0, 1.0, -0.1, 1.0), Some(ProjectionError::Near));
    assert_eq!(e(1.0, 1.0, 0.1, 0.1), Some(ProjectionError::Far));
    assert_eq!(e(1.0, 1.0, 0.1, f32::INFINITY), None);
    // The unchecked forms return something non-finite instead of panicking.
    assert!(!perspective(1.0, 0.0, 0.1, 1.0, DepthRange::ZeroToOne).is_finite());
    assert_eq!(Viewport::new(0, 1), None);
    let vp = Viewport::new(u32::MAX, u32::MAX).expect("nonzero");
    assert!(vp.ndc_to_window(Vec3::ONE).is_finite());
    assert!(vp.ndc_to_window(Vec3::NAN).is_nan());
    assert_eq!(normal_matrix(&affine3::scale(Vec3::NAN)), None);
    // The normal matrix ignores translation, finite or not.
    assert_eq!(
        normal_matrix(&affine3::translation(Vec3::NAN)),
        Some(Mat3::IDENTITY)
    );
    assert_eq!(affine2::reflection(Vec2::NAN), None);
}
