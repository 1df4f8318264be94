//! `--rtol R --atol A [--unilateral | --bilateral]`: the integrator tolerances and whether the
//! ground can only push, one declaration flattened into every command that simulates (simulate,
//! cycle, sweep, batch, atlas, basin, bifurcation).
//!
//! The tolerances default to [`Options::default`]'s; the ground contact is the model file's
//! (`[ground] contact`, unilateral unless declared bilateral), and `--unilateral` or
//! `--bilateral` overrides it.
//! A value is checked when the command line is parsed: a tolerance must be a finite number in
//! (0, 1e-2] (looser, a step's local error is a percent of the state or a hundredth of a rad or
//! m: `--rtol 0.5` found the compass gait's cycle 1 % off and printed it to twelve digits, and
//! `--rtol 0.9 --atol 0.9` found no walking start), and rtol at least f64's relative precision,
//! so `--rtol 0`, `--rtol -1`, `--rtol 0.1`, `--rtol 1e-20` or `--atol nan` is a usage error,
//! never a run.

use walker_sim::hybrid::Options;
use walker_sim::model::Walker;

/// A tolerance read from the command line; shown in help as `1e-10`, not `0.0000000001`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance(pub f64);

impl std::fmt::Display for Tolerance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:e}", self.0)
    }
}

/// The loosest tolerance a run takes (relative, and absolute in the state's units).
pub const LOOSEST: f64 = 1e-2;

/// A finite number in (`floor`, [`LOOSEST`]] (`floor` included when above 0).
fn parse(s: &str, floor: f64, why: &str) -> Result<Tolerance, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{s}` is not a finite number"));
    }
    if v <= 0.0 {
        return Err(format!("a tolerance must be above 0 (e.g. 1e-8), not {s}"));
    }
    if v < floor {
        return Err(format!("{s} is {why}"));
    }
    if v > LOOSEST {
        return Err(format!(
            "a tolerance must be at most {LOOSEST:e} (e.g. 1e-6 for a quick run, 1e-10 is the default), not {s}: looser, each step's error is a percent of the state, and no printed number of the gait would mean anything"
        ));
    }
    Ok(Tolerance(v))
}

/// `--rtol`: in [f64::EPSILON, 1e-2]; a relative error below f64's own spacing cannot be asked for.
fn parse_rtol(s: &str) -> Result<Tolerance, String> {
    parse(
        s,
        f64::EPSILON,
        "below f64's relative precision (2.2e-16): no integrator can meet it",
    )
}

/// `--atol`: in (0, 1e-2].
fn parse_atol(s: &str) -> Result<Tolerance, String> {
    parse(s, 0.0, "")
}

/// The integrator tolerances of a command.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ToleranceArgs {
    /// Relative integrator tolerance: each step's local error is kept below atol + rtol * |x_i|.
    #[arg(long, value_name = "R", value_parser = parse_rtol, default_value_t = Tolerance(Options::default().rtol), allow_hyphen_values = true)]
    pub rtol: Tolerance,
    /// Absolute integrator tolerance, in each state component's unit (rad or m for a coordinate,
    /// rad/s or m/s for a velocity).
    #[arg(long, value_name = "A", value_parser = parse_atol, default_value_t = Tolerance(Options::default().atol), allow_hyphen_values = true)]
    pub atol: Tolerance,
    /// The ground can only push: a stance contact (or a loaded telescopic spoke's tip) whose
    /// normal force falls through 0 ends the step (`ground_pulls`: it lifts off, and the model has
    /// no phase to go on in). This is the default unless the model file declares `[ground]
    /// contact = "bilateral"` (crossed_frames does, as the paper pins the stance tip).
    #[arg(long, conflicts_with = "bilateral")]
    pub unilateral: bool,
    /// The stance contact holds whatever its normal force (the ground may pull), whatever the
    /// model file declares.
    #[arg(long)]
    pub bilateral: bool,
}

impl ToleranceArgs {
    /// `base` with these tolerances and the ground contact of model `w`: its file's (`[ground]
    /// contact`) unless `--unilateral` or `--bilateral` says otherwise.
    pub fn apply(&self, base: Options, w: &dyn Walker) -> Options {
        Options {
            rtol: self.rtol.0,
            atol: self.atol.0,
            unilateral: self.unilateral || (!self.bilateral && !w.bilateral_ground()),
            ..base
        }
    }

    /// [`Options::default`] with these tolerances and `w`'s ground contact.
    pub fn options(&self, w: &dyn Walker) -> Options {
        self.apply(Options::default(), w)
    }
}
