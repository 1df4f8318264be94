//! `walker reproduce --out DIR [--quick] [--quiet]`: every figure of the crossed-frames paper and
//! DIR/report.md.

use super::CliError;
use crate::reproduce::{self, ReproduceError, ReproduceOptions};

#[derive(clap::Args, Debug)]
pub struct ReproduceArgs {
    /// Output directory (created if needed).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Coarse grids and short runs (for CI and tests).
    #[arg(long)]
    pub quick: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

impl From<ReproduceError> for CliError {
    fn from(e: ReproduceError) -> Self {
        match e {
            ReproduceError::Io { path, message } => CliError::Io { path, message },
            ReproduceError::Sweep(e) => e.into(),
            e => CliError::NoResult(e.to_string()),
        }
    }
}

pub fn run(a: &ReproduceArgs) -> Result<String, CliError> {
    let o = ReproduceOptions {
        quick: a.quick,
        quiet: a.quiet,
    };
    reproduce::reproduce(&a.out, &o)?;
    Ok(format!(
        "wrote fig6_phi030, fig6_phi050, fig7, fig9, fig10, fig11 (.svg/.png/.csv/.json) and {}\n",
        a.out.join("report.md").display()
    ))
}
