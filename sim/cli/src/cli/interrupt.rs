//! What an interrupted long run says as it ends: Ctrl-C (SIGINT) or a cluster's `scancel` and
//! time limit (SIGTERM) during an atlas, basin, sweep, batch or bifurcation prints where the run
//! was and where its finished work is kept, then exits with 128 + the signal's number (130,
//! 143), as the shell reports a process ended by the signal.
//!
//! ```text
//! walker: interrupted (SIGINT) in atlas at 12/40 points. The finished ones are kept in
//! out/crossed_frames_atlas_r_eta.points.jsonl (12 lines): the same command again continues from them.
//! ```
//!
//! The runs keep their work whether or not this prints: each finished point is appended to its
//! points file as it finishes, and a line cut short by the end of the process is recomputed.
//! This only says so.
//!
//! How: [`install`] (from `main`, Unix only) sets a handler for both signals that writes the
//! signal's number into a pipe, the one thing a handler may safely do here; a thread blocked on
//! the pipe's other end reads it and prints the report of the run that is going on (a long run's
//! progress bar registers one with [`Watch`] for as long as it lives). With no run going on, the
//! signal's default action is restored and the signal raised again, so a command that keeps
//! nothing ends as it always did. A second Ctrl-C while the report is printed ends the process at
//! once. Written here with libc (already in the build, through indicatif): std has no signal
//! API, and the crates that wrap one would be a dependency for these few calls.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A run's report: its progress bar (stage, position, length) and its points file.
struct Report {
    bar: indicatif::ProgressBar,
    /// What the bar's position counts ("points", "of the step budget").
    counts: &'static str,
    kept: Option<PathBuf>,
}

/// The run going on, if it keeps a report.
static RUN: Mutex<Option<Report>> = Mutex::new(None);

/// A long run's registration: while it lives, an interrupt prints its report (see the module
/// doc); dropped, the signals have their default action again.
pub(crate) struct Watch(());

impl Watch {
    /// Registers the run of `bar` (whose position counts `counts`) with its points file `kept`
    /// (`None`: the run keeps nothing, and the report says how to keep it).
    pub(crate) fn new(
        bar: &indicatif::ProgressBar,
        counts: &'static str,
        kept: Option<&Path>,
    ) -> Self {
        let report = Report {
            bar: bar.clone(),
            counts,
            kept: kept.map(Path::to_path_buf),
        };
        if let Ok(mut run) = RUN.lock() {
            *run = Some(report);
        }
        Watch(())
    }
}

impl Drop for Watch {
    fn drop(&mut self) {
        if let Ok(mut run) = RUN.lock() {
            *run = None;
        }
    }
}

/// Newlines in the file at `path`, read in blocks (a points file may be large); 0 if it cannot
/// be read.
fn count_lines(path: &Path) -> usize {
    use std::io::Read;
    let Ok(mut f) = std::fs::File::open(path) else {
        return 0;
    };
    let (mut buf, mut n) = (vec![0u8; 1 << 16], 0);
    loop {
        match f.read(&mut buf) {
            Ok(0) => return n,
            Ok(k) => n += buf[..k].iter().filter(|&&c| c == b'\n').count(),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(_) => return n,
        }
    }
}

/// The report's text for signal `name` (without a final newline).
fn message(r: &Report, name: &str) -> String {
    let (stage, pos) = (r.bar.message(), r.bar.position());
    let at = match r.bar.length() {
        Some(len) if len > 0 => format!(" in {stage} at {pos}/{len} {}", r.counts),
        _ => String::new(),
    };
    let kept = match &r.kept {
        Some(p) => {
            let lines = count_lines(p);
            format!(
                "The finished ones are kept in {} (at least {lines} line{}): the same command again \
                 continues from them.",
                p.display(),
                if lines == 1 { "" } else { "s" }
            )
        }
        None => "Nothing was kept: with --out DIR each finished one is kept as it finishes, and \
                 the same command again continues from them."
            .to_string(),
    };
    format!("walker: interrupted ({name}){at}. {kept}")
}

#[cfg(unix)]
mod unix {
    use super::{message, RUN};
    use std::sync::atomic::{AtomicI32, Ordering};

    /// The pipe's write end, for the handler (-1: not installed).
    static PIPE_WRITE: AtomicI32 = AtomicI32::new(-1);

    /// The handler: the signal's number into the pipe (write(2) is async-signal-safe).
    extern "C" fn on_signal(sig: libc::c_int) {
        let fd = PIPE_WRITE.load(Ordering::Relaxed);
        let byte = sig as u8;
        // SAFETY: a one-byte write from a live local into a file descriptor; its result does
        // not matter (a full pipe already holds a signal to report).
        unsafe {
            libc::write(fd, (&byte as *const u8).cast(), 1);
        }
    }

    const SIGNALS: [(libc::c_int, &str); 2] =
        [(libc::SIGINT, "SIGINT"), (libc::SIGTERM, "SIGTERM")];

    pub(super) fn install() {
        let mut fds = [0 as libc::c_int; 2];
        // SAFETY: pipe(2) into a two-element array.
        if unsafe { libc::pipe(fds.as_mut_ptr()) } != 0 {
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
        for (sig, _) in SIGNALS {
            // SAFETY: signal(2) with a handler that only writes to a pipe.
            unsafe {
                libc::signal(
                    sig,
                    on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t,
                );
            }
        }
    }

    /// The watching thread: each signal read from the pipe is reported, or acted on as by default.
    fn watch(fd: libc::c_int) {
        loop {
            let mut byte = 0u8;
            // SAFETY: a one-byte read into a live local.
            let n = unsafe { libc::read(fd, (&mut byte as *mut u8).cast(), 1) };
            if n != 1 {
                if n < 0
                    && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted
                {
                    continue;
                }
                return;
            }
            let sig = libc::c_int::from(byte);
            let name = SIGNALS
                .iter()
                .find(|(s, _)| *s == sig)
                .map_or("signal", |(_, n)| n);
            // A second signal from here on ends the process at once.
            for (s, _) in SIGNALS {
                // SAFETY: restoring a signal's default action.
                unsafe {
                    libc::signal(s, libc::SIG_DFL);
                }
            }
            let report = RUN
                .lock()
                .ok()
                .and_then(|run| run.as_ref().map(|r| (r.bar.clone(), message(r, name))));
            match report {
                Some((bar, text)) => {
                    bar.abandon();
                    eprintln!("{text}");
                    std::process::exit(128 + sig);
                }
                None => {
                    // SAFETY: raising the signal again, now with its default action.
                    unsafe {
                        libc::raise(sig);
                    }
                }
            }
        }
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

    #[test]
    fn the_report_says_where_the_run_was_and_what_is_kept() {
        let bar = indicatif::ProgressBar::hidden();
        bar.set_length(40);
        bar.set_position(12);
        bar.set_message("atlas");
        let dir = std::env::temp_dir().join(format!("walker-interrupt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("x.points.jsonl");
        std::fs::write(&file, "{}\n{}\n{\"cut").unwrap();
        let r = Report {
            bar: bar.clone(),
            counts: "points",
            kept: Some(file.clone()),
        };
        let text = message(&r, "SIGINT");
        assert!(
            text.starts_with("walker: interrupted (SIGINT) in atlas at 12/40 points. "),
            "{text}"
        );
        assert!(
            text.contains(&format!("kept in {} (at least 2 lines)", file.display())),
            "{text}"
        );
        let r = Report { kept: None, ..r };
        assert!(message(&r, "SIGTERM").contains("Nothing was kept: with --out DIR"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
