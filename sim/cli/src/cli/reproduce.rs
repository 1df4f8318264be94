//! `walker reproduce --out DIR [--quick] [--quiet]`: every figure of the crossed-frames paper and
//! DIR/report.md; ends by printing the report's verdict table (claim, agree?, our numbers).

use super::progress::Bar;
use super::{CliError, Models};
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

pub fn run(models: Models, a: &ReproduceArgs) -> Result<String, CliError> {
    let cf = models
        .iter()
        .copied()
        .find(|w| w.name() == "crossed_frames")
        .ok_or_else(|| {
            CliError::Usage(
                "reproduce needs the crossed_frames model (models/crossed_frames.toml) in this build"
                    .into(),
            )
        })?;
    let o = ReproduceOptions {
        quick: a.quick,
        progress: &Bar::points(a.quiet),
    };
    let (_, verdicts) = reproduce::reproduce_judged(cf, &a.out, &o)?;
    Ok(format!(
        "wrote fig6_phi030, fig6_phi050, fig7, fig9, fig10, fig11 (.svg/.png/.csv/.json) and {}\n\nverdicts (claims of the paper against this run; detail in the report):\n{}",
        a.out.join("report.md").display(),
        reproduce::plain_table(&verdicts)
    ))
}
