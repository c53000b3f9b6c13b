//! Resource limits of a search (time, stored states, memory, a cancellation flag) and the
//! budget that checks them as the search runs.

use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Limits on a search; `None` means unlimited.
#[derive(Clone, Debug, Default)]
pub struct Limits {
    /// Wall-clock time.
    pub max_time: Option<Duration>,
    /// Distinct states stored (for the depth-first baseline, which stores none: states
    /// generated).
    pub max_states: Option<u64>,
    /// Resident memory of the process in MB (read from `/proc/self/status`; where that is not
    /// available, an estimate of the bytes the stored states hold).
    pub max_memory_mb: Option<u64>,
    /// Set to `true` (e.g. from a Ctrl-C handler) to stop the search.
    pub cancel: Option<Arc<AtomicBool>>,
}

/// Which limit ended a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// `max_time`.
    Time,
    /// `max_states`.
    States,
    /// `max_memory_mb`.
    Memory,
    /// The cancellation flag.
    Cancelled,
    /// The depth bound of the depth-first search: the space within the bound is exhausted,
    /// so nothing is known about longer plans.
    Depth,
}

impl std::fmt::Display for LimitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitKind::Time => "time",
            LimitKind::States => "states",
            LimitKind::Memory => "memory",
            LimitKind::Cancelled => "cancelled",
            LimitKind::Depth => "depth",
        })
    }
}

/// The resident set size of this process in bytes, if the OS tells (Linux).
pub fn resident_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// How often the watchdog looks at the clock: a search stops within about this much of its
/// time limit, however long its steps.
const TICK: Duration = Duration::from_millis(10);
/// How often the watchdog reads resident memory.
const MEMORY_EVERY: Duration = Duration::from_millis(40);

/// What the watchdog thread tells the search: flags it sets, read with one atomic load.
#[derive(Debug, Default)]
struct Signals {
    stop: AtomicBool,
    time_up: AtomicBool,
    memory_over: AtomicBool,
    peak_bytes: AtomicU64,
}

/// Checks limits as a search goes, and tracks peak memory.
///
/// A watchdog thread looks at the clock every [`TICK`] and at resident memory every
/// [`MEMORY_EVERY`] and raises flags, so that a check costs a few atomic loads whether the
/// search checks millions of times a second (the ground form) or once a second (huge states),
/// and a limit ends the search within a tick of the step that crosses it. Where no thread can
/// be started, the checks read the clock and memory themselves.
#[derive(Debug)]
pub(crate) struct Budget {
    limits: Limits,
    start: Instant,
    calls: u64,
    signals: Option<Arc<Signals>>,
    /// Whether resident memory can be read (else the memory limit reads the estimate).
    rss: bool,
    peak_bytes: u64,
    base_bytes: u64,
}

impl Budget {
    pub(crate) fn new(limits: &Limits) -> Budget {
        let rss = resident_bytes();
        let base = rss.unwrap_or(0);
        let start = Instant::now();
        let signals = Arc::new(Signals { peak_bytes: AtomicU64::new(base), ..Signals::default() });
        let deadline = limits.max_time.and_then(|t| start.checked_add(t));
        let max_bytes = limits.max_memory_mb.map(|m| m.saturating_mul(1024 * 1024));
        let watched = signals.clone();
        let spawned = std::thread::Builder::new()
            .name("catplan-limits".into())
            .spawn(move || watch(&watched, deadline, max_bytes))
            .is_ok();
        Budget {
            limits: limits.clone(),
            start,
            calls: 0,
            signals: spawned.then_some(signals),
            rss: rss.is_some(),
            peak_bytes: base,
            base_bytes: base,
        }
    }

    pub(crate) fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }

    /// When the time limit runs out, if there is one (for long steps that check the clock
    /// themselves, such as building a relaxation).
    pub(crate) fn deadline(&self) -> Option<Instant> {
        self.limits.max_time.and_then(|t| self.start.checked_add(t))
    }

    /// Peak resident memory seen, in MB.
    pub(crate) fn peak_mb(&self) -> f64 {
        let watched = self.signals.as_ref().map_or(0, |s| s.peak_bytes.load(Ordering::Relaxed));
        self.peak_bytes.max(watched) as f64 / (1024.0 * 1024.0)
    }

    /// Samples memory now.
    pub(crate) fn sample_memory(&mut self, estimate: impl FnOnce() -> u64) -> u64 {
        let now = resident_bytes().unwrap_or_else(|| self.base_bytes + estimate());
        self.peak_bytes = self.peak_bytes.max(now);
        now
    }

    /// Whether a limit is hit, given the number of states counted against `max_states` and
    /// an estimate of the bytes the search holds (used where RSS cannot be read).
    pub(crate) fn check(&mut self, states: u64, estimate: impl FnOnce() -> u64) -> Option<LimitKind> {
        self.calls += 1;
        if let Some(c) = &self.limits.cancel {
            if c.load(Ordering::Relaxed) {
                return Some(LimitKind::Cancelled);
            }
        }
        if self.limits.max_states.is_some_and(|m| states >= m) {
            return Some(LimitKind::States);
        }
        let time_up = match &self.signals {
            Some(s) => s.time_up.load(Ordering::Relaxed),
            None => self.limits.max_time.is_some_and(|t| self.start.elapsed() >= t),
        };
        let memory_over = match &self.signals {
            Some(s) if self.rss => s.memory_over.load(Ordering::Relaxed),
            _ if self.calls % 64 == 1 => {
                let bytes = self.sample_memory(estimate);
                self.limits.max_memory_mb.is_some_and(|m| bytes >= m.saturating_mul(1 << 20))
            }
            _ => false,
        };
        if time_up {
            Some(LimitKind::Time)
        } else if memory_over {
            Some(LimitKind::Memory)
        } else {
            None
        }
    }
}

impl Drop for Budget {
    fn drop(&mut self) {
        if let Some(s) = &self.signals {
            s.stop.store(true, Ordering::Relaxed);
        }
    }
}

/// The watchdog: raises `time_up` at the deadline and `memory_over` once resident memory
/// reaches `max_bytes`, and records the peak, until the budget is dropped.
fn watch(s: &Signals, deadline: Option<Instant>, max_bytes: Option<u64>) {
    let mut last_memory: Option<Instant> = None;
    while !s.stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if deadline.is_some_and(|d| now >= d) {
            s.time_up.store(true, Ordering::Relaxed);
        }
        if last_memory.map_or(true, |m| now.duration_since(m) >= MEMORY_EVERY) {
            last_memory = Some(now);
            if let Some(bytes) = resident_bytes() {
                s.peak_bytes.fetch_max(bytes, Ordering::Relaxed);
                if max_bytes.is_some_and(|m| bytes >= m) {
                    s.memory_over.store(true, Ordering::Relaxed);
                }
            }
        }
        std::thread::sleep(TICK);
    }
}

/// A deadline for long loops that run before a search can check its budget (building a
/// relaxation, grounding): [`Clock::expired`] reads the clock every 256 calls.
pub(crate) struct Clock {
    deadline: Option<Instant>,
    ticks: u32,
}

impl Clock {
    /// A clock that expires at `deadline` (never without one).
    pub(crate) fn new(deadline: Option<Instant>) -> Clock {
        Clock { deadline, ticks: 0 }
    }

    /// Whether the deadline has passed (looked at every 256th call).
    pub(crate) fn expired(&mut self) -> bool {
        self.ticks = self.ticks.wrapping_add(1);
        self.deadline.is_some_and(|d| self.ticks % 256 == 0 && Instant::now() >= d)
    }

    /// Whether the deadline has passed, read at every call: for loops whose every turn is
    /// costly (compiling a rule's searches, splitting a rule), where 256 turns can take seconds.
    pub(crate) fn expired_now(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// The memory a search may take when none is given: four fifths of what the machine (or the
/// control group the process runs in) has, so that no search takes the machine down. `None`
/// where neither can be read.
pub fn default_memory_ceiling_mb() -> Option<u64> {
    let total_kb: u64 = std::fs::read_to_string("/proc/meminfo")
        .ok()?
        .lines()
        .find(|l| l.starts_with("MemTotal:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()?;
    let cgroup = std::fs::read_to_string("/sys/fs/cgroup/memory.max")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .map(|b| b / 1024);
    let kb = cgroup.map_or(total_kb, |c| c.min(total_kb));
    Some(kb / 1024 * 4 / 5)
}
