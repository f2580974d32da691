//! Algebraic laws of the transforms, as property tests. Each law states its tolerance; proptest
//! prints the (shrunk) inputs of a failure, and the assertion messages print the values.

use nyquist_math::batch::{Points3, Points4};
use nyquist_math::decompose::{decompose2, decompose3};
use nyquist_math::glam::{Affine2, Affine3A, Mat3, Quat, Vec2, Vec3};
use nyquist_math::{
    DepthRange, affine2, affine3, perspective_f64, projection::course, try_look_at, view,
};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        ..ProptestConfig::default()
    }
}

fn angle() -> impl Strategy<Value = f32> {
    -100.0f32..100.0
}

fn vec2(range: f32) -> impl Strategy<Value = Vec2> {
    (-range..range, -range..range).prop_map(|(x, y)| Vec2::new(x, y))
}

fn vec3(range: f32) -> impl Strategy<Value = Vec3> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A unit axis, drawn away from zero before normalizing.
fn axis() -> impl Strategy<Value = Vec3> {
    vec3(1.0)
        .prop_filter("axis not near zero", |v| v.length() > 0.1)
        .prop_map(Vec3::normalize)
}

fn positive_scale3() -> impl Strategy<Value = Vec3> {
    (0.01f32..100.0, 0.01f32..100.0, 0.01f32..100.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A well-conditioned 3D affine map: T R S with scales in [0.1, 10].
fn affine3() -> impl Strategy<Value = Affine3A> {
    (
        vec3(100.0),
        axis(),
        angle(),
        (0.1f32..10.0, 0.1f32..10.0, 0.1f32..10.0),
    )
        .prop_map(|(t, a, th, (sx, sy, sz))| {
            affine3::translation(t)
                * affine3::rotation_axis(a, th).expect("unit axis")
                * affine3::scale(Vec3::new(sx, sy, sz))
        })
}

fn affine2() -> impl Strategy<Value = Affine2> {
    (
        vec2(100.0),
        angle(),
        -2.0f32..2.0,
        0.1f32..10.0,
        0.1f32..10.0,
    )
        .prop_map(|(t, th, k, sx, sy)| {
            affine2::translation(t)
                * affine2::rotation(th)
                * affine2::shear_x(k)
                * affine2::scale_xy(sx, sy)
        })
}

/// A rotation constructor taking an angle and (maybe ignoring) an axis.
type Rotation = fn(f32, Vec3) -> Affine3A;

/// `1 + max |entry|`: the scale of a matrix's rounding errors.
fn norm(entries: &[f32]) -> f32 {
    1.0 + entries.iter().map(|x| x.abs()).fold(0.0, f32::max)
}

fn max_abs_diff3(a: Mat3, b: Mat3) -> f32 {
    (a - b)
        .to_cols_array()
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f32::max)
}

fn linear(m: &Affine3A) -> Mat3 {
    Mat3::from(m.matrix3)
}

proptest! {
    #![proptest_config(config())]

    /// R(-t) = R(t)^-1 = R(t)^T and det R = 1, to 1e-6 per entry (f32 round-off of
    /// entries of size <= 1), for the x, y, z and arbitrary-axis rotations.
    #[test]
    fn rotation_inverse_is_transpose_and_negative_angle(t in angle(), a in axis()) {
        let rotations: [(&str, Rotation); 4] = [
            ("x", |t, _| affine3::rotation_x(t)),
            ("y", |t, _| affine3::rotation_y(t)),
            ("z", |t, _| affine3::rotation_z(t)),
            ("axis", |t, a| affine3::rotation_axis(a, t).expect("unit axis")),
        ];
        for (name, r) in rotations {
            let m = linear(&r(t, a));
            let minus = linear(&r(-t, a));
            let inv = linear(&affine3::try_inverse(&r(t, a)).expect("rotation is invertible"));
            prop_assert!(max_abs_diff3(minus, m.transpose()) < 1e-6, "{name}: R(-t) != R^T, {m}");
            prop_assert!(max_abs_diff3(inv, m.transpose()) < 1e-6, "{name}: R^-1 != R^T, {m}");
            prop_assert!((m.determinant() - 1.0).abs() < 1e-6, "{name}: det {}", m.determinant());
        }
        let r2 = affine2::rotation(t);
        let diff = (affine2::rotation(-t).matrix2 - r2.matrix2.transpose()).abs().to_cols_array();
        prop_assert!(diff.iter().all(|d| *d < 1e-6), "2D: {r2}");
        prop_assert!((r2.matrix2.determinant() - 1.0).abs() < 1e-6);
    }

    /// Rodrigues' formula about z equals Rz: to 1e-15 in f64, 1e-7 in f32 (the f32 matrices are
    /// the f64 ones rounded, so they differ by at most half an ulp of each entry).
    #[test]
    fn rodrigues_about_z_is_rz(t in angle()) {
        let t64 = f64::from(t);
        let rodrigues = affine3::rotation_axis_f64(glam::DVec3::Z, t64).expect("unit axis");
        prop_assert!(rodrigues.abs_diff_eq(affine3::rotation_z_f64(t64), 1e-15));
        let r32 = affine3::rotation_axis(Vec3::Z, t).expect("unit axis");
        prop_assert!(r32.abs_diff_eq(affine3::rotation_z(t), 1e-7));
    }

    /// (a b) c = a (b c), to 1e-6 (1 + |a|)(1 + |b|)(1 + |c|) with |m| the largest entry: the
    /// rounding error of a product is bounded by the sizes of its factors, not of its result
    /// (translations of size 100 may cancel).
    #[test]
    fn composition_is_associative(a in affine3(), b in affine3(), c in affine3()) {
        let left = (a * b) * c;
        let right = a * (b * c);
        let size = norm(&a.to_cols_array()) * norm(&b.to_cols_array()) * norm(&c.to_cols_array());
        prop_assert!(left.abs_diff_eq(right, 1e-6 * size), "{left} vs {right}");
        let chained = affine3::compose(&[a, b, c]);
        prop_assert!(chained.abs_diff_eq(left, 1e-6 * size));
    }

    /// 2D: (a b) c = a (b c) (the tolerance of the 3D law); a reflection is an involution with
    /// det -1 that fixes its line (to 1e-6).
    #[test]
    fn composition_2d_is_associative_and_reflections_are_involutions(
        a in affine2(), b in affine2(), c in affine2(), d in vec2(10.0), s in -10.0f32..10.0
    ) {
        let left = (a * b) * c;
        let size = norm(&a.to_cols_array()) * norm(&b.to_cols_array()) * norm(&c.to_cols_array());
        prop_assert!(left.abs_diff_eq(a * (b * c), 1e-6 * size), "{left}");
        prop_assert!(affine2::compose(&[a, b, c]).abs_diff_eq(left, 1e-6 * size));
        prop_assume!(d.length() > 1e-2);
        let r = affine2::reflection(d).expect("nonzero direction");
        prop_assert!((r * r).abs_diff_eq(Affine2::IDENTITY, 1e-6), "{}", r * r);
        prop_assert!((r.matrix2.determinant() + 1.0).abs() < 1e-6);
        let on_line = d * s;
        prop_assert!((r.transform_point2(on_line) - on_line).length() < 1e-6 * (1.0 + on_line.length()) * 4.0);
    }

    /// T(c) R T(-c) fixes c, to 1e-6 (1 + |c|) (f32 rounding of products of size |c|).
    #[test]
    fn rotation_about_a_point_fixes_it(t in angle(), c in vec3(100.0), a in axis(), c2 in vec2(100.0)) {
        let m = affine3::rotation_axis_about(c, a, t).expect("unit axis");
        let moved = m.transform_point3(c);
        prop_assert!((moved - c).length() < 1e-6 * (1.0 + c.length()) * 4.0, "c {c} -> {moved}");
        let m2 = affine2::rotation_about(t, c2);
        let moved2 = m2.transform_point2(c2);
        prop_assert!((moved2 - c2).length() < 1e-6 * (1.0 + c2.length()) * 4.0, "c {c2} -> {moved2}");
    }

    /// A A^-1 = I and A^-1 A = I. The maps have condition number <= 100 (scales in [0.1, 10]),
    /// so the linear part is checked to 100 x 8 ulp = 1e-4, and the translation, which cancels
    /// terms of size cond * |t|, to 1e-4 (1 + |t|).
    #[test]
    fn inverse_undoes(a in affine3(), b in affine2()) {
        let inv = affine3::try_inverse(&a).expect("well conditioned");
        for (name, product) in [("A A^-1", a * inv), ("A^-1 A", inv * a)] {
            let linear_err = max_abs_diff3(linear(&product), Mat3::IDENTITY);
            let t_err = Vec3::from(product.translation).length();
            let t_tol = 1e-4 * (1.0 + Vec3::from(a.translation).length());
            prop_assert!(linear_err < 1e-4, "{name}: linear part off by {linear_err:e}: {product}");
            prop_assert!(t_err < t_tol, "{name}: translation off by {t_err:e} > {t_tol:e}");
        }
        let inv2 = affine2::try_inverse(&b).expect("well conditioned");
        let p2 = b * inv2;
        prop_assert!(p2.matrix2.abs_diff_eq(glam::Mat2::IDENTITY, 1e-4), "{p2}");
        prop_assert!(p2.translation.length() < 1e-4 * (1.0 + b.translation.length()), "{p2}");
    }

    /// decompose(compose(t, r, s)) = (t, r, s): t exactly, the rotation matrix to 1e-5, scales to
    /// 1e-5 relative, shear below 1e-5 (f32 input, f64 Gram-Schmidt).
    #[test]
    fn decompose_compose_round_trips(t in vec3(100.0), a in axis(), th in angle(), s in positive_scale3()) {
        let q = Quat::from_axis_angle(a, th);
        let m = nyquist_math::decompose::compose_trs(t, q, s);
        let d = decompose3(&m).expect("TRS with positive scales decomposes");
        prop_assert_eq!(d.translation, t);
        let dr = max_abs_diff3(Mat3::from_quat(d.rotation), Mat3::from_quat(q));
        prop_assert!(dr < 1e-5, "rotation off by {dr}: {:?} vs {:?}", d.rotation, q);
        prop_assert!(((d.scale - s) / s).abs().max_element() < 1e-5, "scale {} vs {s}", d.scale);
        prop_assert!(d.shear.abs().max_element() < 1e-5, "shear {}", d.shear);
        prop_assert!(d.to_affine().abs_diff_eq(m, 1e-4 * s.max_element().max(1.0)));
    }

    /// 2D: decompose(T R H S) returns the factors (angle wrapped to (-pi, pi]) to 1e-4.
    #[test]
    fn decompose2_round_trips(t in vec2(100.0), th in -3.1f32..3.1, k in -2.0f32..2.0,
                              sx in 0.1f32..10.0, sy in 0.1f32..10.0) {
        let m = affine2::translation(t) * affine2::rotation(th) * affine2::shear_x(k)
            * affine2::scale_xy(sx, sy);
        let d = decompose2(&m).expect("positive scales decompose");
        prop_assert_eq!(d.translation, t);
        prop_assert!((d.angle - th).abs() < 1e-4, "angle {} vs {th}", d.angle);
        prop_assert!((d.shear - k).abs() < 1e-4, "shear {} vs {k}", d.shear);
        prop_assert!((d.scale - Vec2::new(sx, sy)).abs().max_element() < 1e-4 * sx.max(sy));
    }

    /// The view rotation is orthonormal with det +1 (to 1e-6), its inverse is its transpose, and
    /// the view maps the eye to the origin and the target onto the -Z axis.
    #[test]
    fn look_at_is_rigid_and_aims_down_minus_z(eye in vec3(50.0), center in vec3(50.0), up in axis()) {
        let gaze = center - eye;
        prop_assume!(gaze.length() > 1e-2 && gaze.normalize().cross(up).length() > 1e-2);
        let v = try_look_at(eye, center, up).expect("non-degenerate");
        let r = linear(&v);
        prop_assert!(affine3::orthonormality_error(&r) < 1e-6, "{r}");
        prop_assert!((r.determinant() - 1.0).abs() < 1e-6);
        let inv = affine3::try_inverse(&v).expect("rigid");
        prop_assert!(max_abs_diff3(linear(&inv), r.transpose()) < 1e-6);
        prop_assert!(v.transform_point3(eye).length() < 1e-4 * (1.0 + eye.length()));
        let target = v.transform_point3(center);
        let scale = 1.0 + eye.length() + center.length();
        prop_assert!(target.truncate().length() < 1e-4 * scale, "target at {target}");
        prop_assert!(target.z < 0.0 && (target.z + gaze.length()).abs() < 1e-4 * scale);
        // The up vector lands in the upper half of the view's y-z plane.
        prop_assert!(v.transform_vector3(up).y > 0.0);
        let rot = view::try_view_rotation_f64(gaze.as_dvec3(), up.as_dvec3()).expect("same input");
        prop_assert!(rot.as_mat3().abs_diff_eq(r, 1e-6));
    }

    /// Derived (course) and closed-form perspective agree for random frusta, to 1e-12 relative.
    #[test]
    fn course_derivation_equals_closed_form(fovy in 0.05f64..3.0, aspect in 0.2f64..5.0,
                                            near in 1e-3f64..10.0, ratio in 1.5f64..1e4) {
        let far = near * ratio;
        for depth in [DepthRange::ZeroToOne.standard(), DepthRange::ZeroToOne.reversed(),
                      DepthRange::NegOneToOne.standard(), DepthRange::NegOneToOne.reversed()] {
            let closed = perspective_f64(fovy, aspect, near, far, depth);
            let derived = -(course::to_clip(depth) * course::perspective_fov(fovy, aspect, -near, -far));
            let d = closed.to_cols_array().iter().zip(derived.to_cols_array())
                .map(|(a, b)| (a - b).abs() / a.abs().max(b.abs()).max(1.0)).fold(0.0, f64::max);
            prop_assert!(d < 1e-12, "{depth:?}: {d:e}");
        }
    }

    /// NDC depth strictly increases with distance (standard) or decreases (reversed), in f64.
    #[test]
    fn depth_is_monotone(near in 1e-3f64..1.0, ratio in 2.0f64..1e5, u in 0.0f64..1.0, v in 0.0f64..1.0) {
        let far = near * ratio;
        let (d1, d2) = (near + (far - near) * u.min(v), near + (far - near) * u.max(v));
        prop_assume!(d2 > d1 * (1.0 + 1e-9));
        for depth in [DepthRange::ZeroToOne.standard(), DepthRange::ZeroToOne.reversed(),
                      DepthRange::NegOneToOne.standard(), DepthRange::NegOneToOne.reversed()] {
            let p = perspective_f64(1.0, 1.0, near, far, depth);
            let z = |d: f64| p.project_point3(glam::DVec3::new(0.0, 0.0, -d)).z;
            let (z1, z2) = (z(d1), z(d2));
            if depth.reversed {
                prop_assert!(z1 > z2, "{depth:?}: z({d1}) = {z1}, z({d2}) = {z2}");
            } else {
                prop_assert!(z1 < z2, "{depth:?}: z({d1}) = {z1}, z({d2}) = {z2}");
            }
        }
    }

    /// Normals stay perpendicular to transformed tangents: |n' . t'| <= 1e-5 |n'| |t'|.
    #[test]
    fn normal_matrix_keeps_normals_perpendicular(a in affine3(), n in axis(), w in axis()) {
        let tangent = n.cross(w);
        prop_assume!(tangent.length() > 1e-2);
        let nm = nyquist_math::normal_matrix(&a).expect("invertible");
        let n2 = nm * n;
        let t2 = a.transform_vector3(tangent);
        prop_assert!(n2.dot(t2).abs() <= 1e-5 * n2.length() * t2.length(), "{n2} . {t2}");
    }

    /// Structure-of-arrays transforms give the same bits as glam's per-point transforms.
    #[test]
    fn soa_equals_aos_bit_for_bit(a in affine3(), pts in proptest::collection::vec(vec3(10.0), 0..40)) {
        let soa = Points3::from_points(&pts);
        let mut out = Points3::default();
        soa.transform_affine(&a, &mut out);
        let mvp = nyquist_math::perspective(1.0, 1.3, 0.1, 100.0, DepthRange::ZeroToOne)
            * glam::Mat4::from(a);
        let mut clip = Points4::default();
        soa.transform_projective(&mvp, &mut clip);
        for (i, p) in pts.iter().enumerate() {
            prop_assert_eq!(out.get(i), Some(a.transform_point3(*p)));
            prop_assert_eq!(clip.get(i), Some(mvp * p.extend(1.0)));
        }
    }
}
