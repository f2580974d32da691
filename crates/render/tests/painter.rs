//! The painter's algorithm by name (`RenderSettings::visibility`): the same image as the
//! z-buffer where sorting whole triangles by depth is right, the wrong one at a cyclic overlap,
//! with standard and reversed depth alike, and the plan says which it runs.

use nyquist_geometry::Mesh;
use nyquist_render::glam::{Affine3A, Vec3};
use nyquist_render::{
    Camera, Frame, Material, RenderSettings, Renderer, Scene, Shader, Visibility, painter_scene,
    plan,
};
use std::sync::Arc;

fn settings(visibility: Visibility, reversed_depth: bool) -> RenderSettings {
    RenderSettings {
        shader: Shader::Unlit,
        visibility,
        reversed_depth,
        threads: 2,
        ..RenderSettings::new(160, 160).with_samples(4).unwrap()
    }
}

/// Three squares facing the camera at depths 3, 4 and 5, overlapping on screen, submitted
/// nearest first: every order of whole triangles by depth is right here.
fn stacked() -> Scene {
    let mut scene = Scene::new(Camera::look_at(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y));
    for (i, (depth, colour)) in [(3.0f32, Vec3::X), (4.0, Vec3::Y), (5.0, Vec3::Z)]
        .into_iter()
        .enumerate()
    {
        let o = 0.3 * i as f32 - 0.3;
        let corners = [(-0.6, -0.6), (0.6, -0.6), (0.6, 0.6), (-0.6, 0.6)];
        let mesh = Mesh::new(
            corners
                .map(|(x, y)| Vec3::new((x + o) * depth / 3.0, (y + o) * depth / 3.0, -depth))
                .to_vec(),
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap();
        let m = scene.add_material(Material::diffuse(&format!("square {i}"), colour));
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    }
    scene
}

fn bits(frame: &Frame) -> Vec<u32> {
    frame.pixels.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn where_depth_order_is_right_the_painter_draws_the_z_buffers_image() {
    let scene = stacked();
    let mut r = Renderer::new(2).unwrap();
    for reversed in [false, true] {
        let z = r
            .render(&scene, &settings(Visibility::ZBuffer, reversed))
            .unwrap();
        let p = r
            .render(&scene, &settings(Visibility::Painter, reversed))
            .unwrap();
        assert_eq!(bits(&z), bits(&p), "reversed depth: {reversed}");
        // The nearest square shows where all three overlap.
        let centre = z.pixels[80 * 160 + 80];
        assert_eq!(&centre[..3], &[1.0, 0.0, 0.0]);
    }
}

#[test]
fn a_cyclic_overlap_defeats_the_painter_and_not_the_z_buffer() {
    let scene = painter_scene::scene().unwrap();
    let mut r = Renderer::new(2).unwrap();
    for reversed in [false, true] {
        let mut wrong = |visibility| {
            let f = r.render(&scene, &settings(visibility, reversed)).unwrap();
            painter_scene::crossings(160, 160)
                .iter()
                .filter(|&&((x, y), front)| {
                    let p = f.pixels[(y * 160 + x) as usize];
                    let want = painter_scene::COLOURS[front];
                    (0..3).any(|c| (p[c] - want[c]).abs() > 1e-6)
                })
                .count()
        };
        assert_eq!(wrong(Visibility::ZBuffer), 0, "reversed depth: {reversed}");
        // Equal centroid depths: drawn in submission order, the last stick covers both of its
        // crossings, and the first is covered at both of its own.
        assert_eq!(wrong(Visibility::Painter), 2, "reversed depth: {reversed}");
    }
}

#[test]
fn the_plan_names_the_painters_pass() {
    let scene = stacked();
    let p = plan(&scene, &settings(Visibility::Painter, false)).unwrap();
    assert!(p.to_string().contains("painter's algorithm"), "{p}");
    let z = plan(&scene, &settings(Visibility::ZBuffer, false)).unwrap();
    assert!(!z.to_string().contains("painter"), "{z}");
}
