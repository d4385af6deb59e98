//! Rows solved in parallel and handed over in order as soon as each one
//! and every row before it are done, so that a front end prints a grid row
//! by row while it runs (a closer's row of 501 bases takes seconds; a chunk
//! of rows waited for as one took minutes). At most `window` rows are
//! solved ahead of the last one handed over, so memory stays bounded.

use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

/// How often a worker waiting for room in the window looks at `stop`.
const POLL: Duration = Duration::from_millis(50);

struct State<T> {
    /// The next row no worker has taken.
    next: usize,
    /// The next row to hand over.
    due: usize,
    /// Finished rows not yet handed over (None: stopped inside the row).
    done: BTreeMap<usize, Option<T>>,
    /// Workers still running.
    alive: usize,
    /// Nothing more is handed over (the caller stopped, or unwound from a
    /// panic in `hand_over`): the workers take no new row.
    closed: bool,
}

/// Solves `rows` with `solve(j)` (None when it stopped inside row j) on
/// rayon's workers and calls `hand_over(j, row)` on this thread, in row
/// order. Returns whether every row was handed over; once `stop` is set
/// no new row starts, and the rows finished before the first unfinished
/// one are still handed over. This thread only waits, so it must not be
/// one of rayon's workers (blocking one could starve the pool): the
/// caller checks `rayon::current_thread_index().is_none()`.
pub(crate) fn solve_in_order<T: Send>(
    rows: Range<usize>,
    window: usize,
    stop: Option<&AtomicBool>,
    solve: impl Fn(usize) -> Option<T> + Sync,
    mut hand_over: impl FnMut(usize, T),
) -> bool {
    let stopped = || stop.is_some_and(|s| s.load(Ordering::Relaxed));
    let workers = rayon::current_num_threads().max(1);
    let state = Mutex::new(State {
        next: rows.start,
        due: rows.start,
        done: BTreeMap::new(),
        alive: workers,
        closed: false,
    });
    let changed = Condvar::new();
    let lock = || state.lock().unwrap_or_else(|e| e.into_inner());
    let (end, window) = (rows.end, window.max(1));
    rayon::in_place_scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|_| {
                loop {
                    let j = {
                        let mut s = lock();
                        while s.next < end && s.next >= s.due + window && !s.closed && !stopped() {
                            s = changed
                                .wait_timeout(s, POLL)
                                .unwrap_or_else(|e| e.into_inner())
                                .0;
                        }
                        if s.next >= end || s.closed || stopped() {
                            break;
                        }
                        s.next += 1;
                        s.next - 1
                    };
                    let row = solve(j);
                    lock().done.insert(j, row);
                    changed.notify_all();
                }
                lock().alive -= 1;
                changed.notify_all();
            });
        }
        // Closes the window however this thread leaves, a panic included.
        struct Close<'a, F: Fn()>(&'a F);
        impl<F: Fn()> Drop for Close<'_, F> {
            fn drop(&mut self) {
                (self.0)();
            }
        }
        let close = || {
            lock().closed = true;
            changed.notify_all();
        };
        let _close = Close(&close);
        let mut s = lock();
        loop {
            let due = s.due;
            if let Some(row) = s.done.remove(&due) {
                let Some(row) = row else { break };
                s.due += 1;
                drop(s);
                changed.notify_all();
                hand_over(due, row);
                s = lock();
            } else if s.alive == 0 {
                break;
            } else {
                s = changed.wait(s).unwrap_or_else(|e| e.into_inner());
            }
        }
        s.due == end
    })
}
