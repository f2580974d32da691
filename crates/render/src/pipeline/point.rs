//! The kernel the plan picks for a scene lit by up to eight point and directional lights
//! (grey or coloured): Blinn-Phong per pixel, each material with one albedo (a constant or a
//! texture), an ambient coefficient that is either that albedo or a constant of its own, and a
//! specular coefficient, grey or coloured, with the scene's environment map (if any) behind the
//! triangles. This is the shading of the benchmark scenes (SCENES.md section 4), of the default
//! scene, and of any scene whose materials and lights have that form.
//!
//! It computes the same formula as the general kernel, in nyquist-shade's
//! [`PointBlinnPhong`] order of operations, and keeps less per triangle and per fragment:
//!
//! - **Per triangle:** one flat record of planes over the window, relative to vertex 0, of
//!   `1/w` and of the world normal divided by `w`, as llvmpipe's setup makes them. A fragment
//!   at `(dx, dy)` from vertex 0 evaluates `q = q0 + qx dx + qy dy` and each
//!   `a = (A0 + Ax dx + Ay dy) / q`: three numbers per attribute and the material's number,
//!   15 fields in all when no material is textured and 21 with (u, v), where the general record keeps
//!   barycentric planes and vertex values.
//!   The derivatives of (u, v) for the texture's level of detail come from the same planes,
//!   analytically.
//! - **Per fragment:** the world position is not interpolated. It is the point at depth `w` on
//!   the pixel's camera ray ([`PixelRays`]), the same point as the perspective-correct
//!   interpolation of the world position in exact arithmetic.
//! - **Eight fragments at a time:** the records of eight pixels are gathered field by field
//!   into lanes (broadcast when the eight share a triangle), and everything after is
//!   arithmetic on whole lanes.
//!
//! [`select`] decides whether a scene has this form, and says why not when it has not; the
//! plan reports its answer.

use super::{Clipped, Geometry, at_corners};
use crate::rays::PixelRays;
use crate::scene::Scene;
use crate::settings::{Antialias, RenderSettings, SampleFormat, Shader};
use nyquist_math::glam::{DMat4, Vec3};
use nyquist_raster::{FragmentStage, NO_TRIANGLE, ShadeRow, TriangleSetup, gather8_into};
use nyquist_shade::{LightKind, PointBlinnPhong, ShadingFrequency, SpecularExponent, Vec3Soa};
use nyquist_texture::batch::sample8_rgb;
use nyquist_texture::{Sampler, Texture2D};
use std::sync::Arc;

/// What the point-light kernel needs from a scene: each material's kernel and albedo, and
/// which of them each object wears.
#[derive(Clone, Debug)]
pub(crate) struct PointParams {
    /// The scene's distinct materials, in the order objects first wear them.
    materials: Vec<PointMaterial>,
    /// Each object's index into `materials`.
    object_material: Vec<u32>,
    /// Whether any albedo is a texture (then the records carry the planes of (u, v)).
    textured: bool,
    /// Each material's albedo texture and what multiplies its texels, or `None` where the
    /// albedo is the constant [`PointMaterial::albedo`].
    textures: Vec<Option<(Arc<Texture2D>, Vec3)>>,
    /// The eye, when drawn back faces are lit two-sided ([`super::lit_from_behind`]).
    two_sided: Option<Vec3>,
    /// What the kernel serves, for the plan's report.
    pub(crate) describe: String,
}

/// One material of the point-light kernel.
#[derive(Clone, Debug)]
struct PointMaterial {
    kernel: PointBlinnPhong,
    /// The constant albedo (unused when the material's albedo is a texture).
    albedo: Vec3,
}

/// The most distinct materials the kernel takes (their numbers travel in the records as f32).
const MAX_MATERIALS: usize = 1 << 16;

/// The point-light kernel's parameters for `scene` under `settings`, seen through
/// `view_proj`, or why the scene needs the general kernel.
pub(crate) fn select(
    scene: &Scene,
    settings: &RenderSettings,
    view_proj: DMat4,
) -> Result<PointParams, String> {
    if settings.kernel == crate::settings::KernelChoice::General {
        return Err("the general kernel, as the settings ask".into());
    }
    if settings.shader != Shader::BlinnPhong {
        return Err(format!("the {:?} shader", settings.shader));
    }
    if settings.frequency != ShadingFrequency::Phong {
        return Err(format!("{:?} shading frequency", settings.frequency));
    }
    if settings.antialias == Antialias::Ssaa && settings.samples.get() > 1 {
        return Err("supersampling".into());
    }
    if scene.camera.is_orthographic() {
        return Err("an orthographic camera (parallel rays)".into());
    }
    if PixelRays::new(view_proj, settings.width, settings.height).is_none() {
        return Err("a projection without perspective rays".into());
    }
    let grey = |v: Vec3| (v.x == v.y && v.y == v.z).then_some(v.x);
    // Grey point lights are summed as scalars; coloured point lights and directional lights
    // per channel, after them.
    let mut points = Vec::new();
    let mut others = Vec::new();
    let mut ambient = Vec3::ZERO;
    let (mut directional, mut coloured_lights) = (0, 0);
    for light in &scene.lights {
        match light.kind() {
            LightKind::Ambient { intensity } => ambient += intensity,
            LightKind::Point {
                position,
                intensity,
            } => match grey(intensity) {
                Some(i) => points.push((position, i)),
                None => {
                    coloured_lights += 1;
                    others.push(light.kind());
                }
            },
            LightKind::Directional { intensity, .. } => {
                directional += 1;
                coloured_lights += usize::from(grey(intensity).is_none());
                others.push(light.kind());
            }
        }
    }
    if points.len() + others.len() > PointBlinnPhong::MAX_LIGHTS {
        return Err(format!("more than {} lights", PointBlinnPhong::MAX_LIGHTS));
    }
    // The first grey point light makes the kernel; without one, a kernel without lights.
    let (&(position, intensity), rest, unlit) = match points.split_first() {
        Some((first, rest)) => (first, rest, false),
        None => (&(Vec3::ZERO, 0.0), &[][..], true),
    };
    let mut keys = Vec::new();
    let mut materials: Vec<PointMaterial> = Vec::new();
    let mut textures = Vec::new();
    let mut object_material = Vec::with_capacity(scene.objects.len());
    for o in &scene.objects {
        let m = scene
            .materials
            .get(o.material)
            .ok_or("a missing material")?;
        if m.ks_texture.is_some() || m.normal_texture.is_some() {
            return Err(format!("material '{}' has a ks or normal texture", m.name));
        }
        if o.mesh.colors().is_some() {
            return Err("vertex colours".into());
        }
        if m.emission != Vec3::ZERO {
            return Err(format!("material '{}' emits light", m.name));
        }
        if crate::plan::transparent(o, m, settings) {
            return Err(format!("material '{}' is transparent", m.name));
        }
        if m.reflects() {
            return Err(format!("material '{}' reflects its environment", m.name));
        }
        // The ambient term: the albedo's own (`ka = kd`, the same constant or texture), or a
        // constant `ka` of its own beside either albedo.
        let (albedo, own_ka) = match (&m.kd_texture, &m.ka_texture) {
            (None, None) if m.ka == m.kd => (Albedo::Constant(m.kd.to_array()), None),
            (None, None) => (Albedo::Constant(m.kd.to_array()), Some(m.ka)),
            (Some(kd), ka) => {
                if o.mesh.uvs().is_none() {
                    return Err("a textured mesh without texture coordinates".into());
                }
                let texture =
                    Albedo::Texture(Arc::as_ptr(kd) as usize, m.kd_texture_factor.to_array());
                match ka {
                    None => (texture, Some(m.ka)),
                    Some(ka)
                        if Arc::ptr_eq(kd, ka) && m.kd_texture_factor == m.ka_texture_factor =>
                    {
                        (texture, None)
                    }
                    Some(_) => {
                        return Err(format!(
                            "material '{}': ka and kd are different textures",
                            m.name
                        ));
                    }
                }
            }
            (None, Some(_)) => {
                return Err(format!("material '{}': a ka texture without kd's", m.name));
            }
        };
        let key: Key = (
            albedo,
            own_ka.map(|ka| ka.to_array()),
            m.ks.to_array(),
            m.shininess.to_bits(),
        );
        if let Some(k) = keys.iter().position(|k| *k == key) {
            object_material.push(k as u32);
            continue;
        }
        if keys.len() == MAX_MATERIALS {
            return Err(format!("more than {MAX_MATERIALS} materials"));
        }
        let exponent = SpecularExponent::new(m.shininess).map_err(|e| e.to_string())?;
        // With its own ka, the ambient term is the constant `ka Ia` (the general kernel's
        // product, of the coefficient cleaned as it cleans it), and the albedo takes no
        // ambient.
        let (ambient_scalar, ambient_colour) = match own_ka {
            None => (grey(ambient).ok_or("a coloured ambient light")?, Vec3::ZERO),
            Some(ka) => {
                let ka = if ka.is_finite() {
                    ka.max(Vec3::ZERO)
                } else {
                    Vec3::ZERO
                };
                (0.0, ka * ambient)
            }
        };
        let mut kernel = PointBlinnPhong::new(
            position,
            intensity,
            scene.camera.eye,
            ambient_scalar,
            0.0,
            exponent,
        )
        .and_then(|k| k.with_specular_colour(m.ks))
        .and_then(|k| k.with_ambient_colour(ambient_colour))
        .map_err(|e| e.to_string())?;
        if unlit {
            kernel = kernel.without_lights();
        }
        for &(position, intensity) in rest {
            kernel = kernel
                .with_light(position, intensity)
                .map_err(|e| e.to_string())?;
        }
        for &light in &others {
            kernel = match light {
                LightKind::Point {
                    position,
                    intensity,
                } => kernel.with_coloured_light(position, intensity),
                LightKind::Directional {
                    to_light,
                    intensity,
                } => kernel.with_directional(to_light, intensity),
                LightKind::Ambient { .. } => Ok(kernel),
            }
            .map_err(|e| e.to_string())?;
        }
        object_material.push(keys.len() as u32);
        keys.push(key);
        materials.push(PointMaterial {
            kernel,
            albedo: m.kd,
        });
        textures.push(
            m.kd_texture
                .as_ref()
                .map(|t| (Arc::clone(t), m.kd_texture_factor)),
        );
    }
    if keys.is_empty() {
        return Err("no objects".into());
    }
    let mapped = textures.iter().filter(|t| t.is_some()).count();
    let textured = mapped > 0;
    let own = keys.iter().filter(|k| k.1.is_some()).count();
    let coloured = keys
        .iter()
        .filter(|k| k.2[0] != k.2[1] || k.2[1] != k.2[2])
        .count();
    let s = |n: usize| if n == 1 { "" } else { "s" };
    let albedos = match (mapped, materials.len() - mapped) {
        (0, n) => format!("{n} untextured material{}", s(n)),
        (t, 0) => format!("{t} textured material{}", s(t)),
        (t, n) => format!("{t} textured and {n} untextured materials"),
    };
    let point_lights = points.len() + others.len() - directional;
    let lights = match (point_lights, directional) {
        (p, 0) => format!("{p} point light{}", s(p)),
        (0, d) => format!("{d} directional light{}", s(d)),
        (p, d) => format!("{p} point and {d} directional light{}", s(d)),
    };
    let lights = match coloured_lights {
        0 => lights,
        c if c == points.len() + others.len() => format!("{lights} (coloured)"),
        c => format!("{lights} ({c} coloured)"),
    };
    let describe = format!(
        "{lights}, {albedos}, {}{}{}",
        match coloured {
            0 => "",
            n if n == keys.len() => "a coloured ks, ",
            _ => "a grey or coloured ks, ",
        },
        match own {
            0 => "ka = kd",
            n if n == keys.len() => "a constant ka of its own",
            _ => "ka = kd or a constant of its own",
        },
        if scene.environment.is_some() {
            ", the environment map behind"
        } else {
            ""
        },
    );
    Ok(PointParams {
        materials,
        object_material,
        textured,
        textures,
        two_sided: (settings.lighting == crate::settings::Lighting::TwoSided)
            .then_some(scene.camera.eye),
        describe,
    })
}

/// What tells the kernel's materials apart: the albedo, the own ka, ks, and the bits of the
/// exponent.
type Key = (Albedo, Option<[f32; 3]>, [f32; 3], u32);

/// A material's albedo, compared by value (a texture by identity) to tell materials apart.
#[derive(Clone, Copy, PartialEq)]
enum Albedo {
    Constant([f32; 3]),
    Texture(usize, [f32; 3]),
}

/// What the kernel keeps per triangle: planes of `1/w` and of the world normal over `w`
/// (see the module docs). Field offsets are the `V_*` constants.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
pub(crate) struct Record([f32; V_LEN]);

impl Default for Record {
    fn default() -> Self {
        Self([0.0; V_LEN])
    }
}

/// Window position of vertex 0 (x, y), the planes' origin.
const V_ORIGIN: usize = 0;
/// The plane of 1/w: its value at the origin, d/dx, d/dy.
const V_Q: usize = 2;
/// The planes of normal / w, one (value, d/dx, d/dy) triple per component.
const V_N: usize = 5;
/// The triangle's material: its index into [`PointParams::materials`], as an f32 (exact).
const V_MATERIAL: usize = 14;
/// The planes of (u, v) (2 triples).
const V_UV: usize = 15;
/// Fields gathered without a texture (15 used, rounded up to a multiple of 8).
const V_UNTEXTURED: usize = 16;
/// Fields in a record, gathered with a texture (21 used).
const V_LEN: usize = 24;

impl AsRef<[f32; V_UNTEXTURED]> for Record {
    fn as_ref(&self) -> &[f32; V_UNTEXTURED] {
        self.0[..V_UNTEXTURED]
            .try_into()
            .expect("a record holds V_UNTEXTURED fields")
    }
}

impl AsRef<[f32; V_LEN]> for Record {
    fn as_ref(&self) -> &[f32; V_LEN] {
        &self.0
    }
}

/// `round(clamp(c, 0, 1) * 255)`, half to even, as the low byte of a `u32`. After the clamp
/// (which maps NaN to 0), `x + 2^23` holds the rounded integer in its low mantissa bits: no
/// float-to-int conversion, so the lanes vectorize.
#[inline(always)]
// Not `clamp`: it propagates NaN, and NaN must become 0 here.
#[allow(clippy::manual_clamp)]
fn unorm8_bits(c: f32) -> u32 {
    (c.max(0.0).min(1.0) * 255.0 + 8_388_608.0).to_bits() & 0xff
}

/// A pixel the kernel writes: linear RGBA f32 (alpha the covered fraction), or RGBA8 with the
/// linear encoding of `to_unorm8` (alpha 255), written by the band itself.
pub(super) trait OutPixel: Copy + Default + Send + Sync {
    /// A pixel of colour `c` (already stored and resolved) and coverage `alpha`.
    fn pixel(c: Vec3, alpha: f32) -> Self;
    /// Eight fully covered one-sample pixels of shaded colours `c`, stored as `format` says.
    fn covered8(c: &Vec3Soa<8>, format: SampleFormat) -> [Self; 8];
}

/// Eight pixels that one triangle covers entirely, at any sample count, of shades `c`: lane by
/// lane `P::pixel(format.resolve_uniform(c, n), 1.0)`, on whole lanes. Both formats' uniform
/// resolve is the stored shade (for 8 bits, `n` copies of `b / 255` average back to `b` after
/// rounding), and `covered8` stores an 8-bit shade itself; a float shade is clamped here.
#[inline(always)]
// Not `clamp`: it propagates NaN, and NaN must become 0 here, as `SampleFormat::store` makes it.
#[allow(clippy::manual_clamp)]
fn uniform8<P: OutPixel>(c: &Vec3Soa<8>, format: SampleFormat) -> [P; 8] {
    match format {
        SampleFormat::Float => {
            let clamp = |v: [f32; 8]| v.map(|v| v.max(0.0).min(1.0));
            let stored = Vec3Soa {
                x: clamp(c.x),
                y: clamp(c.y),
                z: clamp(c.z),
            };
            P::covered8(&stored, format)
        }
        SampleFormat::Unorm8 => P::covered8(c, format),
    }
}

impl OutPixel for [f32; 4] {
    #[inline(always)]
    fn pixel(c: Vec3, alpha: f32) -> Self {
        [c.x, c.y, c.z, alpha]
    }

    #[inline(always)]
    fn covered8(c: &Vec3Soa<8>, format: SampleFormat) -> [Self; 8] {
        let c = match format {
            SampleFormat::Float => *c,
            SampleFormat::Unorm8 => {
                let q = |v: [f32; 8]| v.map(|v| unorm8_bits(v) as f32 * (1.0 / 255.0));
                Vec3Soa {
                    x: q(c.x),
                    y: q(c.y),
                    z: q(c.z),
                }
            }
        };
        std::array::from_fn(|k| [c.x[k], c.y[k], c.z[k], 1.0])
    }
}

impl OutPixel for [u8; 4] {
    #[inline(always)]
    fn pixel(c: Vec3, _alpha: f32) -> Self {
        [linear8(c.x), linear8(c.y), linear8(c.z), 255]
    }

    #[inline(always)]
    fn covered8(c: &Vec3Soa<8>, format: SampleFormat) -> [Self; 8] {
        // Packed four bytes to a u32, one channel per loop, so that each is a plain 8-lane
        // vector loop. With 8-bit samples the byte is the stored sample itself (which the
        // linear encoding of `b / 255` gives back); with f32 samples, the linear encoding.
        let mut packed = [0xff00_0000u32; 8];
        for (shift, channel) in [(0, &c.x), (8, &c.y), (16, &c.z)] {
            for k in 0..8 {
                let b = match format {
                    SampleFormat::Unorm8 => unorm8_bits(channel[k]),
                    SampleFormat::Float => u32::from(linear8(channel[k])),
                };
                packed[k] |= b << shift;
            }
        }
        packed.map(u32::to_le_bytes)
    }
}

/// `to_unorm8(c, Encoding::Linear)`: `floor(y)` for `y = clamp(c, 0, 1) * 255 + 0.5`, without
/// a float-to-int conversion, so that it vectorizes: adding and subtracting 2^23 rounds `y` to
/// the nearest integer `r` (exactly, `y < 2^22`), the floor is `r` or `r - 1`, and `2^23` added
/// again leaves that integer in the low mantissa bits.
#[inline(always)]
// Not `clamp`: it propagates NaN, and NaN must become 0 here.
#[allow(clippy::manual_clamp)]
pub(super) fn linear8(c: f32) -> u8 {
    const SHIFT: f32 = 8_388_608.0;
    let y = c.max(0.0).min(1.0) * 255.0 + 0.5;
    let r = (y + SHIFT) - SHIFT;
    let floor = if r > y { r - 1.0 } else { r };
    ((floor + SHIFT).to_bits() & 0xff) as u8
}

/// The fragment stage of the point-light kernel, writing pixels of type `P`.
pub(super) struct PointShading<'a, P> {
    geometry: &'a Geometry,
    clipped: &'a Clipped,
    rays: PixelRays,
    params: &'a PointParams,
    sampler: Sampler,
    background: Vec3,
    /// The environment map behind the triangles, when the scene has one (it replaces the
    /// background colour).
    env: Option<&'a super::Environment<'a>>,
    format: SampleFormat,
    /// `0, 1, ..., 7`: lane `k`'s column offset, hidden from the optimizer (see
    /// [`PointShading::shade8`]).
    lane_x: [f32; 8],
    pixel: std::marker::PhantomData<P>,
}

/// What a frame gives the point-light kernel.
#[derive(Clone, Copy)]
pub(super) struct Inputs<'a> {
    pub(super) geometry: &'a Geometry,
    pub(super) clipped: &'a Clipped,
    pub(super) rays: PixelRays,
    pub(super) params: &'a PointParams,
    pub(super) settings: &'a RenderSettings,
    pub(super) background: Vec3,
    pub(super) env: Option<&'a super::Environment<'a>>,
}

impl<'a, P> PointShading<'a, P> {
    pub(super) fn new(inputs: Inputs<'a>) -> Self {
        Self {
            geometry: inputs.geometry,
            clipped: inputs.clipped,
            rays: inputs.rays,
            params: inputs.params,
            sampler: inputs.settings.filter.sampler(),
            background: inputs.background,
            env: inputs.env,
            format: inputs.settings.sample_format,
            lane_x: std::hint::black_box(std::array::from_fn(|k| k as f32)),
            pixel: std::marker::PhantomData,
        }
    }
}

impl<P: OutPixel> FragmentStage for PointShading<'_, P> {
    type Triangle = Record;
    type Pixel = P;

    // Inlined into the setup job, so that it is compiled at the job's SIMD level.
    #[inline(always)]
    fn setup_triangle(&self, id: u32, setup: &TriangleSetup) -> Record {
        let (origin, db1, db2, inv_w) = setup.interp.planes();
        let (source, weights) = self.clipped.source(id);
        let g = self.geometry;
        let src = g.triangles[source as usize];
        let object = g.triangle_object[source as usize] as usize;
        let range = &g.objects[object];
        let corners = src.map(|v| g.world[v as usize]);
        let normal = at_corners(weights, corners.map(|w| w[1]));
        // Lit two-sided or one-sided, as the general kernel lights it.
        let flip = self
            .params
            .two_sided
            .is_some_and(|eye| super::lit_from_behind(range.seen_from_behind(setup), corners, eye));
        let normal = if flip { normal.map(|n| -n) } else { normal };
        let q = inv_w.map(f64::from);
        let (b1, b2) = (db1.map(f64::from), db2.map(f64::from));
        let mut f = [0.0f32; V_LEN];
        f[V_ORIGIN..V_ORIGIN + 2].copy_from_slice(&origin);
        f[V_MATERIAL] = self.params.object_material[object] as f32;
        // The plane through the three vertices' values `v` (each already divided by w), in
        // f64 and rounded once: the value at vertex 0 and the gradient of the screen-space
        // barycentric interpolation, `(v1 - v0) grad(b1) + (v2 - v0) grad(b2)`.
        let mut plane = |at: usize, v: [f64; 3]| {
            let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
            f[at] = v[0] as f32;
            f[at + 1] = (e1 * b1[0] + e2 * b2[0]) as f32;
            f[at + 2] = (e1 * b1[1] + e2 * b2[1]) as f32;
        };
        plane(V_Q, q);
        for c in 0..3 {
            plane(
                V_N + 3 * c,
                [0, 1, 2].map(|i| f64::from(normal[i][c]) * q[i]),
            );
        }
        if self.params.textured
            && let Some(uvs) = range.uvs()
        {
            let uv = at_corners(weights, src.map(|i| uvs[(i - range.base) as usize]));
            for c in 0..2 {
                plane(V_UV + 3 * c, [0, 1, 2].map(|i| f64::from(uv[i][c]) * q[i]));
            }
        }
        Record(f)
    }

    #[inline(always)]
    fn background(&self) -> Option<P> {
        self.env.is_none().then(|| P::pixel(self.background, 0.0))
    }

    #[inline(always)]
    fn shade_row(&self, row: &ShadeRow<'_, Record>, out: &mut [P]) {
        // Texturing is a type, not a branch inside the 8-lane code: a value that crosses a
        // branch is split into scalars by LLVM, and the lanes would be rebuilt one by one.
        let x1 = row.samples().get() == 1;
        if self.params.textured {
            let albedo = Textures {
                textures: &self.params.textures,
                materials: &self.params.materials,
                sampler: &self.sampler,
            };
            if x1 {
                self.row_1x::<V_LEN, _>(row, out, albedo);
            } else {
                self.row_msaa::<V_LEN, _>(row, out, albedo);
            }
        } else {
            let albedo = Constants(&self.params.materials);
            if x1 {
                self.row_1x::<V_UNTEXTURED, _>(row, out, albedo);
            } else {
                self.row_msaa::<V_UNTEXTURED, _>(row, out, albedo);
            }
        }
    }
}

/// `lane` with its background lanes on a valid lane's triangle, so that all eight can be
/// shaded (the background lanes' colours are then overwritten).
#[inline(always)]
fn borrowed(lane: &[u32; 8]) -> [u32; 8] {
    let any = lane
        .iter()
        .copied()
        .find(|&i| i != NO_TRIANGLE)
        .unwrap_or(0);
    lane.map(|i| if i == NO_TRIANGLE { any } else { i })
}

/// Where a fragment's albedo comes from; `F` is how many record fields it gathers.
trait AlbedoLanes: Copy {
    /// The albedo of 8 lanes, from their gathered records, their offsets `(dx, dy)` from the
    /// planes' origin and `w` (1 / the plane of 1/w).
    fn albedo<const F: usize>(
        self,
        g: &[[f32; 8]; F],
        dx: &[f32; 8],
        dy: &[f32; 8],
        w: &[f32; 8],
    ) -> Vec3Soa<8>;
}

/// Where each material's albedo comes from: the [`AlbedoLanes`] of material `k`. A trait
/// with inlined methods, not a closure: a closure is compiled on its own, for the baseline
/// instruction set, outside the band's AVX2 code.
trait Albedos: Copy {
    type Lanes: AlbedoLanes;
    fn of(self, k: usize) -> Self::Lanes;
}

/// Each material's constant albedo.
#[derive(Clone, Copy)]
struct Constants<'a>(&'a [PointMaterial]);

impl Albedos for Constants<'_> {
    type Lanes = Constant;
    #[inline(always)]
    fn of(self, k: usize) -> Constant {
        Constant(self.0[k].albedo)
    }
}

/// Each material's albedo texture through the frame's sampler, or its constant albedo where it
/// has none.
#[derive(Clone, Copy)]
struct Textures<'a> {
    textures: &'a [Option<(Arc<Texture2D>, Vec3)>],
    materials: &'a [PointMaterial],
    sampler: &'a Sampler,
}

impl<'a> Albedos for Textures<'a> {
    type Lanes = Textured<'a>;
    #[inline(always)]
    fn of(self, k: usize) -> Textured<'a> {
        Textured {
            texture: self.textures[k].as_ref().map(|(t, f)| (&**t, *f)),
            constant: self.materials[k].albedo,
            sampler: self.sampler,
        }
    }
}

/// One albedo for every fragment.
#[derive(Clone, Copy)]
struct Constant(Vec3);

/// Which material [`PointShading::shade8`] shades eight fragments by.
#[derive(Clone, Copy)]
enum Material {
    /// The material of lane 0's triangle.
    OfLane0,
    /// This one.
    Number(usize),
}

impl AlbedoLanes for Constant {
    #[inline(always)]
    fn albedo<const F: usize>(
        self,
        _g: &[[f32; 8]; F],
        _dx: &[f32; 8],
        _dy: &[f32; 8],
        _w: &[f32; 8],
    ) -> Vec3Soa<8> {
        Vec3Soa::splat(self.0)
    }
}

/// The albedo from a texture through the frame's sampler (the general kernel's lookup), at the
/// perspective-correct (u, v) with analytic derivatives, times a factor; or, for a material
/// without a texture among textured ones, its constant.
#[derive(Clone, Copy)]
struct Textured<'a> {
    texture: Option<(&'a Texture2D, Vec3)>,
    constant: Vec3,
    sampler: &'a Sampler,
}

impl AlbedoLanes for Textured<'_> {
    #[inline(always)]
    fn albedo<const F: usize>(
        self,
        g: &[[f32; 8]; F],
        dx: &[f32; 8],
        dy: &[f32; 8],
        w: &[f32; 8],
    ) -> Vec3Soa<8> {
        let Some((texture, f)) = self.texture else {
            return Vec3Soa::splat(self.constant);
        };
        // With u = U / Q for the planes U (of u/w) and Q (of 1/w), the quotient rule gives
        // du/dx = (dU/dx - u dQ/dx) / Q = (dU/dx - u dQ/dx) w.
        let mut st = [[0.0f32; 8]; 2];
        for (c, st) in st.iter_mut().enumerate() {
            let at = V_UV + 3 * c;
            for k in 0..8 {
                st[k] = (g[at][k] + g[at + 1][k] * dx[k] + g[at + 2][k] * dy[k]) * w[k];
            }
        }
        // du/dx, dv/dx, du/dy, dv/dy.
        let mut d = [[0.0f32; 8]; 4];
        for axis in 0..2 {
            for c in 0..2 {
                let at = V_UV + 3 * c;
                for k in 0..8 {
                    d[2 * axis + c][k] =
                        (g[at + 1 + axis][k] - st[c][k] * g[V_Q + 1 + axis][k]) * w[k];
                }
            }
        }
        let [x, y, z] = sample8_rgb(texture, self.sampler, &st[0], &st[1], &d);
        Vec3Soa {
            x: x.map(|v| v * f.x),
            y: y.map(|v| v * f.y),
            z: z.map(|v| v * f.z),
        }
    }
}

impl<P: OutPixel> PointShading<'_, P> {
    /// The centres `x + k + 0.5` of the run of pixels from `x`, as `(x + 0.5) + k`: the same
    /// exact values (x < 2^22), and one integer conversion instead of eight. The lane offsets
    /// `k` come from `lane_x`, which the optimizer cannot see through: with the constants in
    /// view, LLVM assembles `x + k` lane by lane from scalar adds, inserts and permutes, for
    /// what is one vector add.
    #[inline(always)]
    fn run_centres(&self, x: usize) -> [f32; 8] {
        let x = x as f32 + 0.5;
        let mut xk = [0.0f32; 8];
        for k in 0..8 {
            xk[k] = x + self.lane_x[k];
        }
        xk
    }

    /// What shows behind pixels `x .. x + 8` of row `y`: the environment at their centres
    /// (as the general kernel looks it up), or the background colour.
    #[inline(always)]
    fn behind8(&self, x: usize, y: u32) -> [Vec3; 8] {
        match self.env {
            None => [self.background; 8],
            Some(env) => env.sample8(&self.run_centres(x), y as f32 + 0.5),
        }
    }

    /// The shaded colours of 8 fragments of row `row.y`, lane `k` at `(xk[k], y + 0.5)` on
    /// triangle `ids[k]` (all valid): first gather the first `F` fields of their records into
    /// lanes (in `g`, which the row keeps, so that the lanes are not copied on return), then do
    /// the arithmetic on whole lanes, which vectorizes.
    #[inline(always)]
    fn shade8<const F: usize, A: Albedos>(
        &self,
        row: &ShadeRow<'_, Record>,
        ids: &[u32; 8],
        xk: &[f32; 8],
        albedo: A,
        material: Material,
        g: &mut [[f32; 8]; F],
    ) -> Vec3Soa<8>
    where
        Record: AsRef<[f32; F]>,
    {
        if ids.iter().all(|&i| i == ids[0]) {
            // Eight pixels of one triangle (common where triangles are large): its record
            // broadcast, without the transposes of a gather. The same values, so the same bits.
            let record: &[f32; F] = row.triangle(ids[0]).as_ref();
            for (lanes, &field) in g.iter_mut().zip(record) {
                *lanes = [field; 8];
            }
        } else {
            gather8_into(ids.map(|i| row.triangle(i).as_ref()), g);
        }
        let g = &*g;
        let y = row.y as f32 + 0.5;
        let mut dx = [0.0f32; 8];
        let mut dy = [0.0f32; 8];
        let mut w = [0.0f32; 8];
        for k in 0..8 {
            dx[k] = xk[k] - g[V_ORIGIN][k];
            dy[k] = y - g[V_ORIGIN + 1][k];
            w[k] = 1.0 / (g[V_Q][k] + g[V_Q + 1][k] * dx[k] + g[V_Q + 2][k] * dy[k]);
        }
        let lerp = |c: usize| -> [f32; 8] {
            let at = V_N + 3 * c;
            let mut out = [0.0f32; 8];
            for k in 0..8 {
                out[k] = (g[at][k] + g[at + 1][k] * dx[k] + g[at + 2][k] * dy[k]) * w[k];
            }
            out
        };
        // The world position on the pixel's ray at depth w: origin + w (d0 + dy y + dx x).
        let rays = &self.rays;
        let ray = |c: usize| -> [f32; 8] {
            let (o, d, dx_c) = (rays.origin[c], rays.d0[c] + rays.dy[c] * y, rays.dx[c]);
            let mut out = [0.0f32; 8];
            for k in 0..8 {
                out[k] = o + w[k] * (d + dx_c * xk[k]);
            }
            out
        };
        let p = Vec3Soa {
            x: ray(0),
            y: ray(1),
            z: ray(2),
        };
        let n = Vec3Soa {
            x: lerp(0),
            y: lerp(1),
            z: lerp(2),
        };
        // Each material's kernel on all eight lanes; a run of pixels on several materials is
        // shaded once per material, each lane keeping its own.
        let k = match material {
            Material::OfLane0 => g[V_MATERIAL][0] as usize,
            Material::Number(k) => k,
        };
        let a = albedo.of(k).albedo(g, &dx, &dy, &w);
        self.params.materials[k].kernel.shade(&p, &n, &a)
    }

    /// Eight fragments whose triangles wear different materials, shaded once per material
    /// present. In the pass of material `m` its lanes keep their own fragments and the other
    /// lanes repeat the first of them, so that the pass reads that triangle's record (broadcast
    /// when the material's lanes share a triangle) and texels of `m`'s own texture near that
    /// fragment's, not a footprint of another material's (u, v) in it. Every lane's
    /// arithmetic is its own (the texture lanes too, [`sample8_rgb`]), so a lane's colour is
    /// the one a pass on all eight lanes gives it. Out of line: the one-material code stays
    /// straight-line lane arithmetic.
    #[inline(never)]
    #[cold]
    fn by_material<const F: usize, A: Albedos>(
        &self,
        row: &ShadeRow<'_, Record>,
        ids: &[u32; 8],
        xk: &[f32; 8],
        albedo: A,
        material: &[f32; 8],
        g: &mut [[f32; 8]; F],
    ) -> Vec3Soa<8>
    where
        Record: AsRef<[f32; F]>,
    {
        let mut c = Vec3Soa::splat(Vec3::ZERO);
        let mut left = 0xffu32;
        while left != 0 {
            let first = left.trailing_zeros() as usize;
            let m = material[first];
            // Lane `first` is in its own pass whatever its number compares as, so that the
            // loop ends.
            let mut mine = 1u32 << first;
            let mut id_m = [ids[first]; 8];
            let mut x_m = [xk[first]; 8];
            for j in 0..8 {
                if material[j] == m {
                    (id_m[j], x_m[j]) = (ids[j], xk[j]);
                    mine |= 1 << j;
                }
            }
            let shaded =
                self.shade8::<F, A>(row, &id_m, &x_m, albedo, Material::Number(m as usize), g);
            for j in 0..8 {
                if mine & (1 << j) != 0 {
                    c.set(j, shaded.get(j));
                }
            }
            left &= !mine;
        }
        c
    }

    /// [`Self::shade8`] by each lane's own material.
    #[inline(always)]
    fn shade8_each<const F: usize, A: Albedos>(
        &self,
        row: &ShadeRow<'_, Record>,
        ids: &[u32; 8],
        xk: &[f32; 8],
        albedo: A,
        g: &mut [[f32; 8]; F],
    ) -> Vec3Soa<8>
    where
        Record: AsRef<[f32; F]>,
    {
        if self.params.materials.len() > 1 && ids.iter().any(|&i| i != ids[0]) {
            let mut material = [0.0f32; 8];
            for k in 0..8 {
                material[k] = row.triangle(ids[k]).as_ref()[V_MATERIAL];
            }
            if material.iter().any(|&m| m != material[0]) {
                return self.by_material::<F, A>(row, ids, xk, albedo, &material, g);
            }
        }
        self.shade8::<F, A>(row, ids, xk, albedo, Material::OfLane0, g)
    }

    /// One sample per pixel.
    #[inline(always)]
    fn row_1x<const F: usize, A: Albedos>(
        &self,
        row: &ShadeRow<'_, Record>,
        out: &mut [P],
        albedo: A,
    ) where
        Record: AsRef<[f32; F]>,
    {
        let ids = row.sample_ids(0);
        let mut lanes = [[0.0f32; 8]; F];
        let background = P::pixel(self.background, 0.0);
        for (x, px) in (0..out.len()).step_by(8).zip(out.chunks_mut(8)) {
            let lane: &[u32; 8] = ids[x..x + 8].try_into().expect("rows are padded");
            let open = lane.contains(&NO_TRIANGLE);
            let mut v = [background; 8];
            if open && self.env.is_some() {
                v = self.behind8(x, row.y).map(|c| P::pixel(c, 0.0));
            }
            if lane.iter().all(|&i| i == NO_TRIANGLE) {
                put8(px, &v);
                continue;
            }
            let xk = self.run_centres(x);
            let c = self.shade8_each::<F, A>(row, &borrowed(lane), &xk, albedo, &mut lanes);
            let c = P::covered8(&c, self.format);
            for k in 0..8 {
                if lane[k] != NO_TRIANGLE {
                    v[k] = c[k];
                }
            }
            put8(px, &v);
        }
    }

    /// MSAA: shade once per pixel per triangle at the pixel centre, and resolve by the sample
    /// format's rule. Eight pixels' first triangles are shaded at a time; a pixel whose
    /// samples all belong to its first triangle resolves at once. The other triangles of the
    /// row's edge pixels are listed as the row is walked and shaded eight fragments at a time
    /// after it, and then the edge pixels resolve, each sample in order.
    #[inline(always)]
    fn row_msaa<const F: usize, A: Albedos>(
        &self,
        row: &ShadeRow<'_, Record>,
        out: &mut [P],
        albedo: A,
    ) where
        Record: AsRef<[f32; F]>,
    {
        let n = row.samples().get();
        let s0 = row.sample_ids(0);
        let mut lanes = [[0.0f32; 8]; F];
        let bg = self.background;
        let format = self.format;
        // The row's edge pixels: x, the shade of the triangle of sample 0, and where its other
        // fragments start in `other_x`/`other_id` (each pixel's distinct triangles in the order
        // of their first sample).
        let mut edges: Vec<(u32, Vec3, u32, Vec3)> = Vec::with_capacity(out.len());
        let mut other_x: Vec<u32> = Vec::with_capacity(out.len());
        let mut other_id: Vec<u32> = Vec::with_capacity(out.len());
        let background = P::pixel(bg, 0.0);
        for (x, px) in (0..out.len()).step_by(8).zip(out.chunks_mut(8)) {
            let lane: &[u32; 8] = s0[x..x + 8].try_into().expect("rows are padded");
            // Lane k is `same[k]` when all its samples belong to sample 0's triangle.
            let mut same = [true; 8];
            let mut open = lane.contains(&NO_TRIANGLE);
            for s in 1..n {
                let ids: &[u32; 8] = row.sample_ids(s)[x..x + 8]
                    .try_into()
                    .expect("rows are padded");
                for k in 0..8 {
                    same[k] &= ids[k] == lane[k];
                }
                open |= ids.contains(&NO_TRIANGLE);
            }
            // What shows through uncovered samples, per lane.
            let behind = if open {
                self.behind8(x, row.y)
            } else {
                [bg; 8]
            };
            if same.iter().all(|&u| u) && lane.iter().all(|&i| i == NO_TRIANGLE) {
                if self.env.is_some() {
                    put8(px, &behind.map(|c| P::pixel(c, 0.0)));
                } else {
                    put8(px, &[background; 8]);
                }
                continue;
            }
            let xk = self.run_centres(x);
            let first = self.shade8_each::<F, A>(row, &borrowed(lane), &xk, albedo, &mut lanes);
            let uniform = uniform8::<P>(&first, format);
            // The edge pixels' lanes hold the background until they resolve below.
            let mut v = [background; 8];
            for k in 0..8 {
                if same[k] && lane[k] != NO_TRIANGLE {
                    v[k] = uniform[k];
                } else if self.env.is_some() {
                    v[k] = P::pixel(behind[k], 0.0);
                }
            }
            put8(px, &v);
            for k in 0..px.len() {
                if same[k] {
                    continue;
                }
                let lo = other_id.len();
                edges.push(((x + k) as u32, first.get(k), lo as u32, behind[k]));
                for s in 0..n {
                    let id = row.id(x + k, s);
                    if id != NO_TRIANGLE && id != lane[k] && !other_id[lo..].contains(&id) {
                        other_x.push((x + k) as u32);
                        other_id.push(id);
                    }
                }
            }
        }
        // The other fragments, eight at a time, as the sample format stores them; spare lanes
        // repeat the first and are dropped.
        let mut other = vec![Vec3::ZERO; other_id.len()];
        for ((xs, ids), colours) in other_x
            .chunks(8)
            .zip(other_id.chunks(8))
            .zip(other.chunks_mut(8))
        {
            let mut id8 = [ids[0]; 8];
            let mut x8 = [xs[0] as f32 + 0.5; 8];
            for j in 1..ids.len() {
                id8[j] = ids[j];
                x8[j] = xs[j] as f32 + 0.5;
            }
            let c = self.shade8_each::<F, A>(row, &id8, &x8, albedo, &mut lanes);
            for (j, colour) in colours.iter_mut().enumerate() {
                *colour = format.store(c.get(j));
            }
        }
        for (e, &(x, first, lo, behind)) in edges.iter().enumerate() {
            let stored_bg = format.store(behind);
            let (x, lo) = (x as usize, lo as usize);
            let hi = edges
                .get(e + 1)
                .map_or(other_id.len(), |next| next.2 as usize);
            let first_id = s0[x];
            let first = format.store(first);
            let mut sum = Vec3::ZERO;
            let mut covered = 0u32;
            for s in 0..n {
                let id = row.id(x, s);
                if id == NO_TRIANGLE {
                    sum += stored_bg;
                    continue;
                }
                covered += 1;
                // Each fragment stored once, summed per sample.
                let c = if id == first_id {
                    first
                } else {
                    let j = other_id[lo..hi]
                        .iter()
                        .position(|&i| i == id)
                        .expect("every triangle of the pixel is listed");
                    other[lo + j]
                };
                sum += c;
            }
            out[x] = P::pixel(format.resolve(sum, n), covered as f32 / n as f32);
        }
    }
}

/// Writes eight pixels to `px`, which holds eight (or fewer at a row's end): a whole run as
/// one store of known length. A slice fill or loop of unknown length (at most eight) compiles
/// to masked stores (`vpmaskmovd`), which AMD cores execute slowly.
#[inline(always)]
fn put8<P: Copy>(px: &mut [P], v: &[P; 8]) {
    match <&mut [P; 8]>::try_from(&mut *px) {
        Ok(whole) => *whole = *v,
        Err(_) => px.copy_from_slice(&v[..px.len()]),
    }
}

#[cfg(test)]
mod tests {
    use super::{OutPixel, linear8, uniform8};
    use crate::settings::SampleFormat;
    use nyquist_shade::Vec3Soa;
    use nyquist_shade::color::{Encoding, to_unorm8};

    /// `uniform8` is the one-pixel uniform resolve, lane by lane, for both pixel types and
    /// sample formats, every sample count, in-range and out-of-range shades, every 8-bit code
    /// and its neighbours, and the non-finite values.
    #[test]
    fn uniform8_is_the_uniform_resolve() {
        fn check<P: OutPixel + std::fmt::Debug>(values: &[f32]) {
            for format in [SampleFormat::Float, SampleFormat::Unorm8] {
                for lanes in values.chunks(8) {
                    let mut x = [0.0f32; 8];
                    x[..lanes.len()].copy_from_slice(lanes);
                    // The channels differ, so that a channel mix-up shows.
                    let c = Vec3Soa {
                        x,
                        y: x.map(|v| 1.0 - v),
                        z: x.map(|v| v * 0.5),
                    };
                    let got = uniform8::<P>(&c, format);
                    for n in [2, 4, 8, 16] {
                        for (k, got) in got.iter().enumerate() {
                            let want = P::pixel(format.resolve_uniform(c.get(k), n), 1.0);
                            // Compared as printed, which tells -0.0 from 0.0.
                            assert_eq!(
                                format!("{got:?}"),
                                format!("{want:?}"),
                                "{format:?} {n} {:?}",
                                c.get(k)
                            );
                        }
                    }
                }
            }
        }
        let mut values = vec![f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, -1.0, 2.0];
        for b in 0..=255u32 {
            let code = b as f32 / 255.0;
            for edge in [code, (b as f32 + 0.5) / 255.0] {
                let mut v = edge;
                for _ in 0..3 {
                    values.push(v);
                    values.push(f32::from_bits(v.to_bits().saturating_sub(1)));
                    v = f32::from_bits(v.to_bits() + 1);
                }
            }
        }
        values.extend((0..=100_000).map(|i| -0.1 + i as f32 * 1.2e-5));
        check::<[f32; 4]>(&values);
        check::<[u8; 4]>(&values);
    }

    /// `linear8` is `to_unorm8`'s linear encoding for every f32 in [-0.5, 1.5] on a fine grid,
    /// at and beside every code boundary, and for the non-finite values.
    #[test]
    fn linear8_is_to_unorm8_linear() {
        let mut values = vec![f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, 0.0, 1.0];
        values.extend((0..=2_000_000).map(|i| -0.5 + i as f32 * 1e-6));
        for k in 0..=255u32 {
            let edge = (k as f32 + 0.5) / 255.0;
            let mut v = edge;
            for _ in 0..4 {
                values.push(v);
                v = f32::from_bits(v.to_bits() + 1);
            }
            let mut v = edge;
            for _ in 0..4 {
                v = f32::from_bits(v.to_bits() - 1);
                values.push(v);
            }
        }
        for v in values {
            assert_eq!(linear8(v), to_unorm8(v, Encoding::Linear), "{v:e}");
        }
    }
}
