//! OBJ and MTL loading through tobj, with the checks real files need.
//!
//! In: an `.obj` path. Out: a [`Model`] (meshes with their material index, and the materials with
//! their textures loaded), or a [`RenderError`] naming the file and line.
//!
//! - Polygons are triangulated (fans), negative (relative) indices resolved, CRLF line endings
//!   accepted (tobj reads lines with `BufRead::lines`, which strips `\r\n`).
//! - Before tobj parses the file, a line-by-line pass checks what tobj would not report with a
//!   line number: vertex coordinates that do not parse or are not finite, face indices that are
//!   zero or refer past the vertices defined so far, and files with no face at all.
//! - Normals are computed when the file has none: angle-weighted, welded by the file's position
//!   index within a crease angle (default 60 degrees) and the smoothing groups (`weld`).
//! - `map_Kd` is multiplied by `Kd` (1 where the material has no `Kd`).
//! - Texture paths in the MTL are resolved relative to the MTL file, with backslashes read as
//!   separators and each path component matched case-insensitively when the exact name does not
//!   exist (files made on Windows name `Texture.PNG` what the disk holds as `texture.png`).
//!   Options before the file name (`-bm 0.5 bump.png`) are skipped.

use crate::error::RenderError;
use crate::input::Loader;
use crate::scene::{Camera, Material, Scene};
use crate::warning::{Warning, inconsistent_edges};
use nyquist_geometry::Mesh;
use nyquist_geometry::normals::NormalWeighting;
use nyquist_math::glam::{Affine3A, Vec2, Vec3};
use nyquist_shade::Light;
use nyquist_texture::{ColorSpace, HeightSource, Texture2D};
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod weld;

/// A loaded OBJ: meshes (each with the index of its material) and the materials.
#[derive(Clone, Debug)]
pub struct Model {
    /// The meshes and their material indices into [`Model::materials`].
    pub meshes: Vec<(Mesh, usize)>,
    /// The materials; the last one is the default for faces without a material.
    pub materials: Vec<Material>,
    /// What the loader did other than what the files ask ([`crate::warning`]): `mtllib`
    /// without `usemtl`, inconsistent winding.
    pub warnings: Vec<Warning>,
}

fn parse_err(path: &Path, line: Option<usize>, message: impl Into<String>) -> RenderError {
    RenderError::Parse {
        path: path.to_owned(),
        line,
        message: message.into(),
    }
}

/// The largest vertex coordinate accepted: beyond it, framing the model (its distance
/// squared, its lights' intensity) overflows f32.
pub const MAX_COORDINATE: f32 = 1e16;

/// "3 vertices are", "1 normal is", "no texture coordinates are".
fn defined(count: i64, what: &str) -> String {
    let plural = match what {
        "vertex" => "vertices".to_owned(),
        w => format!("{w}s"),
    };
    match count {
        0 => format!("no {plural} are"),
        1 => format!("only 1 {what} is"),
        n => format!("only {n} {plural} are"),
    }
}

/// The line-by-line checks (see the module docs).
fn check_obj_text(path: &Path, text: &str) -> Result<(), RenderError> {
    let (mut v, mut vt, mut vn, mut faces) = (0i64, 0i64, 0i64, 0usize);
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let mut tokens = raw.split_whitespace();
        match tokens.next() {
            Some("v") => {
                for k in 0..3 {
                    let Some(t) = tokens.next() else {
                        return Err(parse_err(
                            path,
                            Some(line),
                            "vertex with fewer than 3 coordinates",
                        ));
                    };
                    let x: f32 = t.parse().map_err(|_| {
                        parse_err(
                            path,
                            Some(line),
                            format!("vertex coordinate '{t}' is not a number"),
                        )
                    })?;
                    if x.is_finite() && x.abs() > MAX_COORDINATE {
                        return Err(parse_err(
                            path,
                            Some(line),
                            format!(
                                "vertex coordinate {} = {t} is too large (at most {MAX_COORDINATE:e} in magnitude)",
                                ["x", "y", "z"][k]
                            ),
                        ));
                    }
                    if !x.is_finite() {
                        return Err(parse_err(
                            path,
                            Some(line),
                            format!(
                                "vertex coordinate {} is '{t}', not a finite number",
                                ["x", "y", "z"][k]
                            ),
                        ));
                    }
                }
                v += 1;
            }
            Some("vt") => vt += 1,
            Some("vn") => vn += 1,
            Some("f") => {
                let mut corners = 0;
                for t in tokens {
                    corners += 1;
                    for (slot, part) in t.split('/').enumerate().take(3) {
                        let (count, what) =
                            [(v, "vertex"), (vt, "texture coordinate"), (vn, "normal")][slot];
                        if part.is_empty() && slot > 0 {
                            continue;
                        }
                        let idx: i64 = part.parse().map_err(|_| {
                            parse_err(
                                path,
                                Some(line),
                                format!("face index '{part}' is not an integer"),
                            )
                        })?;
                        let resolved = if idx < 0 { count + idx + 1 } else { idx };
                        if idx == 0 || resolved < 1 || resolved > count {
                            return Err(parse_err(
                                path,
                                Some(line),
                                format!(
                                    "face refers to {what} {idx}, but {} defined before this line",
                                    defined(count, what)
                                ),
                            ));
                        }
                    }
                }
                if corners < 3 {
                    return Err(parse_err(
                        path,
                        Some(line),
                        format!(
                            "face with {corners} corner{} (needs 3 or more)",
                            if corners == 1 { "" } else { "s" }
                        ),
                    ));
                }
                faces += 1;
            }
            _ => {}
        }
    }
    if faces == 0 {
        return Err(parse_err(
            path,
            None,
            "no faces: the file has nothing to render",
        ));
    }
    Ok(())
}

/// Resolve `rel` under `dir`, matching each component case-insensitively when the exact path
/// does not exist. Backslashes count as separators.
///
/// ```
/// use nyquist_render::obj::resolve_case_insensitive;
/// let dir = std::env::temp_dir().join(format!("nyquist-doc-{}", std::process::id()));
/// std::fs::create_dir_all(dir.join("Tex")).unwrap();
/// std::fs::write(dir.join("Tex").join("a.png"), b"x").unwrap();
/// assert_eq!(resolve_case_insensitive(&dir, "tex\\A.PNG"), Some(dir.join("Tex").join("a.png")));
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn resolve_case_insensitive(dir: &Path, rel: &str) -> Option<PathBuf> {
    let rel = rel.replace('\\', "/");
    let exact = dir.join(&rel);
    if exact.exists() {
        return Some(exact);
    }
    let mut cur = dir.to_path_buf();
    for comp in rel.split('/').filter(|c| !c.is_empty() && *c != ".") {
        if comp == ".." {
            cur.pop();
            continue;
        }
        let direct = cur.join(comp);
        if direct.exists() {
            cur = direct;
            continue;
        }
        let found = std::fs::read_dir(&cur)
            .ok()?
            .filter_map(Result::ok)
            .find(|e| {
                e.file_name()
                    .to_str()
                    .is_some_and(|n| n.eq_ignore_ascii_case(comp))
            })?;
        cur = found.path();
    }
    Some(cur)
}

/// Where the texture `name` named in an MTL in `dir` is: the path resolved case-insensitively,
/// or else (absolute paths from the author's machine, such as `C:\Users\..\wood.jpg`) the
/// bare file name in `dir`; the plain join when neither exists, for the error message.
fn resolve_texture(dir: &Path, name: &str) -> PathBuf {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    resolve_case_insensitive(dir, name)
        .or_else(|| resolve_case_insensitive(dir, base))
        .unwrap_or_else(|| dir.join(name.replace('\\', "/")))
}

/// The file name of an MTL map statement, without its options (`-bm 0.5 bump.png`).
fn map_file_name(spec: &str) -> &str {
    let spec = spec.trim();
    if spec.starts_with('-') {
        spec.split_whitespace().last().unwrap_or(spec)
    } else {
        spec
    }
}

/// Loads textures once per path.
struct TextureCache<'a> {
    loader: &'a Loader,
    color: ColorSpace,
    loaded: HashMap<(PathBuf, bool), Arc<Texture2D>>,
}

impl TextureCache<'_> {
    fn texture(
        &mut self,
        dir: &Path,
        spec: &str,
        referenced_by: &Path,
        linear: bool,
    ) -> Result<Arc<Texture2D>, RenderError> {
        let path = resolve_texture(dir, map_file_name(spec));
        if let Some(t) = self.loaded.get(&(path.clone(), linear)) {
            return Ok(t.clone());
        }
        let space = if linear {
            ColorSpace::Linear
        } else {
            self.color
        };
        let t =
            Arc::new(
                self.loader
                    .texture(&path, space)
                    .map_err(|source| RenderError::Texture {
                        path: path.clone(),
                        referenced_by: referenced_by.to_owned(),
                        source: Box::new(source),
                    })?,
            );
        self.loaded.insert((path, linear), t.clone());
        Ok(t)
    }
}

/// How [`load_obj_with`] reads a file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjOptions {
    /// Computed normals (for meshes without their own) weld the faces at a position whose
    /// normals lie within this angle of each other, in degrees: 0 is faceted, 180 welds every
    /// face at a position. Default 60.
    pub crease_angle: f32,
}

impl Default for ObjOptions {
    fn default() -> Self {
        Self { crease_angle: 60.0 }
    }
}

/// Load an OBJ file and its materials with the default [`ObjOptions`]. `color` is the color
/// space of 8-bit diffuse and specular textures ([`ColorSpace::Srgb`] normally,
/// [`ColorSpace::Linear`] to do as the course does).
pub fn load_obj(path: &Path, color: ColorSpace) -> Result<Model, RenderError> {
    load_obj_in(path, color, &Loader::default(), ObjOptions::default())
}

/// Load an OBJ file and its materials (see [`load_obj`]) with these options.
pub fn load_obj_with(
    path: &Path,
    color: ColorSpace,
    options: ObjOptions,
) -> Result<Model, RenderError> {
    load_obj_in(path, color, &Loader::default(), options)
}

/// [`load_obj_with`] through `loader`: its files read as text by [`Loader::read_text`]
/// (byte-order mark dropped, every line UTF-8, MTL checked by [`crate::mtl::check_mtl_text`]),
/// its textures decoded within the loader's memory budget.
///
/// Missing normals are computed per corner by the file's position index (its `v` lines),
/// across uv seams and across `o` / `g` / `usemtl` meshes, over the faces within
/// [`ObjOptions::crease_angle`] and in the same smoothing group (`s`); a vertex on a sharper
/// crease is split. MTL `map_Kd` is multiplied by `Kd` ([`Material::kd_texture_factor`]).
pub fn load_obj_in(
    path: &Path,
    color: ColorSpace,
    loader: &Loader,
    options: ObjOptions,
) -> Result<Model, RenderError> {
    if !(0.0..=180.0).contains(&options.crease_angle) {
        return Err(parse_err(
            path,
            None,
            format!(
                "crease angle {} is not a number of degrees in [0, 180]",
                options.crease_angle
            ),
        ));
    }
    let text = loader.read_text(path)?;
    let bytes = text.as_bytes();
    check_obj_text(path, &text)?;
    let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let mtl_files: RefCell<Vec<(PathBuf, Vec<String>)>> = RefCell::new(Vec::new());
    let mtl_error: RefCell<Option<RenderError>> = RefCell::new(None);
    let load_options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(bytes);
    let (models, materials) = tobj::load_obj_buf(&mut reader, &load_options, |mtl| {
        let name = mtl.to_string_lossy();
        let mtl_path = resolve_case_insensitive(&dir, &name).unwrap_or_else(|| dir.join(mtl));
        let data = match loader
            .read_text(&mtl_path)
            .and_then(|t| crate::mtl::check_mtl_text(&mtl_path, &t).map(|()| t))
        {
            Ok(d) => d,
            Err(e) => {
                *mtl_error.borrow_mut() = Some(e);
                return Err(tobj::LoadError::OpenFileFailed);
            }
        };
        let result = tobj::load_mtl_buf(&mut std::io::BufReader::new(data.as_bytes()));
        match &result {
            Ok((mats, _)) => mtl_files
                .borrow_mut()
                .push((mtl_path, mats.iter().map(|m| m.name.clone()).collect())),
            Err(e) => {
                *mtl_error.borrow_mut() = Some(parse_err(&mtl_path, None, format!("MTL: {e}")));
            }
        }
        result
    })
    .map_err(|e| parse_err(path, None, format!("OBJ: {e}")))?;
    if let Some(e) = mtl_error.into_inner() {
        return Err(e);
    }
    let tmats = materials.map_err(|e| parse_err(path, None, format!("MTL: {e}")))?;
    let mtl_files = mtl_files.into_inner();

    let mut cache = TextureCache {
        loader,
        color,
        loaded: HashMap::new(),
    };
    let mut out_materials = Vec::with_capacity(tmats.len() + 1);
    for m in &tmats {
        let mtl_path = mtl_files
            .iter()
            .find(|(_, names)| names.contains(&m.name))
            .map_or_else(|| path.to_owned(), |(p, _)| p.clone());
        let mdir = mtl_path.parent().unwrap_or(Path::new("")).to_path_buf();
        let v3 = |c: Option<[f32; 3]>, d: Vec3| c.map_or(d, Vec3::from_array);
        let mut mat = Material::diffuse(&m.name, v3(m.diffuse, Vec3::splat(0.8)));
        mat.ka = v3(m.ambient, Vec3::splat(0.005)).min(Vec3::splat(0.2));
        mat.ks = v3(m.specular, Vec3::splat(0.2));
        mat.shininess = m
            .shininess
            .filter(|s| s.is_finite() && *s >= 0.0)
            .unwrap_or(32.0);
        mat.emission = v3(m.emissive, Vec3::ZERO).max(Vec3::ZERO);
        // `d` is the opacity; `Tr`, when there is no `d`, its complement (the MTL format).
        let tr = m
            .unknown_param
            .get("Tr")
            .and_then(|t| t.trim().parse::<f32>().ok());
        mat.opacity = match (m.dissolve, tr) {
            (Some(d), _) => d,
            (None, Some(t)) => 1.0 - t,
            (None, None) => 1.0,
        };
        // The MTL illumination models that ray trace: 3 and 5 reflect with weight Ks
        // (5 with Fresnel, which the weight keeps), 7 refracts too (glass, with Ni and Tf).
        match m.illumination_model {
            Some(3 | 5) => mat.reflect = mat.ks,
            Some(7) => {
                let transmit = m
                    .unknown_param
                    .get("Tf")
                    .and_then(|t| {
                        let v: Vec<f32> = t
                            .split_whitespace()
                            .filter_map(|x| x.parse().ok())
                            .collect();
                        match v[..] {
                            [g] => Some(Vec3::splat(g)),
                            [r, g, b, ..] => Some(Vec3::new(r, g, b)),
                            _ => None,
                        }
                    })
                    .filter(|t| t.is_finite())
                    .map_or(Vec3::ONE, |t| t.max(Vec3::ZERO));
                let ior = m
                    .optical_density
                    .filter(|n| n.is_finite() && *n > 0.0)
                    .unwrap_or(1.5);
                mat.glass = Some(crate::scene::Glass { ior, transmit });
            }
            _ => {}
        }
        if let Some(t) = &m.diffuse_texture {
            mat.kd_texture = Some(cache.texture(&mdir, t, &mtl_path, false)?);
            mat.kd_texture_factor = v3(m.diffuse, Vec3::ONE);
        }
        if let Some(t) = &m.specular_texture {
            mat.ks_texture = Some(cache.texture(&mdir, t, &mtl_path, false)?);
        }
        if let Some(t) = &m.normal_texture {
            let p = resolve_texture(&mdir, map_file_name(t));
            let hm = loader
                .height_map(&p, HeightSource::Luminance)
                .map_err(|source| RenderError::Texture {
                    path: p.clone(),
                    referenced_by: mtl_path.clone(),
                    source: Box::new(source),
                })?;
            mat.height = Some(Arc::new(hm));
        }
        out_materials.push(mat);
    }
    let default_material = out_materials.len();
    out_materials.push(Material::diffuse("default", Vec3::splat(0.7)));

    let mut data = Vec::with_capacity(models.len());
    let mut mesh_info = Vec::with_capacity(models.len());
    for model in models {
        let m = model.mesh;
        if m.indices.is_empty() {
            continue;
        }
        let n = m.positions.len() / 3;
        let vec3s = |v: &[f32]| {
            (v.len() == 3 * n).then(|| {
                v.chunks_exact(3)
                    .map(|c| Vec3::new(c[0], c[1], c[2]))
                    .collect::<Vec<_>>()
            })
        };
        data.push(weld::MeshData {
            positions: vec3s(&m.positions).unwrap_or_default(),
            uvs: (m.texcoords.len() == 2 * n).then(|| {
                m.texcoords
                    .chunks_exact(2)
                    .map(|c| Vec2::new(c[0], c[1]))
                    .collect()
            }),
            colors: vec3s(&m.vertex_color),
            normals: vec3s(&m.normals),
            indices: m
                .indices
                .chunks_exact(3)
                .map(|c| [c[0], c[1], c[2]])
                .collect(),
        });
        let material = m
            .material_id
            .filter(|&i| i < default_material)
            .unwrap_or(default_material);
        mesh_info.push((model.name, material));
    }
    if data.iter().any(|m| m.normals.is_none()) {
        let names: Vec<Vec<String>> = mtl_files.iter().map(|(_, n)| n.clone()).collect();
        let scan = weld::scan(&text, &names);
        let cos_crease = (f64::from(options.crease_angle)).to_radians().cos() as f32;
        if !weld::weld(&mut data, &scan, cos_crease) {
            return Err(parse_err(
                path,
                None,
                "the faces read for welding normals do not match tobj's meshes (a defect in nyquist's loader; please report it with this file)",
            ));
        }
    }
    let mut warnings = material_warnings(path, &text);
    let mut flipped: Vec<(String, usize)> = Vec::new();
    let mut meshes = Vec::with_capacity(data.len());
    for (d, (name, material)) in data.into_iter().zip(mesh_info) {
        let err =
            |e: nyquist_geometry::MeshError| parse_err(path, None, format!("object '{name}': {e}"));
        let mut mesh = Mesh::new(d.positions, d.indices).map_err(err)?;
        if let Some(uvs) = d.uvs {
            mesh = mesh.with_uvs(uvs).map_err(err)?;
        }
        if let Some(c) = d.colors {
            mesh = mesh.with_colors(c).map_err(err)?;
        }
        mesh = match d.normals {
            Some(normals) => mesh.with_normals(normals).map_err(err)?,
            None => mesh.with_computed_normals(NormalWeighting::Angle),
        };
        match inconsistent_edges(&mesh) {
            0 => {}
            n => flipped.push((name, n)),
        }
        meshes.push((mesh, material));
    }
    if meshes.is_empty() {
        return Err(parse_err(path, None, "no triangles after loading"));
    }
    if !flipped.is_empty() {
        let total: usize = flipped.iter().map(|(_, n)| n).sum();
        let objects: Vec<&str> = flipped.iter().map(|(name, _)| name.as_str()).collect();
        warnings.push(Warning::new(
            path,
            None,
            format!(
                "inconsistent winding: {total} edge{} used twice in the same direction (in {}); \
                 some faces are flipped, so culling may remove front faces (drawn back faces \
                 are lit two-sided)",
                if total == 1 { " is" } else { "s are" },
                crate::warning::names(&objects, "object"),
            ),
        ));
    }
    Ok(Model {
        meshes,
        materials: out_materials,
        warnings,
    })
}

/// The warning of an OBJ `text` (read from `path`) that names a material library with
/// `mtllib` but never selects a material with `usemtl`.
fn material_warnings(path: &Path, text: &str) -> Vec<Warning> {
    let first = |key: &str| {
        text.lines()
            .position(|l| l.split_whitespace().next() == Some(key))
            .map(|i| i + 1)
    };
    match (first("mtllib"), first("usemtl")) {
        (Some(line), None) => vec![Warning::new(
            path,
            Some(line),
            "mtllib names a material library but no usemtl selects a material: every face \
             has the default material",
        )],
        _ => Vec::new(),
    }
}

/// How [`framed_scene`] sees a model: from its front, or from inside an enclosure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Framing {
    /// From the front: on the model's [`Front`] side (+Z unless told otherwise, the usual OBJ
    /// convention: +Z towards the viewer, +Y up), raised 20 degrees, far enough that its
    /// bounding sphere fits the view.
    Front,
    /// From inside: the model encloses the centre of its bounding box (see [`framing`]).
    Inside,
}

/// How [`framed_scene`] frames a model: [`Framing::Inside`] when rays from the centre of its
/// bounding box along +X, -X, +Z and -Z each first hit a triangle that faces the centre (by
/// its vertex normals): walls on four sides, seen from within, as in a room or a courtyard such
/// as Sponza's. Else [`Framing::Front`]: a closed object contains its centre too, but its
/// surfaces face outwards; a box open on one side, such as the Cornell box, has no wall there.
pub fn framing(meshes: &[(Mesh, usize)]) -> Framing {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for (m, _) in meshes {
        for &p in m.positions() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if lo.x > hi.x {
        return Framing::Front;
    }
    let center = (lo + hi) * 0.5;
    let walls = [Vec3::X, -Vec3::X, Vec3::Z, -Vec3::Z]
        .into_iter()
        .all(|dir| {
            // The nearest hit: its distance and whether the triangle faces the ray's origin.
            let mut nearest: Option<(f32, bool)> = None;
            for (m, _) in meshes {
                let p = m.positions();
                for t in m.indices() {
                    let [a, b, c] = t.map(|i| p[i as usize]);
                    let Some(d) = ray_hits_triangle(center, dir, a, b, c) else {
                        continue;
                    };
                    if nearest.is_some_and(|(n, _)| n <= d) {
                        continue;
                    }
                    let normal = match m.normals() {
                        Some(n) => t.iter().map(|&i| n[i as usize]).sum::<Vec3>(),
                        None => (b - a).cross(c - a),
                    };
                    nearest = Some((d, normal.dot(dir) < 0.0));
                }
            }
            nearest.is_some_and(|(_, facing)| facing)
        });
    if walls {
        Framing::Inside
    } else {
        Framing::Front
    }
}

/// The distance `t > 0` at which the ray `origin + t dir` crosses triangle `a b c` (either
/// side), by Moller and Trumbore's test, or `None`.
fn ray_hits_triangle(origin: Vec3, dir: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() <= f32::EPSILON * e1.length() * e2.length() {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    let t = e2.dot(q) * inv;
    (v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some(t)
}

/// The horizontal axis a model faces: the side [`framed_scene_facing`] looks at it from.
///
/// Most OBJ files face +Z with +Y up. Some do not: Keenan Crane's spot faces -Z, so the
/// +Z rule shows its tail, and `nyquist render spot.obj --front -z` shows its face.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Front {
    /// +Z, the usual OBJ convention.
    #[default]
    PosZ,
    /// -Z.
    NegZ,
    /// +X.
    PosX,
    /// -X.
    NegX,
}

impl Front {
    /// Every axis, in the order [`Front::name`] lists them.
    pub const ALL: [Front; 4] = [Front::PosZ, Front::NegZ, Front::PosX, Front::NegX];

    /// The axis named `+z`, `-z`, `+x` or `-x` (`z` and `x` mean the + side; any case).
    pub fn parse(s: &str) -> Option<Front> {
        match s.to_ascii_lowercase().as_str() {
            "+z" | "z" => Some(Front::PosZ),
            "-z" => Some(Front::NegZ),
            "+x" | "x" => Some(Front::PosX),
            "-x" => Some(Front::NegX),
            _ => None,
        }
    }

    /// The name [`Front::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            Front::PosZ => "+z",
            Front::NegZ => "-z",
            Front::PosX => "+x",
            Front::NegX => "-x",
        }
    }

    /// The unit vector from the model towards a viewer in front of it.
    pub fn direction(self) -> Vec3 {
        match self {
            Front::PosZ => Vec3::Z,
            Front::NegZ => -Vec3::Z,
            Front::PosX => Vec3::X,
            Front::NegX => -Vec3::X,
        }
    }
}

/// [`framed_scene_facing`] with the model's front at +Z.
pub fn framed_scene(model: Model) -> Result<Scene, RenderError> {
    framed_scene_facing(model, Front::PosZ)
}

/// A scene showing `model` whole, framed as [`framing`] decides:
///
/// - [`Framing::Front`]: the camera looks at the centre of the bounding box from the `front`
///   side (+Z in the usual convention), +Y up, far
///   enough that the bounding sphere fits its 45-degree field of view, raised 20 degrees but
///   no higher than three quarters of the way up the box (so that a box open to the front,
///   such as the Cornell box, is seen inside, under its ceiling); a flat model (less high
///   than a tenth of its width and of its depth, such as a floor) is seen from 45 degrees
///   above;
/// - [`Framing::Inside`]: the camera stands inside, on the longer horizontal axis of the
///   bounding box (Z when the two are equal) 60% of the way from the centre to its + end, at a
///   quarter of the box's height, and looks along that axis at the far end with a 60-degree
///   field of view.
///
/// Lit by an ambient term, a key point light (above and in front of the model, to the viewer's
/// right, or under the enclosure's ceiling) and a directional fill light, turned with `front`.
pub fn framed_scene_facing(model: Model, front: Front) -> Result<Scene, RenderError> {
    let framing = framing(&model.meshes);
    let mut scene = Scene::new(Camera::look_at(Vec3::Z, Vec3::ZERO, Vec3::Y));
    let base = scene.materials.len();
    scene.materials.extend(model.materials);
    for (mesh, m) in model.meshes {
        scene.add_object(Arc::new(mesh), Affine3A::IDENTITY, base + m);
    }
    let (lo, hi) = scene
        .bounds()
        .ok_or_else(|| RenderError::Scene("the model has no vertices".into()))?;
    let center = (lo + hi) * 0.5;
    let radius = ((hi - lo).length() * 0.5).max(1e-6);
    // The viewer's frame: `toward` points from the model to a viewer in front of it (+Z in the
    // usual convention, and always inside an enclosure), `right` to the viewer's right.
    let toward = match framing {
        Framing::Front => front.direction(),
        Framing::Inside => Vec3::Z,
    };
    let right = Vec3::Y.cross(toward);
    let turn = |v: Vec3| right * v.x + Vec3::Y * v.y + toward * v.z;
    let key = match framing {
        Framing::Front => {
            let fov = 45f32.to_radians();
            let distance = radius / (fov * 0.5).sin() * 1.05;
            let size = hi - lo;
            let flat = size.y * 10.0 < size.x.min(size.z);
            let angle = if flat { 45f32 } else { 20f32 }.to_radians();
            let mut eye = center + turn(Vec3::new(0.0, angle.sin(), angle.cos())) * distance;
            if !flat {
                eye.y = eye.y.min(lo.y + size.y * 0.75);
            }
            scene.camera = Camera::look_at(eye, center, Vec3::Y).with_frustum(
                fov,
                (distance - radius).max(distance * 1e-3) * 0.5,
                (distance + radius) * 2.0,
            );
            center + turn(Vec3::new(1.0, 1.5, 1.2)).normalize() * distance * 1.5
        }
        Framing::Inside => {
            let size = hi - lo;
            let axis = if size.x > size.z { Vec3::X } else { Vec3::Z };
            let half = (size * 0.5).dot(axis);
            let height = |f: f32| lo.y + size.y * f;
            let mut eye = center + axis * half * 0.6;
            eye.y = height(0.25);
            let mut target = center - axis * half;
            target.y = height(0.35);
            scene.camera = Camera::look_at(eye, target, Vec3::Y).with_frustum(
                60f32.to_radians(),
                radius * 1e-3,
                radius * 4.0,
            );
            Vec3::new(center.x, height(0.9), center.z)
        }
    };
    let r2 = (key - center).length_squared().max(radius * radius * 0.25);
    scene.lights = vec![
        Light::ambient(Vec3::splat(0.3))?,
        Light::point(key, Vec3::splat(1.1 * r2))?,
        Light::directional(turn(Vec3::new(0.5, -0.2, -1.0)), Vec3::splat(0.25))?,
    ];
    scene.background = Vec3::splat(0.02);
    Ok(scene)
}
