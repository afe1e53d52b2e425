//! SIGINT and SIGTERM for the commands that plan (`solve`, `bench`): the first signal sets
//! the process's [`CancelToken`], which every budget of theirs carries, so the run in progress
//! stops at its next poll of the clock and the command exits with [`INTERRUPTED_EXIT`]
//! (`bench` after writing the records already complete, `solve` after writing the best plan
//! found, if any). A second signal ends the process at once, with the same code.

use std::sync::OnceLock;

use signal_hook::consts::{SIGINT, SIGTERM};
use trlb::CancelToken;

static TOKEN: OnceLock<CancelToken> = OnceLock::new();

/// The exit code of a command stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report).
pub(crate) const INTERRUPTED_EXIT: u8 = 130;

/// The process's token, the handlers installed on first use (only the planning commands ask,
/// so the others keep the default action of the signals).
pub(crate) fn token() -> &'static CancelToken {
    TOKEN.get_or_init(|| {
        let token = CancelToken::new();
        for sig in [SIGINT, SIGTERM] {
            // Conditional first: it fires only when the flag is already set (a second signal).
            // Installing a handler fails only for forbidden signals, not these two.
            let _ = signal_hook::flag::register_conditional_shutdown(
                sig,
                i32::from(INTERRUPTED_EXIT),
                token.flag(),
            );
            let _ = signal_hook::flag::register(sig, token.flag());
        }
        token
    })
}

/// True once a signal asked the command to stop (without installing the handlers).
pub(crate) fn requested() -> bool {
    TOKEN.get().is_some_and(CancelToken::is_cancelled)
}
