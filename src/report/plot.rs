//! One PNG plot per study, drawn with plotters into an RGB buffer: time against RMSE on
//! logarithmic axes, each method a labelled point coloured by family, the Pareto front a line
//! ([`PlotKind::TimeVsError`]); or time against the method's parameter, one line per family
//! ([`PlotKind::TimeVsParameter`]); or the study's curves, a fraction against a logarithmic
//! distance ([`PlotKind::FightVsDistance`]). Labels are set in `DejaVu Sans`, embedded by the
//! `dejavu` crate, so no system font is read.

use super::{PlotKind, ReportError, Study, pareto_front};
use plotters::prelude::*;
use std::sync::OnceLock;

/// Plot width and height in pixels.
pub(crate) const SIZE: (u32, u32) = (960, 640);

/// The font family every label uses, registered once.
const FONT: &str = "sans-serif";

fn register_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(ReportError::Plot(
            "the embedded DejaVu Sans font did not load".into(),
        ))
    }
}

/// Colours of the families, in order of first appearance.
const COLOURS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
];

/// Values below this are drawn at it on a logarithmic axis (an exact result has error 0).
const LOG_FLOOR: f64 = 1e-12;

/// A logarithmic range holding every value of `values`, with some margin, spanning at least
/// a factor of 10 (so that it holds ticks of the 1-2-5 sequence).
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        let v = v.max(LOG_FLOOR);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return 1.0..10.0;
    }
    if hi / lo < 10.0 {
        let mid = (hi * lo).sqrt();
        (lo, hi) = (lo.min(mid / 3.2), hi.max(mid * 3.2));
    }
    lo / 1.4..hi * 1.4
}

/// The values `m 10^k` (`m` = 1, 2, 5) within `range`: the ticks of a logarithmic axis.
fn ticks_1_2_5(range: &std::ops::Range<f64>) -> Vec<f64> {
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    (first..=last)
        .flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(k)))
        .filter(|t| range.contains(t))
        .collect()
}

/// The study's plot as RGBA8 pixels, [`SIZE`].
pub(crate) fn draw(study: &Study) -> Result<Vec<u8>, ReportError> {
    register_font()?;
    let (w, h) = SIZE;
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        draw_on(&root, study).map_err(|e| ReportError::Plot(format!("{}: {e}", study.id)))?;
        root.present()
            .map_err(|e| ReportError::Plot(format!("{}: {e}", study.id)))?;
    }
    Ok(rgb
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect())
}

/// A tick label with three significant digits, in scientific notation beyond `[0.001, 10^5)`.
fn tick(v: &f64) -> String {
    let v = *v;
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        format!("{v:.1e}")
    }
}

type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<
        plotters::coord::combinators::LogCoord<f64>,
        plotters::coord::combinators::LogCoord<f64>,
    >,
>;

/// A chart of logarithmic `x` and `y` ranges titled `title`, its mesh drawn with the axes'
/// descriptions `(x, y)`.
fn log_log_chart<'a, 'b>(
    root: &'a Area<'b>,
    title: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    (x_desc, y_desc): (&str, &str),
) -> Result<Chart<'a, 'b>, DrawError> {
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 22))
        .margin(16)
        .margin_right(120)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(x.clone().log_scale(), y.clone().log_scale())?;
    // plotters labels few ticks of a logarithmic axis that spans less than a few decades, so
    // the 1-2-5 ticks, their grid lines and their labels are drawn here.
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_labels(0)
        .x_label_formatter(&|_| String::new())
        .y_label_formatter(&|_| String::new())
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .draw()?;
    let grid = RGBColor(220, 220, 220);
    let font = (FONT, 13).into_font();
    for t in ticks_1_2_5(&x) {
        chart.draw_series(LineSeries::new([(t, y.start), (t, y.end)], grid))?;
        let (px, py) = chart.backend_coord(&(t, y.start));
        root.draw(&Text::new(tick(&t), (px - 8, py + 8), font.clone()))?;
    }
    for t in ticks_1_2_5(&y) {
        chart.draw_series(LineSeries::new([(x.start, t), (x.end, t)], grid))?;
        let (px, py) = chart.backend_coord(&(x.start, t));
        let label = tick(&t);
        let width = 7 * label.len() as i32;
        root.draw(&Text::new(label, (px - width - 8, py - 7), font.clone()))?;
    }
    Ok(chart)
}

/// The legend of `chart`'s labelled series at `position`, framed, on a translucent white.
fn legend<'a, 'b: 'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> DrawResult
where
    X: plotters::coord::ranged1d::Ranged,
    Y: plotters::coord::ranged1d::Ranged,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .draw()?;
    Ok(())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;
type DrawError = DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;
type DrawResult = Result<(), DrawError>;

fn draw_on(root: &Area<'_>, study: &Study) -> DrawResult {
    root.fill(&WHITE)?;
    let ms = &study.measurements;
    let mut families: Vec<&str> = Vec::new();
    for m in ms {
        if !families.contains(&m.family.as_str()) {
            families.push(&m.family);
        }
    }
    let colour = |family: &str| {
        let i = families.iter().position(|f| *f == family).unwrap_or(0);
        COLOURS[i % COLOURS.len()]
    };
    let label_font = (FONT, 13).into_font();
    match study.plot {
        PlotKind::TimeVsError => {
            let x = log_range(ms.iter().map(|m| m.time_ms));
            let y = log_range(ms.iter().map(|m| m.error.rmse));
            let axes = (
                "time per frame (ms, median)",
                "RMSE against the ground truth (linear)",
            );
            let mut chart = log_log_chart(root, &study.title, x, y, axes)?;
            let points: Vec<(f64, f64)> = ms
                .iter()
                .map(|m| (m.time_ms.max(LOG_FLOOR), m.error.rmse.max(LOG_FLOOR)))
                .collect();
            let front: Vec<(f64, f64)> = pareto_front(&points).iter().map(|&i| points[i]).collect();
            chart
                .draw_series(LineSeries::new(front, BLACK.stroke_width(2)))?
                .label("Pareto front")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2))
                });
            // Labels alternate above and below their points in order of time, so that
            // neighbours along the time axis overlap less.
            let mut by_time: Vec<usize> = (0..points.len()).collect();
            by_time.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
            let mut label_dy = vec![0; points.len()];
            for (rank, &i) in by_time.iter().enumerate() {
                label_dy[i] = if rank % 2 == 0 { -16 } else { 4 };
            }
            for &family in &families {
                let c = colour(family);
                let font = label_font.clone();
                let label_dy = &label_dy;
                chart
                    .draw_series(
                        ms.iter()
                            .zip(&points)
                            .enumerate()
                            .filter(|(_, (m, _))| m.family == family)
                            .map(move |(i, (m, &p))| {
                                EmptyElement::at(p)
                                    + Circle::new((0, 0), 5, c.filled())
                                    + Text::new(m.method.clone(), (7, label_dy[i]), font.clone())
                            }),
                    )?
                    .label(family)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
            }
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        PlotKind::FightVsDistance => {
            let x = log_range(
                study
                    .curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(|p| p[0])),
            );
            let mut chart = ChartBuilder::on(root)
                .caption(&study.title, (FONT, 22))
                .margin(16)
                .margin_right(40)
                .x_label_area_size(44)
                .y_label_area_size(60)
                .build_cartesian_2d(x.log_scale(), -0.02f64..1.02)?;
            chart
                .configure_mesh()
                .x_desc("view distance of the nearer surface (world units)")
                .y_desc("fraction of pixels where the farther surface shows")
                .x_label_formatter(&tick)
                .label_style((FONT, 14))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()?;
            for curve in &study.curves {
                let c = colour(&curve.family);
                let points: Vec<(f64, f64)> = curve.points.iter().map(|p| (p[0], p[1])).collect();
                if curve.line {
                    chart
                        .draw_series(LineSeries::new(points, c.stroke_width(2)))?
                        .label(curve.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                        });
                } else {
                    chart
                        .draw_series(points.into_iter().map(|p| Circle::new(p, 4, c.filled())))?
                        .label(curve.label.clone())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, c.filled()));
                }
            }
            legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        PlotKind::TimeVsParameter => {
            let x = log_range(ms.iter().filter_map(|m| m.parameter));
            let y = log_range(ms.iter().map(|m| m.time_ms));
            let axes = ("kernel width (taps)", "time (ms, median)");
            let mut chart = log_log_chart(root, &study.title, x, y, axes)?;
            for &family in &families {
                let c = colour(family);
                let line: Vec<(f64, f64)> = ms
                    .iter()
                    .filter(|m| m.family == family)
                    .filter_map(|m| Some((m.parameter?, m.time_ms.max(LOG_FLOOR))))
                    .collect();
                chart
                    .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))?
                    .label(family)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
                chart.draw_series(line.into_iter().map(move |p| Circle::new(p, 4, c.filled())))?;
            }
            legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
    }
    Ok(())
}
