//! Helpers shared by the integration tests.

/// xorshift64*: a small deterministic generator for test scenes.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// The next 64 random bits.
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `[lo, hi)`.
    pub(crate) fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * ((self.next() >> 40) as f32 / (1u64 << 24) as f32)
    }

    /// Uniform in `0..n`.
    pub(crate) fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// `count` random triangles over a `w` x `h` target (and a margin around it), each of a size
/// drawn from `sizes` (half-extent in pixels), with tilted depth planes in `[0, 1]` and `1/w`
/// in `[0.2, 2]`.
pub(crate) fn random_scene(
    rng: &mut Rng,
    count: usize,
    (w, h): (f32, f32),
    sizes: &[f32],
) -> (Vec<nyquist_raster::WindowVertex>, Vec<[u32; 3]>) {
    let mut verts = Vec::new();
    let mut tris = Vec::new();
    for i in 0..count {
        let size = sizes[(i + rng.below(2) as usize) % sizes.len()];
        let (cx, cy) = (rng.range(-10.0, w + 10.0), rng.range(-10.0, h + 10.0));
        let first = verts.len() as u32;
        for _ in 0..3 {
            verts.push(nyquist_raster::WindowVertex::new(
                cx + rng.range(-size, size),
                cy + rng.range(-size, size),
                rng.range(0.0, 1.0),
                rng.range(0.2, 2.0),
            ));
        }
        tris.push([first, first + 1, first + 2]);
    }
    (verts, tris)
}
