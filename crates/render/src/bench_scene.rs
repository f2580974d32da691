//! The benchmark scenes S1, S1-4x and S2 of the peers' `SCENES.md` (summarized in
//! `docs/bench-scenes.md`), as ordinary [`Scene`]s and [`RenderSettings`] that the one
//! [`crate::Renderer`] draws.
//!
//! - **Mesh:** nyquist-geometry's [`benchmark_sphere`], a unit UV sphere with SCENES.md's
//!   vertex order and texture convention.
//! - **Matrices:** SCENES.md builds projection, view and model in f64, multiplies them and
//!   rounds once. The scene keeps the model as the object's f64 transform and the projection
//!   as a [`Projection::Matrix`] (the SCENES.md matrix with its OpenGL depth row remapped to
//!   `[0, w]`, the renderer's convention, which leaves the x, y and w rows, and so every
//!   window position, unchanged), and the renderer multiplies them in f64 and rounds once: the
//!   f32 model-view-projection is SCENES.md's to the bit.
//! - **Shading:** one point light at (2, 2, 3) of intensity 10, ambient 0.08, albedo
//!   (0.9, 0.45, 0.15) as both `ka` and `kd`, `ks` 0.6, exponent 150: the form the plan's
//!   point-light kernel serves.
//! - **Texture (textured variants):** SCENES.md's 1024 x 1024 checker as both `ka` and `kd`
//!   texture, with the llvmpipe-compatible `(a + b + c + d + 2) >> 2` mip chain
//!   ([`MipFilter::Box8Rounded`]), trilinear; the sphere with the renderer's texture convention
//!   (`v` up, [`Mesh::uv_sphere`]), which shows the texture as SCENES.md's `v` down does.
//! - **Output:** colours as they are (`ColorMode::Course`), samples stored in 8 bits
//!   ([`SampleFormat::Unorm8`]) and RGBA8 pixels written by the bands
//!   ([`OutputFormat::Rgba8`]), back faces culled, background 0x202028.

use crate::error::RenderError;
use crate::scene::{Camera, Material, Object, Projection, Scene};
use crate::settings::{ColorMode, OutputFormat, RenderSettings, SampleFormat};
use nyquist_geometry::Mesh;
use nyquist_geometry::primitives::benchmark_sphere;
use nyquist_math::glam::{DAffine3, DMat4, DVec4, Mat4, Vec3};
use nyquist_raster::{CullMode, SampleCount};
use nyquist_shade::Light;
use nyquist_texture::{MipFilter, Texture2D};
use std::sync::Arc;

/// One of the benchmark scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchScene {
    /// 1920x1080, 100,000 triangles, one sample per pixel.
    S1,
    /// S1 with 4x MSAA and a box resolve.
    S1x4,
    /// 640x480, 5,000 triangles, one sample per pixel.
    S2,
}

/// The background, 0x202028.
pub const BACKGROUND: [u8; 4] = [0x20, 0x20, 0x28, 0xff];

impl BenchScene {
    /// The scene named `S1`, `S1-4x` or `S2`.
    ///
    /// ```
    /// use nyquist_render::bench_scene::BenchScene;
    /// assert_eq!(BenchScene::parse("S1-4x"), Some(BenchScene::S1x4));
    /// assert_eq!(BenchScene::parse("S3"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "S1" => Some(Self::S1),
            "S1-4x" => Some(Self::S1x4),
            "S2" => Some(Self::S2),
            _ => None,
        }
    }

    /// Frame size in pixels.
    ///
    /// ```
    /// # use nyquist_render::bench_scene::BenchScene;
    /// assert_eq!(BenchScene::S2.size(), (640, 480));
    /// ```
    pub fn size(self) -> (u32, u32) {
        match self {
            Self::S1 | Self::S1x4 => (1920, 1080),
            Self::S2 => (640, 480),
        }
    }

    /// Sphere segments and rings.
    ///
    /// ```
    /// # use nyquist_render::bench_scene::BenchScene;
    /// assert_eq!(BenchScene::S1.sphere(), (250, 201));
    /// ```
    pub fn sphere(self) -> (u32, u32) {
        match self {
            Self::S1 | Self::S1x4 => (250, 201),
            Self::S2 => (50, 51),
        }
    }

    /// Samples per pixel.
    ///
    /// ```
    /// # use nyquist_render::bench_scene::BenchScene;
    /// assert_eq!(BenchScene::S1x4.samples().get(), 4);
    /// ```
    pub fn samples(self) -> SampleCount {
        match self {
            Self::S1x4 => SampleCount::X4,
            _ => SampleCount::X1,
        }
    }

    /// The scene, untextured or textured, and the settings that render it (`threads` 0: one
    /// per core).
    ///
    /// ```
    /// use nyquist_render::bench_scene::BenchScene;
    /// let (scene, settings) = BenchScene::S2.scene(false).unwrap();
    /// assert_eq!(scene.triangle_count(), 5_000);
    /// assert_eq!((settings.width, settings.height), (640, 480));
    /// let plan = nyquist_render::plan(&scene, &settings).unwrap();
    /// assert!(plan.kernel.is_point_light());
    /// ```
    pub fn scene(self, textured: bool) -> Result<(Scene, RenderSettings), RenderError> {
        let (width, height) = self.size();
        let (segments, rings) = self.sphere();
        let mesh = if textured {
            Mesh::uv_sphere(segments, rings)
        } else {
            benchmark_sphere(segments, rings)
        }
        .map_err(|e| RenderError::Scene(format!("benchmark sphere: {e}")))?;
        let half = 45.0f64.to_radians() / 2.0;
        let eye = Vec3::new(0.0, 0.0, eye_distance() as f32);
        let camera = Camera {
            projection: Projection::Matrix(zero_to_one(projection_f64(width, height))),
            ..Camera::look_at(eye, Vec3::ZERO, Vec3::Y).with_frustum(
                (2.0 * half) as f32,
                NEAR as f32,
                FAR as f32,
            )
        };
        let mut scene = Scene::new(camera);
        let albedo = if textured {
            Vec3::ONE
        } else {
            Vec3::new(0.9, 0.45, 0.15)
        };
        let mut material = Material {
            ka: albedo,
            ks: Vec3::splat(0.6),
            shininess: 150.0,
            ..Material::diffuse("benchmark", albedo)
        };
        if textured {
            let checker = Texture2D::with_mip_filter(
                nyquist_texture::reference::checker_1024(),
                MipFilter::Box8Rounded,
            )
            .map_err(|e| RenderError::Scene(format!("benchmark checker: {e}")))?;
            let checker = Arc::new(checker);
            material.kd_texture = Some(Arc::clone(&checker));
            material.ka_texture = Some(checker);
        }
        let material = scene.add_material(material);
        scene.objects.push(Object {
            mesh: Arc::new(mesh),
            transform: model_f64(),
            material,
        });
        let light = |l: Result<Light, nyquist_shade::ParameterError>| {
            l.map_err(|e| RenderError::Scene(format!("benchmark light: {e}")))
        };
        scene.lights = vec![
            light(Light::ambient(Vec3::splat(0.08)))?,
            light(Light::point(Vec3::new(2.0, 2.0, 3.0), Vec3::splat(10.0)))?,
        ];
        scene.background = Vec3::from_array(BACKGROUND_LINEAR);
        let mut settings = RenderSettings::new(width, height);
        settings.samples = self.samples();
        settings.cull = CullMode::Back;
        settings.color = ColorMode::Course;
        settings.sample_format = SampleFormat::Unorm8;
        settings.output = OutputFormat::Rgba8;
        Ok((scene, settings))
    }
}

/// [`BACKGROUND`] in linear [0, 1] (written as is: `ColorMode::Course`).
const BACKGROUND_LINEAR: [f32; 3] = [32.0 / 255.0, 32.0 / 255.0, 40.0 / 255.0];

const NEAR: f64 = 0.1;
const FAR: f64 = 100.0;

/// The eye's distance from the sphere's centre: the sphere fills 95% of the vertical field.
fn eye_distance() -> f64 {
    let half = 45.0f64.to_radians() / 2.0;
    1.0 / (0.95 * half.tan()).atan().sin()
}

/// The model matrix, `Rx(0.35) Ry(-0.6)`.
fn model_f64() -> DAffine3 {
    DAffine3::from_rotation_x(0.35) * DAffine3::from_rotation_y(-0.6)
}

/// SCENES.md's projection (OpenGL depth), `f / aspect` with `f = cos(h) / sin(h)`.
fn projection_f64(width: u32, height: u32) -> DMat4 {
    let half = 45.0f64.to_radians() / 2.0;
    let f = half.cos() / half.sin();
    let aspect = f64::from(width) / f64::from(height);
    DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, -(FAR + NEAR) / (FAR - NEAR), -1.0),
        DVec4::new(0.0, 0.0, -(2.0 * FAR * NEAR) / (FAR - NEAR), 0.0),
    )
}

/// `m` with clip depth `z' = (z + w) / 2`: NDC depth in [0, 1] instead of [-1, 1]. Only the z
/// row changes.
fn zero_to_one(m: DMat4) -> DMat4 {
    let rows = m.transpose();
    DMat4::from_cols(
        rows.x_axis,
        rows.y_axis,
        (rows.z_axis + rows.w_axis) * 0.5,
        rows.w_axis,
    )
    .transpose()
}

/// Projection x view of SCENES.md, in f64.
pub(crate) fn proj_view_f64(width: u32, height: u32) -> DMat4 {
    let view = DMat4::from_translation((0.0, 0.0, -eye_distance()).into());
    projection_f64(width, height) * view
}

/// The f32 matrices of SCENES.md section 2: `(MVP, M)` for a `width` x `height` frame, built and
/// multiplied in f64 and rounded once (OpenGL depth, as SCENES.md states them).
///
/// ```
/// use nyquist_render::bench_scene::scene_matrices;
/// let (mvp, m) = scene_matrices(1920, 1080);
/// assert_eq!(mvp.row(0).x, 1.1208017);
/// assert_eq!(mvp.row(3).w, 2.7309506);
/// assert_eq!(m.row(0).x, 0.8253356);
/// ```
pub fn scene_matrices(width: u32, height: u32) -> (Mat4, Mat4) {
    let model = DMat4::from(model_f64());
    (
        (proj_view_f64(width, height) * model).as_mat4(),
        model.as_mat4(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The renderer's f32 model-view-projection of the scene has SCENES.md's x, y and w rows
    /// to the bit (the z row differs by the depth convention only).
    #[test]
    fn the_renderers_mvp_is_scenes_md_to_the_bit() {
        for scene in [BenchScene::S1, BenchScene::S2] {
            let (w, h) = scene.size();
            let (s, settings) = scene.scene(false).unwrap();
            let (mvp, _) = scene_matrices(w, h);
            let view_proj = s
                .camera
                .projection_f64(f64::from(w) / f64::from(h), settings.reversed_depth)
                .unwrap()
                * DMat4::from(s.camera.view_f64().unwrap());
            let ours = (view_proj * DMat4::from(s.objects[0].transform)).as_mat4();
            for r in [0, 1, 3] {
                assert_eq!(ours.row(r), mvp.row(r), "{scene:?} row {r}");
            }
        }
    }
}
