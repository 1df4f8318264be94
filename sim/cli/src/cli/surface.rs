//! `walker surface MODEL --param NAME --from A --to B [--steps N] [--alpha A] [--set ..] [--out DIR] [--json]`:
//! the energy-loss coefficient eps (eq. 20) over one parameter and the velocity ratio nu in [0, 1]
//! (the paper's Fig. 9 is `walker surface crossed_frames --param r --from 0 --to 1`), for any model
//! whose file declares the velocity ratio of its energy loss (`[impact] energy_loss`); the ratio and
//! the gait descriptor (the model's first) are labelled with the names the file gives them.

use super::simulate::{compiled, parameter_list};
use super::{CliError, ModelArg, Models};
use serde_json::json;
use walker_sim::analysis::CycleOptions;
use walker_sim::model::{GaitDescriptor, Walker};
use walker_sim::plot::{described_label, levels_of, write_figure, Chart, Figure, Heatmap};
use walker_sim::sweep::Grid;

#[derive(clap::Args, Debug)]
pub struct SurfaceArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// a model file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// Parameter on the horizontal axis (a base parameter, e.g. r for crossed_frames).
    #[arg(long, default_value = "r")]
    pub param: String,
    /// First value of the parameter, in its unit (the default 0 is for r).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = walker_sim::number::finite)]
    pub from: f64,
    /// Last value of the parameter, in its unit (the default 1 is for r).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true, value_parser = walker_sim::number::finite)]
    pub to: f64,
    /// Grid points along each axis.
    #[arg(long, default_value_t = 51)]
    pub steps: usize,
    /// The gait descriptor at impact, in its unit (the model's first descriptor: the half
    /// inter-leg angle alpha [rad] for the paper's walker); default: that of the model's period-1
    /// cycle at the other parameters.
    #[arg(long, allow_hyphen_values = true, value_parser = walker_sim::number::finite)]
    pub alpha: Option<f64>,
    /// Set another parameter, e.g. --set l=0.8 (repeatable, or comma-separated: m=3,mh=4).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    /// Write DIR/MODEL_surface.svg/.png/.csv/.json (eps = const contours over the map; the
    /// horizontal axis is labelled with the parameter's name, description and unit).
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
    /// Print one JSON object (the grid and eps).
    #[arg(long)]
    pub json: bool,
    /// 11 x 11 grid (overrides --steps).
    #[arg(long)]
    pub quick: bool,
}

fn run_model(w: &dyn Walker, a: &SurfaceArgs) -> Result<String, CliError> {
    let given = super::simulate::parse_settings(&a.set)?;
    super::grid_common::not_fixed(&a.param, "--param", &super::sweep::settings(&a.set))?;
    let steps = if a.quick { 11 } else { a.steps };
    // The surface is steps x steps cells, held in memory with their figure: the grid commands'
    // bound on the cells in all.
    let cells = steps.saturating_mul(steps);
    super::limits::at_most(
        "--steps",
        steps,
        walker_sim::grid::MAX_GRID_POINTS.isqrt(),
        &format!(
            "the surface has steps x steps = {} cells, and a run takes at most {} grid points",
            if cells == usize::MAX {
                "more than 2^64".to_string()
            } else {
                cells.to_string()
            },
            walker_sim::grid::MAX_GRID_POINTS
        ),
    )?;
    let grid =
        Grid::new(a.from, a.to, steps).map_err(|e| CliError::Usage(format!("surface: {e}")))?;
    let nd = w.descriptor_names().len();
    let Some(ratio) = w.velocity_ratio() else {
        let how = if w.dof() == 2 {
            let q = w.state_names();
            format!(
                "declare one in its model file's [impact]: energy_loss = {{ ratio = \"nu\", rates = [\"{}\", \"{}\"] }}",
                q[0], q[1]
            )
        } else {
            format!(
                "a ratio is declared for two-coordinate models; it has {}",
                w.dof()
            )
        };
        return Err(CliError::Usage(format!(
            "surface: model `{}` declares no energy-loss ratio, so it has no energy-loss coefficient ({how})",
            w.name()
        )));
    };
    let Some(gait) = GaitDescriptor::of(w) else {
        return Err(CliError::Usage(format!(
            "surface: model `{}` has no descriptor, so no impact posture to evaluate eps at",
            w.name()
        )));
    };
    let (dn, du) = (gait.name, gait.unit);
    let rn = ratio.name;
    // Both ends of the axis, each with the settings as one change (a quantity may depend on a
    // set parameter and the varied one together): a value the parameter may not take is
    // refused, not skipped.
    let at = |v: f64| {
        let mut p = w.boxed();
        let mut all = given.clone();
        all.push((a.param.as_str(), v));
        p.set_all(&all).map(|()| p)
    };
    at(a.from)
        .and_then(|_| at(a.to))
        .map_err(|e| match e.parameter() {
            Some(n) if n != a.param => super::simulate::set_error(w, "--set", n, &e),
            _ => CliError::Usage(match e {
                // The default axis is the crossed frames' spoke radius, which other models lack.
                walker_sim::model::SetError::Unknown(_) if a.param == "r" => format!(
                    "{} has no parameter `r` (--param r is the default, for the crossed frames' \
                 spoke radius): give --param NAME with --from and --to; its parameters are {}",
                    w.name(),
                    parameter_list(w)
                ),
                walker_sim::model::SetError::Unknown(_) => format!(
                    "--param {}: {e}; parameters of {}: {}",
                    a.param,
                    w.name(),
                    parameter_list(w)
                ),
                e => format!(
                    "--param {}: {e} (the axis runs from --from {} to --to {}; their defaults, 0 \
                     and 1, are for the crossed frames' r)",
                    a.param, a.from, a.to
                ),
            }),
        })?;
    // The model whose cycle gives the descriptor.
    let (base, at_from) = super::simulate::grid_base(w, &a.set, &a.param, a.from)?;
    if base.energy_loss(&vec![0.3; nd], 0.5).is_none() {
        return Err(CliError::Usage(format!(
            "surface: model `{}` has no energy-loss coefficient",
            w.name()
        )));
    }
    let (alpha, source) = match a.alpha {
        // An angle beyond a half turn is the same posture as one within it, but the derived
        // map sees only its sines: ask for the one within.
        Some(al) if du == "rad" && al.abs() > std::f64::consts::PI => {
            return Err(CliError::Usage(format!(
                "--alpha {al}: {dn} is an angle [rad]; give one between -pi and pi"
            )))
        }
        Some(al) if al.is_finite() => (al, "given with --alpha".to_string()),
        Some(al) => return Err(CliError::Usage(format!("--alpha {al}: not a number"))),
        None => {
            let opts = CycleOptions {
                sim: walker_sim::hybrid::Options::for_walker(&*base),
                ..CycleOptions::default()
            };
            // As `walker cycle` finds it: from the model's guess or the impact posture, and
            // with settings by continuation from the model file's values where that fails (a
            // search from the posture alone found none on a steeper slope that has one).
            let (c, _) = super::cycle::find(
                w,
                &*base,
                None,
                !a.set.is_empty(),
                &opts,
                &walker_sim::progress::NoProgress,
            )
            .map_err(|e| {
                CliError::NoResult(format!(
                    "surface: no cycle to take {dn} from ({e}); give --alpha"
                ))
            })?;
            (
                c.descriptors[0],
                if at_from {
                    // The settings alone break a rule that the axis's values mend.
                    format!(
                        "of the period-1 cycle at the other parameters and {} = {}",
                        a.param,
                        walker_sim::model::exact(a.from)
                    )
                } else {
                    "of the period-1 cycle at the other parameters".to_string()
                },
            )
        }
    };
    let xs = grid.values();
    let nus: Vec<f64> = (0..steps)
        .map(|i| i as f64 / (steps - 1).max(1) as f64)
        .collect();
    let mut d = vec![alpha; nd];
    d[0] = alpha;
    let z: Vec<Vec<f64>> = nus
        .iter()
        .map(|&nu| {
            xs.iter()
                .map(|&x| {
                    let mut p = base.boxed();
                    // The name and both ends were checked above; a value between them that the
                    // parameter may not take (within 1e-30 of 0) is a cell without eps, never
                    // one at the default.
                    match p.set(&a.param, x) {
                        Ok(()) => p.energy_loss(&d, nu).unwrap_or(f64::NAN),
                        Err(_) => f64::NAN,
                    }
                })
                .collect()
        })
        .collect();
    let info = w.parameters().iter().find(|i| i.name == a.param);
    let x_label = described_label(
        &a.param,
        info.map_or("", |i| i.doc),
        info.map_or("", |i| i.unit),
    );
    let mut out = String::new();
    if let Some(dir) = &a.out {
        let fig = Figure {
            name: format!("{}_surface", w.name()),
            title: format!("{}: energy-loss coefficient eps (eq. 20) vs {} and {rn}, {dn} = {alpha:.5} {du} ({source})", w.name(), a.param),
            chart: Chart::Heatmap(Heatmap {
                title: String::new(),
                x_label,
                y_label: format!("{} before impact", ratio.describe(w.state_names())),
                z_label: "eps = K+/K-".into(),
                x: xs.clone(),
                y: nus.clone(),
                z: z.clone(),
                contours: levels_of(&z, 6),
            }),
        };
        let files = write_figure(&fig, dir)?;
        for f in &files.files {
            out.push_str(&format!("wrote {}\n", f.display()));
        }
    }
    if a.json {
        let v = json!({
            "model": w.name(), "param": a.param, dn: alpha, "values": xs, rn: nus, "epsilon": z,
        });
        return Ok(serde_json::to_string_pretty(&v).expect("JSON of numbers") + "\n");
    }
    let (lo, hi) = z
        .iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    // Cells without a finite eps (a parameter so large that its terms overflow, or a singular
    // constraint form) are said, not left out of the range unseen.
    let cells = z.iter().map(Vec::len).sum::<usize>();
    let missing = z.iter().flatten().filter(|v| !v.is_finite()).count();
    let range = if missing == cells {
        "no cell has a finite eps".to_string()
    } else {
        format!("eps in [{lo:.6}, {hi:.6}]")
    };
    let gaps = if missing > 0 && missing < cells {
        format!("; {missing} of {cells} cells have no finite eps (null in the JSON, NaN in the CSV): the expression overflows f64 there, or the constraint form is singular")
    } else {
        String::new()
    };
    Ok(format!(
        "{} eps over {} in [{}, {}] and {rn} in [0, 1] at {dn} = {alpha:.6} {du} ({source}): {range}{gaps}\n{out}",
        w.name(),
        a.param,
        walker_sim::grid::short(a.from),
        walker_sim::grid::short(a.to)
    ))
}

pub fn run(models: Models, a: &SurfaceArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}
