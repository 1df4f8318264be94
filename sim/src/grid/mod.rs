//! Grid commands over two or three axes (`walker atlas`, `walker basin`), split into shards.
//!
//! Each grid command cuts its grid into *work units* (an atlas: one line along its first axis; a
//! basin: one row of starts; `walker bifurcation`, which uses the same shards and headers, one
//! block of its diagram's values) and computes the units a [`shard::Shard`] owns, appending every
//! finished result to a points file so an interrupted run keeps its work. A sharded run's points
//! file starts with a [`header::Header`] (command kind, model and its hash, the whole spec, the
//! shard); `walker merge` checks the shard files against each other and the compiled model and
//! renders exactly what the unsharded run renders, through the same function.

pub mod atlas;
pub mod basin;
pub mod header;
pub mod shard;

use crate::model::Walker;
use header::GridError;

/// Most points an atlas or basin grid may have in all (the product of its axes' N): each point's
/// result is held in memory until the grid's files are written, and a grid of 10^5 points per
/// axis asked for 10^15 of them (an allocation of 960 GB that aborted the run).
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// The number of points of a grid over `axes` (the product of their N), or a usage error where
/// it is above [`MAX_GRID_POINTS`] (or overflows): checked where a grid is given on the command
/// line and again where one is read back from a spec (a shard header, a points file), whose
/// axes nothing else bounds.
pub fn checked_size(axes: &[atlas::Axis]) -> Result<usize, GridError> {
    if axes.is_empty() {
        return Err(GridError::Usage("a grid needs at least one axis".into()));
    }
    let total = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.grid.points));
    match total {
        Some(n) if n <= MAX_GRID_POINTS => Ok(n),
        _ => {
            let sizes: Vec<String> = axes.iter().map(|a| a.grid.points.to_string()).collect();
            Err(GridError::Usage(format!(
                "a grid of {} points is more than a run takes (at most {MAX_GRID_POINTS} in all, the product of the axes' N): use fewer points per axis",
                sizes.join(" x ")
            )))
        }
    }
}

/// The unit of `w`'s parameter `name` (`""` for no unit, or no such parameter).
pub fn param_unit(w: &dyn Walker, name: &str) -> &'static str {
    w.parameters()
        .iter()
        .find(|p| p.name == name)
        .map_or("", |p| p.unit)
}

/// Axis description: a parameter with its unit (`r [m]`), or a state component as named.
pub fn axis_label(w: &dyn Walker, name: &str) -> String {
    match param_unit(w, name) {
        "" => name.to_string(),
        unit => format!("{name} [{unit}]"),
    }
}

/// A grid value for a caption: rounded to 10 significant digits, so 0.44999999999999996 reads
/// 0.45 (the data files keep the exact value); very large or small values in exponent form
/// (1e308, not 309 digits).
pub fn short(v: f64) -> String {
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    crate::model::exact(r)
}

/// A grid spec read back (from a shard header) as its command would have built it: `min` to
/// `max` axes, no name twice, at most [`MAX_GRID_POINTS`] in all. The command line checks each
/// in its own words first; this keeps an edited header from indexing an axis it does not have.
pub fn check_axes(axes: &[atlas::Axis], min: usize, max: usize) -> Result<usize, GridError> {
    if axes.len() < min || axes.len() > max {
        return Err(GridError::Usage(format!(
            "the grid has {} {}; this kind of grid has {}",
            axes.len(),
            if axes.len() == 1 { "axis" } else { "axes" },
            if min == max {
                min.to_string()
            } else {
                format!("{min} to {max}")
            }
        )));
    }
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.name == a.name) {
            return Err(GridError::Usage(format!(
                "the grid varies `{}` on two axes",
                a.name
            )));
        }
    }
    checked_size(axes)
}
