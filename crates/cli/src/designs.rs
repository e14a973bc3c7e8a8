//! Several designs side by side: each one's workspace statistics (the integrator over its own
//! joint box, SPEC §4-§5) and figures of its task map in the arm's vertical plane, into one
//! report. Shared by `optimize` (the start and the optimized design) and `compare`.

use crate::figures::{cdf_levels, command_line, design_figure_data, distributions, metric_rows};
use anyhow::Result;
use artisan_analysis::robot::{joint_domain, RobotIntegrand, TaskRegion};
use artisan_analysis::taskmap::{task_map, PlaneGrid, TaskMapOptions};
use artisan_dynamics::Model;
use artisan_opspace::{CostWeights, Settings};
use artisan_report::{
    acceleration_figure, conditioning_figure, distribution_figure, inertia_figure,
    AccelerationMeasure, Figure, ParameterRow, Report, Table,
};
use artisan_workspace::{integrate, Options, Sampler, Stats, Weight};
use std::path::Path;

/// One design of a comparison.
pub struct DesignCase<'a> {
    /// Its name in tables and legends.
    pub name: String,
    /// The chain.
    pub model: &'a Model,
    /// Metric settings (operational point, norm, ...).
    pub settings: Settings,
    /// Joint ranges to integrate over (`None`: the model's limits).
    pub ranges: Option<Vec<[f64; 2]>>,
    /// Minimum distance of the point from the shoulder, m (task-space factor).
    pub min_radius: Option<f64>,
}

/// The workspace statistics of a design: Sobol points `n` (seed `seed`), four replicates for
/// the error estimate, the SPEC weight, quantiles for the distribution figure.
pub fn design_stats(
    case: &DesignCase,
    cost_weights: CostWeights,
    n: u64,
    seed: u64,
) -> Result<Stats> {
    let model = case.model;
    let mut domain = joint_domain(model, true).map_err(crate::robot::input_error)?;
    if let Some(r) = &case.ranges {
        let (lo, hi): (Vec<f64>, Vec<f64>) = r.iter().map(|x| (x[0], x[1])).unzip();
        let mut d = artisan_workspace::Domain::new(lo, hi).map_err(crate::robot::input_error)?;
        for dim in 0..domain.dim() {
            if let Some(v) = domain.fixed_value(dim) {
                d = d.fix(dim, v).map_err(crate::robot::input_error)?;
            }
        }
        domain = d;
    }
    let mut f = RobotIntegrand::<3>::new(model, case.settings.clone(), cost_weights);
    f.region = case.min_radius.map(|r| TaskRegion {
        centre: artisan_analysis::positions::shoulder(model),
        min_radius: r,
        blend: 0.05,
    });
    let opts = Options {
        replicates: 4,
        quantiles: cdf_levels(),
        ..Options::default()
    };
    integrate(
        &domain,
        &Weight::default(),
        &Sampler::Sobol { n, seed },
        &f,
        &opts,
    )
    .map_err(crate::robot::input_error)
}

/// The figures of the designs (inertia, acceleration, conditioning from task maps on a
/// `grid`² plane grid; distributions from `stats`).
pub fn design_figures(
    cases: &[DesignCase],
    stats: &[Stats],
    cost_weights: CostWeights,
    grid: usize,
) -> Result<Vec<Figure>> {
    let draw = |e: artisan_report::Error| anyhow::anyhow!("{e}");
    let mut data = Vec::new();
    for c in cases {
        let g = PlaneGrid::arm_plane(c.model, &c.settings, grid);
        let map = task_map::<3>(
            c.model,
            &c.settings,
            &cost_weights,
            [0, 1, 2],
            &g,
            &TaskMapOptions::default(),
        )
        .map_err(crate::robot::input_error)?;
        data.push(design_figure_data(&c.name, c.model, &c.settings, &map)?);
    }
    let mut figures = vec![
        inertia_figure(&data).map_err(draw)?.0,
        acceleration_figure(&data, AccelerationMeasure::AMin)
            .map_err(draw)?
            .0,
        conditioning_figure(&data).map_err(draw)?,
    ];
    let named: Vec<(&str, &Stats)> = cases.iter().map(|c| c.name.as_str()).zip(stats).collect();
    let dists = distributions(&named);
    if !dists.is_empty() {
        figures.push(distribution_figure(&dists).map_err(draw)?);
    }
    Ok(figures)
}

/// Writes `report.html`, `report.md` and the figures of the designs into `dir`.
#[allow(clippy::too_many_arguments)]
pub fn write_designs_report(
    dir: &Path,
    title: String,
    summary: String,
    cases: &[DesignCase],
    stats: &[Stats],
    tables: Vec<Table>,
    mut figures: Vec<Figure>,
    parameters: Vec<ParameterRow>,
    settings: Vec<(String, String)>,
) -> Result<()> {
    let refs: Vec<&Stats> = stats.iter().collect();
    figures.retain(|f| !f.svg.is_empty());
    let report = Report {
        title,
        summary,
        designs: cases.iter().map(|c| c.name.clone()).collect(),
        parameters,
        statistics: metric_rows(&refs),
        statistics_note: "Weighted statistics over each design's own joint workspace with the \
                          weight w(q) of SPEC §4 (fresh Sobol points, 4 replicates); ∞ share: \
                          fraction of the weight where the metric is infinite (left out of its \
                          other statistics)."
            .into(),
        tables,
        figures,
        settings,
        command: command_line(),
    };
    artisan_report::write_report(dir, &report).map_err(|e| {
        anyhow::Error::new(crate::OutputError(std::io::Error::other(e.to_string())))
    })?;
    Ok(())
}

/// A comparison as a report table: one row per (label, unit, value per design), the values and
/// their ratios to the first design with four significant digits.
pub fn comparison_report_table(
    title: &str,
    note: String,
    names: &[String],
    rows: &[(String, String, Vec<f64>)],
) -> Table {
    let mut head = vec![String::new(), "unit".to_string()];
    head.extend(names.iter().cloned());
    head.extend(names.iter().skip(1).map(|n| format!("{n} / {}", names[0])));
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x:.4}")
        } else {
            "–".to_string()
        }
    };
    let mut cells = vec![head];
    for (label, unit, values) in rows {
        let mut r = vec![label.clone(), unit.clone()];
        r.extend(values.iter().map(|&v| num(v)));
        r.extend(values.iter().skip(1).map(|&v| num(v / values[0])));
        cells.push(r);
    }
    Table {
        title: title.to_string(),
        note,
        cells,
    }
}

/// The report tables of a comparison: (a) over each design's own joint workspace from
/// `rows` (one per design), and (b) over common positions when given (its statement, rows).
pub fn comparison_tables(
    names: &[String],
    rows: &[artisan_analysis::results::ComparisonRow],
    positions: Option<(&str, &[artisan_analysis::positions::PositionRow])>,
) -> Vec<Table> {
    use artisan_analysis::results::COMPARISON_ROWS;
    let a: Vec<(String, String, Vec<f64>)> = COMPARISON_ROWS
        .iter()
        .enumerate()
        .map(|(k, (label, metric, _))| {
            (
                label.to_string(),
                metric.def().unit.to_string(),
                rows.iter().map(|r| r.values[k]).collect(),
            )
        })
        .collect();
    let mut out = vec![comparison_report_table(
        "Comparison (a): each design over its own joint workspace",
        "SPEC §7 (a): the weighted statistics of the table above, with the ratios to the first \
         design."
            .into(),
        names,
        &a,
    )];
    if let Some((statement, rows)) = positions {
        let b: Vec<(String, String, Vec<f64>)> = rows
            .iter()
            .map(|r| (r.label.clone(), r.unit.clone(), r.values.clone()))
            .collect();
        out.push(comparison_report_table(
            "Comparison (b): common wrist positions",
            format!("SPEC §7 (b): {statement}."),
            names,
            &b,
        ));
    }
    out
}
