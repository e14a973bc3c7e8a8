//! From a model's task map and workspace statistics to the plain data of `artisan-report`.

use artisan_analysis::taskmap::{figure_points, plane_posture, sample_postures, TaskMap};
use artisan_dynamics::Model;
use artisan_opspace::{metric, Settings, METRICS};
use artisan_report::{
    DesignDistribution, DesignFigureData, Ellipse2, MetricDistribution, MetricRow, MetricSummary,
    PositionSample, Samples,
};
use artisan_workspace::Stats;

/// The quantile levels asked of the integrator for the distribution figure: 0.005, then
/// 0.01 to 0.99 in steps of 0.01, then 0.995.
pub fn cdf_levels() -> Vec<f64> {
    let mut v = vec![0.005];
    v.extend((1..100).map(|k| k as f64 / 100.0));
    v.push(0.995);
    v
}

/// The metrics drawn in the distribution figure.
pub const DISTRIBUTION_METRICS: [&str; 6] = [
    "norm_Lambda",
    "mean_effective_inertia",
    "kappa_Lambda",
    "a_min",
    "sigma_min_E0",
    "kappa_E0",
];

/// The figure data of one design from its task map (position task, rows 0-2, computed with
/// the default extreme metric `norm_Lambda`): at each reachable grid point the inertia
/// ellipses of the configurations with the largest and smallest ‖Λ‖, and the best a_min,
/// σ_min(E0) and κ(E0) over the configurations; stick figures from [`sample_postures`].
pub fn design_figure_data(
    name: &str,
    model: &Model,
    settings: &Settings,
    map: &TaskMap,
) -> anyhow::Result<DesignFigureData> {
    let points = figure_points::<3>(model, settings, [0, 1, 2], map)?;
    let positions = map
        .points
        .iter()
        .zip(points)
        .filter(|(p, _)| p.reachable)
        .map(|(_, f)| PositionSample {
            x: f.plane,
            ellipse_max: f.shape_max.and_then(Ellipse2::from_shape),
            ellipse_min: f.shape_min.and_then(Ellipse2::from_shape),
            a_min: f.a_min,
            sigma_min_e0: f.sigma_min_e0,
            kappa_e0: f.kappa_e0,
            cannot_hold: f.cannot_hold,
        })
        .collect();
    let stick_postures = sample_postures(map)
        .iter()
        .map(|q| plane_posture(model, settings, &map.grid, q))
        .collect();
    let selection = if map.accuracy.redundancy > 0 {
        "at each position the best configuration of the sampled self-motion: largest a_min and \
         σ_min(E0), smallest κ(E0)"
    } else {
        "at each position the best IK branch: largest a_min and σ_min(E0), smallest κ(E0)"
    };
    Ok(DesignFigureData {
        name: name.to_string(),
        stick_postures,
        positions,
        selection: selection.to_string(),
    })
}

/// One statistics row per metric of `stats` (all designs in `stats`, in order), with the units
/// of [`METRICS`].
pub fn metric_rows(stats: &[&Stats]) -> Vec<MetricRow> {
    METRICS
        .iter()
        .map(|d| MetricRow {
            metric: d.name.to_string(),
            unit: d.unit.to_string(),
            values: stats
                .iter()
                .map(|s| {
                    s.metric(d.name).map(|m| MetricSummary {
                        mean: m.mean,
                        median: m.median,
                        min: m.min,
                        max: m.max,
                        std: m.std,
                        cv: m.cv,
                        infinite_fraction: m.nonfinite_fraction,
                    })
                })
                .collect(),
        })
        .collect()
}

/// The distributions of [`DISTRIBUTION_METRICS`] from each design's weighted quantiles (the
/// levels of [`cdf_levels`] must be among those computed).
pub fn distributions(designs: &[(&str, &Stats)]) -> Vec<MetricDistribution> {
    let levels = cdf_levels();
    DISTRIBUTION_METRICS
        .iter()
        .filter_map(|name| {
            let unit = metric(name)?.unit;
            let designs: Vec<DesignDistribution> = designs
                .iter()
                .filter_map(|(d, s)| {
                    let m = s.metric(name)?;
                    // The quantiles (of the finite values), closed by the extremes.
                    let mut q = vec![(0.0, m.min)];
                    q.extend(
                        m.quantiles
                            .iter()
                            .filter(|q| levels.iter().any(|l| (l - q.p).abs() < 1e-12))
                            .map(|q| (q.p, q.value)),
                    );
                    q.push((1.0, m.max));
                    Some(DesignDistribution {
                        design: d.to_string(),
                        samples: Samples::Quantiles(q),
                        infinite_fraction: m.nonfinite_fraction,
                    })
                })
                .collect();
            (!designs.is_empty()).then(|| MetricDistribution {
                metric: name.to_string(),
                unit: unit.to_string(),
                designs,
            })
        })
        .collect()
}

/// The command line that ran this process, as `artisan-design ARGS` (shell-quoted).
pub fn command_line() -> String {
    let quote = |a: String| {
        if !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.,/=:+".contains(c))
        {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    };
    std::iter::once("artisan-design".to_string())
        .chain(std::env::args().skip(1).map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}
