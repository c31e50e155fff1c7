//! What the command line shows while it plans: with `--verbose` one line per event on
//! standard error, each naming its horizon N; otherwise, on a terminal, a progress line that
//! the final report replaces; otherwise nothing.

use craneplan::numbers::{approx, fixed, sci};
use craneplan::planner::settings::{Event, Observer};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// The observer for the command's options; `None` when nothing is to be shown.
pub fn observer(verbose: bool) -> Option<Arc<dyn Observer>> {
    if verbose {
        return Some(Arc::new(Verbose));
    }
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    Some(Arc::new(Spinner {
        bar,
        solves: AtomicUsize::new(0),
    }))
}

/// A bar counting the problems of a batch on a terminal (hidden elsewhere).
pub fn batch_bar(problems: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(problems as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} problems, {elapsed}, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// One line per event.
struct Verbose;

impl Observer for Verbose {
    fn notify(&self, event: &Event) {
        if let Some(line) = describe(event) {
            eprintln!("{line}");
        }
    }
}

/// The line an event prints with `--verbose`.
fn describe(event: &Event) -> Option<String> {
    Some(match event {
        Event::Search {
            lower_bound,
            max_samples,
        } => format!("search: N >= {lower_bound} (lower bound), at most {max_samples}"),
        Event::Lp {
            samples,
            coarse,
            backend,
            feasible,
            margin,
            problem,
            elapsed,
        } => {
            let answer = match (feasible, problem) {
                (Some(true), _) => "feasible".to_string(),
                (Some(false), _) => "infeasible".to_string(),
                (None, Some(why)) => format!("no usable answer ({why})"),
                (None, None) => "no usable answer".to_string(),
            };
            let margin = margin.map_or(String::new(), |t| format!(", margin {}", sci(t, 4)));
            let grid = if *coarse { " (coarse grid)" } else { "" };
            format!(
                "N = {samples}{grid}: {answer}{margin} ({backend}, {} ms)",
                fixed(elapsed.as_secs_f64() * 1e3, 2)
            )
        }
        Event::Iteration {
            samples,
            iteration,
            margin,
            mu,
        } => format!(
            "N = {samples}:   iteration {iteration:2}  t {}  mu {}",
            sci(*margin, 6),
            sci(*mu, 3)
        ),
        Event::Linearization {
            samples,
            margin,
            change,
        } => format!(
            "N = {samples}: linearization margin {}, input change {}",
            sci(*margin, 4),
            sci(*change, 2)
        ),
        _ => return None,
    })
}

/// A progress line on a terminal.
struct Spinner {
    bar: ProgressBar,
    solves: AtomicUsize,
}

impl Observer for Spinner {
    fn notify(&self, event: &Event) {
        if let Event::Lp {
            samples, feasible, ..
        } = event
        {
            let n = self.solves.fetch_add(1, Ordering::Relaxed) + 1;
            let answer = match feasible {
                Some(true) => "feasible",
                Some(false) => "infeasible",
                None => "retrying",
            };
            self.bar
                .set_message(format!("{n} LPs, last N = {samples}: {answer}"));
        }
        if let Event::Linearization {
            samples, margin, ..
        } = event
        {
            self.bar.set_message(format!(
                "refining on eq. (1): N = {samples}, margin {}",
                approx(*margin)
            ));
        }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
