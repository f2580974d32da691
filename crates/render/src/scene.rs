//! The scene: meshes placed by transforms, their materials, the lights and the camera.
//!
//! In: meshes (nyquist-geometry), textures and height maps (nyquist-texture), lights
//! (nyquist-shade). Out: a [`Scene`] value the [`crate::Renderer`] draws. Everything is in world
//! space (right-handed, y up); the camera looks down its own -Z.

use crate::error::RenderError;
use nyquist_geometry::Mesh;
use nyquist_math::glam::{Affine3A, DAffine3, DMat4, Mat4, Vec3};
use nyquist_math::{
    DepthRange, orthographic_f64, perspective_f64, try_look_at_f64, try_orthographic,
    try_perspective,
};
use nyquist_shade::Light;
use nyquist_texture::surface::NormalMapConvention;
use nyquist_texture::{HeightMap, Texture2D};
use std::sync::Arc;

/// How a camera maps view space to clip space.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// Perspective from the camera's `fovy`, `near` and `far` (and the image's aspect ratio).
    #[default]
    Perspective,
    /// A given view-to-clip matrix, with clip depth in `[0, w]` (near at 0) and `w > 0` in
    /// front of the camera, used as it is: a projection made elsewhere, kept to the last bit.
    /// `near` and `far` still bound the depth range the renderer clips to through the matrix;
    /// `fovy` is unused.
    Matrix(DMat4),
    /// Orthographic: parallel rays along the gaze, a view `height` in world units (the width
    /// follows the image's aspect ratio), depth from `near` to `far`; `fovy` is unused.
    Orthographic {
        /// The height of the view volume, in world units (> 0).
        height: f32,
    },
}

/// A camera: where it is, what it looks at, and its frustum.
///
/// ```
/// use nyquist_render::Camera;
/// use nyquist_render::glam::Vec3;
/// let c = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
/// assert!((c.fovy - 45f32.to_radians()).abs() < 1e-6);
/// assert!(c.view().unwrap().transform_point3(Vec3::ZERO).z < 0.0); // in front: -Z
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The eye position.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// The up direction (need not be orthogonal to the gaze).
    pub up: Vec3,
    /// Vertical field of view in radians.
    pub fovy: f32,
    /// Distance to the near plane (> 0).
    pub near: f32,
    /// Distance to the far plane (> near).
    pub far: f32,
    /// Perspective from `fovy`, or a given matrix.
    pub projection: Projection,
}

impl Camera {
    /// A camera at `eye` looking at `target`, 45 degrees vertical field of view, near 0.1,
    /// far 1000.
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Self {
        Self {
            eye,
            target,
            up,
            fovy: 45f32.to_radians(),
            near: 0.1,
            far: 1000.0,
            projection: Projection::Perspective,
        }
    }

    /// The same camera with another field of view (radians) and depth range.
    #[must_use]
    pub fn with_frustum(self, fovy: f32, near: f32, far: f32) -> Self {
        Self {
            fovy,
            near,
            far,
            ..self
        }
    }

    /// The same camera, orthographic with a view `height` in world units.
    ///
    /// ```
    /// use nyquist_render::{Camera, Projection};
    /// use nyquist_render::glam::Vec3;
    /// let c = Camera::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).orthographic(2.0);
    /// assert_eq!(c.projection, Projection::Orthographic { height: 2.0 });
    /// let p = c.projection(2.0, false).unwrap();
    /// // The view is 4 x 2 world units, at any depth.
    /// for z in [-1.0, -50.0] {
    ///     assert!((p.project_point3(Vec3::new(2.0, 1.0, z)).truncate() - Vec3::ONE.truncate()).length() < 1e-6);
    /// }
    /// assert!(c.orthographic(0.0).projection(1.0, false).is_err());
    /// ```
    #[must_use]
    pub fn orthographic(self, height: f32) -> Self {
        Self {
            projection: Projection::Orthographic { height },
            ..self
        }
    }

    /// Whether all the camera's rays are parallel (an orthographic projection), so that it
    /// sees along one direction from everywhere instead of from one point.
    pub fn is_orthographic(&self) -> bool {
        matches!(self.projection, Projection::Orthographic { .. })
    }

    /// The point the shading's view vector starts from: the eye, or for an orthographic
    /// camera a point so far back along its gaze that the view vector is the same (to f32
    /// precision) across the scene.
    pub fn shading_eye(&self) -> Vec3 {
        if !self.is_orthographic() {
            return self.eye;
        }
        let gaze = (self.eye - self.target).normalize_or_zero();
        let reach = self.far.max(self.eye.abs().max_element()).max(1.0);
        self.eye + gaze * (reach * 1e4)
    }

    /// World to view space, or an error when the eye, target and up do not define a view.
    pub fn view(&self) -> Result<Affine3A, RenderError> {
        self.view_f64().map(|v| v.as_affine3a())
    }

    /// [`Camera::view`] in f64, as the renderer composes it with the projection and each
    /// object's transform before rounding the product once.
    pub fn view_f64(&self) -> Result<DAffine3, RenderError> {
        try_look_at_f64(
            self.eye.as_dvec3(),
            self.target.as_dvec3(),
            self.up.as_dvec3(),
        )
        .ok_or_else(|| {
            let why = if !(self.eye.is_finite() && self.target.is_finite() && self.up.is_finite()) {
                "not finite"
            } else if self.eye == self.target {
                "the eye is the target"
            } else {
                "up is zero or parallel to the view direction"
            };
            RenderError::Camera(format!(
                "eye {} target {} up {} do not define a view: {why}",
                self.eye, self.target, self.up
            ))
        })
    }

    /// View to clip space for an image of `aspect` = width / height; depth in `[0, w]`, or
    /// reversed (near -> 1) when `reversed`.
    pub fn projection(&self, aspect: f32, reversed: bool) -> Result<Mat4, RenderError> {
        self.projection_f64(f64::from(aspect), reversed)
            .map(|m| m.as_mat4())
    }

    /// [`Camera::projection`] in f64.
    pub fn projection_f64(&self, aspect: f64, reversed: bool) -> Result<DMat4, RenderError> {
        let bad = |m: String| RenderError::Camera(format!("bad projection: {m}"));
        let depth = if reversed {
            DepthRange::ZeroToOne.reversed()
        } else {
            DepthRange::ZeroToOne.standard()
        };
        match self.projection {
            Projection::Perspective => {
                // Validated as the f32 projection is, then made in f64.
                try_perspective(self.fovy, aspect as f32, self.near, self.far, depth)
                    .map_err(|e| bad(e.to_string()))?;
                let [fovy, near, far] = [self.fovy, self.near, self.far].map(f64::from);
                Ok(perspective_f64(fovy, aspect, near, far, depth))
            }
            Projection::Orthographic { height } => {
                if !(height.is_finite() && height > 0.0) {
                    return Err(bad(format!(
                        "orthographic view height {height}: expected a positive number of world units"
                    )));
                }
                let half = f64::from(height) * 0.5;
                let half_w = half * aspect;
                let (near, far) = (self.near, self.far);
                let [l, r, b, t] = [-half_w, half_w, -half, half].map(|v| v as f32);
                try_orthographic(l, r, b, t, near, far, depth).map_err(|e| bad(e.to_string()))?;
                let [near, far] = [near, far].map(f64::from);
                Ok(orthographic_f64(
                    -half_w, half_w, -half, half, near, far, depth,
                ))
            }
            Projection::Matrix(m) => {
                if !m.is_finite() || m.determinant().abs() < f64::MIN_POSITIVE {
                    return Err(bad(format!("the matrix {m} is not finite and invertible")));
                }
                Ok(if reversed {
                    // z_ndc -> 1 - z_ndc: the clip z row becomes the w row minus itself.
                    let rows = m.transpose();
                    DMat4::from_cols(
                        rows.x_axis,
                        rows.y_axis,
                        rows.w_axis - rows.z_axis,
                        rows.w_axis,
                    )
                    .transpose()
                } else {
                    m
                })
            }
        }
    }
}

/// Parameters of bump and displacement mapping: the course's `kh` and `kn`, and the general
/// variant's `scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpParams {
    /// Course: height scale of the finite differences.
    pub kh: f32,
    /// Course: normal (and displacement) scale.
    pub kn: f32,
    /// General: the displacement, in object-space units, of a height of 1 (bump mapping uses
    /// the slopes of the same displacement, so bump and displacement agree).
    pub scale: f32,
}

impl Default for BumpParams {
    /// The course's values `kh = 0.2`, `kn = 0.1`; `scale = 0.05`.
    fn default() -> Self {
        Self {
            kh: 0.2,
            kn: 0.1,
            scale: 0.05,
        }
    }
}

/// A surface: Blinn-Phong coefficients (linear RGB) and optional textures.
///
/// The diffuse and specular textures replace `kd` and `ks` where present; the normal texture is
/// a tangent-space normal map; the height map drives the bump and displacement shaders.
#[derive(Clone, Debug)]
pub struct Material {
    /// A name, for messages and `--explain`.
    pub name: String,
    /// Ambient coefficient.
    pub ka: Vec3,
    /// Diffuse coefficient (used when there is neither a diffuse texture nor vertex colors).
    pub kd: Vec3,
    /// Specular coefficient.
    pub ks: Vec3,
    /// Specular exponent `p`.
    pub shininess: f32,
    /// Opacity in `[0, 1]` (MTL `d`, or one minus `Tr`): one is opaque. Below one, the
    /// surface is drawn in the transparent pass ([`crate::Transparency`]) with this alpha,
    /// times the diffuse texture's alpha where the texture is read.
    pub opacity: f32,
    /// Emitted radiance (linear RGB), added to the lit colour: a light source seen as a
    /// surface (MTL `Ke`). It lights nothing else.
    pub emission: Vec3,
    /// Texture replacing `kd`, multiplied by [`Material::kd_texture_factor`].
    pub kd_texture: Option<Arc<Texture2D>>,
    /// What multiplies `kd_texture`'s texels: one for a scene file's `kd_texture` (the texture
    /// replaces `kd`), an MTL's `Kd` for its `map_Kd` (the MTL format: "the `map_Kd` value is
    /// multiplied by the `Kd` value"; one where the material has no `Kd`).
    pub kd_texture_factor: Vec3,
    /// Texture replacing `ka`, multiplied by [`Material::ka_texture_factor`] (in a scene file,
    /// often the diffuse texture itself, for an ambient term that follows the albedo; an MTL's
    /// `map_Ka` is not read).
    pub ka_texture: Option<Arc<Texture2D>>,
    /// What multiplies `ka_texture`'s texels.
    pub ka_texture_factor: Vec3,
    /// Texture replacing `ks`.
    pub ks_texture: Option<Arc<Texture2D>>,
    /// Tangent-space normal map (RGB in `[0, 1]` encodes `n = 2 c - 1`), read on the mesh's
    /// tangent frame.
    pub normal_texture: Option<Arc<Texture2D>>,
    /// Which way the normal map's green channel points.
    pub normal_convention: NormalMapConvention,
    /// Height map for the bump and displacement shaders.
    pub height: Option<Arc<HeightMap>>,
    /// Bump and displacement scales.
    pub bump: BumpParams,
    /// Mirror coefficient (linear RGB): the shaded colour adds `reflect * env(R)`, the
    /// environment seen along the reflected view vector R (TOML `reflect`; MTL `Ks` under
    /// `illum 3` and `5`). Zero reflects nothing.
    pub reflect: Vec3,
    /// Glass (MTL `illum 7`, TOML `ior`): a Fresnel-weighted reflection and refraction of the
    /// environment, in place of [`Material::reflect`].
    pub glass: Option<Glass>,
}

/// A dielectric surface that reflects and refracts the environment at one interface.
///
/// The shaded colour adds `F env(R) + (1 - F) transmit env(T)`: `F` is Schlick's
/// approximation `F0 + (1 - F0)(1 - cos)^5` with `F0 = ((ior - 1) / (ior + 1))^2`, `R` the
/// reflected and `T` the refracted view vector (Snell's law entering the surface; total
/// internal reflection reads `R`). One interface only: the ray is not followed out of the
/// object again, so a solid sphere shows the environment bent once, not its inverted image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Glass {
    /// Index of refraction (> 0; MTL `Ni`).
    pub ior: f32,
    /// What the refracted light is multiplied by (MTL `Tf`, the transmission filter).
    pub transmit: Vec3,
}

impl Glass {
    /// Schlick's reflectance for `cos_theta` = N . V (clamped to [0, 1]).
    ///
    /// ```
    /// use nyquist_render::Glass;
    /// use nyquist_render::glam::Vec3;
    /// let g = Glass { ior: 1.5, transmit: Vec3::ONE };
    /// assert!((g.fresnel(1.0) - 0.04).abs() < 1e-6); // head-on: ((1.5 - 1) / 2.5)^2
    /// assert!((g.fresnel(0.0) - 1.0).abs() < 1e-6); // grazing: a mirror
    /// ```
    pub fn fresnel(&self, cos_theta: f32) -> f32 {
        let f0 = ((self.ior - 1.0) / (self.ior + 1.0)).powi(2);
        let c = 1.0 - cos_theta.clamp(0.0, 1.0);
        f0 + (1.0 - f0) * c.powi(5)
    }
}

impl Material {
    /// An untextured material with diffuse color `kd`, `ka = 0.005`, `ks = 0.5`, `p = 64`.
    ///
    /// ```
    /// use nyquist_render::Material;
    /// use nyquist_render::glam::Vec3;
    /// let m = Material::diffuse("red", Vec3::new(0.8, 0.1, 0.1));
    /// assert!(m.kd_texture.is_none() && m.shininess == 64.0);
    /// ```
    pub fn diffuse(name: &str, kd: Vec3) -> Self {
        Self {
            name: name.to_owned(),
            ka: Vec3::splat(0.005),
            kd,
            ks: Vec3::splat(0.5),
            shininess: 64.0,
            opacity: 1.0,
            emission: Vec3::ZERO,
            kd_texture: None,
            kd_texture_factor: Vec3::ONE,
            ka_texture: None,
            ka_texture_factor: Vec3::ONE,
            ks_texture: None,
            normal_texture: None,
            normal_convention: NormalMapConvention::OpenGl,
            height: None,
            bump: BumpParams::default(),
            reflect: Vec3::ZERO,
            glass: None,
        }
    }

    /// The same material with opacity `opacity` (see [`Material::opacity`]).
    #[must_use]
    pub fn with_opacity(self, opacity: f32) -> Self {
        Self { opacity, ..self }
    }

    /// Whether the material reflects (or refracts) its environment.
    ///
    /// ```
    /// use nyquist_render::Material;
    /// use nyquist_render::glam::Vec3;
    /// let mut m = Material::diffuse("chrome", Vec3::splat(0.1));
    /// assert!(!m.reflects());
    /// m.reflect = Vec3::splat(0.9);
    /// assert!(m.reflects());
    /// ```
    pub fn reflects(&self) -> bool {
        self.glass.is_some() || self.reflect.max_element() > 0.0
    }

    /// The same material with a diffuse texture.
    #[must_use]
    pub fn with_kd_texture(self, texture: Arc<Texture2D>) -> Self {
        Self {
            kd_texture: Some(texture),
            ..self
        }
    }

    /// The textures this material holds, with their slot names.
    pub fn textures(&self) -> impl Iterator<Item = (&'static str, &Arc<Texture2D>)> {
        [
            ("kd", self.kd_texture.as_ref()),
            ("ka", self.ka_texture.as_ref()),
            ("ks", self.ks_texture.as_ref()),
            ("normal", self.normal_texture.as_ref()),
        ]
        .into_iter()
        .filter_map(|(n, t)| t.map(|t| (n, t)))
    }
}

/// One mesh placed in the world with a material.
#[derive(Clone, Debug)]
pub struct Object {
    /// The mesh, in object space.
    pub mesh: Arc<Mesh>,
    /// Object to world, in f64: the renderer multiplies it by the camera's view and projection
    /// in f64 and rounds the product once.
    pub transform: DAffine3,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// Everything the renderer draws.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// The objects, drawn in this order.
    pub objects: Vec<Object>,
    /// The materials the objects refer to.
    pub materials: Vec<Material>,
    /// Ambient, point and directional lights, in world space.
    pub lights: Vec<Light>,
    /// Background color, linear RGB (where there is no environment map).
    pub background: Vec3,
    /// An optional environment map (latitude-longitude or cube), seen where no triangle is
    /// drawn and reflected by reflective materials.
    pub environment: Option<crate::environment::EnvironmentMap>,
}

impl Scene {
    /// An empty scene seen by `camera`, with a dark background.
    pub fn new(camera: Camera) -> Self {
        Self {
            camera,
            objects: Vec::new(),
            materials: Vec::new(),
            lights: Vec::new(),
            background: Vec3::new(0.01, 0.01, 0.015),
            environment: None,
        }
    }

    /// Adds a material and returns its index.
    pub fn add_material(&mut self, material: Material) -> usize {
        self.materials.push(material);
        self.materials.len() - 1
    }

    /// Adds an object placed by an f32 transform.
    pub fn add_object(&mut self, mesh: Arc<Mesh>, transform: Affine3A, material: usize) {
        self.objects.push(Object {
            mesh,
            transform: transform.as_daffine3(),
            material,
        });
    }

    /// Total triangles over all objects.
    pub fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.triangle_count()).sum()
    }

    /// The world-space bounding box of every object's vertices, or `None` for an empty scene.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for o in &self.objects {
            for &p in o.mesh.positions() {
                let w = o.transform.transform_point3(p.as_dvec3()).as_vec3();
                lo = lo.min(w);
                hi = hi.max(w);
            }
        }
        (lo.x <= hi.x).then_some((lo, hi))
    }

    /// Checks that every object names an existing material.
    pub fn validate(&self) -> Result<(), RenderError> {
        for (i, o) in self.objects.iter().enumerate() {
            if o.material >= self.materials.len() {
                return Err(RenderError::Scene(format!(
                    "object {i} uses material {} but the scene has {}",
                    o.material,
                    self.materials.len()
                )));
            }
        }
        for m in &self.materials {
            if !(0.0..=1.0).contains(&m.opacity) {
                return Err(RenderError::Scene(format!(
                    "material '{}' has opacity {} (must be a number from 0 to 1)",
                    m.name, m.opacity
                )));
            }
        }
        Ok(())
    }
}
