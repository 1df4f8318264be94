//! `walker surface MODEL --out DIR [--alpha A] [--quick]`: the energy-loss coefficient over I and nu
//! (the paper's Fig. 9) for a model with a generated `energy_loss` and an inertia set by `r`.

use super::simulate::model_stem;
use super::{CliError, ModelArg};
use crate::reproduce::{self, ReproduceOptions};

#[derive(clap::Args, Debug)]
pub struct SurfaceArgs {
    /// Model name (only crossed_frames has a one-descriptor energy loss with I = m r^2).
    pub model: ModelArg,
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Half inter-leg angle at impact [rad]; default: that of the default period-1 cycle.
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: Option<f64>,
    /// 11 x 11 grid instead of 51 x 51.
    #[arg(long)]
    pub quick: bool,
}

pub fn run(a: &SurfaceArgs) -> Result<String, CliError> {
    let stem = model_stem(&a.model)?;
    if stem != "crossed_frames" {
        return Err(CliError::Usage(format!(
            "surface: model `{stem}` is not supported: the eps(I, nu) surface needs an energy loss \
             of one descriptor (alpha) and an inertia I = m r^2 set by `r`, which only crossed_frames has"
        )));
    }
    if let Some(al) = a.alpha {
        if !al.is_finite() || al <= 0.0 || al > std::f64::consts::FRAC_PI_2 {
            return Err(CliError::Usage(format!(
                "--alpha {al}: expected a half inter-leg angle in (0, pi/2] rad"
            )));
        }
    }
    std::fs::create_dir_all(&a.out).map_err(|e| CliError::Io {
        path: a.out.display().to_string(),
        message: e.to_string(),
    })?;
    let o = ReproduceOptions {
        quick: a.quick,
        quiet: true,
    };
    let s = reproduce::fig9(&a.out, &o, a.alpha)?;
    Ok(s + &format!("wrote {}/fig9.{{svg,png,csv,json}}\n", a.out.display()))
}
