//! "Model only what a scene needs": the plan a scene and its settings produce, before any pixel
//! is drawn. `nyquist render --explain` prints it; [`crate::plan()`] returns it.
//!
//! The renderer decides what to interpolate from the same [`needs`] function the plan reports,
//! so the plan cannot drift from what a frame does.

use crate::scene::{Material, Object, Scene};
use crate::settings::{Antialias, RenderSettings, Shader};
use nyquist_geometry::mesh::Attribute;
use nyquist_shade::ShadingFrequency;
use nyquist_texture::{Prefilter, Sampler};
use std::fmt;

/// Which per-vertex attributes the fragment stage of one object interpolates, and what it keeps
/// per triangle instead.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Needs {
    /// World positions (per-fragment lighting).
    pub position: bool,
    /// Normals (per-fragment lighting, the normal shader).
    pub normal: bool,
    /// Texture coordinates (textures or a height map are read).
    pub uv: bool,
    /// Vertex colors as the diffuse color (Phong, unlit).
    pub vertex_color: bool,
    /// A color computed per vertex or per triangle and interpolated (Gouraud, flat, unlit
    /// without textures): the fragment reads nothing else.
    pub final_color: bool,
    /// Whether the derivatives of (u, v) are computed (for a minifying filter).
    pub uv_derivatives: bool,
    /// Whether the tangent frame `dP/du`, `dP/dv` is interpolated (normal maps, general bump).
    pub tangents: bool,
    /// Lighting computed per triangle (flat) or per vertex (Gouraud) as separate diffuse and
    /// specular sums, interpolated, and finished per pixel with the coefficients the
    /// material's textures give there: a textured material under flat or Gouraud shading.
    pub light_sums: bool,
}

/// What the fragment stage of `object` (with `material`) reads under `settings`.
///
/// ```
/// use nyquist_render::{plan::needs, Material, Object, RenderSettings};
/// use nyquist_render::glam::{DAffine3, Vec3};
/// use nyquist_geometry::Mesh;
/// use nyquist_shade::ShadingFrequency;
/// use std::sync::Arc;
/// let o = Object { mesh: Arc::new(Mesh::cube()), transform: DAffine3::IDENTITY, material: 0 };
/// let m = Material::diffuse("grey", Vec3::splat(0.5));
/// let mut s = RenderSettings::new(8, 8);
/// s.frequency = ShadingFrequency::Flat;
/// let n = needs(&o, &m, &s);
/// assert!(!n.position && !n.normal && !n.uv && n.final_color);
/// ```
pub fn needs(object: &Object, material: &Material, settings: &RenderSettings) -> Needs {
    let has_colors = object.mesh.colors().is_some();
    let has_uvs = object.mesh.uvs().is_some();
    let textured = has_uvs && material.kd_texture.is_some();
    let filter_derivs = settings.filter.needs_derivatives();
    match settings.shader {
        Shader::Unlit => Needs {
            uv: textured,
            vertex_color: has_colors && !textured,
            final_color: !textured && !has_colors,
            uv_derivatives: textured && filter_derivs,
            ..Needs::default()
        },
        Shader::Normal => match settings.frequency {
            ShadingFrequency::Flat => Needs {
                final_color: true,
                ..Needs::default()
            },
            _ => Needs {
                normal: true,
                ..Needs::default()
            },
        },
        Shader::BlinnPhong | Shader::Bump | Shader::Displacement => match settings.frequency {
            ShadingFrequency::Flat | ShadingFrequency::Gouraud => {
                // Textured coefficients are read per pixel; normal and height maps need the
                // per-pixel normal that these frequencies do not have.
                let coefficients = has_uvs
                    && (material.kd_texture.is_some()
                        || material.ka_texture.is_some()
                        || material.ks_texture.is_some());
                Needs {
                    uv: coefficients,
                    vertex_color: coefficients && has_colors && !textured,
                    final_color: !coefficients,
                    uv_derivatives: coefficients && filter_derivs,
                    light_sums: coefficients,
                    ..Needs::default()
                }
            }
            ShadingFrequency::Phong => {
                // Geometric displacement reads its height map before the vertex stage; the
                // fragment stage reads it for bump mapping and the course's displacement.
                let height = settings.shader != Shader::BlinnPhong
                    && material.height.is_some()
                    && !crate::surface::displaces_geometry(material, settings);
                let slopes = crate::surface::reads_slopes(material, settings);
                let any_texture = material.kd_texture.is_some()
                    || material.ka_texture.is_some()
                    || material.ks_texture.is_some()
                    || material.normal_texture.is_some();
                let uv = has_uvs && (any_texture || height);
                Needs {
                    position: true,
                    normal: true,
                    uv,
                    vertex_color: has_colors && !textured,
                    final_color: false,
                    uv_derivatives: uv && (any_texture || slopes) && filter_derivs,
                    tangents: uv && (material.normal_texture.is_some() || slopes),
                    light_sums: false,
                }
            }
        },
    }
}

/// Whether `object` (with `material`) is drawn in the transparent pass under `settings`: its
/// opacity is below one, or it reads a diffuse texture some of whose texels have alpha below
/// one.
///
/// ```
/// use nyquist_render::{plan::transparent, Material, Object, RenderSettings};
/// use nyquist_render::glam::{DAffine3, Vec3};
/// use nyquist_geometry::Mesh;
/// use std::sync::Arc;
/// let o = Object { mesh: Arc::new(Mesh::cube()), transform: DAffine3::IDENTITY, material: 0 };
/// let glass = Material::diffuse("glass", Vec3::splat(0.9)).with_opacity(0.3);
/// let s = RenderSettings::new(8, 8);
/// assert!(transparent(&o, &glass, &s));
/// assert!(!transparent(&o, &Material::diffuse("wall", Vec3::ONE), &s));
/// ```
pub fn transparent(object: &Object, material: &Material, settings: &RenderSettings) -> bool {
    material.opacity < 1.0 || reads_kd_alpha(object, material, settings)
}

/// Whether the fragments of `object` take alpha from its diffuse texture: the texture is read
/// and not opaque everywhere.
pub(crate) fn reads_kd_alpha(
    object: &Object,
    material: &Material,
    settings: &RenderSettings,
) -> bool {
    settings.shader != Shader::Normal
        && needs(object, material, settings).uv
        && material.kd_texture.as_ref().is_some_and(|t| !t.is_opaque())
}

/// One buffer a frame allocates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BufferPlan {
    /// What it holds.
    pub name: String,
    /// Its size in bytes.
    pub bytes: usize,
    /// Samples per pixel it stores (1 for per-pixel and per-vertex buffers).
    pub samples: usize,
}

/// One texture a frame reads, and whether its pyramid is built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TexturePlan {
    /// The material's name.
    pub material: String,
    /// `kd`, `ka`, `ks`, `normal`, `height` or `environment`.
    pub slot: &'static str,
    /// Base width in texels.
    pub width: u32,
    /// Base height in texels.
    pub height: u32,
    /// What is built for it besides the base level: the structure the frame's filter reads
    /// (a mip pyramid, a ripmap, a summed-area table), or nothing.
    pub prefilter: Prefilter,
    /// Whether its levels are also kept decoded to float texels ([`decodes`]).
    pub decoded: bool,
    /// Bytes of texel storage, the prefiltered structure and the decoded levels included.
    pub bytes: usize,
}

/// The most bytes of decoded levels ([`decodes`]) a texture may keep: a 256 x 128 texture's
/// pyramid (700 KB) fits, a 256 x 256 one (1.4 MB) does not.
pub const DECODED_TEXTURE_BYTES: usize = 1 << 20;

/// Whether the frame keeps `t`'s levels decoded to float RGBA
/// ([`nyquist_texture::Texture2D::build_decoded`]), read as `slot` through `sampler`: a colour
/// texture (kd, ka, ks, the environment) that the eight-lane sampler filters
/// ([`nyquist_texture::batch::takes_fast_form`]) and whose decoded pyramid is at most
/// [`DECODED_TEXTURE_BYTES`]. The lanes then load each corner's texels instead of gathering
/// them and their sRGB table entries, with the same results; a larger texture keeps its
/// stored texels alone, whose smaller footprint in the caches counts for more than the
/// decode.
pub fn decodes(t: &nyquist_texture::Texture2D, slot: &str, sampler: &Sampler) -> bool {
    matches!(slot, "kd" | "ka" | "ks" | "environment")
        && nyquist_texture::batch::takes_fast_form(t, sampler)
        && t.decoded_bytes(sampler.prefilter() == Prefilter::MipPyramid) <= DECODED_TEXTURE_BYTES
}

/// The plan of a frame: buffers, interpolated attributes, textures and pyramids, passes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Triangles submitted.
    pub triangles: usize,
    /// Buffers and their sizes.
    pub buffers: Vec<BufferPlan>,
    /// Attributes interpolated per fragment, over all objects (sorted, no repeats).
    pub attributes: Vec<Attribute>,
    /// Whether any fragment computes (u, v) derivatives.
    pub uv_derivatives: bool,
    /// Textures read.
    pub textures: Vec<TexturePlan>,
    /// The passes of a frame, in order.
    pub passes: Vec<String>,
    /// What the displacement pass's tessellation produced, when a mesh is displaced as
    /// geometry ([`crate::surface`]); `triangles` counts the triangles after it.
    pub tessellation: Option<crate::surface::TessellationReport>,
    /// The fragment kernel.
    pub kernel: Kernel,
    /// The environment probes rendered before the frame (reflective objects in a scene
    /// without an environment, [`crate::environment`]).
    pub probes: Vec<ProbePlan>,
}

/// One environment probe: a cube map of the scene rendered from an object's centre.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProbePlan {
    /// The object's index in the scene.
    pub object: usize,
    /// Its material's name.
    pub material: String,
    /// Face size in pixels.
    pub size: u32,
    /// Bytes of the six faces (RGBA16F) with their mip pyramids.
    pub bytes: usize,
}

/// The fragment kernel a frame runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Point lights, Blinn-Phong per pixel, one material: the point-light kernel (world
    /// positions from the camera rays, planes per triangle); the string says which lights and
    /// which material.
    PointLight(String),
    /// The general kernel: any materials, lights and shaders; the string says what in the
    /// scene rules the point-light kernel out.
    General(String),
}

impl Kernel {
    /// Whether the point-light kernel runs.
    pub fn is_point_light(&self) -> bool {
        matches!(self, Self::PointLight(_))
    }
}

impl fmt::Display for Kernel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PointLight(what) => write!(f, "point light ({what}; 8 lanes)"),
            Self::General(why) => {
                write!(f, "general (the point-light kernel does not serve {why})")
            }
        }
    }
}

impl Plan {
    /// Total bytes of the buffers.
    pub fn buffer_bytes(&self) -> usize {
        self.buffers.iter().map(|b| b.bytes).sum()
    }

    /// Whether any buffer stores more than one sample per pixel.
    pub fn has_sample_buffer(&self) -> bool {
        self.buffers.iter().any(|b| b.samples > 1)
    }

    /// Whether any texture gets a prefiltered structure (a pyramid, a ripmap or a table).
    pub fn builds_prefilter(&self) -> bool {
        self.textures.iter().any(|t| t.prefilter != Prefilter::None)
    }
}

/// What the frame's filter builds for a texture that an object with `need` reads: nothing when
/// the object has no uv derivatives (every lookup then reads the base level).
fn filter_prefilter(need: &Needs, settings: &RenderSettings) -> Prefilter {
    if need.uv_derivatives {
        settings.filter.prefilter()
    } else {
        Prefilter::None
    }
}

/// The plan `scene` produces under `settings`.
pub(crate) fn make_plan(scene: &Scene, settings: &RenderSettings) -> Plan {
    let kernel = match crate::pipeline::view_projection(scene, settings)
        .map_err(|e| e.to_string())
        .and_then(|vp| crate::pipeline::point::select(scene, settings, vp))
    {
        Ok(params) => Kernel::PointLight(params.describe),
        Err(why) => Kernel::General(why),
    };
    let (w, h) = (settings.width as usize, settings.height as usize);
    let n = settings.samples.get();
    let mut attributes = Vec::new();
    let mut uv_derivatives = false;
    let mut tangents = false;
    let mut light_sums = false;
    let mut textures: Vec<TexturePlan> = Vec::new();
    let mut vertices = 0;
    for o in &scene.objects {
        vertices += o.mesh.vertex_count();
        let Some(m) = scene.materials.get(o.material) else {
            continue;
        };
        let need = needs(o, m, settings);
        for (flag, a) in [
            (need.position, Attribute::Position),
            (need.normal, Attribute::Normal),
            (need.uv, Attribute::Uv),
            (
                need.vertex_color || need.final_color || need.light_sums,
                Attribute::Color,
            ),
        ] {
            if flag && !attributes.contains(&a) {
                attributes.push(a);
            }
        }
        uv_derivatives |= need.uv_derivatives;
        tangents |= need.tangents;
        light_sums |= need.light_sums;
        if !need.uv {
            continue;
        }
        let mut slots: Vec<(&'static str, &nyquist_texture::Texture2D)> = Vec::new();
        let lit = settings.shader.is_lit();
        if let Some(t) = &m.kd_texture {
            slots.push(("kd", t));
        }
        if lit {
            if let Some(t) = &m.ka_texture {
                slots.push(("ka", t));
            }
            if let Some(t) = &m.ks_texture {
                slots.push(("ks", t));
            }
            if let Some(t) = m.normal_texture.as_ref().filter(|_| !need.light_sums) {
                slots.push(("normal", t));
            }
        }
        for (slot, t) in slots {
            if textures
                .iter()
                .any(|p| p.material == m.name && p.slot == slot)
            {
                continue;
            }
            let prefilter = filter_prefilter(&need, settings);
            let decoded = decodes(t, slot, &settings.filter.sampler());
            textures.push(TexturePlan {
                material: m.name.clone(),
                slot,
                width: t.width(),
                height: t.height(),
                prefilter,
                decoded,
                bytes: t.image().byte_size()
                    + t.prefilter_bytes(prefilter)
                    + if decoded {
                        t.decoded_bytes(prefilter == Prefilter::MipPyramid)
                    } else {
                        0
                    },
            });
        }
        let height = match (&m.height, settings.shader, need.light_sums) {
            (Some(hm), Shader::Bump | Shader::Displacement, false) => Some(hm),
            _ => None,
        };
        if let Some(hm) = height.filter(|_| {
            !textures
                .iter()
                .any(|p| p.material == m.name && p.slot.starts_with("height"))
        }) {
            // The general bump reads the slope map (h, dh/du, dh/dv in RGBA32F) through the
            // frame's filter, with its own pyramid when the filter reads one.
            let slopes = crate::surface::reads_slopes(m, settings);
            let prefilter = if slopes {
                filter_prefilter(&need, settings)
            } else {
                Prefilter::None
            };
            let slope_bytes = if slopes {
                let (w, h) = (hm.width(), hm.height());
                16 * w as usize * h as usize
                    + nyquist_texture::texture::prefilter_bytes(w, h, 16, prefilter)
            } else {
                0
            };
            textures.push(TexturePlan {
                material: m.name.clone(),
                slot: if slopes {
                    "height (+ slope map)"
                } else {
                    "height"
                },
                width: hm.width(),
                height: hm.height(),
                prefilter,
                decoded: false,
                bytes: hm.image().byte_size() + slope_bytes,
            });
        }
    }
    if let Some(env) = &scene.environment {
        // A cube map counts as its six faces stacked (the kind is in the passes).
        let (width, height) = match env {
            crate::EnvironmentMap::LatLong(m) => (m.texture().width(), m.texture().height()),
            crate::EnvironmentMap::Cube(c) => (c.size(), c.size() * 6),
        };
        textures.push(TexturePlan {
            material: "scene".into(),
            slot: "environment",
            width,
            height,
            prefilter: Prefilter::MipPyramid,
            decoded: env.decodes(),
            bytes: env.bytes(),
        });
    }
    let reflective: Vec<&str> = {
        let mut names: Vec<&str> = Vec::new();
        for o in &scene.objects {
            if let Some(m) = scene.materials.get(o.material)
                && crate::environment::reflection_drawn(m, settings)
                && !names.contains(&m.name.as_str())
            {
                names.push(&m.name);
            }
        }
        names
    };
    let probes: Vec<ProbePlan> = crate::environment::probe_objects(scene, settings)
        .into_iter()
        .map(|i| {
            let size = settings.probe_size;
            let face = 8 * size as usize * size as usize;
            ProbePlan {
                object: i,
                material: scene.materials[scene.objects[i].material].name.clone(),
                size,
                bytes: 6
                    * (face
                        + nyquist_texture::texture::prefilter_bytes(
                            size,
                            size,
                            8,
                            Prefilter::MipPyramid,
                        )),
            }
        })
        .collect();
    attributes.sort_by_key(|a| *a as u8);
    let triangles = scene.triangle_count();
    let see_through: Vec<&str> = scene
        .objects
        .iter()
        .filter_map(|o| {
            let m = scene.materials.get(o.material)?;
            transparent(o, m, settings).then_some(m.name.as_str())
        })
        .collect();
    // The transparent pass reads the opaque samples' depths and triangles after the bands.
    let whole_frame = settings.depth_image || !see_through.is_empty();
    let stride = w.div_ceil(8) * 8 + 8;
    // Without a depth image the samples live in one band per thread (the rasterizer's
    // transient storage); with one, in a frame-sized buffer kept between frames.
    let sample_rows = if whole_frame {
        h
    } else {
        let threads = match settings.threads {
            0 => std::thread::available_parallelism().map_or(1, usize::from),
            t => t,
        };
        (nyquist_raster::band_rows(settings.samples) * threads).min(h)
    };
    let mut buffers = vec![
        BufferPlan {
            name: format!(
                "depth ({:?}) + triangle id, {n} sample(s) per pixel, {}",
                settings.depth_format,
                if settings.depth_image {
                    "for the whole frame (the depth image reads it)".to_owned()
                } else if whole_frame {
                    "for the whole frame (the transparent pass reads it)".to_owned()
                } else {
                    format!(
                        "one band of {} rows per thread",
                        nyquist_raster::band_rows(settings.samples)
                    )
                }
            ),
            bytes: stride * sample_rows * n * 8,
            samples: n,
        },
        match settings.output {
            crate::settings::OutputFormat::Linear => BufferPlan {
                name: "resolved color, linear RGBA f32".into(),
                bytes: w * h * 16,
                samples: 1,
            },
            crate::settings::OutputFormat::Rgba8 => BufferPlan {
                name: "resolved color, RGBA8 (encoded by each band)".into(),
                bytes: w * h * 4,
                samples: 1,
            },
        },
        BufferPlan {
            name: "window-space vertices (+ clipped ones)".into(),
            bytes: vertices * 16,
            samples: 1,
        },
        BufferPlan {
            name: "per-triangle varyings record".into(),
            bytes: triangles
                * if kernel.is_point_light() {
                    std::mem::size_of::<crate::pipeline::point::Record>()
                } else {
                    std::mem::size_of::<crate::pipeline::VaryingsSize>()
                },
            samples: 1,
        },
    ];
    if tangents {
        buffers.push(BufferPlan {
            name: "per-triangle tangent frames dP/du, dP/dv (normal maps, general bump)".into(),
            bytes: triangles * 72,
            samples: 1,
        });
    }
    if settings.shader != Shader::Unlit {
        buffers.push(BufferPlan {
            name: "world-space vertex attributes".into(),
            bytes: vertices * 24,
            samples: 1,
        });
    }
    let mut passes = vec![
        "vertex stage (model-view-projection, world position and normal)".to_owned(),
        "clip (w, near, far planes; guard band) and viewport".to_owned(),
    ];
    passes.push(match settings.visibility {
        crate::settings::Visibility::ZBuffer => {
            "per band: clear, setup and binning, coverage and depth test".to_owned()
        }
        crate::settings::Visibility::Painter => "painter's algorithm: triangles sorted back to \
             front by centroid depth; per band: clear, setup and binning, coverage, no depth test"
            .to_owned(),
    });
    passes.push(match (n, settings.antialias) {
        (1, _) => "per band: fragment stage, one shade per pixel".to_owned(),
        (_, Antialias::Msaa) => {
            format!("per band: fragment stage, one shade per pixel per triangle ({n}x MSAA), box resolve")
        }
        (_, Antialias::Ssaa) => {
            format!("per band: fragment stage, one shade per sample ({n}x SSAA), box resolve")
        }
    });
    if settings.shader.is_lit() && settings.cull != nyquist_raster::CullMode::Back {
        passes.push(match settings.lighting {
            crate::settings::Lighting::TwoSided => "back faces lit two-sided: a triangle seen \
                 from behind by its winding and its normals is lit with its normals turned \
                 towards the viewer"
                .to_owned(),
            crate::settings::Lighting::OneSided => {
                "back faces lit one-sided: every triangle lit with its normals as they are"
                    .to_owned()
            }
        });
    }
    if !see_through.is_empty() {
        let mut names = see_through.clone();
        names.dedup();
        passes.push(format!(
            "transparent pass ({} object(s): {}): fragments depth-tested against the opaque \
             samples without writing depth, {}, blended \"over\" per sample and resolved again \
             where touched; 16 bytes per fragment, at most {:.0} MiB",
            see_through.len(),
            names.join(", "),
            match settings.transparency {
                crate::settings::Transparency::Sorted =>
                    "triangles sorted back to front by centroid depth",
                crate::settings::Transparency::Exact =>
                    "each sample's fragments sorted by their depths (A-buffer)",
            },
            settings.transparency_budget as f64 / 1048576.0
        ));
    }
    if light_sums {
        passes.insert(
            passes.len() - 1,
            format!(
                "per triangle: {} as diffuse and specular sums (textured materials; the \
                 textures' coefficients multiply them per pixel)",
                match settings.frequency {
                    ShadingFrequency::Gouraud => "lighting per vertex (Gouraud)",
                    _ => "lighting per face (flat)",
                }
            ),
        );
    }
    if let crate::settings::PostProcess::Fxaa(f) = settings.post {
        passes.push(format!(
            "post-process: FXAA 3.11 quality (preset {:?}) on the linear image",
            f.preset
        ));
    }
    if let Some(env) = &scene.environment {
        passes.push(format!(
            "environment map ({}) where no triangle is drawn (trilinear, per-pixel ray footprint)",
            env.describe()
        ));
    }
    if !reflective.is_empty() && (scene.environment.is_some() || !probes.is_empty()) {
        passes.insert(
            passes.len() - usize::from(scene.environment.is_some()),
            format!(
                "reflections of {} (one fragment at a time): {} along the reflected view \
                 vector, trilinear with the footprint of R at x + 1 and y + 1",
                reflective.join(", "),
                if scene.environment.is_some() {
                    "the environment"
                } else {
                    "each object's probe"
                }
            ),
        );
    }
    for p in probes.iter().rev() {
        passes.insert(
            0,
            format!(
                "environment probe of object {} ('{}'): the scene without it rendered in six \
                 90-degree views of {}x{} ({} pixels) from its centre, a cube map of {} B",
                p.object,
                p.material,
                p.size,
                p.size,
                6 * p.size as usize * p.size as usize,
                p.bytes
            ),
        );
    }
    let mut built: Vec<&str> = Vec::new();
    for t in &textures {
        let name = match t.prefilter {
            Prefilter::None => continue,
            Prefilter::MipPyramid => "mip pyramids",
            Prefilter::Ripmap => "ripmaps",
            Prefilter::SummedAreaTable => "summed-area tables",
        };
        if !built.contains(&name) {
            built.push(name);
        }
    }
    if textures.iter().any(|t| t.decoded) {
        built.push("float copies of the small colour textures' levels");
    }
    if !built.is_empty() {
        passes.insert(
            0,
            format!("build {} (once per texture, kept)", built.join(" and ")),
        );
    }
    Plan {
        kernel,
        width: settings.width,
        height: settings.height,
        triangles,
        buffers,
        attributes,
        uv_derivatives,
        textures,
        passes,
        tessellation: None,
        probes,
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "plan: {}x{}, {} triangles",
            self.width, self.height, self.triangles
        )?;
        writeln!(
            f,
            "buffers ({:.2} MiB):",
            self.buffer_bytes() as f64 / 1048576.0
        )?;
        for b in &self.buffers {
            writeln!(f, "  {:>12} B  {}", b.bytes, b.name)?;
        }
        let names: Vec<String> = self.attributes.iter().map(ToString::to_string).collect();
        writeln!(
            f,
            "interpolated per fragment: {}{}",
            if names.is_empty() {
                "nothing".to_owned()
            } else {
                names.join(", ")
            },
            if self.uv_derivatives {
                " (+ analytic uv derivatives)"
            } else {
                ""
            }
        )?;
        if self.textures.is_empty() {
            writeln!(f, "textures: none")?;
        } else {
            writeln!(f, "textures:")?;
        }
        for t in &self.textures {
            writeln!(
                f,
                "  {}.{}: {}x{}, {} B, {}{}",
                t.material,
                t.slot,
                t.width,
                t.height,
                t.bytes,
                match t.prefilter {
                    Prefilter::None => "base level only".to_owned(),
                    p => format!("{} built", p.name()),
                },
                if t.decoded {
                    ", levels decoded to float texels"
                } else {
                    ""
                }
            )?;
        }
        if let Some(t) = &self.tessellation {
            writeln!(
                f,
                "tessellation: {} object(s), {} -> {} triangles",
                t.objects, t.triangles_before, t.triangles_after
            )?;
        }
        writeln!(f, "fragment kernel: {}", self.kernel)?;
        writeln!(f, "passes:")?;
        for (i, p) in self.passes.iter().enumerate() {
            writeln!(f, "  {}. {p}", i + 1)?;
        }
        Ok(())
    }
}
