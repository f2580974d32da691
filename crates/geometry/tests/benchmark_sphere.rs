//! The benchmark sphere reproduces the peers' mesh bit for bit: the raw dump of SCENES.md
//! section 1 (positions, normals, uvs, indices, little-endian) has the published size and CRC-32 (IEEE, the one zlib computes).

use nyquist_geometry::Mesh;
use nyquist_geometry::primitives::benchmark_sphere;
use nyquist_math::glam::{Vec2, Vec3};

/// The raw dump: all positions (xyz f32), all normals (xyz f32), all uvs (f32 pairs), the indices
/// (u32), little-endian.
fn dump(mesh: &Mesh) -> Vec<u8> {
    let mut out = Vec::new();
    let floats = mesh
        .positions()
        .iter()
        .flat_map(Vec3::to_array)
        .chain(mesh.normals().unwrap().iter().flat_map(Vec3::to_array))
        .chain(mesh.uvs().unwrap().iter().flat_map(Vec2::to_array));
    for f in floats {
        out.extend_from_slice(&f.to_le_bytes());
    }
    for i in mesh.indices().iter().flatten() {
        out.extend_from_slice(&i.to_le_bytes());
    }
    out
}

#[test]
fn s1_sphere_is_bit_identical_to_the_peers() {
    let mesh = benchmark_sphere(250, 201).unwrap();
    assert_eq!(
        (mesh.vertex_count(), mesh.triangle_count()),
        (50_702, 100_000)
    );
    let bytes = dump(&mesh);
    assert_eq!(bytes.len(), 2_822_464);
    assert_eq!(crc32fast::hash(&bytes), 0x584d_a53c);
}

#[test]
fn s2_sphere_is_bit_identical_to_the_peers() {
    let mesh = benchmark_sphere(50, 51).unwrap();
    assert_eq!((mesh.vertex_count(), mesh.triangle_count()), (2_652, 5_000));
    let bytes = dump(&mesh);
    assert_eq!(bytes.len(), 144_864);
    assert_eq!(crc32fast::hash(&bytes), 0x4f77_802a);
}

#[test]
fn poles_are_not_special_cased() {
    let mesh = benchmark_sphere(50, 51).unwrap();
    let south = mesh.positions()[51 * 51];
    // sin(pi) = 1.2e-16 in f64, times cos(0) = 1: z is that tiny value, not zero.
    assert!(south.z > 0.0 && south.z < 1e-15);
    assert_eq!(south.y, -1.0);
    assert_eq!(mesh.normals().unwrap(), mesh.positions());
    // The uv_sphere differs only in v.
    let nyquist = Mesh::uv_sphere(50, 51).unwrap();
    assert_eq!(nyquist.positions(), mesh.positions());
    assert_eq!(nyquist.indices(), mesh.indices());
    for (a, b) in nyquist.uvs().unwrap().iter().zip(mesh.uvs().unwrap()) {
        assert_eq!(a.x, b.x);
        assert!((a.y - (1.0 - b.y)).abs() <= f32::EPSILON);
    }
}
