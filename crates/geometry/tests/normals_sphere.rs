//! Vertex normals of each weighting against the exact normals of a sphere as the mesh is
//! refined. Run with `--nocapture` for the table in the crate README.

use nyquist_geometry::normals::{NormalWeighting, vertex_normals};
use nyquist_math::glam::{DVec3, Vec3};
use std::f64::consts::{PI, TAU};

/// A welded UV sphere: one vertex per pole, no seam column, quads split along the same diagonal
/// as the benchmark sphere. Returns positions, triangles and the exact normals.
fn welded_sphere(segments: u32, rings: u32) -> (Vec<Vec3>, Vec<[u32; 3]>, Vec<DVec3>) {
    let mut exact = vec![DVec3::Y];
    for r in 1..rings {
        for s in 0..segments {
            let (theta, phi) = (
                f64::from(r) / f64::from(rings) * PI,
                f64::from(s) / f64::from(segments) * TAU,
            );
            exact.push(DVec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            ));
        }
    }
    exact.push(DVec3::NEG_Y);
    let south = exact.len() as u32 - 1;
    let ring = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
    let mut indices = Vec::new();
    for s in 0..segments {
        indices.push([0, ring(1, s), ring(1, s + 1)]);
        indices.push([ring(rings - 1, s), south, ring(rings - 1, s + 1)]);
    }
    for r in 1..rings - 1 {
        for s in 0..segments {
            let (i0, i1, i2, i3) = (
                ring(r, s),
                ring(r, s + 1),
                ring(r + 1, s),
                ring(r + 1, s + 1),
            );
            indices.push([i0, i2, i3]);
            indices.push([i0, i3, i1]);
        }
    }
    let positions = exact.iter().map(|p| p.as_vec3()).collect();
    (positions, indices, exact)
}

/// (mean, max) angle between computed and exact normals, in degrees.
fn errors(computed: &[Vec3], exact: &[DVec3]) -> (f64, f64) {
    let angles: Vec<f64> = computed
        .iter()
        .zip(exact)
        .map(|(c, e)| c.as_dvec3().angle_between(*e).to_degrees())
        .collect();
    (
        angles.iter().sum::<f64>() / angles.len() as f64,
        angles.iter().copied().fold(0.0, f64::max),
    )
}

#[test]
fn vertex_normals_converge_to_the_exact_sphere_normals() {
    let weightings = [
        NormalWeighting::Uniform,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ];
    println!(
        "| sphere (segments x rings) | triangles | uniform mean / max (deg) | area mean / max (deg) | angle mean / max (deg) |"
    );
    println!("|---|---:|---:|---:|---:|");
    let mut previous: Option<[(f64, f64); 3]> = None;
    for (segments, rings) in [(12, 6), (24, 12), (48, 24), (96, 48), (192, 96)] {
        let (positions, indices, exact) = welded_sphere(segments, rings);
        let row = weightings.map(|w| errors(&vertex_normals(&positions, &indices, w), &exact));
        println!(
            "| {segments} x {rings} | {} | {:.4} / {:.4} | {:.4} / {:.4} | {:.4} / {:.4} |",
            indices.len(),
            row[0].0,
            row[0].1,
            row[1].0,
            row[1].1,
            row[2].0,
            row[2].1
        );
        if let Some(prev) = previous {
            for (k, w) in weightings.iter().enumerate() {
                // Halving the edge length: the mean error drops about 4x for every weighting; the
                // max error drops 4x with angle weighting (second order) but only 2x with uniform
                // and area weighting (first order; the worst vertex is on the ring next to a pole,
                // where the thin triangles' fans are lopsided by the quad diagonals).
                let max_ratio = if *w == NormalWeighting::Angle {
                    0.3
                } else {
                    0.55
                };
                assert!(
                    row[k].0 < 0.35 * prev[k].0,
                    "{w:?} mean at {segments} x {rings}: {:?} after {:?}",
                    row[k],
                    prev[k]
                );
                assert!(
                    row[k].1 < max_ratio * prev[k].1,
                    "{w:?} max at {segments} x {rings}: {:?} after {:?}",
                    row[k],
                    prev[k]
                );
            }
        }
        previous = Some(row);
    }
    let finest = previous.unwrap();
    // At 192 x 96 (36,480 triangles): angle weighting within 0.01 degree everywhere, the others
    // within a third of a degree.
    let bounds = [0.4, 0.4, 0.02];
    for (k, w) in weightings.iter().enumerate() {
        assert!(finest[k].1 < bounds[k], "{w:?}: {:?}", finest[k]);
    }
}
