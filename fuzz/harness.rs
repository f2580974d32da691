//! What each fuzz target does with its input, shared by the cargo-fuzz targets
//! (`fuzz/fuzz_targets/*.rs`) and the stable replay test (`tests/fuzz_corpus.rs`). Every
//! function must return, never panic, whatever the bytes; errors are the expected outcome.
//! Loaders work within a memory budget of [`BUDGET`] bytes.

#![allow(dead_code)]

use nyquist::raster::{CullMode, FrontFace, PixelRect, SampleCount, TriangleSetup, WindowVertex};
use nyquist::render::input::{Loader, decode_text};
use nyquist::render::{RenderSettings, Renderer, obj, scene_file};
use nyquist::texture::ColorSpace;
use std::path::PathBuf;
use std::sync::OnceLock;

/// The memory budget of the loaders under fuzzing.
pub(crate) const BUDGET: u64 = 64 << 20;

/// What a target does with its input.
pub(crate) type Target = fn(&[u8]);

/// The names the targets list, with their functions.
pub(crate) const TARGETS: [(&str, Target); 4] = [
    ("obj_mtl", obj_mtl),
    ("scene_toml", scene_toml),
    ("texture", texture),
    ("triangle_setup", triangle_setup),
];

/// A directory of this process for the files the loaders read.
fn scratch() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("nyquist-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch directory");
        dir
    })
}

/// The input up to the first NUL byte, and what follows it.
fn split(data: &[u8]) -> (&[u8], &[u8]) {
    match data.iter().position(|&b| b == 0) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &[]),
    }
}

/// An OBJ (before the first NUL byte) and the MTL `m.mtl` it may name (after it), loaded.
pub(crate) fn obj_mtl(data: &[u8]) {
    let (obj_text, mtl_text) = split(data);
    let dir = scratch();
    let (obj_path, mtl_path) = (dir.join("p.obj"), dir.join("m.mtl"));
    std::fs::write(&obj_path, obj_text).expect("writable scratch");
    std::fs::write(&mtl_path, mtl_text).expect("writable scratch");
    let _ = obj::load_obj_in(
        &obj_path,
        ColorSpace::Srgb,
        &Loader::new(BUDGET),
        obj::ObjOptions::default(),
    );
}

/// A TOML scene file parsed and, if it loads, rendered at 16x16 with one sample.
pub(crate) fn scene_toml(data: &[u8]) {
    let path = scratch().join("s.toml");
    let loader = Loader::new(BUDGET);
    let Ok(text) = decode_text(&path, data) else {
        return;
    };
    let Ok(file) = scene_file::parse_in(&text, &path, &loader) else {
        return;
    };
    let mut settings = RenderSettings::new(16, 16);
    if file.render.apply(&mut settings, &path).is_err() {
        return;
    }
    settings.width = 16;
    settings.height = 16;
    settings.samples = SampleCount::X1;
    settings.surface.tessellation.max_edge_px = settings.surface.tessellation.max_edge_px.max(4.0);
    if let Ok(mut renderer) = Renderer::new(1) {
        let _ = renderer.render(&file.scene, &settings);
    }
}

/// An image file (its extension chosen by the first byte) loaded as a texture and, if it
/// loads, its pyramid built.
pub(crate) fn texture(data: &[u8]) {
    const EXTENSIONS: [&str; 9] = [
        "png", "jpg", "tga", "bmp", "tiff", "hdr", "exr", "gif", "pnm",
    ];
    let Some((&first, bytes)) = data.split_first() else {
        return;
    };
    let path = scratch().join(format!(
        "t.{}",
        EXTENSIONS[first as usize % EXTENSIONS.len()]
    ));
    std::fs::write(&path, bytes).expect("writable scratch");
    if let Ok(t) = Loader::new(BUDGET).texture(&path, ColorSpace::Srgb) {
        t.build_mips();
    }
}

/// Three window-space vertices of arbitrary bits (NaN, infinite and huge included) set up
/// against a 32x32 target, and every sample of the target tested.
pub(crate) fn triangle_setup(data: &[u8]) {
    let mut words = data
        .chunks(4)
        .map(|c| f32::from_le_bytes([0, 1, 2, 3].map(|i| c.get(i).copied().unwrap_or(0))));
    let mut next = || words.next().unwrap_or(0.0);
    let v = [0, 1, 2].map(|_| WindowVertex::new(next(), next(), next(), next()));
    let flags = data.last().copied().unwrap_or(0);
    let samples = [SampleCount::X1, SampleCount::X4, SampleCount::X16][flags as usize % 3];
    let cull = [CullMode::None, CullMode::Back, CullMode::Front][(flags as usize / 3) % 3];
    let Ok(t) = TriangleSetup::new(
        &v,
        cull,
        FrontFace::CounterClockwise,
        PixelRect::new(0, 0, 32, 32),
        samples,
    ) else {
        return;
    };
    for y in 0..32 {
        for x in 0..32 {
            for s in 0..samples.get() {
                if t.covers_sample(x, y, s, samples) {
                    let _ = t.depth_at(x, y, s, samples);
                }
            }
        }
    }
}
