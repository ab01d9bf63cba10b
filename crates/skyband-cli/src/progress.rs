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

/// Solves the interreflection of a loaded scene when its settings ask for
/// it, with a bar over the kernel runs of the form factors.
pub fn solve_interreflection(
    loaded: &skyband_scene::LoadedScene,
    quiet: bool,
) -> Option<skyband::radiosity::Radiosity> {
    if !loaded.settings.interreflection {
        return None;
    }
    let bar = if quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::new(0);
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({per_sec}, eta {eta})")
                .expect("valid progress template")
                .progress_chars("=> "),
        );
        bar.set_message("interreflection: form factors");
        bar
    };
    let solved = loaded.solve_interreflection(&|_, total| {
        bar.set_length(total as u64);
        bar.inc(1);
    });
    bar.finish_and_clear();
    solved
}
