//! The native window's ensemble: one thread per worker (one per core but one, as the page's
//! Web Workers), each flying its [`Part`] to the times the app asks, over channels. The app
//! calls [`NativeRunner::pump`] every frame; the pacing is the app's ([`EnsembleRun::next`]),
//! as in the page.

use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::thread::JoinHandle;

use web_time::Instant;

use super::worker::{Part, Tick};
use super::{EnsembleState, Next, Plan, SELF_LEAD_WALL_SECS};

/// What a thread is told after each tick: [`Next::Advance`]'s fields.
#[derive(Clone, Copy, Debug)]
struct Horizon {
    until_secs: f64,
    chunk_secs: f64,
    clock_secs: f64,
    playback: f64,
}

struct WorkerThread {
    to: Sender<Horizon>,
    from: Receiver<Result<(Tick, f64), String>>,
    /// Asked to wait: ask the app again at this time.
    wake: Option<Instant>,
    /// All its vehicles have ended.
    done: bool,
    _thread: JoinHandle<()>,
}

/// The threads flying one run.
pub struct NativeRunner {
    id: u32,
    threads: Vec<WorkerThread>,
}

impl std::fmt::Debug for NativeRunner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NativeRunner")
            .field("id", &self.id)
            .field("threads", &self.threads.len())
            .finish()
    }
}

/// One per core but one (at least one), as the page's default.
fn default_workers() -> usize {
    std::thread::available_parallelism()
        .map_or(1, std::num::NonZeroUsize::get)
        .saturating_sub(1)
        .max(1)
}

impl NativeRunner {
    /// Threads for `plan`: each builds its part and reports the start at once.
    #[must_use]
    pub fn start(plan: &Plan) -> NativeRunner {
        let workers = plan
            .workers
            .map_or_else(default_workers, |w| w as usize)
            .min(plan.vehicles.max(1));
        let threads = (0..workers)
            .map(|w| {
                let (to, inbox) = channel::<Horizon>();
                let (outbox, from) = channel();
                let (toml, text) = (plan.scenario_toml.clone(), plan.settings_text.clone());
                let thread = std::thread::spawn(move || {
                    let mut part = match Part::new(&toml, &text, w, workers) {
                        Ok(p) => p,
                        Err(e) => {
                            let _ = outbox.send(Err(e));
                            return;
                        }
                    };
                    // Fly toward the horizon a chunk at a time, sending a tick after each,
                    // taking a new horizon whenever one has come; keep to the app's clock
                    // (SELF_LEAD_WALL_SECS ahead at most); block only with nothing to fly.
                    let mut t = 0.0;
                    let mut h: Option<(Horizon, Instant)> = None;
                    let mut target = 0.0;
                    loop {
                        let started = Instant::now();
                        let tick = part.advance(target);
                        let busy_ms = started.elapsed().as_secs_f64() * 1e3;
                        t = f64::max(t, tick.time_secs);
                        if outbox.send(Ok((tick, busy_ms))).is_err() {
                            return;
                        }
                        loop {
                            let wait = match h {
                                Some((ref horizon, at)) if t < horizon.until_secs => {
                                    let next = (t + horizon.chunk_secs).min(horizon.until_secs);
                                    let clock = horizon.clock_secs
                                        + at.elapsed().as_secs_f64() * horizon.playback;
                                    let early =
                                        next - (clock + SELF_LEAD_WALL_SECS * horizon.playback);
                                    (early > 0.0).then(|| {
                                        std::time::Duration::from_secs_f64(
                                            (early / horizon.playback).min(1.0),
                                        )
                                    })
                                }
                                _ => None,
                            };
                            let flying = h.as_ref().is_some_and(|(x, _)| t < x.until_secs);
                            let message = match (flying, wait) {
                                (true, None) => match inbox.try_recv() {
                                    Ok(m) => Some(m),
                                    Err(TryRecvError::Empty) => None,
                                    Err(TryRecvError::Disconnected) => return,
                                },
                                (true, Some(d)) => match inbox.recv_timeout(d) {
                                    Ok(m) => Some(m),
                                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => None,
                                    Err(_) => return,
                                },
                                // Nothing to fly: wait for a horizon (or the run's end).
                                (false, _) => match inbox.recv() {
                                    Ok(m) => Some(m),
                                    Err(_) => return,
                                },
                            };
                            match message {
                                Some(m) => h = Some((m, Instant::now())),
                                None if wait.is_none() => break,
                                None => {}
                            }
                        }
                        let horizon = h.as_ref().map_or(0.0, |(x, _)| x.until_secs);
                        let chunk = h.as_ref().map_or(0.0, |(x, _)| x.chunk_secs);
                        target = (t + chunk).min(horizon);
                    }
                });
                WorkerThread {
                    to,
                    from,
                    wake: None,
                    done: false,
                    _thread: thread,
                }
            })
            .collect();
        NativeRunner {
            id: plan.id,
            threads,
        }
    }

    /// Hand what the threads sent to `state` and tell each what to do next. `false` once the
    /// run is over (ended, replaced, or failed): drop the runner, which ends the threads.
    pub fn pump(&mut self, state: &mut EnsembleState) -> bool {
        let workers = self.threads.len();
        let mut alive = false;
        for (w, thread) in self.threads.iter_mut().enumerate() {
            if thread.done {
                continue;
            }
            let next = match thread.from.try_recv() {
                Ok(Ok((tick, busy_ms))) => state.receive(self.id, w, workers, tick, busy_ms),
                Ok(Err(e)) => {
                    state.fail(self.id, format!("ensemble: {e}"));
                    return false;
                }
                Err(TryRecvError::Empty) => match thread.wake {
                    Some(at) if Instant::now() >= at => state.next(self.id, w),
                    _ => {
                        alive = true;
                        continue;
                    }
                },
                Err(TryRecvError::Disconnected) => {
                    state.fail(self.id, "ensemble: a worker thread stopped".into());
                    return false;
                }
            };
            thread.wake = None;
            match next {
                Ok(Next::Advance {
                    until_secs,
                    chunk_secs,
                    clock_secs,
                    playback,
                }) => {
                    alive = true;
                    let _ = thread.to.send(Horizon {
                        until_secs,
                        chunk_secs,
                        clock_secs,
                        playback,
                    });
                }
                Ok(Next::Wait(ms)) => {
                    alive = true;
                    thread.wake =
                        Some(Instant::now() + std::time::Duration::from_secs_f64(ms / 1e3));
                }
                Ok(Next::Done) => thread.done = true,
                Err(_) => return false, // a stale run
            }
        }
        alive
    }
}
