//! Warnings: where a loader or the renderer does something other than what a file asks, and
//! goes on. Loaders return them beside what they load ([`crate::obj::Model::warnings`],
//! [`crate::scene_file::SceneFile::warnings`]), [`settings_warnings`] gives those of a scene
//! under given settings, and `nyquist render` prints them on stderr; nothing falls back
//! silently.

use crate::scene::Scene;
use crate::settings::{RenderSettings, Shader};
use nyquist_geometry::Mesh;
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// One warning, naming the file it is about (and the line, where there is one).
///
/// ```
/// use nyquist_render::warning::Warning;
/// let w = Warning::new("box.obj", Some(3), "mtllib without usemtl");
/// assert_eq!(w.to_string(), "box.obj:3: mtllib without usemtl");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// The file the warning is about.
    pub path: PathBuf,
    /// The 1-based line, where there is one.
    pub line: Option<usize>,
    /// What was done instead of what the file asks.
    pub message: String,
}

impl Warning {
    /// A warning about `path` (at `line`).
    pub fn new(path: impl Into<PathBuf>, line: Option<usize>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// How many edges of `mesh` two or more of its triangles use in the same direction (vertices
/// compared by position, so that seams of split vertices count as one edge): 0 for a mesh
/// whose neighbouring triangles all wind the same way, more where some are flipped (or three
/// triangles share an edge).
///
/// ```
/// use nyquist_geometry::Mesh;
/// use nyquist_render::warning::inconsistent_edges;
/// use nyquist_render::glam::Vec3;
/// assert_eq!(inconsistent_edges(&Mesh::cube()), 0);
/// let quad = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
/// let flipped = Mesh::new(quad.to_vec(), vec![[0, 1, 2], [0, 3, 2]]).unwrap();
/// assert_eq!(inconsistent_edges(&flipped), 1); // 2 -> 0 in both
/// ```
pub fn inconsistent_edges(mesh: &Mesh) -> usize {
    let mut ids: HashMap<[u32; 3], u32> = HashMap::new();
    let id: Vec<u32> = mesh
        .positions()
        .iter()
        .map(|p| {
            // + 0.0 makes -0.0 the same position as 0.0.
            let key = (*p + 0.0).to_array().map(f32::to_bits);
            let next = ids.len() as u32;
            *ids.entry(key).or_insert(next)
        })
        .collect();
    let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
    for t in mesh.indices() {
        let v = t.map(|i| id[i as usize]);
        for (a, b) in [(v[0], v[1]), (v[1], v[2]), (v[2], v[0])] {
            if a != b {
                *edges.entry((a, b)).or_default() += 1;
            }
        }
    }
    edges.values().filter(|&&n| n > 1).count()
}

/// The warnings of rendering `scene` (loaded from `path`) under `settings`: a bump or
/// displacement shader on a material without a height map, which is shaded as Blinn-Phong.
///
/// ```
/// use nyquist_render::{default_scene, warning::settings_warnings, RenderSettings, Shader};
/// let scene = default_scene::scene().unwrap();
/// let s = RenderSettings { shader: Shader::Bump, ..RenderSettings::new(8, 8) };
/// let w = settings_warnings(&scene, &s, "scene.toml".as_ref());
/// assert_eq!(w.len(), 1);
/// assert!(w[0].message.contains("needs a height map"), "{}", w[0]);
/// ```
pub fn settings_warnings(scene: &Scene, settings: &RenderSettings, path: &Path) -> Vec<Warning> {
    let mut out = Vec::new();
    if matches!(settings.shader, Shader::Bump | Shader::Displacement) {
        let mut flat: Vec<&str> = Vec::new();
        for o in &scene.objects {
            if let Some(m) = scene.materials.get(o.material)
                && m.height.is_none()
                && !flat.contains(&m.name.as_str())
            {
                flat.push(&m.name);
            }
        }
        if !flat.is_empty() {
            let shader = format!("{:?}", settings.shader).to_ascii_lowercase();
            out.push(Warning::new(
                path,
                None,
                format!(
                    "the {shader} shader needs a height map, and {} {} none: shaded as phong",
                    names(&flat, "material"),
                    if flat.len() == 1 { "has" } else { "have" },
                ),
            ));
        }
    }
    let mut unreflected: Vec<&str> = Vec::new();
    for o in &scene.objects {
        if let Some(m) = scene.materials.get(o.material)
            && m.reflects()
            && !crate::environment::reflection_drawn(m, settings)
            && !unreflected.contains(&m.name.as_str())
        {
            unreflected.push(&m.name);
        }
    }
    if !unreflected.is_empty() {
        out.push(Warning::new(
            path,
            None,
            format!(
                "reflections are drawn by the lit shaders at the phong frequency: {} {} \
                 shaded without {}",
                names(&unreflected, "material"),
                if unreflected.len() == 1 { "is" } else { "are" },
                if unreflected.len() == 1 {
                    "its"
                } else {
                    "their"
                },
            ) + " reflection",
        ));
    }
    out
}

/// "material 'a'", "materials 'a', 'b' and 3 more".
pub(crate) fn names(list: &[&str], what: &str) -> String {
    let shown: Vec<String> = list.iter().take(3).map(|n| format!("'{n}'")).collect();
    let more = list.len().saturating_sub(3);
    format!(
        "{what}{} {}{}",
        if list.len() == 1 { "" } else { "s" },
        shown.join(", "),
        if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        }
    )
}
