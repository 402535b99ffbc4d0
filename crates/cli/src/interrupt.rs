//! Ctrl-C for `solve` and `bench`: the first one sets a stop flag that the searches watch (they
//! return their best plan so far), the command writes what it has and exits with
//! `INTERRUPTED`; a second one ends the process at once.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit status of a command stopped by Ctrl-C (128 + SIGINT, as a shell reports it), after it
/// wrote what it had. A second Ctrl-C ends the process at once, with it.
pub const INTERRUPTED: i32 = 130;

/// The stop flag that the first Ctrl-C sets. `None` where the handler cannot be installed (one
/// is already): Ctrl-C then ends the process as it would anyway.
pub fn flag() -> Option<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    let set = flag.clone();
    ctrlc::set_handler(move || {
        if set.swap(true, Ordering::SeqCst) {
            std::process::exit(INTERRUPTED);
        }
    })
    .ok()?;
    Some(flag)
}

/// Whether Ctrl-C set `flag`.
pub fn happened(flag: &Option<Arc<AtomicBool>>) -> bool {
    flag.as_ref().is_some_and(|f| f.load(Ordering::SeqCst))
}
