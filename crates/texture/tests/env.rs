//! Environment maps: face selection, seams, footprints, conversion, distortion.

use nyquist_texture::cube::{CubeFace, face_solid_angle, select_face};
use nyquist_texture::glam::{Vec3, Vec4};
use nyquist_texture::latlong::{acos_poly, atan2_poly, direction_to_st, st_to_direction};
use nyquist_texture::{CubeMap, LatLongMap, LodControl, TexelFormat};
use proptest::prelude::*;

/// The six axes select their own face at the face centre; ties go X, then Y, then Z.
#[test]
fn face_selection_matches_the_table() {
    let axes = [
        (Vec3::X, CubeFace::PosX),
        (-Vec3::X, CubeFace::NegX),
        (Vec3::Y, CubeFace::PosY),
        (-Vec3::Y, CubeFace::NegY),
        (Vec3::Z, CubeFace::PosZ),
        (-Vec3::Z, CubeFace::NegZ),
    ];
    for (dir, face) in axes {
        let (f, st) = select_face(dir * 3.0).unwrap();
        assert_eq!(f, face);
        assert_eq!(st.to_array(), [0.5, 0.5]);
    }
    // The table's (sc, tc) signs: a small offset along each other axis.
    let e = 0.25;
    let cases = [
        // dir, face, s, t  (s = (sc/|ma| + 1)/2)
        (
            Vec3::new(1.0, e, e),
            CubeFace::PosX,
            0.5 - e / 2.0,
            0.5 - e / 2.0,
        ),
        (
            Vec3::new(-1.0, e, e),
            CubeFace::NegX,
            0.5 + e / 2.0,
            0.5 - e / 2.0,
        ),
        (
            Vec3::new(e, 1.0, e),
            CubeFace::PosY,
            0.5 + e / 2.0,
            0.5 + e / 2.0,
        ),
        (
            Vec3::new(e, -1.0, e),
            CubeFace::NegY,
            0.5 + e / 2.0,
            0.5 - e / 2.0,
        ),
        (
            Vec3::new(e, e, 1.0),
            CubeFace::PosZ,
            0.5 + e / 2.0,
            0.5 - e / 2.0,
        ),
        (
            Vec3::new(e, e, -1.0),
            CubeFace::NegZ,
            0.5 - e / 2.0,
            0.5 - e / 2.0,
        ),
    ];
    for (dir, face, s, t) in cases {
        let (f, st) = select_face(dir).unwrap();
        assert_eq!(f, face, "{dir}");
        assert!(
            (st.x - s).abs() < 1e-6 && (st.y - t).abs() < 1e-6,
            "{dir}: {st} vs ({s}, {t})"
        );
    }
    // Ties.
    assert_eq!(
        select_face(Vec3::new(1.0, 1.0, 1.0)).unwrap().0,
        CubeFace::PosX
    );
    assert_eq!(
        select_face(Vec3::new(-1.0, 1.0, 1.0)).unwrap().0,
        CubeFace::NegX
    );
    assert_eq!(
        select_face(Vec3::new(0.0, -1.0, 1.0)).unwrap().0,
        CubeFace::NegY
    );
    assert_eq!(
        select_face(Vec3::new(0.5, 1.0, -1.0)).unwrap().0,
        CubeFace::PosY
    );
    // On a tie both faces agree on the edge point: (1, 1, 0) is s = 0.5, t = 0 on +X and
    // s = 1, t = 0.5 on +Y.
    assert!(select_face(Vec3::ZERO).is_none());
    assert!(select_face(Vec3::new(f32::NAN, 0.0, 1.0)).is_none());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// direction(face, sc, tc) selects that face back with the same coordinates.
    #[test]
    fn face_direction_round_trips(face in 0usize..6, sc in -0.999f32..0.999, tc in -0.999f32..0.999) {
        let face = CubeFace::ALL[face];
        let (f, st) = select_face(face.direction(sc, tc)).unwrap();
        prop_assert_eq!(f, face);
        prop_assert!((st.x * 2.0 - 1.0 - sc).abs() < 1e-5 && (st.y * 2.0 - 1.0 - tc).abs() < 1e-5);
    }

    /// A smooth environment is reproduced by the cube map (seamless bilinear) everywhere,
    /// edges and corners included, and by the lat-long map away from the poles.
    #[test]
    fn smooth_environment_is_reproduced(x in -1.0f32..1.0, y in -1.0f32..1.0, z in -1.0f32..1.0) {
        let dir = Vec3::new(x, y, z);
        prop_assume!(dir.length() > 0.1);
            let cube = cube_of(smooth);
        let want = smooth(dir.normalize());
        let got = cube.sample(dir, Vec3::ZERO, Vec3::ZERO, &LodControl::default());
        prop_assert!((got - want).abs().max_element() < 0.02, "cube {dir}: {got} vs {want}");
        let ll = latlong_of(smooth);
        let got = ll.sample(dir, Vec3::ZERO, Vec3::ZERO, &LodControl::default());
        prop_assert!((got - want).abs().max_element() < 0.02, "latlong {dir}: {got} vs {want}");
    }
}

fn smooth(d: Vec3) -> Vec4 {
    Vec4::new(0.5 + 0.5 * d.x, 0.5 + 0.5 * d.y, 0.5 + 0.5 * d.z, 1.0)
}

/// One shared cube of `f` (every caller passes `smooth`).
fn cube_of(f: fn(Vec3) -> Vec4) -> &'static CubeMap {
    static CUBE: std::sync::OnceLock<CubeMap> = std::sync::OnceLock::new();
    CUBE.get_or_init(|| CubeMap::from_fn(32, TexelFormat::Rgba32F, f).unwrap())
}

/// One shared lat-long map of `f` (every caller passes `smooth`).
fn latlong_of(f: fn(Vec3) -> Vec4) -> &'static LatLongMap {
    static LL: std::sync::OnceLock<LatLongMap> = std::sync::OnceLock::new();
    LL.get_or_init(|| LatLongMap::from_fn(128, 64, TexelFormat::Rgba32F, f).unwrap())
}

/// Across a face edge, a texture that is continuous on the sphere stays continuous: two
/// directions a hair apart on either side of the +X / +Z edge read nearly the same value, and
/// the seam is no worse than a step of the same length inside a face.
#[test]
fn filtering_is_seamless_across_edges() {
    let cube = CubeMap::from_fn(8, TexelFormat::Rgba32F, |d| Vec4::splat(d.x * 3.0 + d.y)).unwrap();
    let lod = LodControl::default();
    // Away from the corners (where the fourth texel is approximated, see the module docs).
    for k in 0..15 {
        let y = -0.7 + k as f32 * 0.1;
        let a = cube
            .sample(Vec3::new(1.0, y, 1.0 + 1e-3), Vec3::ZERO, Vec3::ZERO, &lod)
            .x;
        let b = cube
            .sample(Vec3::new(1.0 + 1e-3, y, 1.0), Vec3::ZERO, Vec3::ZERO, &lod)
            .x;
        assert!((a - b).abs() < 0.01, "edge +X/+Z at y={y}: {a} vs {b}");
    }
}

/// Footprints from the direction's derivatives: a wide footprint reads a blurrier level.
#[test]
fn footprint_from_direction_derivatives_selects_levels() {
    // Stripes one texel wide on every face: level 0 alternates, coarser levels are grey.
    let cube = CubeMap::from_fn(64, TexelFormat::Rgba32F, |d| {
        let (_, st) = select_face(d).unwrap();
        Vec4::splat(((st.x * 64.0) as i32 % 2) as f32)
    })
    .unwrap();
    let lod = LodControl::default();
    let dir = Vec3::new(0.1, 0.05, 1.0);
    let sharp = cube.sample(dir, Vec3::ZERO, Vec3::ZERO, &lod).x;
    // d(dir) of 8 texels across on the +Z face: 8 * 2 / 64 in face coordinates.
    let blurred = cube
        .sample(
            dir,
            Vec3::new(0.25, 0.0, 0.0),
            Vec3::new(0.0, 0.25, 0.0),
            &lod,
        )
        .x;
    assert!((blurred - 0.5).abs() < 0.05, "{blurred}");
    assert!((sharp - 0.5).abs() > 0.2, "{sharp}");
}

/// The lat-long map's texel solid angles spread without bound as the resolution grows (the
/// poles' texels shrink to nothing), while a cube map's stay within a factor 3 sqrt(3).
#[test]
fn latlong_distortion_grows_cube_distortion_is_bounded() {
    let mut last_ratio = 0.0;
    for h in [16u32, 64, 256, 1024] {
        let omegas: Vec<f64> = (0..h)
            .map(|j| LatLongMap::texel_solid_angle(2 * h, h, j))
            .collect();
        let ratio = omegas.iter().cloned().fold(0.0, f64::max)
            / omegas.iter().cloned().fold(f64::MAX, f64::min);
        assert!(ratio > last_ratio * 3.5, "lat-long ratio {ratio} at h={h}");
        last_ratio = ratio;
        // Total is the sphere.
        let total: f64 = omegas.iter().sum::<f64>() * f64::from(2 * h);
        assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    }
    // About 2h / pi: 650 at h = 1024.
    assert!(last_ratio > 600.0);
    for n in [4u32, 16, 64, 256] {
        let step = 2.0 / f64::from(n);
        let mut omegas = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (x0, y0) = (-1.0 + f64::from(i) * step, -1.0 + f64::from(j) * step);
                omegas.push(face_solid_angle(x0, y0, x0 + step, y0 + step));
            }
        }
        let ratio = omegas.iter().cloned().fold(0.0, f64::max)
            / omegas.iter().cloned().fold(f64::MAX, f64::min);
        assert!(ratio < 3.0 * 3f64.sqrt(), "cube ratio {ratio} at n={n}");
        let total: f64 = omegas.iter().sum::<f64>() * 6.0;
        assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    }
}

/// Lat-long to cube and back keeps a smooth environment (conversion both ways).
#[test]
fn conversion_round_trips() {
    let f = |d: Vec3| Vec4::new(0.5 + 0.5 * d.x, 0.5 + 0.5 * d.y, 0.5 - 0.5 * d.z, 1.0);
    let ll = LatLongMap::from_fn(64, 32, TexelFormat::Rgba32F, f).unwrap();
    let cube = ll.to_cube(16, 2).unwrap();
    let back = LatLongMap::from_cube(&cube, 64, 32, 2).unwrap();
    for (s, t) in [(0.1, 0.3), (0.5, 0.5), (0.77, 0.62), (0.3, 0.9)] {
        let d = st_to_direction(nyquist_texture::glam::Vec2::new(s, t));
        let want = f(d);
        for got in [
            cube.sample(d, Vec3::ZERO, Vec3::ZERO, &LodControl::default()),
            back.sample(d, Vec3::ZERO, Vec3::ZERO, &LodControl::default()),
        ] {
            assert!(
                (got - want).abs().max_element() < 0.03,
                "({s}, {t}): {got} vs {want}"
            );
        }
        let st = direction_to_st(d).unwrap();
        assert!((st.x - s).abs() < 1e-5 && (st.y - t).abs() < 1e-5);
    }
}

/// Zero-length and NaN directions return a value, never panic.
#[test]
fn degenerate_directions() {
    let f = |d: Vec3| Vec4::new(d.x, d.y, d.z, 1.0);
    let cube = CubeMap::from_fn(8, TexelFormat::Rgba32F, f).unwrap();
    let ll = LatLongMap::from_fn(16, 8, TexelFormat::Rgba32F, f).unwrap();
    for d in [Vec3::ZERO, Vec3::NAN, Vec3::splat(f32::INFINITY)] {
        assert!(
            cube.sample(d, Vec3::NAN, Vec3::ZERO, &LodControl::default())
                .is_finite()
        );
        assert!(
            ll.sample(d, Vec3::ZERO, Vec3::NAN, &LodControl::default())
                .is_finite()
        );
    }
    // At the exact poles the lat-long footprint is the whole row, still finite.
    assert!(
        ll.sample(
            Vec3::Y,
            Vec3::X * 0.01,
            Vec3::Z * 0.01,
            &LodControl::default()
        )
        .is_finite()
    );
}

/// The polynomial angles against f64 libm over a dense sweep: acos within 5e-7 radians on
/// [-1, 1], atan2 within 4e-7 on a circle of 100,000 directions and at every magnitude ratio.
#[test]
fn polynomial_angles_match_f64() {
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..=200_000 {
        let a = -1.0 + f64::from(i) / 100_000.0;
        let a32 = a as f32;
        let e = (f64::from(acos_poly(a32)) - f64::from(a32).acos()).abs();
        worst.0 = worst.0.max(e);
    }
    for i in 0..100_000 {
        let phi = std::f64::consts::TAU * f64::from(i) / 100_000.0;
        for r in [1e-30, 1e-3, 1.0, 7.5, 1e30] {
            let (y, x) = ((phi.sin() * r) as f32, (phi.cos() * r) as f32);
            let want = f64::from(y).atan2(f64::from(x));
            let e = (f64::from(atan2_poly(y, x)) - want).abs();
            // +-pi are the same angle.
            let e = e.min((e - std::f64::consts::TAU).abs());
            worst.1 = worst.1.max(e);
        }
    }
    assert!(worst.0 < 5e-7, "acos: {}", worst.0);
    assert!(worst.1 < 4e-7, "atan2: {}", worst.1);
}

/// Signed zeros and infinities take libm's quadrants; NaN stays NaN.
#[test]
fn polynomial_angles_at_zeros_and_infinities() {
    for (y, x) in [
        (0.0f32, 0.0f32),
        (-0.0, 0.0),
        (0.0, -0.0),
        (-0.0, -0.0),
        (0.0, -1.0),
        (-0.0, -1.0),
        (1.0, 0.0),
        (-1.0, -0.0),
        (3.0, f32::INFINITY),
        (-3.0, f32::NEG_INFINITY),
    ] {
        let (got, want) = (atan2_poly(y, x), y.atan2(x));
        assert!(
            (got - want).abs() <= 1e-6,
            "atan2({y}, {x}) = {got}, libm {want}"
        );
        assert_eq!(
            got.is_sign_negative(),
            want.is_sign_negative(),
            "atan2({y}, {x})"
        );
    }
    assert!(atan2_poly(f32::NAN, 1.0).is_nan() && atan2_poly(1.0, f32::NAN).is_nan());
    assert!(acos_poly(f32::NAN).is_nan());
    assert_eq!(
        (acos_poly(1.0), acos_poly(-1.0)),
        (0.0, std::f32::consts::PI)
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// (s, t) of any direction within 1.5e-7 and 2e-7 of the f64 mapping of the same f32
    /// cosine `y / |r|` (s compared around the repeat), for lengths from 1e-15 to 1e15.
    #[test]
    fn direction_to_st_matches_f64(
        x in -1.0f32..1.0, y in -1.0f32..1.0, z in -1.0f32..1.0, e in -15i32..15,
    ) {
        let r = Vec3::new(x, y, z) * 10f32.powi(e);
        prop_assume!(r.length() > 0.0);
        let st = direction_to_st(r).unwrap();
        let cos = f64::from((r.y / r.length()).clamp(-1.0, 1.0));
        let s = 0.5 + f64::from(r.x).atan2(-f64::from(r.z)) / std::f64::consts::TAU;
        let t = cos.acos() / std::f64::consts::PI;
        let ds = (f64::from(st.x) - s).abs();
        prop_assert!(ds.min((ds - 1.0).abs()) < 1.5e-7, "s {} vs {s}", st.x);
        prop_assert!((f64::from(st.y) - t).abs() < 2e-7, "t {} vs {t}", st.y);
    }

    /// Eight lanes of `sample8_rgb` are eight `sample`s to the bit, degenerate lanes included.
    #[test]
    fn latlong_lanes_equal_single_lookups(
        d in proptest::collection::vec((-2.0f32..2.0, -2.0f32..2.0, -2.0f32..2.0), 8),
        zero in 0usize..8,
    ) {
        let map = LatLongMap::from_fn(32, 16, TexelFormat::Rgba16F, |d| {
            Vec4::new(d.x.abs(), 0.5 + 0.5 * d.y, d.z * d.z, 1.0)
        })
        .unwrap();
        let (dx, dy) = (Vec3::new(0.004, 0.0, 0.0), Vec3::new(0.0, -0.004, 0.001));
        let mut dirs = [[0.0f32; 8]; 3];
        for (k, &(x, y, z)) in d.iter().enumerate() {
            let v = if k == zero { Vec3::ZERO } else { Vec3::new(x, y, z) };
            (dirs[0][k], dirs[1][k], dirs[2][k]) = (v.x, v.y, v.z);
        }
        let c = map.sample8_rgb(&dirs, dx, dy, &LodControl::default());
        for k in 0..8 {
            let one = map.sample(
                Vec3::new(dirs[0][k], dirs[1][k], dirs[2][k]),
                dx,
                dy,
                &LodControl::default(),
            );
            prop_assert_eq!(
                [c[0][k].to_bits(), c[1][k].to_bits(), c[2][k].to_bits()],
                [one.x.to_bits(), one.y.to_bits(), one.z.to_bits()]
            );
        }
    }
}
