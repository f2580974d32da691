//! Computed normals of OBJ files: welded by the file's position index across uv seams and
//! meshes, within the crease angle and the smoothing groups; and `map_Kd` times `Kd`.

use nyquist_render::glam::Vec3;
use nyquist_render::obj::{Model, ObjOptions, load_obj, load_obj_with};
use nyquist_texture::ColorSpace;
use std::path::PathBuf;

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn load(text: &str, crease_angle: f32) -> Model {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, "m.obj", text);
    load_obj_with(&p, ColorSpace::Srgb, ObjOptions { crease_angle }).unwrap()
}

/// Every (position, normal) corner of the model's triangles.
fn corners(m: &Model) -> Vec<(Vec3, Vec3)> {
    let mut out = Vec::new();
    for (mesh, _) in &m.meshes {
        let (p, n) = (mesh.positions(), mesh.normals().unwrap());
        for t in mesh.indices() {
            out.extend(t.iter().map(|&i| (p[i as usize], n[i as usize])));
        }
    }
    out
}

/// A roof: two faces meeting at 90 degrees along the ridge x = 0 (positions 1 and 2), the
/// right face in a second group, with its own uvs on the ridge (a seam).
const ROOF: &str = "\
v -1 0 0
v 0 1 0
v 0 1 1
v 1 0 0
v -1 0 1
v 1 0 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
g left
f 1/1 3/2 2/3
f 1/1 5/4 3/2
g right
f 2/4 3/3 6/2
f 2/4 6/2 4/1
";

fn at(m: &Model, p: Vec3) -> Vec<Vec3> {
    corners(m)
        .into_iter()
        .filter(|(q, _)| *q == p)
        .map(|(_, n)| n)
        .collect()
}

#[test]
fn a_position_is_welded_across_groups_and_uv_seams() {
    let m = load(ROOF, 180.0);
    assert_eq!(m.meshes.len(), 2, "g makes two meshes");
    let ridge = at(&m, Vec3::new(0.0, 1.0, 0.0));
    assert_eq!(ridge.len(), 3);
    for n in &ridge {
        assert!(
            n.abs_diff_eq(Vec3::Y, 1e-6),
            "{n}: the ridge is smooth at 180 degrees"
        );
        assert_eq!(
            n.to_array(),
            ridge[0].to_array(),
            "one normal at a position"
        );
    }
}

#[test]
fn a_crease_sharper_than_the_angle_stays_sharp() {
    for angle in [60.0, 89.0] {
        let m = load(ROOF, angle);
        let left = Vec3::new(-1.0, 1.0, 0.0).normalize();
        let right = Vec3::new(1.0, 1.0, 0.0).normalize();
        for (p, n) in corners(&m) {
            let expected = if p.x < 0.0 || (p.x == 0.0 && n.x < 0.0) {
                left
            } else {
                right
            };
            assert!(n.abs_diff_eq(expected, 1e-6), "{angle}: {n} at {p}");
        }
    }
    let m = load(ROOF, 91.0);
    for n in at(&m, Vec3::new(0.0, 1.0, 1.0)) {
        assert!(
            n.abs_diff_eq(Vec3::Y, 1e-6),
            "91 degrees welds a 90-degree ridge"
        );
    }
}

#[test]
fn a_crease_through_a_shared_vertex_splits_it() {
    // One mesh, one (v, vt) vertex per ridge position shared by both faces of the roof.
    let obj = "v -1 0 0\nv 0 1 0\nv 0 1 1\nv 1 0 0\nv -1 0 1\nv 1 0 1\n\
               f 1 3 2\nf 1 5 3\nf 2 3 6\nf 2 6 4\n";
    let smooth = load(obj, 180.0);
    assert_eq!(smooth.meshes[0].0.vertex_count(), 6);
    let sharp = load(obj, 60.0);
    let mesh = &sharp.meshes[0].0;
    assert_eq!(
        mesh.vertex_count(),
        8,
        "the two ridge vertices are split in two"
    );
    assert_eq!(mesh.triangle_count(), 4);
    assert_eq!(at(&sharp, Vec3::new(0.0, 1.0, 0.0)).len(), 3);
}

#[test]
fn positions_with_equal_values_are_not_welded() {
    // The right face repeats the ridge as new `v` lines with the same coordinates.
    let obj = "v -1 0 0\nv 0 1 0\nv 0 1 1\nv 0 1 0\nv 0 1 1\nv 1 0 0\n\
               f 1 3 2\nf 4 5 6\n";
    let m = load(obj, 180.0);
    let ns = at(&m, Vec3::new(0.0, 1.0, 0.0));
    assert_eq!(ns.len(), 2);
    assert!(ns[0].abs_diff_eq(Vec3::new(-1.0, 1.0, 0.0).normalize(), 1e-6));
    assert!(ns[1].abs_diff_eq(Vec3::new(1.0, 1.0, 0.0).normalize(), 1e-6));
}

#[test]
fn smoothing_groups_separate_and_s_off_is_faceted() {
    let body = "v -1 0 0\nv 0 1 0\nv 0 1 1\nv 1 0 0\nv -1 0 1\nv 1 0 1\n";
    let faces = |a: &str, b: &str| format!("{body}{a}\nf 1 3 2\nf 1 5 3\n{b}\nf 2 3 6\nf 2 6 4\n");
    for (a, b, smooth) in [
        ("s 1", "s 1", true),
        ("s 1", "s 01", true),
        ("s 1", "s 2", false),
        ("s off", "s off", false),
        ("s 0", "s 0", false),
        ("", "s 1", false),
    ] {
        let m = load(&faces(a, b), 180.0);
        let n = at(&m, Vec3::new(0.0, 1.0, 1.0));
        assert_eq!(n.len(), 3);
        let welded = n.iter().all(|n| n.abs_diff_eq(Vec3::Y, 1e-6));
        assert_eq!(welded, smooth, "'{a}' then '{b}': {n:?}");
    }
    // s off: every corner its own face's normal, even between coplanar faces' corners (they
    // coincide here anyway).
    let m = load(&faces("s off", "s off"), 180.0);
    for (p, n) in corners(&m) {
        assert!(n.x.abs() > 0.7, "{n} at {p}: faceted");
    }
}

#[test]
fn meshes_with_their_own_normals_keep_them_and_still_count() {
    // The right face has its own normals (pointing up); the left computes, welded with it.
    let obj = "v -1 0 0\nv 0 1 0\nv 0 1 1\nv 1 0 0\nv -1 0 1\nv 1 0 1\nvn 0 0 1\n\
               g left\nf 1 3 2\nf 1 5 3\ng right\nf 2//1 3//1 6//1\nf 2//1 6//1 4//1\n";
    let m = load(obj, 180.0);
    let right = &m.meshes[1].0;
    assert!(right.normals().unwrap().iter().all(|&n| n == Vec3::Z));
    let left = corners(&m)
        .into_iter()
        .find(|(p, n)| *p == Vec3::new(0.0, 1.0, 1.0) && *n != Vec3::Z)
        .unwrap()
        .1;
    assert!(left.abs_diff_eq(Vec3::Y, 1e-6), "{left}");
}

#[test]
fn the_weld_follows_tobj_through_polygons_lines_and_materials() {
    let dir = tempfile::tempdir().unwrap();
    write(&dir, "m.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nv 0 0 1\n\
               usemtl a\nf 1 2 3 5 4\nl 1 6\nusemtl nothing\nf -6 -5 -1\nusemtl nothing2\n\
               f 1 6 4\nusemtl b\nl 2 3\no next\nusemtl b\nf 2 6 3\n";
    let p = write(&dir, "m.obj", obj);
    let m = load_obj(&p, ColorSpace::Srgb).unwrap();
    let tris: Vec<usize> = m
        .meshes
        .iter()
        .map(|(mesh, _)| mesh.triangle_count())
        .collect();
    assert_eq!(tris, [3, 2, 1]);
    for (p, n) in corners(&m) {
        assert!((n.length() - 1.0).abs() < 1e-5, "{n} at {p}");
    }
}

#[test]
fn map_kd_is_multiplied_by_kd() {
    let dir = tempfile::tempdir().unwrap();
    image::save_buffer(
        dir.path().join("t.png"),
        &[200u8, 100, 50],
        1,
        1,
        image::ExtendedColorType::Rgb8,
    )
    .unwrap();
    write(
        &dir,
        "m.mtl",
        "newmtl with\nKd 0.5 0.25 1\nmap_Kd t.png\nnewmtl without\nmap_Kd t.png\n",
    );
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
               usemtl with\nf 1/1 2/2 3/3\nusemtl without\nf 1/1 3/3 2/2\n";
    let p = write(&dir, "m.obj", obj);
    let m = load_obj(&p, ColorSpace::Srgb).unwrap();
    let factor = |name: &str| {
        let mat = m.materials.iter().find(|x| x.name == name).unwrap();
        assert!(mat.kd_texture.is_some());
        mat.kd_texture_factor
    };
    assert_eq!(factor("with"), Vec3::new(0.5, 0.25, 1.0));
    assert_eq!(factor("without"), Vec3::ONE);
}
