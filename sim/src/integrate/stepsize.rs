//! Step-size choices shared by both Dormand–Prince methods: Hairer's controller (with its
//! per-method constants) and Hairer's initial step estimate.
//!
//! Both follow Hairer's Fortran codes DOPRI5 and DOP853 (HNW I, Section II.4): the controller
//! scales h by err^(-expo), optionally stabilised by the previous accepted error (Lund, β), within
//! factor limits; the initial estimate makes one explicit Euler step to gauge the second
//! derivative and aims at a local error of 0.01 for a method of the given order.

use super::solve::Tolerances;
use super::state::{Ode, OdeState};

/// Constants of Hairer's step-size controller for one method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ControlParams {
    /// Exponent of the error in the step factor (1/5 - 0.75β for DOPRI5, 1/8 - 0.2β for DOP853).
    pub expo: f64,
    /// Lund stabilisation exponent β (0: plain I control).
    pub beta: f64,
    /// Safety factor.
    pub safety: f64,
    /// Smallest factor h_new / h.
    pub fac_min: f64,
    /// Largest factor h_new / h.
    pub fac_max: f64,
}

/// Hairer's step-size controller with Lund stabilisation:
/// h_new = h / clamp((err^expo / err_old^β) / safety, 1/fac_max, 1/fac_min).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Controller {
    params: ControlParams,
    /// Error norm of the last accepted step (at least 1e-4).
    facold: f64,
}

impl Controller {
    pub(crate) fn new(params: ControlParams) -> Self {
        Self {
            params,
            facold: 1e-4,
        }
    }

    /// err^expo (see [`power`]).
    #[inline]
    fn power(&self, err: f64) -> f64 {
        power(err, self.params.expo)
    }

    /// New step size after accepting a step of size `h` with error `err <= 1`.
    /// Right after a rejection the step is not allowed to grow.
    pub(crate) fn after_accept(&mut self, err: f64, h: f64, last_rejected: bool) -> f64 {
        let p = &self.params;
        let fac11 = self.power(err);
        // x^0 = 1 for every x: without stabilisation (DOP853) no power is taken.
        let lund = if p.beta == 0.0 {
            1.0
        } else {
            self.facold.powf(p.beta)
        };
        let fac = (fac11 / lund / p.safety).clamp(1.0 / p.fac_max, 1.0 / p.fac_min);
        self.facold = err.max(1e-4);
        let h_new = h / fac;
        if last_rejected {
            h_new.min(h)
        } else {
            h_new
        }
    }

    /// New step size after rejecting a step of size `h` with error `err > 1`.
    pub(crate) fn after_reject(&self, err: f64, h: f64) -> f64 {
        let p = &self.params;
        let fac11 = self.power(err);
        h / (fac11 / p.safety).min(1.0 / p.fac_min)
    }
}

/// x^e for x >= 0: for DOP853's e = 1/8 three square roots (each correctly rounded, so within
/// about an ulp of the power, at a fraction of `powf`'s cost, which was 4 % of a walker step).
#[inline]
fn power(x: f64, e: f64) -> f64 {
    if e == 0.125 {
        x.sqrt().sqrt().sqrt()
    } else {
        x.powf(e)
    }
}

/// Hairer's initial step-size estimate (HNW I, II.4; `hinit` of DOPRI5 and DOP853) for a
/// method of order `order`, from f0 = f(t, y) and one extra rhs evaluation (written into the
/// scratch buffers `y1`, `f1`). Uses the RMS norm; the result is positive, finite and at most
/// `h_max`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<S: OdeState>(
    ode: &impl Ode<S>,
    t: f64,
    y: &S,
    f0: &S,
    order: i32,
    h_max: f64,
    tol: &Tolerances,
    y1: &mut S,
    f1: &mut S,
) -> f64 {
    let n = y.as_ref().len() as f64;
    let sk = |i: usize| tol.atol + tol.rtol * y.as_ref()[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for (i, (&f, &yi)) in f0.as_ref().iter().zip(y.as_ref()).enumerate() {
        dnf += (f / sk(i)).powi(2);
        dny += (yi / sk(i)).powi(2);
    }
    dnf /= n;
    dny /= n;
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * (dny / dnf).sqrt()
    };
    h = h.min(h_max);
    // Explicit Euler step to estimate the second derivative.
    for ((o, &yi), &fi) in y1.as_mut().iter_mut().zip(y.as_ref()).zip(f0.as_ref()) {
        *o = yi + h * fi;
    }
    ode.rhs(t + h, y1, f1);
    let mut der2 = 0.0;
    for i in 0..y.as_ref().len() {
        let d = (f1.as_ref()[i] - f0.as_ref()[i]) / sk(i);
        der2 += d * d;
    }
    let der2 = (der2 / n).sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        power(0.01 / der12, 1.0 / f64::from(order))
    };
    let h_est = (100.0 * h).min(h1).min(h_max);
    if h_est.is_finite() && h_est > 0.0 {
        h_est
    } else {
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eighth_root_by_square_roots_matches_the_power() {
        let c = Controller::new(crate::integrate::dop853::CONTROL);
        for k in 0..2000 {
            let err = 10f64.powf(-12.0 + 14.0 * f64::from(k) / 2000.0);
            let (got, want) = (c.power(err), err.powf(0.125));
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want,
                "{err}: {got} vs {want}"
            );
        }
        // Without stabilisation the accepted step's factor is that of the bare power.
        let mut c = Controller::new(crate::integrate::dop853::CONTROL);
        let h = c.after_accept(0.3, 0.01, false);
        let want = 0.01 / (0.3f64.powf(0.125) / 0.9).clamp(1.0 / 6.0, 1.0 / 0.333);
        assert!(
            (h - want).abs() <= 4.0 * f64::EPSILON * want,
            "{h} vs {want}"
        );
    }
}
