//! Progress bars: the one facility every long command draws with (`run`, `bench`, the outputs'
//! finishing), on [indicatif](https://docs.rs/indicatif).
//!
//! The rules, kept here so no command has to: a bar is drawn on **stderr only, and only when
//! stderr is a terminal**; `--quiet` ([`set_quiet`]) turns every bar off; a bar appears only
//! once its work has lasted [`SHOW_AFTER`] (work done sooner draws nothing at all); it is
//! redrawn at most [`REFRESH_HZ`] times a second, whatever the caller's update rate. Standard
//! output (`--json`) and the files written are never touched. A finished bar is left on its
//! line in its final state; a bar dropped unfinished (an error) is left as it stood, `stopped
//! after` its elapsed time, with its line ended, so the error message starts on a line of its
//! own; [`interrupt`] (the signal watcher calls it before the process exits) does the same to
//! every bar on screen. indicatif never hides the cursor, so nothing has to be given back to
//! the terminal.
//!
//! A [`Bar`] is cheap to clone and may be updated from any thread. A command with a list of
//! runs (`deforma study`) counts the runs with [`Runs`]:
//!
//! ```text
//! let runs = progress::Runs::new("study", items.len() as u64, total_steps);
//! // on each worker thread, as a run steps (every 64 steps, say):
//! runs.steps(64);
//! // when a run ends (its left-over steps too, if it failed early):
//! runs.steps(left); runs.run_done();
//! // after the last:
//! runs.finish();
//! ```

use std::borrow::Cow;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressFinish, ProgressStyle, WeakProgressBar};

/// Work shorter than this draws no bar.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// The most redraws a second.
pub const REFRESH_HZ: u8 = 15;

/// How often a shown bar is redrawn while its count stands still (its elapsed time and ETA
/// still move: a slow frame, a long sample).
const STEADY_TICK: Duration = Duration::from_millis(200);

static QUIET: AtomicBool = AtomicBool::new(false);

/// The bars on screen and their units, for [`interrupt`].
static SHOWN: Mutex<Vec<(WeakProgressBar, &'static str)>> = Mutex::new(Vec::new());

/// `--quiet`: no bar is drawn from now on.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether bars may be drawn: stderr is a terminal, one that can redraw a line (`TERM` is not
/// `dumb`, as in an Emacs shell buffer), and `--quiet` was not given.
#[must_use]
pub fn enabled() -> bool {
    !QUIET.load(Ordering::Relaxed)
        && std::io::stderr().is_terminal()
        && std::env::var_os("TERM").is_none_or(|t| t != "dumb")
}

/// Leaves every bar on screen as it stands, its line ended (the signal watcher calls this
/// before it prints why the process stops).
pub fn interrupt() {
    let shown = std::mem::take(&mut *SHOWN.lock().unwrap_or_else(|e| e.into_inner()));
    for (bar, unit) in shown {
        if let Some(bar) = bar.upgrade() {
            stop(&bar, unit);
        }
    }
}

/// Leaves a bar on screen as it stands, `stopped after` its elapsed time, its line ended.
fn stop(bar: &ProgressBar, unit: &str) {
    if !bar.is_finished() {
        bar.set_style(style(unit, Look::Stopped));
        bar.abandon();
    }
}

/// One bar: a count of `unit`s out of a total, with a message after it.
#[derive(Clone)]
pub struct Bar {
    /// None when bars are off (not a terminal, `--quiet`): every call is then a no-op.
    inner: Option<Arc<Inner>>,
}

struct Inner {
    bar: ProgressBar,
    start: Instant,
    shown: AtomicBool,
    unit: &'static str,
}

impl Drop for Inner {
    /// A bar dropped unfinished (its command failed) is left as it stood, `stopped`.
    fn drop(&mut self) {
        if self.shown.load(Ordering::Relaxed) {
            stop(&self.bar, self.unit);
        }
    }
}

impl Bar {
    /// A bar for `total` `unit`s of the work `what` (`run goal`, `bench`), starting now; drawn
    /// only if bars are [`enabled`] and only once the work has lasted [`SHOW_AFTER`].
    #[must_use]
    pub fn new(what: &str, total: u64, unit: &'static str) -> Bar {
        if !enabled() {
            return Bar { inner: None };
        }
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
            .with_style(style(unit, Look::Running))
            .with_prefix(what.to_string())
            .with_finish(ProgressFinish::Abandon);
        Bar {
            inner: Some(Arc::new(Inner {
                bar,
                start: Instant::now(),
                shown: AtomicBool::new(false),
                unit,
            })),
        }
    }

    /// Whether this bar may ever draw (callers may skip composing messages when not).
    #[must_use]
    pub fn is_live(&self) -> bool {
        self.inner.is_some()
    }

    /// Sets the count done.
    pub fn set(&self, done: u64) {
        if let Some(i) = self.live() {
            i.bar.set_position(done);
        }
    }

    /// Adds `n` to the count done.
    pub fn inc(&self, n: u64) {
        if let Some(i) = self.live() {
            i.bar.inc(n);
        }
    }

    /// Sets the text after the count (drawn at the next redraw).
    pub fn message(&self, msg: impl Into<Cow<'static, str>>) {
        if let Some(i) = self.live() {
            i.bar.set_message(msg);
        }
    }

    /// The work is done: a shown bar is drawn once more, full, with its elapsed time, and left
    /// on its line; one never shown stays undrawn.
    pub fn finish(&self) {
        if let Some(i) = &self.inner {
            if i.bar.is_finished() {
                return;
            }
            i.bar.set_style(style(i.unit, Look::Done));
            if let Some(len) = i.bar.length() {
                i.bar.set_position(len);
            }
            i.bar.finish();
        }
    }

    /// The bar, if it may be drawn and is not finished; shows it once its work has lasted
    /// [`SHOW_AFTER`].
    fn live(&self) -> Option<&Inner> {
        let i = self.inner.as_deref()?;
        if i.bar.is_finished() {
            return None;
        }
        if !i.shown.load(Ordering::Relaxed)
            && i.start.elapsed() >= SHOW_AFTER
            && !i.shown.swap(true, Ordering::Relaxed)
        {
            SHOWN
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .push((i.bar.downgrade(), i.unit));
            i.bar
                .set_draw_target(ProgressDrawTarget::stderr_with_hz(REFRESH_HZ));
            i.bar.enable_steady_tick(STEADY_TICK);
        }
        Some(i)
    }
}

/// What a bar shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Look {
    /// Under way: the bar and the ETA.
    Running,
    /// Done: full, with the time it took.
    Done,
    /// Stopped by an error or a signal: where it stood, and when.
    Stopped,
}

/// The bar's look.
fn style(unit: &str, look: Look) -> ProgressStyle {
    // The bar takes the width the text leaves, so the line fits the terminal.
    let template = match look {
        Look::Running => format!(
            "{{prefix}} {{percent:>3}}% [{{wide_bar}}] {{human_pos}}/{{human_len}} {unit}  {{msg}}  \
             eta {{eta}}"
        ),
        Look::Done => {
            format!("{{prefix}} 100% {{human_pos}}/{{human_len}} {unit}  {{msg}}  in {{elapsed}}")
        }
        Look::Stopped => format!(
            "{{prefix}} {{percent:>3}}% [{{wide_bar}}] {{human_pos}}/{{human_len}} {unit}  {{msg}}  \
             stopped after {{elapsed}}"
        ),
    };
    ProgressStyle::with_template(&template)
        .expect("the bar's templates are valid")
        .progress_chars("=> ")
}

/// Progress over a list of runs (a study's), from any thread: the bar counts the runs' steps
/// together (so the current runs' shares show), its message the runs done.
#[derive(Clone)]
pub struct Runs {
    bar: Bar,
    done: Arc<AtomicU64>,
    runs: u64,
}

impl Runs {
    /// `runs` runs of `steps` steps in all.
    #[must_use]
    pub fn new(what: &str, runs: u64, steps: u64) -> Runs {
        let bar = Bar::new(what, steps, "steps");
        bar.message(format!("0/{runs} runs"));
        Runs {
            bar,
            done: Arc::new(AtomicU64::new(0)),
            runs,
        }
    }

    /// `n` more steps taken, by any run.
    pub fn steps(&self, n: u64) {
        self.bar.inc(n);
    }

    /// One more run done.
    pub fn run_done(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.bar.message(format!("{done}/{} runs", self.runs));
    }

    /// Every run done.
    pub fn finish(&self) {
        self.bar.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn templates_parse() {
        for look in [Look::Running, Look::Done, Look::Stopped] {
            let _ = style("steps", look);
        }
    }

    /// The study's runs update one `Runs` from the rayon pool's threads.
    #[test]
    fn bars_cross_threads() {
        fn send_sync<T: Send + Sync + Clone>() {}
        send_sync::<Bar>();
        send_sync::<Runs>();
    }

    /// Tests do not run on a terminal's stderr here, or are told --quiet: no bar lives.
    #[test]
    fn quiet_makes_every_bar_a_no_op() {
        set_quiet(true);
        let bar = Bar::new("test", 10, "steps");
        assert!(!bar.is_live());
        bar.set(5);
        bar.finish();
        set_quiet(false);
    }
}
