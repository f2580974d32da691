//! Flat, Gouraud and Phong shading as the course describes them, on one triangle whose vertex
//! normals fan out from a highlight that only the interior sees.

use nyquist_shade::glam::Vec3;
use nyquist_shade::{
    Fragment, Light, LightSet, LightSums, Material, ShadingFrequency, ShadingTriangle,
    TriangleShading, face_normal, interpolate_normal, shade,
};

const EYE: Vec3 = Vec3::new(0.0, 0.0, 10.0);

fn setup() -> (Material, LightSet, ShadingTriangle) {
    let material =
        Material::new(Vec3::splat(0.05), Vec3::splat(0.4), Vec3::splat(0.8), 100.0).unwrap();
    // Light and eye both along +z: the highlight is where the normal is +z.
    let lights = LightSet::new(&[
        Light::ambient(Vec3::ONE).unwrap(),
        Light::directional(-Vec3::Z, Vec3::ONE).unwrap(),
    ]);
    // Vertex normals tilted 30 degrees outwards: none of them is +z, their average is.
    let tilt = 30f32.to_radians();
    let positions = [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(-0.5, 0.866, 0.0),
        Vec3::new(-0.5, -0.866, 0.0),
    ];
    let normals = positions.map(|p| (p * tilt.sin() + Vec3::Z * tilt.cos()).normalize());
    (material, lights, ShadingTriangle { positions, normals })
}

fn barycentrics() -> Vec<Vec3> {
    let mut out = Vec::new();
    for i in 0..=10 {
        for j in 0..=(10 - i) {
            let (b0, b1) = (i as f32 / 10.0, j as f32 / 10.0);
            out.push(Vec3::new(b0, b1, 1.0 - b0 - b1));
        }
    }
    out
}

#[test]
fn flat_shading_is_one_color_from_the_face_normal() {
    let (material, lights, tri) = setup();
    let flat = ShadingFrequency::Flat.prepare(&material, &lights, EYE, &tri);
    assert_eq!(flat.frequency(), ShadingFrequency::Flat);
    let expected = shade(
        &material,
        &lights,
        EYE,
        Fragment {
            position: tri.centroid(),
            normal: Vec3::Z,
        },
    );
    for b in barycentrics() {
        assert_eq!(flat.shade(&material, &lights, EYE, b), expected);
    }
    // The face normal is +z here, so flat shading sits on the highlight.
    assert!(expected.x > 0.05 + 0.4 + 0.79, "{expected}");
}

#[test]
fn gouraud_interpolates_vertex_colors_and_misses_an_interior_highlight() {
    let (material, lights, tri) = setup();
    let gouraud = ShadingFrequency::Gouraud.prepare(&material, &lights, EYE, &tri);
    let vertex_colors = tri.vertex_colors(&material, &lights, EYE);
    let TriangleShading::Gouraud(colors) = gouraud else {
        panic!("not Gouraud")
    };
    assert_eq!(colors, vertex_colors);
    for (k, corner) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
        assert_eq!(
            gouraud.shade(&material, &lights, EYE, corner),
            vertex_colors[k]
        );
    }
    // Linear in between, so never brighter than the brightest vertex: no highlight inside.
    let brightest = vertex_colors.iter().map(|c| c.x).fold(0.0, f32::max);
    for b in barycentrics() {
        assert!(gouraud.shade(&material, &lights, EYE, b).x <= brightest + 1e-6);
    }
}

#[test]
fn phong_shading_renormalizes_and_finds_the_interior_highlight() {
    let (material, lights, tri) = setup();
    let phong = ShadingFrequency::Phong.prepare(&material, &lights, EYE, &tri);
    let gouraud = ShadingFrequency::Gouraud.prepare(&material, &lights, EYE, &tri);
    // At the vertices Phong and Gouraud agree.
    for corner in [Vec3::X, Vec3::Y, Vec3::Z] {
        let (p, g) = (
            phong.shade(&material, &lights, EYE, corner),
            gouraud.shade(&material, &lights, EYE, corner),
        );
        assert!((p - g).abs().max_element() < 1e-6, "{p} {g}");
    }
    // At the centroid the renormalized normal is +z: the full highlight Gouraud misses.
    let center = Vec3::splat(1.0 / 3.0);
    let n = interpolate_normal(tri.normals, center);
    assert!(
        (n - Vec3::Z).length() < 1e-5 && (n.length() - 1.0).abs() < 1e-6,
        "{n}"
    );
    let p = phong.shade(&material, &lights, EYE, center).x;
    let g = gouraud.shade(&material, &lights, EYE, center).x;
    assert!(p > g + 0.5, "Phong {p} vs Gouraud {g}");
    // The fragment helper is what the batched renderer uses, and it agrees.
    let fragment = tri.fragment(center);
    assert_eq!(shade(&material, &lights, EYE, fragment).x, p);
}

#[test]
fn face_normals_follow_the_winding_and_flat_normals_follow_the_vertex_normals() {
    let (_, _, tri) = setup();
    let [a, b, c] = tri.positions;
    assert!((face_normal(a, b, c) - Vec3::Z).length() < 1e-6);
    assert!((face_normal(a, c, b) + Vec3::Z).length() < 1e-6);
    let reversed = ShadingTriangle {
        positions: [a, c, b],
        normals: tri.normals,
    };
    assert!(
        (reversed.flat_normal() - Vec3::Z).length() < 1e-6,
        "flipped towards the normals"
    );
    let degenerate = ShadingTriangle {
        positions: [a, a, a],
        normals: tri.normals,
    };
    let mean = degenerate.flat_normal();
    assert!(
        (mean - Vec3::Z).length() < 1e-5,
        "mean normal fallback: {mean}"
    );
    // Tiny and huge triangles keep a unit normal.
    for s in [1e-25f32, 1e18] {
        let n = face_normal(a * s, b * s, c * s);
        assert!((n - Vec3::Z).length() < 1e-5, "scale {s}: {n}");
    }
}

#[test]
fn textured_gouraud_lights_per_vertex_and_textures_per_pixel() {
    let (material, lights, tri) = setup();
    let sums = tri.vertex_light_sums(&material, &lights, EYE);
    // Untextured, it is exactly Gouraud at the vertices.
    let colors = tri.vertex_colors(&material, &lights, EYE);
    for k in 0..3 {
        assert_eq!(sums[k].color(&material), colors[k]);
    }
    // With a texel per pixel, diffuse follows the texel and the specular does not.
    let white = LightSums::interpolate(sums, Vec3::splat(1.0 / 3.0));
    let dark_texel = Vec3::new(0.1, 0.1, 0.1);
    let lit = white.color(&material.with_diffuse(Vec3::ONE));
    let dark = white.color(&material.with_diffuse(dark_texel));
    let expected_drop = 0.9 * white.diffuse.x * material.diffuse_scale();
    assert!(
        ((lit.x - dark.x) - expected_drop).abs() < 1e-5,
        "{lit} {dark}"
    );
    assert!(
        dark.x > white.specular.x * material.ks().x * 0.99,
        "the highlight survives"
    );
}
