//! `artisan-design optimize`: the three-step design study of a design file (SPEC §6).

use crate::output::write_atomic;
use crate::robot::InputError;
use anyhow::Result;
use artisan_analysis::results::ComparisonRow;
use artisan_opspace::CostWeights;
use artisan_study::{
    calibrate, run_study, Calibration, Checkpoint, CostForm, Design, Evaluator, IterationRow,
    StudyResult, METRICS,
};
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `optimize`.
#[derive(Args, Debug)]
pub struct OptimizeArgs {
    /// The design file (TOML). Not needed with --resume.
    #[arg(required_unless_present = "resume")]
    pub design: Option<PathBuf>,
    /// Continue the interrupted study whose output folder is DIR (its checkpoint.json); it
    /// ends where an uninterrupted run ends, bit for bit.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    pub resume: Option<PathBuf>,
    /// Output folder (default: `reports/<design name>/`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores). The result is the same bit for bit.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print no progress line per iteration.
    #[arg(long)]
    pub quiet: bool,
    /// Run point K alone of the sweep of the cost weights (the trade-off front): the weights
    /// of the terms that count are multiplied by m·(i₁, i₂, …)/D for the K-th composition
    /// i₁ + i₂ + … = D (m terms), lexicographic; written into OUT/sweep-K/. Gather the points
    /// with `artisan-design merge OUT`.
    #[arg(long, value_name = "K", conflicts_with = "resume")]
    pub sweep_index: Option<usize>,
    /// Divisions D of the weight sweep.
    #[arg(long, value_name = "D", default_value_t = 4, requires = "sweep_index")]
    pub sweep_divisions: usize,
    /// The form of the cost, over the design file's `cost.form`: `joint` (the weighted mean
    /// over the joint workspace) or `task` (over a grid of wrist positions, the best
    /// configuration of each). When it differs from the file's, the default output folder is
    /// `reports/<design name>-<form>/`.
    #[arg(long, value_name = "FORM", value_parser = ["joint", "task"], conflicts_with = "resume")]
    pub cost_form: Option<String>,
}

/// The K-th composition of `d` into `m` parts, lexicographic (the first part largest first).
pub fn composition(m: usize, d: usize, k: usize) -> Option<Vec<usize>> {
    fn all(m: usize, d: usize) -> Vec<Vec<usize>> {
        if m == 1 {
            return vec![vec![d]];
        }
        (0..=d)
            .rev()
            .flat_map(|i| {
                all(m - 1, d - i).into_iter().map(move |mut rest| {
                    rest.insert(0, i);
                    rest
                })
            })
            .collect()
    }
    all(m, d).into_iter().nth(k)
}

/// The number of compositions of `d` into `m` parts: C(d + m − 1, m − 1).
pub fn compositions(m: usize, d: usize) -> usize {
    (1..m).fold(1usize, |c, i| c * (d + i) / i)
}

/// Where a sweep point stands in the sweep.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct SweepPoint {
    /// Index K.
    pub index: usize,
    /// Divisions D.
    pub divisions: usize,
    /// Multiplier of each cost weight w1..w3.
    pub multipliers: [f64; 3],
}

/// Workspace statistics of one design.
#[derive(Debug, Serialize)]
struct MetricRow {
    metric: String,
    unit: String,
    mean: f64,
    std_over_mean: f64,
}

/// The robot's chain, as `compare` reads it back from an output folder.
#[derive(Debug, Serialize)]
struct RobotInfo {
    tip: String,
    point: [f64; 3],
    task: artisan_study::TaskKind,
}

#[derive(Debug, Serialize)]
struct OptimizeReport<'a> {
    design_file: String,
    /// The form of the cost minimized (`joint` or `task`).
    cost_form: CostForm,
    robot: RobotInfo,
    command: String,
    study: &'a StudyResult,
    before: Vec<MetricRow>,
    after: Vec<MetricRow>,
    cost_terms_before: [f64; 3],
    cost_terms_after: [f64; 3],
    infinite_share_after: [f64; 3],
    /// The comparison with the baselines (SPEC §7 (a)), one row per design.
    comparison: Vec<ComparisonRow>,
    /// The comparison over common positions (SPEC §7 (b)), values in the order of
    /// `comparison`'s designs.
    #[serde(skip_serializing_if = "Option::is_none")]
    positions: Option<PositionComparison>,
    /// The sweep point this run is (with `--sweep-index`).
    #[serde(skip_serializing_if = "Option::is_none")]
    sweep: Option<SweepPoint>,
}

fn stats(ev: &Evaluator, eta: &[f64]) -> (Vec<MetricRow>, [f64; 3], [f64; 3]) {
    let ws = ev.workspace(eta);
    let rows = ev
        .computed_metrics()
        .into_iter()
        .map(|k| MetricRow {
            metric: METRICS[k].name.to_string(),
            unit: METRICS[k].unit.to_string(),
            mean: ws.mean[k],
            std_over_mean: ws.std_over_mean[k],
        })
        .collect();
    (rows, ws.terms, ws.infinite_share)
}

/// What `--resume` reads: the design file, the weights and where the study stands.
#[derive(Serialize, serde::Deserialize)]
struct Resumable {
    design_file: PathBuf,
    calibration: Calibration,
    checkpoint: Checkpoint,
    /// The `--cost-form` of the interrupted run.
    #[serde(default)]
    cost_form: Option<CostForm>,
}

/// The design-file spelling of a cost form.
fn form_name(f: CostForm) -> &'static str {
    match f {
        CostForm::Joint => "joint",
        CostForm::Task => "task",
    }
}

/// Runs `optimize`; `Ok(Some(true))` converged, `Ok(Some(false))` did not, `Ok(None)`
/// interrupted.
pub fn run(args: &OptimizeArgs) -> Result<Option<bool>> {
    let resumed: Option<Resumable> = match &args.resume {
        Some(dir) => {
            let p = dir.join("checkpoint.json");
            let text = std::fs::read_to_string(&p)
                .map_err(|e| InputError(format!("{}: {e} (nothing to resume)", p.display())))?;
            Some(
                serde_json::from_str(&text)
                    .map_err(|e| InputError(format!("{}: not a checkpoint: {e}", p.display())))?,
            )
        }
        None => None,
    };
    let design_file = match (&resumed, &args.design) {
        (Some(r), _) => r.design_file.clone(),
        (None, Some(d)) => d.clone(),
        (None, None) => return Err(InputError("give a design file or --resume DIR".into()).into()),
    };
    let mut design = Design::from_file(&design_file).map_err(|e| {
        if e.is_input() {
            anyhow::Error::new(InputError(e.to_string()))
        } else {
            anyhow::anyhow!("{e}")
        }
    })?;
    let form_override = match (&resumed, args.cost_form.as_deref()) {
        (Some(r), _) => r.cost_form,
        (None, Some("task")) => Some(CostForm::Task),
        (None, Some(_)) => Some(CostForm::Joint),
        (None, None) => None,
    };
    let mut default_name = design.file.name.clone();
    if let Some(f) = form_override.filter(|&f| f != design.file.cost.form) {
        if f == CostForm::Task && design.task != artisan_study::TaskKind::Position {
            return Err(InputError(format!(
                "--cost-form task: {} has a {:?} task; the task form needs a position task",
                design_file.display(),
                design.task
            ))
            .into());
        }
        design.file.cost.form = f;
        default_name = format!("{default_name}-{}", form_name(f));
    }
    let mut out = args
        .resume
        .clone()
        .or_else(|| args.out.clone())
        .unwrap_or_else(|| Path::new("reports").join(&default_name));
    if let Some(k) = args.sweep_index {
        out = out.join(format!("sweep-{k}"));
    }

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| anyhow::anyhow!("cannot start threads: {e}"))?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let s = stop.clone();
        let _ = ctrlc::set_handler(move || s.store(true, Ordering::Relaxed));
    }
    let started = std::time::Instant::now();
    pool.install(|| -> Result<Option<bool>> {
        let (mut cal, checkpoint) = match resumed {
            Some(r) => (r.calibration, Some(r.checkpoint)),
            None => (calibrate(&design).map_err(|e| anyhow::anyhow!("{e}"))?, None),
        };
        let sweep = match args.sweep_index {
            Some(k) => {
                let on: Vec<usize> = (0..3).filter(|&i| cal.w[i] != 0.0).collect();
                let d = args.sweep_divisions;
                let count = compositions(on.len(), d);
                if on.len() < 2 || d == 0 || d > 64 {
                    return Err(InputError(format!(
                        "--sweep-index needs at least two cost terms with a non-zero weight ({} here) and --sweep-divisions in 1..=64",
                        on.len()
                    ))
                    .into());
                }
                let parts = composition(on.len(), d, k).ok_or_else(|| {
                    InputError(format!("--sweep-index {k}: the sweep has {count} points (0..{count})"))
                })?;
                let mut multipliers = [0.0; 3];
                for (&i, &c) in on.iter().zip(&parts) {
                    multipliers[i] = on.len() as f64 * c as f64 / d as f64;
                    cal.w[i] *= multipliers[i];
                }
                Some(SweepPoint { index: k, divisions: d, multipliers })
            }
            None => None,
        };
        // The output folder is made (and checked) only when everything given is valid.
        std::fs::create_dir_all(&out)
            .map_err(|e| InputError(format!("cannot create {}: {e}", out.display())))?;
        crate::output::check_writable(&out.join("result.json"))?;
        eprintln!(
            "{}: {} parameters, {} constraints, {} steps; cost weights ({}): alpha = {:.4e}, {:.4e}, {:.4e}; w = {:.4e}, {:.4e}, {:.4e}{}",
            design.file.name,
            design.dim(),
            design.constraints.len(),
            design.steps.len(),
            cal.source,
            cal.alpha[0],
            cal.alpha[1],
            cal.alpha[2],
            cal.w[0],
            cal.w[1],
            cal.w[2],
            if cal.off.is_empty() {
                String::new()
            } else {
                format!(" ({} off: not finite at the start)", cal.off.join(", "))
            }
        );
        if design.file.cost.form == CostForm::Task {
            let c = &design.file.cost;
            eprintln!(
                "cost: task form, the best of up to {} configurations at each position of a {}x{} grid in the arm plane (SPEC §4)",
                c.task_configurations, c.task_grid, c.task_grid
            );
        }
        let quiet = args.quiet;
        let mut progress = |step: usize, name: &str, r: &IterationRow| {
            if !quiet {
                eprintln!(
                    "step {} it {:>3}  cost {:>12.6e}  violation {:>9.2e}  kkt {:>9.2e}  {:>6.1} s  ({name})",
                    step + 1,
                    r.iteration,
                    r.cost,
                    r.violation,
                    r.kkt,
                    r.elapsed
                );
            }
        };
        let (result, left) = run_study(&design, &cal, &mut progress, &stop, checkpoint)
            .map_err(|e| {
                if e.is_input() {
                    anyhow::Error::new(InputError(e.to_string()))
                } else {
                    anyhow::anyhow!("{e}")
                }
            })?;
        let checkpoint_path = out.join("checkpoint.json");
        match left {
            Some(c) => {
                let r = Resumable {
                    design_file: design_file.clone(),
                    calibration: cal.clone(),
                    checkpoint: c,
                    cost_form: form_override,
                };
                write_atomic(&checkpoint_path, (serde_json::to_string(&r)? + "\n").as_bytes())?;
                eprintln!(
                    "interrupted: the last iterate is written below; continue with `artisan-design optimize --resume {}`",
                    out.display()
                );
            }
            None => {
                if checkpoint_path.exists() {
                    std::fs::remove_file(&checkpoint_path)
                        .map_err(|e| anyhow::anyhow!("cannot remove {}: {e}", checkpoint_path.display()))?;
                }
            }
        }
        let cost_weights = cal.cost_weights();
        let report_ev = Evaluator::new(&design, None, cost_weights)
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .with_all_metrics();
        let (before, tb, _) = stats(&report_ev, &result.start);
        let (after, ta, inf) = stats(&report_ev, &result.end);
        let report = OptimizeReport {
            design_file: design_file.display().to_string(),
            cost_form: design.file.cost.form,
            robot: RobotInfo {
                tip: design.file.robot.tip.clone(),
                point: design.file.robot.point,
                task: design.task,
            },
            command: format!("artisan-design optimize {}", design_file.display()),
            study: &result,
            before,
            after,
            cost_terms_before: tb,
            cost_terms_after: ta,
            infinite_share_after: inf,
            comparison: Vec::new(),
            positions: None,
            sweep: sweep.clone(),
        };
        let mut summary = summary(&design, &report);
        let mut report = report;
        if design.task == artisan_study::TaskKind::Position {
            let (text, rows, positions) =
                compare_and_report(&design, &result, &report_ev, cost_weights, &out)?;
            summary.push_str(&text);
            report.comparison = rows;
            report.positions = Some(positions);
        }
        let json = serde_json::to_string_pretty(&report)? + "\n";
        write_atomic(&out.join("robot.urdf"), design.urdf(&result.end).as_bytes())?;
        write_atomic(&out.join("actuators.toml"), design.actuator_toml(&result.end).as_bytes())?;
        write_atomic(&out.join("result.json"), json.as_bytes())?;
        write_atomic(&out.join("summary.txt"), summary.as_bytes())?;
        outln!("{summary}");
        eprintln!(
            "wrote {}/{{robot.urdf, actuators.toml, result.json, summary.txt, report.html}} in {:.1} s",
            out.display(),
            started.elapsed().as_secs_f64()
        );
        if !result.interrupted && !result.converged {
            for (i, st) in result.steps.iter().enumerate().filter(|(_, s)| !s.converged) {
                let kkt = st.history.last().map_or(f64::NAN, |h| h.kkt);
                eprintln!(
                    "note: step {} `{}` ended with status {} (KKT residual {kkt:.1e}); its end point is \
                     written and used, and the exit code is 1. More iterations: \
                     `[solver] max_iterations` in the design file.",
                    i + 1,
                    st.name,
                    st.status
                );
            }
        }
        Ok(if result.interrupted {
            None
        } else {
            Some(result.converged)
        })
    })
}

fn summary(design: &Design, r: &OptimizeReport) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let st = r.study;
    let _ = writeln!(
        s,
        "study `{}`: {} samples (Sobol, seed {})",
        st.name, st.samples, st.seed
    );
    if let Some((p, c)) = st.task_form {
        let _ = writeln!(
            s,
            "cost in the task form: {c} configurations at {p} positions (the samples serve the gravity maximum)"
        );
    }
    for step in &st.steps {
        let _ = writeln!(
            s,
            "  {}: {} after {} iterations ({} cost, {} gradient evaluations), cost {:.6} -> {:.6}",
            step.name,
            step.status,
            step.iterations,
            step.evaluations[0],
            step.evaluations[1],
            step.cost[0],
            step.cost[1]
        );
    }
    let _ = writeln!(
        s,
        "\nparameter              before        after        lower        upper  unit   active"
    );
    let last = st.steps.last();
    for (i, p) in design.parameters.iter().enumerate() {
        let active = last.map_or("", |l| l.parameters[i].active.as_str());
        let _ = writeln!(
            s,
            "{:<16} {:>12.6} {:>12.6} {:>12.6} {:>12.6}  {:<6} {}",
            p.name, st.start[i], st.end[i], p.lower, p.upper, p.unit, active
        );
    }
    if let Some(l) = last {
        let _ = writeln!(
            s,
            "\nconstraint                         before        after  bound"
        );
        for c in &l.constraints {
            let (sense, b) = match c.sense {
                artisan_study::Sense::Equal(b) => ("=", b),
                artisan_study::Sense::Max(b) => ("<=", b),
                artisan_study::Sense::Min(b) => (">=", b),
            };
            let _ = writeln!(
                s,
                "{:<30} {:>12.6} {:>12.6}  {sense} {b} {}{}",
                c.label,
                st.steps[0]
                    .constraints
                    .iter()
                    .find(|x| x.label == c.label)
                    .map_or(c.before, |x| x.before),
                c.after,
                c.unit,
                if c.active { "  (active)" } else { "" }
            );
        }
    }
    let _ = writeln!(
        s,
        "\nworkspace mean             before        after   ratio  unit"
    );
    let off: Vec<String> = (0..3)
        .filter(|&i| r.study.calibration.w[i] == 0.0)
        .map(|i| format!("C{}", i + 1))
        .collect();
    for (b, a) in r.before.iter().zip(&r.after) {
        if off.contains(&b.metric) {
            let _ = writeln!(
                s,
                "{:<22} {:>12} {:>12} {:>7}  {}",
                b.metric, "off", "off", "–", b.unit
            );
            continue;
        }
        let ratio = a.mean / b.mean;
        let ratio = if ratio.is_finite() {
            format!("{ratio:.3}")
        } else {
            "–".into()
        };
        let _ = writeln!(
            s,
            "{:<22} {:>12.5} {:>12.5} {:>7}  {}",
            b.metric, b.mean, a.mean, ratio, b.unit
        );
    }
    s
}

/// The comparison over common positions (SPEC §7 (b)) as `result.json` stores it.
#[derive(Debug, Serialize)]
struct PositionComparison {
    /// What was compared, in words.
    statement: String,
    /// The rows, one value per design.
    rows: Vec<artisan_analysis::positions::PositionRow>,
}

/// Sobol points per replicate (4 replicates, the optimizer's seed + 1) of the comparison and
/// the report: a fresh set larger than the optimizer's.
const COMPARISON_SAMPLES: u64 = 16384;

/// The baselines of the design file (each with its payload), the start and the optimized
/// design, each over its own joint workspace on a fresh sample set (SPEC §7 (a)): the
/// comparison table with ratios to the first, the sensitivity of the optimized design's ratios
/// to the actuator laws and extra joint masses (×0.7, ×1.3, re-evaluated, not re-optimized),
/// and `report.html` with the figures, the optimization history and the parameters.
fn compare_and_report(
    design: &Design,
    result: &StudyResult,
    ev: &Evaluator,
    cost_weights: CostWeights,
    out: &Path,
) -> Result<(String, Vec<ComparisonRow>, PositionComparison)> {
    use crate::compare::{comparison_table, spec_model, DesignSpec};
    use crate::designs::{design_figures, design_stats, write_designs_report, DesignCase};
    use artisan_analysis::positions::{
        common_positions, position_rows, position_statement, position_table, PositionOptions,
    };
    use artisan_analysis::results::comparison_rows;
    use artisan_report::{optimization_figure, OptimizationHistory, StepHistory};
    let dir = design
        .path
        .as_ref()
        .and_then(|p| p.parent())
        .map(Path::to_path_buf)
        .unwrap_or_default();
    // Name, model, operational point, narrowed joint ranges.
    type Compared = (
        String,
        artisan_dynamics::Model,
        [f64; 3],
        Option<Vec<[f64; 2]>>,
    );
    let mut designs: Vec<Compared> = Vec::new();
    for b in &design.file.baseline {
        let b = b.get_ref();
        let urdf = dir.join(&b.urdf);
        let spec = DesignSpec {
            name: b.name.clone(),
            actuators: Some(urdf.with_file_name("actuators.toml")).filter(|p| p.is_file()),
            urdf,
            tip: Some(b.tip.clone()),
            point: b.point,
            locks: b.lock.iter().map(|(k, v)| (k.clone(), *v)).collect(),
            payload: b.payload,
        };
        designs.push((b.name.clone(), spec_model(&spec)?, b.point, None));
    }
    for (name, eta) in [("preliminary", &result.start), ("optimized", &result.end)] {
        designs.push((
            name.to_string(),
            design.model::<f64>(eta),
            design.file.robot.point,
            Some(design.ranges.clone()),
        ));
    }
    let n = COMPARISON_SAMPLES;
    let seed = design.file.workspace.seed + 1;
    let cases: Vec<DesignCase> = designs
        .iter()
        .map(|(name, model, point, ranges)| DesignCase {
            name: name.clone(),
            model,
            settings: ev.settings.clone().with_point(*point),
            ranges: ranges.clone(),
            min_radius: design.file.workspace.min_radius,
        })
        .collect();
    let stats = cases
        .iter()
        .map(|c| design_stats(c, cost_weights, n, seed))
        .collect::<Result<Vec<_>>>()?;
    let names: Vec<String> = cases.iter().map(|c| c.name.clone()).collect();
    let rows = comparison_rows(&names, &stats);
    let mut text = format!(
        "\ncomparison over each design's own joint workspace ({n} Sobol points × 4 replicates, seed {seed}; SPEC §7 (a)):\n{}",
        comparison_table(&names, &stats)
    );
    let limited: Vec<artisan_dynamics::Model> = designs
        .iter()
        .map(|(_, m, _, r)| artisan_analysis::positions::with_ranges(m, r.as_deref()))
        .collect();
    let pos_designs: Vec<_> = limited
        .iter()
        .zip(&cases)
        .map(|(m, c)| (m, c.settings.clone()))
        .collect();
    let pos_options = PositionOptions {
        min_radius: design.file.workspace.min_radius,
        ..PositionOptions::default()
    };
    let common = common_positions(&pos_designs, &pos_options).map_err(crate::robot::input_error)?;
    let pos_rows = position_rows(&common);
    let statement = position_statement(&common, &pos_options);
    text.push_str(&format!(
        "\ncomparison over common wrist positions (SPEC §7 (b)): {statement}:\n{}",
        position_table(&names, &common, &pos_rows)
    ));
    if !design.actuators.is_empty() {
        let mut s_names = vec![names[0].clone()];
        let mut s_stats = vec![stats[0].clone()];
        for f in [0.7, 1.3] {
            let mut d = design.clone();
            for a in &mut d.actuators {
                a.family.mass.a *= f;
                a.family.rotor_inertia.a *= f;
                a.extra_mass *= f;
            }
            let model = d.model::<f64>(&result.end);
            let c = DesignCase {
                name: format!("actuators x{f}"),
                model: &model,
                settings: ev.settings.clone(),
                ranges: Some(design.ranges.clone()),
                min_radius: design.file.workspace.min_radius,
            };
            s_stats.push(design_stats(&c, cost_weights, n, seed)?);
            s_names.push(c.name.clone());
        }
        text.push_str(&format!(
            "\nsensitivity: the optimized design with actuator masses, rotor inertias and extra joint masses x0.7 and x1.3 (not re-optimized):\n{}",
            comparison_table(&s_names, &s_stats)
        ));
    }
    let mut figures = design_figures(&cases, &stats, cost_weights, 11)?;
    let history = OptimizationHistory {
        steps: result
            .steps
            .iter()
            .map(|s| StepHistory {
                name: s.name.clone(),
                iterations: s
                    .history
                    .iter()
                    .map(|r| artisan_report::IterationRow {
                        iter: r.iteration,
                        cost: r.cost,
                        violation: r.violation,
                        kkt: r.kkt,
                    })
                    .collect(),
            })
            .collect(),
    };
    if let Ok(f) = optimization_figure(&history) {
        figures.insert(0, f);
    }
    let parameters = design
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| artisan_report::ParameterRow {
            name: p.name.clone(),
            unit: p.unit.to_string(),
            before: result.start[i],
            after: result.end[i],
            bounds: Some((p.lower, p.upper)),
        })
        .collect();
    let settings = vec![
        (
            "design file".to_string(),
            design
                .path
                .as_ref()
                .map_or(String::new(), |p| p.display().to_string()),
        ),
        (
            "optimizer samples".to_string(),
            format!("{} Sobol points, seed {}", result.samples, result.seed),
        ),
        (
            "comparison samples".to_string(),
            format!("{n} Sobol points × 4 replicates, seed {seed}"),
        ),
        (
            "cost weights".to_string(),
            format!(
                "alpha = {:.4e}, {:.4e}, {:.4e}; w = {:.4e}, {:.4e}, {:.4e} ({})",
                result.calibration.alpha[0],
                result.calibration.alpha[1],
                result.calibration.alpha[2],
                result.calibration.w[0],
                result.calibration.w[1],
                result.calibration.w[2],
                result.calibration.source
            ),
        ),
        (
            "steps".to_string(),
            result
                .steps
                .iter()
                .map(|s| format!("{}: {} after {} iterations", s.name, s.status, s.iterations))
                .collect::<Vec<_>>()
                .join("; "),
        ),
    ];
    write_designs_report(
        out,
        format!("{}: design optimization", design.file.name),
        format!(
            "{}. The baselines, the preliminary design and the optimized one, each over its own \
             joint workspace (a) and over the wrist positions all reach (b), with ratios to the \
             first; the cost C = Σ wᵢ Cᵢ of SPEC §4 ({} form) minimized in {} SQP steps (SPEC \
             §6).",
            design.file.description.trim_end_matches('.'),
            form_name(design.file.cost.form),
            result.steps.len()
        ),
        &cases,
        &stats,
        crate::designs::comparison_tables(&names, &rows, Some((&statement, &pos_rows))),
        figures,
        parameters,
        settings,
    )?;
    Ok((
        text,
        rows,
        PositionComparison {
            statement,
            rows: pos_rows,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compositions_are_enumerated_in_order_and_counted() {
        assert_eq!(compositions(2, 4), 5);
        assert_eq!(compositions(3, 4), 15);
        assert_eq!(composition(2, 4, 0), Some(vec![4, 0]));
        assert_eq!(composition(2, 4, 4), Some(vec![0, 4]));
        assert_eq!(composition(2, 4, 5), None);
        let all: Vec<Vec<usize>> = (0..15).filter_map(|k| composition(3, 4, k)).collect();
        assert_eq!(all.len(), 15);
        assert!(all.iter().all(|c| c.iter().sum::<usize>() == 4));
        let mut dedup = all.clone();
        dedup.dedup();
        assert_eq!(dedup.len(), 15, "every composition once");
        assert_eq!(all[0], vec![4, 0, 0]);
        assert_eq!(all[14], vec![0, 0, 4]);
    }
}
