//! `walker merge OUT SHARD_FILES...`: puts the shard files of one sharded grid run together.
//!
//! Every file's header must name the same command, model (whose hash must also be the compiled
//! model's), spec and number of shards, and the files must be shards 0..N-1 each once, every work
//! unit complete; otherwise the error names what is missing or foreign. OUT then gets exactly the
//! files the unsharded run with `--out OUT` writes, through the same render function.

use super::simulate::compiled;
use super::{CliError, Models};
use std::path::PathBuf;
use walker_sim::grid::header::{check_shards, ShardFile};

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// Directory to write the figure, data and merged points file into.
    pub out: PathBuf,
    /// The shard files (DIR/NAME.shard-I-of-N.jsonl), all N of them.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

pub fn run(models: Models, a: &MergeArgs) -> Result<String, CliError> {
    let files: Vec<ShardFile> = a
        .shards
        .iter()
        .map(|p| ShardFile::read(p))
        .collect::<Result<_, _>>()?;
    let model = files
        .first()
        .map(|f| f.header.model.clone())
        .unwrap_or_default();
    let w = compiled(models, &model)?;
    let header = check_shards(&files, w.model_hash())?;
    let written = match header.kind.as_str() {
        "atlas" => super::atlas::merge(w, &header, &files, &a.out)?,
        "basin" => super::basin::merge(w, &header, &files, &a.out)?,
        "bifurcation" => super::bifurcation_shard::merge(w, &header, &files, &a.out)?,
        k => {
            return Err(CliError::Usage(format!(
                "{}: shard files of `{k}`, which merge does not know",
                files[0].path.display()
            )))
        }
    };
    let mut s = format!(
        "merged {} shard(s) of {} {}\n",
        files.len(),
        model,
        header.kind
    );
    for f in written {
        s.push_str(&format!("wrote {}\n", f.display()));
    }
    Ok(s)
}
