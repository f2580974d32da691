//! The reflection model, for one fragment ([`shade`]) or `N` at once ([`shade_batch`]).
//!
//! In: a [`Material`], a [`LightSet`], the eye position and the fragment's position and normal
//! (any length: the normal is renormalized). Out: linear RGB radiance, per channel
//!
//! ```text
//! L = ka Ia + sum over lights [ kd (I/r^2) max(0, n.l) + ks (I/r^2) s ]
//! s = max(0, n.h)^p if n.l > 0, else 0        h = normalize(l + v)
//! ```
//!
//! with `I/r^2` replaced by the irradiance for a directional light, and the options of
//! [`Material`] (Phong's `r.v` instead of `n.h`; energy normalization).
//!
//! # Rules for the hard cases
//!
//! - **Light behind the surface** (`n.l <= 0`): no diffuse and **no specular** either. The
//!   half vector can still face the normal when the light is behind (grazing views), and
//!   Blinn-Phong would then paint a highlight on the unlit side; the course's formula has this
//!   leak, the benchmark scene's does not (`spec = (ndl > 0) ? ... : 0`), and neither do we.
//!   The viewer behind the surface (`n.v < 0`) is *not* tested: interpolated normals turn away
//!   from the eye near silhouettes, and zeroing there would draw dark rims.
//! - **Zero-length normal:** it normalizes to the zero vector, so the fragment gets only the
//!   ambient term (no direction is better than another). Non-unit normals are renormalized.
//! - **Light exactly at the shaded point** (`r = 0`): its direction is undefined, so it
//!   contributes nothing. For `r > 0` the irradiance `I/r^2` is exact, saturating at
//!   `f32::MAX` rather than overflowing.
//! - **`p = 0`:** `max(0, n.h)^0 = 1` (with `0^0 = 1`): a uniform specular term on the lit side.
//!   **Huge `p`** (1e4 and beyond): the lobe is a spike at `n.h = 1`, evaluated without overflow
//!   (cosines are clamped to [0, 1] before the power).
//! - **Never NaN or infinite** for finite inputs: every intermediate that could overflow
//!   saturates at `f32::MAX`, and the result is clamped to [0, `f32::MAX`]. Vectors are
//!   normalized as `v / sqrt(v.v)` in `f32`, so directions are exact only while `v.v` neither
//!   overflows nor underflows (lengths within about [1e-19, 1e19]); outside that range a normal
//!   counts as zero and a light or eye direction as undefined, which gives the same finite
//!   results as the rules above.
//!
//! # Scalar and batch
//!
//! [`shade`] is [`shade_batch`] with one lane: the same operations in the same order, so the
//! two agree to the bit (`tests/batch.rs` checks it on random fragments).

use nyquist_math::glam::Vec3;

use crate::lanes::{Lanes, Vec3Lanes};
use crate::light::{LightKind, LightSet};
use crate::material::{Material, Normalization, SpecularModel, sanitize_f32};

/// One fragment to shade: where it is and which way its surface faces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fragment {
    /// The shaded point, in the space of the lights and the eye.
    pub position: Vec3,
    /// The surface normal there (any length; renormalized before use).
    pub normal: Vec3,
}

/// `N` 3-vectors in structure-of-arrays form: all x components, then all y, then all z.
///
/// ```
/// use nyquist_shade::Vec3Soa;
/// use nyquist_shade::glam::Vec3;
/// let mut v = Vec3Soa::<8>::from_fn(|i| Vec3::new(i as f32, 0.0, 1.0));
/// v.set(3, Vec3::ONE);
/// assert_eq!(v.get(3), Vec3::ONE);
/// assert_eq!(v.x[7], 7.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3Soa<const N: usize> {
    /// The x components (or red channels).
    pub x: [f32; N],
    /// The y components (or green channels).
    pub y: [f32; N],
    /// The z components (or blue channels).
    pub z: [f32; N],
}

impl<const N: usize> Vec3Soa<N> {
    /// The same vector in every lane.
    pub fn splat(v: Vec3) -> Self {
        Self {
            x: [v.x; N],
            y: [v.y; N],
            z: [v.z; N],
        }
    }

    /// Lane `i` is `f(i)`.
    pub fn from_fn(mut f: impl FnMut(usize) -> Vec3) -> Self {
        let mut out = Self::splat(Vec3::ZERO);
        for i in 0..N {
            out.set(i, f(i));
        }
        out
    }

    /// Lane `i`.
    ///
    /// # Panics
    ///
    /// If `i >= N`.
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lane `i`.
    ///
    /// # Panics
    ///
    /// If `i >= N`.
    pub fn set(&mut self, i: usize, v: Vec3) {
        self.x[i] = v.x;
        self.y[i] = v.y;
        self.z[i] = v.z;
    }

    #[inline(always)]
    pub(crate) fn lanes(&self) -> Vec3Lanes<N> {
        Vec3Lanes {
            x: Lanes(self.x),
            y: Lanes(self.y),
            z: Lanes(self.z),
        }
    }

    #[inline(always)]
    pub(crate) fn from_lanes(v: Vec3Lanes<N>) -> Self {
        Self {
            x: v.x.0,
            y: v.y.0,
            z: v.z.0,
        }
    }
}

/// `N` fragments for [`shade_batch`], with optional per-fragment coefficients (from textures).
///
/// A per-fragment coefficient replaces the material's for that lane, clamped to
/// [0, `f32::MAX`] exactly as [`Material::with_diffuse`] clamps, so that lane `i` shades like
/// [`shade`] with `material.with_diffuse(kd.get(i))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragments<const N: usize> {
    /// The shaded points.
    pub position: Vec3Soa<N>,
    /// The normals (any length).
    pub normal: Vec3Soa<N>,
    /// Per-fragment `ka`, or the material's.
    pub ka: Option<Vec3Soa<N>>,
    /// Per-fragment `kd`, or the material's.
    pub kd: Option<Vec3Soa<N>>,
    /// Per-fragment `ks`, or the material's.
    pub ks: Option<Vec3Soa<N>>,
}

impl<const N: usize> Fragments<N> {
    /// Fragments that take every coefficient from the material.
    pub fn new(position: Vec3Soa<N>, normal: Vec3Soa<N>) -> Self {
        Self {
            position,
            normal,
            ka: None,
            kd: None,
            ks: None,
        }
    }
}

/// The radiance leaving one fragment towards the eye, in linear RGB (see the module docs for the
/// formula and the rules for the hard cases).
///
/// ```
/// use nyquist_shade::{shade, Fragment, Light, LightSet, Material};
/// use nyquist_shade::glam::Vec3;
/// let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
/// // A point light 2 units above the fragment: irradiance I / r^2 = 8 / 4 at normal incidence.
/// let lights = LightSet::new(&[Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::splat(8.0)).unwrap()]);
/// let fragment = Fragment { position: Vec3::ZERO, normal: Vec3::Y };
/// assert_eq!(shade(&material, &lights, Vec3::new(0.0, 5.0, 5.0), fragment), Vec3::splat(2.0));
/// ```
pub fn shade(material: &Material, lights: &LightSet, eye: Vec3, fragment: Fragment) -> Vec3 {
    let position = Vec3Soa::<1>::splat(fragment.position).lanes();
    let normal = Vec3Soa::<1>::splat(fragment.normal).lanes();
    let c = shade_lanes(
        material,
        lights,
        eye,
        position,
        normal,
        Vec3Lanes::splat(material.ka()),
        Vec3Lanes::splat(material.kd()),
        Vec3Lanes::splat(material.ks()),
    );
    Vec3::new(c.x.0[0], c.y.0[0], c.z.0[0])
}

/// [`shade`] on `N` fragments at once (8 or 16 suit SSE2, AVX2 and AVX-512), written so that
/// LLVM vectorizes it. Lane `i` of the result equals, to the bit, [`shade`] on fragment `i`
/// with that lane's coefficients.
///
/// ```
/// use nyquist_shade::{shade, shade_batch, Fragment, Fragments, Light, LightSet, Material, Vec3Soa};
/// use nyquist_shade::glam::Vec3;
/// let material = Material::new(Vec3::splat(0.1), Vec3::splat(0.5), Vec3::splat(0.5), 32.0).unwrap();
/// let lights = LightSet::new(&[Light::point(Vec3::new(1.0, 3.0, 2.0), Vec3::splat(9.0)).unwrap()]);
/// let eye = Vec3::new(0.0, 0.0, 4.0);
/// let position = Vec3Soa::<8>::from_fn(|i| Vec3::new(i as f32 * 0.1, 0.0, 0.0));
/// let normal = Vec3Soa::<8>::splat(Vec3::Z);
/// let colors = shade_batch(&material, &lights, eye, &Fragments::new(position, normal));
/// for i in 0..8 {
///     let one = Fragment { position: position.get(i), normal: Vec3::Z };
///     assert_eq!(colors.get(i), shade(&material, &lights, eye, one));
/// }
/// ```
#[inline(always)]
pub fn shade_batch<const N: usize>(
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
    fragments: &Fragments<N>,
) -> Vec3Soa<N> {
    let coefficient = |per_fragment: &Option<Vec3Soa<N>>, uniform: Vec3| match per_fragment {
        Some(values) => values.lanes().map(sanitize_f32),
        None => Vec3Lanes::splat(uniform),
    };
    let c = shade_lanes(
        material,
        lights,
        eye,
        fragments.position.lanes(),
        fragments.normal.lanes(),
        coefficient(&fragments.ka, material.ka()),
        coefficient(&fragments.kd, material.kd()),
        coefficient(&fragments.ks, material.ks()),
    );
    Vec3Soa::from_lanes(c)
}

/// The light a fragment receives, before the coefficients multiply: what Gouraud shading
/// interpolates when `ka`, `kd` or `ks` come from a texture per pixel.
///
/// `shade(m, lights, eye, f)` equals `light_sums(m, lights, eye, f).color(&m)` to the bit. With
/// a texture, shade the vertices with [`light_sums`], [`LightSums::interpolate`] them at the
/// pixel, and call [`LightSums::color`] with `m.with_diffuse(texel)`: lighting per vertex,
/// texture per pixel, the classic textured Gouraud.
///
/// ```
/// use nyquist_shade::{light_sums, shade, Fragment, Light, LightSet, LightSums, Material};
/// use nyquist_shade::glam::Vec3;
/// let m = Material::new(Vec3::splat(0.1), Vec3::ONE, Vec3::splat(0.5), 20.0).unwrap();
/// let lights = LightSet::new(&[Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::splat(9.0)).unwrap()]);
/// let (eye, f) = (Vec3::new(0.0, 0.0, 4.0), Fragment { position: Vec3::ZERO, normal: Vec3::Z });
/// let sums = light_sums(&m, &lights, eye, f);
/// assert_eq!(sums.color(&m), shade(&m, &lights, eye, f));
/// let texel = Vec3::new(0.2, 0.4, 0.6);
/// assert_eq!(sums.color(&m.with_diffuse(texel)), shade(&m.with_diffuse(texel), &lights, eye, f));
/// let mid = LightSums::interpolate([sums, sums, sums], Vec3::splat(1.0 / 3.0));
/// assert!((mid.diffuse - sums.diffuse).abs().max_element() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LightSums {
    /// The summed ambient intensity `Ia`.
    pub ambient: Vec3,
    /// `sum of E max(0, n.l)` over the lights (E = `I/r^2` or a directional irradiance),
    /// saturated at `f32::MAX`.
    pub diffuse: Vec3,
    /// `sum of E s` with `s` the specular lobe (times `n.l` when energy-normalized), saturated.
    pub specular: Vec3,
}

impl LightSums {
    /// `ka Ia + kd D d + ks S s` with `d`, `s` the material's [`Material::diffuse_scale`] and
    /// [`Material::specular_scale`], clamped to [0, `f32::MAX`].
    pub fn color(&self, material: &Material) -> Vec3 {
        let lanes = |v: Vec3| Vec3Soa::<1>::splat(v).lanes();
        let c = combine_lanes(
            material,
            self.ambient,
            lanes(material.ka()),
            lanes(material.kd()),
            lanes(material.ks()),
            (lanes(self.diffuse), lanes(self.specular)),
        );
        Vec3Soa::from_lanes(c).get(0)
    }

    /// `b0 s0 + b1 s1 + b2 s2`, field by field, saturating.
    pub fn interpolate(sums: [LightSums; 3], bary: Vec3) -> LightSums {
        let field = |f: fn(&LightSums) -> Vec3| {
            let v = f(&sums[0]) * bary.x + f(&sums[1]) * bary.y + f(&sums[2]) * bary.z;
            v.min(Vec3::splat(f32::MAX))
        };
        LightSums {
            ambient: field(|s| s.ambient),
            diffuse: field(|s| s.diffuse),
            specular: field(|s| s.specular),
        }
    }
}

/// The [`LightSums`] of one fragment: everything of [`shade`] but the coefficients.
pub fn light_sums(
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
    fragment: Fragment,
) -> LightSums {
    let position = Vec3Soa::<1>::splat(fragment.position).lanes();
    let normal = Vec3Soa::<1>::splat(fragment.normal).lanes();
    let (diffuse, specular) = light_sums_lanes(material, lights, eye, position, normal);
    LightSums {
        ambient: lights.ambient(),
        diffuse: Vec3Soa::from_lanes(diffuse).get(0),
        specular: Vec3Soa::from_lanes(specular).get(0),
    }
}

/// The model on `N` lanes; the one implementation behind [`shade`] and [`shade_batch`].
#[allow(clippy::too_many_arguments)] // the kernel's inputs, unpacked once by its two callers
#[inline(always)]
fn shade_lanes<const N: usize>(
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
    position: Vec3Lanes<N>,
    normal: Vec3Lanes<N>,
    ka: Vec3Lanes<N>,
    kd: Vec3Lanes<N>,
    ks: Vec3Lanes<N>,
) -> Vec3Lanes<N> {
    let sums = light_sums_lanes(material, lights, eye, position, normal);
    combine_lanes(material, lights.ambient(), ka, kd, ks, sums)
}

/// The saturated sums `(sum of E max(0, n.l), sum of E s)` on `N` lanes.
#[inline(always)]
fn light_sums_lanes<const N: usize>(
    material: &Material,
    lights: &LightSet,
    eye: Vec3,
    position: Vec3Lanes<N>,
    normal: Vec3Lanes<N>,
) -> (Vec3Lanes<N>, Vec3Lanes<N>) {
    let n = normal.normalize_or_zero();
    let v = (Vec3Lanes::splat(eye) - position).normalize_or_zero();
    let energy = material.normalization() == Normalization::Energy;

    // Sum the irradiance-weighted lobes over the lights; the coefficients multiply once, after.
    let mut diffuse = Vec3Lanes::zero(); // sum of E max(0, n.l)
    let mut specular = Vec3Lanes::zero(); // sum of E s
    for light in lights.direct() {
        // Direction to the light and irradiance E, per lane.
        let (l, irradiance) = match light.kind() {
            LightKind::Point {
                position: light_position,
                intensity,
            } => {
                let lv = Vec3Lanes::splat(light_position) - position;
                let d2 = lv.dot(lv);
                // r = 0: no direction and no irradiance (the rule in the module docs).
                let inv_r = d2.map(|d2| 1.0 / d2.sqrt()).where_positive(d2);
                let inv_r2 = d2.map(|d2| (1.0 / d2).min(f32::MAX)).where_positive(d2);
                let irradiance = Vec3Lanes::splat(intensity)
                    .scale(inv_r2)
                    .map(|e| e.min(f32::MAX));
                (lv.scale(inv_r), irradiance)
            }
            LightKind::Directional {
                to_light,
                intensity,
            } => (Vec3Lanes::splat(to_light), Vec3Lanes::splat(intensity)),
            // `LightSet` keeps ambient lights out of `direct()`; nothing to add here.
            LightKind::Ambient { .. } => continue,
        };

        // Lambert.
        let ndl = n.dot(l).max(0.0);
        diffuse = diffuse + irradiance.scale(ndl);

        // The specular cosine, zero on the unlit side (no leak).
        let cosine = match material.model() {
            SpecularModel::BlinnPhong => n.dot((l + v).normalize_or_zero()),
            SpecularModel::Phong => (n.scale(ndl * 2.0) - l).dot(v),
        };
        let mut lobe = material.exponent().pow_lanes(cosine).where_positive(ndl);
        if energy {
            lobe = lobe * ndl;
        }
        specular = specular + irradiance.scale(lobe);
    }

    // Clamp the sums before the coefficients multiply, so that 0 * inf never happens.
    let saturate = |x: f32| x.min(f32::MAX);
    (diffuse.map(saturate), specular.map(saturate))
}

/// `ka Ia + (kd D) d + (ks S) s` on `N` lanes, clamped to [0, `f32::MAX`].
#[inline(always)]
fn combine_lanes<const N: usize>(
    material: &Material,
    ambient_intensity: Vec3,
    ka: Vec3Lanes<N>,
    kd: Vec3Lanes<N>,
    ks: Vec3Lanes<N>,
    (diffuse, specular): (Vec3Lanes<N>, Vec3Lanes<N>),
) -> Vec3Lanes<N> {
    let ambient = ka.mul_uniform(ambient_intensity);
    let diffuse = kd
        .mul(diffuse)
        .scale(Lanes::splat(material.diffuse_scale()));
    let specular = ks
        .mul(specular)
        .scale(Lanes::splat(material.specular_scale()));
    (ambient + diffuse + specular).map(sanitize_f32)
}
