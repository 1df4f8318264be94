//! The command line's progress bar: the library reports through [`walker_sim::progress::Progress`],
//! and this adapter draws it with indicatif on stderr (hidden when stderr is not a terminal or
//! with `--quiet`). The only use of indicatif in the crate.

use super::interrupt::{Keeping, Watch};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use walker_sim::progress::Progress;

/// An indicatif bar behind [`Progress`], and what an interrupt of its run reports
/// ([`Bar::keeping`]).
pub(crate) struct Bar(ProgressBar, Option<Watch>);

impl Bar {
    /// A bar counting grid points: `stage [=====>    ] 12/40 points (3s)`.
    pub(crate) fn points(quiet: bool) -> Self {
        Self::with_template(quiet, "{msg} [{bar:30}] {pos}/{len} points ({elapsed})")
    }

    /// A bar of a run that knows its fraction done, in thousandths (a percentage would show
    /// 100 at 0.999): `stage [=====>    ] 420/1000 of the way (3s)`.
    pub(crate) fn fraction(quiet: bool) -> Self {
        Self::with_template(quiet, "{msg} [{bar:30}] {pos}/{len} of the way ({elapsed})")
    }

    /// A bar drawn with an indicatif `template` (the bar style's characters are `=> `).
    pub(crate) fn with_template(quiet: bool, template: &str) -> Self {
        let target = if quiet || !std::io::stderr().is_terminal() {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let pb = ProgressBar::with_draw_target(Some(0), target);
        if let Ok(style) = ProgressStyle::with_template(template) {
            pb.set_style(style.progress_chars("=> "));
        }
        Self(pb, None)
    }

    /// This bar's run keeps what `keeping` says: while the bar lives, Ctrl-C or SIGTERM prints
    /// where the run was and how much it kept where, and ends it ([`super::interrupt`]).
    pub(crate) fn keeping(mut self, keeping: Keeping<'_>) -> Self {
        self.1 = Some(Watch::new(&self.0, keeping));
        self
    }
}

impl Progress for Bar {
    fn start(&self, what: &str, total: u64) {
        self.0.reset();
        self.0.set_message(what.to_string());
        self.0.set_length(total);
    }

    fn advance(&self, n: u64) {
        self.0.inc(n);
    }

    fn at(&self, what: &str, done: u64, total: u64) {
        // A new stage starts its clock; its size and position are set before its name, so the
        // bar is never drawn with the new name and the old (or no) size.
        if self.0.message() != what {
            self.0.reset();
        }
        self.0.set_length(total);
        self.0.set_position(done);
        self.0.set_message(what.to_string());
    }

    fn kept(&self, n: u64) {
        if let Some(w) = &self.1 {
            w.kept(n);
        }
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }
}
