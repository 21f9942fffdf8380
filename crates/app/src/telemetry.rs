//! Bounded flight history: a ring buffer of samples, so an hour of flight costs the same
//! memory as a minute.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};

use rotorpath_core::Sample;

/// Source of [`Telemetry::generation`]s: unique in the process, never 0.
static GENERATIONS: AtomicU64 = AtomicU64::new(1);

fn next_generation() -> u64 {
    GENERATIONS.fetch_add(1, Ordering::Relaxed)
}

/// A ring buffer of the last `capacity` recorded samples.
#[derive(Debug, Clone)]
pub struct Telemetry {
    samples: VecDeque<Sample>,
    capacity: usize,
    generation: u64,
    pushed: u64,
}

impl Telemetry {
    /// Default history: 60 s at the core's 100 Hz output rate.
    pub const DEFAULT_CAPACITY: usize = 6000;

    /// An empty history holding at most `capacity` samples (at least 2).
    #[must_use]
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(2);
        Self {
            samples: VecDeque::with_capacity(capacity),
            capacity,
            generation: next_generation(),
            pushed: 0,
        }
    }

    /// Names this history: a new number (never 0) at creation and at every [`Self::clear`],
    /// so a consumer that copied samples (the scene's trail on the GPU) can tell a new flight
    /// from more of the same one.
    #[must_use]
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Samples pushed since the generation began (dropped ones included).
    #[must_use]
    pub fn pushed(&self) -> u64 {
        self.pushed
    }

    /// The newest `n` samples (all of them if fewer), oldest first.
    pub fn newest(&self, n: usize) -> impl Iterator<Item = &Sample> {
        self.samples.range(self.samples.len().saturating_sub(n)..)
    }

    /// Append, dropping the oldest sample when full.
    pub fn push(&mut self, sample: Sample) {
        if self.samples.len() == self.capacity {
            self.samples.pop_front();
        }
        self.samples.push_back(sample);
        self.pushed += 1;
    }

    /// Forget everything.
    pub fn clear(&mut self) {
        self.samples.clear();
        self.generation = next_generation();
        self.pushed = 0;
    }

    /// Number of samples held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// True when nothing has been recorded.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The most capacity ever held.
    #[must_use]
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The most recent sample.
    #[must_use]
    pub fn last(&self) -> Option<&Sample> {
        self.samples.back()
    }

    /// Oldest to newest.
    pub fn iter(&self) -> impl Iterator<Item = &Sample> {
        self.samples.iter()
    }

    /// The first sample at time `t` (within 1e-9 s), by bisection: the samples are in order
    /// of time (a flight's history; [`Self::clear`] starts a new one).
    #[must_use]
    pub fn at_time(&self, t: f64) -> Option<&Sample> {
        let i = self.samples.partition_point(|s| s.t < t - 1e-9);
        self.samples.get(i).filter(|s| (s.t - t).abs() < 1e-9)
    }

    /// Every `stride`-th sample, oldest to newest, always ending with the newest; `stride` is
    /// chosen so that at most about `max_points` come out (plots need no more than their width).
    pub fn decimated(&self, max_points: usize) -> impl Iterator<Item = &Sample> {
        let n = self.samples.len();
        let stride = n.div_ceil(max_points.max(1)).max(1);
        // The newest sample is always included; the others by index, so no pass over the rest.
        let tail = if n > 0 && !(n - 1).is_multiple_of(stride) {
            Some(n - 1)
        } else {
            None
        };
        (0..n)
            .step_by(stride)
            .chain(tail)
            .filter_map(|i| self.samples.get(i))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use rotorpath_core::{Scenario, Simulation};

    use super::Telemetry;

    /// A history of `n` samples whose `t` is their index, holding at most `capacity`.
    fn history(n: usize, capacity: usize) -> Telemetry {
        let base = Simulation::new(&Scenario::paper())
            .expect("paper scenario")
            .sample();
        let mut telemetry = Telemetry::new(capacity);
        for i in 0..n {
            telemetry.push(rotorpath_core::Sample {
                t: i as f64,
                ..base
            });
        }
        telemetry
    }

    /// The `t` (index) of every sample `decimated(max)` yields.
    fn kept(telemetry: &Telemetry, max: usize) -> Vec<usize> {
        telemetry.decimated(max).map(|s| s.t as usize).collect()
    }

    #[test]
    fn decimation_keeps_ends_and_bounds_count() {
        let v = kept(&history(6000, 6000), 400);
        assert_eq!(v.first(), Some(&0), "oldest sample kept");
        assert_eq!(v.last(), Some(&5999), "newest sample kept");
        // At most `max` by the stride, plus the newest.
        assert!(v.len() <= 401, "{} points for at most 400 + 1", v.len());
        assert!(v.len() >= 300, "{} points: decimated too much", v.len());
        assert!(v.windows(2).all(|w| w[0] < w[1]), "oldest to newest: {v:?}");
        // Evenly spaced but for the newest, which may come early.
        let stride = v[1] - v[0];
        assert!(
            v[..v.len() - 1].windows(2).all(|w| w[1] - w[0] == stride),
            "even stride {stride}"
        );

        // 6001 does not divide by the stride: the newest is appended once, not repeated.
        let v = kept(&history(6001, 6001), 400);
        assert_eq!(v.last(), Some(&6000));
        assert_eq!(v.iter().filter(|&&i| i == 6000).count(), 1);
        assert!(v.len() <= 401, "{} points for at most 400 + 1", v.len());

        // 6399 / 400 is not whole: the stride rounds up, or the count overshoots.
        let v = kept(&history(6399, 6399), 400);
        assert!(v.len() <= 401, "{} points for at most 400 + 1", v.len());
        assert_eq!((v.first(), v.last()), (Some(&0), Some(&6398)));

        assert_eq!(kept(&history(3, 10), 400), vec![0, 1, 2]);
        assert_eq!(
            kept(&history(5, 10), 0),
            vec![0, 4],
            "max 0 reads as 1, plus the newest"
        );
        assert!(kept(&history(0, 10), 400).is_empty());
    }

    #[test]
    fn decimation_of_a_full_ring_starts_at_the_oldest_held() {
        // 100 pushed into 40: samples 60..=99 are held.
        let t = history(100, 40);
        assert_eq!(t.len(), 40);
        let v = kept(&t, 10);
        assert_eq!(v.first(), Some(&60));
        assert_eq!(v.last(), Some(&99));
        assert!(v.len() <= 11, "{v:?}");
    }

    /// `at_time` finds what a scan from the oldest finds: each held time (on the 0.01 s grid
    /// of a real flight, and past a ring that dropped its start), nothing between or outside.
    #[test]
    fn at_time_is_the_first_sample_at_that_time() {
        let mut sim = Simulation::new(&Scenario::paper()).expect("paper scenario");
        let mut t = Telemetry::new(300);
        t.push(sim.sample());
        while sim.time_secs() < 4.0 {
            sim.step_sampled(|s| t.push(*s));
        }
        let scan = |at: f64| t.iter().find(|s| (s.t - at).abs() < 1e-9).map(|s| s.t);
        let first = t.iter().next().map_or(f64::NAN, |s| s.t);
        assert!(first > 0.5, "the ring dropped its start: from {first} s");
        let mut found = 0;
        for k in 0..=450 {
            for at in [f64::from(k) * 0.01, f64::from(k) * 0.01 + 0.004] {
                let got = t.at_time(at).map(|s| s.t);
                assert_eq!(got, scan(at), "at {at} s");
                found += usize::from(got.is_some());
            }
        }
        assert!(found > 250, "found only {found} held times");
        assert!(Telemetry::new(10).at_time(0.0).is_none());
    }
}
