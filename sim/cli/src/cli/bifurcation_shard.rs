//! The stored side of `walker bifurcation`: its spec (the run's key), the resumable points file,
//! one shard's share of the diagram and the merge of the shards.
//!
//! The diagram's work units are its blocks of consecutive values (see
//! [`walker_sim::analysis::bifurcation`]): block b belongs to shard b % N. Every shard, and the
//! merge, computes the continued branches itself: they take about a second, are deterministic, and
//! every block's first value needs them, so making them a unit of their own would make every
//! other shard wait for it (a job dependency inside the array) to save a second each. A shard's
//! file is DIR/MODEL_PARAM.bifurcation.shard-I-of-N.jsonl: the grid framework's header
//! ([`walker_sim::grid::header`]), then the points in the unsharded points file's own line format,
//! so the merge writes that file byte for byte.

use super::grid_common::{owner, shard_points, shard_report, write_points};
use super::interrupt::Keeping;
use super::progress::Bar;
use super::CliError;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use walker_sim::analysis::bifurcation::{
    self, block_range, blocks, Bifurcation, BifurcationOptions, DiagramPoint, Setup,
};
use walker_sim::analysis::CycleOptions;
use walker_sim::grid::header::{shard_path, Header, ShardFile};
use walker_sim::grid::shard::Shard;
use walker_sim::hybrid::Options;
use walker_sim::model::Walker;
use walker_sim::progress::Progress;
use walker_sim::sweep::Grid;

/// Everything that decides a bifurcation run's result: a shard header's spec.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct BifurcationSpec {
    /// The varied parameter.
    pub param: String,
    /// Its grid.
    pub grid: Grid,
    /// `--set NAME=VALUE` flags, as given.
    pub set: Vec<String>,
    /// Steps dropped at each value.
    pub transient: usize,
    /// Heel strikes recorded at each value.
    pub keep: usize,
    /// Values per block of the diagram.
    pub block: usize,
    /// Integrator tolerances.
    pub rtol: f64,
    pub atol: f64,
    /// Whether the ground only pushes (`Options::unilateral`). Written only when true, so the
    /// shards of bilateral runs from before it was recorded still merge.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unilateral: bool,
    /// The key every point line carries (model, its hash, and all of the above).
    pub key: String,
}

impl BifurcationSpec {
    /// The spec of a run of model `w` (the compiled model, not yet `--set`).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        w: &dyn Walker,
        param: String,
        grid: Grid,
        set: Vec<String>,
        transient: usize,
        keep: usize,
        block: usize,
        tol: Options,
    ) -> Self {
        let mut s = Self {
            param,
            grid,
            set,
            transient,
            keep,
            block,
            rtol: tol.rtol,
            atol: tol.atol,
            unilateral: tol.unilateral,
            key: String::new(),
        };
        s.key = s.make_key(w);
        s
    }

    fn make_key(&self, w: &dyn Walker) -> String {
        let o = self.options();
        let mut set = self.set.clone();
        set.sort();
        format!(
            "{}#{:016x}|{}|{:e}..{:e}/{}|{}|transient={},keep={},block={}|rtol={:e},atol={:e},method={:?}{}",
            w.name(),
            w.model_hash(),
            self.param,
            self.grid.from,
            self.grid.to,
            self.grid.points,
            set.join(","),
            self.transient,
            self.keep,
            self.block,
            o.cycle.sim.rtol,
            o.cycle.sim.atol,
            o.cycle.sim.method,
            // Only a unilateral run's key says so: a bilateral one keeps the key (and so the
            // shards) of the runs from before the ground contact was recorded.
            if o.cycle.sim.unilateral { ",unilateral" } else { "" }
        )
    }

    /// The analysis options of this spec.
    pub fn options(&self) -> BifurcationOptions {
        BifurcationOptions {
            cycle: CycleOptions {
                sim: Options::with_tolerances(self.rtol, self.atol, self.unilateral),
                ..CycleOptions::default()
            },
            transient: self.transient,
            keep: self.keep,
            block: self.block,
            ..BifurcationOptions::default()
        }
    }

    /// The file name stem: MODEL_PARAM.bifurcation.
    pub fn stem(&self, w: &dyn Walker) -> String {
        format!("{}_{}.bifurcation", w.name(), self.param)
    }

    /// The unsharded run's points file in `dir`.
    pub fn points_path(&self, w: &dyn Walker, dir: &Path) -> PathBuf {
        dir.join(format!("{}.jsonl", self.stem(w)))
    }
}

/// One line of a points file: the run's key and a finished value of the diagram.
#[derive(Serialize, Deserialize)]
struct Line {
    key: String,
    #[serde(flatten)]
    point: DiagramPoint,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// The points of `key` already in the file (unreadable lines, and a shard file's header,
/// skipped), and the file open for appending (a line cut short by a kill ended first).
fn open_points(
    path: &Path,
    key: &str,
) -> Result<(HashMap<usize, DiagramPoint>, std::fs::File), CliError> {
    if let Some(d) = path.parent() {
        walker_sim::folder::create(d).map_err(io(d))?;
    }
    let mut known = HashMap::new();
    let bytes = if path.exists() {
        walker_sim::bounded_read::read_kept(path).map_err(io(path))?
    } else {
        Vec::new()
    };
    for line in bytes.split(|b| *b == b'\n') {
        let l = std::str::from_utf8(line)
            .ok()
            .and_then(|l| serde_json::from_str::<Line>(l).ok());
        if let Some(l) = l.filter(|l| l.key == key) {
            known.insert(l.point.index, l.point);
        }
    }
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(io(path))?;
    if !bytes.is_empty() && !bytes.ends_with(b"\n") {
        writeln!(f).map_err(io(path))?;
    }
    Ok((known, f))
}

/// What a bifurcation run keeps in `file`: its diagram's values, not its continued branches.
fn keeping(file: Option<&Path>) -> Keeping<'_> {
    Keeping {
        file,
        record: ("diagram value", "diagram values"),
        position: Some("parameter values"),
        recomputed: "The period-1 cycle, the continued branches and their flips and folds are \
                     computed again.",
    }
}

/// A computed run: the result and how many diagram values were computed and reused.
pub(crate) struct Computed {
    pub result: Bifurcation,
    pub computed: usize,
    pub reused: usize,
}

/// Runs `spec` on `base` (the model with its `--set` values) over the blocks `owned` accepts,
/// reusing `known` points and appending each computed one to `store` when given.
fn compute(
    base: &dyn Walker,
    spec: &BifurcationSpec,
    owned: &dyn Fn(usize) -> bool,
    known: &HashMap<usize, DiagramPoint>,
    store: Option<(&Path, std::fs::File)>,
    progress: Bar,
) -> Result<Computed, CliError> {
    let values = spec.grid.values();
    let setup = Setup {
        walker: base,
        param: &spec.param,
        values: &values,
    };
    let o = spec.options();
    let write_err: RefCell<Option<CliError>> = RefCell::new(None);
    let (mut computed, mut reused) = (0, 0);
    let lookup = |i: usize, v: f64| {
        known
            .get(&i)
            .filter(|p| p.value == v && p.plausible(&o))
            .cloned()
    };
    let store = store.map(|(p, f)| (p, RefCell::new(f)));
    let mut done = |p: &DiagramPoint, fresh: bool| {
        if !fresh {
            reused += 1;
            return;
        }
        computed += 1;
        if let Some((path, f)) = &store {
            let line = serde_json::to_string(&Line {
                key: spec.key.clone(),
                point: p.clone(),
            })
            .expect("JSON of a point");
            let mut f = f.borrow_mut();
            match writeln!(f, "{line}").and_then(|_| f.flush()) {
                Ok(()) => progress.kept(1),
                Err(e) => {
                    write_err.borrow_mut().get_or_insert(io(path)(e));
                }
            }
        }
    };
    let result = bifurcation::run(&setup, &o, owned, &lookup, &mut done, &progress);
    progress.finish();
    if let Some(e) = write_err.into_inner() {
        return Err(e);
    }
    Ok(Computed {
        result,
        computed,
        reused,
    })
}

/// The unsharded run, its points file in `out` when given.
pub(crate) fn run_whole(
    w: &dyn Walker,
    base: &dyn Walker,
    spec: &BifurcationSpec,
    out: Option<&Path>,
    quiet: bool,
) -> Result<(Computed, Option<PathBuf>), CliError> {
    let file = out.map(|d| spec.points_path(w, d));
    let (known, store) = match &file {
        Some(f) => {
            let (k, s) = open_points(f, &spec.key)?;
            (k, Some((f.as_path(), s)))
        }
        None => (HashMap::new(), None),
    };
    let bar = Bar::points(quiet).keeping(keeping(file.as_deref()));
    let c = compute(base, spec, &|_| true, &known, store, bar)?;
    Ok((c, file))
}

fn header(w: &dyn Walker, spec: &BifurcationSpec, shard: Shard) -> Header {
    Header {
        kind: "bifurcation".into(),
        model: w.name().into(),
        model_hash: format!("{:016x}", w.model_hash()),
        spec: serde_json::to_value(spec).expect("JSON of a spec"),
        shard: [shard.index, shard.count],
    }
}

/// Shard `sh`'s blocks into DIR/STEM.shard-I-of-N.jsonl (resumed when it exists); prints its
/// path (or, with `json`, the path and counts).
pub(crate) fn run_shard(
    w: &dyn Walker,
    base: &dyn Walker,
    spec: &BifurcationSpec,
    sh: Shard,
    dir: &Path,
    quiet: bool,
    json: bool,
) -> Result<String, CliError> {
    let path = shard_path(dir, &spec.stem(w), [sh.index, sh.count]);
    header(w, spec, sh).prepare(&path)?;
    let (known, store) = open_points(&path, &spec.key)?;
    let c = compute(
        base,
        spec,
        &|b| sh.owns(b),
        &known,
        Some((&path, store)),
        Bar::points(quiet).keeping(keeping(Some(&path))),
    )?;
    let units = sh.units(blocks(&spec.options(), spec.grid.points)).len();
    Ok(shard_report(&path, sh, units, (c.computed, c.reused), json))
}

/// Merges checked bifurcation shard files into `out`: every block complete, the branches
/// recomputed, then the unsharded run's figure and points file (grid order).
pub(crate) fn merge(
    w: &dyn Walker,
    h: &Header,
    files: &[ShardFile],
    out: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let spec: BifurcationSpec = serde_json::from_value(h.spec.clone())
        .map_err(|e| CliError::Usage(format!("the shards' bifurcation spec is unreadable: {e}")))?;
    let ours = spec.make_key(w);
    if spec.key != ours {
        return Err(CliError::Usage(format!(
            "the shards' key is {} but this build's is {ours}: merge with the build that computed them",
            spec.key
        )));
    }
    let (base, _) = super::simulate::grid_base(w, &spec.set, &spec.param, spec.grid.from)?;
    let values = spec.grid.values();
    let mut known: HashMap<usize, DiagramPoint> = shard_points::<Line>(files)
        .filter(|l| l.key == spec.key)
        .map(|l| (l.point.index, l.point))
        .collect();
    let o = spec.options();
    known.retain(|i, p| values.get(*i) == Some(&p.value) && p.plausible(&o));
    let owner = owner::<Line>(files, h.shard[1]);
    for b in 0..blocks(&o, values.len()) {
        let r = block_range(&o, values.len(), b);
        let have = r.clone().filter(|i| known.contains_key(i)).count();
        if have != r.len() {
            return Err(CliError::Usage(format!(
                "block {b} ({} = {} to {}) has {have} of its {} values: {} is incomplete (rerun it to finish)",
                spec.param,
                values[r.start],
                values[r.end - 1],
                r.len(),
                owner(b)
            )));
        }
    }
    // (Every value is known: nothing to report on an interrupt.)
    let c = compute(&*base, &spec, &|_| true, &known, None, Bar::points(true))?;
    let mut written = super::bifurcation::render(w, &spec.param, &c.result, out)?;
    let merged = spec.points_path(w, out);
    let lines: Vec<Line> = c
        .result
        .diagram
        .into_iter()
        .map(|point| Line {
            key: spec.key.clone(),
            point,
        })
        .collect();
    write_points(&merged, &lines)?;
    written.push(merged);
    Ok(written)
}
