//! The summary line of a sweep: what a person reads first.

use super::run::Outcome;
use crate::outcome::Ending;

/// Nearest-rank percentile of sorted values.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The summary line: converged fraction, median / p99 / worst convergence time, the slowest
/// runs and every failure with index and seed, how the near-antipodal starts did, and speed.
pub fn summary(outcomes: &[Outcome], seed: u64, elapsed_secs: f64, threads: usize) -> String {
    let n = outcomes.len();
    let mut conv: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.ending == Ending::Converged)
        .collect();
    conv.sort_by(|a, b| {
        b.convergence_secs
            .partial_cmp(&a.convergence_secs)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut times: Vec<f64> = conv.iter().filter_map(|o| o.convergence_secs).collect();
    times.sort_by(f64::total_cmp);
    let failures: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.ending != Ending::Converged)
        .collect();
    let name = |o: &Outcome| format!("#{} (seed {})", o.index, o.seed);
    let slowest = conv
        .iter()
        .take(3)
        .map(|o| {
            format!(
                "{} {:.2} s",
                name(o),
                o.convergence_secs.unwrap_or(f64::NAN)
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let mut line = format!(
        "converged {}/{} ({:.2}%); convergence time median {:.2} s, p99 {:.2} s, worst {:.2} s; slowest: {}",
        conv.len(),
        n,
        100.0 * conv.len() as f64 / n.max(1) as f64,
        percentile(&times, 50.0),
        percentile(&times, 99.0),
        times.last().copied().unwrap_or(f64::NAN),
        if slowest.is_empty() {
            "none".into()
        } else {
            slowest
        },
    );
    if failures.is_empty() {
        line.push_str("; failures: none");
    } else {
        let shown = failures
            .iter()
            .take(10)
            .map(|o| format!("{} {}", name(o), o.ending.as_str()))
            .collect::<Vec<_>>()
            .join(", ");
        let more = failures.len().saturating_sub(10);
        line.push_str(&format!("; failures: {shown}"));
        if more > 0 {
            line.push_str(&format!(" and {more} more"));
        }
    }
    let coarsest = outcomes.iter().map(|o| o.dt_secs).fold(0.0, f64::max);
    let refined: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.dt_secs < coarsest * (1.0 - 1e-9))
        .collect();
    if !refined.is_empty() {
        let shown = refined
            .iter()
            .take(10)
            .map(|o| format!("#{} at dt = {} s", o.index, o.dt_secs))
            .collect::<Vec<_>>()
            .join(", ");
        line.push_str(&format!(
            "; {} runs re-run at a finer dt after the step proved too coarse at {coarsest} s: {shown}{}",
            refined.len(),
            if refined.len() > 10 { ", …" } else { "" }
        ));
    }
    let anti: Vec<&Outcome> = outcomes.iter().filter(|o| o.antipodal).collect();
    if !anti.is_empty() {
        let mut t: Vec<f64> = anti.iter().filter_map(|o| o.convergence_secs).collect();
        t.sort_by(f64::total_cmp);
        line.push_str(&format!(
            "; near-antipodal: {}/{} converged, median {:.2} s, worst {:.2} s",
            t.len(),
            anti.len(),
            percentile(&t, 50.0),
            t.last().copied().unwrap_or(f64::NAN)
        ));
    }
    let peak = |f: fn(&Outcome) -> f64| outcomes.iter().map(f).fold(0.0, f64::max);
    line.push_str(&format!(
        "; peak ‖ω‖ {:.1} rad/s, peak |T| {:.1} N, peak ‖τ‖ {:.1} rad/s², peak ‖n‖ {:.2} N m; thrust went negative in {} runs",
        peak(|o| o.peak_rate_radps),
        peak(|o| o.peak_thrust_n),
        peak(|o| o.peak_tau_radps2),
        peak(|o| o.peak_torque_nm),
        outcomes.iter().filter(|o| o.thrust_went_negative).count()
    ));
    line.push_str(&format!(
        "; {n} runs in {elapsed_secs:.1} s on {threads} threads ({:.0} runs/s); replay: --seed {seed} --replay INDEX",
        n as f64 / elapsed_secs.max(1e-9)
    ));
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_is_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 50.0);
        assert_eq!(percentile(&v, 99.0), 99.0);
        assert_eq!(percentile(&v, 100.0), 100.0);
        assert_eq!(percentile(&[3.0], 99.0), 3.0);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
