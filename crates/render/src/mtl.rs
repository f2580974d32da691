//! MTL text checked line by line before tobj parses it, so that every mistake is reported
//! with its file and line, and none reaches tobj's own parser (which panics on a colour with
//! fewer than three values).
//!
//! - `Ka`, `Kd`, `Ks`: three numbers, finite and at least 0 (as a scene file's `ka`, `kd`,
//!   `ks`); `Ke`: three finite numbers.
//! - `Ns`, `Ni`: a finite number; `d`, `Tr`: a number from 0 to 1; `illum`: an integer from 0
//!   to 255 (3 and 5 make a mirror of weight `Ks`, 7 glass with `Ni` and `Tf`:
//!   [`crate::environment`]).
//! - `newmtl` and every `map_*`/`bump` statement: a name.

use crate::error::RenderError;
use std::path::Path;

fn line_err(path: &Path, line: usize, message: String) -> RenderError {
    RenderError::Parse {
        path: path.to_owned(),
        line: Some(line),
        message,
    }
}

/// Check MTL `text` read from `path` (see the module docs).
///
/// ```
/// use nyquist_render::mtl::check_mtl_text;
/// use std::path::Path;
/// let p = Path::new("m.mtl");
/// assert!(check_mtl_text(p, "newmtl a\nKd 1 0.5 0\nNs 10\n").is_ok());
/// let err = check_mtl_text(p, "newmtl a\nKa 0\n").unwrap_err().to_string();
/// assert_eq!(err, "m.mtl:2: Ka needs 3 numbers (r g b), found 1");
/// assert!(check_mtl_text(p, "newmtl a\nKd nan 0 0\n").is_err());
/// ```
pub fn check_mtl_text(path: &Path, text: &str) -> Result<(), RenderError> {
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let err = |message: String| line_err(path, line, message);
        let mut words = raw.split_whitespace();
        let Some(key) = words.next() else { continue };
        let rest: Vec<&str> = words.collect();
        let number = |t: &str| -> Result<f32, RenderError> {
            let x: f32 = t
                .parse()
                .map_err(|_| err(format!("{key}: '{t}' is not a number")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(err(format!("{key}: '{t}' is not a finite number")))
            }
        };
        match key {
            "Ka" | "Kd" | "Ks" | "Ke" => {
                if rest.len() < 3 {
                    return Err(err(format!(
                        "{key} needs 3 numbers (r g b), found {}",
                        rest.len()
                    )));
                }
                for t in &rest[..3] {
                    let x = number(t)?;
                    if x < 0.0 && key != "Ke" {
                        return Err(err(format!("{key}: {t} is negative (must be >= 0)")));
                    }
                }
            }
            "Ns" | "Ni" | "d" | "Tr" => match rest.first() {
                Some(t) => {
                    let x = number(t)?;
                    if matches!(key, "d" | "Tr") && !(0.0..=1.0).contains(&x) {
                        return Err(err(format!("{key}: {t} is not from 0 to 1")));
                    }
                }
                None => return Err(err(format!("{key} needs a number"))),
            },
            "illum" => {
                let ok = rest.first().is_some_and(|t| t.parse::<u8>().is_ok());
                if !ok {
                    return Err(err(format!(
                        "illum needs an integer from 0 to 255, found '{}'",
                        rest.join(" ")
                    )));
                }
            }
            "newmtl" if rest.is_empty() => return Err(err("newmtl needs a name".into())),
            k if (k.starts_with("map_") || k == "bump") && rest.is_empty() => {
                return Err(err(format!("{k} needs a file name")));
            }
            _ => {}
        }
    }
    Ok(())
}
