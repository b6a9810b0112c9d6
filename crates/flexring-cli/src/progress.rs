//! The progress shown on a terminal: the sweep's bar, and the spinners of `fit` and
//! `estimate`. indicatif draws on stderr, and nothing when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// How often a spinner redraws (and so the longest a bar waits for a redraw).
const TICK: Duration = Duration::from_millis(200);

/// The `{rate}` of a bar: cases per second, rounded (`4934 cases/s`, not `4,933.7279/s`).
pub(crate) fn cases_per_second(state: &ProgressState, w: &mut dyn std::fmt::Write) {
    let _ = write!(w, "{:.0} cases/s", state.per_sec());
}

/// A spinner with `message` and the time since it started, redrawn every [`TICK`] from its
/// own thread (a long step, a fit, shows it is alive); hidden unless stderr is a terminal
/// and `shown`.
pub(crate) fn spinner(message: String, shown: bool) -> ProgressBar {
    if !shown || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} ({elapsed})").expect("static template"),
    );
    bar.set_message(message);
    bar.enable_steady_tick(TICK);
    bar
}

/// Whether stdout is not a terminal (so a spinner on the terminal does not mix with the
/// output lines).
pub(crate) fn stdout_redirected() -> bool {
    !std::io::stdout().is_terminal()
}
