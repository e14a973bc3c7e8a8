//! From a task map to the plain numbers of a report's figures.

use super::{check_rows, PlaneGrid, PointResult, TaskMap};
use artisan_dynamics::{forward_kinematics, Data, Model};
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings};
use artisan_workspace::Result;
use serde::Serialize;

/// The numbers the report's spatial figures show at one grid point of a [`TaskMap`].
///
/// The shape matrices are those of the projection onto the grid's plane of the inertia
/// ellipsoid {Λu : ‖u‖ = 1} (SPEC §3): S = P Λ Λ Pᵀ, with P the 2×m matrix of the plane's
/// directions `u`, `v` restricted to the task rows, kg² (semi-axes √eig(S), kg).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigurePoint {
    /// In-plane coordinates (s, t) of the point, m.
    pub plane: [f64; 2],
    /// S at the configuration with the largest ‖Λ‖ (of the self-motion or the IK branches).
    pub shape_max: Option<[[f64; 2]; 2]>,
    /// S at the configuration with the smallest ‖Λ‖.
    pub shape_min: Option<[[f64; 2]; 2]>,
    /// a_min of the best configuration (largest over the family), m/s².
    pub a_min: Option<f64>,
    /// σ_min(E0) of the best configuration (largest), m/s².
    pub sigma_min_e0: Option<f64>,
    /// κ(E0) of the best configuration (smallest); +∞ when it is infinite at every
    /// non-singular configuration.
    pub kappa_e0: Option<f64>,
    /// Reachable, and a_min ≤ 0 at every non-singular configuration: the arm cannot hold
    /// itself there.
    pub cannot_hold: bool,
}

/// The plane coordinates (s, t) of a world point `p` (m) in `grid`'s plane (its orthogonal
/// projection).
pub fn plane_coords(grid: &PlaneGrid, p: [f64; 3]) -> [f64; 2] {
    let d: [f64; 3] = std::array::from_fn(|a| p[a] - grid.origin[a]);
    let dot = |a: &[f64; 3]| d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
    [dot(&grid.u), dot(&grid.v)]
}

/// The stick figure of configuration `q` projected onto `grid`'s plane: the joint origins from
/// base to tip, then the operational point (`settings.point`), plane coordinates, m.
pub fn plane_posture(
    model: &Model,
    settings: &Settings,
    grid: &PlaneGrid,
    q: &[f64],
) -> Vec<[f64; 2]> {
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q);
    let mut out: Vec<[f64; 2]> = data
        .bodies
        .iter()
        .map(|b| plane_coords(grid, [b.translation.x, b.translation.y, b.translation.z]))
        .collect();
    let (p, _) = artisan_dynamics::operational_frame(model, &data, &settings.point.into());
    out.push(plane_coords(grid, [p.x, p.y, p.z]));
    out
}

/// The [`FigurePoint`] of every point of `map` (grid order), computed from the map's
/// per-point summaries and, for the ellipses, Λ re-evaluated at the extreme configurations
/// of `norm_Lambda` (the map must have been computed with that
/// [`TaskMapOptions::extreme_metric`](super::TaskMapOptions::extreme_metric), the default, else the ellipses are `None`). `model`,
/// `settings` and `rows` must be those of the map.
///
/// # Errors
/// [`Error::InvalidOptions`](artisan_workspace::Error::InvalidOptions) for bad rows.
pub fn figure_points<const M: usize>(
    model: &Model,
    settings: &Settings,
    rows: [usize; M],
    map: &TaskMap,
) -> Result<Vec<FigurePoint>> {
    check_rows(model, &rows)?;
    let idx = |n: &str| map.metric_index(n);
    let (i_amin, i_sig, i_kap) = (idx("a_min"), idx("sigma_min_E0"), idx("kappa_E0"));
    let mut data = Data::new(model);
    let mut metrics: Metrics<f64, M> = Metrics::with_rows(model, rows);
    let qd = vec![0.0; model.nq()];
    // P restricted to the task rows: P[a][b] = (u or v) · e_{rows[b]}.
    let dirs = [map.grid.u, map.grid.v];
    let p: [[f64; M]; 2] = std::array::from_fn(|a| std::array::from_fn(|b| dirs[a][rows[b]]));
    let mut shape = |q: &[f64]| -> Option<[[f64; 2]; 2]> {
        evaluate(
            model,
            &mut data,
            &mut metrics,
            settings,
            &CostWeights::default(),
            q,
            &qd,
            artisan_opspace::Request::lambda(),
        );
        if metrics.flags.is_singular() {
            return None;
        }
        let l = &metrics.lambda;
        let pl: [[f64; M]; 2] = std::array::from_fn(|a| {
            std::array::from_fn(|c| (0..M).map(|b| p[a][b] * l[(b, c)]).sum())
        });
        let s = std::array::from_fn(|a| {
            std::array::from_fn(|b| (0..M).map(|c| pl[a][c] * pl[b][c]).sum())
        });
        Some(s)
    };
    let mut out = Vec::with_capacity(map.points.len());
    for pt in &map.points {
        let summary = |i: Option<usize>| i.and_then(|i| pt.metrics.get(i).copied().flatten());
        let (shape_max, shape_min) = match &pt.extremes {
            Some(e) if e.metric == "norm_Lambda" => (shape(&e.max_config), shape(&e.min_config)),
            _ => (None, None),
        };
        let regular = pt.n_configs > pt.n_singular;
        let a_min = summary(i_amin).map(|s| s.max);
        let kappa_e0 = match summary(i_kap) {
            Some(s) => Some(s.min),
            None if regular && i_kap.is_some() => Some(f64::INFINITY),
            None => None,
        };
        out.push(FigurePoint {
            plane: pt.plane,
            shape_max,
            shape_min,
            a_min,
            sigma_min_e0: summary(i_sig).map(|s| s.max),
            kappa_e0,
            cannot_hold: regular && a_min.is_some_and(|a| a <= 0.0),
        });
    }
    Ok(out)
}

/// A few postures for the stick figures of a report: the configuration with the largest
/// ‖Λ‖ at the reachable points at 20 %, 50 % and 80 % of the reachable points in grid order
/// (low, middle and high in the plane for the x–z grids).
pub fn sample_postures(map: &TaskMap) -> Vec<Vec<f64>> {
    let reach: Vec<&PointResult> = map.points.iter().filter(|p| p.extremes.is_some()).collect();
    if reach.is_empty() {
        return Vec::new();
    }
    let mut ks: Vec<usize> = [0.2, 0.5, 0.8]
        .iter()
        .map(|f| ((reach.len() - 1) as f64 * f).round() as usize)
        .collect();
    ks.dedup();
    ks.into_iter()
        .filter_map(|k| reach[k].extremes.as_ref().map(|e| e.max_config.clone()))
        .collect()
}
