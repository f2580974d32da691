//! Environment maps: what a scene sees at infinity, as a background and in reflections.
//!
//! In: a [`EnvironmentMap`] (a latitude-longitude map or a cube map: six face images, or one
//! strip or cross image) and the reflective materials of a scene ([`Material::reflect`],
//! [`Material::glass`]). Out: the background where no triangle is drawn, and per fragment of a
//! reflective material the environment along the reflected (and refracted) view vector.
//!
//! **Reflection.** With `I` the unit vector from the eye (the camera's
//! [`crate::Camera::shading_eye`], so an orthographic camera's view direction is its gaze) to
//! the shaded point and `N` the unit shading normal, `R = I - 2 (N . I) N`. The lookup is
//! filtered: `R` is also computed at window `(x + 1, y)` and `(x, y + 1)` from the triangle's
//! interpolated position and normal (the attribute planes extended one pixel), and the
//! differences are `dR/dx`, `dR/dy`, the footprint the map's trilinear filter reads
//! ([`nyquist_texture::CubeMap::sample`], seamless across faces, or
//! [`nyquist_texture::LatLongMap::sample`]). A mirror adds `reflect * env(R)` to the local
//! lighting; glass adds `F env(R) + (1 - F) transmit env(T)` ([`crate::Glass`]).
//!
//! **Probes.** A reflective object in a scene without an environment (a closed room, the
//! Cornell box) reflects a dynamic environment probe: a cube map of the scene rendered by the
//! same renderer from the centre of the object's bounding box, six 90-degree views of
//! [`crate::RenderSettings::probe_size`] pixels, with the object itself left out. Probes are
//! one bounce: in them, other reflective objects show their local lighting only. A scene
//! without reflective materials renders no probe and pays nothing.
//!
//! **Cube images.** Faces follow the `ARB_texture_cube_map` table ([`nyquist_texture::cube`]):
//! layer order +X, -X, +Y, -Y, +Z, -Z, each face's row 0 at t = 0, as face images made for
//! OpenGL and Direct3D are stored. One image may hold all six: a vertical strip (1:6, faces
//! top to bottom in layer order), a horizontal strip (6:1, left to right), a horizontal cross
//! (4:3: +Y above, then -X, +Z, +X, -Z, then -Y below) or a vertical cross (3:4: the same,
//! with -Z below -Y turned by 180 degrees).

use crate::error::RenderError;
use crate::scene::{Camera, Material, Scene};
use crate::settings::{RenderSettings, Shader};
use nyquist_math::glam::{Vec3, Vec4};
use nyquist_shade::ShadingFrequency;
use nyquist_texture::cube::CubeFace;
use nyquist_texture::{CubeMap, Image2D, LatLongMap, LodControl, TexelFormat};
use std::sync::Arc;

/// A scene's environment: a latitude-longitude map or a cube map.
#[derive(Clone, Debug)]
pub enum EnvironmentMap {
    /// An equirectangular map (row 0 = +Y, the centre column looks down -Z).
    LatLong(Arc<LatLongMap>),
    /// A cube map, sampled seamlessly across its faces.
    Cube(Arc<CubeMap>),
}

impl EnvironmentMap {
    /// The environment along `dir`, trilinear with the footprint of `ddx`, `ddy` (the change
    /// of `dir` per pixel; zeros for a point sample). Linear RGB.
    ///
    /// ```
    /// use nyquist_render::EnvironmentMap;
    /// use nyquist_render::glam::{Vec3, Vec4};
    /// use nyquist_texture::{CubeMap, TexelFormat};
    /// use std::sync::Arc;
    /// let cube = CubeMap::from_fn(8, TexelFormat::Rgba32F, |d| Vec4::new(d.x.max(0.0), 0.0, 0.0, 1.0)).unwrap();
    /// let env = EnvironmentMap::Cube(Arc::new(cube));
    /// assert!(env.sample(Vec3::X, Vec3::ZERO, Vec3::ZERO).x > 0.9);
    /// assert!(env.sample(-Vec3::X, Vec3::ZERO, Vec3::ZERO).x < 1e-6);
    /// ```
    pub fn sample(&self, dir: Vec3, ddx: Vec3, ddy: Vec3) -> Vec3 {
        let lod = LodControl::default();
        match self {
            Self::LatLong(m) => m.sample(dir, ddx, ddy, &lod),
            Self::Cube(c) => c.sample(dir, ddx, ddy, &lod),
        }
        .truncate()
    }

    /// [`EnvironmentMap::sample`] for eight directions in lanes (`dir[axis][k]`), equal to it
    /// lane by lane, to the bit: a latitude-longitude map filters the eight at once
    /// ([`LatLongMap::sample8_rgb`]), a cube map one at a time.
    #[inline]
    pub fn sample8(&self, dir: &[[f32; 8]; 3], ddx: Vec3, ddy: Vec3) -> [Vec3; 8] {
        let lod = LodControl::default();
        let at = |k: usize| Vec3::new(dir[0][k], dir[1][k], dir[2][k]);
        match self {
            Self::LatLong(m) => {
                let c = m.sample8_rgb(dir, ddx, ddy, &lod);
                std::array::from_fn(|k| Vec3::new(c[0][k], c[1][k], c[2][k]))
            }
            Self::Cube(c) => std::array::from_fn(|k| c.sample(at(k), ddx, ddy, &lod).truncate()),
        }
    }

    /// Builds the mip pyramids the filtered lookups read, and a latitude-longitude map's
    /// decoded levels where [`Self::decodes`] (once; later calls do nothing).
    pub fn prepare(&self) {
        match self {
            Self::LatLong(m) => {
                if !m.texture().mips_built() {
                    m.texture().build_mips();
                }
                if self.decodes() {
                    m.texture().build_decoded();
                }
            }
            Self::Cube(c) => {
                for face in CubeFace::ALL {
                    let t = c.face(face);
                    if !t.mips_built() {
                        t.build_mips();
                    }
                }
            }
        }
    }

    /// Whether [`Self::prepare`] keeps the map's levels decoded to float texels
    /// ([`crate::plan::decodes`]): a latitude-longitude map small enough, whose eight-lane
    /// lookups read them. A cube map's lookups are one at a time, and keep none.
    pub fn decodes(&self) -> bool {
        match self {
            Self::LatLong(m) => crate::plan::decodes(
                m.texture(),
                "environment",
                &LatLongMap::sampler(&LodControl::default()),
            ),
            Self::Cube(_) => false,
        }
    }

    /// What it is, for `--explain`: "latitude-longitude 512x256" or "cube map 6 x 256x256".
    pub fn describe(&self) -> String {
        match self {
            Self::LatLong(m) => format!(
                "latitude-longitude {}x{}",
                m.texture().width(),
                m.texture().height()
            ),
            Self::Cube(c) => format!("cube map 6 x {0}x{0}", c.size()),
        }
    }

    /// Bytes of texel storage with the mip pyramids.
    pub fn bytes(&self) -> usize {
        use nyquist_texture::Prefilter;
        match self {
            Self::LatLong(m) => {
                let t = m.texture();
                t.image().byte_size()
                    + t.prefilter_bytes(Prefilter::MipPyramid)
                    + if self.decodes() {
                        t.decoded_bytes(true)
                    } else {
                        0
                    }
            }
            Self::Cube(c) => CubeFace::ALL
                .iter()
                .map(|&f| {
                    let t = c.face(f);
                    t.image().byte_size() + t.prefilter_bytes(Prefilter::MipPyramid)
                })
                .sum(),
        }
    }
}

/// The faces' names in layer order, for messages.
pub const FACE_NAMES: [&str; 6] = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"];

/// A cube map from six face images in layer order (+X, -X, +Y, -Y, +Z, -Z), or a message
/// naming the face (with `names[i]`, its file) that is not square or not of face 0's size.
///
/// ```
/// use nyquist_render::environment::cube_from_faces;
/// use nyquist_render::glam::Vec4;
/// use nyquist_texture::{Image2D, TexelFormat};
/// let face = |w, h| Image2D::from_fn(w, h, TexelFormat::Rgba32F, |_, _| Vec4::ONE).unwrap();
/// let names = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"];
/// assert!(cube_from_faces(std::array::from_fn(|_| face(4, 4)), &names).is_ok());
/// let mut faces: [Image2D; 6] = std::array::from_fn(|_| face(4, 4));
/// faces[2] = face(8, 8);
/// let e = cube_from_faces(faces, &names).unwrap_err();
/// assert_eq!(e, "cube face +Y 'py.png' is 8x8 but face +X 'px.png' is 4x4: the six faces must be of one size");
/// ```
pub fn cube_from_faces(faces: [Image2D; 6], names: &[&str; 6]) -> Result<CubeMap, String> {
    let size = faces[0].width();
    for (i, img) in faces.iter().enumerate() {
        let (w, h) = (img.width(), img.height());
        if w != h {
            return Err(format!(
                "cube face {} '{}' is {w}x{h}: cube faces must be square",
                FACE_NAMES[i], names[i]
            ));
        }
        if w != size {
            return Err(format!(
                "cube face {} '{}' is {w}x{h} but face +X '{}' is {size}x{size}: the six faces \
                 must be of one size",
                FACE_NAMES[i], names[i], names[0]
            ));
        }
    }
    CubeMap::new(faces).map_err(|e| e.to_string())
}

/// A face's cell in a single cube image: (column, row), and whether it is turned by 180
/// degrees.
type Cell = (u32, u32, bool);

/// Where each face lies in a single cube image, and the face size.
fn layout(width: u32, height: u32) -> Option<(u32, [Cell; 6])> {
    let cross = |minus_z: Cell| {
        [
            (2, 1, false),
            (0, 1, false),
            (1, 0, false),
            (1, 2, false),
            (1, 1, false),
            minus_z,
        ]
    };
    if width > 0 && height == width * 6 {
        Some((width, core::array::from_fn(|i| (0, i as u32, false))))
    } else if height > 0 && width == height * 6 {
        Some((height, core::array::from_fn(|i| (i as u32, 0, false))))
    } else if width.is_multiple_of(4) && width > 0 && width * 3 == height * 4 {
        Some((width / 4, cross((3, 1, false))))
    } else if width.is_multiple_of(3) && width > 0 && width * 4 == height * 3 {
        Some((width / 3, cross((1, 3, true))))
    } else {
        None
    }
}

/// A cube map from one image holding six square faces: a vertical (1:6) or horizontal (6:1)
/// strip in layer order, or a horizontal (4:3) or vertical (3:4) cross (see the module docs);
/// any other shape is an error message.
///
/// ```
/// use nyquist_render::environment::cube_from_image;
/// use nyquist_render::glam::Vec4;
/// use nyquist_texture::cube::CubeFace;
/// use nyquist_texture::{Image2D, TexelFormat};
/// // A vertical strip whose face i is filled with the value i.
/// let strip = Image2D::from_fn(2, 12, TexelFormat::Rgba32F, |_, y| Vec4::splat((y / 2) as f32)).unwrap();
/// let cube = cube_from_image(&strip).unwrap();
/// assert_eq!(cube.face(CubeFace::PosZ).image().fetch(1, 1).x, 4.0);
/// let bad = Image2D::from_fn(2, 10, TexelFormat::Rgba32F, |_, _| Vec4::ONE).unwrap();
/// assert!(cube_from_image(&bad).unwrap_err().contains("2x10"));
/// ```
pub fn cube_from_image(img: &Image2D) -> Result<CubeMap, String> {
    let (w, h) = (img.width(), img.height());
    let (n, cells) = layout(w, h).ok_or_else(|| {
        format!(
            "a cube image is {w}x{h}: expected six square faces as a vertical strip (1:6), a \
             horizontal strip (6:1), a horizontal cross (4:3) or a vertical cross (3:4)"
        )
    })?;
    let format = match img.format() {
        f @ (TexelFormat::Rgba8Srgb | TexelFormat::Rgba8Unorm | TexelFormat::Rgba32F) => f,
        _ => TexelFormat::Rgba16F,
    };
    let mut faces = Vec::with_capacity(6);
    for &(cx, cy, turned) in &cells {
        faces.push(
            Image2D::from_fn(n, n, format, |x, y| {
                let (x, y) = if turned {
                    (n - 1 - x, n - 1 - y)
                } else {
                    (x, y)
                };
                img.fetch(cx * n + x, cy * n + y)
            })
            .map_err(|e| e.to_string())?,
        );
    }
    let faces: [Image2D; 6] = faces.try_into().map_err(|_| "six faces".to_owned())?;
    CubeMap::new(faces).map_err(|e| e.to_string())
}

/// Whether fragments of `material` draw its reflection under `settings`: a reflective material
/// under a per-pixel lit shader (Blinn-Phong, bump, displacement at the Phong frequency; flat
/// and Gouraud shading have no per-pixel normal to reflect about).
pub fn reflection_drawn(material: &Material, settings: &RenderSettings) -> bool {
    material.reflects()
        && settings.frequency == ShadingFrequency::Phong
        && matches!(
            settings.shader,
            Shader::BlinnPhong | Shader::Bump | Shader::Displacement
        )
}

/// The objects of `scene` that get a probe under `settings`: those whose reflection is drawn,
/// when the scene has no environment.
pub fn probe_objects(scene: &Scene, settings: &RenderSettings) -> Vec<usize> {
    if scene.environment.is_some() {
        return Vec::new();
    }
    scene
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| {
            scene
                .materials
                .get(o.material)
                .is_some_and(|m| reflection_drawn(m, settings))
        })
        .map(|(i, _)| i)
        .collect()
}

/// The world-space bounding-box centre of object `i` (the origin for an empty mesh).
fn object_centre(scene: &Scene, i: usize) -> Vec3 {
    let o = &scene.objects[i];
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for &p in o.mesh.positions() {
        let w = o.transform.transform_point3(p.as_dvec3()).as_vec3();
        lo = lo.min(w);
        hi = hi.max(w);
    }
    if lo.x <= hi.x {
        (lo + hi) * 0.5
    } else {
        Vec3::ZERO
    }
}

/// The settings a probe of `settings` renders with: `probe_size` square, no jitter, no
/// post-process, linear output.
fn probe_settings(settings: &RenderSettings) -> RenderSettings {
    RenderSettings {
        width: settings.probe_size,
        height: settings.probe_size,
        jitter: [0.0, 0.0],
        post: crate::settings::PostProcess::None,
        depth_image: false,
        output: crate::settings::OutputFormat::Linear,
        ..*settings
    }
}

/// The probe of object `index`: the scene without it (and with every reflection turned off,
/// one bounce) rendered in six 90-degree views from its bounding-box centre.
///
/// Face `F`'s texel `(i, j)` looks along `F.direction(sc, tc)` with `sc`, `tc` the texel
/// centre in `[-1, 1]`. A camera looking along `F.direction(0, 0)` with up
/// `-d(direction)/d(tc)` sees that direction at window `(i, j)` mirrored left to right (the
/// cube-map table is left-handed, the camera right-handed), so each rendered row is reversed.
pub fn render_probe(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    settings: &RenderSettings,
    index: usize,
) -> Result<CubeMap, RenderError> {
    let mut probe_scene = scene.clone();
    probe_scene.objects.remove(index);
    probe_scene.environment = None;
    for m in &mut probe_scene.materials {
        m.reflect = Vec3::ZERO;
        m.glass = None;
    }
    let centre = object_centre(scene, index);
    let s = probe_settings(settings);
    let n = s.width;
    let mut faces = Vec::with_capacity(6);
    for face in CubeFace::ALL {
        let forward = face.direction(0.0, 0.0);
        let up = face.direction(0.0, 0.0) - face.direction(0.0, 1.0);
        probe_scene.camera = Camera::look_at(centre, centre + forward, up).with_frustum(
            std::f32::consts::FRAC_PI_2,
            scene.camera.near,
            scene.camera.far,
        );
        let frame = renderer.render(&probe_scene, &s)?;
        let img = Image2D::from_fn(n, n, TexelFormat::Rgba16F, |i, j| {
            let p = frame.pixels[(j * n + (n - 1 - i)) as usize];
            Vec4::new(p[0], p[1], p[2], 1.0)
        })
        .map_err(|e| RenderError::Scene(format!("probe of object {index}: {e}")))?;
        renderer.recycle(frame);
        faces.push(img);
    }
    let faces: [Image2D; 6] = faces
        .try_into()
        .map_err(|_| RenderError::Scene("a probe has six faces".into()))?;
    CubeMap::new(faces).map_err(|e| RenderError::Scene(format!("probe of object {index}: {e}")))
}

/// What reflective fragments read: the scene's environment, or per object its probe.
#[derive(Clone, Debug, Default)]
pub(crate) struct Reflections {
    /// The scene's environment.
    pub(crate) env: Option<EnvironmentMap>,
    /// Per object (index into [`Scene::objects`]), its probe, when it has one.
    pub(crate) probes: Vec<Option<EnvironmentMap>>,
}

/// What the reflective materials of `scene` reflect under `settings`: nothing for a scene
/// without them; else the scene's environment (its pyramids built), or without one a probe
/// per reflective object, rendered by `renderer` ([`render_probe`]).
pub(crate) fn reflections(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    settings: &RenderSettings,
) -> Result<Reflections, RenderError> {
    if !scene
        .materials
        .iter()
        .any(|m| reflection_drawn(m, settings))
    {
        return Ok(Reflections::default());
    }
    let mut probes = vec![None; scene.objects.len()];
    for i in probe_objects(scene, settings) {
        let map = EnvironmentMap::Cube(Arc::new(render_probe(renderer, scene, settings, i)?));
        map.prepare();
        probes[i] = Some(map);
    }
    let env = scene.environment.clone();
    if let Some(e) = &env {
        e.prepare();
    }
    Ok(Reflections { env, probes })
}

/// The reflected direction of the incident `i` about the unit normal `n`.
#[inline]
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * n.dot(i) * n
}

/// The refracted direction of the unit incident `i` entering a surface of unit normal `n`
/// (facing against `i`) with `eta` = n1 / n2, or `None` at total internal reflection.
#[inline]
pub fn refract(i: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    (k >= 0.0).then(|| eta * i + (eta * cos_i - k.sqrt()) * n)
}

/// One point's view of the environment: its incident and normal vectors.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfacePoint {
    /// World position.
    pub(crate) p: Vec3,
    /// Interpolated (not necessarily unit) normal.
    pub(crate) n: Vec3,
}

impl Reflections {
    /// Whether there is anything to reflect at all.
    pub(crate) fn is_empty(&self) -> bool {
        self.env.is_none() && self.probes.iter().all(Option::is_none)
    }

    /// The map object `object` reflects.
    fn map(&self, object: usize) -> Option<&EnvironmentMap> {
        self.probes
            .get(object)
            .and_then(Option::as_ref)
            .or(self.env.as_ref())
    }

    /// The light material `m` of object `object` reflects (and refracts) towards the eye at
    /// `at[0]`, with `at[1]`, `at[2]` the same surface one pixel to the right and below (for
    /// the footprint) and `shading_normal` the unit normal the local lighting used (normal
    /// maps and bump included). Zero when there is nothing to reflect.
    pub(crate) fn shade(
        &self,
        object: usize,
        m: &Material,
        eye: Vec3,
        at: [SurfacePoint; 3],
        shading_normal: Vec3,
    ) -> Vec3 {
        let Some(map) = self.map(object) else {
            return Vec3::ZERO;
        };
        let incident = |s: &SurfacePoint| (s.p - eye).normalize_or_zero();
        let unit = |s: &SurfacePoint| s.n.normalize_or_zero();
        let i0 = incident(&at[0]);
        let n0 = if shading_normal == Vec3::ZERO {
            unit(&at[0])
        } else {
            shading_normal
        };
        // The footprint from the geometric normals, the reflection about the shading one.
        let r_geo = at.map(|s| reflect(incident(&s), unit(&s)));
        let (drdx, drdy) = (r_geo[1] - r_geo[0], r_geo[2] - r_geo[0]);
        let r = reflect(i0, n0);
        match &m.glass {
            None => m.reflect.max(Vec3::ZERO) * map.sample(r, drdx, drdy),
            Some(g) => {
                let cos = (-i0.dot(n0)).clamp(0.0, 1.0);
                let f = g.fresnel(cos);
                let eta = 1.0 / g.ior.max(1e-3);
                let t_at = |s: &SurfacePoint| {
                    let (i, n) = (incident(s), unit(s));
                    refract(i, n, eta).unwrap_or_else(|| reflect(i, n))
                };
                let t_geo = at.map(|s| t_at(&s));
                let t = refract(i0, n0, eta);
                let transmitted = match t {
                    Some(t) => {
                        (1.0 - f)
                            * g.transmit.max(Vec3::ZERO)
                            * map.sample(t, t_geo[1] - t_geo[0], t_geo[2] - t_geo[0])
                    }
                    None => Vec3::ZERO,
                };
                let fr = if t.is_some() { f } else { 1.0 };
                fr * map.sample(r, drdx, drdy) + transmitted
            }
        }
    }
}
