//! Projection and viewport: the closed forms against the course's derivation and against glam,
//! where the planes land, what the squish keeps, monotone depth, viewport corners.

use nyquist_math::glam::camera::rh::proj;
use nyquist_math::glam::{DMat4, DVec3, DVec4, Vec3};
use nyquist_math::projection::course;
use nyquist_math::{
    DepthConvention, DepthRange, Viewport, frustum_f64, orthographic, orthographic_f64,
    perspective, perspective_f64, perspective_infinite, perspective_infinite_reversed,
    perspective_reversed,
};

const CONVENTIONS: [DepthConvention; 4] = [
    DepthRange::NegOneToOne.standard(),
    DepthRange::ZeroToOne.standard(),
    DepthRange::ZeroToOne.reversed(),
    DepthRange::NegOneToOne.reversed(),
];

/// Largest entry-wise difference, relative to the larger entry magnitude (at least 1).
fn rel_diff(a: DMat4, b: DMat4) -> f64 {
    let (a, b) = (a.to_cols_array(), b.to_cols_array());
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1.0))
        .fold(0.0, f64::max)
}

#[test]
fn closed_form_perspective_equals_course_derivation() {
    // (fovy, aspect, near, far), including the A1/A3 camera and extreme planes.
    let cases = [
        (45f64.to_radians(), 1.0, 0.1, 50.0),
        (1.2, 16.0 / 9.0, 0.01, 1e5),
        (0.3, 0.5, 1e-4, 1e7),
        (3.0, 2.0, 2.0, 3.0),
    ];
    for (fovy, aspect, near, far) in cases {
        let derived = course::perspective_fov(fovy, aspect, -near, -far);
        for depth in CONVENTIONS {
            let closed = perspective_f64(fovy, aspect, near, far, depth);
            let from_course = -(course::to_clip(depth) * derived);
            let d = rel_diff(closed, from_course);
            assert!(
                d < 1e-12,
                "{depth:?} fovy {fovy} aspect {aspect} n {near} f {far}: {d:e}"
            );
        }
    }
}

#[test]
fn closed_form_frustum_and_ortho_equal_course_derivation() {
    let (l, r, b, t, near, far) = (-0.3, 0.7, -0.2, 0.4, 0.5, 20.0);
    for depth in CONVENTIONS {
        let p = frustum_f64(l, r, b, t, near, far, depth);
        let derived = -(course::to_clip(depth) * course::perspective(l, r, b, t, -near, -far));
        assert!(rel_diff(p, derived) < 1e-13, "frustum {depth:?}");
        let o = orthographic_f64(l, r, b, t, near, far, depth);
        let derived = course::to_clip(depth) * course::ortho(l, r, b, t, -near, -far);
        assert!(rel_diff(o, derived) < 1e-13, "ortho {depth:?}");
    }
}

#[test]
fn closed_forms_agree_with_glam() {
    // An independent reference: glam's right-handed projections.
    let (fovy, aspect, near, far) = (0.9f32, 1.5, 0.1, 100.0);
    let pairs = [
        (
            perspective(fovy, aspect, near, far, DepthRange::NegOneToOne),
            proj::opengl::perspective(fovy, aspect, near, far),
        ),
        (
            perspective(fovy, aspect, near, far, DepthRange::ZeroToOne),
            proj::directx::perspective(fovy, aspect, near, far),
        ),
        (
            perspective_infinite(fovy, aspect, near, DepthRange::ZeroToOne),
            proj::directx::perspective_infinite(fovy, aspect, near),
        ),
        (
            perspective_infinite_reversed(fovy, aspect, near, DepthRange::ZeroToOne),
            proj::directx::perspective_infinite_reverse(fovy, aspect, near),
        ),
        (
            orthographic(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0, DepthRange::NegOneToOne),
            proj::opengl::orthographic(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0),
        ),
        (
            orthographic(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0, DepthRange::ZeroToOne),
            proj::directx::orthographic(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0),
        ),
    ];
    for (k, (ours, glam)) in pairs.iter().enumerate() {
        assert!(ours.abs_diff_eq(*glam, 1e-5), "case {k}: {ours} vs {glam}");
    }
}

#[test]
fn near_and_far_planes_map_to_the_documented_depths() {
    let (fovy, aspect, near, far) = (1.0, 1.3, 0.25, 40.0);
    for depth in CONVENTIONS {
        let p = perspective_f64(fovy, aspect, near, far, depth);
        for (x, y) in [(0.0, 0.0), (0.1, -0.05)] {
            let at = |d: f64| p.project_point3(DVec3::new(x * d, y * d, -d)).z;
            assert!(
                (at(near) - depth.near_ndc()).abs() < 1e-14,
                "{depth:?} near"
            );
            assert!((at(far) - depth.far_ndc()).abs() < 1e-14, "{depth:?} far");
        }
        let inf = perspective_f64(fovy, aspect, near, f64::INFINITY, depth);
        let z = |d: f64| inf.project_point3(DVec3::new(0.0, 0.0, -d)).z;
        assert!(
            (z(near) - depth.near_ndc()).abs() < 1e-14,
            "{depth:?} infinite near"
        );
        assert!(
            (z(1e300) - depth.far_ndc()).abs() < 1e-14,
            "{depth:?} infinite far"
        );
        // The infinite matrix is the limit of finite ones.
        let big = perspective_f64(fovy, aspect, near, 1e12, depth);
        assert!(rel_diff(inf, big) < 1e-11, "{depth:?} limit");
    }
    // The f32 wrappers pick the conventions they name.
    let p = perspective_reversed(1.0, 1.0, 0.1, 10.0, DepthRange::NegOneToOne);
    assert!((p.project_point3(Vec3::new(0.0, 0.0, -10.0)).z + 1.0).abs() < 1e-6);
}

#[test]
fn squish_keeps_the_near_plane_and_the_far_planes_depth() {
    let (n, f) = (-0.5, -30.0);
    let squish = course::persp_to_ortho(n, f);
    for (x, y) in [(0.0, 0.0), (0.3, -0.2), (-7.0, 4.0)] {
        // Every point of the near plane stays where it is.
        let p = DVec3::new(x, y, n);
        assert!(
            (squish.project_point3(p) - p).length() < 1e-15,
            "near point {p}"
        );
        // Far-plane points keep z and shrink in x, y by n / f.
        let q = squish.project_point3(DVec3::new(x, y, f));
        assert!(
            (q - DVec3::new(x * n / f, y * n / f, f)).length() < 1e-13,
            "far point {q}"
        );
    }
    // And the full perspective keeps x and y on the near plane (up to the window scale).
    let m = perspective_f64(1.0, 1.0, 0.5, 30.0, DepthRange::ZeroToOne.standard());
    let c = m * DVec4::new(0.2, -0.1, -0.5, 1.0);
    let focal = 1.0 / 0.5f64.tan();
    assert!((c.x / c.w - 0.2 * focal / 0.5).abs() < 1e-14);
}

#[test]
fn depth_is_monotone_in_distance_with_f32_matrices() {
    let (near, far) = (0.1f32, 100.0f32);
    let matrices = [
        (perspective(1.0, 1.0, near, far, DepthRange::ZeroToOne), 1.0),
        (
            perspective(1.0, 1.0, near, far, DepthRange::NegOneToOne),
            1.0,
        ),
        (
            perspective_reversed(1.0, 1.0, near, far, DepthRange::ZeroToOne),
            -1.0,
        ),
        (
            perspective_infinite_reversed(1.0, 1.0, near, DepthRange::ZeroToOne),
            -1.0,
        ),
    ];
    for (k, (m, sign)) in matrices.iter().enumerate() {
        let mut last = f32::NAN;
        // Geometric steps of 1 %, from the near plane to the far plane.
        let mut d = near;
        while d <= far {
            let z = m.project_point3(Vec3::new(0.0, 0.0, -d)).z * sign;
            assert!(
                last.is_nan() || z >= last,
                "matrix {k}: depth decreased at d = {d}"
            );
            last = z;
            d *= 1.01;
        }
    }
}

#[test]
fn clip_w_is_the_view_distance() {
    let m = perspective(0.8, 1.0, 0.1, 50.0, DepthRange::ZeroToOne);
    let c = m * Vec3::new(1.0, 2.0, -7.0).extend(1.0);
    assert_eq!(c.w, 7.0);
}

#[test]
fn viewport_corners_land_on_pixel_corners() {
    let vp = Viewport::new(640, 480).expect("nonzero");
    let corners = [
        (Vec3::new(-1.0, 1.0, 0.0), Vec3::new(0.0, 0.0, 0.0)),
        (Vec3::new(1.0, 1.0, 0.0), Vec3::new(640.0, 0.0, 0.0)),
        (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(0.0, 480.0, 0.0)),
        (Vec3::new(1.0, -1.0, 0.5), Vec3::new(640.0, 480.0, 0.5)),
    ];
    for (ndc, window) in corners {
        assert_eq!(vp.ndc_to_window(ndc), window);
        assert_eq!(vp.matrix().transform_point3(ndc), window);
        assert_eq!(vp.window_to_ndc(window), ndc);
    }
    // Pixel centers are half-integers: NDC of pixel (i, j)'s center, and back.
    for (i, j) in [(0, 0), (639, 479), (320, 17)] {
        let c = vp.pixel_center(i, j).expect("inside");
        let ndc = vp.window_to_ndc(c.extend(0.0));
        let back = vp.ndc_to_window(ndc);
        assert!((back.truncate() - c).length() < 1e-4, "pixel ({i}, {j})");
        assert_eq!(c.floor(), nyquist_math::glam::Vec2::new(i as f32, j as f32));
    }
    assert_eq!(vp.pixel_center(640, 0), None);
    assert_eq!(Viewport::new(0, 0), None);
}

#[test]
fn a_point_straight_ahead_lands_in_the_window_center() {
    let p = perspective(45f32.to_radians(), 1.0, 0.1, 50.0, DepthRange::ZeroToOne);
    let vp = Viewport::new(700, 700).expect("nonzero");
    let ndc = p.project_point3(Vec3::new(0.0, 0.0, -3.0));
    assert_eq!(
        vp.ndc_to_window(ndc).truncate(),
        nyquist_math::glam::Vec2::splat(350.0)
    );
}

#[test]
fn projections_unproject_and_clip_to_window() {
    use nyquist_math::homogeneous::{project_point, try_inverse4};
    let vp = Viewport::new(700, 700).expect("nonzero");
    for depth in [DepthRange::ZeroToOne, DepthRange::NegOneToOne] {
        let p = perspective(45f32.to_radians(), 1.0, 0.1, 50.0, depth);
        let inv = try_inverse4(&p).expect("a projection is invertible");
        for view in [
            Vec3::new(0.0, 0.0, -0.1),
            Vec3::new(1.0, -1.0, -5.0),
            Vec3::new(-3.0, 2.0, -49.0),
        ] {
            let ndc = project_point(&p, view).expect("in front");
            let back = project_point(&inv, ndc).expect("finite");
            assert!(
                (back - view).length() < 1e-4 * view.length(),
                "{depth:?} {view} -> {back}"
            );
            let clip = p * view.extend(1.0);
            assert_eq!(
                vp.clip_to_window(clip),
                Some(vp.ndc_to_window(clip.truncate() / clip.w))
            );
        }
    }
    // An orthographic box flattened to zero depth has no inverse.
    let flat = nyquist_math::glam::Mat4::from_scale(Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(try_inverse4(&flat), None);
}
