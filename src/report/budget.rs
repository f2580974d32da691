//! Which method to pick: the Pareto front of time against error, and the picks at three
//! budgets.
//!
//! A method is on the front when no other is both at least as fast and at least as accurate
//! (and strictly better in one). The three picks:
//! - **fastest**: the least time (the lower error among equal times);
//! - **most accurate**: the least RMSE (the lower time among equal errors);
//! - **balanced**: the point of the front nearest to the ideal corner (least time, least
//!   error) once both axes are put on a logarithmic scale and normalised to `[0, 1]` over the
//!   front: the knee, where more time stops buying much accuracy. When no point of the front
//!   is nearer than its ends (both at distance 1), the most accurate end.

use super::Measurement;
use serde::Serialize;

/// Relative difference below which two errors count as equal.
const ERROR_TOLERANCE: f64 = 1e-6;

/// The indices of the measurements on the Pareto front, sorted by time.
///
/// ```
/// use nyquist::report::pareto_front;
/// // (time, error): the third is slower and worse than the second.
/// let front = pareto_front(&[(1.0, 0.5), (2.0, 0.1), (3.0, 0.2), (4.0, 0.05)]);
/// assert_eq!(front, [0, 1, 3]);
/// ```
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    // Errors within a relative 1e-6 are equal: methods that compute the same image by other
    // arithmetic (a convolution by FFT or directly) differ only by rounding.
    let same_error = |a: f64, b: f64| (a - b).abs() <= ERROR_TOLERANCE * a.abs().max(b.abs());
    let no_worse = |a: f64, b: f64| a <= b || same_error(a, b);
    let dominates = |a: (f64, f64), b: (f64, f64)| {
        a.0 <= b.0 && no_worse(a.1, b.1) && (a.0 < b.0 || (a.1 < b.1 && !same_error(a.1, b.1)))
    };
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| !points.iter().any(|&p| dominates(p, points[i])))
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0));
    // Points of the front with equal times have equal errors (else one would dominate): keep
    // the first.
    front.dedup_by(|a, b| points[*a].0 == points[*b].0);
    front
}

/// The methods to pick at three budgets (indices into the study's measurements).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Picks {
    /// The least time.
    pub fastest: usize,
    /// The knee of the front.
    pub balanced: usize,
    /// The least error.
    pub most_accurate: usize,
}

/// The picks among `measurements` (time, RMSE); `None` when there are none.
pub fn picks(measurements: &[Measurement]) -> Option<Picks> {
    let points: Vec<(f64, f64)> = measurements
        .iter()
        .map(|m| (m.time_ms, m.error.rmse))
        .collect();
    let front = pareto_front(&points);
    let (&fastest, &most_accurate) = (front.first()?, front.last()?);
    // The logarithm of a zero error or time is taken at a floor well below any measured one.
    let log = |v: f64| v.max(1e-12).log10();
    let span = |f: fn(&(f64, f64)) -> f64| {
        let values: Vec<f64> = front.iter().map(|&i| log(f(&points[i]))).collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, (hi - lo).max(1e-12))
    };
    let (t0, tspan) = span(|p| p.0);
    let (e0, espan) = span(|p| p.1);
    let distance = |i: usize| {
        let t = (log(points[i].0) - t0) / tspan;
        let e = (log(points[i].1) - e0) / espan;
        t * t + e * e
    };
    // Near-equal distances (the two ends of a front are both at 1) go to the more accurate.
    let balanced = front.iter().copied().min_by(|&a, &b| {
        let (da, db) = (distance(a), distance(b));
        if (da - db).abs() < 1e-9 {
            points[a].1.total_cmp(&points[b].1)
        } else {
            da.total_cmp(&db)
        }
    })?;
    Some(Picks {
        fastest,
        balanced,
        most_accurate,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::ErrorFigures;

    fn m(time_ms: f64, rmse: f64) -> Measurement {
        Measurement {
            method: format!("{time_ms}"),
            family: String::new(),
            function: String::new(),
            time_ms,
            error: ErrorFigures {
                rmse,
                psnr_db: None,
                max: rmse,
                rmse_srgb8: None,
                psnr_srgb8_db: None,
                compared: 1,
            },
            parameter: None,
        }
    }

    #[test]
    fn front_drops_dominated_points_and_keeps_one_of_equals() {
        let p = [(2.0, 2.0), (1.0, 3.0), (3.0, 1.0), (2.5, 2.5), (1.0, 3.0)];
        assert_eq!(pareto_front(&p), [1, 0, 2]);
    }

    #[test]
    fn errors_equal_but_for_rounding_do_not_keep_a_slower_method_on_the_front() {
        let p = [
            (1.0, 0.5),
            (7.0, 0.020_394),
            (29.0, 0.020_394 * (1.0 - 1e-9)),
        ];
        assert_eq!(pareto_front(&p), [0, 1]);
    }

    #[test]
    fn picks_the_ends_and_the_knee() {
        // A steep fall of the error, then a slow one: the knee is the second point.
        let ms = [m(1.0, 1.0), m(2.0, 0.01), m(100.0, 0.005), m(50.0, 0.5)];
        let p = picks(&ms).unwrap();
        assert_eq!((p.fastest, p.balanced, p.most_accurate), (0, 1, 2));
        assert!(picks(&[]).is_none());
        // No knee: the middle point is as far as the ends, and the accurate end wins.
        let ms = [m(1.0, 1.0), m(5.0, 0.9), m(10.0, 0.1)];
        assert_eq!(picks(&ms).unwrap().balanced, 2);
    }
}
