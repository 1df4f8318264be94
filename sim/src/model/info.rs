//! Hand-written types the generated modules share.

/// A model parameter as the model file declares it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamInfo {
    /// Name, as written in the model file.
    pub name: &'static str,
    /// Unit, as written in the model file (`kg`, `N m s/rad`).
    pub unit: &'static str,
    /// One-line description, as written in the model file.
    pub doc: &'static str,
    /// Default value in `unit`; NaN for a derived parameter.
    pub default: f64,
    /// Expression of a derived parameter (plain text), empty for a base one.
    pub derived: &'static str,
    /// The values the model file allows (its `range`), if it declares one.
    pub range: Option<ParamRange>,
}

/// A parameter's allowed values, in its unit: from `min` to `max`, each end in or out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamRange {
    /// Lower end [the parameter's unit]; `-inf` for none.
    pub min: f64,
    /// Whether `min` itself is in the range.
    pub min_inclusive: bool,
    /// Upper end [the parameter's unit]; `inf` for none.
    pub max: f64,
    /// Whether `max` itself is in the range.
    pub max_inclusive: bool,
    /// The range as the model file writes it, e.g. `[0, pi/2)`.
    pub text: &'static str,
}

impl ParamRange {
    /// Whether `x` lies in the range (never for NaN).
    pub fn contains(&self, x: f64) -> bool {
        let above = if self.min_inclusive {
            x >= self.min
        } else {
            x > self.min
        };
        let below = if self.max_inclusive {
            x <= self.max
        } else {
            x < self.max
        };
        above && below
    }
}

/// The magnitudes a parameter may have, 0 apart [its unit]: the generated equations multiply
/// up to about ten parameters together, which stays within double precision (1e-308 to 1e308)
/// from 1e-30 to 1e30. Beyond, products over- and underflowed into outcomes that read as
/// physics: the compass gait with both masses scaled to 5e-200 kg (its gait depends on their
/// ratio alone) reported a ground that would pull at the first heel strike, and at 1e155 kg an
/// impact map that is not finite. The model file's defaults are held to the same bound when
/// the model is derived.
pub const MAGNITUDES: (f64, f64) = (1e-30, 1e30);

/// Whether `value` is 0 or of a magnitude within [`MAGNITUDES`].
pub fn within_magnitudes(value: f64) -> bool {
    value == 0.0 || (MAGNITUDES.0..=MAGNITUDES.1).contains(&value.abs())
}

impl ParamInfo {
    /// `Ok` if the parameter may take `value`: a finite number within its range, and 0 or of a
    /// magnitude within [`MAGNITUDES`].
    pub fn check(&self, value: f64) -> Result<(), SetError> {
        let inside = value.is_finite() && self.range.is_none_or(|r| r.contains(value));
        if inside && !within_magnitudes(value) {
            return Err(SetError::OutOfScale {
                name: self.name.to_string(),
                value,
                unit: self.unit.to_string(),
            });
        }
        if inside {
            return Ok(());
        }
        Err(SetError::OutOfRange {
            name: self.name.to_string(),
            value,
            unit: self.unit.to_string(),
            range: self.range.map_or("finite", |r| r.text).to_string(),
        })
    }
}

/// Why a parameter could not be set.
#[non_exhaustive]
#[derive(Clone, Debug, PartialEq)]
pub enum SetError {
    /// No parameter of that name.
    Unknown(String),
    /// The parameter is derived from others and cannot be set directly.
    Derived(String),
    /// The derivation took the limit of this parameter (`limit = 0` in the model file), or of
    /// the parameter this derived one depends on: the equations hold at the limit only.
    InLimit {
        /// Name of the parameter asked for.
        name: String,
        /// The parameter whose limit was taken (`beta` for `beta` and for `m = beta*M`).
        limit: String,
    },
    /// The value is not finite or outside the parameter's range (in its unit).
    OutOfRange {
        /// Name of the parameter.
        name: String,
        /// The rejected value, in the parameter's unit.
        value: f64,
        /// The parameter's unit, as written in the model file.
        unit: String,
        /// The allowed range as the model file writes it (`finite` when it declares none).
        range: String,
    },
    /// The value makes a quantity that keeps a sign (a body's mass, an inertia, a damper's
    /// coefficient, a stiffness) break its rule: the model file's checks at the defaults, made
    /// again at the value set ([`Physical`]). The parameter keeps its value before.
    Unphysical {
        /// Name of the parameter.
        name: String,
        /// The rejected value, in the parameter's unit.
        value: f64,
        /// The parameter's unit, as written in the model file.
        unit: String,
        /// The quantity broken.
        quantity: Physical,
        /// The quantity's value at the rejected parameter value, in its unit.
        at: f64,
    },
    /// Values set together ([`super::Walker::set_all`]) make a quantity that keeps a sign break
    /// its rule, though each may be fine with the others at other values (a rest length `l - r`
    /// with both changed). The parameters keep their values before.
    UnphysicalTogether {
        /// The settings, in the order given: (name, value in the parameter's unit, unit).
        settings: Vec<(String, f64, String)>,
        /// The quantity broken.
        quantity: Physical,
        /// The quantity's value with all the settings, in its unit.
        at: f64,
    },
    /// A quantity that keeps a sign was already broken before the setting (a field of the
    /// generated `Params` written directly, not through `set`), and the setting does not mend
    /// it: the fault is not the setting's. The parameters keep their values before.
    AlreadyUnphysical {
        /// The parameters set, in the order given.
        names: Vec<String>,
        /// The quantity broken.
        quantity: Physical,
        /// The quantity's value before the setting, in its unit.
        was: f64,
    },
    /// The value is in its range but of a magnitude outside [`MAGNITUDES`].
    OutOfScale {
        /// Name of the parameter.
        name: String,
        /// The rejected value, in the parameter's unit.
        value: f64,
        /// The parameter's unit, as written in the model file.
        unit: String,
    },
}

impl SetError {
    /// The one parameter whose value was refused, where the error is about one (`None` for
    /// settings refused together and for a quantity broken before them).
    pub fn parameter(&self) -> Option<&str> {
        match self {
            SetError::Unknown(n) | SetError::Derived(n) => Some(n),
            SetError::InLimit { name, .. }
            | SetError::OutOfRange { name, .. }
            | SetError::Unphysical { name, .. }
            | SetError::OutOfScale { name, .. } => Some(name),
            SetError::UnphysicalTogether { .. } | SetError::AlreadyUnphysical { .. } => None,
        }
    }
}

impl std::fmt::Display for SetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetError::Unknown(n) => write!(f, "unknown parameter `{n}`"),
            SetError::Derived(n) => write!(
                f,
                "`{n}` is derived from other parameters; set those instead"
            ),
            SetError::InLimit { name, limit } if name == limit => write!(
                f,
                "`{name}` is taken to 0 in the derivation (`limit = 0` in the model file): the \
                 equations are their limit {name} -> 0, so it has no value to set"
            ),
            SetError::InLimit { name, limit } => write!(
                f,
                "`{name}` depends on `{limit}`, which is taken to 0 in the derivation (`limit = 0` \
                 in the model file): the equations are their limit {limit} -> 0, so `{name}` has \
                 no value to set"
            ),
            SetError::OutOfRange {
                name,
                value,
                unit,
                range,
            } => write!(
                f,
                "`{name}` = {} {unit} is outside its range {range} {unit} (the model file's `range`)",
                exact(*value)
            ),
            SetError::Unphysical {
                name,
                value,
                unit,
                quantity: q,
                at,
            } => write!(
                f,
                "`{name}` = {}{}{unit} gives {} the {} {} {}, which must be {} (checked at every \
                 value set, as at the model file's defaults)",
                exact(*value),
                if unit.is_empty() { "" } else { " " },
                q.owner,
                q.what,
                exact(*at),
                q.unit,
                q.need(*at)
            ),
            SetError::UnphysicalTogether {
                settings,
                quantity: q,
                at,
            } => {
                let given: Vec<String> = settings
                    .iter()
                    .map(|(n, v, u)| {
                        format!("`{n}` = {}{}{u}", exact(*v), if u.is_empty() { "" } else { " " })
                    })
                    .collect();
                write!(
                    f,
                    "{} together give {} the {} {} {}, which must be {} (the model file's rule, \
                     checked with all the values set)",
                    given.join(", "),
                    q.owner,
                    q.what,
                    exact(*at),
                    q.unit,
                    q.need(*at)
                )
            }
            SetError::AlreadyUnphysical {
                names,
                quantity: q,
                was,
            } => write!(
                f,
                "the {} of {} was already {} {} before {} was set, and must be {}: a field of \
                 the parameters was written directly rather than through `set`",
                q.what,
                q.owner,
                exact(*was),
                q.unit,
                names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                q.need(*was)
            ),
            SetError::OutOfScale { name, value, unit } => write!(
                f,
                "`{name}` = {} {unit} is outside the magnitudes the equations are computed at \
                 ({:e} to {:e} {unit}, or 0): products of such values over- or underflow in double \
                 precision; write the model in units that bring it within",
                exact(*value),
                MAGNITUDES.0,
                MAGNITUDES.1
            ),
        }
    }
}

/// A quantity of a model that keeps a sign: its owner, name, unit and whether it may be zero
/// (the generated `PHYSICAL`, from the model file's rules). Its test is that of
/// `walker_derive::model::physical::Rule`, which validation applies at the defaults; the
/// derivation does not depend on the runtime, so each crate has its few lines of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Physical {
    /// Whose it is: ``body `leg1` ``, ``damper `hip` ``.
    pub owner: &'static str,
    /// Its name: `mass`, `inertia`, `coefficient`, `stiffness`...
    pub what: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Zero allowed (else it must be positive).
    pub zero_ok: bool,
}

impl Physical {
    /// Whether `v` breaks its rule (a value that is not finite does).
    pub fn broken_by(&self, v: f64) -> bool {
        !v.is_finite() || if self.zero_ok { v < 0.0 } else { v <= 0.0 }
    }

    /// What its value must be: `positive`, `zero or positive`, `a finite number`.
    pub fn need(&self, v: f64) -> &'static str {
        match (v.is_finite(), self.zero_ok) {
            (false, _) => "a finite number",
            (true, true) => "zero or positive",
            (true, false) => "positive",
        }
    }
}

/// The first of `quantities` whose value in `after` (in the same order) breaks its rule, as the
/// error of the `settings` (name, value) that took the parameters from `before`'s values to
/// `after`'s; `None` where none does. The generated `set_all` (and `set`, one setting) calls it
/// once all the settings are in, so that the order of several does not matter. A quantity that
/// was broken before too is not blamed on the settings ([`SetError::AlreadyUnphysical`]); one
/// setting alone is [`SetError::Unphysical`], several [`SetError::UnphysicalTogether`]. Units
/// come from `params`.
pub fn unphysical(
    quantities: &[Physical],
    before: &[f64],
    after: &[f64],
    settings: &[(&str, f64)],
    params: &[ParamInfo],
) -> Option<SetError> {
    let broken = |k: usize| quantities[k].broken_by(after[k]);
    let was_broken = |k: usize| before.get(k).is_some_and(|&v| quantities[k].broken_by(v));
    let n = quantities.len().min(after.len());
    // A quantity the settings break is named before one that was broken already.
    let k = (0..n)
        .find(|&k| broken(k) && !was_broken(k))
        .or_else(|| (0..n).find(|&k| broken(k)))?;
    let (quantity, at) = (quantities[k], after[k]);
    let unit = |n: &str| {
        params
            .iter()
            .find(|i| i.name == n)
            .map_or("", |i| i.unit)
            .to_string()
    };
    if was_broken(k) {
        return Some(SetError::AlreadyUnphysical {
            names: settings.iter().map(|(n, _)| n.to_string()).collect(),
            quantity,
            was: before[k],
        });
    }
    Some(match settings {
        [(name, value)] => SetError::Unphysical {
            name: name.to_string(),
            value: *value,
            unit: unit(name),
            quantity,
            at,
        },
        _ => SetError::UnphysicalTogether {
            settings: settings
                .iter()
                .map(|&(n, v)| (n.to_string(), v, unit(n)))
                .collect(),
            quantity,
            at,
        },
    })
}

/// `v` with every digit it needs to read back exactly, in exponent form when it is very large
/// or small (`1e308`, not 309 digits).
pub fn exact(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-5..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl std::error::Error for SetError {}
