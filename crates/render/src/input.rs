//! Reading input files: text decoding and the limits every loader works within.
//!
//! - [`decode_text`] turns the bytes of an OBJ, MTL or TOML file into text: a UTF-8 byte-order
//!   mark is dropped, a line that is not UTF-8 is an error naming its line, except a whole-line
//!   comment (`#`), which is kept as an empty comment.
//! - A [`Loader`] carries the memory budget ([`Loader::max_bytes`]) that image decoding must fit
//!   in, and records every file it read ([`Loader::files_read`]), so that the command line can
//!   refuse to write an output over one of its inputs.

use crate::error::RenderError;
use nyquist_texture::{ColorSpace, HeightMap, HeightSource, Image2D, Texture2D, TextureError};
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// The UTF-8 byte-order mark some editors put at the start of a text file.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// The text of an input file: the byte-order mark dropped, every line checked to be UTF-8.
/// A whole-line comment (first non-blank byte `#`) that is not UTF-8 becomes `#`, so that a
/// Latin-1 comment does not stop a file from loading; any other line that is not UTF-8 is an
/// error naming `path` and the line.
///
/// ```
/// use nyquist_render::input::decode_text;
/// use std::path::Path;
/// let p = Path::new("m.obj");
/// assert_eq!(decode_text(p, b"\xEF\xBB\xBFv 0 0 0\n# caf\xE9\n").unwrap(), "v 0 0 0\n#\n");
/// let err = decode_text(p, b"v 0 0 0\no caf\xE9\n").unwrap_err();
/// assert!(err.to_string().starts_with("m.obj:2: "), "{err}");
/// ```
pub fn decode_text(path: &Path, bytes: &[u8]) -> Result<String, RenderError> {
    let bytes = bytes.strip_prefix(BOM).unwrap_or(bytes);
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok(text.to_owned());
    }
    let mut out = String::with_capacity(bytes.len());
    for (i, line) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        match std::str::from_utf8(line) {
            Ok(text) => out.push_str(text),
            Err(_) if line.trim_ascii_start().starts_with(b"#") => {
                out.push('#');
                if line.ends_with(b"\n") {
                    out.push('\n');
                }
            }
            Err(e) => {
                let at = e.valid_up_to();
                return Err(RenderError::Parse {
                    path: path.to_owned(),
                    line: Some(i + 1),
                    message: format!(
                        "byte 0x{:02X} at column {} is not UTF-8 text (save the file as UTF-8)",
                        line[at],
                        at + 1
                    ),
                });
            }
        }
    }
    Ok(out)
}

/// What loading may use, and what it read. See the module docs.
#[derive(Debug)]
pub struct Loader {
    /// The most bytes one decoded image may take with everything built from it (converted
    /// texels, mip pyramid and the buffers used while building it).
    pub max_bytes: u64,
    read: RefCell<Vec<PathBuf>>,
}

impl Default for Loader {
    /// A loader within [`crate::limits::default_memory_budget`].
    fn default() -> Self {
        Self::new(crate::limits::default_memory_budget())
    }
}

impl Loader {
    /// A loader whose images must each fit in `max_bytes`.
    pub fn new(max_bytes: u64) -> Self {
        Self {
            max_bytes,
            read: RefCell::new(Vec::new()),
        }
    }

    /// Every file read so far, in order (a file read twice is listed twice).
    pub fn files_read(&self) -> Vec<PathBuf> {
        self.read.borrow().clone()
    }

    fn record(&self, path: &Path) {
        self.read.borrow_mut().push(path.to_owned());
    }

    /// The text of `path` ([`decode_text`]).
    pub fn read_text(&self, path: &Path) -> Result<String, RenderError> {
        self.record(path);
        let bytes = std::fs::read(path).map_err(|source| RenderError::Io {
            path: path.to_owned(),
            source,
        })?;
        decode_text(path, &bytes)
    }

    /// An image file within the budget ([`Image2D::load_within`]).
    pub fn image(&self, path: &Path, space: ColorSpace) -> Result<Image2D, TextureError> {
        self.record(path);
        Image2D::load_within(path, space, self.max_bytes)
    }

    /// A texture file within the budget.
    pub fn texture(&self, path: &Path, space: ColorSpace) -> Result<Texture2D, TextureError> {
        self.image(path, space).map(Texture2D::new)
    }

    /// A height map file within the budget (read without colour management).
    pub fn height_map(&self, path: &Path, source: HeightSource) -> Result<HeightMap, TextureError> {
        self.image(path, ColorSpace::Linear)
            .map(|img| HeightMap::from_image(&img, source))
    }
}
