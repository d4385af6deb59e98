//! Long calls that Python can interrupt and watch: the work runs on its own
//! thread (its rayon pool as before) while the calling thread waits without
//! the GIL, wakes every [`POLL`] to let Python handle signals (Ctrl-C sets
//! the grid's stop flag and raises `KeyboardInterrupt` once the solves in
//! flight end) and reports progress, as a callback or a line on stderr.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyBool;

use door::search::Watch;

use crate::args::repr;
use crate::guard::guarded;

/// How often the waiting thread wakes.
const POLL: Duration = Duration::from_millis(50);
/// The least time between two progress reports.
const REPORT_EVERY: Duration = Duration::from_millis(200);

/// Where progress goes: `progress=None` (nowhere), `True` (a line on
/// stderr, redrawn) or a callable `progress(done, total)`.
pub enum Reporter {
    Quiet,
    Line(String),
    Call(Py<PyAny>),
}

impl Reporter {
    /// `progress` as given, for a run that `what` describes ("grid").
    pub fn new(progress: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Reporter> {
        let Some(p) = progress else {
            return Ok(Reporter::Quiet);
        };
        if p.is_none() {
            return Ok(Reporter::Quiet);
        }
        if p.is_instance_of::<PyBool>() {
            return Ok(match p.extract::<bool>()? {
                true => Reporter::Line(what.to_owned()),
                false => Reporter::Quiet,
            });
        }
        if p.is_callable() {
            return Ok(Reporter::Call(p.clone().unbind()));
        }
        Err(PyTypeError::new_err(format!(
            "progress={}: need None, True (a line on stderr) or a callable progress(done, total)",
            repr(p)
        )))
    }

    fn report(&self, py: Python<'_>, done: usize, total: usize, start: Instant) -> PyResult<()> {
        match self {
            Reporter::Quiet => Ok(()),
            Reporter::Call(f) => f.call1(py, (done, total)).map(drop),
            Reporter::Line(what) => {
                let t = start.elapsed().as_secs_f64();
                let left = match done {
                    0 => String::new(),
                    _ if done >= total => ", done".to_owned(),
                    _ => format!(
                        ", about {:.0} s left",
                        t * (total - done) as f64 / done as f64
                    ),
                };
                let line = format!("\r{what}: {done}/{total} solves, {t:.1} s{left}  ");
                let err = py.import("sys")?.getattr("stderr")?;
                err.call_method1("write", (line,))?;
                err.call_method0("flush").map(drop)
            }
        }
    }

    fn end(&self, py: Python<'_>) -> PyResult<()> {
        match self {
            Reporter::Line(_) => {
                let err = py.import("sys")?.getattr("stderr")?;
                err.call_method1("write", ("\n",)).map(drop)
            }
            _ => Ok(()),
        }
    }
}

/// Runs `work` (which counts `total` solves on its [`Watch`]) on its own
/// thread, handling signals and reporting progress on this one. A signal
/// handler's exception (KeyboardInterrupt) or the callback's stops the work
/// and is raised once it has stopped; a panic is a RuntimeError.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    what: &str,
    total: usize,
    reporter: &Reporter,
    work: impl FnOnce(Watch<'_>) -> T + Send,
) -> PyResult<T> {
    let done = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let tick = || {
        done.fetch_add(1, Ordering::Relaxed);
    };
    let start = Instant::now();
    // Set when the work ends, so that the wait ends at once.
    let ended = (Mutex::new(false), Condvar::new());
    std::thread::scope(|scope| {
        let (stop, tick, signal) = (&stop, &tick, &ended);
        let handle = scope.spawn(move || {
            let watch = Watch {
                tick: Some(tick),
                stop: Some(stop),
            };
            let out = guarded(what, || work(watch));
            *signal.0.lock().unwrap_or_else(|e| e.into_inner()) = true;
            signal.1.notify_all();
            out
        });
        let mut failure: Option<PyErr> = None;
        let mut reported: Option<(Instant, usize)> = None;
        loop {
            let finished = py.detach(|| {
                let flag = ended.0.lock().unwrap_or_else(|e| e.into_inner());
                let (flag, _) = ended
                    .1
                    .wait_timeout_while(flag, POLL, |done| !*done)
                    .unwrap_or_else(|e| e.into_inner());
                *flag
            });
            if failure.is_none() {
                let n = done.load(Ordering::Relaxed).min(total);
                let due = reported.is_none_or(|(at, m)| {
                    m != n && (at.elapsed() >= REPORT_EVERY || (finished && n == total))
                });
                let step = py.check_signals().and_then(|()| match due {
                    true => reporter.report(py, n, total, start),
                    false => Ok(()),
                });
                if due {
                    reported = Some((Instant::now(), n));
                }
                if let Err(e) = step {
                    stop.store(true, Ordering::Relaxed);
                    failure = Some(e);
                }
            }
            if finished {
                break;
            }
        }
        let out = py.detach(|| handle.join());
        reporter.end(py)?;
        match (failure, out) {
            (Some(e), _) => Err(e),
            (None, Ok(r)) => r,
            // `guarded` catches the work's panics, so the thread ends normally.
            (None, Err(_)) => Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
                "{what}: internal error (please report): the worker thread panicked"
            ))),
        }
    })
}
