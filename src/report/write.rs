//! The report's files: `report.md` (tables, picks, findings, the plots embedded), `report.json`
//! (every figure) and one PNG per study, all in one folder and nothing outside it. Every file is
//! written under a temporary name first and renamed into place once all of them are written, so a
//! failure leaves the previous report as it was.

use super::{Measurement, PlotKind, Report, ReportError, Study, pareto_front, picks, plot};
use crate::render::output::PendingOutputs;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Write `report` into `dir` (created if missing): `report.md`, `report.json` and
/// `<study id>.png` for each study. `command` is the command line named in `report.md`.
/// Returns the files written.
///
/// # Errors
/// [`ReportError::Write`] when the folder or a file cannot be written; [`ReportError::Plot`]
/// when a plot cannot be drawn.
pub fn write(report: &Report, dir: &Path, command: &str) -> Result<Vec<PathBuf>, ReportError> {
    let fail = |path: &Path, e: &dyn std::fmt::Display| ReportError::Write {
        path: path.to_owned(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, &e))?;
    let mut pngs = PendingOutputs::new();
    let mut written = Vec::new();
    for study in &report.studies {
        let path = dir.join(format!("{}.png", study.id));
        let (w, h) = plot::SIZE;
        pngs.stage_png(&path, w, h, &plot::draw(study)?)
            .map_err(|e| fail(&path, &e))?;
        written.push(path);
    }
    let json = serde_json::to_string_pretty(report).map_err(|e| fail(dir, &e))?;
    let texts = [
        (dir.join("report.md"), markdown(report, command)),
        (dir.join("report.json"), json + "\n"),
    ];
    let mut staged_texts = Vec::new();
    for (path, text) in &texts {
        let tmp = temporary_name(path);
        // Registered before it is written, so that it is removed if anything below fails.
        staged_texts.push(tmp.clone());
        if let Err(e) = std::fs::write(&tmp, text) {
            remove_all(&staged_texts);
            return Err(fail(path, &e));
        }
    }
    if let Err(e) = pngs.commit() {
        remove_all(&staged_texts);
        return Err(fail(dir, &e));
    }
    for ((path, _), tmp) in texts.iter().zip(&staged_texts) {
        std::fs::rename(tmp, path).map_err(|e| fail(path, &e))?;
        written.push(path.clone());
    }
    Ok(written)
}

/// `.NAME.<pid>.tmp` beside `path`.
fn temporary_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn remove_all(files: &[PathBuf]) {
    for f in files {
        let _ = std::fs::remove_file(f);
    }
}

/// The measurements a study's picks choose among: all of them, or for a study plotted against
/// a parameter (the convolution's kernel width), those at its largest value.
fn candidates(study: &Study) -> Vec<Measurement> {
    match study.plot {
        PlotKind::TimeVsError | PlotKind::FightVsDistance => study.measurements.clone(),
        PlotKind::TimeVsParameter => {
            let largest = study
                .measurements
                .iter()
                .filter_map(|m| m.parameter)
                .fold(f64::NEG_INFINITY, f64::max);
            study
                .measurements
                .iter()
                .filter(|m| m.parameter == Some(largest))
                .cloned()
                .collect()
        }
    }
}

/// The three picks of a study as method names (fastest, balanced, most accurate).
fn pick_names(study: &Study) -> Option<[String; 3]> {
    let c = candidates(study);
    let p = picks(&c)?;
    Some([p.fastest, p.balanced, p.most_accurate].map(|i| c[i].method.clone()))
}

/// The summary: per study, the method to pick at each budget (a Markdown table).
pub fn summary_table(report: &Report) -> String {
    let mut s = String::from("| study | fastest | balanced | most accurate |\n|---|---|---|---|\n");
    for study in &report.studies {
        if let Some([f, b, a]) = pick_names(study) {
            let _ = writeln!(s, "| {} | {f} | {b} | {a} |", study.id);
        }
    }
    s
}

/// `v` with four significant digits, in scientific notation below 0.001.
fn sig(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-3 {
        format!("{v:.2e}")
    } else {
        format!("{v:.4}")
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_owned(), |v| format!("{v:.digits$}"))
}

/// `report.md`.
fn markdown(report: &Report, command: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# nyquist report\n\n`{command}` on {} with {} renderer thread{}{}. Each time is the \
         median of at least {} timed runs (more until they add up to {} ms) after {} untimed \
         warm-up runs. Errors are against a ground \
         truth computed by another function, named with each study: RMSE, PSNR and the worst \
         value (largest absolute error of any pixel's channel) in linear light with RGB clamped \
         to [0, 1], and RMSE and PSNR of the 8-bit sRGB-encoded output in 8-bit steps.\n",
        report.cpu,
        report.threads,
        if report.threads == 1 { "" } else { "s" },
        if report.quick {
            " (--quick: small sizes; the figures only show that the report works)"
        } else {
            ""
        },
        report.timed_runs,
        report.min_timed_ms,
        report.warmup_runs,
    );
    s.push_str(
        "The picks: **fastest** is the least time, **most accurate** the least RMSE, \
         **balanced** the point of the Pareto front nearest the ideal corner with both axes \
         logarithmic and normalised over the front (the knee).\n\n## Summary\n\n",
    );
    s.push_str(&summary_table(report));
    for study in &report.studies {
        s.push('\n');
        s.push_str(&study_section(study));
    }
    s
}

fn study_section(study: &Study) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## {}\n\nScene: {}; {} x {}.\n\nGround truth (`{}`): {}.\n\n![{}]({}.png)\n",
        study.title,
        study.scene,
        study.size[0],
        study.size[1],
        study.ground_truth.function,
        study.ground_truth.description,
        study.title,
        study.id
    );
    let points: Vec<(f64, f64)> = study
        .measurements
        .iter()
        .map(|m| (m.time_ms, m.error.rmse))
        .collect();
    let front = pareto_front(&points);
    s.push_str(
        "| method | time (ms) | RMSE | PSNR (dB) | worst | RMSE sRGB8 | PSNR sRGB8 (dB) | front |\n\
         |---|---:|---:|---:|---:|---:|---:|:-:|\n",
    );
    for (i, m) in study.measurements.iter().enumerate() {
        let e = &m.error;
        let _ = writeln!(
            s,
            "| {} | {:.3} | {} | {} | {} | {} | {} | {} |",
            m.method,
            m.time_ms,
            sig(e.rmse),
            opt(e.psnr_db, 2),
            sig(e.max),
            opt(e.rmse_srgb8, 3),
            opt(e.psnr_srgb8_db, 2),
            if front.contains(&i) { "yes" } else { "" }
        );
    }
    if let Some([f, b, a]) = pick_names(study) {
        let at = match study.plot {
            PlotKind::TimeVsError | PlotKind::FightVsDistance => "",
            PlotKind::TimeVsParameter => " (at the widest kernel)",
        };
        let _ = writeln!(
            s,
            "\nPick{at}: fastest **{f}**, balanced **{b}**, most accurate **{a}**."
        );
    }
    if !study.findings.is_empty() {
        s.push('\n');
        for f in &study.findings {
            let _ = writeln!(s, "- {f}");
        }
    }
    s
}
