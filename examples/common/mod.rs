//! What the examples share: their progress bar, and finding the shared data.

use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

/// A bar of `len` steps on standard error, labelled `what` (indicatif hides it when standard
/// error is not a terminal). Print table rows through [`ProgressBar::suspend`] while it runs.
pub(crate) fn bar(len: usize, what: &str) -> ProgressBar {
    let style = ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len}, {elapsed}")
        .expect("a valid template")
        .progress_chars("=> ");
    ProgressBar::new(len as u64)
        .with_style(style)
        .with_message(what.to_owned())
}

/// The first of `candidates` (or `given` alone) that holds every one of `files`; else a message
/// listing each file as found or missing, ending with how to pass the folder (`option`).
#[allow(
    dead_code,
    reason = "only the examples that read the shared data call it"
)]
pub(crate) fn find_folder(
    given: Option<&Path>,
    candidates: &[&str],
    files: &[&str],
    option: &str,
) -> Result<PathBuf, String> {
    let candidates: Vec<PathBuf> = match given {
        Some(dir) => vec![dir.to_path_buf()],
        None => candidates.iter().map(PathBuf::from).collect(),
    };
    if let Some(dir) = candidates
        .iter()
        .find(|dir| files.iter().all(|f| dir.join(f).is_file()))
    {
        return Ok(dir.clone());
    }
    let mut msg = String::new();
    for dir in &candidates {
        for f in files {
            let p = dir.join(f);
            let state = if p.is_file() { "found" } else { "MISSING" };
            msg += &format!("  {state:7} {}\n", p.display());
        }
    }
    msg += &format!("Pass the folder holding them with {option} DIR.");
    Err(msg)
}
