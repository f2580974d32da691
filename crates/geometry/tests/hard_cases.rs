//! The hard cases: slivers (aspect 1e6), vertices 1e6 px apart, vertices exactly on sample
//! points, coincident vertices, NaN and infinities, triangles crossing the near plane with one and
//! with two vertices behind it, triangles touching w = 0.

use nyquist_geometry::barycentric::{barycentric_area, barycentric_closed_form};
use nyquist_geometry::clip::{ClipClass, ClipPlanes, DepthRange, W_MIN, classify, clip_triangle};
use nyquist_geometry::fixed::{Fixed8, FixedPoint, inside_fixed, orientation_fixed};
use nyquist_geometry::interpolate::perspective_weights;
use nyquist_geometry::triangle::{inside, orientation};
use nyquist_geometry::{Mesh, MeshError, Orientation};
use nyquist_math::glam::{Vec2, Vec3, Vec4};

fn fp(x: f64, y: f64) -> FixedPoint {
    FixedPoint::snap_f64(nyquist_math::glam::DVec2::new(x, y)).unwrap()
}

/// How many of `tris` cover the sample at the centre of pixel (i, j).
fn hits(tris: &[[FixedPoint; 3]], i: i32, j: i32) -> usize {
    let s = FixedPoint::pixel_center(i, j);
    tris.iter().filter(|t| inside_fixed(**t, s)).count()
}

/// The largest aspect ratio (longest edge squared over twice the area) among non-degenerate tris.
fn thinnest(tris: &[[FixedPoint; 3]]) -> f64 {
    tris.iter()
        .filter(|t| orientation_fixed(**t) != Orientation::Degenerate)
        .map(|t| {
            let [a, b, c] = t.map(FixedPoint::to_dvec2);
            let longest = (b - a).length().max((c - b).length()).max((a - c).length());
            longest * longest / (b - a).perp_dot(c - a).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_fan_with_vertices_on_sample_points_covers_each_sample_once() {
    // The rectangle [0.5, 64.5) x [0.5, 48.5), fanned from the sample (32.5, 24.5): every vertex
    // is a sample position, and the fan's edges to the boundary pass exactly through samples (the
    // one to the top-right corner, slope -3/4, through one every 4 px). Near that corner the
    // boundary is crowded with points 1/256 px apart, making thin slivers next to that edge.
    let (x0, y0, x1, y1) = (0.5, 0.5, 64.5, 48.5);
    let eps = 1.0 / 256.0;
    let mut boundary = vec![];
    boundary.extend((0..64).map(|k| (x0 + f64::from(k), y0))); // top, left to right
    boundary.extend((0..8).map(|k| (x1, y0 + f64::from(k) * eps))); // crowded below the corner
    boundary.extend((1..48).map(|k| (x1, y0 + f64::from(k)))); // right, downwards
    boundary.extend((1..=64).rev().map(|k| (x0 + f64::from(k), y1))); // bottom, right to left
    boundary.extend((1..=48).rev().map(|k| (x0, y0 + f64::from(k)))); // left, upwards
    let centre = fp(32.5, 24.5);
    let ring: Vec<FixedPoint> = boundary.iter().map(|&(x, y)| fp(x, y)).collect();
    let tris: Vec<[FixedPoint; 3]> = (0..ring.len())
        .map(|k| [centre, ring[k], ring[(k + 1) % ring.len()]])
        .collect();
    assert!(
        tris.iter()
            .all(|t| orientation_fixed(*t) == Orientation::CounterClockwise),
        "a proper fan"
    );
    assert!(thinnest(&tris) > 1e4, "aspect only {}", thinnest(&tris));
    for j in -2..52 {
        for i in -2..68 {
            let expected = usize::from((0..64).contains(&i) && (0..48).contains(&j));
            assert_eq!(hits(&tris, i, j), expected, "pixel ({i}, {j})");
        }
    }
}

#[test]
fn a_sliver_of_aspect_1e6_between_two_neighbours_is_watertight() {
    // The quad P0 P1 P2 P3 around the window, cut along its diagonal P0 P2 (slope 3/4, through a
    // sample every 4 px), with the lower-right half split again at P2' = P2 - (1/256, 0): the
    // triangle (P0, P2, P2') is a sliver 5000 px long and 1/256 px wide at its base.
    let (p0, p1, p2, p3) = (
        fp(-1999.5, -1499.5),
        fp(2000.5, -1499.5),
        fp(2000.5, 1500.5),
        fp(-1999.5, 1500.5),
    );
    let p2b = fp(2000.5 - 1.0 / 256.0, 1500.5);
    let tris = [[p0, p1, p2], [p0, p2, p2b], [p0, p2b, p3]];
    let aspect = thinnest(&tris);
    assert!(aspect > 1e6, "aspect {aspect}");
    let mut sliver_hits = 0;
    for j in 0..64 {
        for i in 0..64 {
            assert_eq!(hits(&tris, i, j), 1, "pixel ({i}, {j})");
            sliver_hits += usize::from(inside_fixed(tris[1], FixedPoint::pixel_center(i, j)));
        }
    }
    // The samples exactly on the diagonal belong to one side by the top-left rule; whether it is
    // the sliver is the rule's business, but the count is exact: 16 samples in the window lie on
    // it, and the sliver is too thin to contain any other.
    println!("samples owned by the sliver: {sliver_hits}");
    assert!(sliver_hits == 0 || sliver_hits == 16, "{sliver_hits}");
}

#[test]
fn a_shared_edge_between_vertices_2e6_px_apart_is_watertight() {
    // A quad much larger than the window, split along a diagonal that crosses the window.
    let a = fp(-1.0e6, -999_987.3);
    let b = fp(1.0e6, -1.0e6);
    let c = fp(1.0e6, 1.0e6 + 12.7);
    let d = fp(-1.0e6, 1.0e6);
    let tris = [[a, b, c], [a, c, d]];
    let mut on_each_side = [0usize; 2];
    for j in 0..64 {
        for i in 0..64 {
            assert_eq!(hits(&tris, i, j), 1, "pixel ({i}, {j})");
            on_each_side[usize::from(inside_fixed(tris[1], FixedPoint::pixel_center(i, j)))] += 1;
        }
    }
    assert!(
        on_each_side[0] > 100 && on_each_side[1] > 100,
        "the diagonal crosses the window: {on_each_side:?}"
    );
}

#[test]
fn coincident_vertices_cover_nothing_and_have_no_barycentrics() {
    let p = Vec2::new(3.5, 7.5);
    let degenerate = [p, p, Vec2::new(10.5, 2.5)];
    assert_eq!(orientation(degenerate), Orientation::Degenerate);
    assert!(!inside(degenerate, p));
    assert_eq!(barycentric_area(degenerate, p), None);
    assert_eq!(barycentric_closed_form(degenerate, p), None);
    let snapped = degenerate.map(|v| FixedPoint::snap(v).unwrap());
    assert!(!inside_fixed(snapped, FixedPoint::snap(p).unwrap()));
    // Distinct in f32 but equal after snapping: still nothing.
    let close = [
        Vec2::new(1.0, 1.0),
        Vec2::new(1.0 + 1.0 / 1024.0, 1.0),
        Vec2::new(5.0, 9.0),
    ];
    let snapped = close.map(|v| FixedPoint::snap(v).unwrap());
    assert_eq!(orientation_fixed(snapped), Orientation::Degenerate);
}

#[test]
fn nan_and_infinity_are_rejected_clearly() {
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(Fixed8::from_f32(bad), None);
        assert_eq!(FixedPoint::snap(Vec2::new(1.0, bad)), None);
        let tri = [Vec2::ZERO, Vec2::new(bad, 0.0), Vec2::Y];
        assert_eq!(orientation(tri), Orientation::Degenerate);
        assert!(!inside(tri, Vec2::splat(0.1)));
        assert_eq!(barycentric_area(tri, Vec2::splat(0.1)), None);
        assert_eq!(barycentric_closed_form(tri, Vec2::splat(0.1)), None);
        let clip = [
            Vec4::new(0.0, 0.0, 0.5, 1.0),
            Vec4::new(bad, 0.0, 0.5, 1.0),
            Vec4::new(0.0, 1.0, 0.5, 1.0),
        ];
        assert_eq!(classify(clip, ClipPlanes::default()), ClipClass::NonFinite);
        assert!(clip_triangle(clip, ClipPlanes::default()).is_empty());
        assert_eq!(perspective_weights(Vec3::ONE / 3.0, [1.0, bad, 1.0]), None);
        let err = Mesh::new(
            vec![Vec3::ZERO, Vec3::new(0.0, 0.0, bad), Vec3::X],
            vec![[0, 1, 2]],
        )
        .unwrap_err();
        assert!(
            matches!(err, MeshError::NonFinite { vertex: 1, .. }),
            "{err}"
        );
    }
    // Beyond the fixed-point range is rejected too, not wrapped.
    assert_eq!(FixedPoint::snap(Vec2::new(3.0e6, 0.0)), None);
}

/// Clip-space vertices of a view-space point under a [0, w] perspective (fov 90, near 0.1).
fn project(p: Vec3) -> Vec4 {
    let (near, far) = (0.1f32, 100.0f32);
    let r = far / (near - far);
    Vec4::new(p.x, p.y, r * p.z + r * near, -p.z)
}

#[test]
fn near_plane_with_one_and_with_two_vertices_behind() {
    // No guard band here, so that only the near plane (and w) cut: with one, the near-plane cuts
    // close to the eye would also be cut by the guard band and add vertices.
    let planes = ClipPlanes::new(DepthRange::ZeroToOne).with_far(true);
    let front = [Vec3::new(-1.0, -1.0, -3.0), Vec3::new(1.0, -1.0, -3.0)];
    // One vertex behind the eye (z = +2): a quadrilateral.
    let one = clip_triangle(
        [
            project(front[0]),
            project(front[1]),
            project(Vec3::new(0.0, 1.0, 2.0)),
        ],
        planes,
    );
    // Two vertices behind the near plane (between eye and near, and behind the eye): a triangle.
    let two = clip_triangle(
        [
            project(front[0]),
            project(Vec3::new(1.0, -1.0, -0.05)),
            project(Vec3::new(0.0, 1.0, 5.0)),
        ],
        planes,
    );
    assert_eq!((one.len(), two.len()), (4, 3));
    for polygon in [one, two] {
        let cut: Vec<_> = polygon
            .vertices()
            .iter()
            .filter(|v| v.barycentric.max_element() < 1.0)
            .collect();
        assert_eq!(cut.len(), 2, "two new vertices on the near plane");
        for v in &cut {
            assert_eq!(v.position.z, 0.0, "exactly on the near plane");
            assert!(
                v.position.w > 0.09,
                "at the near distance, w = {}",
                v.position.w
            );
        }
        for v in polygon.vertices() {
            let ndc = v.position.truncate() / v.position.w;
            assert!(ndc.is_finite() && ndc.z >= 0.0 && ndc.z <= 1.0, "{ndc}");
        }
    }
}

#[test]
fn triangles_touching_or_crossing_w_zero_are_never_divided_by_w_le_zero() {
    // Without a near plane at w > 0 (orthographic-style z), w itself is the only guard: one vertex
    // exactly at w = 0, one triangle straddling it, one entirely behind it.
    let planes = ClipPlanes::new(DepthRange::MinusOneToOne);
    let touching = [
        Vec4::new(0.3, 0.2, 0.0, 0.0),
        Vec4::new(1.0, 0.0, 0.5, 1.0),
        Vec4::new(0.0, 1.0, 0.5, 2.0),
    ];
    let crossing = [
        Vec4::new(0.3, 0.2, 0.5, -1.0),
        Vec4::new(1.0, 0.0, 0.5, 1.0),
        Vec4::new(0.0, 1.0, 0.5, 2.0),
    ];
    let behind = [
        Vec4::new(0.3, 0.2, 0.5, -1.0),
        Vec4::new(1.0, 0.0, 0.5, -1.0),
        Vec4::new(0.0, 1.0, 0.5, 0.0),
    ];
    for tri in [touching, crossing] {
        let polygon = clip_triangle(tri, planes);
        assert!(polygon.len() >= 3);
        for v in polygon.vertices() {
            assert!(v.position.w >= W_MIN);
            assert!((v.position / v.position.w).is_finite());
        }
    }
    assert!(clip_triangle(behind, planes).is_empty());
}
