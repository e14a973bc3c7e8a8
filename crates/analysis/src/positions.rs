//! Designs compared over a common grid of operational-point positions (SPEC §7 (b)).
//!
//! Each design's positions are taken relative to its shoulder, in its own vertical arm plane:
//! point (s, t) of the grid is the world point `shoulder + s x̂ + t ẑ` in the plane y = y0 that
//! holds the operational point at q = 0 (see [`arm_frame`]). At each position every
//! configuration that reaches it is found ([`reaching_configurations`]: the IK branches of a
//! non-redundant arm, the sampled self-motion of a redundant one) and its metrics evaluated at
//! zero velocity. A configuration counts when it is not singular and its kinematic
//! conditioning r(q) = 1/κ(WJ) is at least the weight's r_lo (the dead zone of SPEC §4, the
//! same rule that weights the joint-space comparison). Per position and metric the best, the
//! mean and the worst value over those configurations are kept (best = smallest for inertia
//! and condition numbers, largest for the available acceleration), each metric on its own.
//! A position is common when every design has, there, a finite value of every compared
//! metric and it is at least `min_radius` from the design's [`shoulder`].

use crate::robot::{rest_value, robot_request};
use crate::taskmap::{metric_index, reach_bound, reaching_configurations, TaskMapOptions};
use artisan_dynamics::{forward_kinematics, Data, Model};
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings, METRICS};
use rayon::prelude::*;

/// The compared metrics (names of the integrator's table) and whether larger is better.
pub const COMPARED: [(&str, bool); 4] = [
    ("mean_effective_inertia", false),
    ("a_min", true),
    ("kappa_E0", false),
    ("kappa_Lambda", false),
];

/// Which configuration of a position a value comes from.
pub const PICKS: [&str; 3] = ["best", "mean", "worst"];

/// Options of [`common_positions`].
#[derive(Debug, Clone, PartialEq)]
pub struct PositionOptions {
    /// Grid points per side (the grid spans ±1.02 × the largest reach bound about the
    /// shoulder, both ends included).
    pub n: usize,
    /// Positions closer to the shoulder than this are left out, m.
    pub min_radius: Option<f64>,
    /// A configuration with r(q) = σ_min/σ_max(WJ) below this does not count.
    pub r_lo: f64,
    /// IK seeds and self-motion sampling.
    pub task_map: TaskMapOptions,
}

impl Default for PositionOptions {
    fn default() -> Self {
        PositionOptions {
            n: 21,
            min_radius: None,
            r_lo: artisan_workspace::ConditioningBand::default().r_lo,
            task_map: TaskMapOptions::default(),
        }
    }
}

/// Best, mean and worst of one metric over the counted configurations of a position.
pub type Summary = [f64; 3];

/// The shoulder: the world origin of the second joint's frame (the first's for a one-joint
/// chain) at q = 0, each joint clamped into its limits, m. The minimum-radius rule of every
/// comparison and of the design study measures from it.
pub fn shoulder(model: &Model) -> [f64; 3] {
    shoulder_of(model, &at_rest(model))
}

fn shoulder_of(model: &Model, rest: &Data) -> [f64; 3] {
    rest.bodies[1.min(model.nq().saturating_sub(1))]
        .translation
        .into()
}

/// The forward kinematics at q = 0 with each joint clamped into its limits.
fn at_rest(model: &Model) -> Data {
    let q: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| rest_value(j.lower, j.upper))
        .collect();
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q);
    data
}

/// The world frame of a design's grid: the x and z of its [`shoulder`] and the world y of
/// the operational point at q = 0, which fixes the vertical arm plane, m.
pub fn arm_frame(model: &Model, settings: &Settings) -> [f64; 3] {
    let rest = at_rest(model);
    let s = shoulder_of(model, &rest);
    let (p, _) = artisan_dynamics::operational_frame(model, &rest, &settings.point.into());
    [s[0], p.y, s[2]]
}

/// Best, mean, worst of each of [`COMPARED`] over the counted configurations that reach
/// `target` (world, m); `None` for a metric without a finite value there.
///
/// # Errors
/// Invalid task-map options.
pub fn position_summary(
    model: &Model,
    settings: &Settings,
    target: [f64; 3],
    options: &PositionOptions,
    scratch: &mut (Data, Metrics<f64, 3>),
) -> artisan_workspace::Result<[Option<Summary>; 4]> {
    let fam = reaching_configurations::<3>(model, settings, [0, 1, 2], target, &options.task_map)?;
    let idx = COMPARED.map(|(name, _)| metric_index(name).expect("a metric of the table"));
    let kappa_j = metric_index("kappa_J").expect("a metric of the table");
    let qd = vec![0.0; model.nq()];
    let weights = CostWeights::default();
    // (best, sum, worst, count) per metric.
    let mut acc = [(f64::NAN, 0.0, f64::NAN, 0usize); 4];
    for q in fam.configs() {
        let (data, m) = scratch;
        evaluate(model, data, m, settings, &weights, q, &qd, robot_request());
        if m.flags.is_singular() || METRICS[kappa_j].value(m) * options.r_lo > 1.0 {
            continue;
        }
        for (a, (&k, (_, larger))) in acc.iter_mut().zip(idx.iter().zip(COMPARED)) {
            let x = METRICS[k].value(m);
            if !x.is_finite() {
                continue;
            }
            let better = |x: f64, y: f64| if larger { x > y } else { x < y };
            if a.3 == 0 || better(x, a.0) {
                a.0 = x;
            }
            if a.3 == 0 || better(a.2, x) {
                a.2 = x;
            }
            a.1 += x;
            a.3 += 1;
        }
    }
    Ok(acc.map(|(b, s, w, n)| (n > 0).then(|| [b, s / n as f64, w])))
}

/// One design's summaries at every grid point (grid order, u = s fastest).
pub type DesignPositions = Vec<[Option<Summary>; 4]>;

/// The grid (in-plane coordinates about the shoulder, m) and the summaries of each design.
#[derive(Debug, Clone)]
pub struct CommonPositions {
    /// In-plane coordinates (s, t) of every grid point, m.
    pub plane: Vec<[f64; 2]>,
    /// Per design, per grid point.
    pub designs: Vec<DesignPositions>,
    /// The grid points every design reaches (see the module documentation).
    pub common: Vec<usize>,
    /// Half-width of the grid, m.
    pub half_width: f64,
}

/// Evaluates every design (model, settings) over the common grid (see the module
/// documentation). Runs on the current rayon pool; deterministic for any thread count.
///
/// # Errors
/// Invalid options.
pub fn common_positions(
    designs: &[(&Model, Settings)],
    options: &PositionOptions,
) -> artisan_workspace::Result<CommonPositions> {
    let n = options.n.max(1);
    let half = 1.02
        * designs
            .iter()
            .map(|(m, s)| reach_bound(m, s))
            .fold(0.0, f64::max);
    let coord = |k: usize| {
        if n == 1 {
            0.0
        } else {
            -half + 2.0 * half * (k as f64 / (n - 1) as f64)
        }
    };
    let plane: Vec<[f64; 2]> = (0..n * n).map(|k| [coord(k % n), coord(k / n)]).collect();
    // Designs in order, each only where all before it reach (a point one misses is not
    // common, whatever the others give there).
    let mut open = vec![true; plane.len()];
    let mut out = Vec::new();
    for (model, settings) in designs {
        let f = arm_frame(model, settings);
        let sh = shoulder(model);
        let reach = reach_bound(model, settings);
        let base = model
            .joints()
            .first()
            .map_or([0.0; 3], |j| j.origin_translation.into());
        let points: artisan_workspace::Result<DesignPositions> = plane
            .par_iter()
            .zip(&open)
            .map_init(
                || (Data::new(model), Metrics::<f64, 3>::new(model)),
                |scratch, (&[s, t], &open)| {
                    let target = [f[0] + s, f[1], f[2] + t];
                    let dist = |c: [f64; 3]| {
                        (0..3)
                            .map(|a| (target[a] - c[a]).powi(2))
                            .sum::<f64>()
                            .sqrt()
                    };
                    let near = options.min_radius.is_some_and(|r| dist(sh) < r);
                    if !open || near || dist(base) > reach {
                        return Ok([None; 4]);
                    }
                    position_summary(model, settings, target, options, scratch)
                },
            )
            .collect();
        let points = points?;
        for (o, p) in open.iter_mut().zip(&points) {
            *o &= p.iter().all(Option::is_some);
        }
        out.push(points);
    }
    let common = (0..plane.len()).filter(|&k| open[k]).collect();
    Ok(CommonPositions {
        plane,
        designs: out,
        common,
        half_width: half,
    })
}

/// A row of the comparison over the common positions.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PositionRow {
    /// What the row shows, with the configuration it picks ("best", "mean", "worst").
    pub label: String,
    /// Unit.
    pub unit: String,
    /// One value per design.
    pub values: Vec<f64>,
}

/// The rows of SPEC §7 over the common positions, for each pick: the mean over positions of
/// the mean effective inertia, of a_min (and its minimum), of κ(E0) (and its std/mean over
/// positions), of κ(Λ).
pub fn position_rows(c: &CommonPositions) -> Vec<PositionRow> {
    // (label, unit, metric of COMPARED, statistic over positions)
    type Stat = fn(&[f64]) -> f64;
    let mean: Stat = |v| v.iter().sum::<f64>() / v.len() as f64;
    let min: Stat = |v| v.iter().copied().fold(f64::INFINITY, f64::min);
    let cv: Stat = |v| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64;
        var.sqrt() / m
    };
    let rows: [(&str, &str, usize, Stat); 6] = [
        ("mean effective inertia, mean", "kg", 0, mean),
        ("a_min, mean", "m/s²", 1, mean),
        ("a_min, minimum", "m/s²", 1, min),
        ("kappa_E0, mean", "1", 2, mean),
        ("kappa_E0, std/mean", "1", 2, cv),
        ("kappa_Lambda, mean", "1", 3, mean),
    ];
    let mut out = Vec::new();
    for (label, unit, metric, stat) in rows {
        for (p, pick) in PICKS.iter().enumerate() {
            let values = c
                .designs
                .iter()
                .map(|d| {
                    let v: Vec<f64> = c
                        .common
                        .iter()
                        .filter_map(|&k| d[k][metric].map(|s| s[p]))
                        .collect();
                    if v.is_empty() {
                        f64::NAN
                    } else {
                        stat(&v)
                    }
                })
                .collect();
            out.push(PositionRow {
                label: format!("{label} ({pick})"),
                unit: unit.to_string(),
                values,
            });
        }
    }
    out
}

/// The table of [`position_rows`] with ratios to the first design.
pub fn position_table(names: &[String], c: &CommonPositions, rows: &[PositionRow]) -> String {
    let head = format!("(b) {} common positions", c.common.len());
    let rows: Vec<(&str, &str, &[f64])> = rows
        .iter()
        .map(|r| (r.label.as_str(), r.unit.as_str(), r.values.as_slice()))
        .collect();
    crate::results::ratio_table(&head, 37, names, &rows)
}

/// What the comparison over positions is, in words (grid, rules, sampling).
pub fn position_statement(c: &CommonPositions, options: &PositionOptions) -> String {
    format!(
        "{} of {} points of a {n}×{n} grid over ±{:.3} m about each design's shoulder in its \
         vertical arm plane are reached by every design{}; best / mean / worst: per metric, \
         over the configurations reaching the position (IK branches, or the self-motion \
         sampled every {} rad) with r(q) ≥ {}",
        c.common.len(),
        c.plane.len(),
        c.half_width,
        options.min_radius.map_or(String::new(), |r| format!(
            " at least {r} m from the shoulder"
        )),
        options.task_map.self_motion_step,
        options.r_lo,
        n = options.n,
    )
}

/// `model` with its joint limits replaced by `ranges` (rad or m, model joint order), when given.
pub fn with_ranges(model: &Model, ranges: Option<&[[f64; 2]]>) -> Model {
    let mut m = model.clone();
    if let Some(r) = ranges {
        for (j, [lo, hi]) in m.joints_mut().iter_mut().zip(r) {
            j.lower = *lo;
            j.upper = *hi;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use artisan_dynamics::{ChainOptions, RobotDescription};

    fn load(urdf: &str, tip: &str) -> Model {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(urdf);
        let d = RobotDescription::from_file(&path).unwrap();
        let opts = ChainOptions {
            tip: Some(tip.into()),
            ..ChainOptions::default()
        };
        d.build_model(&opts).unwrap()
    }

    /// Every configuration that counts lies between the best and the worst of its position:
    /// exactly for the PUMA's IK branches (the configuration is one of them), within the
    /// change of the metric over half a self-motion step for the redundant arm.
    fn check_between(model: &Model, settings: &Settings, tolerance: f64) {
        let opts = PositionOptions::default();
        let (lo, hi) = model.limits();
        let idx = COMPARED.map(|(n, _)| metric_index(n).unwrap());
        let kappa_j = metric_index("kappa_J").unwrap();
        let mut scratch = (Data::new(model), Metrics::<f64, 3>::new(model));
        let mut data = Data::new(model);
        let mut m = Metrics::<f64, 3>::new(model);
        let mut checked = 0;
        for k in 0..12 {
            // Deterministic configurations spread over the middle of the joint box.
            let q: Vec<f64> = (0..model.nq())
                .map(|i| {
                    let f = ((k * 7 + i * 3) % 11) as f64 / 10.0;
                    let (l, h) = (lo[i].max(-3.0), hi[i].min(3.0));
                    l + (0.15 + 0.7 * f) * (h - l)
                })
                .collect();
            forward_kinematics(model, &mut data, &q);
            let (p, _) = artisan_dynamics::operational_frame(model, &data, &settings.point.into());
            let qd = vec![0.0; q.len()];
            let w = CostWeights::default();
            evaluate(
                model,
                &mut data,
                &mut m,
                settings,
                &w,
                &q,
                &qd,
                robot_request(),
            );
            if m.flags.is_singular() || METRICS[kappa_j].value(&m) * opts.r_lo > 1.0 {
                continue;
            }
            let sum =
                position_summary(model, settings, [p.x, p.y, p.z], &opts, &mut scratch).unwrap();
            for ((s, &i), (name, larger)) in sum.iter().zip(&idx).zip(COMPARED) {
                let v = METRICS[i].value(&m);
                if !v.is_finite() {
                    continue;
                }
                let [best, mean, worst] = s.unwrap_or_else(|| panic!("{name} at {q:?}"));
                let (lo, hi) = if larger { (worst, best) } else { (best, worst) };
                let tol = tolerance * v.abs();
                assert!(
                    lo - tol <= v && v <= hi + tol,
                    "{name} = {v} at {q:?} outside [{lo}, {hi}]"
                );
                assert!(
                    lo <= mean && mean <= hi,
                    "{name}: mean {mean} outside [{lo}, {hi}]"
                );
                checked += 1;
            }
        }
        assert!(checked >= 20, "only {checked} values checked");
    }

    #[test]
    fn a_reaching_configuration_lies_between_best_and_worst() {
        let puma = load("robots/puma560/puma560.urdf", "link3");
        let point = Settings::default().with_point([-0.0203, -0.4331, 0.0]);
        check_between(&puma, &point, 1e-9);
        let artisan = load("robots/artisan4/artisan4.urdf", "wrist");
        check_between(&artisan, &Settings::default(), 0.02);
    }

    /// A design compared with itself gives the same value in every row, and the grid is in
    /// shoulder coordinates: the PUMA's common positions keep their distance rule.
    #[test]
    fn a_design_against_itself_gives_ratio_one() {
        let puma = load("robots/puma560/puma560.urdf", "link3");
        let s = Settings::default().with_point([-0.0203, -0.4331, 0.0]);
        let opts = PositionOptions {
            n: 7,
            min_radius: Some(0.3),
            ..PositionOptions::default()
        };
        let c = common_positions(&[(&puma, s.clone()), (&puma, s.clone())], &opts).unwrap();
        assert!(c.common.len() >= 5, "{} common", c.common.len());
        assert!(c.common.len() < c.plane.len());
        for r in position_rows(&c) {
            assert!(r.values[0].is_finite(), "{}", r.label);
            assert_eq!(r.values[0], r.values[1], "{}", r.label);
        }
        let f = arm_frame(&puma, &s);
        let sh = shoulder(&puma);
        for &k in &c.common {
            let [u, v] = c.plane[k];
            let d =
                ((u + f[0] - sh[0]).powi(2) + (f[1] - sh[1]).powi(2) + (v + f[2] - sh[2]).powi(2))
                    .sqrt();
            assert!(d >= 0.3, "point {k} at {d} m from the shoulder");
        }
    }
}
