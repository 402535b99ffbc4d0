//! Progress of a long search on standard error: a bar on a terminal, a status line every few
//! seconds otherwise. Nothing shows for runs under a second.

use indicatif::{ProgressBar, ProgressStyle};
use roboroute::solve::Status;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Shows search progress; `quiet` shows nothing.
pub struct Progress {
    bar: Option<ProgressBar>,
    terminal: bool,
    quiet: bool,
    last_line: Instant,
}

impl Progress {
    pub fn new(quiet: bool) -> Self {
        Progress {
            bar: None,
            terminal: std::io::stderr().is_terminal(),
            quiet,
            last_line: Instant::now(),
        }
    }

    /// Takes one status report of the search.
    pub fn update(&mut self, s: &Status) {
        if self.quiet || s.elapsed < Duration::from_secs(1) {
            return;
        }
        let best = s
            .best
            .map_or_else(|| "none yet".to_string(), |b| format!("{b:.2}"));
        if self.terminal {
            let bar = self.bar.get_or_insert_with(|| {
                let b = ProgressBar::new(1000);
                b.set_style(
                    ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:30} {msg}")
                        .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                b
            });
            bar.set_position((s.fraction.clamp(0.0, 1.0) * 1000.0) as u64);
            bar.set_message(format!("iteration {} best {best}", s.iterations));
        } else if self.last_line.elapsed() >= Duration::from_secs(5) {
            self.last_line = Instant::now();
            eprintln!(
                "search: {:.1} s, {:.0}% of budget, iteration {}, best {best}",
                s.elapsed.as_secs_f64(),
                100.0 * s.fraction,
                s.iterations
            );
        }
    }

    /// Clears the bar.
    pub fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}
