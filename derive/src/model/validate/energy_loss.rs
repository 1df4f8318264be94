//! The energy-loss declaration of `[impact]`: which velocity ratio eps (eq. 18-22) is a function of.
//!
//! eps = K+/K- at the impact posture depends on the pre-impact velocities only through their
//! direction. For a two-coordinate walker that direction is one ratio, `nu = theta2'/theta1'` in the
//! crossed-frames paper; which ratio, and its name, is the model file's to say
//! (`energy_loss = { ratio = "nu", rates = ["theta1", "theta2"] }`), not the generator's to assume:
//! without the declaration no eps is derived.

use std::collections::HashMap;

use super::super::raw::RawEnergyLoss;
use super::super::VelocityRatio;
use super::{did_you_mean, list, Named, Validator};
use crate::model::ModelError;
use toml::Spanned;

/// The help line of every error of the declaration.
const FORM: &str = "write `energy_loss = { ratio = \"nu\", rates = [\"theta1\", \"theta2\"] }`: \
                    nu = theta2'/theta1' just before impact";

impl Validator<'_> {
    /// Checks the declaration against the coordinates and the shared namespace (the ratio is a
    /// symbol of eps, beside the parameters and descriptors).
    pub(super) fn energy_loss(
        &self,
        raw: &Spanned<RawEnergyLoss>,
        seen: &mut HashMap<String, Named>,
        coordinates: &[&str],
    ) -> Result<VelocityRatio, ModelError> {
        let el = raw.get_ref();
        let ratio = self.namespace(seen, &el.ratio, "energy-loss ratio")?;
        let rates = el.rates.get_ref();
        if rates.len() != 2 {
            return Err(self.src.error(
                el.rates.span().start,
                format!(
                    "energy_loss rates has {} entries; it names the two coordinates of the ratio",
                    rates.len()
                ),
                FORM,
            ));
        }
        if coordinates.len() != 2 {
            return Err(self.src.error(
                raw.span().start,
                format!(
                    "energy_loss needs a model of two coordinates; this one has {} ({})",
                    coordinates.len(),
                    list(coordinates)
                ),
                "one ratio fixes the pre-impact velocities up to scale only for two coordinates; \
                 remove `energy_loss`",
            ));
        }
        let mut idx = [0; 2];
        for (k, r) in rates.iter().enumerate() {
            let name = r.get_ref();
            idx[k] = coordinates.iter().position(|c| c == name).ok_or_else(|| {
                self.at(
                    r,
                    format!("`{name}` in energy_loss rates is not a coordinate"),
                    format!(
                        "{}rates names the coordinates whose rates form the ratio: {}",
                        did_you_mean(name, coordinates),
                        list(coordinates)
                    ),
                )
            })?;
        }
        if idx[0] == idx[1] {
            return Err(self.at(
                &rates[1],
                format!("energy_loss rates names `{}` twice", rates[1].get_ref()),
                FORM,
            ));
        }
        Ok(VelocityRatio { ratio, rates: idx })
    }
}
