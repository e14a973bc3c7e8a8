//! Tests of the task-space map: the planar 2R arm against its closed form, the ARTISAN-like
//! redundant arm's self-motion against the analytic family, the PUMA's branches, and
//! thread-count independence.

use crate::util::load;
use artisan_analysis::taskmap::{
    reaching_configurations, task_map, Family, Pick, PlaneGrid, TaskMap, TaskMapOptions,
};
use artisan_dynamics::{forward_kinematics, jacobian, Data, Model};
use artisan_opspace::{CostWeights, Settings};
use std::f64::consts::PI;

fn planar2r() -> Model {
    // No actuator file: A(q) is the link-only closed form of the URDF header.
    load("planar2r/planar2r.urdf", "tip", &[], None)
}

fn artisan4() -> Model {
    load(
        "artisan4/artisan4.urdf",
        "wrist",
        &[],
        Some("artisan4/actuators.toml"),
    )
}

fn puma() -> Model {
    load(
        "puma560/puma560.urdf",
        "link6",
        &[("joint4", 0.0), ("joint5", 0.0), ("joint6", 0.0)],
        Some("puma560/actuators.toml"),
    )
}

/// World position of the operational point (origin of the tip link) at q.
fn fk(model: &Model, q: &[f64]) -> [f64; 3] {
    let mut d = Data::new(model);
    forward_kinematics(model, &mut d, q);
    jacobian(model, &mut d, &[0.0, 0.0, 0.0].into());
    [d.op_position.x, d.op_position.y, d.op_position.z]
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

// ------------------------------------------------------------------ planar 2R, closed form

const L1: f64 = 1.0;
const L2: f64 = 0.8;

/// The two IK branches (q1, q2) of the 2R arm at (x, z), q2 = ±acos(...).
fn ik_2r(x: f64, z: f64) -> [[f64; 2]; 2] {
    let c2 = (x * x + z * z - L1 * L1 - L2 * L2) / (2.0 * L1 * L2);
    let q2 = c2.acos();
    [q2, -q2].map(|q2| {
        let q1 = z.atan2(x) - (L2 * q2.sin()).atan2(L1 + L2 * q2.cos());
        [q1, q2]
    })
}

/// Closed form of the 2R arm at q: (‖Λ‖ = λ_max, trace(Λ)/2, ‖E0‖) with Λ = J⁻ᵀ A J⁻¹,
/// E0 = J A⁻¹ N0, N0 = diag(max(τ_i − |g_i|, 0)) (ḡ = g for n = m), τ = (50, 30) N·m.
fn closed_form_2r(q: [f64; 2]) -> (f64, f64, f64) {
    let (m1, m2, g0) = (2.0, 1.5, 9.81);
    let (c1, c2) = (L1 / 2.0, L2 / 2.0);
    let (i1, i2) = (m1 * L1 * L1 / 12.0, m2 * L2 * L2 / 12.0);
    let cq2 = q[1].cos();
    let a11 = i1 + i2 + m1 * c1 * c1 + m2 * (L1 * L1 + c2 * c2 + 2.0 * L1 * c2 * cq2);
    let a12 = i2 + m2 * (c2 * c2 + L1 * c2 * cq2);
    let a22 = i2 + m2 * c2 * c2;
    let (s1, c1q) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    // J of (x, z) = (l1 cos q1 + l2 cos(q1+q2), l1 sin q1 + l2 sin(q1+q2)).
    let j = [
        [-L1 * s1 - L2 * s12, -L2 * s12],
        [L1 * c1q + L2 * c12, L2 * c12],
    ];
    let inv = |m: [[f64; 2]; 2]| {
        let d = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        [[m[1][1] / d, -m[0][1] / d], [-m[1][0] / d, m[0][0] / d]]
    };
    let mul = |a: [[f64; 2]; 2], b: [[f64; 2]; 2]| {
        let mut c = [[0.0; 2]; 2];
        for r in 0..2 {
            for k in 0..2 {
                for l in 0..2 {
                    c[r][k] += a[r][l] * b[l][k];
                }
            }
        }
        c
    };
    let tr = |a: [[f64; 2]; 2]| [[a[0][0], a[1][0]], [a[0][1], a[1][1]]];
    // Largest eigenvalue of a symmetric 2×2.
    let lmax = |m: [[f64; 2]; 2]| {
        let t = m[0][0] + m[1][1];
        let d = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        0.5 * t + (0.25 * t * t - d).max(0.0).sqrt()
    };
    let a = [[a11, a12], [a12, a22]];
    let ji = inv(j);
    let lam = mul(tr(ji), mul(a, ji));
    let g2 = m2 * c2 * g0 * c12;
    let g1 = (m1 * c1 + m2 * L1) * g0 * c1q + g2;
    let n0 = [
        [(50.0 - g1.abs()).max(0.0), 0.0],
        [0.0, (30.0 - g2.abs()).max(0.0)],
    ];
    let e0 = mul(mul(j, inv(a)), n0);
    (
        lmax(lam),
        0.5 * (lam[0][0] + lam[1][1]),
        lmax(mul(e0, tr(e0))).sqrt(),
    )
}

fn map_2r(grid: &PlaneGrid, keep: bool, extreme: &str) -> TaskMap {
    let opts = TaskMapOptions {
        keep_configurations: keep,
        extreme_metric: Some(extreme.into()),
        ..Default::default()
    };
    task_map(
        &planar2r(),
        &Settings::default(),
        &CostWeights::default(),
        [0, 2],
        grid,
        &opts,
    )
    .unwrap()
}

#[test]
fn planar2r_finds_both_branches_with_closed_form_lambda() {
    for (x, z) in [(1.2, 0.5), (0.6, -0.9), (1.5, 0.0), (-0.7, 1.1)] {
        let grid = PlaneGrid::xz(0.0, (x, x), (z, z), 1, 1);
        let map = map_2r(&grid, true, "norm_E0");
        let p = &map.points[0];
        assert!(p.reachable, "({x}, {z})");
        assert_eq!(p.n_configs, 2, "({x}, {z}): exactly two branches");
        assert_eq!(p.n_singular, 0);
        assert!(p.max_position_error.unwrap() < 1e-10);

        // The branches are the closed-form ones (in some order).
        let exact = ik_2r(x, z);
        let configs = p.configurations.as_ref().unwrap();
        for e in &exact {
            let best = configs
                .iter()
                .map(|c| dist(&c.q, e))
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-8, "({x}, {z}): branch {e:?} missed by {best}");
        }

        // min/max over the two branches = closed form of the two. The branches are mirror
        // images about the line from the base to the point, so Λ has the same eigenvalues on
        // both (its eigenvectors are mirrored); ‖E0‖ depends on gravity and differs.
        let ca = closed_form_2r(exact[0]);
        let cb = closed_form_2r(exact[1]);
        assert!((ca.0 - cb.0).abs() < 1e-9 && (ca.1 - cb.1).abs() < 1e-9);
        // At z = 0 the mirror line is horizontal: gravity is mirrored too and ‖E0‖ is equal.
        let distinct = (ca.2 - cb.2).abs() > 1e-6;
        assert_eq!(distinct, z != 0.0, "‖E0‖ {} vs {}", ca.2, cb.2);
        for (name, a, b) in [
            ("norm_Lambda", ca.0, cb.0),
            ("mean_effective_inertia", ca.1, cb.1),
            ("norm_E0", ca.2, cb.2),
        ] {
            let s = p.metrics[map.metric_index(name).unwrap()].unwrap();
            assert_eq!(s.n, 2);
            let tol = 1e-9 * a.abs().max(1.0);
            assert!(
                (s.min - a.min(b)).abs() < tol,
                "{name} min {} vs {}",
                s.min,
                a.min(b)
            );
            assert!(
                (s.max - a.max(b)).abs() < tol,
                "{name} max {} vs {}",
                s.max,
                a.max(b)
            );
            assert!((s.mean - 0.5 * (a + b)).abs() < tol, "{name} mean");
        }
        // The extremes of ‖E0‖ come with the configurations that have them.
        let ex = p.extremes.as_ref().unwrap();
        assert_eq!(ex.metric, "norm_E0");
        let (arg_min, arg_max) = if ca.2 > cb.2 {
            (exact[1], exact[0])
        } else {
            (exact[0], exact[1])
        };
        if distinct {
            assert!(dist(&ex.max_config, &arg_max) < 1e-8);
            assert!(dist(&ex.min_config, &arg_min) < 1e-8);
        }
        assert!((ex.max_value - ca.2.max(cb.2)).abs() < 1e-9 * ca.2.max(1.0));
    }
}

#[test]
fn planar2r_reach_boundaries() {
    // Annulus 0.2 < r < 1.8 is reachable, the rest is not.
    let grid = PlaneGrid::xz(0.0, (-2.2, 2.2), (-2.2, 2.2), 17, 17);
    let map = map_2r(&grid, false, "norm_Lambda");
    let il = map.metric_index("norm_Lambda").unwrap();
    let mut n_in = 0;
    for p in &map.points {
        let r = (p.position[0].powi(2) + p.position[2].powi(2)).sqrt();
        if !(0.2 - 1e-9..=1.8 + 1e-9).contains(&r) {
            assert!(
                !p.reachable,
                "{:?} (r = {r}) must be unreachable",
                p.position
            );
            assert_eq!(p.n_configs, 0);
            assert!(p.metrics.iter().all(|m| m.is_none()));
            assert!(p.extremes.is_none() && p.max_position_error.is_none());
        } else if (0.2 + 1e-2..1.8 - 1e-2).contains(&r) {
            n_in += 1;
            assert!(p.reachable, "{:?} (r = {r}) must be reachable", p.position);
            assert_eq!(p.n_configs, 2, "{:?}", p.position);
            assert!(p.metrics[il].is_some());
        }
    }
    assert!(n_in > 80, "{n_in}");
    assert_eq!(map.accuracy.redundancy, 0);
    assert!(map.accuracy.self_motion_step.is_none());
    let json = serde_json::to_string(&map).unwrap();
    assert!(!json.contains("NaN") && !json.contains("inf"));
    // Unreachable points serialize their metrics as null; reachable ones as numbers.
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["points"][0]["metrics"][il].is_null());
    assert!(map.position_average(il, Pick::Max).unwrap().1 > 80);
}

// ------------------------------------------------------------------ ARTISAN, self-motion

const A_L: [f64; 3] = [0.35, 0.30, 0.215];

/// The analytic self-motion of the ARTISAN arm at (x, 0, z), x > 0: q1 = 0, and for each q2
/// the elbow-up/down solutions of the distal 2R (joints 3, 4), within the joint limits.
/// Joint axes +y: angle φ points a link along (cos φ, 0, −sin φ).
fn artisan_family(model: &Model, x: f64, z: f64, samples: usize) -> Vec<[f64; 4]> {
    let (lo, hi) = model.limits();
    let mut out = Vec::new();
    for k in 0..=samples {
        let q2 = lo[1] + (hi[1] - lo[1]) * k as f64 / samples as f64;
        let (wx, wz) = (x - A_L[0] * q2.cos(), -z - A_L[0] * q2.sin()); // in (x, −z)
        let c4 = (wx * wx + wz * wz - A_L[1].powi(2) - A_L[2].powi(2)) / (2.0 * A_L[1] * A_L[2]);
        if c4.abs() > 1.0 {
            continue;
        }
        for q4 in [c4.acos(), -c4.acos()] {
            let phi3 = wz.atan2(wx) - (A_L[2] * q4.sin()).atan2(A_L[1] + A_L[2] * q4.cos());
            let q3 = (phi3 - q2 + PI).rem_euclid(2.0 * PI) - PI;
            let q = [0.0, q2, q3, q4];
            if (0..4).all(|i| q[i] >= lo[i] && q[i] <= hi[i]) {
                out.push(q);
            }
        }
    }
    out
}

fn check_family(model: &Model, fam: &Family, target: [f64; 3], h: f64) {
    let (lo, hi) = model.limits();
    for q in fam.configs() {
        let x = fk(model, q);
        assert!(
            dist(&x, &target) < 1e-9,
            "{q:?} reaches {x:?}, not {target:?}"
        );
        assert!((0..q.len()).all(|i| q[i] >= lo[i] && q[i] <= hi[i]));
    }
    // Sampling consistent with the step: every member has a neighbour within one step
    // (consecutive members of a walk are h apart, less at a joint limit), and none are
    // closer than 3/4 step except at a limit.
    let n = fam.len();
    let mut close = 0;
    for a in 0..n {
        let nearest = (0..n)
            .filter(|&b| b != a)
            .map(|b| dist(fam.config(a), fam.config(b)))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= 1.02 * h,
            "member {a}: nearest neighbour {nearest}"
        );
        if nearest < 0.74 * h {
            close += 1;
        }
    }
    assert!(
        close <= 4 * fam.n_walks.max(1),
        "{close} members closer than 0.74 h"
    );
}

#[test]
fn artisan4_self_motion_is_complete_and_exact() {
    let model = artisan4();
    let opts = TaskMapOptions::default();
    let h = opts.self_motion_step;
    for (x, z) in [(0.5, 0.3), (0.3, -0.4), (0.7, 0.05)] {
        let target = [x, 0.0, z];
        let fam = reaching_configurations(&model, &Settings::default(), [0, 1, 2], target, &opts)
            .unwrap();
        assert_eq!(fam.redundancy, 1);
        assert!(!fam.truncated);
        assert!(fam.len() > 20, "({x}, {z}): only {} members", fam.len());
        check_family(&model, &fam, target, h);

        // Completeness: every analytic member of the self-motion is within ~half a step of
        // a found one, and every found one is on the analytic family.
        let exact = artisan_family(&model, x, z, 20_000);
        assert!(exact.len() > 100);
        let worst = exact
            .iter()
            .map(|e| {
                fam.configs()
                    .map(|q| dist(q, e))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max);
        assert!(
            worst < 0.6 * h,
            "({x}, {z}): analytic member {worst} rad from the family"
        );
        for q in fam.configs() {
            assert!(q[0].abs() < 1e-9, "q1 must be 0 in the plane y = 0");
        }
        // The spread of q2 over the family matches the analytic one to within a step.
        let span = |it: &mut dyn Iterator<Item = f64>| {
            it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
        };
        let (f0, f1) = span(&mut fam.configs().map(|q| q[1]));
        let (e0, e1) = span(&mut exact.iter().map(|q| q[1]));
        assert!((f0 - e0).abs() < h && (f1 - e1).abs() < h, "q2 span");
        assert!(f1 - f0 > 10.0 * h);
    }
}

#[test]
fn artisan4_step_controls_density() {
    let model = artisan4();
    let target = [0.5, 0.0, 0.3];
    let count = |h: f64| {
        let opts = TaskMapOptions {
            self_motion_step: h,
            ..Default::default()
        };
        let fam = reaching_configurations(&model, &Settings::default(), [0, 1, 2], target, &opts)
            .unwrap();
        check_family(&model, &fam, target, h);
        fam.len() as f64
    };
    let (a, b) = (count(0.04), count(0.01));
    // Same curve length: 4× the members for a quarter of the step (±10 %).
    assert!((b / a - 4.0).abs() < 0.4, "{a} vs {b}");
}

// ---------------------------------------------------------------- PUMA, non-redundant

#[test]
fn puma_branches_reach_and_include_the_generating_configuration() {
    let model = puma();
    assert_eq!(model.nq(), 3);
    for q0 in [[0.1, -0.5, 1.0], [-0.3, -1.2, 2.0], [0.4, -2.5, 0.5]] {
        let target = fk(&model, &q0);
        let fam = reaching_configurations(
            &model,
            &Settings::default(),
            [0, 1, 2],
            target,
            &TaskMapOptions::default(),
        )
        .unwrap();
        assert_eq!(fam.redundancy, 0);
        assert!(!fam.is_empty() && fam.len() <= 4, "{} branches", fam.len());
        check_branches(&model, &fam, target);
        let best = fam
            .configs()
            .map(|q| dist(q, &q0))
            .fold(f64::INFINITY, f64::min);
        assert!(best < 1e-7, "{q0:?} not found ({best})");
    }
}

fn check_branches(model: &Model, fam: &Family, target: [f64; 3]) {
    for q in fam.configs() {
        assert!(dist(&fk(model, q), &target) < 1e-9);
    }
    for a in 0..fam.len() {
        for b in 0..a {
            assert!(
                dist(fam.config(a), fam.config(b)) > 1e-6,
                "duplicate branch"
            );
        }
    }
}

// ---------------------------------------------------------------- maps, determinism

fn artisan_map(grid: &PlaneGrid, opts: &TaskMapOptions) -> TaskMap {
    task_map(
        &artisan4(),
        &Settings::default(),
        &CostWeights::default(),
        [0, 1, 2],
        grid,
        opts,
    )
    .unwrap()
}

#[test]
fn artisan4_map_is_identical_for_1_and_2_threads() {
    let model = artisan4();
    // The 7×7 grid has a column on the joint-1 axis (x = 0), where every configuration is
    // singular; a coarser self-motion step keeps the test short in debug builds.
    let grid = PlaneGrid::covering_reach(&model, &Settings::default(), 0.0, 7);
    let opts = TaskMapOptions {
        self_motion_step: 0.05,
        ..Default::default()
    };
    let run = |k: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .unwrap();
        pool.install(|| serde_json::to_string(&artisan_map(&grid, &opts)).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert!(a == b, "maps differ between 1 and 2 threads");
    let map: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert!(!a.contains("NaN"));
    assert!(map["n_reachable"].as_u64().unwrap() > 10);
    assert!(map["accuracy"]["max_position_error"].as_f64().unwrap() < 1e-10);
    assert_eq!(map["accuracy"]["self_motion_step"].as_f64(), Some(0.05));
}

#[test]
fn artisan4_map_extremes_are_on_the_family() {
    let model = artisan4();
    let grid = PlaneGrid::xz(0.0, (0.2, 0.6), (-0.3, 0.3), 3, 3);
    let map = artisan_map(&grid, &TaskMapOptions::default());
    let il = map.metric_index("norm_Lambda").unwrap();
    for p in &map.points {
        assert!(p.reachable && p.n_configs > 20, "{:?}", p.position);
        let s = p.metrics[il].unwrap();
        let ex = p.extremes.as_ref().unwrap();
        assert_eq!((ex.min_value, ex.max_value), (s.min, s.max));
        assert!(s.min <= s.mean && s.mean <= s.max && s.max > s.min);
        for q in [&ex.min_config, &ex.max_config] {
            assert!(dist(&fk(&model, q), &p.position) < 1e-9);
        }
    }
}

#[test]
fn bad_rows_and_options_are_rejected() {
    let model = planar2r();
    let grid = PlaneGrid::xz(0.0, (0.0, 1.0), (0.0, 1.0), 2, 2);
    let s = Settings::default();
    let w = CostWeights::default();
    let o = TaskMapOptions::default();
    assert!(task_map(&model, &s, &w, [3, 4], &grid, &o).is_err());
    assert!(task_map(&model, &s, &w, [0, 0], &grid, &o).is_err());
    let bad = TaskMapOptions {
        extreme_metric: Some("nope".into()),
        ..Default::default()
    };
    assert!(task_map(&model, &s, &w, [0, 2], &grid, &bad).is_err());
    let mut g = grid.clone();
    g.u = [1.0, 1.0, 0.0];
    assert!(task_map(&model, &s, &w, [0, 2], &g, &o).is_err());
}

#[test]
fn artisan4_map_reachability_matches_the_analytic_family() {
    let model = artisan4();
    let h = 0.05;
    let opts = TaskMapOptions {
        self_motion_step: h,
        keep_configurations: true,
        ..Default::default()
    };
    let grid = PlaneGrid::covering_reach(&model, &Settings::default(), 0.0, 10);
    let map = artisan_map(&grid, &opts);
    let (mut n_in, mut n_out) = (0, 0);
    for p in &map.points {
        let exact = artisan_family(&model, p.position[0], p.position[2], 20_000);
        assert_eq!(
            p.reachable,
            !exact.is_empty(),
            "{:?}: {} found, {} analytic",
            p.position,
            p.n_configs,
            exact.len()
        );
        if !p.reachable {
            n_out += 1;
            continue;
        }
        n_in += 1;
        let configs = p.configurations.as_ref().unwrap();
        assert_eq!(configs.len(), p.n_configs);
        for e in &exact {
            let best = configs
                .iter()
                .map(|c| dist(&c.q, e))
                .fold(f64::INFINITY, f64::min);
            assert!(
                best < 0.6 * h,
                "{:?}: analytic member {best} rad away",
                p.position
            );
        }
    }
    assert!(n_in > 30 && n_out > 10, "{n_in} reachable, {n_out} not");
}
