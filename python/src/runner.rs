//! Long calls run on a worker thread while the calling thread, with the GIL released between
//! looks, checks for Ctrl-C (`Python::check_signals` only sees signals on the main thread) and
//! passes progress to the Python callback. A stop (Ctrl-C, or an exception raised by the
//! callback) asks the library to stop before the next condition, so the cache only ever
//! holds whole, atomically written conditions; the exception is raised once the worker is done.

use axlelife::route::execute::Progress;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How often the calling thread looks at signals and progress.
const POLL: Duration = Duration::from_millis(100);

/// The library's progress sink: the latest state, read by the calling thread, and the stop flag.
#[derive(Default)]
pub struct Sink {
    /// (done, total, fraction, number of updates).
    state: Mutex<(usize, usize, f64, u64)>,
    stop: AtomicBool,
}

impl Progress for Sink {
    fn update(&self, done: usize, total: usize, fraction: f64) {
        let mut s = self.state.lock().unwrap_or_else(|p| p.into_inner());
        *s = (done, total, fraction, s.3 + 1);
    }

    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// What to do with the worker after a stop: wait for it (route runs: it stops before the next
/// condition) or leave it to finish alone (a single simulation, which has no stop point; its
/// result is dropped and nothing is written).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum OnStop {
    Wait,
    Abandon,
}

/// Sets the flag when dropped, i.e. also when the work panics.
struct Finished(Arc<AtomicBool>);
impl Drop for Finished {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Run `work` on a worker thread; see the module documentation.
pub fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    on_stop: OnStop,
    work: impl FnOnce(&Sink) -> axlelife::Result<T> + Send + 'static,
) -> PyResult<T> {
    let sink = Arc::new(Sink::default());
    let finished = Arc::new(AtomicBool::new(false));
    let worker = {
        let (sink, finished) = (sink.clone(), finished.clone());
        std::thread::Builder::new()
            .name("axlelife".into())
            .spawn(move || {
                let _done = Finished(finished);
                work(&sink)
            })
            .map_err(|e| PyErr::new::<pyo3::exceptions::PyRuntimeError, _>(e.to_string()))?
    };
    let mut pending: Option<PyErr> = None;
    let mut seen = 0;
    loop {
        py.allow_threads(|| wait(&finished));
        let done = finished.load(Ordering::Acquire);
        if pending.is_none() {
            pending = py.check_signals().err();
            if pending.is_none() {
                pending = report(&sink, progress, &mut seen).err();
            }
            if pending.is_some() {
                sink.stop.store(true, Ordering::Relaxed);
                if on_stop == OnStop::Abandon {
                    break;
                }
            }
        }
        if done {
            break;
        }
    }
    if let Some(e) = pending {
        return Err(e);
    }
    let outcome = py.allow_threads(|| worker.join());
    match outcome {
        Ok(r) => r.map_err(|e| crate::errors::to_py(py, e)),
        Err(panic) => Err(crate::errors::to_py(
            py,
            axlelife::Error::Other(crate::errors::panic_message(&*panic)),
        )),
    }
}

/// Sleep until the worker is done or [`POLL`] has passed.
fn wait(finished: &AtomicBool) {
    let t = Instant::now();
    while !finished.load(Ordering::Acquire) && t.elapsed() < POLL {
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Call `progress(done, total, fraction)` when the state changed since the last call.
fn report(sink: &Sink, progress: Option<&Bound<'_, PyAny>>, seen: &mut u64) -> PyResult<()> {
    let Some(cb) = progress else { return Ok(()) };
    let (done, total, fraction, n) = *sink.state.lock().unwrap_or_else(|p| p.into_inner());
    if n != *seen {
        *seen = n;
        cb.call1((done, total, fraction))?;
    }
    Ok(())
}
