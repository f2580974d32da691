//! Surface detail in the renderer: how height maps and normal maps change a frame.
//!
//! In: materials with a height map or a tangent-space normal map, the [`Shader`] and
//! [`SurfaceSettings`]. Out: perturbed normals in the fragment stage (bump and normal mapping),
//! or, for [`Shader::Displacement`] with [`SurfaceMethod::General`], a geometry pass before the
//! vertex stage that tessellates and displaces the meshes.
//!
//! Two variants, chosen by [`SurfaceSettings::method`]:
//!
//! - [`SurfaceMethod::Course`]: GAMES101's formulas exactly ([`crate::pipeline::bump`]): the
//!   tangent from the normal alone, `kh kn` times one-texel forward differences of the base
//!   level, and "displacement" that only moves the shaded point. It reproduces the course's
//!   images and shimmers under minification, as the course's does.
//! - [`SurfaceMethod::General`] (the default): the mesh's tangent frames with their scale
//!   ([`nyquist_geometry::Mesh::uv_derivatives`], `dP/du` and `dP/dv` per vertex, mirrored
//!   charts included), slopes per unit of uv from the height map's texel spacing, filtered by
//!   the same sampler and LOD as the colour textures ([`nyquist_texture::surface::SlopeMap`]),
//!   and displacement as real geometry: the mesh is refined until its edges are at most
//!   `max_edge_px` pixels long on screen, displaced along its normals by `scale h(u, v)`, and
//!   its normals recomputed from the displaced faces ([`nyquist_geometry::displace`]). The
//!   triangles it produced are in the [`Plan`] (`--explain`).
//!
//! Normal maps always use the mesh's frame ([`nyquist_texture::surface::tangent_frame`]), in
//! the material's [`NormalMapConvention`].

use crate::error::RenderError;
use crate::plan::{Needs, Plan};
use crate::scene::{Material, Scene};
use crate::settings::{RenderSettings, Shader};
use nyquist_geometry::Mesh;
use nyquist_geometry::displace::{displace, snap_coincident};
use nyquist_geometry::tessellate::{
    AdaptiveOptions, subdivide_adaptive, subdivide_adaptive_in_view,
};
use nyquist_math::glam::{DMat4, Vec2, Vec3};
use nyquist_texture::surface::{NormalMapConvention, bump_normal, normal_from_tangent_space};
use nyquist_texture::{Derivatives, HeightMap, Sampler};
use std::sync::Arc;

/// Which formulas bump, normal and displacement mapping use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SurfaceMethod {
    /// The course's exact formulas (fragment-stage bump and "displacement", `kh`, `kn`).
    Course,
    /// Mesh tangent frames, texel spacing, filtered slopes; displacement as tessellated geometry.
    #[default]
    General,
}

impl SurfaceMethod {
    /// `course` or `general`.
    ///
    /// ```
    /// use nyquist_render::surface::SurfaceMethod;
    /// assert_eq!(SurfaceMethod::parse("course"), Some(SurfaceMethod::Course));
    /// assert_eq!(SurfaceMethod::parse("other"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "course" => Some(Self::Course),
            "general" => Some(Self::General),
            _ => None,
        }
    }
}

/// How surface detail is rendered.
///
/// ```
/// use nyquist_render::surface::{SurfaceMethod, SurfaceSettings};
/// let s = SurfaceSettings::default();
/// assert_eq!(s.method, SurfaceMethod::General);
/// assert_eq!(s.tessellation.max_edge_px, 4.0);
/// assert_eq!(SurfaceSettings::course().method, SurfaceMethod::Course);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceSettings {
    /// The course's formulas or the general ones.
    pub method: SurfaceMethod,
    /// Dynamic tessellation for general displacement: edges longer than `max_edge_px` on
    /// screen are split, at most `max_levels` times.
    pub tessellation: AdaptiveOptions,
}

impl Default for SurfaceSettings {
    /// General, edges of at most 4 px, at most 8 levels.
    fn default() -> Self {
        Self {
            method: SurfaceMethod::General,
            tessellation: AdaptiveOptions {
                max_edge_px: 4.0,
                max_levels: 8,
            },
        }
    }
}

impl SurfaceSettings {
    /// The course's variant (for reproducing GAMES101's images).
    pub fn course() -> Self {
        Self {
            method: SurfaceMethod::Course,
            ..Self::default()
        }
    }

    /// The general variant with edges of at most `max_edge_px` pixels after tessellation.
    pub fn general(max_edge_px: f32) -> Self {
        let mut s = Self::default();
        s.tessellation.max_edge_px = max_edge_px;
        s
    }
}

/// What the displacement pass did to a frame's geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TessellationReport {
    /// Objects tessellated and displaced.
    pub objects: usize,
    /// Their triangles before tessellation.
    pub triangles_before: usize,
    /// Their triangles after.
    pub triangles_after: usize,
}

/// Whether `material` is displaced as geometry under `settings`.
pub(crate) fn displaces_geometry(material: &Material, settings: &RenderSettings) -> bool {
    settings.shader == Shader::Displacement
        && settings.surface.method == SurfaceMethod::General
        && material.height.is_some()
}

/// Whether the fragment stage reads the height map's filtered slopes (general bump).
pub(crate) fn reads_slopes(material: &Material, settings: &RenderSettings) -> bool {
    settings.shader == Shader::Bump
        && settings.surface.method == SurfaceMethod::General
        && material.height.is_some()
}

/// Builds, outside the per-band work, the slope map (and what its filter reads) a frame will
/// read.
pub(crate) fn prepare(material: &Material, need: &Needs, settings: &RenderSettings) {
    if let Some(hm) = &material.height
        && (reads_slopes(material, settings) || displaces_geometry(material, settings))
    {
        let slopes = hm.slopes();
        if need.uv_derivatives {
            slopes.texture().prepare(settings.filter.prefilter());
        }
    }
}

/// Per-vertex world-space `[dP/du, dP/dv]` of `mesh` under `model`, divided by the world length
/// of one object unit of displacement along the normal, so that the fragment stage's bump,
/// which works in world space with heights in object units (`BumpParams::scale`), tilts
/// exactly as much as the displaced geometry does. That length is `1 / |M^-T n|` for a unit
/// object normal `n` (the displacement `M n` projected on the world normal `M^-T n / |M^-T n|`);
/// under a uniform scale `s` it is `s`. Directions are unchanged, so normal maps read the same
/// frame. `None` without uvs.
pub(crate) fn world_tangent_frames(
    mesh: &Mesh,
    normals: &[Vec3],
    model: &nyquist_math::glam::Affine3A,
) -> Option<Vec<[Vec3; 2]>> {
    let frames = mesh.uv_derivatives()?;
    let inverse_transpose = model.matrix3.inverse().transpose();
    Some(
        frames
            .iter()
            .zip(normals)
            .map(|([du, dv], n)| {
                let per_unit = inverse_transpose
                    .mul_vec3a(n.normalize_or_zero().into())
                    .length();
                let k = if per_unit.is_finite() && per_unit > 0.0 {
                    per_unit
                } else {
                    1.0
                };
                [
                    model.transform_vector3(*du) * k,
                    model.transform_vector3(*dv) * k,
                ]
            })
            .collect(),
    )
}

/// The general bump-mapped normal at a fragment: slopes of `scale h` filtered like the colour
/// textures, on the interpolated frame `dpdu`, `dpdv` (world space).
#[allow(clippy::too_many_arguments)]
pub(crate) fn general_bump(
    heights: &HeightMap,
    scale: f32,
    sampler: &Sampler,
    uv: Vec2,
    duv: Derivatives,
    n: Vec3,
    dpdu: Vec3,
    dpdv: Vec3,
) -> Vec3 {
    let s = heights.slopes().sample(sampler, uv, duv);
    bump_normal(n, dpdu, dpdv, scale * s.du, scale * s.dv)
}

/// The normal a normal-map texel `texel` (filtered, in `[0, 1]`) gives on the frame.
pub(crate) fn mapped_normal(
    texel: Vec3,
    convention: NormalMapConvention,
    n: Vec3,
    dpdu: Vec3,
    dpdv: Vec3,
) -> Vec3 {
    normal_from_tangent_space(n, dpdu, dpdv, convention.decode(texel))
}

/// Tessellates `mesh` until its edges are at most `options.max_edge_px` long under `project`
/// (object space to window pixels, `None` behind the eye; with a `window` rectangle, edges
/// wholly beyond one of its sides, widened by [`offscreen_margin`], are left alone), then displaces it by
/// `scale h(u, v)` along its normals (heights read bilinearly from the base level, repeat
/// wrapping: a function of uv alone, so copies of a vertex agree). Near-coincident vertices are
/// snapped together first, so seams and poles stay closed.
///
/// ```
/// use nyquist_render::surface::tessellate_and_displace;
/// use nyquist_geometry::{tessellate::AdaptiveOptions, Mesh};
/// use nyquist_texture::{HeightMap, HeightSource, Image2D, TexelFormat};
/// use nyquist_render::glam::{Vec2, Vec3, Vec4};
/// let bumps = Image2D::from_fn(8, 8, TexelFormat::R32F, |x, y| Vec4::splat(((x + y) % 2) as f32)).unwrap();
/// let heights = HeightMap::from_image(&bumps, HeightSource::Red);
/// let project = |p: Vec3| Some(Vec2::new(p.x, p.y) * 100.0);
/// let options = AdaptiveOptions { max_edge_px: 10.0, max_levels: 8 };
/// let sphere = Mesh::uv_sphere(16, 8).unwrap();
/// let out = tessellate_and_displace(&sphere, &heights, 0.1, project, None, options).unwrap();
/// assert!(out.triangle_count() > 10 * sphere.triangle_count());
/// // Midpoints lie inside the coarse sphere (on its chords and faces), then move out <= 0.1.
/// let radii: Vec<f32> = out.positions().iter().map(|p| p.length()).collect();
/// assert!(radii.iter().all(|&r| r > 0.9 && r < 1.1001));
/// assert!(radii.iter().any(|&r| r > 1.04));
/// ```
pub fn tessellate_and_displace(
    mesh: &Mesh,
    heights: &HeightMap,
    scale: f32,
    project: impl Fn(Vec3) -> Option<Vec2>,
    window: Option<(Vec2, Vec2)>,
    options: AdaptiveOptions,
) -> Result<Mesh, RenderError> {
    let err = |e: nyquist_geometry::MeshError| RenderError::Scene(format!("displacement: {e}"));
    let mut base = snap_coincident(mesh, 1e-6);
    if base.normals().is_none() {
        base = base.with_computed_normals(nyquist_geometry::normals::NormalWeighting::Angle);
    }
    let fine = match window {
        Some(w) => subdivide_adaptive_in_view(base, project, w, offscreen_margin(options), options),
        None => subdivide_adaptive(base, project, options),
    }
    .map_err(err)?;
    let texture = heights.slopes().texture();
    displace(&fine, |uv| scale * texture.sample_bilinear(uv).x).map_err(err)
}

/// How far beyond the window edges are still refined: displacement can move geometry into
/// view, and a border pixel's triangles should not be coarser than the rest. Four times the
/// longest edge, at least 32 px.
pub fn offscreen_margin(options: AdaptiveOptions) -> f32 {
    (4.0 * options.max_edge_px).max(32.0)
}

/// The scene with its displaced objects tessellated and displaced for this view, and what that
/// did; `scene: None` when no object is displaced as geometry.
pub(crate) struct Displaced {
    pub(crate) scene: Option<Scene>,
    pub(crate) report: Option<TessellationReport>,
}

/// The general displacement pass over a whole scene (see the module docs).
pub(crate) fn displace_scene(
    scene: &Scene,
    settings: &RenderSettings,
) -> Result<Displaced, RenderError> {
    let displaced: Vec<usize> = scene
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| {
            o.mesh.uvs().is_some()
                && scene
                    .materials
                    .get(o.material)
                    .is_some_and(|m| displaces_geometry(m, settings))
        })
        .map(|(i, _)| i)
        .collect();
    if displaced.is_empty() {
        return Ok(Displaced {
            scene: None,
            report: None,
        });
    }
    let (w, h) = (settings.width as f32, settings.height as f32);
    let view_proj = scene
        .camera
        .projection_f64(f64::from(w) / f64::from(h), settings.reversed_depth)?
        * DMat4::from(scene.camera.view_f64()?);
    // An orthographic camera's w is 1 everywhere: nothing is behind it.
    let w_min = if scene.camera.is_orthographic() {
        0.0
    } else {
        scene.camera.near * 0.5
    };
    let mut out = scene.clone();
    let mut report = TessellationReport {
        objects: displaced.len(),
        triangles_before: 0,
        triangles_after: 0,
    };
    for i in displaced {
        let o = &scene.objects[i];
        let m = &scene.materials[o.material];
        let Some(heights) = &m.height else { continue };
        let mvp = (view_proj * DMat4::from(o.transform)).as_mat4();
        let project = |p: Vec3| {
            let c = mvp * p.extend(1.0);
            (c.w > w_min)
                .then(|| Vec2::new((c.x / c.w + 1.0) * w * 0.5, (1.0 - c.y / c.w) * h * 0.5))
        };
        let mesh = tessellate_and_displace(
            &o.mesh,
            heights,
            m.bump.scale,
            project,
            Some((Vec2::ZERO, Vec2::new(w, h))),
            settings.surface.tessellation,
        )?;
        report.triangles_before += o.mesh.triangle_count();
        report.triangles_after += mesh.triangle_count();
        out.objects[i].mesh = Arc::new(mesh);
    }
    Ok(Displaced {
        scene: Some(out),
        report: Some(report),
    })
}

/// Records the displacement pass in the plan.
pub(crate) fn annotate(
    plan: &mut Plan,
    report: Option<TessellationReport>,
    settings: &RenderSettings,
) {
    if let Some(r) = report {
        plan.passes.insert(
            0,
            format!(
                "tessellate {} displaced object(s) to edges <= {} px on screen and displace \
                 ({} -> {} triangles)",
                r.objects,
                settings.surface.tessellation.max_edge_px,
                r.triangles_before,
                r.triangles_after
            ),
        );
    }
    plan.tessellation = report;
}

/// A procedural height map for tests and examples: a `columns x rows` grid of smooth round
/// bumps, `h = (1 + cos(pi min(r, 1))) / 2` with `r` the distance from the cell's centre in
/// units of 0.4 cell, in `[0, 1]` (0 between the bumps). `width x height` texels, stored R32F.
///
/// # Errors
///
/// [`RenderError::Scene`] for a zero size or zero cells.
///
/// ```
/// use nyquist_render::surface::bump_grid;
/// let h = bump_grid(64, 32, 8, 4).unwrap();
/// assert!(h.h(1.0 / 16.0, 1.0 / 8.0) > 0.85); // a bump's centre (between texel centres)
/// assert_eq!(h.h(0.0, 0.0), 0.0); // between bumps
/// ```
pub fn bump_grid(
    width: u32,
    height: u32,
    columns: u32,
    rows: u32,
) -> Result<HeightMap, RenderError> {
    if columns == 0 || rows == 0 {
        return Err(RenderError::Scene(format!(
            "bump grid of {columns} x {rows} cells: need at least one each way"
        )));
    }
    let img = nyquist_texture::Image2D::from_fn(
        width,
        height,
        nyquist_texture::TexelFormat::R32F,
        |x, y| {
            let cx = (x as f32 + 0.5) / width as f32 * columns as f32;
            let cy = (y as f32 + 0.5) / height as f32 * rows as f32;
            let d = Vec2::new(cx.fract() - 0.5, cy.fract() - 0.5) / 0.4;
            let r = d.length().min(1.0);
            nyquist_math::glam::Vec4::splat((1.0 + (std::f32::consts::PI * r).cos()) * 0.5)
        },
    )
    .map_err(|e| RenderError::Scene(format!("bump grid: {e}")))?;
    Ok(HeightMap::from_image(
        &img,
        nyquist_texture::HeightSource::Red,
    ))
}
