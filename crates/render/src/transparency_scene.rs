//! Where sorted transparency is wrong, as a scene: on the left the painter's three cyclically
//! overlapping sticks ([`crate::painter_scene::sticks`]), on the right two quads that
//! intersect along a vertical line, all half transparent, over an opaque backdrop (light above,
//! dark below). Sorting whole triangles by depth blends one side of the intersection and one
//! of the three crossings in the wrong order; [`crate::Transparency::Exact`] gets both right.
//! Meant for a 2:1 image (the camera is [`crate::painter_scene::camera`]).
//!
//! ```
//! use nyquist_render::{transparency_scene, RenderSettings, Renderer, Shader, Transparency};
//! let scene = transparency_scene::scene().unwrap();
//! let mut r = Renderer::new(1).unwrap();
//! let s = RenderSettings { shader: Shader::Unlit, ..RenderSettings::new(96, 48) };
//! let sorted = r.render(&scene, &s).unwrap();
//! let exact = r.render(&scene, &RenderSettings { transparency: Transparency::Exact, ..s }).unwrap();
//! assert_ne!(sorted.pixels, exact.pixels);
//! ```

use crate::error::RenderError;
use crate::painter_scene::{COLOURS, camera, sticks};
use crate::scene::{Material, Scene};
use nyquist_geometry::Mesh;
use nyquist_math::glam::{Affine3A, Vec2, Vec3};
use std::sync::Arc;

/// The opacity of every transparent surface of the scene.
pub const OPACITY: f32 = 0.6;

/// The two intersecting quads' colours.
pub const QUAD_COLOURS: [Vec3; 2] = [Vec3::new(0.95, 0.8, 0.1), Vec3::new(0.1, 0.7, 0.95)];

/// A quad (two triangles) from its four corners, counter-clockwise.
fn quad(corners: [Vec3; 4]) -> Result<Mesh, RenderError> {
    Mesh::new(corners.to_vec(), vec![[0, 1, 2], [0, 2, 3]])
        .map_err(|e| RenderError::Scene(format!("quad: {e}")))
}

/// The scene: the backdrop's two opaque halves first, then the three sticks, then the two
/// quads; one material each.
///
/// # Errors
/// None in practice; the mesh constructors' errors are passed on.
pub fn scene() -> Result<Scene, RenderError> {
    let mut scene = Scene::new(camera());
    let mut add = |mesh: Mesh, m: Material| {
        let m = scene.add_material(m);
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    };
    // The backdrop at depth 6, wider than the view of a 2:1 image.
    let (x, y, z) = (8.0, 4.0, -6.0);
    let upper = quad([
        Vec3::new(-x, 0.0, z),
        Vec3::new(x, 0.0, z),
        Vec3::new(x, y, z),
        Vec3::new(-x, y, z),
    ])?;
    let lower = quad([
        Vec3::new(-x, -y, z),
        Vec3::new(x, -y, z),
        Vec3::new(x, 0.0, z),
        Vec3::new(-x, 0.0, z),
    ])?;
    add(
        upper,
        Material::diffuse("backdrop, light", Vec3::splat(0.85)),
    );
    add(
        lower,
        Material::diffuse("backdrop, dark", Vec3::splat(0.12)),
    );
    for (i, (mesh, colour)) in sticks(Vec2::new(-1.6, 0.0), 0.8)?
        .into_iter()
        .zip(COLOURS)
        .enumerate()
    {
        add(
            mesh,
            Material::diffuse(&format!("stick {i}"), colour).with_opacity(OPACITY),
        );
    }
    // Two upright quads through (1.6, 0, -3), turned 35 degrees either way about the vertical.
    let centre = Vec3::new(1.6, 0.0, -3.0);
    for (i, colour) in QUAD_COLOURS.into_iter().enumerate() {
        let turn = if i == 0 { 35f32 } else { -35f32 }.to_radians();
        let across = Vec3::new(turn.cos(), 0.0, turn.sin()) * 0.8;
        let up = Vec3::Y * 0.9;
        let mesh = quad([
            centre - across - up,
            centre + across - up,
            centre + across + up,
            centre - across + up,
        ])?;
        add(
            mesh,
            Material::diffuse(&format!("quad {i}"), colour).with_opacity(OPACITY),
        );
    }
    Ok(scene)
}
