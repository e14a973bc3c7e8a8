//! `artisan-design analyze`: statistics of every metric over the joint workspace.

use crate::metrics::{MetricOptions, Task};
use crate::robot::{
    bad_input, check_chain_size, input_error, parse_list, require_torques, Numbers, RobotArgs,
};
use anyhow::Result;
use artisan_analysis::results::{metric_units, AnalyzeResult, JointBox};
use artisan_analysis::robot::{
    calibrated_cost_weights, first_joint_is_vertical, joint_domain, RobotIntegrand, TaskRegion,
};
use artisan_dynamics::Model;
use artisan_opspace::{CostWeights, Settings, METRICS};
use artisan_workspace::{integrate, Domain, Options, Sampler, Stats, Weight};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Sampling method.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Owen-scrambled Sobol points (seeded).
    Sobol,
    /// Tensor Gauss-Legendre (order = round(samples^(1/d))).
    Gauss,
    /// Plain Monte Carlo (seeded).
    Mc,
}

/// What the circles of the report's acceleration figure show.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Circles {
    /// a_min: the exact minimum available acceleration (acceleration polytope).
    AMin,
    /// σ_min(E0): the isotropic bound of the acceleration ellipsoid.
    SigmaMinE0,
}

/// Arguments of `analyze`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Operational point in the tip link's frame, metres.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_list, allow_hyphen_values = true, default_value = "0,0,0")]
    pub point: Numbers,
    /// Task: the point's position (m = 3) or the tip's pose (m = 6).
    #[arg(long, value_enum, default_value = "position")]
    pub task: Task,
    #[command(flatten)]
    pub metric: MetricOptions,
    /// Number of sample points per replicate (Gauss: about this many in total).
    #[arg(long, default_value_t = 16384)]
    pub samples: u64,
    /// Sampling method.
    #[arg(long, value_enum, default_value = "sobol")]
    pub method: Method,
    /// Seed of the scrambling (Sobol) or the random stream (Monte Carlo).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Independent replicates for the error estimate of the means (Sobol, Monte Carlo), at
    /// most 1024.
    #[arg(long, default_value_t = 4)]
    pub replicates: usize,
    /// Worker threads (default: all cores; at most 1024). The result is the same bit for bit.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Integrate over every joint, even a first joint whose axis is vertical.
    #[arg(long)]
    pub keep_vertical: bool,
    /// Weight w(q) = 1 instead of the SPEC's joint-limit and singularity relaxation.
    #[arg(long)]
    pub uniform_weight: bool,
    /// Keep the operational point at least this far (m) from the shoulder, the origin of the
    /// second joint's frame at q = 0 (task-space factor of the weight, blended over 5 cm).
    #[arg(long, value_name = "METRES")]
    pub min_radius: Option<f64>,
    /// Write the full result as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Also compute the task-space map in the arm's vertical plane (every configuration that
    /// reaches each grid point, the whole self-motion of a redundant arm) and write it as JSON.
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
    /// Grid points per side of the task-space map (2 to 201).
    #[arg(long, value_name = "N", default_value_t = 41, requires = "map")]
    pub map_grid: usize,
    /// Self-motion sampling step of the map and of the report's figures, rad (joint space;
    /// 0.001 to 1).
    #[arg(long, value_name = "RAD", default_value_t = 0.02)]
    pub map_step: f64,
    /// Write a report into this directory (created if missing): `report.html`, `report.md`
    /// and the SVG figures (inertia ellipses, acceleration, conditioning over a grid of
    /// positions in the arm's vertical plane; the workspace distributions).
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// Grid points per side of the report's figures.
    #[arg(long, value_name = "N", default_value_t = 15, requires = "report")]
    pub report_grid: usize,
    /// Radius of the circles of the report's acceleration figure.
    #[arg(long, value_enum, default_value = "a-min", requires = "report")]
    pub report_circles: Circles,
}

/// Upper bound of `--replicates`.
const MAX_REPLICATES: usize = 1024;
/// Upper bound of `--threads`.
const MAX_THREADS: usize = 1024;
/// Upper bound of `--map-grid` (201² points, 24 times the default's).
const MAX_MAP_GRID: usize = 201;
/// Range of `--map-step`, rad: a walk takes at most 5000 steps, and each step checks the
/// family traced so far, so a tiny step would run without end.
const MIN_MAP_STEP: f64 = 1e-3;
const MAX_MAP_STEP: f64 = 1.0;

/// The metric settings, the domain and the sampler of an analysis.
struct Plan {
    settings: Settings,
    domain: Domain,
    sampler: Sampler,
    weight: Weight,
    region: Option<TaskRegion>,
}

fn plan(args: &AnalyzeArgs, model: &Model) -> Result<Plan> {
    let p = &args.point.0;
    if p.len() != 3 {
        return bad_input(format!("--point takes 3 numbers, got {}", p.len()));
    }
    let (settings, _) = args.metric.settings([p[0], p[1], p[2]])?;
    let m = match args.task {
        Task::Position => 3,
        Task::Pose => 6,
    };
    if m > model.nq() {
        return bad_input(format!(
            "--task {} has {m} dimensions but the chain to `{}` has only {} joints: no \
             configuration has an operational-space inertia",
            format!("{:?}", args.task).to_lowercase(),
            model.tip_link(),
            model.nq()
        ));
    }
    require_torques(model, &args.robot.robot)?;
    check_chain_size(model, &args.robot.robot, Some(m))?;
    let domain = joint_domain(model, !args.keep_vertical).map_err(input_error)?;
    let free = domain.free_dims().len();
    if args.samples == 0 || args.replicates == 0 {
        return bad_input("--samples and --replicates must be at least 1");
    }
    // Bounds that keep a typo from exhausting memory or threads (each replicate holds its own
    // accumulators; each thread its own scratch).
    if args.replicates > MAX_REPLICATES {
        return bad_input(format!("--replicates must be at most {MAX_REPLICATES}"));
    }
    if args.threads.is_some_and(|t| t > MAX_THREADS) {
        return bad_input(format!("--threads must be at most {MAX_THREADS}"));
    }
    // Everything the map and the output files need is checked before the (long) run.
    if args.map.is_some() {
        if args.task != Task::Position {
            return bad_input("--map needs --task position (maps are of the point's position)");
        }
        if !(2..=MAX_MAP_GRID).contains(&args.map_grid) {
            return bad_input(format!(
                "--map-grid {} must be in 2..={MAX_MAP_GRID}",
                args.map_grid
            ));
        }
    }
    if args.report.is_some() {
        if args.task != Task::Position {
            return bad_input(
                "--report needs --task position (its figures are of the point's position)",
            );
        }
        if !(2..=101).contains(&args.report_grid) {
            return bad_input("--report-grid must be between 2 and 101");
        }
    }
    if (args.map.is_some() || args.report.is_some())
        && !(MIN_MAP_STEP..=MAX_MAP_STEP).contains(&args.map_step)
    {
        return bad_input(format!(
            "--map-step {} must be in [{MIN_MAP_STEP}, {MAX_MAP_STEP}] rad",
            args.map_step
        ));
    }
    if let Some(dir) = &args.report {
        if dir.exists() && !dir.is_dir() {
            return bad_input(format!("--report {}: not a directory", dir.display()));
        }
        let parent = dir.parent().filter(|d| !d.as_os_str().is_empty());
        if parent.is_some_and(|d| !d.is_dir()) {
            return bad_input(format!(
                "{}: the directory {} does not exist",
                dir.display(),
                parent.unwrap().display()
            ));
        }
    }
    for path in [&args.json, &args.map].into_iter().flatten() {
        crate::output::check_writable(path)?;
    }
    let sampler = match args.method {
        Method::Sobol => Sampler::Sobol {
            n: args.samples,
            seed: args.seed,
        },
        Method::Mc => Sampler::monte_carlo(args.samples, args.seed),
        Method::Gauss => {
            let order = (args.samples as f64)
                .powf(1.0 / free as f64)
                .round()
                .max(1.0) as usize;
            Sampler::gauss_legendre(order)
        }
    };
    let weight = if args.uniform_weight {
        Weight::uniform()
    } else {
        Weight::default()
    };
    let region = match args.min_radius {
        Some(r) if (0.0..=1e6).contains(&r) => Some(TaskRegion {
            centre: artisan_analysis::positions::shoulder(model),
            min_radius: r,
            blend: 0.05,
        }),
        Some(r) => return bad_input(format!("--min-radius {r} must be a distance in [0, 1e6] m")),
        None => None,
    };
    Ok(Plan {
        settings,
        domain,
        sampler,
        weight,
        region,
    })
}

fn run_integral<const M: usize>(
    model: &Model,
    plan: &Plan,
    cost_weights: CostWeights,
    opts: &Options<'_>,
) -> Result<Stats> {
    let mut f = RobotIntegrand::<M>::new(model, plan.settings.clone(), cost_weights);
    f.region = plan.region;
    integrate(&plan.domain, &plan.weight, &plan.sampler, &f, opts).map_err(input_error)
}

/// Runs `analyze`; returns whether the run was complete (not cancelled).
pub fn run(args: &AnalyzeArgs) -> Result<bool> {
    let (_, model) = args.robot.model()?;
    let plan = plan(args, &model)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| input_error(format!("cannot start {:?} threads: {e}", args.threads)))?;
    let started = Instant::now();
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    let shown = AtomicBool::new(false);
    let tty = std::io::stderr().is_terminal();
    let progress = |done: u64, total: u64| {
        if tty && started.elapsed().as_secs_f64() > 1.0 && !shown.swap(true, Ordering::Relaxed) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} configurations, {eta} left")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
        }
        bar.set_length(total);
        bar.set_position(done);
    };
    let opts = Options {
        pool: Some(&pool),
        cancel: Some(&crate::interrupt::CANCEL),
        progress: Some(&progress),
        replicates: if matches!(args.method, Method::Gauss) {
            1
        } else {
            args.replicates
        },
        // The report's distribution figure needs more quantile levels; the JSON keeps the
        // first two, so that it is the same with or without --report.
        quantiles: if args.report.is_some() {
            [vec![0.05, 0.95], crate::figures::cdf_levels()].concat()
        } else {
            vec![0.05, 0.95]
        },
        ..Options::default()
    };
    let given = args.metric.alpha.is_some() || args.metric.weights.is_some();
    let integral = |cost_weights: CostWeights| {
        crate::interrupt::cancellable(|| match args.task {
            Task::Position => run_integral::<3>(&model, &plan, cost_weights, &opts),
            Task::Pose => run_integral::<6>(&model, &plan, cost_weights, &opts),
        })
    };
    let (cost_weights, switched_off, calibrated, calibration) = if given {
        (args.metric.settings([0.0; 3])?.1, vec![], false, None)
    } else {
        let stats = integral(CostWeights::default())?;
        let (w, off) = calibrated_cost_weights(&stats);
        (w, off, true, Some(stats))
    };
    let (stats, cost_weights, calibrated) = match calibration {
        // Interrupted in the calibration pass: its partial statistics are those of every
        // metric, the costs with α = w = 1.
        Some(stats) if crate::interrupt::cancelled() => {
            eprintln!("interrupted in the calibration pass: cost terms with alpha = w = 1");
            (stats, CostWeights::default(), false)
        }
        _ => (integral(cost_weights)?, cost_weights, calibrated),
    };
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    print_table(
        &model,
        args,
        &plan,
        &stats,
        &cost_weights,
        calibrated,
        &switched_off,
        elapsed,
    )?;
    if let Some(path) = &args.json {
        let mut stats = stats.clone();
        for m in &mut stats.metrics {
            m.quantiles.truncate(2);
        }
        let out = AnalyzeResult {
            robot: model.name().to_string(),
            tip: model.tip_link().to_string(),
            joints: model.joints().iter().map(|j| j.name.clone()).collect(),
            task: format!("{:?}", args.task).to_lowercase(),
            settings: plan.settings.clone(),
            cost_weights,
            cost_weights_calibrated: calibrated,
            cost_terms_switched_off: switched_off.iter().map(|s| s.to_string()).collect(),
            weight: plan.weight.clone(),
            task_region: plan.region,
            domain: JointBox {
                lower: plan.domain.lower().to_vec(),
                upper: plan.domain.upper().to_vec(),
            },
            units: metric_units(),
            stats,
        };
        // Through a `Value`: its keys are sorted at every level.
        let text = serde_json::to_string_pretty(&serde_json::to_value(&out)?)?;
        crate::output::write_atomic(path, (text + "\n").as_bytes())?;
        eprintln!("wrote {}", path.display());
    }
    if stats.partial {
        eprintln!(
            "interrupted: the statistics above are partial ({} of {} samples)",
            stats.n_samples, stats.n_requested
        );
        return Ok(false);
    }
    if let Some(path) = &args.map {
        return write_map(args, &model, &plan, &cost_weights, &pool, path);
    }
    if let Some(dir) = &args.report {
        write_report(
            args,
            &model,
            &plan,
            &stats,
            &cost_weights,
            calibrated,
            &pool,
            dir,
        )?;
    }
    Ok(true)
}

/// The task-space map (position task only), its summary on stdout and the JSON file.
fn write_map(
    args: &AnalyzeArgs,
    model: &Model,
    plan: &Plan,
    cost_weights: &CostWeights,
    pool: &rayon::ThreadPool,
    path: &std::path::Path,
) -> Result<bool> {
    use artisan_analysis::taskmap::{task_map_cancellable, Pick, PlaneGrid, TaskMapOptions};
    // (--task, --map-grid and --map-step were checked by `plan`.)
    let grid = PlaneGrid::arm_plane(model, &plan.settings, args.map_grid);
    let options = TaskMapOptions {
        self_motion_step: args.map_step,
        ..TaskMapOptions::default()
    };
    let started = Instant::now();
    let map = crate::interrupt::cancellable(|| {
        pool.install(|| {
            task_map_cancellable::<3>(
                model,
                &plan.settings,
                cost_weights,
                [0, 1, 2],
                &grid,
                &options,
                Some(&crate::interrupt::CANCEL),
            )
        })
    })
    .map_err(input_error)?;
    let Some(map) = map else {
        eprintln!("interrupted during the task-space map: the statistics above are complete, the map was not written");
        return Ok(false);
    };
    eprintln!(
        "task-space map computed in {:.2} s",
        started.elapsed().as_secs_f64()
    );
    outln!(
        "\ntask-space map, {}×{} grid in the arm's vertical plane: {} of {} points reachable",
        grid.nu,
        grid.nv,
        map.n_reachable,
        map.points.len()
    );
    outln!("{}", map.accuracy.statement);
    outln!(
        "\n{:<24} {:>14} {:>14} {:>14}   (mean over reachable positions of the value over the self-motion)",
        "metric", "smallest", "mean", "largest"
    );
    for name in [
        "norm_Lambda",
        "mean_effective_inertia",
        "kappa_Lambda",
        "a_min",
        "kappa_E0",
        "C",
    ] {
        let Some(k) = map.metric_index(name) else {
            continue;
        };
        let cell = |p| {
            map.position_average(k, p)
                .map_or("-".to_string(), |(v, _)| fmt(v))
        };
        outln!(
            "{:<24} {:>14} {:>14} {:>14}",
            name,
            cell(Pick::Min),
            cell(Pick::Mean),
            cell(Pick::Max)
        );
    }
    let text = serde_json::to_string(&map)?;
    crate::output::write_atomic(path, (text + "\n").as_bytes())?;
    eprintln!("wrote {}", path.display());
    Ok(true)
}

/// The report of one robot: figures of its task map in the arm's vertical plane
/// (`--report-grid`² points) and of its workspace statistics, `report.html` and `report.md`.
#[allow(clippy::too_many_arguments)]
fn write_report(
    args: &AnalyzeArgs,
    model: &Model,
    plan: &Plan,
    stats: &Stats,
    cost_weights: &CostWeights,
    calibrated: bool,
    pool: &rayon::ThreadPool,
    dir: &std::path::Path,
) -> Result<()> {
    use crate::figures::{command_line, design_figure_data, distributions, metric_rows};
    use artisan_analysis::taskmap::{task_map, PlaneGrid, TaskMapOptions};
    use artisan_report::{
        acceleration_figure, conditioning_figure, distribution_figure, inertia_figure,
        AccelerationMeasure, Report,
    };
    let grid = PlaneGrid::arm_plane(model, &plan.settings, args.report_grid);
    let options = TaskMapOptions {
        self_motion_step: args.map_step,
        ..TaskMapOptions::default()
    };
    let started = Instant::now();
    let map = pool
        .install(|| {
            task_map::<3>(
                model,
                &plan.settings,
                cost_weights,
                [0, 1, 2],
                &grid,
                &options,
            )
        })
        .map_err(input_error)?;
    let name = model.name().to_string();
    let data = design_figure_data(&name, model, &plan.settings, &map)?;
    let designs = std::slice::from_ref(&data);
    let draw = |e: artisan_report::Error| anyhow::anyhow!("{e}");
    let mut figures = vec![
        inertia_figure(designs).map_err(draw)?.0,
        acceleration_figure(
            designs,
            match args.report_circles {
                Circles::AMin => AccelerationMeasure::AMin,
                Circles::SigmaMinE0 => AccelerationMeasure::SigmaMinE0,
            },
        )
        .map_err(draw)?
        .0,
        conditioning_figure(designs).map_err(draw)?,
    ];
    let dists = distributions(&[(&name, stats)]);
    if !dists.is_empty() {
        figures.push(distribution_figure(&dists).map_err(draw)?);
    }
    let free: Vec<&str> = stats
        .free_dims
        .iter()
        .map(|&d| model.joints()[d].name.as_str())
        .collect();
    let mut settings = vec![
        ("robot".to_string(), args.robot.robot.display().to_string()),
        (
            "tip link, operational point".to_string(),
            format!(
                "{}, ({}, {}, {}) m in its frame",
                model.tip_link(),
                plan.settings.point[0],
                plan.settings.point[1],
                plan.settings.point[2]
            ),
        ),
        (
            "joints".to_string(),
            model
                .joints()
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        ),
        ("integrated over".to_string(), free.join(", ")),
        (
            "sampler".to_string(),
            format!(
                "{:?}, {} replicate(s), {} samples in all, {} with w > 0",
                stats.sampler,
                if args.method == Method::Gauss {
                    1
                } else {
                    args.replicates
                },
                stats.n_samples,
                stats.n_positive
            ),
        ),
        (
            "weight w(q)".to_string(),
            serde_json::to_string(&plan.weight)?,
        ),
        (
            "task region".to_string(),
            serde_json::to_string(&plan.region)?,
        ),
        (
            "metric settings".to_string(),
            serde_json::to_string(&plan.settings)?,
        ),
        (
            "cost weights".to_string(),
            format!(
                "alpha = {} kg, {} s²/m, {} s²/m; w = {} 1/kg, {} m/s², {} m/s²{}",
                fmt_sig(cost_weights.alpha[0]),
                fmt_sig(cost_weights.alpha[1]),
                fmt_sig(cost_weights.alpha[2]),
                fmt_sig(cost_weights.w[0]),
                fmt_sig(cost_weights.w[1]),
                fmt_sig(cost_weights.w[2]),
                if calibrated {
                    " (balanced at this design, SPEC §4)"
                } else {
                    ""
                }
            ),
        ),
        (
            "figure grid".to_string(),
            format!(
                "{} × {} positions in the plane y = {} m (world x–z), {} reachable",
                grid.nu, grid.nv, grid.origin[1], map.n_reachable
            ),
        ),
        (
            "configurations per position".to_string(),
            map.accuracy.statement.clone(),
        ),
    ];
    settings.retain(|(_, v)| !v.is_empty());
    let report = Report {
        title: format!("{name}: inertial and acceleration characteristics"),
        summary: format!(
            "{name} to `{}` ({} joints), operational point's position (m = 3). The statistics              are over the joint workspace with the weight w(q) of SPEC §4; the figures are              over a grid of operational-point positions in the arm's vertical plane, with              every configuration that reaches each position.",
            model.tip_link(),
            model.nq()
        ),
        designs: vec![name.clone()],
        parameters: Vec::new(),
        statistics: metric_rows(&[stats]),
        statistics_note: format!(
            "Weighted statistics over the joint workspace ({}); ∞ share: fraction of the              weight where the metric is infinite (left out of its other statistics).",
            free.join(", ")
        ),
        tables: Vec::new(),
        figures,
        settings,
        command: command_line(),
    };
    artisan_report::write_report(dir, &report).map_err(|e| {
        anyhow::Error::new(crate::OutputError(std::io::Error::other(e.to_string())))
    })?;
    eprintln!(
        "report written to {} in {:.2} s",
        dir.join("report.html").display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Four significant digits (scientific notation).
fn fmt_sig(x: f64) -> String {
    format!("{x:.4e}")
}

fn fmt(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:.5}")
    }
}

#[allow(clippy::too_many_arguments)]
fn print_table(
    model: &Model,
    args: &AnalyzeArgs,
    plan: &Plan,
    stats: &Stats,
    cost_weights: &CostWeights,
    calibrated: bool,
    off: &[&str],
    elapsed: f64,
) -> anyhow::Result<()> {
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    outln!(
        "{} to `{}`: {} joints ({}), task {:?}",
        model.name(),
        model.tip_link(),
        model.nq(),
        names.join(", "),
        args.task
    );
    let (lo, hi) = model.limits();
    for d in &stats.dropped {
        if lo[d.index] == hi[d.index] {
            outln!(
                "{} has equal lower and upper limits: it cannot move and is held at {}",
                names[d.index],
                d.value
            );
        } else if d.index == 0 && first_joint_is_vertical(model) {
            outln!(
                "{} turns about the vertical: no metric depends on it, so it is integrated out (held at {})",
                names[0], d.value
            );
        }
    }
    for &d in &stats.free_dims {
        outln!(
            "  {:<12} [{:.4}, {:.4}]",
            names[d],
            plan.domain.lower()[d],
            plan.domain.upper()[d]
        );
    }
    outln!(
        "{:?}, {} samples ({} with w > 0, {} left out), weighted fraction of the box {:.3}",
        stats.sampler,
        stats.n_samples,
        stats.n_positive,
        stats.n_excluded,
        stats.mean_weight
    );
    eprintln!("computed in {elapsed:.2} s");
    outln!(
        "cost weights{}: alpha = {:.4e}, {:.4e}, {:.4e}; w = {:.4e}, {:.4e}, {:.4e}",
        if calibrated {
            " (balanced at this design, SPEC §4)"
        } else {
            ""
        },
        cost_weights.alpha[0],
        cost_weights.alpha[1],
        cost_weights.alpha[2],
        cost_weights.w[0],
        cost_weights.w[1],
        cost_weights.w[2]
    );
    if !off.is_empty() {
        outln!(
            "switched off: {} (a half of the term is not finite over the workspace)",
            off.join(", ")
        );
    }
    outln!(
        "\n{:<24} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>9} {:>11} {:>8}",
        "metric",
        "mean",
        "± error",
        "median",
        "min",
        "max",
        "std",
        "std/mean",
        "unit",
        "inf %"
    );
    for (m, d) in stats.metrics.iter().zip(METRICS.iter()) {
        outln!(
            "{:<24} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>9} {:>11} {:>8.2}",
            m.name,
            fmt(m.mean),
            m.error.map_or("-".into(), fmt),
            fmt(m.median),
            fmt(m.min),
            fmt(m.max),
            fmt(m.std),
            fmt(m.cv),
            d.unit,
            100.0 * m.nonfinite_fraction
        );
    }
    Ok(())
}
