//! A progress bar on standard error for long runs (only on a terminal).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// Below this many work items no bar is shown.
const MIN_ITEMS_FOR_BAR: u64 = 2000;

/// A bar over `total` items, hidden when quiet, off a terminal, or short.
pub fn bar(total: u64, what: &str, quiet: bool) -> ProgressBar {
    if quiet || total < MIN_ITEMS_FOR_BAR || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({per_sec}, eta {eta})")
            .expect("valid progress template")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_string());
    bar
}
