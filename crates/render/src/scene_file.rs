//! The TOML scene format of `nyquist render SCENE.toml`.
//!
//! Paths are relative to the scene file. Every table and key is optional except `[camera]`'s
//! `eye` and at least one `[[object]]`; unknown keys are errors (a typo never passes silently).
//!
//! ```toml
//! environment = "sky.hdr"     # optional latitude-longitude map (row 0 = +y): the background
//!                              # where nothing is drawn, and what reflective materials reflect
//! # or, as a table (exactly one key):
//! # [environment]
//! # latlong = "sky.hdr"                      # the same as the plain string
//! # cube = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"] # +X -X +Y -Y +Z -Z faces
//! # cube_strip = "cubemap.png" # six faces in one image: a 1:6 or 6:1 strip in that order, or
//! #                            # a 4:3 / 3:4 cross (crate::environment)
//!
//! [camera]
//! eye = [0.0, 1.5, 5.0]
//! target = [0.0, 0.5, 0.0]     # default: the origin
//! up = [0.0, 1.0, 0.0]         # default: +y
//! fov = 45.0                   # vertical, degrees (perspective only)
//! near = 0.1
//! far = 500.0
//! projection = "perspective"   # or "orthographic": parallel rays along the gaze
//! # height = 4.0               # orthographic only: the view's height in world units (default:
//!                              # what a 45-degree perspective sees at the target's distance)
//!
//! [render]                     # defaults for the CLI's flags (flags win)
//! width = 640
//! height = 480
//! samples = 4                  # 1, 2, 4, 8, 16
//! antialias = "msaa"           # or "ssaa"
//! post = "fxaa"                # post-process AA on the linear image: none, fxaa, fxaa-10 .. fxaa-39
//! filter = "trilinear"         # nearest, bilinear, bicubic, nearest-mipmap-nearest,
//!                              # linear-mipmap-nearest, nearest-mipmap-linear, trilinear,
//!                              # ripmap, sat, aniso, ewa
//! # max_aniso = 8              # with filter = "aniso": its most probes, 1 to 16 (default 16)
//! shader = "phong"             # unlit, normal, phong, bump, displacement
//! frequency = "phong"          # flat, gouraud, phong
//! lighting = "two-sided"       # or "one-sided": a drawn back face lit with its normals as they
//!                              # are, not turned towards the viewer
//! color = "managed"            # or "course" (no color management)
//! surface = "general"          # or "course": bump/displacement formulas (crate::surface)
//! max_edge_px = 4.0            # general displacement: longest edge on screen after tessellation
//! background = [0.1, 0.1, 0.12]
//! cull = "none"                # or "back", "front" (counter-clockwise faces are front faces)
//! visibility = "zbuffer"      # or "painter": sorted back to front, no depth test
//! transparency = "sorted"      # or "exact": transparent surfaces blended per triangle in
//!                              # back-to-front order, or per sample by depth (A-buffer)
//! sample_format = "float"      # or "unorm8": samples stored in 8 bits, as an RGBA8 target
//! probe_size = 128             # face size of the cube-map probe a reflective object renders
//!                              # when there is no environment (1 to 4096 pixels)
//! kernel = "auto"              # or "general": the fragment kernel the plan picks, or the
//!                              # general one whatever the scene (same formula, slower)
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
//! emission = 0.0               # emitted radiance added to the lit colour, a number or [r, g, b]
//! opacity = 1.0                # 0 to 1; below 1 the surface is transparent (times kd_texture's alpha)
//! reflect = 0.0                # mirror coefficient: adds reflect * env(R), R the reflected view
//!                              # vector (the environment, or a probe), a number or [r, g, b]
//! # ior = 1.5                  # glass: Schlick-Fresnel reflection plus refraction (one interface)
//! # transmit = 1.0             # glass: what the refracted environment is multiplied by
//! checker = { size = 64, cells = 8, a = [0.8, 0.8, 0.8], b = [0.1, 0.1, 0.1] } # procedural kd texture
//! # kd_texture = "wood.png"; ka_texture; ks_texture; normal_texture; height = "hmap.png"; kh = 0.2; kn = 0.1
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
use crate::environment::{self, EnvironmentMap};
use crate::error::RenderError;
use crate::input::Loader;
use crate::obj::{ObjOptions, load_obj_in};
use crate::scene::{BumpParams, Camera, Material, Scene};
use crate::settings::{
    Antialias, ColorMode, KernelChoice, Lighting, PostProcess, RenderSettings, SampleFormat,
    Shader, TextureFilter, Transparency, Visibility,
};
use crate::surface::SurfaceMethod;
use nyquist_geometry::Mesh;
use nyquist_math::affine3;
use nyquist_math::glam::Vec3;
use nyquist_raster::CullMode;
use nyquist_shade::{Light, ShadingFrequency};
use nyquist_texture::{ColorSpace, HeightSource, Texture2D};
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
    /// The environment: a latitude-longitude image file, or a table naming a cube map.
    environment: Option<EnvironmentSpec>,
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

/// `environment = "sky.hdr"` or an `[environment]` table.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum EnvironmentSpec {
    LatLong(String),
    Table(EnvironmentTable),
}

/// The `[environment]` table: exactly one of its keys.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EnvironmentTable {
    latlong: Option<String>,
    cube: Option<Vec<String>>,
    cube_strip: Option<String>,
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
    projection: Option<String>,
    height: Option<f32>,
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
    max_aniso: Option<u32>,
    shader: Option<String>,
    frequency: Option<String>,
    lighting: Option<String>,
    color: Option<String>,
    background: Option<[f32; 3]>,
    surface: Option<String>,
    max_edge_px: Option<f32>,
    cull: Option<String>,
    visibility: Option<String>,
    transparency: Option<String>,
    sample_format: Option<String>,
    probe_size: Option<u32>,
    kernel: Option<String>,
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
    emission: Option<Triple>,
    opacity: Option<f32>,
    reflect: Option<Triple>,
    ior: Option<f32>,
    transmit: Option<Triple>,
    kd_texture: Option<String>,
    ka_texture: Option<String>,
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
    /// Apply the table's values to `s`; an unknown name or a value out of range is an error
    /// naming `path` (and the line of `[render]` when `path` can be read).
    pub fn apply(&self, s: &mut RenderSettings, path: &Path) -> Result<(), RenderError> {
        let line = std::fs::read(path)
            .ok()
            .and_then(|b| header_line(&String::from_utf8_lossy(&b), "render"));
        let invalid = |message: String| RenderError::Parse {
            path: path.to_owned(),
            line,
            message: format!("[render] {message}"),
        };
        let bad = |what: &str, v: &str| invalid(format!("{what} = '{v}' is not known"));
        let max = nyquist_raster::MAX_TARGET_SIZE;
        for (what, v) in [("width", self.width), ("height", self.height)] {
            if v.is_some_and(|v| v == 0 || v > max) {
                return Err(invalid(format!(
                    "{what} = {}: expected 1 to {max} pixels",
                    v.unwrap_or_default()
                )));
            }
        }
        if let Some(w) = self.width {
            s.width = w;
        }
        if let Some(h) = self.height {
            s.height = h;
        }
        if let Some(n) = self.samples {
            *s = s
                .with_samples(n)
                .map_err(|e| invalid(format!("samples = {n}: {e}")))?;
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
            s.filter = TextureFilter::parse(f).ok_or_else(|| {
                invalid(format!(
                    "filter = '{f}' is not known: expected {}",
                    TextureFilter::NAMES
                ))
            })?;
        }
        if let Some(n) = self.max_aniso {
            s.filter = s
                .filter
                .with_max_anisotropy(n)
                .map_err(|e| invalid(format!("max_aniso = {n}: {e}")))?;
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
        if let Some(c) = &self.cull {
            s.cull = match c.as_str() {
                "none" => CullMode::None,
                "back" => CullMode::Back,
                "front" => CullMode::Front,
                _ => return Err(bad("cull", c)),
            };
        }
        if let Some(l) = &self.lighting {
            s.lighting = Lighting::parse(l).ok_or_else(|| bad("lighting", l))?;
        }
        if let Some(v) = &self.visibility {
            s.visibility = Visibility::parse(v).ok_or_else(|| bad("visibility", v))?;
        }
        if let Some(t) = &self.transparency {
            s.transparency = Transparency::parse(t).ok_or_else(|| bad("transparency", t))?;
        }
        if let Some(f) = &self.sample_format {
            s.sample_format = SampleFormat::parse(f).ok_or_else(|| bad("sample_format", f))?;
        }
        if let Some(k) = &self.kernel {
            s.kernel = KernelChoice::parse(k).ok_or_else(|| bad("kernel", k))?;
        }
        if let Some(n) = self.probe_size {
            if !(1..=4096).contains(&n) {
                return Err(invalid(format!(
                    "probe_size = {n}: expected 1 to 4096 pixels"
                )));
            }
            s.probe_size = n;
        }
        if let Some(e) = self.max_edge_px {
            if !(e > 0.0 && e.is_finite()) {
                return Err(invalid(format!(
                    "max_edge_px = {e}: expected a positive number of pixels"
                )));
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
    /// The warnings of the models it loads ([`crate::obj::Model::warnings`]).
    pub warnings: Vec<crate::warning::Warning>,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The dotted key assigned on 1-based `line` of `text` (`camera.eye`), its table being the
/// last header above it.
fn key_at(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let (key, _) = lines.get(line.checked_sub(1)?)?.split_once('=')?;
    let key = key.trim();
    let table = lines[..line - 1]
        .iter()
        .rev()
        .find(|l| l.trim_start().starts_with('['))
        .map(|l| l.trim().trim_matches(['[', ']']).trim());
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_owned(),
    })
}

/// The 1-based line of the first `[name]` or `[[name]]` header in `text`.
fn header_line(text: &str, name: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let t = l
                .trim()
                .trim_start_matches('[')
                .trim_end_matches(']')
                .trim();
            l.trim_start().starts_with('[') && t == name
        })
        .map(|i| i + 1)
}

/// The 1-based line of the `n`th (from 0) `[[name]]` header in `text`.
fn nth_header_line(text: &str, name: &str, n: usize) -> Option<usize> {
    let header = format!("[[{name}]]");
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim().replace(' ', "") == header)
        .nth(n)
        .map(|(i, _)| i + 1)
}

/// `values` are all finite, or an error `what must be finite`.
fn finite(values: &[f32], what: &str) -> Result<(), String> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(format!("{what} must be finite, not {values:?}"))
    }
}

/// `values` are finite coordinates of at most [`crate::obj::MAX_COORDINATE`] in magnitude.
fn coordinates(values: &[f32], what: &str) -> Result<(), String> {
    finite(values, what)?;
    let max = crate::obj::MAX_COORDINATE;
    if values.iter().any(|x| x.abs() > max) {
        return Err(format!(
            "{what} = {values:?} is too large (at most {max:e} in magnitude)"
        ));
    }
    Ok(())
}

/// Load a TOML scene file.
pub fn load(path: &Path) -> Result<SceneFile, RenderError> {
    load_in(path, &Loader::default())
}

/// [`load`] through `loader`: the scene file and every model and image it names read by
/// `loader` (byte-order mark dropped, lines UTF-8, images within its memory budget).
pub fn load_in(path: &Path, loader: &Loader) -> Result<SceneFile, RenderError> {
    let text = loader.read_text(path)?;
    parse_in(&text, path, loader)
}

/// Parse TOML scene `text` as if read from `path` (relative paths resolve against its folder).
pub fn parse(text: &str, path: &Path) -> Result<SceneFile, RenderError> {
    parse_in(text, path, &Loader::default())
}

/// [`parse`], loading what the scene names through `loader`.
pub fn parse_in(text: &str, path: &Path, loader: &Loader) -> Result<SceneFile, RenderError> {
    let err = |line: Option<usize>, message: String| RenderError::Parse {
        path: path.to_owned(),
        line,
        message,
    };
    let file: File = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of(text, s.start));
        let message = e.message().trim_end().replace('\n', "; ");
        match line.and_then(|l| key_at(text, l)) {
            Some(key) => err(line, format!("{key}: {message}")),
            None => err(line, message),
        }
    })?;
    let at = |table: &str| header_line(text, table);
    let nth = |table: &str, i: usize| nth_header_line(text, table, i);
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
    let camera_err = |m: String| err(at("camera"), format!("[camera] {m}"));
    for (what, v) in [("eye", Some(c.eye)), ("target", c.target), ("up", c.up)] {
        if let Some(v) = v {
            coordinates(&v, what).map_err(camera_err)?;
        }
    }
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
    let camera = match (c.projection.as_deref(), c.height, c.fov) {
        (None | Some("perspective"), None, _) => camera,
        (None | Some("perspective"), Some(_), _) => {
            return Err(camera_err(
                "height applies to projection = \"orthographic\" only".into(),
            ));
        }
        (Some("orthographic"), _, Some(_)) => {
            return Err(camera_err(
                "fov applies to a perspective camera: give an orthographic one a height".into(),
            ));
        }
        (Some("orthographic"), height, None) => {
            let distance = (camera.target - camera.eye).length();
            camera.orthographic(height.unwrap_or(2.0 * distance * (camera.fovy * 0.5).tan()))
        }
        (Some(p), _, _) => {
            return Err(camera_err(format!(
                "projection = '{p}' is not perspective or orthographic"
            )));
        }
    };
    camera
        .view()
        .and_then(|_| camera.projection(1.0, false))
        .map_err(|e| camera_err(e.to_string().trim_start_matches("camera: ").to_owned()))?;
    let mut scene = Scene::new(camera);
    if let Some(b) = file.render.background {
        if !b.iter().all(|x| x.is_finite() && *x >= 0.0) {
            return Err(err(
                at("render"),
                format!("[render] background = {b:?}: must be finite and >= 0"),
            ));
        }
        scene.background = Vec3::from_array(b);
    }
    if let Some(e) = &file.environment {
        let line = at("environment").or_else(|| {
            text.lines()
                .position(|l| l.trim_start().starts_with("environment"))
                .map(|i| i + 1)
        });
        let env_err = |m: String| err(line, format!("environment: {m}"));
        let image = |p: &str| {
            let full = resolve(p);
            loader
                .image(&full, space)
                .map_err(|source| RenderError::Texture {
                    path: full,
                    referenced_by: path.to_owned(),
                    source: Box::new(source),
                })
        };
        let table = match e {
            EnvironmentSpec::LatLong(p) => EnvironmentTable {
                latlong: Some(p.clone()),
                cube: None,
                cube_strip: None,
            },
            EnvironmentSpec::Table(t) => EnvironmentTable {
                latlong: t.latlong.clone(),
                cube: t.cube.clone(),
                cube_strip: t.cube_strip.clone(),
            },
        };
        scene.environment = Some(match (&table.latlong, &table.cube, &table.cube_strip) {
            (Some(p), None, None) => {
                EnvironmentMap::LatLong(Arc::new(nyquist_texture::LatLongMap::new(image(p)?)))
            }
            (None, Some(faces), None) => {
                let names: [&str; 6] = faces
                    .iter()
                    .map(String::as_str)
                    .collect::<Vec<_>>()
                    .try_into()
                    .map_err(|_| {
                        env_err(format!(
                            "cube names {} files: expected six faces, +X, -X, +Y, -Y, +Z, -Z",
                            faces.len()
                        ))
                    })?;
                let mut images = Vec::with_capacity(6);
                for name in names {
                    images.push(image(name)?);
                }
                let images: [nyquist_texture::Image2D; 6] =
                    images.try_into().map_err(|_| env_err("six faces".into()))?;
                EnvironmentMap::Cube(Arc::new(
                    environment::cube_from_faces(images, &names).map_err(env_err)?,
                ))
            }
            (None, None, Some(p)) => EnvironmentMap::Cube(Arc::new(
                environment::cube_from_image(&image(p)?)
                    .map_err(|m| env_err(format!("cube_strip '{p}': {m}")))?,
            )),
            _ => {
                return Err(env_err(
                    "give exactly one of latlong = \"FILE\", cube = [six FILEs] or \
                     cube_strip = \"FILE\""
                        .into(),
                ));
            }
        });
    }
    for (i, l) in file.light.iter().enumerate() {
        let line = nth("light", i);
        let need = |v: Option<[f32; 3]>, what: &str| {
            v.map(Vec3::from_array)
                .ok_or_else(|| err(line, format!("light {i} ({}) needs a {what}", l.kind)))
        };
        for (what, v) in [("position", l.position), ("direction", l.direction)] {
            coordinates(&v.unwrap_or_default(), what)
                .map_err(|m| err(line, format!("light {i}: {m}")))?;
        }
        let light = match l.kind.as_str() {
            "point" => Light::point(need(l.position, "position")?, l.intensity.vec()),
            "directional" => Light::directional(need(l.direction, "direction")?, l.intensity.vec()),
            "ambient" => Light::ambient(l.intensity.vec()),
            k => return Err(err(line, format!("light {i}: unknown type '{k}'"))),
        }
        .map_err(|e| err(line, format!("light {i}: {e}")))?;
        scene.lights.push(light);
    }
    let tex = |p: &str, linear: bool| -> Result<Arc<Texture2D>, RenderError> {
        let full = resolve(p);
        let s = if linear { ColorSpace::Linear } else { space };
        loader
            .texture(&full, s)
            .map(Arc::new)
            .map_err(|source| RenderError::Texture {
                path: full,
                referenced_by: path.to_owned(),
                source: Box::new(source),
            })
    };
    for (i, m) in file.material.iter().enumerate() {
        let line = nth("material", i);
        let mat_err = |message: String| err(line, format!("material '{}': {message}", m.name));
        let mut mat = Material::diffuse(&m.name, m.kd.map_or(Vec3::splat(0.8), Triple::vec));
        mat.ks = m.ks.map_or(mat.ks, Triple::vec);
        mat.ka = m.ka.map_or(mat.ka, Triple::vec);
        mat.shininess = m.shininess.unwrap_or(mat.shininess);
        mat.emission = m.emission.map_or(mat.emission, Triple::vec);
        mat.reflect = m.reflect.map_or(mat.reflect, Triple::vec);
        let transmit = m.transmit.map_or(Vec3::ONE, Triple::vec);
        match (m.ior, m.transmit) {
            (Some(ior), _) => {
                if !(ior.is_finite() && ior > 0.0) {
                    return Err(mat_err(format!("ior = {ior} must be finite and > 0")));
                }
                mat.glass = Some(crate::scene::Glass { ior, transmit });
            }
            (None, Some(_)) => {
                return Err(mat_err(
                    "transmit applies to glass: give the material an ior".into(),
                ));
            }
            (None, None) => {}
        }
        for (what, v) in [
            ("kd", mat.kd),
            ("ks", mat.ks),
            ("ka", mat.ka),
            ("emission", mat.emission),
            ("reflect", mat.reflect),
            ("transmit", transmit),
        ] {
            if !v.is_finite() || v.min_element() < 0.0 {
                return Err(mat_err(format!("{what} must be finite and >= 0")));
            }
        }
        if let Some(a) = m.opacity {
            if !(0.0..=1.0).contains(&a) {
                return Err(mat_err(format!("opacity = {a} must be from 0 to 1")));
            }
            mat.opacity = a;
        }
        if !(mat.shininess.is_finite() && mat.shininess >= 0.0) {
            return Err(mat_err(format!(
                "shininess = {} must be finite and >= 0",
                mat.shininess
            )));
        }
        for (what, v) in [("kh", m.kh), ("kn", m.kn), ("height_scale", m.height_scale)] {
            finite(&[v.unwrap_or(0.0)], what).map_err(mat_err)?;
        }
        if let Some(t) = &m.kd_texture {
            mat.kd_texture = Some(tex(t, false)?);
        }
        if let Some(t) = &m.ka_texture {
            // The same file as kd_texture shares the same texture (and its pyramid).
            mat.ka_texture = match (&m.kd_texture, &mat.kd_texture) {
                (Some(kd), Some(shared)) if kd == t => Some(Arc::clone(shared)),
                _ => Some(tex(t, false)?),
            };
        }
        if let Some(ch) = &m.checker {
            let a = ch.a.unwrap_or([0.8; 3]);
            let b = ch.b.unwrap_or([0.1; 3]);
            finite(&[a, b].concat(), "checker colours").map_err(mat_err)?;
            let size = ch.size.unwrap_or(64);
            let max = crate::limits::MAX_TEXTURE_SIDE;
            if size == 0 || size > max {
                return Err(mat_err(format!(
                    "checker size = {size}: expected 1 to {max} texels"
                )));
            }
            crate::limits::check_bytes(
                &format!("checker texture {size}x{size}"),
                nyquist_texture::image2d::load_cost(size, size, 4),
                loader.max_bytes,
            )
            .map_err(|e| mat_err(e.to_string()))?;
            mat.kd_texture = Some(Arc::new(checker(
                size,
                ch.cells.unwrap_or(8),
                Vec3::from_array(a),
                Vec3::from_array(b),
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
            let hm = loader
                .height_map(&full, source)
                .map_err(|source| RenderError::Texture {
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
                    return Err(mat_err(format!(
                        "normal_convention = '{c}' is not opengl or directx"
                    )));
                }
            };
        }
        scene.materials.push(mat);
    }
    if file.object.is_empty() {
        return Err(err(None, "the scene has no [[object]]".into()));
    }
    let mut warnings = Vec::new();
    for (i, o) in file.object.iter().enumerate() {
        let line = nth("object", i);
        let err = |_: Option<usize>, message: String| err(line, message);
        for (what, v) in [
            ("scale", o.scale.map(|t| t.vec().to_array())),
            ("rotate", o.rotate),
            ("translate", o.translate),
        ] {
            coordinates(&v.unwrap_or_default(), what)
                .map_err(|m| err(None, format!("object {i}: {m}")))?;
        }
        finite(&[o.uv_scale.unwrap_or(1.0)], "uv_scale")
            .map_err(|m| err(None, format!("object {i}: {m}")))?;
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
                let model = load_obj_in(&resolve(p), space, loader, ObjOptions { crease_angle })?;
                let base = scene.materials.len();
                warnings.extend(model.warnings);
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
        warnings,
    })
}
