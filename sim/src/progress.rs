//! Progress of the library's long runs, reported to whoever runs them.
//!
//! The library has no user interface: a sweep ([`crate::sweep::run_curves`]), the grid
//! commands' runs ([`crate::grid::basin::run`], an atlas through the sweep), a batch of starts
//! ([`crate::batch::run`]) and a bifurcation diagram ([`crate::analysis::bifurcation::run`])
//! report what they have done through [`Progress`], from any of rayon's threads. The `walker`
//! command (walker-cli, sim/cli) plugs an indicatif bar in (its one adapter, `cli/progress.rs`);
//! tests and benchmarks pass [`NoProgress`]. No module of this crate uses indicatif (a test greps
//! for it).

/// Where a long run is. Every method has a do-nothing default, so an observer implements only
/// what it shows.
pub trait Progress: Sync {
    /// A stage `what` of `total` units (grid points, steps) begins, at 0 done.
    fn start(&self, what: &str, total: u64) {
        let _ = (what, total);
    }

    /// `n` more units of the current stage are done.
    fn advance(&self, n: u64) {
        let _ = n;
    }

    /// A run that counts its own position is at `done` of `total` in stage `what` (a stage of
    /// this name and size need not have been started). The default restarts the stage there.
    fn at(&self, what: &str, done: u64, total: u64) {
        self.start(what, total);
        self.advance(done);
    }

    /// `n` more results computed by this run are in its points file (appended as they
    /// finished), so an interrupted run can say how much of its work it kept.
    fn kept(&self, n: u64) {
        let _ = n;
    }

    /// The run is over (a display can go).
    fn finish(&self) {}
}

/// Reports to no one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoProgress;

impl Progress for NoProgress {}
