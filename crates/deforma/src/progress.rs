//! How a long run reports its progress: a callback, called a few times a second with a
//! [`ProgressInfo`], that may stop the run by returning [`Flow::Stop`].
//!
//! The library draws nothing: a front end turns the reports into a bar (the CLI's, on a
//! terminal), a notebook's tqdm, a log line. [`Simulation::run`](crate::Simulation::run) takes
//! such a callback; a loop of one's own (one that writes frames between steps, say) keeps a
//! [`ProgressMeter`] and calls [`ProgressMeter::tick`] after each step.
//!
//! A tick costs a comparison: the meter reads the clock only every `stride` steps, a stride it
//! sizes from the step's measured cost so that the clock is read about four times per report
//! interval, and it calls the callback at most once per interval (a tenth of a second unless
//! [`ProgressMeter::every`] says otherwise), plus once at the end. It never touches the
//! simulation: a run with a meter gives the same bits as one without.
//!
//! ```
//! use deforma::progress::Flow;
//! use deforma::{Scene, Simulation};
//!
//! let mut sim = Simulation::new(&Scene::builtin("goal").unwrap()).unwrap();
//! let mut last = None;
//! let ran = sim
//!     .run(300, |p| {
//!         last = Some(p.fraction());
//!         Flow::Continue
//!     })
//!     .unwrap();
//! assert_eq!((ran.steps, ran.stopped), (300, false));
//! assert_eq!(last, Some(1.0)); // the last report is the run's end
//! ```

use std::time::Duration;

/// What the callback returns: go on, or stop the run after this step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on.
    Continue,
    /// Stop the run here (the steps taken stay taken).
    Stop,
}

/// One progress report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgressInfo {
    /// Steps taken in this run so far.
    pub step: u64,
    /// Steps the run will take in all.
    pub steps: u64,
    /// Simulated time now, s.
    pub time: f64,
    /// Simulated time at the run's start, s.
    pub start_time: f64,
    /// Simulated time at the run's end, s.
    pub end_time: f64,
    /// Wall-clock time since the run's start.
    pub elapsed: Duration,
    /// Whether this is the last report: the run has taken all its steps.
    pub finished: bool,
}

impl ProgressInfo {
    /// The share of the steps taken, 0 to 1 (1 for a run of no steps).
    #[must_use]
    pub fn fraction(&self) -> f64 {
        if self.steps == 0 {
            1.0
        } else {
            self.step as f64 / self.steps as f64
        }
    }

    /// Simulated seconds per wall-clock second so far (1 runs in real time, 0.1 ten times
    /// slower); none before any time has passed.
    #[must_use]
    pub fn real_time_factor(&self) -> Option<f64> {
        let wall = self.elapsed.as_secs_f64();
        (wall > 0.0 && self.step > 0).then(|| (self.time - self.start_time) / wall)
    }

    /// The wall-clock time left at the pace so far; none before the first step.
    #[must_use]
    pub fn eta(&self) -> Option<Duration> {
        if self.step == 0 {
            return None;
        }
        let left = self.steps.saturating_sub(self.step) as f64;
        let per_step = self.elapsed.as_secs_f64() / self.step as f64;
        Duration::try_from_secs_f64(left * per_step).ok()
    }
}

/// What [`Simulation::run`](crate::Simulation::run) did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ran {
    /// Steps taken.
    pub steps: u64,
    /// Whether the callback stopped the run before its end.
    pub stopped: bool,
}

/// The most steps between two readings of the clock.
pub const MAX_STRIDE: u64 = 1 << 20;

/// The report interval when none is given.
pub const DEFAULT_EVERY: Duration = Duration::from_millis(100);

/// A clock: the time since some fixed instant.
pub type Clock = Box<dyn FnMut() -> Duration + Send>;

/// The system's monotonic clock. (On `wasm32-unknown-unknown` std has none: give
/// [`ProgressMeter::with_clock`] the page's.)
fn system_clock() -> Clock {
    let origin = std::time::Instant::now();
    Box::new(move || origin.elapsed())
}

/// Decides when a run's loop reports: see the [module](self) for the cost.
pub struct ProgressMeter {
    steps: u64,
    start_time: f64,
    end_time: f64,
    every: Duration,
    clock: Clock,
    start: Duration,
    /// The step at or after which the clock is read next.
    next_check: u64,
    stride: u64,
    /// The step and clock of the last reading.
    checked: (u64, Duration),
    /// The clock at the last report.
    reported: Duration,
}

impl std::fmt::Debug for ProgressMeter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProgressMeter")
            .field("steps", &self.steps)
            .field("every", &self.every)
            .field("stride", &self.stride)
            .field("next_check", &self.next_check)
            .finish_non_exhaustive()
    }
}

impl ProgressMeter {
    /// A meter for a run of `steps` steps from simulated time `start_time` to `end_time`,
    /// reporting every [`DEFAULT_EVERY`] on the system clock; the run starts now.
    #[must_use]
    pub fn new(steps: u64, start_time: f64, end_time: f64) -> ProgressMeter {
        ProgressMeter::with_clock(steps, start_time, end_time, system_clock())
    }

    /// The same on a clock of the caller's (the browser's, or a test's).
    #[must_use]
    pub fn with_clock(
        steps: u64,
        start_time: f64,
        end_time: f64,
        mut clock: Clock,
    ) -> ProgressMeter {
        let start = clock();
        ProgressMeter {
            steps,
            start_time,
            end_time,
            every: DEFAULT_EVERY,
            clock,
            start,
            next_check: 1,
            stride: 1,
            checked: (0, start),
            reported: start,
        }
    }

    /// Reports at most once per `every` instead (a zero interval reports at every reading of
    /// the clock).
    #[must_use]
    pub fn every(mut self, every: Duration) -> ProgressMeter {
        self.every = every;
        self
    }

    /// After step `step` of the run (counted from 1), at simulated time `time`: calls
    /// `progress` if a report is due, and says whether to go on. Nearly free when none is due.
    #[inline]
    pub fn tick(
        &mut self,
        step: u64,
        time: f64,
        progress: &mut impl FnMut(&ProgressInfo) -> Flow,
    ) -> Flow {
        if step < self.next_check {
            return Flow::Continue;
        }
        self.check(step, time, progress)
    }

    /// The last report, `finished`, at the run's end (step `step`, time `time`): always made.
    pub fn finish(
        &mut self,
        step: u64,
        time: f64,
        progress: &mut impl FnMut(&ProgressInfo) -> Flow,
    ) -> Flow {
        let now = (self.clock)();
        self.reported = now;
        progress(&self.info(step, time, now, true))
    }

    /// Steps between readings of the clock now (for tests and the curious).
    #[must_use]
    pub fn stride(&self) -> u64 {
        self.stride
    }

    #[cold]
    fn check(
        &mut self,
        step: u64,
        time: f64,
        progress: &mut impl FnMut(&ProgressInfo) -> Flow,
    ) -> Flow {
        let now = (self.clock)();
        let (last_step, last_now) = self.checked;
        let took = now.saturating_sub(last_now).as_secs_f64();
        let per_step = took / step.saturating_sub(last_step).max(1) as f64;
        // Read the clock about four times per interval: the stride that takes a quarter of it
        // at the pace just measured, grown at most twofold at a time (a slow first step, a
        // page fault, must not make the next reading come late).
        let quarter = self.every.as_secs_f64() / 4.0;
        let target = if quarter <= 0.0 {
            1
        } else if per_step > 0.0 {
            (quarter / per_step).floor().clamp(1.0, MAX_STRIDE as f64) as u64
        } else {
            MAX_STRIDE
        };
        self.stride = target.min(self.stride.saturating_mul(2)).max(1);
        self.next_check = step.saturating_add(self.stride);
        self.checked = (step, now);
        if now.saturating_sub(self.reported) < self.every {
            return Flow::Continue;
        }
        self.reported = now;
        progress(&self.info(step, time, now, false))
    }

    fn info(&self, step: u64, time: f64, now: Duration, finished: bool) -> ProgressInfo {
        ProgressInfo {
            step,
            steps: self.steps,
            time,
            start_time: self.start_time,
            end_time: self.end_time,
            elapsed: now.saturating_sub(self.start),
            finished,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::Arc;

    /// A clock that reads `ns` (advanced by the test) and counts its readings.
    fn fake_clock(ns: &Arc<AtomicU64>, reads: &Arc<AtomicU64>) -> Clock {
        let (ns, reads) = (Arc::clone(ns), Arc::clone(reads));
        Box::new(move || {
            reads.fetch_add(1, Ordering::Relaxed);
            Duration::from_nanos(ns.load(Ordering::Relaxed))
        })
    }

    /// Steps of 1 µs for a simulated second: ten reports a simulated... wall second, and the
    /// clock read about 4 times per report, not once per step.
    #[test]
    fn reports_ten_times_a_second_and_reads_the_clock_rarely() {
        let (ns, reads) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let steps = 1_000_000;
        let mut meter = ProgressMeter::with_clock(steps, 0.0, 1.0, fake_clock(&ns, &reads));
        let mut reports = Vec::new();
        let mut cb = |p: &ProgressInfo| {
            reports.push(*p);
            Flow::Continue
        };
        for s in 1..=steps {
            ns.fetch_add(1_000, Ordering::Relaxed);
            assert_eq!(meter.tick(s, s as f64 * 1e-6, &mut cb), Flow::Continue);
        }
        meter.finish(steps, 1.0, &mut cb);
        // 1 s of wall time at one report per 0.1 s: 10 (the tenth may fall at the end), + the end.
        assert!((10..=11).contains(&reports.len()), "{}", reports.len());
        for w in reports.windows(2) {
            assert!(w[1].elapsed - w[0].elapsed >= Duration::from_millis(100) || w[1].finished);
        }
        let last = reports.last().unwrap();
        assert!(last.finished && last.step == steps && last.fraction() == 1.0);
        assert_eq!(last.elapsed, Duration::from_secs(1));
        assert!((last.real_time_factor().unwrap() - 1.0).abs() < 1e-12);
        let r = reads.load(Ordering::Relaxed);
        assert!((30..=80).contains(&r), "the clock was read {r} times");
        assert_eq!(meter.stride(), 25_000, "a quarter of 0.1 s of 1 µs steps");
    }

    /// A step slower than the interval: a report after each.
    #[test]
    fn slow_steps_report_at_every_step() {
        let (ns, reads) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let mut meter = ProgressMeter::with_clock(5, 0.0, 5.0, fake_clock(&ns, &reads));
        let mut seen = Vec::new();
        for s in 1..=5 {
            ns.fetch_add(300_000_000, Ordering::Relaxed);
            meter.tick(s, s as f64, &mut |p| {
                seen.push(p.step);
                Flow::Continue
            });
        }
        assert_eq!(seen, [1, 2, 3, 4, 5]);
        assert_eq!(meter.stride(), 1);
    }

    #[test]
    fn eta_and_real_time_factor() {
        let p = ProgressInfo {
            step: 250,
            steps: 1000,
            time: 1.25,
            start_time: 1.0,
            end_time: 2.0,
            elapsed: Duration::from_secs(5),
            finished: false,
        };
        assert_eq!(p.fraction(), 0.25);
        assert_eq!(p.eta(), Some(Duration::from_secs(15)));
        assert!((p.real_time_factor().unwrap() - 0.05).abs() < 1e-15);
        let start = ProgressInfo { step: 0, ..p };
        assert_eq!((start.eta(), start.real_time_factor()), (None, None));
    }
}
