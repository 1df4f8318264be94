//! A batch that keeps its finished starts: each start's result is appended to a points file as
//! it finishes, so a run that is interrupted (a kill, a cluster job's time limit) and started
//! again walks only the starts it had not finished.
//!
//! A record is found again by the run's key (the model and its file's hash, the step budget,
//! every parameter's value, the integrator's settings) and the start's row index, and reused
//! only if it holds the same start bit for bit and is a result this run could have given: a
//! known outcome kind, `walking` exactly when every step was taken, a final state of the
//! model's size with finite values. Anything else (a line edited by hand, a row of the starts
//! file changed since) is walked again.

use super::{walk, StartResult};
use crate::hybrid::{Options, Outcome};
use crate::model::{State, Walker};
use crate::progress::Progress;
use crate::sweep::{PointsFile, Record, SweepError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One finished start as a points file keeps it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StartRecord {
    /// The run it belongs to ([`key`]).
    pub key: String,
    /// The start's index in the batch (its row among the starts file's rows, from 0).
    pub index: usize,
    /// The start, as the bits of each component (so a changed start is never matched).
    pub start: Vec<u64>,
    /// [`Outcome::kind`] of how the walk ended (`walking`: every step taken).
    pub outcome: String,
    /// The outcome as text ([`Outcome`]'s `Display`).
    pub detail: String,
    /// Steps completed (heel strikes).
    pub steps: usize,
    /// The last post-impact state, in the model's state order.
    pub last: Vec<f64>,
}

/// A record is found again by its run's key, the start itself and its row: two starts files of
/// one name (in two folders) share a points file, and keyed by the row alone each run found the
/// other's record for every row and walked all its starts again.
impl Record for StartRecord {
    fn record_key(&self) -> (String, usize) {
        (lookup_key(&self.key, &self.start), self.index)
    }
}

/// The key a record of start `bits` (its components' bits) in run `key` is found by.
fn lookup_key(key: &str, bits: &[u64]) -> String {
    let mut k = String::with_capacity(key.len() + 17 * bits.len());
    k.push_str(key);
    for b in bits {
        k.push_str(&format!("|{b:016x}"));
    }
    k
}

impl StartRecord {
    /// The record of start `index` (`start`) of run `key` that ended as `r`.
    pub fn new(key: &str, index: usize, start: &State, r: &StartResult) -> Self {
        StartRecord {
            key: key.to_string(),
            index,
            start: start.iter().map(|v| v.to_bits()).collect(),
            outcome: r.outcome.kind().to_string(),
            detail: r.outcome.to_string(),
            steps: r.steps,
            last: r.last.to_vec(),
        }
    }

    /// Whether this record is start `start` of a run of at most `steps` steps and a result
    /// such a run gives (see the module doc).
    fn fits(&self, start: &State, steps: usize) -> bool {
        let walking = self.outcome == Outcome::Walking.kind();
        self.start.len() == start.len()
            && self
                .start
                .iter()
                .zip(start.iter())
                .all(|(b, v)| *b == v.to_bits())
            && Outcome::KINDS.contains(&self.outcome.as_str())
            && walking == (self.steps == steps)
            && self.steps <= steps
            && self.last.len() == start.len()
            && self.last.iter().all(|v| v.is_finite())
    }
}

/// The key of a batch run of `w` (with its parameters as set) for up to `steps` steps with
/// `opts`: what a start's result depends on. Left out: [`Options::record_every`], since a batch
/// records no trajectory.
pub fn key(w: &dyn Walker, steps: usize, opts: &Options) -> String {
    let params: Vec<String> = w
        .parameters()
        .iter()
        .map(|p| format!("{}={:e}", p.name, w.get(p.name).unwrap_or(f64::NAN)))
        .collect();
    format!(
        "{}#{:016x}|batch|steps={steps}|{}|rtol={:e},atol={:e},method={:?},ground={},t_max={:e},budget={},h_max={:e}",
        w.name(),
        w.model_hash(),
        params.join(","),
        opts.rtol,
        opts.atol,
        opts.method,
        if opts.unilateral { "unilateral" } else { "bilateral" },
        opts.max_step_time,
        opts.max_integrator_steps,
        opts.h_max
    )
}

/// What [`run`] returns: every start's record in the order of the starts, and which were
/// walked now (the others were read back).
#[derive(Clone, Debug)]
pub struct KeptRun {
    /// One record per start, in the order of the starts.
    pub records: Vec<StartRecord>,
    /// Per start, whether it was walked in this run (not read back).
    pub walked: Vec<bool>,
}

impl KeptRun {
    /// Starts walked in this run.
    pub fn computed(&self) -> usize {
        self.walked.iter().filter(|w| **w).count()
    }
}

/// [`super::run`] that reuses the records of `store` that fit and appends each start it walks
/// to it as the start finishes; without a store it keeps nothing and walks every start.
/// `progress` counts the step budget as [`super::run`] does (a reused start counts whole).
pub fn run(
    w: &dyn Walker,
    starts: &[State],
    steps: usize,
    opts: &Options,
    store: Option<&PointsFile<StartRecord>>,
    progress: &dyn Progress,
) -> Result<KeptRun, SweepError> {
    let key = key(w, steps, opts);
    let bits = |x: &State| -> Vec<u64> { x.iter().map(|v| v.to_bits()).collect() };
    progress.start("batch", (steps as u64).saturating_mul(starts.len() as u64));
    let records: Result<Vec<(StartRecord, bool)>, SweepError> = starts
        .par_iter()
        .enumerate()
        .map(|(i, x0)| {
            let kept = store
                .and_then(|s| s.lookup(&lookup_key(&key, &bits(x0)), i))
                .filter(|r| r.fits(x0, steps));
            if let Some(r) = kept {
                progress.advance(steps as u64);
                return Ok((r.clone(), false));
            }
            let r = walk(w, x0, steps, opts, &mut || progress.advance(1));
            progress.advance((steps - r.steps) as u64);
            let rec = StartRecord::new(&key, i, x0, &r);
            if let Some(s) = store {
                s.append(&rec)?;
                progress.kept(1);
            }
            Ok((rec, true))
        })
        .collect();
    progress.finish();
    let (records, walked): (Vec<StartRecord>, Vec<bool>) = records?.into_iter().unzip();
    Ok(KeptRun { records, walked })
}
