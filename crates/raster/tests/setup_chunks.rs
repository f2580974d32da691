//! The rasterizer's setup pass (eight triangles at a time through the early tests, then the
//! full setup one by one) against `TriangleSetup::new` per triangle: the same setups, to the
//! bit, and the same counts of every rejection, at every SIMD level, over several chunks and a
//! tail that is not a multiple of eight.

use nyquist_raster::{
    CullMode, DrawStats, FrontFace, PixelRect, RasterState, Rasterizer, Rejection, SampleCount,
    SimdLevel, TriangleSetup, VisibilityBuffer, WindowVertex,
};
use proptest::prelude::*;

/// What `draw` must report, from the reference one triangle at a time; and the reference's setup
/// of every triangle that is rasterized.
fn reference(
    vertices: &[WindowVertex],
    tris: &[[u32; 3]],
    state: &RasterState,
    target: PixelRect,
    samples: SampleCount,
) -> (DrawStats, Vec<Option<TriangleSetup>>) {
    let mut stats = DrawStats {
        submitted: tris.len(),
        ..DrawStats::default()
    };
    let setups = tris
        .iter()
        .map(|tri| {
            let v = tri.map(|i| vertices.get(i as usize).copied());
            let [Some(a), Some(b), Some(c)] = v else {
                stats.invalid += 1;
                return None;
            };
            match TriangleSetup::new(&[a, b, c], state.cull, state.front_face, target, samples) {
                Ok(t) => {
                    stats.rasterized += 1;
                    let rows = nyquist_raster::band_rows(samples) as i32;
                    stats.binned += ((t.bbox.y1 - 1) / rows - t.bbox.y0 / rows + 1) as usize;
                    Some(t)
                }
                Err(why) => {
                    *match why {
                        Rejection::OutOfRange => &mut stats.invalid,
                        Rejection::Degenerate => &mut stats.degenerate,
                        Rejection::Culled => &mut stats.culled,
                        Rejection::Outside => &mut stats.outside,
                    } += 1;
                    None
                }
            }
        })
        .collect();
    (stats, setups)
}

fn check(
    vertices: &[WindowVertex],
    tris: &[[u32; 3]],
    state: &RasterState,
    samples: SampleCount,
) -> Result<(), TestCaseError> {
    let (w, h) = (96, 64);
    let full = PixelRect::new(0, 0, w as i32, h as i32);
    let target = state.scissor.map_or(full, |s| s.intersect(&full));
    let (want_stats, want) = reference(vertices, tris, state, target, samples);
    for level in [SimdLevel::Portable, SimdLevel::Auto] {
        let mut r = Rasterizer::new(1).expect("a thread pool").with_simd(level);
        let mut vis = VisibilityBuffer::new(w, h, samples).expect("a small target");
        let stats = r.draw(&mut vis, vertices, tris, state);
        prop_assert_eq!(stats, want_stats, "{:?}", level);
        for (id, want) in want.iter().enumerate() {
            if let Some(want) = want {
                prop_assert_eq!(r.setup(id as u32), want, "triangle {} at {:?}", id, level);
            }
        }
    }
    Ok(())
}

/// A window coordinate: mostly on or near the 96 x 64 target, some far off it, some beyond the
/// guard band or not finite.
fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => -8.0f32..104.0,
        1 => -20000.0f32..20000.0,
        1 => prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(16384.0), Just(-16384.0)],
    ]
}

fn vertex() -> impl Strategy<Value = WindowVertex> {
    (coordinate(), coordinate(), 0.0f32..1.0)
        .prop_map(|(x, y, z)| WindowVertex::new(x, y, z, 1.0 / (1.0 + z)))
}

fn state() -> impl Strategy<Value = RasterState> {
    (
        prop_oneof![
            Just(CullMode::None),
            Just(CullMode::Back),
            Just(CullMode::Front)
        ],
        prop_oneof![
            Just(FrontFace::CounterClockwise),
            Just(FrontFace::Clockwise)
        ],
        prop_oneof![
            3 => Just(None),
            1 => (0i32..96, 0i32..64, 0i32..96, 0i32..64)
                .prop_map(|(x, y, w, h)| Some(PixelRect::new(x, y, x + w, y + h))),
        ],
    )
        .prop_map(|(cull, front_face, scissor)| RasterState {
            cull,
            front_face,
            scissor,
            ..RasterState::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Up to three setup chunks (2048 triangles each) with a ragged tail; indices mostly in
    /// range, a few past the end or wild.
    #[test]
    fn setup_pass_is_the_reference(
        vertices in prop::collection::vec(vertex(), 1..300),
        picks in prop::collection::vec((0u32..320, 0u32..64), 1..5000),
        state in state(),
        samples in prop_oneof![Just(SampleCount::X1), Just(SampleCount::X4), Just(SampleCount::X16)],
    ) {
        let n = vertices.len() as u32;
        let flat: Vec<u32> = picks
            .iter()
            .map(|&(i, wild)| match wild {
                0 => u32::MAX - i,
                1 => n + i % 3,
                _ => i % n,
            })
            .collect();
        let tris: Vec<[u32; 3]> = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        check(&vertices, &tris, &state, samples)?;
    }
}

/// A closed mesh's worth of small triangles of both windings, shared vertices, in one chunk
/// and a tail: nothing invalid, so the AVX2 gathers read every index.
#[test]
fn setup_pass_is_the_reference_on_a_grid_mesh() {
    let (cols, rows) = (40u32, 30u32);
    let vertices: Vec<WindowVertex> = (0..=rows)
        .flat_map(|j| {
            (0..=cols).map(move |i| {
                let wobble = ((i * 7 + j * 13) % 5) as f32 * 0.1;
                WindowVertex::new(i as f32 * 2.4 + wobble, j as f32 * 2.1 - wobble, 0.5, 1.0)
            })
        })
        .collect();
    let at = |i: u32, j: u32| j * (cols + 1) + i;
    let mut tris = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            tris.push([at(i, j), at(i + 1, j), at(i, j + 1)]);
            tris.push([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
            tris.push([at(i, j), at(i, j + 1), at(i + 1, j)]); // the other winding
        }
    }
    tris.push([0, 0, 1]); // degenerate
    for cull in [CullMode::None, CullMode::Back, CullMode::Front] {
        let state = RasterState {
            cull,
            ..RasterState::default()
        };
        check(&vertices, &tris, &state, SampleCount::X1).unwrap();
    }
}
