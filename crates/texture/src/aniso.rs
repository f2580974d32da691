//! N-probe anisotropic filtering as `EXT_texture_filter_anisotropic` describes it.
//!
//! In: a footprint (two derivative vectors). Out: the average of N isotropic (trilinear) probes
//! spaced along the footprint's major axis.
//!
//! With Px = |d(s,t)/dx| and Py = |d(s,t)/dy| in base texels, Pmax = max, Pmin = min:
//! N = min(ceil(Pmax / max(Pmin, 1)), maxAniso), lambda = log2(Pmax / N). The probes sit at
//! st + major * ((i + 1/2) / N - 1/2), i = 0..N, evenly covering the major axis' extent of one
//! pixel. The extension leaves the probe placement to the implementation; this is the common one.
//!
//! The minor axis counts as at least one texel (the extension's formula is `Pmax / Pmin`): a
//! bilinear probe already spans a texel, so a footprint thinner than that needs no more
//! probes than its length in texels, and one shorter than a texel is one bilinear lookup. The
//! plain ratio would give a magnified sliver (0.3 by 0.02 texels) 15 probes a fiftieth of a
//! texel apart, all but equal. `nyquist report --only texture` measures both.

use crate::Texture2D;
use crate::sampler::Sampler;
use crate::texture::StFootprint;
use nyquist_math::glam::{Vec2, Vec4};

/// Number of probes and the major axis (in st units) of a footprint under a limit of
/// `max_aniso`. `width` and `height` convert st lengths to base texels.
///
/// Inlined so that the lane loop of `batch` runs it at the caller's SIMD level.
#[inline(always)]
pub(crate) fn probes(
    fp: &StFootprint,
    width: u32,
    height: u32,
    max_aniso: f32,
) -> (u32, Vec2, f32) {
    let texels = Vec2::new(width as f32, height as f32);
    let px = (fp.dx * texels).length();
    let py = (fp.dy * texels).length();
    let (pmax, pmin, major) = if px >= py {
        (px, py, fp.dx)
    } else {
        (py, px, fp.dy)
    };
    let ratio = (pmax / pmin.max(1.0)).ceil();
    // One probe for a footprint under a texel long, and for a NaN one.
    let n = if ratio >= 1.0 {
        ratio.min(max_aniso)
    } else {
        1.0
    };
    (n as u32, major, crate::lod::log2(pmax / n))
}

/// The `EXT_texture_filter_anisotropic` lookup.
pub(crate) fn sample(tex: &Texture2D, sampler: &Sampler, fp: &StFootprint) -> Vec4 {
    let (n, major, lambda) = probes(fp, tex.width(), tex.height(), sampler.anisotropy_limit());
    let lambda = sampler.lod.apply(lambda);
    if n == 1 {
        return tex.sample_isotropic(sampler, fp.st, lambda);
    }
    let mut sum = Vec4::ZERO;
    for i in 0..n {
        let offset = (i as f32 + 0.5) / n as f32 - 0.5;
        sum += tex.sample_isotropic(sampler, fp.st + major * offset, lambda);
    }
    sum / n as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probe_counts_follow_the_extension() {
        let fp = |dx: Vec2, dy: Vec2| StFootprint {
            st: Vec2::ZERO,
            dx,
            dy,
        };
        // 8:1 footprint on a 64x64 texture: 8 probes at lambda log2(8 / 8) = 0.
        let (n, _, l) = probes(
            &fp(Vec2::new(8.0 / 64.0, 0.0), Vec2::new(0.0, 1.0 / 64.0)),
            64,
            64,
            16.0,
        );
        assert_eq!((n, l), (8, 0.0));
        // Limited to 4: lambda log2(8 / 4) = 1.
        let (n, _, l) = probes(
            &fp(Vec2::new(8.0 / 64.0, 0.0), Vec2::new(0.0, 1.0 / 64.0)),
            64,
            64,
            4.0,
        );
        assert_eq!((n, l), (4, 1.0));
        // 2.5:1 rounds up to 3 probes.
        let (n, ..) = probes(
            &fp(Vec2::new(0.0, 5.0 / 64.0), Vec2::new(2.0 / 64.0, 0.0)),
            64,
            64,
            16.0,
        );
        assert_eq!(n, 3);
        // No footprint: one probe.
        assert_eq!(probes(&fp(Vec2::ZERO, Vec2::ZERO), 64, 64, 16.0).0, 1);
        // A minor axis under a texel counts as one: 0.3 x 0.02 texels is one bilinear lookup
        // (the plain ratio would give 15 probes), 5 x 0.1 texels five probes at lambda 0.
        let (n, _, l) = probes(
            &fp(Vec2::new(0.3 / 64.0, 0.0), Vec2::new(0.0, 0.02 / 64.0)),
            64,
            64,
            16.0,
        );
        assert_eq!(n, 1);
        assert!((l - 0.3f32.log2()).abs() < 1e-3, "{l}");
        let (n, _, l) = probes(
            &fp(Vec2::new(0.0, 0.1 / 64.0), Vec2::new(5.0 / 64.0, 0.0)),
            64,
            64,
            16.0,
        );
        assert_eq!((n, l), (5, 0.0));
        // A line of zero width: its length in probes, not the limit.
        assert_eq!(
            probes(&fp(Vec2::new(3.0 / 64.0, 0.0), Vec2::ZERO), 64, 64, 16.0).0,
            3
        );
        // NaN: one probe.
        let nan = Vec2::splat(f32::NAN);
        assert_eq!(probes(&fp(nan, nan), 64, 64, 16.0).0, 1);
    }
}
