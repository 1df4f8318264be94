//! What a model file declares about its gait beyond the dynamics: the descriptor that names a step
//! (its first `[[descriptor]]`, the crossed-frames paper's alpha) and the velocity ratio its
//! energy-loss coefficient is a function of (`[impact] energy_loss`, the paper's nu). The
//! simulator and the command line read both here instead of assuming the paper's names, so a
//! model whose descriptor is `phi` gets the same columns, labelled `phi`.

use super::Walker;

/// The gait descriptor of a model: the first descriptor of its model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GaitDescriptor {
    /// Its index in [`Walker::descriptor_names`] (always 0).
    pub index: usize,
    /// Its name (`alpha`).
    pub name: &'static str,
    /// Its unit as the model file writes it (`rad`; empty when the model gives none).
    pub unit: &'static str,
}

impl GaitDescriptor {
    /// The model's gait descriptor; `None` for a model without descriptors.
    pub fn of(w: &dyn Walker) -> Option<Self> {
        let name = *w.descriptor_names().first()?;
        let unit = w.descriptor_units().first().copied().unwrap_or("");
        Some(GaitDescriptor {
            index: 0,
            name,
            unit,
        })
    }

    /// A column heading, `alpha[rad]` (the name alone without a unit).
    pub fn column(&self) -> String {
        column(self.name, self.unit)
    }
}

/// A column heading of a quantity: `name[unit]`, or the name alone without a unit.
pub fn column(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name}[{unit}]")
    }
}

/// The pre-impact velocity ratio of a model's energy-loss coefficient, as its model file declares
/// it: `name = q_b' / q_a'` for `rates = [a, b]` (indices of coordinates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VelocityRatio {
    /// The ratio's name (`nu`).
    pub name: &'static str,
    /// The coordinates of the denominator's and of the numerator's rate.
    pub rates: [usize; 2],
}

impl VelocityRatio {
    /// The ratio at the state `x = [q; q']` of a model of `dof` coordinates (NaN where the
    /// denominator's rate is 0 and the numerator's too; +-inf where only it is).
    pub fn of(&self, dof: usize, x: &[f64]) -> f64 {
        x[dof + self.rates[1]] / x[dof + self.rates[0]]
    }

    /// `nu = theta2'/theta1'`, from the model's [`Walker::state_names`] (coordinates first).
    pub fn describe(&self, state_names: &[&str]) -> String {
        let rate = |i: usize| {
            state_names
                .get(i)
                .map_or(format!("q{i}'"), |s| format!("{s}'"))
        };
        format!(
            "{} = {}/{}",
            self.name,
            rate(self.rates[1]),
            rate(self.rates[0])
        )
    }
}
