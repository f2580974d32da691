//! The painter's algorithm's classic failure as a scene: three sticks that overlap cyclically
//! (red over green, green over blue, blue over red), so that no order of whole triangles draws
//! all three crossings right, while the z-buffer does.
//!
//! Each stick is one long triangle along a side of an equilateral triangle around the view
//! axis, reaching beyond the corners: its apex at the far start (view depth 3.3), its base at
//! the near end (2.7). Where a stick's end crosses the next stick's start, the end is nearer.
//! The three have the same centroid depth, so the painter draws them in submission order and
//! the last one drawn covers both of its crossings, one of them wrongly.
//! Every vertex is placed on the ray through its point of the plane at depth 3, so the sticks
//! project exactly onto the flat picture: the crossings are where the triangle's corners
//! project ([`crossings`]).
//!
//! ```
//! use nyquist_render::{painter_scene, RenderSettings, Renderer, Shader, Visibility};
//! let scene = painter_scene::scene().unwrap();
//! let mut r = Renderer::new(1).unwrap();
//! let s = RenderSettings { shader: Shader::Unlit, ..RenderSettings::new(192, 192) };
//! let z = r.render(&scene, &s).unwrap();
//! let p = r.render(&scene, &RenderSettings { visibility: Visibility::Painter, ..s }).unwrap();
//! let at = |f: &nyquist_render::Frame, (x, y): (u32, u32)| f.pixels[(y * 192 + x) as usize];
//! let wrong = painter_scene::crossings(192, 192)
//!     .iter()
//!     .filter(|&&(xy, _)| at(&z, xy) != at(&p, xy))
//!     .count();
//! assert!(wrong >= 1);
//! ```

use crate::error::RenderError;
use crate::scene::{Camera, Material, Scene};
use nyquist_geometry::Mesh;
use nyquist_math::glam::{Affine3A, Vec2, Vec3};
use std::sync::Arc;

/// The sticks' colours, in drawing order.
pub const COLOURS: [Vec3; 3] = [
    Vec3::new(0.9, 0.1, 0.1),
    Vec3::new(0.1, 0.8, 0.1),
    Vec3::new(0.1, 0.2, 0.9),
];

/// The vertical field of view, and the depth of the picture plane.
const FOVY_DEGREES: f32 = 60.0;
const PLANE_DEPTH: f32 = 3.0;
/// The triangle's corners on the picture plane (its circumradius is 1).
fn corners() -> [Vec2; 3] {
    [0.0f32, 120.0, 240.0].map(|a| {
        let a = (90.0 + a).to_radians();
        Vec2::new(a.cos(), a.sin())
    })
}

/// Stick `i` runs from corner `i` to corner `i + 1`, reaching this far beyond each; half the
/// width of its base.
const OVERHANG: f32 = 0.6;
const HALF_WIDTH: f32 = 0.16;

/// The camera: at the origin, looking down -z, 60 degrees.
pub fn camera() -> Camera {
    Camera::look_at(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y).with_frustum(
        FOVY_DEGREES.to_radians(),
        0.1,
        100.0,
    )
}

/// The three sticks, one object and material each, stick 0 first.
///
/// # Errors
/// None in practice; the mesh and material constructors' errors are passed on.
pub fn scene() -> Result<Scene, RenderError> {
    let mut scene = Scene::new(camera());
    for (i, (mesh, colour)) in sticks(Vec2::ZERO, 1.0)?
        .into_iter()
        .zip(COLOURS)
        .enumerate()
    {
        let m = scene.add_material(Material::diffuse(&format!("stick {i}"), colour));
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, m);
    }
    Ok(scene)
}

/// The three sticks for [`camera`], their triangle of corners centred at `centre` on the
/// picture plane (depth 3) and scaled by `scale` (1: circumradius 1), stick 0 first.
///
/// # Errors
/// None in practice; the mesh constructor's errors are passed on.
pub fn sticks(centre: Vec2, scale: f32) -> Result<[Mesh; 3], RenderError> {
    let c = corners();
    let stick = |i: usize| {
        let (a, b) = (c[i], c[(i + 1) % 3]);
        let d = (b - a).normalize();
        let n = d.perp() * HALF_WIDTH;
        let (start, end) = (a - d * OVERHANG, b + d * OVERHANG);
        // On the ray through picture point `centre + scale p`, at view depth `depth`.
        let at =
            |p: Vec2, depth: f32| ((centre + p * scale) * (depth / PLANE_DEPTH)).extend(-depth);
        let positions = vec![at(start, 3.3), at(end - n, 2.7), at(end + n, 2.7)];
        Mesh::new(positions, vec![[0, 1, 2]])
            .map_err(|e| RenderError::Scene(format!("stick {i}: {e}")))
    };
    Ok([stick(0)?, stick(1)?, stick(2)?])
}

/// The pixel of each crossing in a `width x height` image and the stick that is in front there:
/// at corner `i + 1`, stick `i` (its near end over the far start of stick `i + 1`).
pub fn crossings(width: u32, height: u32) -> [((u32, u32), usize); 3] {
    let k = (FOVY_DEGREES.to_radians() / 2.0).tan() * PLANE_DEPTH;
    let aspect = width as f32 / height as f32;
    let c = corners();
    std::array::from_fn(|i| {
        let p = c[(i + 1) % 3];
        let (nx, ny) = (p.x / (k * aspect), p.y / k);
        let x = (nx + 1.0) / 2.0 * width as f32;
        let y = (1.0 - ny) / 2.0 * height as f32;
        ((x as u32, y as u32), i)
    })
}
