//! The embedded default scene, made in code: a textured sphere and a torus on a checkered plane
//! reaching the horizon, lit by a point light, a directional light and an ambient term.
//!
//! `nyquist render` with no scene renders it (4x MSAA, anisotropic filtering) so that the first
//! command a user runs shows near-plane clipping, minified textures, MSAA and Blinn-Phong.

use crate::error::RenderError;
use crate::scene::{Camera, Material, Scene};
use crate::settings::{RenderSettings, TextureFilter};
use nyquist_geometry::Mesh;
use nyquist_math::affine3;
use nyquist_math::glam::{Affine3A, Vec2, Vec3};
use nyquist_shade::Light;
use nyquist_texture::{Image2D, TexelFormat, Texture2D};
use std::sync::Arc;

/// A `size x size` checkerboard of `cells x cells` squares in two linear colors, stored sRGB.
///
/// ```
/// use nyquist_render::default_scene::checker;
/// use nyquist_render::glam::Vec3;
/// let t = checker(16, 2, Vec3::ONE, Vec3::ZERO).unwrap();
/// assert_eq!(t.width(), 16);
/// assert!((t.image().fetch(0, 0).x - 1.0).abs() < 1e-6 && t.image().fetch(8, 0).x == 0.0);
/// ```
pub fn checker(size: u32, cells: u32, a: Vec3, b: Vec3) -> Result<Texture2D, RenderError> {
    let cell = (size / cells.max(1)).max(1);
    let img = Image2D::from_fn(size, size, TexelFormat::Rgba8Srgb, |x, y| {
        if (x / cell + y / cell).is_multiple_of(2) {
            a.extend(1.0)
        } else {
            b.extend(1.0)
        }
    })
    .map_err(|e| RenderError::Scene(format!("checker texture: {e}")))?;
    Ok(Texture2D::new(img))
}

/// The "planet" texture of the sphere: latitude bands with a fine checker over them.
fn planet_texture() -> Result<Texture2D, RenderError> {
    let img = Image2D::from_fn(256, 128, TexelFormat::Rgba8Srgb, |x, y| {
        let band = (y / 16) % 3;
        let base = match band {
            0 => Vec3::new(0.05, 0.2, 0.6),
            1 => Vec3::new(0.8, 0.8, 0.75),
            _ => Vec3::new(0.1, 0.45, 0.15),
        };
        let dots = if (x / 8 + y / 8) % 2 == 0 { 1.0 } else { 0.7 };
        (base * dots).extend(1.0)
    })
    .map_err(|e| RenderError::Scene(format!("planet texture: {e}")))?;
    Ok(Texture2D::new(img))
}

/// A square of side `2 half` in the plane y = 0 facing +y, uvs repeating `repeats` times.
pub fn ground_plane(half: f32, repeats: f32) -> Result<Mesh, RenderError> {
    let positions = vec![
        Vec3::new(-half, 0.0, half),
        Vec3::new(half, 0.0, half),
        Vec3::new(half, 0.0, -half),
        Vec3::new(-half, 0.0, -half),
    ];
    let uvs = vec![
        Vec2::ZERO,
        Vec2::new(repeats, 0.0),
        Vec2::new(repeats, repeats),
        Vec2::new(0.0, repeats),
    ];
    let err = |e: nyquist_geometry::MeshError| RenderError::Scene(format!("ground plane: {e}"));
    Mesh::new(positions, vec![[0, 1, 2], [0, 2, 3]])
        .and_then(|m| m.with_normals(vec![Vec3::Y; 4]))
        .and_then(|m| m.with_uvs(uvs))
        .map_err(err)
}

/// The settings `nyquist render` gives the default scene at `width` x `height`: 4x MSAA and
/// the anisotropic filter (16 probes at most), the rest [`RenderSettings::new`]'s.
///
/// ```
/// let s = nyquist_render::default_scene::settings(1920, 1080).unwrap();
/// assert_eq!((s.width, s.samples.get()), (1920, 4));
/// ```
pub fn settings(width: u32, height: u32) -> Result<RenderSettings, RenderError> {
    let mut settings = RenderSettings::new(width, height).with_samples(4)?;
    settings.filter = TextureFilter::Anisotropic(16);
    Ok(settings)
}

/// The default scene.
///
/// ```
/// let s = nyquist_render::default_scene::scene().unwrap();
/// assert_eq!(s.objects.len(), 3);
/// assert_eq!(s.lights.len(), 3);
/// ```
pub fn scene() -> Result<Scene, RenderError> {
    let camera = Camera::look_at(Vec3::new(0.0, 1.7, 5.5), Vec3::new(0.0, 0.7, 0.0), Vec3::Y)
        .with_frustum(45f32.to_radians(), 0.1, 500.0);
    let mut s = Scene::new(camera);
    s.background = Vec3::new(0.35, 0.5, 0.8);
    let mesh_err = |e: nyquist_geometry::MeshError| RenderError::Scene(e.to_string());

    let ground = s.add_material(Material {
        ka: Vec3::splat(0.2),
        ks: Vec3::splat(0.05),
        shininess: 16.0,
        ..Material::diffuse("ground", Vec3::splat(0.7)).with_kd_texture(Arc::new(checker(
            64,
            8,
            Vec3::splat(0.8),
            Vec3::splat(0.08),
        )?))
    });
    let planet = s.add_material(Material {
        ka: Vec3::splat(0.2),
        ks: Vec3::splat(0.4),
        shininess: 48.0,
        ..Material::diffuse("planet", Vec3::ONE).with_kd_texture(Arc::new(planet_texture()?))
    });
    let gold = s.add_material(Material {
        ka: Vec3::new(0.2, 0.15, 0.05),
        ks: Vec3::splat(0.8),
        shininess: 96.0,
        ..Material::diffuse("gold", Vec3::new(0.8, 0.55, 0.15))
    });

    s.add_object(
        Arc::new(ground_plane(200.0, 50.0)?),
        Affine3A::IDENTITY,
        ground,
    );
    s.add_object(
        Arc::new(Mesh::uv_sphere(96, 48).map_err(mesh_err)?),
        affine3::translation(Vec3::new(-1.15, 1.0, 0.0)),
        planet,
    );
    s.add_object(
        Arc::new(Mesh::torus(96, 48, 0.75, 0.28).map_err(mesh_err)?),
        affine3::compose(&[
            affine3::translation(Vec3::new(1.3, 1.0, 0.2)),
            affine3::rotation_x(70f32.to_radians()),
            affine3::rotation_z(-25f32.to_radians()),
        ]),
        gold,
    );
    s.lights = vec![
        Light::ambient(Vec3::splat(0.25))?,
        Light::point(Vec3::new(3.0, 5.0, 4.0), Vec3::splat(45.0))?,
        Light::directional(Vec3::new(0.6, -1.0, -0.4), Vec3::new(0.5, 0.45, 0.4))?,
    ];
    s.environment = Some(crate::EnvironmentMap::LatLong(Arc::new(sky()?)));
    Ok(s)
}

/// A procedural sky: a zenith-to-horizon gradient, a warm glow towards the sun, and a dark
/// ground below the horizon (hidden by the plane, but seen in reflections and at grazing
/// angles). Stored as 16-bit float, 128 x 64.
pub fn sky() -> Result<nyquist_texture::LatLongMap, RenderError> {
    let sun = Vec3::new(-0.6, 1.0, 0.4).normalize();
    nyquist_texture::LatLongMap::from_fn(128, 64, TexelFormat::Rgba16F, |d| {
        let d = d.normalize_or_zero();
        let up = d.y.max(0.0);
        let zenith = Vec3::new(0.12, 0.25, 0.6);
        let horizon = Vec3::new(0.6, 0.7, 0.85);
        let mut c = horizon.lerp(zenith, up.powf(0.6));
        c += Vec3::new(1.0, 0.8, 0.5) * d.dot(sun).max(0.0).powi(16) * 0.8;
        if d.y < 0.0 {
            c = Vec3::splat(0.08);
        }
        c.extend(1.0)
    })
    .map_err(|e| RenderError::Scene(format!("sky: {e}")))
}
