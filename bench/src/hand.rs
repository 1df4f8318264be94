//! The crossed-frames stance flow written by hand from the paper (F. Asano, eq. 3-4), the baseline
//! the generated flow is compared with. Nothing here is used by the project's own code.
//!
//! M = diag(I + 2 m l^2, I) is constant, so
//!   theta1'' = (2 m g l sin(theta1 + phi) - eta (theta1' - theta2')) / (I + 2 m l^2),
//!   theta2'' = eta (theta1' - theta2') / I,
//! with m [kg], l [m], I [kg m^2], g [m/s^2], phi [rad], eta [N m s/rad].

/// The paper's parameters, I already evaluated.
#[derive(Clone, Copy, Debug)]
pub struct CrossedFrames {
    pub m: f64,
    pub l: f64,
    pub inertia: f64,
    pub g: f64,
    pub phi: f64,
    pub eta: f64,
}

impl CrossedFrames {
    /// d/dt [theta1, theta2, theta1', theta2']. Not inlined, like the generated flow in the
    /// bench (`step::generated_flow`): both are timed as one call.
    #[inline(never)]
    pub fn flow(&self, x: &[f64; 4], dx: &mut [f64; 4]) {
        let u = -self.eta * (x[2] - x[3]);
        let stance = self.inertia + 2.0 * self.m * self.l * self.l;
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (2.0 * self.m * self.g * self.l * (x[0] + self.phi).sin() + u) / stance;
        dx[3] = -u / self.inertia;
    }
}
