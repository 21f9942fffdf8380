//! Bounded flight history: a ring buffer of samples, so an hour of flight costs the same
//! memory as a minute.

use std::collections::VecDeque;

use rotorpath_core::Sample;

/// A ring buffer of the last `capacity` recorded samples.
#[derive(Debug, Clone)]
pub struct Telemetry {
    samples: VecDeque<Sample>,
    capacity: usize,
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
        }
    }

    /// Append, dropping the oldest sample when full.
    pub fn push(&mut self, sample: Sample) {
        if self.samples.len() == self.capacity {
            self.samples.pop_front();
        }
        self.samples.push_back(sample);
    }

    /// Forget everything.
    pub fn clear(&mut self) {
        self.samples.clear();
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

    #[test]
    fn decimation_keeps_ends_and_bounds_count() {
        let idx = |n: usize, max: usize| {
            let stride = n.div_ceil(max.max(1)).max(1);
            let tail = if n > 0 && !(n - 1).is_multiple_of(stride) {
                Some(n - 1)
            } else {
                None
            };
            (0..n).step_by(stride).chain(tail).collect::<Vec<_>>()
        };
        let v = idx(6000, 400);
        assert_eq!(v.first(), Some(&0));
        assert_eq!(v.last(), Some(&5999));
        assert!(v.len() <= 402, "{} points", v.len());
        assert_eq!(idx(3, 400), vec![0, 1, 2]);
        assert!(idx(0, 400).is_empty());
    }
}
