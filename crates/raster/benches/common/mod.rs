//! What the raster benches share: a deterministic generator of their random inputs.

/// A deterministic generator (64-bit LCG), so that every run times the same inputs.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// The next value in [0, 1), with 24 random bits.
    pub(crate) fn unit(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
}
