//! Laws of the crease-angle weld (`normals::crease_normals`): at 180 degrees it is the
//! angle-weighted vertex normal of every position, at 0 degrees each corner has its own face's
//! normal, a crease sharper than the angle stays sharp, smoothing groups never share, and the
//! weld is by position index, never by value.

use nyquist_geometry::normals::{
    FaceTerms, NormalWeighting, SmoothingGroup, crease_normals, vertex_normals,
};
use nyquist_math::glam::Vec3;
use proptest::prelude::*;

/// A closed box: 8 positions, 12 faces, counter-clockwise from outside.
fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let p = (0..8)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
        .collect();
    let quads = [
        [0, 2, 3, 1], // z = 0, normal -z
        [4, 5, 7, 6], // z = 1
        [0, 1, 5, 4], // y = 0
        [2, 6, 7, 3], // y = 1
        [0, 4, 6, 2], // x = 0
        [1, 3, 7, 5], // x = 1
    ];
    let faces = quads
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    (p, faces)
}

fn cos_deg(d: f32) -> f32 {
    f64::from(d).to_radians().cos() as f32
}

#[test]
fn a_box_is_faceted_below_ninety_degrees_and_rounded_above() {
    let (p, f) = cube();
    let sharp = crease_normals(&p, &f, None, cos_deg(60.0));
    for (face, corners) in f.iter().zip(&sharp) {
        let own = FaceTerms::of(face.map(|i| p[i as usize])).unwrap().normal;
        for n in corners {
            assert!(
                n.abs_diff_eq(own, 1e-6),
                "60 degrees keeps the 90-degree edges sharp"
            );
        }
    }
    let round = crease_normals(&p, &f, None, cos_deg(120.0));
    let centre = Vec3::splat(0.5);
    for (face, corners) in f.iter().zip(&round) {
        for (&i, n) in face.iter().zip(corners) {
            let diagonal = (p[i as usize] - centre).normalize();
            assert!(n.abs_diff_eq(diagonal, 1e-6), "{n} at {}", p[i as usize]);
        }
    }
}

#[test]
fn positions_are_welded_by_index_not_by_value() {
    // Two faces of a roof that share the ridge by value only.
    let p = [
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(-1.0, 0.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(1.0, 0.0, 0.0),
    ];
    let apart = crease_normals(&p, &[[0, 2, 1], [3, 4, 5]], None, -1.0);
    let joined = crease_normals(&p, &[[0, 2, 1], [0, 1, 5]], None, -1.0);
    assert!(apart[0][0].abs_diff_eq(Vec3::new(-1.0, 1.0, 0.0).normalize(), 1e-6));
    assert!(joined[0][0].abs_diff_eq(Vec3::Y, 1e-6));
    assert_eq!(joined[0][0], joined[1][0]);
}

#[test]
fn smoothing_groups_never_share_and_faceted_faces_keep_their_own() {
    let p = [
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(-1.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
    ];
    let faces = [[0, 2, 1], [0, 1, 3]];
    let left = Vec3::new(-1.0, 1.0, 0.0).normalize();
    for groups in [
        [SmoothingGroup::Group(1), SmoothingGroup::Group(2)],
        [SmoothingGroup::Smooth, SmoothingGroup::Group(1)],
        [SmoothingGroup::Faceted, SmoothingGroup::Faceted],
    ] {
        let n = crease_normals(&p, &faces, Some(&groups), -1.0);
        assert!(n[0][0].abs_diff_eq(left, 1e-6), "{groups:?}: {}", n[0][0]);
    }
    let same = [SmoothingGroup::Group(3); 2];
    let n = crease_normals(&p, &faces, Some(&same), -1.0);
    assert!(n[0][0].abs_diff_eq(Vec3::Y, 1e-6));
}

#[test]
fn zero_area_corners_take_the_weld_of_their_position() {
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 0.0, 0.0)];
    let n = crease_normals(&p, &[[0, 1, 2], [0, 1, 3]], None, cos_deg(60.0));
    assert!(n[0].iter().all(|c| c.abs_diff_eq(Vec3::Z, 1e-6)));
    assert_eq!(n[1][0], n[0][0], "position 0 has the proper face");
    assert_eq!(n[1][2], Vec3::ZERO, "position 3 has no proper face");
}

/// A random height field over a grid: no two faces coplanar, every position shared.
fn height_field(h: &[f32], w: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let rows = h.len() / w;
    let p = h
        .iter()
        .enumerate()
        .map(|(i, &z)| Vec3::new((i % w) as f32, (i / w) as f32, z))
        .collect();
    let mut f = Vec::new();
    for r in 0..rows - 1 {
        for c in 0..w - 1 {
            let i = (r * w + c) as u32;
            let (a, b, d, e) = (i, i + 1, i + w as u32, i + w as u32 + 1);
            f.push([a, b, e]);
            f.push([a, e, d]);
        }
    }
    (p, f)
}

proptest! {
    #[test]
    fn at_180_degrees_it_is_the_vertex_normal(h in prop::collection::vec(-2.0f32..2.0, 16..49)) {
        let w = 4;
        let h = &h[..h.len() / w * w];
        let (p, f) = height_field(h, w);
        let per_vertex = vertex_normals(&p, &f, NormalWeighting::Angle);
        let welded = crease_normals(&p, &f, None, -1.0);
        for (face, corners) in f.iter().zip(&welded) {
            for (&i, n) in face.iter().zip(corners) {
                prop_assert_eq!(*n, per_vertex[i as usize]);
            }
        }
    }

    #[test]
    fn corners_are_unit_and_within_the_crease_of_their_face(
        h in prop::collection::vec(-3.0f32..3.0, 16..49),
        degrees in 0.0f32..90.0,
    ) {
        let w = 4;
        let h = &h[..h.len() / w * w];
        let (p, f) = height_field(h, w);
        let welded = crease_normals(&p, &f, None, cos_deg(degrees));
        for (face, corners) in f.iter().zip(&welded) {
            let own = FaceTerms::of(face.map(|i| p[i as usize])).unwrap().normal;
            for n in corners {
                prop_assert!((n.length() - 1.0).abs() < 1e-5);
                // A positive sum of unit normals within a convex cone around `own` lies in it.
                // The crease test compares f32 cosines, which cannot tell apart angles below
                // acos(1 - 2^-24) = 0.0198 degrees (nor can this measure), so the cone is
                // that much wider.
                let angle = own.dot(*n).clamp(-1.0, 1.0).acos().to_degrees();
                prop_assert!(angle <= degrees + 0.05, "{} > {}", angle, degrees);
            }
        }
    }
}
