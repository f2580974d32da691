//! Watertightness: meshes of triangles that share edges cover every sample exactly once, at 1x
//! and every MSAA rate; and the D3D fill-rule cases with their exact masks.
//!
//! Counting hits with a z-buffer is not direct (only the winner is stored), so every mesh is
//! checked two ways:
//! - **the fast rasterizer, drawn twice** with [`DepthFunc::Always`], once in submission order
//!   and once reversed. With `Always` the last triangle to cover a sample owns it, so a sample
//!   covered once has the same owner both times; a sample covered by two or more triangles has
//!   its last coverer in one draw and its first in the other, which differ; an uncovered sample
//!   has no owner. So "covered exactly once" is "both owners equal and present".
//! - **the scalar reference**, [`TriangleSetup::covers_sample`], counting every hit.

use nyquist_raster::*;

use crate::common::Rng;

const ALL_COUNTS: [SampleCount; 5] = [
    SampleCount::X1,
    SampleCount::X2,
    SampleCount::X4,
    SampleCount::X8,
    SampleCount::X16,
];

/// Width and height of the test target: odd sizes, more than one band of rows.
const W: u32 = 97;
const H: u32 = 71;

fn always() -> RasterState {
    RasterState {
        depth_func: DepthFunc::Always,
        ..RasterState::default()
    }
}

/// The fast rasterizer's verdict per sample: `Some(owner)` if covered exactly once, `None` if
/// not covered, and a panic naming the sample if covered more than once.
fn owners_fast(
    raster: &mut Rasterizer,
    (w, h): (u32, u32),
    n: SampleCount,
    verts: &[WindowVertex],
    tris: &[[u32; 3]],
    what: &str,
) -> Vec<Option<u32>> {
    let mut fwd = VisibilityBuffer::new(w, h, n).unwrap();
    let mut rev = VisibilityBuffer::new(w, h, n).unwrap();
    let reversed: Vec<[u32; 3]> = tris.iter().rev().copied().collect();
    raster.draw(&mut fwd, verts, tris, &always());
    raster.draw(&mut rev, verts, &reversed, &always());
    let last = tris.len() as u32 - 1;
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            for s in 0..n.get() {
                let (a, b) = (fwd.id(x, y, s), rev.id(x, y, s));
                let b = if b == NO_TRIANGLE { b } else { last - b };
                assert_eq!(
                    a, b,
                    "{what}, {n:?}: sample {s} of pixel ({x}, {y}) is covered more than once \
                     (last owner {a}, first owner {b})"
                );
                out.push((a != NO_TRIANGLE).then_some(a));
            }
        }
    }
    out
}

/// The scalar reference's hit count per sample.
fn counts_scalar(
    (w, h): (u32, u32),
    n: SampleCount,
    verts: &[WindowVertex],
    tris: &[[u32; 3]],
) -> Vec<u32> {
    let mut count = vec![0u32; (w * h) as usize * n.get()];
    for t in tris {
        let v = t.map(|i| verts[i as usize]);
        let Ok(setup) = TriangleSetup::new(
            &v,
            CullMode::None,
            FrontFace::CounterClockwise,
            PixelRect::new(0, 0, w as i32, h as i32),
            n,
        ) else {
            continue;
        };
        let r = setup.bbox;
        for y in r.y0..r.y1 {
            for x in r.x0..r.x1 {
                for s in 0..n.get() {
                    if setup.covers_sample(x, y, s, n) {
                        count[((y as u32 * w + x as u32) as usize) * n.get() + s] += 1;
                    }
                }
            }
        }
    }
    count
}

/// Every sample of the `W` x `H` target is covered exactly once, by both methods, at every rate.
fn assert_covers_screen_once(verts: &[WindowVertex], tris: &[[u32; 3]], what: &str) {
    assert_covers_once((W, H), verts, tris, what);
}

/// Every sample of a `w` x `h` target is covered exactly once, by both methods, at every rate.
fn assert_covers_once(size: (u32, u32), verts: &[WindowVertex], tris: &[[u32; 3]], what: &str) {
    let w = size.0;
    let mut raster = Rasterizer::new(2).unwrap();
    for n in ALL_COUNTS {
        let owners = owners_fast(&mut raster, size, n, verts, tris, what);
        let missing = owners.iter().position(Option::is_none);
        assert!(
            missing.is_none(),
            "{what}, {n:?}: sample {missing:?} (pixel-major) uncovered"
        );
        let counts = counts_scalar(size, n, verts, tris);
        if let Some(i) = counts.iter().position(|&c| c != 1) {
            let (p, s) = (i / n.get(), i % n.get());
            panic!(
                "{what}, {n:?}: scalar reference covers sample {s} of pixel ({}, {}) {} times",
                p as u32 % w,
                p as u32 / w,
                counts[i]
            );
        }
    }
}

/// A `cols` x `rows` grid over `[x0, x1] x [y0, y1]`, interior vertices jittered by up to
/// `jitter` of a cell (at most 0.2, so every quad stays convex and both diagonals are valid),
/// a quarter of them instead moved exactly onto a sample position of `on_samples` in their pixel
/// (cells must be over 4 pixels wide for that to keep the quads convex), each cell split along a
/// random diagonal, each triangle with a random winding.
#[allow(clippy::too_many_arguments)]
fn jittered_grid(
    rng: &mut Rng,
    (x0, y0, x1, y1): (f32, f32, f32, f32),
    cols: usize,
    rows: usize,
    jitter: f32,
    on_samples: Option<SampleCount>,
) -> (Vec<WindowVertex>, Vec<[u32; 3]>) {
    assert!(jitter <= 0.2);
    let (cw, ch) = ((x1 - x0) / cols as f32, (y1 - y0) / rows as f32);
    let mut verts = Vec::new();
    for j in 0..=rows {
        for i in 0..=cols {
            let (mut x, mut y) = (x0 + i as f32 * cw, y0 + j as f32 * ch);
            if i > 0 && i < cols && j > 0 && j < rows {
                if let Some(n) = on_samples.filter(|_| rng.below(4) == 0) {
                    // Exactly on a sample point of the pixel it falls in.
                    let (sx, sy) = n.position(rng.below(n.get() as u64) as usize);
                    x = x.floor() + sx;
                    y = y.floor() + sy;
                } else {
                    x += rng.range(-jitter, jitter) * cw;
                    y += rng.range(-jitter, jitter) * ch;
                }
            }
            verts.push(WindowVertex::new(x, y, 0.5, 1.0));
        }
    }
    let at = |i: usize, j: usize| (j * (cols + 1) + i) as u32;
    let mut tris = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            let pair = if rng.below(2) == 0 {
                [[a, b, c], [a, c, d]]
            } else {
                [[a, b, d], [b, c, d]]
            };
            for t in pair {
                tris.push(if rng.below(2) == 0 {
                    t
                } else {
                    [t[0], t[2], t[1]]
                });
            }
        }
    }
    (verts, tris)
}

#[test]
fn regular_full_screen_grid() {
    let mut rng = Rng(1);
    let (v, t) = jittered_grid(
        &mut rng,
        (-3.0, -5.0, W as f32 + 4.0, H as f32 + 2.0),
        26,
        19,
        0.0,
        None,
    );
    assert_covers_screen_once(&v, &t, "regular grid");
}

#[test]
fn jittered_grids_with_vertices_on_samples() {
    for (seed, n) in [
        (2, SampleCount::X1),
        (3, SampleCount::X4),
        (4, SampleCount::X16),
    ] {
        let mut rng = Rng(seed);
        let (v, t) = jittered_grid(
            &mut rng,
            (-2.0, -2.0, W as f32 + 2.0, H as f32 + 2.0),
            23,
            17,
            0.2,
            Some(n),
        );
        assert_covers_screen_once(&v, &t, &format!("jittered grid seed {seed}"));
    }
}

/// Triangles much smaller than a pixel and than the sample spacing.
#[test]
fn sub_pixel_grid() {
    let mut rng = Rng(5);
    let (v, t) = jittered_grid(
        &mut rng,
        (-1.0, -1.0, W as f32 + 1.0, H as f32 + 1.0),
        140,
        100,
        0.2,
        None,
    );
    assert!(t.len() > 25_000);
    assert_covers_screen_once(&v, &t, "sub-pixel grid");
}

/// A closed fan around a vertex exactly on a sample point; the rim far outside the screen.
#[test]
fn fan_around_a_vertex_on_a_sample() {
    for (centre, wedges) in [
        ((40.5, 30.5), 7),
        ((40.375, 30.125), 24),
        ((13.0625, 60.0), 61),
    ] {
        let mut verts = vec![WindowVertex::new(centre.0, centre.1, 0.5, 1.0)];
        for k in 0..wedges {
            let a = std::f32::consts::TAU * (k as f32 + 0.3) / wedges as f32;
            let r = 2000.0 + 37.0 * k as f32;
            verts.push(WindowVertex::new(
                centre.0 + r * a.cos(),
                centre.1 + r * a.sin(),
                0.5,
                1.0,
            ));
        }
        let tris: Vec<[u32; 3]> = (0..wedges)
            .map(|k| [0, 1 + k as u32, 1 + ((k + 1) % wedges) as u32])
            .collect();
        assert_covers_screen_once(&verts, &tris, &format!("fan at {centre:?}"));
    }
}

/// Huge triangles with vertices at the edge of the guard band, meeting at jittered points on
/// the screen.
#[test]
fn huge_triangles_across_the_guard_band() {
    let g = GUARD_BAND_PX;
    let mut rng = Rng(6);
    // The second point lies above the diagonal y = x (y < x), inside the half it splits.
    let inner = [
        (rng.range(5.0, 90.0), rng.range(5.0, 65.0)),
        (rng.range(50.0, 90.0), rng.range(5.0, 45.0)),
    ];
    // A big square around everything, its corners at the guard band, split through the
    // on-screen points as a fan of fans.
    let mut verts = vec![
        WindowVertex::new(-g, -g, 0.5, 1.0),
        WindowVertex::new(g, -g, 0.5, 1.0),
        WindowVertex::new(g, g, 0.5, 1.0),
        WindowVertex::new(-g, g, 0.5, 1.0),
        WindowVertex::new(inner[0].0, inner[0].1, 0.5, 1.0),
    ];
    let tris = vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]];
    assert_covers_screen_once(&verts, &tris, "guard-band fan");

    // The same square split along its diagonal, then that diagonal split again through a
    // second point near the screen: long edges between far-away vertices.
    verts.truncate(4);
    verts.push(WindowVertex::new(inner[1].0, inner[1].1, 0.5, 1.0));
    let tris = vec![[0, 1, 4], [1, 2, 4], [0, 4, 2], [0, 2, 3]];
    assert_covers_screen_once(&verts, &tris, "guard-band split diagonal");
}

/// Slivers of aspect ~1e6: a fan of hundreds of wedges whose centre is 15000 pixels left of
/// a 97 x 8 target and whose rim is split every 1/64 pixel.
#[test]
fn slivers_of_aspect_a_million() {
    let centre = WindowVertex::new(-15000.0, 4.3, 0.5, 1.0);
    let mut verts = vec![centre];
    let (top, bottom, step) = (-3.0f32, 11.0f32, 1.0 / 64.0);
    let count = ((bottom - top) / step) as usize;
    for k in 0..=count {
        verts.push(WindowVertex::new(200.0, top + k as f32 * step, 0.5, 1.0));
    }
    let tris: Vec<[u32; 3]> = (1..=count as u32).map(|k| [0, k, k + 1]).collect();
    // Width at the rim 1/64 pixel, length ~15200 pixels.
    let aspect = 15200.0 / step;
    assert!(
        aspect > 9.0e5 && tris.len() > 800,
        "{aspect} {}",
        tris.len()
    );
    assert_covers_once((W, 8), &verts, &tris, "sliver fan");
}

// ---- The D3D fill-rule cases, with exact masks ----

/// The covered samples of a single triangle on a 4 x 4 target, as (x, y, s), via the fast
/// rasterizer, after checking it against the scalar reference.
fn covered(v: [(f32, f32); 3], n: SampleCount) -> Vec<(u32, u32, usize)> {
    let verts = v.map(|(x, y)| WindowVertex::new(x, y, 0.5, 1.0));
    let mut vis = VisibilityBuffer::new(4, 4, n).unwrap();
    Rasterizer::new(1)
        .unwrap()
        .draw(&mut vis, &verts, &[[0, 1, 2]], &RasterState::default());
    let setup = TriangleSetup::new(
        &verts,
        CullMode::None,
        FrontFace::CounterClockwise,
        PixelRect::new(0, 0, 4, 4),
        n,
    );
    let mut out = Vec::new();
    for y in 0..4 {
        for x in 0..4 {
            for s in 0..n.get() {
                let fast = vis.id(x, y, s) == 0;
                let scalar = setup.is_ok_and(|t| t.covers_sample(x as i32, y as i32, s, n));
                assert_eq!(fast, scalar, "{v:?} at ({x}, {y}) sample {s}");
                if fast {
                    out.push((x, y, s));
                }
            }
        }
    }
    out
}

fn centres(cells: &[(u32, u32)]) -> Vec<(u32, u32, usize)> {
    let mut v: Vec<_> = cells.iter().map(|&(x, y)| (x, y, 0)).collect();
    v.sort_unstable_by_key(|&(x, y, s)| (y, x, s));
    v
}

/// A top edge (horizontal, interior below) and a left edge own the sample centres on them; the
/// hypotenuse, a right edge, does not, nor its end vertex.
#[test]
fn top_and_left_edges_own_their_samples() {
    // Legs on y = 0.5 (top) and x = 0.5 (left), hypotenuse x + y = 3 through (1.5, 1.5).
    let got = covered([(0.5, 0.5), (2.5, 0.5), (0.5, 2.5)], SampleCount::X1);
    assert_eq!(got, centres(&[(0, 0), (1, 0), (0, 1)]));
    // Same triangle, other winding: same samples.
    let got = covered([(0.5, 0.5), (0.5, 2.5), (2.5, 0.5)], SampleCount::X1);
    assert_eq!(got, centres(&[(0, 0), (1, 0), (0, 1)]));
}

/// A bottom edge and a right edge own nothing on them; a diagonal is a left edge when the
/// interior lies to its right.
#[test]
fn bottom_and_right_edges_do_not() {
    // Top edge y = 0.5 (owned), right edge x = 2.5 (not), diagonal y = x with the interior to
    // its upper right, so a left edge (owned): (0.5, 0.5), (1.5, 0.5), (1.5, 1.5).
    let got = covered([(0.5, 0.5), (2.5, 0.5), (2.5, 2.5)], SampleCount::X1);
    assert_eq!(got, centres(&[(0, 0), (1, 0), (1, 1)]));
    // Left edge x = 0.5 (owned), bottom edge y = 2.5 (not), diagonal y = x with the interior
    // to its lower left, so a right edge (not): only (0.5, 1.5) is left.
    let got = covered([(0.5, 0.5), (2.5, 2.5), (0.5, 2.5)], SampleCount::X1);
    assert_eq!(got, centres(&[(0, 1)]));
}

/// The two halves of a square whose corners are on sample centres share their diagonal; the
/// square owns its top and left sides, not its bottom and right ones.
#[test]
fn square_on_sample_centres_is_half_open() {
    let v = [(0.5, 0.5), (2.5, 0.5), (2.5, 2.5), (0.5, 2.5)]
        .map(|(x, y)| WindowVertex::new(x, y, 0.5, 1.0));
    for diagonal in [[[0, 1, 2], [0, 2, 3]], [[0, 1, 3], [1, 2, 3]]] {
        let mut vis = VisibilityBuffer::new(4, 4, SampleCount::X1).unwrap();
        let mut fwd = vis.clone();
        let r = &mut Rasterizer::new(1).unwrap();
        r.draw(&mut fwd, &v, &diagonal, &always());
        r.draw(&mut vis, &v, &[diagonal[1], diagonal[0]], &always());
        for y in 0..4 {
            for x in 0..4 {
                let inside = x < 2 && y < 2;
                assert_eq!(fwd.id(x, y, 0) != NO_TRIANGLE, inside, "({x}, {y})");
                // Once only: both orders agree on the owner.
                if inside {
                    assert_eq!(fwd.id(x, y, 0), 1 - vis.id(x, y, 0), "({x}, {y})");
                }
            }
        }
    }
}

/// Vertical and horizontal edges through 4x sample positions, with the exact masks. The 4x
/// pattern is (0.375, 0.125) (0.875, 0.375) (0.125, 0.625) (0.625, 0.875).
#[test]
fn vertical_and_horizontal_edges_at_4x() {
    let n = SampleCount::X4;
    let masks = |got: Vec<(u32, u32, usize)>| -> Vec<usize> {
        got.into_iter()
            .filter(|&(x, y, _)| (x, y) == (0, 0))
            .map(|(_, _, s)| s)
            .collect()
    };
    // Interior right of x = 0.375: a left edge through sample 0, which it owns.
    assert_eq!(
        masks(covered([(0.375, -4.0), (8.0, -4.0), (0.375, 8.0)], n)),
        [0, 1, 3]
    );
    // Interior left of x = 0.375: a right edge; sample 0 belongs to the triangle on its right.
    assert_eq!(
        masks(covered([(-4.0, -4.0), (0.375, -4.0), (0.375, 8.0)], n)),
        [2]
    );
    // Interior below y = 0.375: a top edge through sample 1, owned.
    assert_eq!(
        masks(covered([(-4.0, 0.375), (8.0, 0.375), (-4.0, 8.0)], n)),
        [1, 2, 3]
    );
    // Interior above y = 0.375: a bottom edge, not owned.
    assert_eq!(
        masks(covered([(-4.0, -4.0), (8.0, 0.375), (-4.0, 0.375)], n)),
        [0]
    );
}

/// A vertex exactly on a sample: among the triangles meeting there, exactly one owns it, and
/// which one follows the rule (the one whose interior is below-right of the vertex).
#[test]
fn vertex_on_a_sample_has_one_owner() {
    let c = (1.5, 1.5);
    // Four triangles around the centre of pixel (1, 1): right, down, left, up.
    let quad = [
        [(c.0, c.1), (3.9, 0.1), (3.9, 3.9)],
        [(c.0, c.1), (3.9, 3.9), (0.1, 3.9)],
        [(c.0, c.1), (0.1, 3.9), (0.1, 0.1)],
        [(c.0, c.1), (0.1, 0.1), (3.9, 0.1)],
    ];
    // With E = A x + B y + C positive inside, an edge is top-left when A > 0, or A = 0 and
    // B > 0. At the centre, only the right-hand wedge has both of its edges with A > 0 (the
    // interior lies to the right of both rays), so it alone owns the sample.
    let owners: Vec<usize> = (0..4)
        .filter(|&k| covered(quad[k], SampleCount::X1).contains(&(1, 1, 0)))
        .collect();
    assert_eq!(owners, [0]);
}
