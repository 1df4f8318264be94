//! What an interrupted long run says as it ends: Ctrl-C (SIGINT) or a cluster's `scancel` and
//! time limit (SIGTERM) during an atlas, basin, sweep, batch or bifurcation prints where the run
//! was and how much of its work is kept where, then ends by the signal (the shell reports 130 or
//! 143, a script running it stops as for any program ended by Ctrl-C).
//!
//! ```text
//! walker: interrupted (SIGINT) in atlas at 3121/72000 points. Kept in
//! out/crossed_frames_atlas_r_eta_phi.points.jsonl: 3119 points finished in this run (besides
//! any it read back); the same command again continues from them.
//! ```
//!
//! The runs keep their work whether or not this prints: each finished result is appended to its
//! points file as it finishes (the count comes from [`Progress::kept`]), and a line cut short by
//! the end of the process is recomputed. This only says so.
//!
//! How: [`install`] (from `main`, Unix only) sets a handler for both signals (unless the process
//! was started with the signal ignored, as a shell's background job is) that writes the signal's
//! number into a pipe, the one thing a handler may safely do here; a thread blocked on the
//! pipe's other end reads it, restores the signal's default action, prints the report of the run
//! going on (a long run's progress bar registers one with [`Watch`] for as long as it lives),
//! and raises the signal again. With no run going on nothing is printed, so a command that keeps
//! nothing ends as it always did. A second Ctrl-C while the report is printed ends the process
//! at once. Written here with libc (already in the build, through indicatif): std has no signal
//! API, and the crates that wrap one would be a dependency for these few calls.
//!
//! [`Progress::kept`]: walker_sim::progress::Progress::kept

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// What a long run keeps, for the report of its interruption.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Keeping<'a> {
    /// The points file (`None`: the run keeps nothing, and the report says how to keep it).
    pub file: Option<&'a Path>,
    /// A result in the file, singular and plural ("point", "points").
    pub record: (&'static str, &'static str),
    /// What the bar's position counts ("points"), or `None` for a share of the step budget
    /// (shown in percent).
    pub position: Option<&'static str>,
    /// What the run computes again when it is run again (empty: nothing).
    pub recomputed: &'static str,
}

impl<'a> Keeping<'a> {
    /// A run of grid points, every one kept in `file`.
    pub(crate) fn points(file: Option<&'a Path>) -> Self {
        Self {
            file,
            record: ("point", "points"),
            position: Some("points"),
            recomputed: "",
        }
    }
}

/// A run's report: its progress bar (stage, position, length), what it keeps and how many of
/// its results it has kept.
struct Report {
    bar: indicatif::ProgressBar,
    file: Option<PathBuf>,
    record: (&'static str, &'static str),
    position: Option<&'static str>,
    recomputed: &'static str,
    kept: Arc<AtomicU64>,
}

/// The run going on, if it keeps a report.
static RUN: Mutex<Option<Report>> = Mutex::new(None);

/// A long run's registration: while it lives, an interrupt prints its report (see the module
/// doc); dropped, an interrupt ends the process without one.
pub(crate) struct Watch {
    kept: Arc<AtomicU64>,
}

impl Watch {
    /// Registers the run of `bar`, which keeps what `keeping` says.
    pub(crate) fn new(bar: &indicatif::ProgressBar, keeping: Keeping<'_>) -> Self {
        let kept = Arc::new(AtomicU64::new(0));
        let report = Report {
            bar: bar.clone(),
            file: keeping.file.map(Path::to_path_buf),
            record: keeping.record,
            position: keeping.position,
            recomputed: keeping.recomputed,
            kept: Arc::clone(&kept),
        };
        if let Ok(mut run) = RUN.lock() {
            *run = Some(report);
        }
        Watch { kept }
    }

    /// `n` more results of the run are in its points file.
    pub(crate) fn kept(&self, n: u64) {
        self.kept.fetch_add(n, Ordering::Relaxed);
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        if let Ok(mut run) = RUN.lock() {
            *run = None;
        }
    }
}

/// The report's text for signal `name` (without a final newline).
fn message(r: &Report, name: &str) -> String {
    let (stage, pos) = (r.bar.message(), r.bar.position());
    let at = match (r.bar.length(), r.position) {
        (Some(len), None) if len > 0 => format!(
            " in {stage} at {:.0}% of the step budget",
            100.0 * pos as f64 / len as f64
        ),
        (Some(len), Some(what)) if len > 0 => format!(" in {stage} at {pos}/{len} {what}"),
        _ => String::new(),
    };
    let n = r.kept.load(Ordering::Relaxed);
    let (one, many) = r.record;
    let kept = match &r.file {
        Some(p) if n > 0 => format!(
            "Kept in {}: {n} {} finished in this run (besides any it read back); the same \
             command again continues from them.",
            p.display(),
            if n == 1 { one } else { many }
        ),
        Some(p) => format!(
            "No {one} finished in this run yet; {} keeps what earlier runs of it finished, if \
             any.",
            p.display()
        ),
        None => format!(
            "Nothing was kept: with --out DIR each of the {many} is kept as it finishes, and \
             the same command with it again continues from them."
        ),
    };
    let again = if r.recomputed.is_empty() || r.file.is_none() {
        String::new()
    } else {
        format!(" {}", r.recomputed)
    };
    format!("walker: interrupted ({name}){at}. {kept}{again}")
}

#[cfg(unix)]
mod unix {
    use super::{message, RUN};
    use std::io::Write;
    use std::sync::atomic::{AtomicI32, Ordering};

    /// The pipe's write end, for the handler (-1: not installed).
    static PIPE_WRITE: AtomicI32 = AtomicI32::new(-1);

    const SIGNALS: [(libc::c_int, &str); 2] =
        [(libc::SIGINT, "SIGINT"), (libc::SIGTERM, "SIGTERM")];

    /// The handler: the signal's number into the pipe. write(2) is async-signal-safe; the pipe
    /// does not block (a full pipe already holds a signal to report), and on Linux errno is kept
    /// for the code the signal interrupted.
    extern "C" fn on_signal(sig: libc::c_int) {
        let fd = PIPE_WRITE.load(Ordering::Relaxed);
        let byte = sig as u8;
        #[cfg(target_os = "linux")]
        // SAFETY: errno is this thread's; read before and restored after the write.
        let errno = unsafe { *libc::__errno_location() };
        // SAFETY: a one-byte write from a live local into a file descriptor.
        unsafe {
            libc::write(fd, (&byte as *const u8).cast(), 1);
        }
        #[cfg(target_os = "linux")]
        // SAFETY: as above.
        unsafe {
            *libc::__errno_location() = errno;
        }
    }

    /// The signal's action set to `action` (a handler or `SIG_DFL`).
    fn set_action(sig: libc::c_int, action: libc::sighandler_t) {
        // SAFETY: sigaction(2) with a zeroed structure of the right type; the new action is the
        // default or `on_signal`, which only writes to a pipe.
        unsafe {
            let mut new: libc::sigaction = std::mem::zeroed();
            new.sa_sigaction = action;
            new.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut new.sa_mask);
            libc::sigaction(sig, &new, std::ptr::null_mut());
        }
    }

    /// Whether the signal is ignored now (as the process was started, before [`install`]).
    fn ignored(sig: libc::c_int) -> bool {
        // SAFETY: sigaction(2) reading the current action into a zeroed structure.
        unsafe {
            let mut old: libc::sigaction = std::mem::zeroed();
            libc::sigaction(sig, std::ptr::null(), &mut old) == 0
                && old.sa_sigaction == libc::SIG_IGN
        }
    }

    /// Every watched signal back to its default action (an ignored one stays ignored).
    fn defaults() {
        for (sig, _) in SIGNALS {
            if !ignored(sig) {
                set_action(sig, libc::SIG_DFL);
            }
        }
    }

    pub(super) fn install() {
        let mut fds = [0 as libc::c_int; 2];
        // SAFETY: pipe(2) into a two-element array, then fcntl(2) flags on its two ends: both
        // closed on exec (a child process has no use for them), the write end non-blocking.
        let ok = unsafe {
            libc::pipe(fds.as_mut_ptr()) == 0
                && libc::fcntl(fds[0], libc::F_SETFD, libc::FD_CLOEXEC) == 0
                && libc::fcntl(fds[1], libc::F_SETFD, libc::FD_CLOEXEC) == 0
                && libc::fcntl(fds[1], libc::F_SETFL, libc::O_NONBLOCK) == 0
        };
        if !ok {
            return; // no report, the signals' default actions
        }
        let [read_fd, write_fd] = fds;
        PIPE_WRITE.store(write_fd, Ordering::Relaxed);
        if std::thread::Builder::new()
            .name("interrupt".into())
            .spawn(move || watch(read_fd))
            .is_err()
        {
            return;
        }
        let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        for (sig, _) in SIGNALS {
            // A signal the process was started ignoring (a non-interactive shell's background
            // job ignores Ctrl-C) stays ignored.
            if !ignored(sig) {
                set_action(sig, handler);
            }
        }
    }

    /// The watching thread: the first signal read from the pipe is reported (when a run keeps a
    /// report) and raised again with its default action, which ends the process.
    fn watch(fd: libc::c_int) {
        let sig = loop {
            let mut byte = 0u8;
            // SAFETY: a one-byte read into a live local.
            let n = unsafe { libc::read(fd, (&mut byte as *mut u8).cast(), 1) };
            if n == 1 {
                break libc::c_int::from(byte);
            }
            if n < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted {
                continue;
            }
            // The pipe failed: no more reports, the signals act as by default.
            defaults();
            return;
        };
        // A second signal from here on ends the process at once.
        defaults();
        let name = SIGNALS
            .iter()
            .find(|(s, _)| *s == sig)
            .map_or("signal", |(_, n)| n);
        let report = RUN
            .lock()
            .ok()
            .and_then(|run| run.as_ref().map(|r| (r.bar.clone(), message(r, name))));
        if let Some((bar, text)) = report {
            bar.finish_and_clear();
            // (stderr may be a closed pipe: the signal ends the process all the same.)
            let _ = writeln!(std::io::stderr(), "{text}");
        }
        // SAFETY: raising the signal again, now with its default action: the process ends as
        // by the signal. (Should it return, the exit code says which signal it was.)
        unsafe {
            libc::raise(sig);
        }
        std::process::exit(128 + sig);
    }
}

/// Reports interrupts of long runs from here on (see the module doc); once, from `main`. Does
/// nothing where signals are not Unix's.
pub(crate) fn install() {
    #[cfg(unix)]
    unix::install();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(file: Option<&Path>, kept: u64) -> Report {
        let bar = indicatif::ProgressBar::hidden();
        bar.set_length(40);
        bar.set_position(12);
        bar.set_message("atlas");
        Report {
            bar,
            file: file.map(Path::to_path_buf),
            record: ("point", "points"),
            position: Some("points"),
            recomputed: "",
            kept: Arc::new(AtomicU64::new(kept)),
        }
    }

    #[test]
    fn the_report_says_where_the_run_was_and_what_is_kept() {
        let file = Path::new("out/x.points.jsonl");
        let text = message(&report(Some(file), 11), "SIGINT");
        assert_eq!(
            text,
            "walker: interrupted (SIGINT) in atlas at 12/40 points. Kept in out/x.points.jsonl: \
             11 points finished in this run (besides any it read back); the same command again \
             continues from them."
        );
        assert!(message(&report(Some(file), 1), "SIGINT").contains(": 1 point finished"));
        let none_yet = message(&report(Some(file), 0), "SIGTERM");
        assert!(
            none_yet.contains(
                "No point finished in this run yet; out/x.points.jsonl keeps what earlier runs \
                 of it finished, if any."
            ),
            "{none_yet}"
        );
        let nothing = message(&report(None, 0), "SIGTERM");
        assert!(
            nothing.ends_with(
                "Nothing was kept: with --out DIR each of the points is kept as it finishes, and \
                 the same command with it again continues from them."
            ),
            "{nothing}"
        );
    }

    #[test]
    fn a_batch_report_gives_the_step_budget_in_percent_and_counts_starts() {
        let r = Report {
            record: ("start", "starts"),
            position: None,
            recomputed: "",
            ..report(Some(Path::new("b.jsonl")), 23)
        };
        r.bar.set_message("batch");
        let text = message(&r, "SIGINT");
        assert!(
            text.starts_with("walker: interrupted (SIGINT) in batch at 30% of the step budget. Kept in b.jsonl: 23 starts finished"),
            "{text}"
        );
        let r = Report {
            recomputed: "Its branches are computed again.",
            ..report(Some(Path::new("b.jsonl")), 2)
        };
        assert!(message(&r, "SIGINT").ends_with("from them. Its branches are computed again."));
        // Without a points file nothing is computed again: nothing was kept.
        let r = Report {
            recomputed: "Its branches are computed again.",
            ..report(None, 0)
        };
        assert!(message(&r, "SIGINT").ends_with("continues from them."));
    }
}
