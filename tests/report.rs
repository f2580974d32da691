//! `nyquist report --quick`: the files and their structure, every error finite, every ground
//! truth another function than the method it judges, the figures in the order the methods
//! promise; and the command's answers to bad flags.

use nyquist::report::{Config, Experiment, Report, run, write};
use std::process::Command;

fn quick_report() -> Report {
    let config = Config {
        quick: true,
        threads: 1,
        only: Experiment::ALL.to_vec(),
    };
    let mut steps = Vec::new();
    let report = run(&config, &mut |p| steps.push((p.done, p.total))).unwrap();
    // Progress counts every step once, up to the announced total.
    let total = steps[0].1;
    assert_eq!(steps.len(), total, "{steps:?}");
    assert!(
        steps
            .iter()
            .enumerate()
            .all(|(i, &(d, t))| d == i && t == total)
    );
    report
}

/// The measurement named `method` of study `id`.
fn rmse(report: &Report, id: &str, method: &str) -> f64 {
    let study = report.studies.iter().find(|s| s.id == id).unwrap();
    let m = study.measurements.iter().find(|m| m.method == method);
    m.unwrap_or_else(|| panic!("{id} has no {method}"))
        .error
        .rmse
}

#[test]
fn quick_report_writes_consistent_files() {
    let report = quick_report();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let written = write(&report, &out, "nyquist report --quick").unwrap();

    // Every study has a plot; nothing else is in the folder (no temporary file left over), and
    // nothing was written beside it.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut expected: Vec<String> = report
        .studies
        .iter()
        .map(|s| format!("{}.png", s.id))
        .collect();
    expected.extend(["report.json".to_owned(), "report.md".to_owned()]);
    expected.sort();
    assert_eq!(names, expected);
    assert_eq!(written.len(), expected.len());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    for s in &report.studies {
        let png = image::open(out.join(format!("{}.png", s.id))).unwrap();
        assert_eq!((png.width(), png.height()), (960, 640));
    }

    // Every experiment ran; each study judges at least three methods against a ground truth
    // that another function computes, and every figure is finite.
    for e in Experiment::ALL {
        assert!(report.studies.iter().any(|s| s.experiment == e), "{e:?}");
    }
    for s in &report.studies {
        assert!(s.measurements.len() >= 3, "{}", s.id);
        assert!(!s.ground_truth.description.is_empty());
        for m in &s.measurements {
            let e = &m.error;
            let what = format!("{} / {}: {m:?}", s.id, m.method);
            assert_ne!(m.function, s.ground_truth.function, "{what}");
            assert!(m.time_ms.is_finite() && m.time_ms > 0.0, "{what}");
            assert!(e.rmse.is_finite() && e.rmse >= 0.0, "{what}");
            assert!(e.max.is_finite() && e.max >= e.rmse, "{what}");
            assert_eq!(e.psnr_db.is_none(), e.rmse == 0.0, "{what}");
            assert!(e.psnr_db.is_none_or(f64::is_finite), "{what}");
            assert!(e.rmse_srgb8.is_none_or(f64::is_finite), "{what}");
            assert!(e.compared > 0, "{what}");
        }
    }

    // report.json holds the same figures.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let studies = json["studies"].as_array().unwrap();
    assert_eq!(studies.len(), report.studies.len());
    for (j, s) in studies.iter().zip(&report.studies) {
        assert_eq!(j["id"], s.id.as_str());
        let ms = j["measurements"].as_array().unwrap();
        assert_eq!(ms.len(), s.measurements.len());
        for (jm, m) in ms.iter().zip(&s.measurements) {
            // serde_json parses the shortest representation to within an ulp.
            let rmse = jm["error"]["rmse"].as_f64().unwrap();
            assert!((rmse - m.error.rmse).abs() <= 1e-12 * m.error.rmse, "{jm}");
        }
    }

    // report.md: the summary, then per study its section, plot, table and three picks.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Summary\n\n| study | fastest | balanced | most accurate |"));
    for s in &report.studies {
        let at = md
            .find(&format!("## {}\n", s.title))
            .unwrap_or_else(|| panic!("{}", s.id));
        let section = &md[at..];
        let section = &section[..section[3..].find("\n## ").map_or(section.len(), |e| e + 3)];
        assert!(section.contains(&format!("]({}.png)", s.id)), "{section}");
        assert!(section.contains(&s.ground_truth.function), "{section}");
        assert!(section.contains("fastest **") && section.contains("most accurate **"));
        for m in &s.measurements {
            assert!(
                section.contains(&format!("| {} |", m.method)),
                "{}",
                m.method
            );
        }
    }

    // The figures order the methods as they promise.
    for scene in ["slivers", "fan", "checkerboard", "default"] {
        let id = format!("antialiasing-{scene}");
        assert!(
            rmse(&report, &id, "MSAA 16x") < rmse(&report, &id, "1x"),
            "{id}"
        );
        assert!(
            rmse(&report, &id, "SSAA 16x") < rmse(&report, &id, "SSAA 2x"),
            "{id}"
        );
    }
    for scene in ["slivers", "fan", "checkerboard"] {
        let id = format!("antialiasing-{scene}");
        let box4 = rmse(&report, &id, "prefilter Box 4x4");
        assert!(
            rmse(&report, &id, "prefilter Box 16x16") < rmse(&report, &id, "prefilter Box 2x2")
        );
        // The three ways of computing the convolution give the same image.
        for how in ["full separable", "full FFT"] {
            let other = rmse(&report, &id, &format!("prefilter Box 4x4, {how}"));
            assert!(
                (other - box4).abs() < 1e-4,
                "{id} {how}: {other} against {box4}"
            );
        }
    }
    let moving = rmse(&report, "antialiasing-default", "TAA moving 16 fr");
    assert!(moving > 0.0 && moving < 1.0, "{moving}");
    for id in ["texture-grazing", "texture-minified", "texture-zone-plate"] {
        assert!(
            rmse(&report, id, "trilinear") < rmse(&report, id, "nearest"),
            "{id}"
        );
    }
    // Depth: reversed f32 resolves the gap where standard f32 and unorm24 fight, and the
    // rendered onset of the fight is where the depth's rounding predicts it, within a factor 2.
    assert_eq!(rmse(&report, "depth", "f32 [0,1] reversed"), 0.0);
    let depth = report.studies.iter().find(|s| s.id == "depth").unwrap();
    for name in ["f32 [0,1]", "unorm24 [0,1]"] {
        assert!(rmse(&report, "depth", name) > 0.1, "{name}");
        let m = depth
            .measurements
            .iter()
            .find(|m| m.method == name)
            .unwrap();
        let rendered = m.parameter.unwrap();
        let predicted = depth
            .curves
            .iter()
            .find(|c| c.label == format!("{name} predicted"))
            .and_then(|c| c.points.iter().find(|p| p[1] >= 0.5))
            .unwrap()[0];
        assert!(
            rendered > predicted / 2.0 && rendered < predicted * 2.0,
            "{name}: {rendered} against {predicted}"
        );
    }
    assert!(rmse(&report, "shading", "Phong 2208") < rmse(&report, "shading", "flat 24"));
    assert!(rmse(&report, "shading", "Phong 2208") < rmse(&report, "shading", "Phong 24"));
    assert!(rmse(&report, "convolution", "FFT 21") < 1e-5);
    // Finer tessellation converges to the sub-pixel displacement, and beats bump mapping.
    let fine = rmse(&report, "surface", "displacement 1 px");
    assert!(fine < rmse(&report, "surface", "displacement 16 px"));
    assert!(fine < rmse(&report, "surface", "bump, general"));
}

#[test]
fn bad_flags_are_refused_without_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    for (flags, message) in [
        (&["--only", "nosuch"][..], "unknown experiment 'nosuch'"),
        (&["--only", "texture,"][..], "unknown experiment ''"),
        (&["--threads", "0"][..], "0 threads"),
        (&["--threads", "many"][..], "not a thread count"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
            .arg("report")
            .args(flags)
            .args(["--quick", "--out"])
            .arg(dir.path().join("r"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flags:?}: {stderr}");
        assert!(stderr.contains(message), "{flags:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    // Nothing was written.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // An --out that is a file is refused at once, and the file is left as it was.
    let file = dir.path().join("notes.txt");
    std::fs::write(&file, "keep").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_nyquist"))
        .args(["report", "--quick", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("not a folder"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
}
