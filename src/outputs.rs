//! The command line's outputs and limits: output paths checked against the inputs and each
//! other, temporary files removed on SIGINT/SIGTERM, and the parsers of the bounded flags.

use std::path::{Path, PathBuf};

/// What `path` names on disk: the canonical path of the file when it exists, else the
/// canonical path of its directory joined with its name (else `path` as given).
fn identity(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let name = path.file_name().map(PathBuf::from).unwrap_or_default();
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    dir.unwrap_or(Path::new("."))
        .canonicalize()
        .map_or_else(|_| path.to_owned(), |d| d.join(name))
}

/// No output is one of `inputs` and no two outputs are the same file. `outputs` are
/// (flag, path) pairs.
pub(crate) fn check_output_paths(
    inputs: &[PathBuf],
    outputs: &[(&str, &Path)],
) -> Result<(), String> {
    let inputs: Vec<(PathBuf, &PathBuf)> = inputs.iter().map(|p| (identity(p), p)).collect();
    for (i, (flag, out)) in outputs.iter().enumerate() {
        let id = identity(out);
        if let Some((_, input)) = inputs.iter().find(|(p, _)| *p == id) {
            return Err(format!(
                "{flag} {}: that is an input of this render ({}); refusing to overwrite it",
                out.display(),
                input.display()
            ));
        }
        if let Some((other, _)) = outputs[..i].iter().find(|(_, o)| identity(o) == id) {
            return Err(format!(
                "{flag} {}: {other} writes the same file; give each output its own path",
                out.display()
            ));
        }
    }
    Ok(())
}

/// On SIGINT, SIGTERM or SIGHUP: remove the temporary files of outputs not yet committed and
/// exit with status 1 (the previous outputs stay as they were).
pub(crate) fn remove_temp_files_on_signal() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        let _held = nyquist::render::output::remove_temp_files();
        eprintln!("nyquist: interrupted; no output was written");
        std::process::exit(1);
    })
}

/// A byte count: a whole number with an optional `K`, `M`, `G` or `T` (powers of 1024, an
/// optional trailing `B` or `iB`), or a number with a fraction before the unit (`1.5G`).
pub(crate) fn parse_bytes(s: &str) -> Result<u64, String> {
    let bad =
        || format!("'{s}' is not a size: expected a positive number of bytes such as 512M or 4G");
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .unwrap_or(t);
    let (number, unit) = match t.char_indices().last() {
        Some((i, c)) if c.is_ascii_alphabetic() => (&t[..i], c.to_ascii_uppercase()),
        _ => (t, ' '),
    };
    let shift = match unit {
        ' ' => 0,
        'K' => 10,
        'M' => 20,
        'G' => 30,
        'T' => 40,
        _ => return Err(bad()),
    };
    let x: f64 = number.parse().map_err(|_| bad())?;
    let bytes = x * (1u64 << shift) as f64;
    if !(bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(bad());
    }
    Ok(bytes as u64)
}

/// A thread count from 0 (one per core) to [`nyquist::render::limits::max_threads`].
pub(crate) fn parse_threads(s: &str) -> Result<usize, String> {
    let max = nyquist::render::limits::max_threads();
    let n: usize = s
        .parse()
        .map_err(|_| format!("'{s}' is not a thread count: expected 0 (one per core) to {max}"))?;
    nyquist::render::limits::check_threads(n).map_err(|e| e.to_string())?;
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_units() {
        assert_eq!(parse_bytes("4096"), Ok(4096));
        assert_eq!(parse_bytes("512M"), Ok(512 << 20));
        assert_eq!(parse_bytes("4g"), Ok(4 << 30));
        assert_eq!(parse_bytes("1.5GiB"), Ok(3 << 29));
        assert_eq!(parse_bytes("2KB"), Ok(2048));
        for bad in ["", "-1", "0", "x", "3Q", "nan", "1e30T"] {
            assert!(parse_bytes(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn threads_are_bounded() {
        let max = nyquist::render::limits::max_threads();
        assert_eq!(parse_threads("0"), Ok(0));
        assert_eq!(parse_threads(&max.to_string()), Ok(max));
        for bad in [(max + 1).to_string(), "-1".into(), "many".into()] {
            let e = parse_threads(&bad).unwrap_err();
            assert!(e.contains(&max.to_string()), "{e}");
        }
    }

    #[test]
    fn outputs_never_replace_inputs_or_each_other() {
        let dir = std::env::temp_dir().join(format!("nyquist-outputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let model = dir.join("m.obj");
        std::fs::write(&model, "x").unwrap();
        let (a, b) = (dir.join("a.png"), dir.join("sub/../b.png"));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let inputs = [model.clone()];
        assert!(check_output_paths(&inputs, &[("-o", &a), ("--depth", &b)]).is_ok());
        let e = check_output_paths(&inputs, &[("-o", &dir.join("./m.obj"))]).unwrap_err();
        assert!(e.contains("input"), "{e}");
        let e = check_output_paths(
            &inputs,
            &[("-o", &a), ("--normals", &dir.join("sub/../a.png"))],
        )
        .unwrap_err();
        assert!(e.contains("-o writes the same file"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
