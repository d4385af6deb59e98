//! Ctrl-C in a long grid or sweep: the first SIGINT sets a flag that the
//! row loop reads before every solve (no new solve starts; those running
//! finish), so the command can still print what finished and exit 130.
//! The handler is one-shot (SA_RESETHAND): a second Ctrl-C kills at once,
//! as it would without it. A shell that started us with SIGINT ignored (a
//! background job) keeps it ignored.

use std::sync::atomic::{AtomicBool, Ordering};

use super::common::Failure;

/// The exit code of a run ended by SIGINT, as a shell reports one killed
/// by it (128 + 2).
pub const EXIT_INTERRUPTED: u8 = 130;

/// The failure of a run that Ctrl-C stopped: exit 130, saying how far it got.
pub fn stopped(how_far: String) -> Failure {
    Failure {
        error: anyhow::anyhow!("interrupted (Ctrl-C): {how_far}"),
        code: EXIT_INTERRUPTED,
    }
}

static STOP: AtomicBool = AtomicBool::new(false);

/// SIGINT caught while this lives; the default action back when dropped.
pub struct CtrlC {
    installed: bool,
}

impl CtrlC {
    /// Catches SIGINT, unless it was ignored when we started.
    pub fn install() -> CtrlC {
        STOP.store(false, Ordering::Relaxed);
        CtrlC {
            installed: set_handler(),
        }
    }

    /// Set once Ctrl-C was pressed: the grid's stop flag.
    pub fn flag(&self) -> &'static AtomicBool {
        &STOP
    }
}

impl Drop for CtrlC {
    fn drop(&mut self) {
        #[cfg(unix)]
        if self.installed {
            // SAFETY: restores the default disposition.
            unsafe {
                libc::signal(libc::SIGINT, libc::SIG_DFL);
            }
        }
    }
}

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    STOP.store(true, Ordering::Relaxed);
}

/// Installs [`on_sigint`] unless SIGINT is ignored; true when installed.
#[cfg(unix)]
fn set_handler() -> bool {
    // SAFETY: plain libc calls on zeroed sigaction structs; the handler
    // only stores to an atomic.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        if libc::sigaction(libc::SIGINT, std::ptr::null(), &mut old) != 0
            || old.sa_sigaction == libc::SIG_IGN
        {
            return false;
        }
        let mut act: libc::sigaction = std::mem::zeroed();
        act.sa_sigaction = on_sigint as extern "C" fn(libc::c_int) as libc::sighandler_t;
        act.sa_flags = libc::SA_RESTART | libc::SA_RESETHAND;
        libc::sigemptyset(&mut act.sa_mask);
        libc::sigaction(libc::SIGINT, &act, std::ptr::null_mut()) == 0
    }
}

/// Elsewhere Ctrl-C keeps its default action.
#[cfg(not(unix))]
fn set_handler() -> bool {
    false
}
