//! The fragment stage eight fragments at a time.
//!
//! In: a finished row of the visibility buffer. Out: the same pixels as the one-fragment path
//! ([`Shading::fragment`] per pixel per triangle, then the box resolve), to the bit.
//!
//! A row is taken in blocks of [`BLOCK`] pixels. Each block lists its fragments (one per pixel
//! per distinct triangle, as MSAA shades them), shades them in lanes of eight that share a
//! material and the attributes they read (gathered from their triangles' records, interpolated
//! and shaded on whole lanes, textures looked up through `nyquist_texture::batch`, lit through
//! `nyquist_shade::shade_batch`), and then resolves each pixel's samples in sample order, as the
//! one-fragment path does. What has no lane form (normal maps, bump and displacement mapping
//! at the pixel) is shaded one fragment at a time through [`Shading::fragment`] itself; so is
//! supersampling, whose fragments sit at the samples.
//!
//! Every lane runs the scalar path's IEEE operations in its order (Rust never contracts
//! `a * b + c`), which is what keeps the two paths equal; `tests` renders scenes both ways.

use super::{N_DERIV, N_FINAL, N_NRM, N_POS, N_SUMS, N_UV, N_VCOLOR, Shading, Varyings};
use crate::settings::Shader;
use crate::surface::SurfaceMethod;
use nyquist_math::glam::Vec3;
use nyquist_raster::{NO_TRIANGLE, ShadeRow};
use nyquist_shade::{Fragments, Vec3Soa, shade_batch};
use nyquist_texture::Texture2D;
use nyquist_texture::batch::sample8_rgb;

/// Eight values of one quantity.
type L8 = [f32; 8];

/// The most pixels in a block: a block's fragments are grouped by material before they are
/// shaded.
const BLOCK: usize = 32;
/// The most fragments in a block (at least 16, a pixel's worst case; small, because the
/// block's arrays live on the stack and are cleared for each block).
const MAX_FRAGMENTS: usize = 64;

/// Eight fragments' interpolated inputs, as [`super::Inputs`] holds one.
struct Inputs8 {
    p: Vec3Soa<8>,
    n: Vec3Soa<8>,
    u: L8,
    v: L8,
    /// du/dx, dv/dx, du/dy, dv/dy.
    duv: [L8; 4],
    c: Vec3Soa<8>,
}

impl Shading<'_> {
    /// Whether the fragments of triangle `v` have a lane form: everything but the per-pixel
    /// surface detail (normal maps, bump and the course's displacement) and reflections.
    fn batchable(&self, v: &Varyings) -> bool {
        if v.needs & (N_FINAL | N_SUMS) != 0 {
            return true;
        }
        let m = self.material(v);
        if self.reflects(m) {
            // Reflections are shaded one fragment at a time.
            return false;
        }
        let uv_ok = v.needs & N_UV != 0;
        let shader = self.settings.shader;
        if !uv_ok || matches!(shader, Shader::Unlit | Shader::Normal) {
            return true;
        }
        let normal_map = m.normal_texture.is_some();
        let method = self.settings.surface.method;
        let height = m.height.is_some() && shader != Shader::BlinnPhong;
        let bumps = height
            && ((shader == Shader::Bump && method == SurfaceMethod::General)
                || method == SurfaceMethod::Course);
        !normal_map && !bumps
    }

    /// [`super::FragmentStage::shade_row`] for one sample per pixel and MSAA, by blocks of
    /// fragments shaded eight at a time.
    #[inline(always)]
    pub(super) fn shade_row_batched(&self, row: &ShadeRow<'_, Varyings>, out: &mut [[f32; 4]]) {
        let n = row.samples().get();
        let format = self.settings.sample_format;
        // An empty pixel (no sample covered) in front of `bg`: its samples' resolve, as the
        // block loop below computes it.
        let empty = |bg: Vec3| {
            let mut sum = Vec3::ZERO;
            for _ in 0..n {
                sum += format.store(bg);
            }
            let c = if n == 1 { bg } else { format.resolve(sum, n) };
            [c.x, c.y, c.z, 0.0]
        };
        let plain = empty(self.background);
        let mut x0 = 0;
        while x0 < out.len() {
            // Runs of eight empty pixels need no fragment list: the background, or the
            // environment at their centres eight at a time (as `block_background` looks it up).
            while x0 + 8 <= out.len()
                && (0..n).all(|s| row.sample_ids(s)[x0..x0 + 8] == [NO_TRIANGLE; 8])
            {
                let px = &mut out[x0..x0 + 8];
                match &self.env {
                    None => px.fill(plain),
                    Some(env) => {
                        let x: [f32; 8] = std::array::from_fn(|k| (x0 + k) as f32 + 0.5);
                        let c = env.sample8(&x, row.y as f32 + 0.5);
                        for (p, &c) in px.iter_mut().zip(&c) {
                            *p = empty(c);
                        }
                    }
                }
                x0 += 8;
            }
            if x0 == out.len() {
                break;
            }
            // The block's fragments: pixel and triangle, each pixel's distinct triangles in the
            // order of their first sample (as the one-fragment path's cache meets them). A
            // block ends after BLOCK pixels or when the next pixel might not fit.
            let mut frag_x = [0u32; MAX_FRAGMENTS];
            let mut frag_id = [NO_TRIANGLE; MAX_FRAGMENTS];
            let mut start = [0u8; BLOCK + 1];
            let mut count = 0;
            let mut pixels = 0;
            if n == 1 {
                // One sample: a pixel's fragment is its triangle, if it has one (BLOCK <=
                // MAX_FRAGMENTS, so every pixel fits).
                let ids = row.sample_ids(0);
                while pixels < BLOCK && x0 + pixels < out.len() {
                    start[pixels] = count as u8;
                    let x = x0 + pixels;
                    if ids[x] != NO_TRIANGLE {
                        frag_x[count] = x as u32;
                        frag_id[count] = ids[x];
                        count += 1;
                    }
                    pixels += 1;
                }
            }
            while pixels < BLOCK && x0 + pixels < out.len() && count + n <= MAX_FRAGMENTS {
                start[pixels] = count as u8;
                let x = x0 + pixels;
                for s in 0..n {
                    let id = row.id(x, s);
                    if id != NO_TRIANGLE && !frag_id[start[pixels] as usize..count].contains(&id) {
                        frag_x[count] = x as u32;
                        frag_id[count] = id;
                        count += 1;
                    }
                }
                pixels += 1;
            }
            start[pixels] = count as u8;
            let mut colors = [Vec3::ZERO; MAX_FRAGMENTS];
            self.shade_fragments(
                row,
                &frag_x[..count],
                &frag_id[..count],
                &mut colors[..count],
            );
            let bg = self.block_background(row, x0, pixels);
            for (i, px) in out[x0..x0 + pixels].iter_mut().enumerate() {
                let x = x0 + i;
                let bg = bg[i];
                let (lo, hi) = (start[i] as usize, start[i + 1] as usize);
                let ids = &frag_id[lo..hi];
                let cols = &colors[lo..hi];
                if n == 1 {
                    *px = match cols.first() {
                        None => [bg.x, bg.y, bg.z, 0.0],
                        Some(&c) => {
                            let c = self.one_sample(c);
                            [c.x, c.y, c.z, 1.0]
                        }
                    };
                    continue;
                }
                // A pixel that one triangle covers entirely resolves to its one shade.
                if let [only] = ids
                    && (0..n).all(|s| row.id(x, s) == *only)
                {
                    let c = format.resolve_uniform(cols[0], n);
                    *px = [c.x, c.y, c.z, 1.0];
                    continue;
                }
                let mut sum = Vec3::ZERO;
                let mut covered = 0u32;
                for s in 0..n {
                    let id = row.id(x, s);
                    match ids.iter().position(|&i| i == id) {
                        Some(j) if id != NO_TRIANGLE => {
                            covered += 1;
                            sum += format.store(cols[j]);
                        }
                        _ => sum += format.store(bg),
                    }
                }
                let c = format.resolve(sum, n);
                *px = [c.x, c.y, c.z, covered as f32 / n as f32];
            }
            x0 += pixels;
        }
    }

    /// What shows behind pixels `x0..x0 + pixels` of the row (at most [`BLOCK`]): the
    /// environment at the centres of those with an uncovered sample, eight at a time, the
    /// background colour elsewhere.
    #[inline(always)]
    fn block_background(
        &self,
        row: &ShadeRow<'_, Varyings>,
        x0: usize,
        pixels: usize,
    ) -> [Vec3; BLOCK] {
        let mut bg = [self.background; BLOCK];
        let Some(env) = &self.env else {
            return bg;
        };
        let n = row.samples().get();
        let mut open = [0usize; BLOCK];
        let mut count = 0;
        for i in 0..pixels {
            if (0..n).any(|s| row.id(x0 + i, s) == NO_TRIANGLE) {
                open[count] = i;
                count += 1;
            }
        }
        for lanes in open[..count].chunks(8) {
            // Spare lanes repeat the first pixel and are not stored.
            let mut x = [(x0 + lanes[0]) as f32 + 0.5; 8];
            for (k, &i) in lanes.iter().enumerate() {
                x[k] = (x0 + i) as f32 + 0.5;
            }
            let c = env.sample8(&x, row.y as f32 + 0.5);
            for (k, &i) in lanes.iter().enumerate() {
                bg[i] = c[k];
            }
        }
        bg
    }

    /// Shade fragment `j` (triangle `ids[j]` at the centre of pixel `(xs[j], row.y)`) into
    /// `colors[j]`: eight at a time among those that share a material and record layout, one
    /// at a time where there is no lane form.
    #[inline(always)]
    fn shade_fragments(
        &self,
        row: &ShadeRow<'_, Varyings>,
        xs: &[u32],
        ids: &[u32],
        colors: &mut [Vec3],
    ) {
        let y = row.y as f32 + 0.5;
        let mut done = [false; MAX_FRAGMENTS];
        for first in 0..ids.len() {
            if done[first] {
                continue;
            }
            let v0 = row.triangle(ids[first]);
            if !self.batchable(v0) {
                colors[first] = self.fragment(v0, xs[first] as f32 + 0.5, y);
                done[first] = true;
                continue;
            }
            let key = (v0.material, v0.needs);
            let mut lanes = [first; 8];
            let mut filled = 0;
            for j in first..ids.len() {
                if done[j] {
                    continue;
                }
                let v = row.triangle(ids[j]);
                if (v.material, v.needs) != key {
                    continue;
                }
                done[j] = true;
                lanes[filled] = j;
                filled += 1;
                if filled == 8 {
                    self.shade_lanes(row, xs, ids, y, &lanes, 8, colors);
                    filled = 0;
                }
            }
            if filled > 0 {
                // Spare lanes repeat the first one and are not stored.
                for k in filled..8 {
                    lanes[k] = lanes[0];
                }
                self.shade_lanes(row, xs, ids, y, &lanes, filled, colors);
            }
        }
    }

    /// Shade the fragments `lanes` (indices into `xs` and `ids`, one material), storing the
    /// first `keep` into `colors`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn shade_lanes(
        &self,
        row: &ShadeRow<'_, Varyings>,
        xs: &[u32],
        ids: &[u32],
        y: f32,
        lanes: &[usize; 8],
        keep: usize,
        colors: &mut [Vec3],
    ) {
        // Loops rather than `lanes.map(..)`, whose closure LLVM leaves as a call compiled
        // for the baseline.
        let mut v: [&Varyings; 8] = [row.triangle(ids[lanes[0]]); 8];
        let mut x: L8 = [0.0; 8];
        for k in 0..8 {
            v[k] = row.triangle(ids[lanes[k]]);
            x[k] = xs[lanes[k]] as f32 + 0.5;
        }
        let c = self.fragment8(&v, &x, y);
        for (k, &j) in lanes.iter().enumerate().take(keep) {
            colors[j] = c.get(k);
        }
    }

    /// [`Shading::interpolate`] on eight lanes (triangles `v`, window points `(x[k], y)`), for
    /// the attributes the first lane's triangle reads (all share its layout).
    #[inline(always)]
    fn interpolate8(&self, v: &[&Varyings; 8], x: &L8, y: f32) -> Inputs8 {
        let needs = v[0].needs;
        let mut p1 = [0.0f32; 8];
        let mut p2 = [0.0f32; 8];
        let mut inv = [0.0f32; 8];
        for k in 0..8 {
            (p1[k], p2[k], inv[k]) = v[k].perspective_barycentrics(x[k], y);
        }
        let lerp3 = |a: fn(&Varyings) -> &[Vec3; 3]| -> Vec3Soa<8> {
            let mut out = Vec3Soa::splat(Vec3::ZERO);
            for k in 0..8 {
                let a = a(v[k]);
                out.x[k] = a[0].x + a[1].x * p1[k] + a[2].x * p2[k];
                out.y[k] = a[0].y + a[1].y * p1[k] + a[2].y * p2[k];
                out.z[k] = a[0].z + a[1].z * p1[k] + a[2].z * p2[k];
            }
            out
        };
        let zero = Vec3Soa::splat(Vec3::ZERO);
        let mut f = Inputs8 {
            p: zero,
            n: zero,
            u: [0.0; 8],
            v: [0.0; 8],
            duv: [[0.0; 8]; 4],
            c: Vec3Soa::from_fn(|k| v[k].c[0]),
        };
        if needs & (N_POS | N_SUMS) != 0 {
            f.p = lerp3(|t| &t.p);
        }
        if needs & (N_NRM | N_SUMS) != 0 {
            f.n = lerp3(|t| &t.n);
        }
        if needs & (N_VCOLOR | N_FINAL) != 0 {
            f.c = lerp3(|t| &t.c);
        }
        if needs & N_UV != 0 {
            for k in 0..8 {
                let uv = &v[k].uv;
                f.u[k] = uv[0].x + uv[1].x * p1[k] + uv[2].x * p2[k];
                f.v[k] = uv[0].y + uv[1].y * p1[k] + uv[2].y * p2[k];
            }
            if needs & N_DERIV != 0 {
                for k in 0..8 {
                    let t = v[k];
                    // The quotient rule, as in `Shading::interpolate`.
                    let dq1 = [t.db1[0] * t.inv_w[1], t.db1[1] * t.inv_w[1]];
                    let dq2 = [t.db2[0] * t.inv_w[2], t.db2[1] * t.inv_w[2]];
                    let dq0 = [
                        -(t.db1[0] + t.db2[0]) * t.inv_w[0],
                        -(t.db1[1] + t.db2[1]) * t.inv_w[0],
                    ];
                    for axis in 0..2 {
                        let dsum = dq0[axis] + dq1[axis] + dq2[axis];
                        let dp1 = (dq1[axis] - p1[k] * dsum) * inv[k];
                        let dp2 = (dq2[axis] - p2[k] * dsum) * inv[k];
                        f.duv[2 * axis][k] = t.uv[1].x * dp1 + t.uv[2].x * dp2;
                        f.duv[2 * axis + 1][k] = t.uv[1].y * dp1 + t.uv[2].y * dp2;
                    }
                }
            }
        }
        f
    }

    /// Eight lookups of `tex` at the lanes' uvs.
    #[inline(always)]
    fn sample8(&self, tex: &Texture2D, f: &Inputs8) -> Vec3Soa<8> {
        let [x, y, z] = sample8_rgb(tex, &self.sampler, &f.u, &f.v, &f.duv);
        Vec3Soa { x, y, z }
    }

    /// [`Shading::fragment`] on eight lanes that share a material and record layout (and have
    /// a lane form: [`Shading::batchable`]).
    #[inline(always)]
    fn fragment8(&self, v: &[&Varyings; 8], x: &L8, y: f32) -> Vec3Soa<8> {
        let f = self.interpolate8(v, x, y);
        let needs = v[0].needs;
        if needs & N_FINAL != 0 {
            return f.c;
        }
        let m = self.material(v[0]);
        let uv_ok = needs & N_UV != 0;
        match self.settings.shader {
            Shader::Unlit => match (&m.kd_texture, uv_ok) {
                (Some(t), true) => scaled(self.sample8(t, &f), m.kd_texture_factor),
                _ => f.c,
            },
            Shader::Normal => {
                let n = normalize_or_zero(&f.n);
                let half = |c: L8| c.map(|c| c * 0.5 + 0.5);
                Vec3Soa {
                    x: half(n.x),
                    y: half(n.y),
                    z: half(n.z),
                }
            }
            Shader::BlinnPhong | Shader::Bump | Shader::Displacement => {
                let kd = match (&m.kd_texture, uv_ok) {
                    (Some(t), true) => scaled(self.sample8(t, &f), m.kd_texture_factor),
                    _ if needs & N_VCOLOR != 0 => f.c,
                    _ => Vec3Soa::splat(m.kd),
                };
                let ks = match (&m.ks_texture, uv_ok) {
                    (Some(t), true) => self.sample8(t, &f),
                    _ => Vec3Soa::splat(m.ks),
                };
                let ka = match (&m.ka_texture, uv_ok) {
                    (Some(t), true) => Some(scaled(self.sample8(t, &f), m.ka_texture_factor)),
                    _ => None,
                };
                if needs & N_SUMS != 0 {
                    // Flat or Gouraud: the lighting is done, the texels multiply it per lane.
                    let ka = ka.unwrap_or(Vec3Soa::splat(m.ka));
                    return Vec3Soa::from_fn(|k| {
                        let coefficients = [ka.get(k), kd.get(k), ks.get(k)];
                        self.lit_by_sums(v[k], f.p.get(k), f.n.get(k), coefficients)
                    });
                }
                let fragments = Fragments {
                    position: f.p,
                    normal: normalize_or_zero(&f.n),
                    ka,
                    kd: Some(kd),
                    ks: Some(ks),
                };
                let lit = shade_batch(
                    &self.materials[v[0].material as usize],
                    self.lights,
                    self.eye,
                    &fragments,
                );
                if m.emission == Vec3::ZERO {
                    lit
                } else {
                    Vec3Soa::from_fn(|k| super::with_emission(lit.get(k), m))
                }
            }
        }
    }
}

/// Each lane's color times `factor` (a texture's [`crate::Material::kd_texture_factor`] or
/// [`crate::Material::ka_texture_factor`]).
#[inline(always)]
fn scaled(c: Vec3Soa<8>, factor: Vec3) -> Vec3Soa<8> {
    Vec3Soa {
        x: c.x.map(|v| v * factor.x),
        y: c.y.map(|v| v * factor.y),
        z: c.z.map(|v| v * factor.z),
    }
}

/// glam's `Vec3::normalize_or_zero` on every lane: `v * (1 / |v|)` where that reciprocal is
/// finite and positive, else zero.
#[inline(always)]
fn normalize_or_zero(v: &Vec3Soa<8>) -> Vec3Soa<8> {
    let mut out = Vec3Soa::splat(Vec3::ZERO);
    for k in 0..8 {
        let len = ((v.x[k] * v.x[k]) + (v.y[k] * v.y[k]) + (v.z[k] * v.z[k])).sqrt();
        let rcp = 1.0 / len;
        let ok = rcp.is_finite() && rcp > 0.0;
        out.x[k] = if ok { v.x[k] * rcp } else { 0.0 };
        out.y[k] = if ok { v.y[k] * rcp } else { 0.0 };
        out.z[k] = if ok { v.z[k] * rcp } else { 0.0 };
    }
    out
}

#[cfg(test)]
mod tests {
    use crate::Renderer;
    use crate::default_scene;
    use crate::output::Frame;
    use crate::scene::Scene;
    use crate::settings::{Antialias, RenderSettings, Shader, TextureFilter};
    use nyquist_shade::ShadingFrequency;

    fn render(scene: &Scene, settings: &RenderSettings, scalar: bool) -> Frame {
        let mut r = Renderer::new(2).unwrap();
        r.scalar_fragments = scalar;
        r.render(scene, settings).unwrap()
    }

    fn assert_same(a: &Frame, b: &Frame, what: &str) {
        assert_eq!(a.pixels.len(), b.pixels.len());
        for (i, (p, q)) in a.pixels.iter().zip(&b.pixels).enumerate() {
            assert_eq!(
                p.map(f32::to_bits),
                q.map(f32::to_bits),
                "{what}: pixel {i} ({}, {})",
                i % a.width as usize,
                i / a.width as usize
            );
        }
    }

    /// The default scene with two more objects in front of the others: a vertex-coloured
    /// cube with a specular texture, and a normal-mapped sphere (no lane form: its fragments
    /// take the one-fragment path inside the same blocks as their neighbours' lanes).
    fn busy_scene() -> Scene {
        use crate::scene::Material;
        use nyquist_geometry::Mesh;
        use nyquist_math::affine3;
        use nyquist_math::glam::{Vec2, Vec3};
        use std::sync::Arc;
        let mut scene = default_scene::scene().unwrap();
        let checker = |a: Vec3, b: Vec3| Arc::new(default_scene::checker(32, 4, a, b).unwrap());
        let cube = Mesh::cube();
        let n = cube.vertex_count();
        let colors = (0..n).map(|i| Vec3::new((i % 3) as f32 / 2.0, 0.4, (i % 5) as f32 / 4.0));
        let cube = cube.with_colors(colors.collect()).unwrap();
        let cube = if cube.uvs().is_some() {
            cube
        } else {
            let uvs = (0..n).map(|i| Vec2::new((i % 2) as f32, (i / 2 % 2) as f32));
            cube.with_uvs(uvs.collect()).unwrap()
        };
        let shiny = scene.add_material(Material {
            ks_texture: Some(checker(Vec3::ONE, Vec3::splat(0.1))),
            ..Material::diffuse("shiny", Vec3::splat(0.5))
        });
        scene.add_object(
            Arc::new(cube),
            affine3::translation(Vec3::new(0.2, 0.6, 2.0)),
            shiny,
        );
        let bumpy = scene.add_material(Material {
            normal_texture: Some(checker(Vec3::new(0.5, 0.5, 1.0), Vec3::new(0.8, 0.3, 0.8))),
            ..Material::diffuse("bumpy", Vec3::new(0.3, 0.6, 0.9))
        });
        scene.add_object(
            Arc::new(Mesh::uv_sphere(24, 12).unwrap()),
            affine3::translation(Vec3::new(-0.4, 0.9, 2.5)),
            bumpy,
        );
        scene
    }

    /// [`busy_scene`] (textured sphere and plane, an untextured torus, a vertex-coloured cube
    /// with a specular texture, a normal-mapped sphere: five materials, anisotropic filtering,
    /// MSAA edges against each other and the sky) renders to the same bits through lanes and
    /// one fragment at a time, under every shader and several filters and sample counts.
    #[test]
    fn lanes_equal_one_fragment_at_a_time() {
        let scene = busy_scene();
        let cases = [
            (4, TextureFilter::Anisotropic(16), Shader::BlinnPhong),
            (1, TextureFilter::Trilinear, Shader::BlinnPhong),
            (2, TextureFilter::Bilinear, Shader::Unlit),
            (4, TextureFilter::Nearest, Shader::Normal),
            (8, TextureFilter::Ewa, Shader::BlinnPhong),
        ];
        for (samples, filter, shader) in cases {
            let mut s = RenderSettings::new(160, 90).with_samples(samples).unwrap();
            s.filter = filter;
            s.shader = shader;
            let what = format!("{samples}x {filter:?} {shader:?}");
            assert_same(&render(&scene, &s, false), &render(&scene, &s, true), &what);
        }
        // Flat and Gouraud lighting with the textures read per pixel.
        for frequency in [ShadingFrequency::Flat, ShadingFrequency::Gouraud] {
            let mut s = RenderSettings::new(160, 90).with_samples(4).unwrap();
            s.frequency = frequency;
            let what = format!("{frequency:?}");
            assert_same(&render(&scene, &s, false), &render(&scene, &s, true), &what);
        }
        // Supersampling keeps the one-fragment path: equal by construction, checked anyway.
        let mut s = RenderSettings::new(96, 54).with_samples(4).unwrap();
        s.antialias = Antialias::Ssaa;
        assert_same(
            &render(&scene, &s, false),
            &render(&scene, &s, true),
            "ssaa",
        );
    }
}
