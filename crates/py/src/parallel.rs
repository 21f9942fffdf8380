//! Many independent runs (an atlas's cells, a sweep's starts) flown on every core with the GIL
//! released, with a progress callback and Ctrl-C honoured from the calling thread.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::guard::unwinding;

/// `f` of every item, in order, on a rayon pool of `threads` workers (every core by default),
/// the GIL released meanwhile. About ten times a second this thread takes the GIL briefly to
/// check for Ctrl-C and to call `progress(done, total)`; an exception from either stops the
/// remaining items and is raised here. A panic in `f` is a `RuntimeError` naming `what`.
pub fn fly_all<T: Sync, R: Send>(
    py: Python<'_>,
    what: &str,
    items: &[T],
    threads: Option<usize>,
    progress: Option<&Py<PyAny>>,
    f: impl Fn(&T) -> R + Sync,
) -> PyResult<Vec<R>> {
    if threads == Some(0) {
        return Err(PyValueError::new_err("threads: must be at least 1"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start worker threads: {e}")))?;
    let total = items.len();
    let done = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let fly = || -> Vec<Option<Result<R, PyErr>>> {
        pool.install(|| {
            items
                .par_iter()
                .map(|item| {
                    if abort.load(Ordering::Relaxed) {
                        return None;
                    }
                    let r = unwinding(what, || f(item));
                    done.fetch_add(1, Ordering::Relaxed);
                    Some(r)
                })
                .collect()
        })
    };
    let mut callback_error: Option<PyErr> = None;
    let flown = py.detach(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn(fly);
            while !worker.is_finished() {
                std::thread::sleep(Duration::from_millis(100));
                Python::attach(|py| {
                    let outcome = py.check_signals().and_then(|()| match progress {
                        Some(cb) => cb
                            .call1(py, (done.load(Ordering::Relaxed), total))
                            .map(|_| ()),
                        None => Ok(()),
                    });
                    if let Err(e) = outcome {
                        abort.store(true, Ordering::Relaxed);
                        callback_error.get_or_insert(e);
                    }
                });
            }
            worker.join()
        })
    });
    if let Some(e) = callback_error {
        return Err(e);
    }
    let flown =
        flown.map_err(|_| PyRuntimeError::new_err("rotorpath: internal error: worker panicked"))?;
    if let Some(cb) = progress {
        cb.call1(py, (total, total))?;
    }
    let mut out = Vec::with_capacity(total);
    for r in flown {
        match r {
            Some(Ok(r)) => out.push(r),
            Some(Err(e)) => return Err(e),
            None => return Err(PyRuntimeError::new_err(format!("{what}: stopped"))),
        }
    }
    Ok(out)
}
