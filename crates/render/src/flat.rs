//! nyquist-raster's edge-heavy test scenes ([`FlatScene`]: window-space triangles with a flat
//! grey value each, and their exact-area image) as renderer [`Scene`]s, so that the whole
//! pipeline (vertex stage, clipping, MSAA, post-process, TAA) can be measured against the
//! exact-area ground truth.
//!
//! The camera sits at `(0, 0, 1)` looking down -Z with a 90 degree vertical field of view, so
//! the plane `z = 0` maps to NDC by `x_ndc = X / aspect`, `y_ndc = Y`; each window point
//! `(x, y)` of the flat scene becomes the world point `((2 x / W - 1) aspect, 1 - 2 y / H, 0)`,
//! which the renderer projects back to `(x, y)` within f32 rounding (about 1e-5 pixel, far
//! below the rasterizer's 1/256 pixel snapping). The material is unlit with vertex colours
//! equal to each triangle's value, so the frame's pixels are the rasterizer's coverage times
//! the values, as in the flat scene's own [`FlatScene::exact_image`].

use crate::error::RenderError;
use crate::scene::{Camera, Material, Scene};
use nyquist_geometry::Mesh;
use nyquist_math::glam::{Affine3A, Vec3};
use nyquist_raster::reference::FlatScene;
use std::sync::Arc;

/// The camera of every converted flat scene (see the module docs).
pub fn flat_camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO, Vec3::Y).with_frustum(
        std::f32::consts::FRAC_PI_2,
        0.1,
        10.0,
    )
}

/// The world point on `z = 0` that [`flat_camera`] sees at window point `(x, y)` of a
/// `width x height` image.
pub fn window_to_plane(x: f64, y: f64, width: u32, height: u32) -> Vec3 {
    let aspect = f64::from(width) / f64::from(height);
    Vec3::new(
        ((2.0 * x / f64::from(width) - 1.0) * aspect) as f32,
        (1.0 - 2.0 * y / f64::from(height)) as f32,
        0.0,
    )
}

/// `flat` as a scene of one unlit mesh on `z = 0` (vertex colours = the triangles' grey
/// values), its background the flat scene's, to be rendered with
/// `RenderSettings { shader: Shader::Unlit, .. }` at `flat.width x flat.height`.
///
/// ```
/// use nyquist_raster::reference::FlatScene;
/// use nyquist_render::flat::scene_from_flat;
/// use nyquist_render::{RenderSettings, Renderer, Shader};
/// let flat = FlatScene::checkerboard(16, 16, 4.0, 0.0);
/// let settings = RenderSettings { shader: Shader::Unlit, ..RenderSettings::new(16, 16) };
/// let frame = Renderer::new(1).unwrap().render(&scene_from_flat(&flat).unwrap(), &settings).unwrap();
/// // Pixel-aligned cells: one sample per pixel is the exact image.
/// let exact = flat.exact_image();
/// assert!(frame.pixels.iter().zip(&exact).all(|(p, &e)| (f64::from(p[0]) - e).abs() < 1e-6));
/// ```
///
/// # Errors
/// [`RenderError::Scene`] if the flat scene's vertices are not finite or its indices are out
/// of range.
pub fn scene_from_flat(flat: &FlatScene) -> Result<Scene, RenderError> {
    let positions: Vec<Vec3> = flat
        .vertices
        .iter()
        .map(|v| window_to_plane(f64::from(v.x), f64::from(v.y), flat.width, flat.height))
        .collect();
    let mut colors = vec![Vec3::ZERO; positions.len()];
    for (t, tri) in flat.triangles.iter().enumerate() {
        let value = flat.values.get(t).copied().unwrap_or(0.0);
        for &i in tri {
            if let Some(c) = colors.get_mut(i as usize) {
                *c = Vec3::splat(value);
            }
        }
    }
    let bad = |e: nyquist_geometry::MeshError| RenderError::Scene(format!("flat scene: {e}"));
    let mesh = Mesh::new(positions, flat.triangles.clone())
        .and_then(|m| m.with_colors(colors))
        .map_err(bad)?;
    let mut scene = Scene::new(flat_camera());
    let material = scene.add_material(Material::diffuse("flat", Vec3::ONE));
    scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, material);
    scene.background = Vec3::splat(flat.background);
    Ok(scene)
}
