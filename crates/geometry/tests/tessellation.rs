//! Tessellation is crack-free: within a mesh every edge stays shared by exactly two triangles, and
//! two separate meshes that share an edge split it into the same vertices, bit for bit.

use std::collections::HashMap;

use nyquist_geometry::Mesh;
use nyquist_geometry::tessellate::{AdaptiveOptions, subdivide_adaptive, subdivide_uniform};
use nyquist_math::glam::{Mat4, Vec2, Vec3, Vec4};

/// A closed, welded octahedron (6 vertices, 8 faces, counter-clockwise outside).
fn octahedron() -> Mesh {
    let p = vec![
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ];
    let idx = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    let normals = p.clone();
    Mesh::new(p, idx).unwrap().with_normals(normals).unwrap()
}

/// Every directed edge has exactly one opposite: closed, no T-junctions, consistent winding.
fn assert_watertight(mesh: &Mesh) {
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    for &[a, b, c] in mesh.indices() {
        for e in [(a, b), (b, c), (c, a)] {
            *directed.entry(e).or_default() += 1;
        }
    }
    for (&(a, b), &count) in &directed {
        assert_eq!(count, 1, "edge {a}-{b} used {count} times in one direction");
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "edge {a}-{b} has no opposite: a crack"
        );
    }
    assert_eq!(mesh.degenerate_triangle_count(), 0);
}

/// A camera at (0, 0.4, 3) looking down -z, 90 degrees, 512 x 512 px, depth in [0, w].
fn projector() -> impl Fn(Vec3) -> Option<Vec2> {
    let (near, far) = (0.1f32, 100.0f32);
    let r = far / (near - far);
    let projection = Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::new(0.0, 0.0, r, -1.0),
        Vec4::new(0.0, 0.0, r * near, 0.0),
    );
    let mvp = projection * Mat4::from_translation(Vec3::new(0.0, -0.4, -3.0));
    move |p: Vec3| {
        let clip = mvp * p.extend(1.0);
        (clip.w > 0.0).then(|| {
            Vec2::new(
                (clip.x / clip.w + 1.0) * 256.0,
                (1.0 - clip.y / clip.w) * 256.0,
            )
        })
    }
}

#[test]
fn uniform_subdivision_stays_watertight() {
    for levels in 1..=4 {
        let mesh = subdivide_uniform(octahedron(), levels).unwrap();
        assert_eq!(mesh.triangle_count(), 8 * 4usize.pow(levels));
        assert_eq!(
            mesh.vertex_count(),
            mesh.triangle_count() / 2 + 2,
            "Euler: V = F/2 + 2 for a sphere"
        );
        assert_watertight(&mesh);
    }
}

#[test]
fn adaptive_subdivision_stays_watertight_and_meets_the_edge_length() {
    let project = projector();
    let options = AdaptiveOptions {
        max_edge_px: 12.0,
        max_levels: 12,
    };
    let mesh = subdivide_adaptive(octahedron(), &project, options).unwrap();
    assert_watertight(&mesh);
    let longest_edge = |mesh: &Mesh| {
        let mut longest = 0f32;
        for &[a, b, c] in mesh.indices() {
            for (i, j) in [(a, b), (b, c), (c, a)] {
                let (pi, pj) = (mesh.positions()[i as usize], mesh.positions()[j as usize]);
                longest = longest.max(project(pi).unwrap().distance(project(pj).unwrap()));
            }
        }
        longest
    };
    let longest = longest_edge(&mesh);
    assert!(longest <= 12.0, "an edge of {longest} px survived");
    // Adaptive: fewer triangles than the uniform refinement that meets the same bound.
    let mut uniform = octahedron();
    while longest_edge(&uniform) > 12.0 {
        uniform = subdivide_uniform(uniform, 1).unwrap();
    }
    println!(
        "adaptive: {} triangles, longest edge {longest:.2} px; uniform to the same bound: {} triangles",
        mesh.triangle_count(),
        uniform.triangle_count()
    );
    assert!(mesh.triangle_count() < uniform.triangle_count());
    // Normals stay unit length at the new vertices.
    assert!(
        mesh.normals()
            .unwrap()
            .iter()
            .all(|n| (n.length() - 1.0).abs() < 1e-6)
    );
}

#[test]
fn separate_meshes_split_their_shared_edge_identically() {
    // Two patches that share the edge from P to Q only by position, with different far corners,
    // so their interiors refine differently. Under a perspective view the shared edge's pieces
    // have different screen lengths, so the adaptive splits along it are uneven.
    let (p, q) = (Vec3::new(-1.3, 0.0, 0.7), Vec3::new(1.1, 0.0, -4.0));
    let left = Mesh::new(vec![p, q, Vec3::new(-2.0, 0.0, -3.0)], vec![[0, 1, 2]]).unwrap();
    let right = Mesh::new(vec![q, p, Vec3::new(2.5, 0.0, 0.9)], vec![[0, 1, 2]]).unwrap();
    let on_shared_edge = |mesh: &Mesh| {
        let (d, len2) = (q - p, (q - p).length_squared());
        let mut bits: Vec<[u32; 3]> = mesh
            .positions()
            .iter()
            .filter(|v| {
                // On segment PQ: the cross product is 0 up to rounding of the midpoints.
                (**v - p).cross(d).length() <= 1e-5 * len2
            })
            .map(|v| v.to_array().map(f32::to_bits))
            .collect();
        bits.sort_unstable();
        bits
    };
    let project = projector();
    for max_edge_px in [40.0, 9.0, 3.0] {
        let options = AdaptiveOptions {
            max_edge_px,
            max_levels: 12,
        };
        let a = subdivide_adaptive(left.clone(), &project, options).unwrap();
        let b = subdivide_adaptive(right.clone(), &project, options).unwrap();
        let (ea, eb) = (on_shared_edge(&a), on_shared_edge(&b));
        assert!(
            ea.len() > 2,
            "the shared edge was split at {max_edge_px} px"
        );
        assert_eq!(
            ea, eb,
            "the two sides disagree on the shared edge at {max_edge_px} px"
        );
    }
    for levels in 1..=4 {
        let (a, b) = (
            subdivide_uniform(left.clone(), levels).unwrap(),
            subdivide_uniform(right.clone(), levels).unwrap(),
        );
        assert_eq!(on_shared_edge(&a), on_shared_edge(&b));
        assert_eq!(on_shared_edge(&a).len(), (1 << levels) + 1);
    }
}

mod random {
    use super::*;
    use proptest::prelude::*;

    fn point() -> impl Strategy<Value = Vec3> {
        (-2.0f32..2.0, -0.5f32..0.5, -6.0f32..1.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any two patches sharing an edge, any threshold: the same vertices on the shared edge.
        #[test]
        fn shared_edges_agree_for_random_patches(p in point(), q in point(), c in point(), d in point(), max_edge_px in 2.0f32..60.0) {
            let left = Mesh::new(vec![p, q, c], vec![[0, 1, 2]]).unwrap();
            let right = Mesh::new(vec![q, p, d], vec![[0, 1, 2]]).unwrap();
            let project = projector();
            let options = AdaptiveOptions { max_edge_px, max_levels: 6 };
            let a = subdivide_adaptive(left, &project, options).unwrap();
            let b = subdivide_adaptive(right, &project, options).unwrap();
            // The vertices on the shared edge are exactly those with both parents on it, which in
            // both meshes are the vertices made from p and q alone: compare by position bits
            // among the points collinear with p and q within rounding.
            let on_edge = |mesh: &Mesh| {
                let mut bits: Vec<[u32; 3]> = mesh
                    .positions()
                    .iter()
                    .filter(|v| (**v - p).cross(q - p).length() <= 1e-6 * (q - p).length_squared().max(1e-12))
                    .map(|v| v.to_array().map(f32::to_bits))
                    .collect();
                bits.sort_unstable();
                bits
            };
            prop_assert_eq!(on_edge(&a), on_edge(&b));
        }
    }
}
