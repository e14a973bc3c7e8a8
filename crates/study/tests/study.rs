//! The design layer end to end on small problems with known optima, and its exact gradients
//! against central differences.

use artisan_study::*;
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn design(name: &str) -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(name);
    Design::from_file(&p).unwrap_or_else(|e| panic!("{e}"))
}

/// The calibration of `d` and its study run to the end, uninterrupted.
fn calibrated_study(d: &Design) -> (Calibration, StudyResult) {
    let cal = calibrate(d).unwrap();
    let never = AtomicBool::new(false);
    let (res, _) = run_study(
        d,
        &cal,
        &mut |_: usize, _: &str, _: &IterationRow| {},
        &never,
        None,
    )
    .unwrap();
    (cal, res)
}

/// The minimum of `f` on [lo, hi]: a scan of 121 points refined by golden section around the
/// best of them.
fn scan_minimum(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let step = (hi - lo) / 120.0;
    let scan: Vec<(f64, f64)> = (0..=120)
        .map(|k| lo + step * k as f64)
        .map(|x| (x, f(x)))
        .collect();
    let best = scan.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
    let (mut a, mut b) = ((best - step).max(lo), (best + step).min(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, e) = (b - g * (b - a), a + g * (b - a));
        if f(c) < f(e) {
            b = e
        } else {
            a = c
        }
    }
    0.5 * (a + b)
}

/// The C1-optimal split of a fixed reach l1 + l2 = 1.8 m of a planar 2R arm, found by SQP,
/// equals the minimum of a dense scan of the same cost refined by golden section (it sits on
/// the bound l1 = 0.3 m: a short upper arm carries the elbow motor near the base).
#[test]
fn planar_split_matches_a_dense_scan() {
    let d = design("planar2r.toml");
    let (cal, res) = calibrated_study(&d);
    assert!(res.converged, "{:?}", res.steps[0].status);
    let ev = Evaluator::new(&d, None, cal.cost_weights()).unwrap();
    let f = |l1: f64| ev.values(&[l1, 1.8 - l1], [true, false, false], false).cost;
    let l1 = scan_minimum(&f, 0.3, 1.5);
    println!(
        "scan optimum l1 = {l1}, SQP {:?}, cost {} vs {}",
        res.end,
        f(l1),
        f(res.end[0])
    );
    assert!(
        (res.end[0] - l1).abs() < 1e-3,
        "SQP l1 = {} vs scan {l1}",
        res.end[0]
    );
    assert!((res.end[0] + res.end[1] - 1.8).abs() < 1e-8);
}

/// An interior optimum: the gear ratio of joint 2 that minimizes C2 = 1/‖E0‖ + 0.5 κ(E0) of a
/// planar 2R arm (more ratio, more torque and more reflected rotor inertia), found by SQP
/// (gradient by adjoints), equals the minimum of a dense scan, away from both bounds.
#[test]
fn gear_ratio_interior_optimum_matches_a_dense_scan() {
    let d = design("planar2r_gear.toml");
    let (cal, res) = calibrated_study(&d);
    assert!(res.converged, "{:?}", res.steps[0].status);
    let ev = Evaluator::new(&d, None, cal.cost_weights()).unwrap();
    assert!(ev.adjoint_applies([false, true, false], false));
    let f = |g: f64| ev.values(&[g], [false, true, false], false).cost;
    let (lo, hi) = (d.parameters[0].lower, d.parameters[0].upper);
    let g = scan_minimum(&f, lo, hi);
    println!("scan optimum g2 = {g}, SQP {:?}", res.end);
    assert!(
        g > lo + 0.05 * (hi - lo) && g < hi - 0.05 * (hi - lo),
        "{g}"
    );
    assert!(
        (res.end[0] - g).abs() < 1e-3 * (hi - lo),
        "SQP g2 = {} vs scan {g}",
        res.end[0]
    );
}

/// The forward-mode gradient of the cost and of every constraint equals central differences
/// (relative 1e-6) for every parameter kind.
#[test]
fn gradients_match_central_differences() {
    let d = design("planar2r_all.toml");
    let cal = calibrate(&d).unwrap();
    let ev = Evaluator::new(&d, None, cal.cost_weights()).unwrap();
    let eta = d.start();
    let free: Vec<usize> = (0..d.dim()).collect();
    let terms = [true, true, true];
    let (v, g, jac) = ev.values_and_gradients(&eta, &free, terms, true);
    assert!(v.cost.is_finite());
    for (k, p) in d.parameters.iter().enumerate() {
        let h = 2e-6 * (p.upper - p.lower);
        let at = |s: f64| {
            let mut e = eta.clone();
            e[k] += s * h;
            ev.values(&e, terms, true)
        };
        let (up, dn) = (at(1.0), at(-1.0));
        let check = |what: &str, exact: f64, fd: f64, scale: f64| {
            let err = (exact - fd).abs();
            assert!(
                err <= 1e-6 * scale.max(exact.abs()).max(1e-12) + 1e-9 * scale,
                "{what} / {}: exact {exact:e}, central difference {fd:e}",
                p.name
            );
        };
        check(
            "cost",
            g[k],
            (up.cost - dn.cost) / (2.0 * h),
            v.cost.abs() / (p.upper - p.lower),
        );
        for (r, c) in d.constraints.iter().enumerate() {
            let fd = (up.constraints[r] - dn.constraints[r]) / (2.0 * h);
            let scale = v.constraints[r].abs().max(1e-6) / (p.upper - p.lower);
            check(&c.label, jac[r][k], fd, scale);
        }
    }
}

/// A study interrupted after k iterations, its checkpoint written as JSON and read back, and
/// resumed, ends at the same parameters, bit for bit, as an uninterrupted run.
#[test]
fn interrupted_and_resumed_study_ends_where_an_uninterrupted_one_does() {
    let d = design("planar2r_all.toml");
    let cal = calibrate(&d).unwrap();
    let never = AtomicBool::new(false);
    let (full, none) = run_study(
        &d,
        &cal,
        &mut |_: usize, _: &str, _: &IterationRow| {},
        &never,
        None,
    )
    .unwrap();
    assert!(none.is_none());
    let total: usize = full.steps.iter().map(|s| s.history.len()).sum();
    assert!(
        total > 4,
        "too short a study to interrupt: {total} iterations"
    );
    for k in [1, total / 2, total - 2] {
        let stop = AtomicBool::new(false);
        let mut seen = 0;
        let (_, ck) = run_study(
            &d,
            &cal,
            &mut |_: usize, _: &str, _: &IterationRow| {
                seen += 1;
                if seen == k {
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                }
            },
            &stop,
            None,
        )
        .unwrap();
        let ck = ck.expect("interrupted");
        let json = serde_json::to_string(&ck).unwrap();
        let ck: Checkpoint = serde_json::from_str(&json).unwrap();
        let (resumed, left) = run_study(
            &d,
            &cal,
            &mut |_: usize, _: &str, _: &IterationRow| {},
            &never,
            Some(ck),
        )
        .unwrap();
        assert!(left.is_none());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&resumed.end),
            bits(&full.end),
            "interrupted after {k} iterations"
        );
        assert_eq!(resumed.steps.len(), full.steps.len());
        for (a, b) in resumed.steps.iter().zip(&full.steps) {
            assert_eq!(a.iterations, b.iterations);
            assert_eq!(a.cost[1].to_bits(), b.cost[1].to_bits());
        }
    }
}

/// The optimized robot written as URDF + actuator file, loaded back as a design of its own with
/// no parts to add, gives the cost the study reports (same samples, weights and settings).
#[test]
fn written_robot_reloads_with_the_reported_cost() {
    let d = design("planar2r_all.toml");
    let (cal, res) = calibrated_study(&d);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("robot.urdf"), d.urdf(&res.end)).unwrap();
    std::fs::write(dir.path().join("actuators.toml"), d.actuator_toml(&res.end)).unwrap();
    let m2 = d.parts(&res.end).link_inertias[d.description.link_index("link2").unwrap()]
        .as_ref()
        .unwrap()
        .mass;
    let text = format!(
        r#"name = "reloaded"
[robot]
urdf = "robot.urdf"
tip = "tip"
task = "planar_xz"
[[parameter]]
name = "m2"
kind = "urdf"
field = "link.link2.mass"
bounds = [{m2:?}, {m2:?}]
[workspace]
samples = 128
[cost]
speed_fraction = 0.3
uniformity = {{ metric = "kappa_E0", weight = 0.5 }}
"#
    );
    let p = dir.path().join("reloaded.toml");
    std::fs::write(&p, text).unwrap();
    let d2 = Design::from_file(&p).unwrap();
    let w = cal.cost_weights();
    let ev1 = Evaluator::new(&d, None, w).unwrap();
    let ev2 = Evaluator::new(&d2, None, w).unwrap();
    let step = d.steps.last().unwrap();
    let c1 = ev1.values(&res.end, step.terms, step.uniformity).cost;
    let c2 = ev2.values(&d2.start(), step.terms, step.uniformity).cost;
    assert!((c1 - res.steps.last().unwrap().cost[1]).abs() <= 1e-12 * c1.abs());
    assert!(
        (c1 - c2).abs() <= 1e-9 * c1.abs(),
        "reported cost {c1}, reloaded robot's {c2}"
    );
}

/// A one-parameter planar design: `param` (a `[[parameter]]` body) and one constraint.
fn one_parameter_design(param: &str, constraint: &str, weights: &str) -> Design {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let text = format!(
        r#"name = "one"
[robot]
urdf = "{urdf}"
tip = "tip"
task = "planar_xz"
[[tube]]
link = "link1"
outer_diameter = 0.06
wall = 0.004
density = 2700
youngs_modulus = 70e9
[[tube]]
link = "link2"
outer_diameter = 0.05
wall = 0.003
density = 2700
youngs_modulus = 70e9
[[mass]]
name = "counterweight"
link = "link2"
mass = 0.8
at = -0.2
[[actuator]]
joint = "joint1"
family = "{family}"
peak_torque = 1000.0
moving = false
[[actuator]]
joint = "joint2"
family = "{family}"
peak_torque = 60.0
[payload]
mass = 0.5
[[parameter]]
{param}
[[constraint]]
{constraint}
[workspace]
samples = 128
ranges = {{ joint2 = [0.4, 2.6] }}
[cost]
{weights}
[[step]]
name = "one"
free = ["*"]
terms = ["C1", "C2"]
"#,
        urdf = root.join("planar2r/planar2r.urdf").display(),
        family = root.join("actuators/cha-100.toml").display(),
    );
    Design::from_toml(&text, None).unwrap_or_else(|e| panic!("{e}"))
}

/// Each constraint kind is active at the optimum of a problem built so: the unconstrained
/// optimum of one parameter is found first, and the constraint's bound is set halfway between
/// its values there and at the other end of the parameter's range (for gravity holding, the
/// row of joint 2; joint 1's large torque keeps its row slack).
#[test]
fn every_constraint_kind_is_active_at_some_optimum() {
    let cases: [(&str, &str, &str); 6] = [
        (
            "name = \"l1\"\nkind = \"length\"\njoint = \"joint2\"\nbounds = [0.4, 1.4]",
            "kind = \"reach\"\nfrom_joint = \"joint1\"",
            "weights = [1, 0, 0]\nalpha = [1, 0, 0]",
        ),
        (
            "name = \"d1\"\nkind = \"tube_diameter\"\nlink = \"link1\"\nbounds = [0.02, 0.12]",
            "kind = \"deflection\"",
            "weights = [1, 0, 0]\nalpha = [1, 0, 0]",
        ),
        (
            "name = \"tau2\"\nkind = \"peak_torque\"\njoint = \"joint2\"\nbounds = [30.0, 300.0]",
            "kind = \"torque_sum\"",
            "weights = [0, 1, 0]\nalpha = [0, 0.01, 0]",
        ),
        (
            "name = \"tau2\"\nkind = \"peak_torque\"\njoint = \"joint2\"\nbounds = [5.0, 300.0]",
            "kind = \"gravity_holding\"\nmargin = 0.1",
            "weights = [1, 0, 0]\nalpha = [1, 0, 0]",
        ),
        (
            "name = \"m_cw\"\nkind = \"mass\"\nmass = \"counterweight\"\nbounds = [0.0, 4.0]",
            "kind = \"moving_mass\"",
            "weights = [1, 0, 0]\nalpha = [1, 0, 0]",
        ),
        (
            "name = \"l1\"\nkind = \"length\"\njoint = \"joint2\"\nbounds = [0.4, 1.4]",
            "kind = \"metric\"\nmetric = \"kappa_Lambda\"",
            "weights = [1, 0, 0]\nalpha = [1, 0, 0]",
        ),
    ];
    let never = AtomicBool::new(false);
    let solve = |d: &Design| {
        let cal = calibrate(d).unwrap();
        run_study(
            d,
            &cal,
            &mut |_: usize, _: &str, _: &IterationRow| {},
            &never,
            None,
        )
        .unwrap()
        .0
    };
    for (param, kind, weights) in cases {
        // Unconstrained (a bound no value reaches), then the constraint's value at both ends.
        let loose = one_parameter_design(param, &format!("{kind}\nmax = 1e9"), weights);
        let free = solve(&loose);
        let p = &loose.parameters[0];
        let far = if (free.end[0] - p.lower).abs() < (free.end[0] - p.upper).abs() {
            p.upper
        } else {
            p.lower
        };
        let cal = calibrate(&loose).unwrap();
        let ev = Evaluator::new(&loose, None, cal.cost_weights()).unwrap();
        let row = loose.constraints.len() - 1;
        let g_opt = ev.values(&free.end, [true, true, false], false).constraints[row];
        let g_far = ev.values(&[far], [true, true, false], false).constraints[row];
        assert!(
            (g_opt - g_far).abs() > 1e-9 * g_opt.abs().max(1e-12),
            "{kind}: the constraint does not change with {}",
            p.name
        );
        let (sense, mid) = if g_opt > g_far {
            ("max", 0.5 * (g_opt + g_far))
        } else {
            ("min", 0.5 * (g_opt + g_far))
        };
        let tight = one_parameter_design(param, &format!("{kind}\n{sense} = {mid:?}"), weights);
        let res = solve(&tight);
        let step = res.steps.last().unwrap();
        let c = step.constraints.last().unwrap();
        assert!(step.converged, "{kind}: {}", step.status);
        assert!(
            c.active,
            "{kind}: {} = {} with {sense} {mid} is not active ({} = {:?})",
            c.label, c.after, p.name, res.end
        );
    }
}

/// The shipped 4-joint design with its cost in the task form on a small grid.
fn artisan4_task_form() -> Design {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/artisan4/design.toml");
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace("samples = 512", "samples = 64")
        .replace(
            "[cost]\n",
            "[cost]\nform = \"task\"\ntask_grid = 5\ntask_configurations = 4\n",
        );
    Design::from_toml(&text, Some(&p)).unwrap_or_else(|e| panic!("{e}"))
}

/// The task form's gradient (the seeds carried onto their positions at η, the soft minimum,
/// the weights) equals central differences of its value for every parameter.
#[test]
fn task_form_gradients_match_central_differences() {
    let d = artisan4_task_form();
    let cal = calibrate(&d).unwrap();
    let weights = cal.cost_weights();
    let ev = Evaluator::new(&d, None, weights).unwrap();
    let (positions, configurations) = ev.task_form_size().unwrap();
    assert!(
        positions >= 4 && configurations >= 3 * positions,
        "{positions} {configurations}"
    );
    let eta = d.start();
    let free: Vec<usize> = (0..d.dim()).collect();
    for terms in [[true, false, false], [true, true, true]] {
        let (v, g, _) = ev.values_and_gradients(&eta, &free, terms, false);
        assert!(v.cost.is_finite() && v.cost > 0.0);
        for (k, p) in d.parameters.iter().enumerate() {
            let h = 1e-6 * (p.upper - p.lower);
            let at = |s: f64| {
                let mut e = eta.clone();
                e[k] += s * h;
                ev.values(&e, terms, false).cost
            };
            let fd = (at(1.0) - at(-1.0)) / (2.0 * h);
            let scale = v.cost.abs() / (p.upper - p.lower);
            assert!(
                (g[k] - fd).abs() <= 1e-6 * scale.max(g[k].abs()),
                "{terms:?} / {}: exact {:e}, central difference {fd:e}",
                p.name,
                g[k]
            );
        }
    }
}

/// The task form takes each position's best configuration: its C1 mean is below the joint
/// form's at the same design (the best of a self-motion beats the joint-space average), and
/// the soft minimum tends to the smallest configuration cost as the temperature falls.
#[test]
fn task_form_picks_the_best_configuration() {
    let d = artisan4_task_form();
    let cal = calibrate(&d).unwrap();
    let weights = cal.cost_weights();
    let task = Evaluator::new(&d, None, weights).unwrap();
    let joint = Evaluator::new(&d, None, weights).unwrap().joint_form();
    let eta = d.start();
    let c1 = |ev: &Evaluator| ev.values(&eta, [true, false, false], false).cost;
    let (t, j) = (c1(&task), c1(&joint));
    assert!(t < 0.8 * j, "task form {t} vs joint form {j}");
    let mut cold = d.clone();
    cold.file.cost.task_temperature = 1e-4;
    let mut warm = d.clone();
    warm.file.cost.task_temperature = 1.0;
    let c = |d: &Design| c1(&Evaluator::new(d, None, weights).unwrap());
    let (cold, warm) = (c(&cold), c(&warm));
    assert!(cold <= t && t < warm, "{cold} <= {t} < {warm}");
}

/// The shipped study with joint 4 locked at 0.5 rad (its actuator, peak-torque parameter and
/// range removed), written into `dir` with the robot paths made absolute.
fn artisan4_locked(dir: &Path) -> Design {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/artisan4");
    let text = std::fs::read_to_string(src.join("design.toml")).unwrap();
    let mut out = String::new();
    let mut skip = false;
    for block in text.split_inclusive('\n') {
        let line = block.trim_end();
        if line.starts_with("[[") || (line.starts_with('[') && !line.starts_with("[[")) {
            skip = false;
        }
        if line.starts_with("joint = \"joint4\"") && out.ends_with("[[actuator]]\n") {
            out.truncate(out.len() - "[[actuator]]\n".len());
            skip = true;
        }
        if line == "name = \"tau4\"" {
            out.truncate(out.len() - "[[parameter]]\n".len());
            skip = true;
        }
        if skip {
            continue;
        }
        let key = line.split('=').next().unwrap_or("").trim();
        let fixed = match line.split_once("= \"") {
            Some((head, rest)) if ["urdf", "actuators", "family"].contains(&key) => {
                format!("{head}= \"{}/{rest}\n", src.display())
            }
            _ if key == "ranges" => {
                "ranges = { joint3 = [-2.356194490192345, 2.356194490192345] }\n".to_string()
            }
            _ if line == "task = \"position\"" => {
                "task = \"position\"\nlock = { joint4 = 0.5 }\n".into()
            }
            _ => block.to_string(),
        };
        out += &fixed;
    }
    let path = dir.join("artisan4-locked.toml");
    std::fs::write(&path, out).unwrap();
    Design::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The adjoint gradient (`values_and_gradients` where it applies) equals forward mode to
/// rounding for every parameter kind it covers: lengths, tube diameter and wall, a lumped mass
/// and its position, peak torque, gear ratio, a URDF mass (planar, the full gravity bound, a
/// minimum radius), and the shipped 4-joint study (the projected bound), each with the spectral
/// and the Frobenius norm, for each step's terms, at the start and at a point away from it.
#[test]
fn adjoint_gradients_match_forward_mode() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/artisan4/design.toml");
    let artisan4 = Design::from_file(&p).unwrap();
    // Each also with the Frobenius norm for ‖·‖ and κ; and the shipped study with joint 4
    // locked (its length parameter l3 then moves a locked joint's origin: a merged body's
    // inertia and the next origin in the merged frame).
    let locked_dir = tempfile::tempdir().unwrap();
    let mut designs = vec![
        design("planar2r_adjoint.toml"),
        artisan4,
        artisan4_locked(locked_dir.path()),
    ];
    for k in 0..2 {
        let mut f = designs[k].clone();
        f.file.cost.norm = artisan_opspace::Norm::Frobenius;
        designs.push(f);
    }
    let locked = &designs[2];
    assert_eq!(locked.nq(), 3);
    assert!(locked.parameters.iter().any(|p| p.name == "l3"));
    for d in designs {
        let frobenius = d.file.cost.norm == artisan_opspace::Norm::Frobenius;
        // The calibration's weights, with the terms and κ halves it switched off switched on
        // (every branch of the pass counts).
        let mut weights = calibrate(&d).unwrap().cost_weights();
        for t in 0..2 {
            if weights.w[t] == 0.0 {
                weights.w[t] = 1.0;
            }
            if weights.alpha[t] == 0.0 {
                weights.alpha[t] = 0.5;
            }
        }
        let ev = Evaluator::new(&d, None, weights).unwrap();
        let free: Vec<usize> = (0..d.dim()).collect();
        let start = d.start();
        let moved: Vec<f64> = d
            .parameters
            .iter()
            .zip(&start)
            .map(|(p, &s)| s + 0.3 * (0.5 * (p.lower + p.upper) - s))
            .collect();
        // For the shipped study also a point where one sample's two largest singular values
        // of E0 agree to 6e-10 (forward mode needs the Rayleigh-quotient derivative of the
        // separated eigenvalue in `symmetric_eigenvalues` there).
        let mut points = vec![start, moved];
        if d.file.name == "artisan4" && !frobenius && d.file.robot.lock.is_empty() {
            points.push(vec![
                0.5254393369544399,
                0.17997595751645573,
                0.15948470552910426,
                0.057859613083246844,
                0.03244508962114799,
                0.11999999996819422,
                85.32476652887453,
                194.88513120016574,
                62.305875077416545,
                30.884227193172848,
            ]);
        }
        for eta in points {
            for terms in [
                [true, false, false],
                [false, true, false],
                [true, true, false],
            ] {
                assert!(ev.adjoint_applies(terms, false), "{}", d.file.name);
                let (va, ga, ja) = ev
                    .adjoint_values_and_gradients(&eta, &free, terms)
                    .expect("the adjoint path applies");
                let (vf, gf, jf) = ev.forward_values_and_gradients(&eta, &free, terms, false);
                let close = |what: &str, a: &[f64], f: &[f64]| {
                    let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    for (k, (x, y)) in a.iter().zip(f).enumerate() {
                        assert!(
                            (x - y).abs() <= 1e-9 * scale + 1e-14,
                            "{} {terms:?} (Frobenius: {frobenius}) {what} / {}: adjoint {x:e}, \
                             forward {y:e}",
                            d.file.name,
                            d.parameters[k].name
                        );
                    }
                };
                assert!((va.cost - vf.cost).abs() <= 1e-12 * vf.cost.abs());
                assert!(gf.iter().any(|&x| x != 0.0));
                close("cost", &ga, &gf);
                for (r, c) in d.constraints.iter().enumerate() {
                    close(&c.label, &ja[r], &jf[r]);
                }
            }
        }
    }
}
