//! Ctrl-C while the library works: the work runs on its own thread, and the calling thread
//! waits for it with the GIL released, taking the GIL back every [`POLL`] to ask Python for
//! pending signals. A signal's exception (`KeyboardInterrupt` for SIGINT) is raised at once
//! and the work's [`CancelToken`] cancelled, so a planning run stops at its next poll of the
//! clock (milliseconds) and its result is dropped.

use std::time::Duration;

use pyo3::prelude::*;
use trlb::CancelToken;

/// How often the waiting thread asks for pending signals: 5 times below the 100 ms a
/// Ctrl-C may take to raise.
const POLL: Duration = Duration::from_millis(20);

/// `work()`, run on a thread of its own; `Err` with the signal's exception when one arrives
/// first (then `cancel` is cancelled and the thread left to stop on it, or to finish for
/// work that does not poll one, such as a generator).
pub(crate) fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    cancel: &CancelToken,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = std::sync::mpsc::sync_channel(1);
    std::thread::Builder::new()
        .name("trlb-work".into())
        .spawn(move || {
            // The receiver is gone only after an interrupt: the result is not wanted.
            let _ = tx.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)));
        })
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot start a thread: {e}")))?;
    let mut rx = rx;
    loop {
        // The receiver is not `Sync`: it goes to the GIL-free side and back.
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(Ok(out)) => return Ok(out),
            Ok(Err(panic)) => std::panic::resume_unwind(panic),
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    cancel.cancel();
                    return Err(e);
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(
                    "the work thread ended without a result",
                ));
            }
        }
    }
}
