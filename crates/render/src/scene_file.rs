//! The TOML scene format of `nyquist render SCENE.toml`.
//!
//! Paths are relative to the scene file. Every table and key is optional except `[camera]`'s
//! `eye` and at least one `[[object]]`; unknown keys are errors (a typo never passes silently).
//!
//! ```toml
//! environment = "sky.hdr"     # optional latitude-longitude map (row 0 = +y), where nothing is drawn
//!
//! [camera]
//! eye = [0.0, 1.5, 5.0]
//! target = [0.0, 0.5, 0.0]     # default: the origin
//! up = [0.0, 1.0, 0.0]         # default: +y
//! fov = 45.0                   # vertical, degrees
//! near = 0.1
//! far = 500.0
//!
//! [render]                     # defaults for the CLI's flags (flags win)
//! width = 640
//! height = 480
//! samples = 4                  # 1, 2, 4, 8, 16
//! antialias = "msaa"           # or "ssaa"
//! post = "fxaa"                # post-process AA on the linear image: none, fxaa, fxaa-10 .. fxaa-39
//! filter = "trilinear"         # nearest, bilinear, trilinear, aniso, ewa
//! shader = "phong"             # unlit, normal, phong, bump, displacement
//! frequency = "phong"          # flat, gouraud, phong
//! color = "managed"            # or "course" (no color management)
//! surface = "general"          # or "course": bump/displacement formulas (crate::surface)
//! max_edge_px = 4.0            # general displacement: longest edge on screen after tessellation
//! background = [0.1, 0.1, 0.12]
//!
//! [[light]]
//! type = "point"               # point, directional, ambient
//! position = [3.0, 5.0, 4.0]   # point lights
//! intensity = 40.0             # a number or [r, g, b]
//!
//! [[light]]
//! type = "directional"
//! direction = [0.5, -1.0, -0.3] # the way the light travels
//! intensity = [0.5, 0.5, 0.5]
//!
//! [[material]]
//! name = "floor"
//! kd = [0.8, 0.8, 0.8]         # a number or [r, g, b]
//! ks = 0.1
//! ka = 0.1
//! shininess = 16.0
//! checker = { size = 64, cells = 8, a = [0.8, 0.8, 0.8], b = [0.1, 0.1, 0.1] } # procedural kd texture
//! # kd_texture = "wood.png"; ks_texture; normal_texture; height = "hmap.png"; kh = 0.2; kn = 0.1
//! # height_scale = 0.05 (general displacement of a height of 1); normal_convention = "opengl" or "directx"
//!
//! [[object]]
//! primitive = "plane"          # plane, cube, sphere, torus; or obj = "model.obj"
//! material = "floor"           # required for primitives; overrides an OBJ's own materials
//! scale = 10.0                 # a number or [x, y, z]
//! rotate = [0.0, 0.0, 0.0]     # degrees about x, then y, then z (applied z first)
//! translate = [0.0, 0.0, 0.0]
//! uv_scale = 10.0              # plane only: how many times the texture repeats
//! crease_angle = 60.0          # OBJ only: computed normals weld faces within this angle
//!                              # (degrees; 0 faceted, 180 smooth everywhere; default 60)
//! ```

use crate::default_scene::{checker, ground_plane};
use crate::error::RenderError;
use crate::obj::{ObjOptions, load_obj_with};
use crate::scene::{BumpParams, Camera, Material, Scene};
use crate::settings::{Antialias, ColorMode, PostProcess, RenderSettings, Shader, TextureFilter};
use crate::surface::SurfaceMethod;
use nyquist_geometry::Mesh;
use nyquist_math::affine3;
use nyquist_math::glam::Vec3;
use nyquist_shade::{Light, ShadingFrequency};
use nyquist_texture::{ColorSpace, HeightMap, HeightSource, Texture2D};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A number or a triple.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(untagged)]
enum Triple {
    One(f32),
    Three([f32; 3]),
}

impl Triple {
    fn vec(self) -> Vec3 {
        match self {
            Self::One(x) => Vec3::splat(x),
            Self::Three(a) => Vec3::from_array(a),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    /// A latitude-longitude environment map (image file), seen where no triangle is drawn.
    environment: Option<String>,
    camera: CameraSpec,
    #[serde(default)]
    render: RenderSpec,
    #[serde(default)]
    light: Vec<LightSpec>,
    #[serde(default)]
    material: Vec<MaterialSpec>,
    #[serde(default)]
    object: Vec<ObjectSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    eye: [f32; 3],
    target: Option<[f32; 3]>,
    up: Option<[f32; 3]>,
    fov: Option<f32>,
    near: Option<f32>,
    far: Option<f32>,
}

/// The `[render]` table: defaults for the render settings, each optional.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderSpec {
    width: Option<u32>,
    height: Option<u32>,
    samples: Option<u32>,
    antialias: Option<String>,
    post: Option<String>,
    filter: Option<String>,
    shader: Option<String>,
    frequency: Option<String>,
    color: Option<String>,
    background: Option<[f32; 3]>,
    surface: Option<String>,
    max_edge_px: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LightSpec {
    #[serde(rename = "type")]
    kind: String,
    position: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    intensity: Triple,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerSpec {
    size: Option<u32>,
    cells: Option<u32>,
    a: Option<[f32; 3]>,
    b: Option<[f32; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialSpec {
    name: String,
    kd: Option<Triple>,
    ks: Option<Triple>,
    ka: Option<Triple>,
    shininess: Option<f32>,
    kd_texture: Option<String>,
    ks_texture: Option<String>,
    normal_texture: Option<String>,
    height: Option<String>,
    kh: Option<f32>,
    kn: Option<f32>,
    height_scale: Option<f32>,
    normal_convention: Option<String>,
    checker: Option<CheckerSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSpec {
    obj: Option<String>,
    primitive: Option<String>,
    material: Option<String>,
    scale: Option<Triple>,
    rotate: Option<[f32; 3]>,
    translate: Option<[f32; 3]>,
    uv_scale: Option<f32>,
    crease_angle: Option<f32>,
}

impl RenderSpec {
    /// Apply the table's values to `s`; an unknown name is an error naming `path`.
    pub fn apply(&self, s: &mut RenderSettings, path: &Path) -> Result<(), RenderError> {
        let bad = |what: &str, v: &str| RenderError::Parse {
            path: path.to_owned(),
            line: None,
            message: format!("[render] {what} = '{v}' is not known"),
        };
        if let Some(w) = self.width {
            s.width = w;
        }
        if let Some(h) = self.height {
            s.height = h;
        }
        if let Some(n) = self.samples {
            *s = s.with_samples(n)?;
        }
        if let Some(a) = &self.antialias {
            s.antialias = match a.as_str() {
                "msaa" => Antialias::Msaa,
                "ssaa" => Antialias::Ssaa,
                _ => return Err(bad("antialias", a)),
            };
        }
        if let Some(p) = &self.post {
            s.post = PostProcess::parse(p).ok_or_else(|| bad("post", p))?;
        }
        if let Some(f) = &self.filter {
            s.filter = TextureFilter::parse(f).ok_or_else(|| bad("filter", f))?;
        }
        if let Some(f) = &self.shader {
            s.shader = Shader::parse(f).ok_or_else(|| bad("shader", f))?;
        }
        if let Some(f) = &self.frequency {
            s.frequency = parse_frequency(f).ok_or_else(|| bad("frequency", f))?;
        }
        if let Some(c) = &self.color {
            s.color = match c.as_str() {
                "managed" | "srgb" => ColorMode::Managed,
                "course" | "none" => ColorMode::Course,
                _ => return Err(bad("color", c)),
            };
        }
        if let Some(m) = &self.surface {
            s.surface.method = SurfaceMethod::parse(m).ok_or_else(|| bad("surface", m))?;
        }
        if let Some(e) = self.max_edge_px {
            if !(e > 0.0 && e.is_finite()) {
                return Err(bad("max_edge_px", &e.to_string()));
            }
            s.surface.tessellation.max_edge_px = e;
        }
        Ok(())
    }
}

/// `flat`, `gouraud` or `phong`.
///
/// ```
/// use nyquist_render::scene_file::parse_frequency;
/// assert!(parse_frequency("gouraud").is_some() && parse_frequency("x").is_none());
/// ```
pub fn parse_frequency(name: &str) -> Option<ShadingFrequency> {
    Some(match name.to_ascii_lowercase().as_str() {
        "flat" => ShadingFrequency::Flat,
        "gouraud" => ShadingFrequency::Gouraud,
        "phong" => ShadingFrequency::Phong,
        _ => return None,
    })
}

/// A parsed scene file: the scene and its `[render]` table.
#[derive(Debug)]
pub struct SceneFile {
    /// The scene.
    pub scene: Scene,
    /// The `[render]` table.
    pub render: RenderSpec,
    /// Whether the file asks for no color management (textures are then loaded as is).
    pub course_color: bool,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Load a TOML scene file.
pub fn load(path: &Path) -> Result<SceneFile, RenderError> {
    let text = std::fs::read_to_string(path).map_err(|source| RenderError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text, path)
}

/// Parse TOML scene `text` as if read from `path` (relative paths resolve against its folder).
pub fn parse(text: &str, path: &Path) -> Result<SceneFile, RenderError> {
    let err = |line: Option<usize>, message: String| RenderError::Parse {
        path: path.to_owned(),
        line,
        message,
    };
    let file: File = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        err(line, e.message().to_owned())
    })?;
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let resolve = |p: &str| -> PathBuf {
        crate::obj::resolve_case_insensitive(&dir, p).unwrap_or_else(|| dir.join(p))
    };
    let course_color = matches!(file.render.color.as_deref(), Some("course" | "none"));
    let space = if course_color {
        ColorSpace::Linear
    } else {
        ColorSpace::Srgb
    };
    let c = &file.camera;
    let camera = Camera::look_at(
        Vec3::from_array(c.eye),
        Vec3::from_array(c.target.unwrap_or([0.0; 3])),
        Vec3::from_array(c.up.unwrap_or([0.0, 1.0, 0.0])),
    )
    .with_frustum(
        c.fov.unwrap_or(45.0).to_radians(),
        c.near.unwrap_or(0.1),
        c.far.unwrap_or(1000.0),
    );
    let mut scene = Scene::new(camera);
    if let Some(b) = file.render.background {
        scene.background = Vec3::from_array(b);
    }
    if let Some(e) = &file.environment {
        let full = resolve(e);
        let img = nyquist_texture::Image2D::load(&full, space).map_err(|source| {
            RenderError::Texture {
                path: full,
                referenced_by: path.to_owned(),
                source: Box::new(source),
            }
        })?;
        scene.environment = Some(Arc::new(nyquist_texture::LatLongMap::new(img)));
    }
    for (i, l) in file.light.iter().enumerate() {
        let need = |v: Option<[f32; 3]>, what: &str| {
            v.map(Vec3::from_array)
                .ok_or_else(|| err(None, format!("light {i} ({}) needs a {what}", l.kind)))
        };
        let light = match l.kind.as_str() {
            "point" => Light::point(need(l.position, "position")?, l.intensity.vec()),
            "directional" => Light::directional(need(l.direction, "direction")?, l.intensity.vec()),
            "ambient" => Light::ambient(l.intensity.vec()),
            k => return Err(err(None, format!("light {i}: unknown type '{k}'"))),
        }
        .map_err(|e| err(None, format!("light {i}: {e}")))?;
        scene.lights.push(light);
    }
    let tex = |p: &str, linear: bool| -> Result<Arc<Texture2D>, RenderError> {
        let full = resolve(p);
        let s = if linear { ColorSpace::Linear } else { space };
        Texture2D::load(&full, s)
            .map(Arc::new)
            .map_err(|source| RenderError::Texture {
                path: full,
                referenced_by: path.to_owned(),
                source: Box::new(source),
            })
    };
    for m in &file.material {
        let mut mat = Material::diffuse(&m.name, m.kd.map_or(Vec3::splat(0.8), Triple::vec));
        mat.ks = m.ks.map_or(mat.ks, Triple::vec);
        mat.ka = m.ka.map_or(mat.ka, Triple::vec);
        mat.shininess = m.shininess.unwrap_or(mat.shininess);
        for (what, v) in [("kd", mat.kd), ("ks", mat.ks), ("ka", mat.ka)] {
            if !v.is_finite() || v.min_element() < 0.0 {
                return Err(err(
                    None,
                    format!("material '{}': {what} must be finite and >= 0", m.name),
                ));
            }
        }
        if let Some(t) = &m.kd_texture {
            mat.kd_texture = Some(tex(t, false)?);
        }
        if let Some(ch) = &m.checker {
            let a = Vec3::from_array(ch.a.unwrap_or([0.8; 3]));
            let b = Vec3::from_array(ch.b.unwrap_or([0.1; 3]));
            mat.kd_texture = Some(Arc::new(checker(
                ch.size.unwrap_or(64),
                ch.cells.unwrap_or(8),
                a,
                b,
            )?));
        }
        if let Some(t) = &m.ks_texture {
            mat.ks_texture = Some(tex(t, false)?);
        }
        if let Some(t) = &m.normal_texture {
            mat.normal_texture = Some(tex(t, true)?);
        }
        if let Some(h) = &m.height {
            let full = resolve(h);
            let source = if course_color {
                HeightSource::CourseRgbLength
            } else {
                HeightSource::Luminance
            };
            let hm = HeightMap::load(&full, source).map_err(|source| RenderError::Texture {
                path: full,
                referenced_by: path.to_owned(),
                source: Box::new(source),
            })?;
            mat.height = Some(Arc::new(hm));
        }
        mat.bump = BumpParams {
            kh: m.kh.unwrap_or(0.2),
            kn: m.kn.unwrap_or(0.1),
            scale: m.height_scale.unwrap_or(BumpParams::default().scale),
        };
        if let Some(c) = &m.normal_convention {
            mat.normal_convention = match c.to_ascii_lowercase().as_str() {
                "opengl" | "gl" => nyquist_texture::surface::NormalMapConvention::OpenGl,
                "directx" | "dx" => nyquist_texture::surface::NormalMapConvention::DirectX,
                _ => {
                    return Err(err(
                        None,
                        format!(
                            "material '{}': normal_convention = '{c}' is not opengl or directx",
                            m.name
                        ),
                    ));
                }
            };
        }
        scene.materials.push(mat);
    }
    if file.object.is_empty() {
        return Err(err(None, "the scene has no [[object]]".into()));
    }
    for (i, o) in file.object.iter().enumerate() {
        let material = match &o.material {
            Some(name) => Some(
                scene
                    .materials
                    .iter()
                    .position(|m| &m.name == name)
                    .ok_or_else(|| err(None, format!("object {i}: no material named '{name}'")))?,
            ),
            None => None,
        };
        let s = o.scale.map_or(Vec3::ONE, Triple::vec);
        let r = o.rotate.map_or(Vec3::ZERO, |r| {
            Vec3::from_array(r) * (std::f32::consts::PI / 180.0)
        });
        let t = Vec3::from_array(o.translate.unwrap_or([0.0; 3]));
        let transform = affine3::compose(&[
            affine3::translation(t),
            affine3::rotation_x(r.x),
            affine3::rotation_y(r.y),
            affine3::rotation_z(r.z),
            affine3::scale(s),
        ]);
        let mesh_err = |e: nyquist_geometry::MeshError| err(None, format!("object {i}: {e}"));
        match (&o.obj, &o.primitive) {
            (Some(p), None) => {
                let crease_angle = o.crease_angle.unwrap_or(ObjOptions::default().crease_angle);
                if !(0.0..=180.0).contains(&crease_angle) {
                    return Err(err(
                        None,
                        format!(
                            "object {i}: crease_angle = {crease_angle} is not a number of degrees in [0, 180]"
                        ),
                    ));
                }
                let model = load_obj_with(&resolve(p), space, ObjOptions { crease_angle })?;
                let base = scene.materials.len();
                scene.materials.extend(model.materials);
                for (mesh, m) in model.meshes {
                    scene.add_object(Arc::new(mesh), transform, material.unwrap_or(base + m));
                }
            }
            (None, Some(kind)) => {
                let mesh = match kind.as_str() {
                    "plane" => ground_plane(1.0, o.uv_scale.unwrap_or(1.0))?,
                    "cube" => Mesh::cube(),
                    "sphere" => Mesh::uv_sphere(64, 32).map_err(mesh_err)?,
                    "torus" => Mesh::torus(64, 32, 1.0, 0.35).map_err(mesh_err)?,
                    k => return Err(err(None, format!("object {i}: unknown primitive '{k}'"))),
                };
                let m = material.ok_or_else(|| {
                    err(None, format!("object {i}: a primitive needs a material"))
                })?;
                scene.add_object(Arc::new(mesh), transform, m);
            }
            _ => {
                return Err(err(
                    None,
                    format!("object {i}: give exactly one of obj or primitive"),
                ));
            }
        }
    }
    Ok(SceneFile {
        scene,
        render: file.render,
        course_color,
    })
}
