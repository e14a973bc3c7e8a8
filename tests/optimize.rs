//! End-to-end tests of `artisan-design optimize`: a small study runs and writes its files, and
//! malformed design files are refused with exit code 2, naming the key and the line.

use std::path::{Path, PathBuf};

mod util;
use util::run;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A small planar design (the C1 split of a fixed reach), with absolute robot paths so that it
/// can be written anywhere.
fn base_design() -> String {
    let r = root();
    format!(
        r#"name = "planar-e2e"
[robot]
urdf = "{urdf}"
tip = "tip"
task = "planar_xz"

[[tube]]
link = "link1"
outer_diameter = 0.05
wall = 0.003
density = 2700
youngs_modulus = 70e9

[[mass]]
name = "elbow"
link = "link1"
mass = 1.0
at = 1.0

[[actuator]]
joint = "joint2"
family = "{family}"
peak_torque = 40.0

[[parameter]]
name = "l1"
kind = "length"
joint = "joint2"
bounds = [0.3, 1.5]

[[parameter]]
name = "l2"
kind = "length"
joint = "tip_joint"
bounds = [0.3, 1.5]

[[parameter]]
name = "tau2"
kind = "peak_torque"
joint = "joint2"
bounds = [28.0, 120.0]

[[constraint]]
kind = "linear"
terms = {{ l1 = 1, l2 = 1 }}
equal = 1.8

[[constraint]]
kind = "gravity_holding"
margin = 0.1
max = 0.0

[workspace]
samples = 64
ranges = {{ joint2 = [0.4, 2.6] }}

[cost]
weights = [1, 0, 0]
alpha = [2.0, 0, 0]

[[step]]
name = "all"
free = ["*"]
terms = ["C1"]
"#,
        urdf = r.join("robots/planar2r/planar2r.urdf").display(),
        family = r.join("robots/actuators/cha-100.toml").display(),
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn optimize_writes_its_files_and_they_reload() {
    let dir = tempfile::tempdir().unwrap();
    let design = write(dir.path(), "d.toml", &base_design());
    let out = dir.path().join("out");
    let (code, stdout, err) = run(&[
        "optimize",
        design.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("workspace mean"), "{stdout}");
    assert!(err.contains("step 1 it   0"), "no progress line:\n{err}");
    for f in ["robot.urdf", "actuators.toml", "result.json", "summary.txt"] {
        assert!(out.join(f).is_file(), "{f} not written");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let end = json["study"]["end"].as_array().unwrap();
    let l1 = end[0].as_f64().unwrap();
    let l2 = end[1].as_f64().unwrap();
    assert!((l1 + l2 - 1.8).abs() < 1e-8, "l1 + l2 = {}", l1 + l2);
    // The written robot loads in the other commands.
    let urdf = out.join("robot.urdf");
    let (code, _, err) = run(&["inspect", urdf.to_str().unwrap(), "--tip", "tip"]);
    assert_eq!(code, 0, "{err}");
}

/// A step stopped by the iteration limit: exit code 1, the files written, and a note on stderr
/// naming the step, its status and what to change.
#[test]
fn an_iteration_limit_exits_1_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let text = base_design() + "\n[solver]\nmax_iterations = 1\n";
    let design = write(dir.path(), "d.toml", &text);
    let out = dir.path().join("out");
    let (code, _, err) = run(&[
        "optimize",
        design.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(out.join("result.json").is_file());
    assert!(
        err.contains("note: step 1 `all` ended with status MaxIterations")
            && err.contains("max_iterations"),
        "{err}"
    );
}

/// Malformed design files: each exits with 2 and names the key and its line.
#[test]
fn malformed_design_files_name_key_and_line() {
    let base = base_design();
    let line_of = |text: &str, needle: &str| -> usize {
        text.lines()
            .position(|l| l.contains(needle))
            .map(|i| i + 1)
            .unwrap_or_else(|| panic!("{needle} not in the design"))
    };
    // (what, the design text, text that must appear in the message, the line it must name)
    type Case = (&'static str, String, &'static str, [String; 2]);
    let mut cases: Vec<Case> = Vec::new();
    let mut case = |what: &'static str, from: &str, to: &str, needle: &'static str, at: &str| {
        assert!(
            base.contains(from),
            "{what}: `{from}` not in the base design"
        );
        let text = base.replacen(from, to, 1);
        // The line of the key, or of the header of the table entry it is in.
        let line = line_of(&text, at);
        let header = text
            .lines()
            .take(line)
            .enumerate()
            .filter(|(_, l)| l.starts_with('['))
            .last()
            .map_or(line, |(i, _)| i + 1);
        cases.push((
            what,
            text,
            needle,
            [format!(":{line}:"), format!(":{header}:")],
        ));
    };
    case(
        "unknown top-level key",
        "name = \"planar-e2e\"",
        "name = \"planar-e2e\"\nnmae = 1",
        "nmae",
        "nmae",
    );
    case(
        "wrong type",
        "samples = 64",
        "samples = \"many\"",
        "samples",
        "samples =",
    );
    case(
        "bounds inverted",
        "bounds = [0.3, 1.5]",
        "bounds = [1.5, 0.3]",
        "bounds",
        "name = \"l1\"",
    );
    case(
        "start outside the bounds",
        "name = \"l1\"",
        "name = \"l1\"\nstart = 3.0",
        "outside its bounds",
        "name = \"l1\"",
    );
    case(
        "missing joint",
        "joint = \"tip_joint\"",
        "joint = \"no_such_joint\"",
        "no_such_joint",
        "name = \"l2\"",
    );
    case(
        "missing link",
        "link = \"link1\"\nouter",
        "link = \"nolink\"\nouter",
        "nolink",
        "[[tube]]",
    );
    case(
        "unknown parameter kind",
        "kind = \"length\"",
        "kind = \"lenght\"",
        "lenght",
        "lenght",
    );
    case(
        "length without joint",
        "kind = \"length\"\njoint = \"joint2\"",
        "kind = \"length\"",
        "needs `joint`",
        "name = \"l1\"",
    );
    case(
        "unknown key in a parameter",
        "name = \"l1\"",
        "name = \"l1\"\nlower = 0.3",
        "lower",
        "lower = 0.3",
    );
    case(
        "two senses",
        "equal = 1.8",
        "equal = 1.8\nmax = 2.0",
        "exactly one",
        "kind = \"linear\"",
    );
    case(
        "infeasible linear constraint",
        "equal = 1.8",
        "equal = 5.0",
        "infeasible",
        "kind = \"linear\"",
    );
    case(
        "step with no free parameter",
        "free = [\"*\"]",
        "free = []",
        "no free parameter",
        "name = \"all\"",
    );
    case(
        "step with an unknown term",
        "terms = [\"C1\"]",
        "terms = [\"C1\", \"C9\"]",
        "C9",
        "name = \"all\"",
    );
    case(
        "unknown metric",
        "kind = \"gravity_holding\"\nmargin = 0.1\nmax = 0.0",
        "kind = \"metric\"\nmetric = \"kappa_X\"\nmax = 3.0",
        "kappa_X",
        "kind = \"metric\"",
    );
    case(
        "samples zero",
        "samples = 64",
        "samples = 0",
        "samples",
        "samples = 0",
    );
    case(
        "wall thicker than half the diameter",
        "wall = 0.003",
        "wall = 0.03",
        "wall",
        "[[tube]]",
    );
    case(
        "speed fraction out of range",
        "alpha = [2.0, 0, 0]",
        "alpha = [2.0, 0, 0]\nspeed_fraction = 2.0",
        "speed_fraction",
        "speed_fraction",
    );
    case(
        "negative margin",
        "margin = 0.1",
        "margin = -0.1",
        "margin",
        "kind = \"gravity_holding\"",
    );
    case(
        "workspace range outside the limits",
        "joint2 = [0.4, 2.6]",
        "joint2 = [0.4, 9.0]",
        "wider",
        "ranges",
    );
    case(
        "actuator on a fixed joint",
        "joint = \"joint2\"\nfamily",
        "joint = \"tip_joint\"\nfamily",
        "not an active joint",
        "[[actuator]]",
    );
    case(
        "task form of the cost on a planar task",
        "alpha = [2.0, 0, 0]",
        "alpha = [2.0, 0, 0]\nform = \"task\"",
        "needs a position task",
        "form",
    );
    case(
        "task-form grid too small",
        "alpha = [2.0, 0, 0]",
        "alpha = [2.0, 0, 0]\ntask_grid = 1",
        "task_grid",
        "task_grid",
    );
    let dir = tempfile::tempdir().unwrap();
    let mut problems = Vec::new();
    for (k, (what, text, needle, line)) in cases.iter().enumerate() {
        let p = write(dir.path(), &format!("bad{k}.toml"), text);
        let (code, out, err) = run(&[
            "optimize",
            p.to_str().unwrap(),
            "--out",
            dir.path().join("o").to_str().unwrap(),
        ]);
        if code != 2
            || !out.is_empty()
            || !err.contains(needle)
            || !line.iter().any(|l| err.contains(l.as_str()))
            || err.contains("panicked")
        {
            problems.push(format!(
                "{what}: exit {code}, expected `{needle}` at `{line:?}`, got:\n{err}"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The fairness rules of the shipped study (robots/artisan4/design.toml), checked on the
/// optimized design from the written URDF and actuator file alone: the PUMA's reach, the same
/// load at the wrist point, the PUMA's torque budget, the deflection limit, joint ranges no
/// wider than the PUMA's.
#[test]
fn shipped_study_is_fair_to_the_puma_by_its_written_files() {
    use artisan_dynamics::{
        forward_kinematics, ActuatorTable, ChainOptions, Data, RobotDescription,
    };
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = run(&[
        "optimize",
        "robots/artisan4/design.toml",
        "--quiet",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    // The README's first command: every step converges (or stops acceptable).
    assert_eq!(code, 0, "{err}");
    let d = RobotDescription::from_file(dir.path().join("robot.urdf")).unwrap();
    let table = ActuatorTable::from_file(dir.path().join("actuators.toml")).unwrap();
    let table_entries = table.entries.clone();
    let model = d
        .build_model(&ChainOptions {
            tip: Some("wrist".into()),
            locks: vec![],
            actuators: Some(table),
        })
        .unwrap();
    // Reach: the wrist point from the shoulder (joint 2's origin) with the arm stretched.
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0; 4]);
    let (r, p) = model.tip_frame();
    let last = data.bodies.last().unwrap();
    let wrist = last.rotation * (r * nalgebra::Vector3::zeros() + p) + last.translation;
    let reach = (wrist - data.bodies[1].translation).norm();
    assert!((reach - 0.8649).abs() < 1e-6, "reach {reach}");
    // Load: the wrist link carries the PUMA's wrist links (1.25 kg) and the 2.5 kg payload.
    let w = d.links[d.link_index("wrist").unwrap()]
        .inertial
        .as_ref()
        .unwrap();
    assert!((w.mass - 3.75).abs() < 1e-9, "wrist load {} kg", w.mass);
    // Torque budget of the PUMA's joints 1-3.
    let sum: f64 = model.joints().iter().map(|j| j.actuator.peak_torque).sum();
    assert!(sum <= 373.4 * (1.0 + 1e-6), "sum of peak torques {sum}");
    // Deflection of the wrist point under gravity and payload with the arm stretched
    // horizontally (q = 0), at most 3 mm: an Euler-Bernoulli beam along the arm, integrated
    // numerically, loaded by the written links' masses (each tube's weight spread along it,
    // the rest of its link at the link's remaining centre of mass), plus each gear's twist
    // under the gravity torque of the written model. The tube sections are the written
    // parameters d2..d4 with the design file's wall, density and modulus; the gear
    // stiffness is the written actuator file's.
    let urdf_text = std::fs::read_to_string(dir.path().join("robot.urdf")).unwrap();
    let param = |name: &str| -> f64 {
        let at = urdf_text.find(&format!(" {name} = ")).unwrap() + name.len() + 4;
        urdf_text[at..].split(' ').next().unwrap().parse().unwrap()
    };
    let (wall, density, modulus) = (0.003, 2700.0, 70e9);
    let joint_x: Vec<f64> = data.bodies.iter().map(|b| b.translation.x).collect();
    let x_of = |b: usize| joint_x[b];
    // Tubes of links 2-4: from joint b's origin to the next joint (the wrist for link 4).
    let ends = [x_of(1), x_of(2), x_of(3), wrist.x];
    let tubes: Vec<(f64, f64, f64, f64)> = (0..3)
        .map(|k| {
            let d = param(&format!("d{}", k + 2));
            let inner = d - 2.0 * wall;
            let area = std::f64::consts::PI * (d * d - inner * inner) / 4.0;
            let ei = modulus * std::f64::consts::PI * (d.powi(4) - inner.powi(4)) / 64.0;
            (ends[k], ends[k + 1], density * area, ei)
        })
        .collect();
    let g0 = model.gravity().norm();
    // Point loads (x, N): each moving link's mass less its tube's, at the rest's centre.
    let mut points = Vec::new();
    for b in 1..model.nq() {
        let m = model.bodies()[b].inertia.mass;
        let c = data.bodies[b].com.x;
        let (x0, x1, rho_a, _) = tubes[b - 1];
        let mt = rho_a * (x1 - x0);
        assert!(m > mt, "link {} lighter than its tube", b + 1);
        points.push(((m * c - mt * 0.5 * (x0 + x1)) / (m - mt), (m - mt) * g0));
    }
    let moment = |x: f64| -> f64 {
        let p: f64 = points.iter().map(|&(xp, f)| f * (xp - x).max(0.0)).sum();
        let w: f64 = tubes
            .iter()
            .map(|&(x0, x1, rho_a, _)| {
                let a = x0.max(x);
                if x1 > a {
                    rho_a * g0 * ((x1 - x).powi(2) - (a - x).powi(2)) / 2.0
                } else {
                    0.0
                }
            })
            .sum();
        p + w
    };
    let steps = 20000;
    let mut bending = 0.0;
    for &(x0, x1, _, ei) in &tubes {
        let h = (x1 - x0) / steps as f64;
        for i in 0..steps {
            let x = x0 + (i as f64 + 0.5) * h;
            bending += moment(x) * (wrist.x - x) / ei * h;
        }
    }
    artisan_dynamics::gravity(&model, &mut data);
    let mut twist = 0.0;
    for (b, name) in [(1, "joint2"), (2, "joint3"), (3, "joint4")] {
        let k = table_entries[name].torsional_stiffness.unwrap();
        twist += data.gravity[b].abs() / k * (wrist.x - x_of(b));
    }
    let deflection = bending + twist;
    println!("deflection {deflection:e} m (bending {bending:e}, gears {twist:e})");
    assert!(
        deflection <= 0.003 * (1.0 + 1e-6),
        "deflection {deflection} m (bending {bending}, gears {twist})"
    );
    // Joint ranges within the PUMA's: ±160°, −225°..45°, and 270° for each elbow.
    let deg = std::f64::consts::PI / 180.0;
    let j = model.joints();
    assert!(j[0].lower >= -160.0 * deg - 1e-9 && j[0].upper <= 160.0 * deg + 1e-9);
    assert!(j[1].lower >= -225.0 * deg - 1e-9 && j[1].upper <= 45.0 * deg + 1e-9);
    for e in &j[2..] {
        assert!(
            e.upper - e.lower <= 270.0 * deg + 1e-9,
            "{}: {} rad",
            e.name,
            e.upper - e.lower
        );
    }
}

/// A sweep point out of range is bad input, and nothing is written.
#[test]
fn sweep_index_out_of_range_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let (code, _, err) = run(&[
        "optimize",
        "robots/artisan4/design.toml",
        "--sweep-index",
        "99",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("the sweep has 5 points"), "{err}");
    assert!(!out.join("sweep-99").exists());
    let (code, _, err) = run(&["merge", dir.path().to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no sweep-K/result.json"), "{err}");
}

/// `--cost-form task` on a design whose task is not a position is bad input, and writes
/// nothing.
#[test]
fn task_form_of_a_planar_design_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "planar.toml", &base_design());
    let out = dir.path().join("o");
    let (code, _, err) = run(&[
        "optimize",
        p.to_str().unwrap(),
        "--cost-form",
        "task",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("needs a position task"), "{err}");
    assert!(!out.exists());
}

/// `compare` of two robots prints the table with ratios and writes a report with no script
/// whose every referenced file exists.
#[test]
fn compare_prints_ratios_and_writes_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let rep = dir.path().join("cmp");
    let (code, out, err) = run(&[
        "compare",
        "robots/puma560/puma560.urdf:tip=link3:point=-0.0203,-0.4331,0:payload=2.5:name=PUMA",
        "robots/artisan4/artisan4.urdf:tip=wrist:name=ARTISAN",
        "--samples",
        "256",
        "--grid",
        "7",
        "--min-radius",
        "0.25",
        "--report",
        rep.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("/PUMA") && out.contains("mean effective inertia"),
        "{out}"
    );
    // (b): the rows over common positions, best / mean / worst, each with its ratio.
    let common = out
        .lines()
        .find(|l| l.starts_with("(b) "))
        .unwrap_or_else(|| panic!("no (b) table in {out}"));
    let n: usize = common.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(n > 0 && n < 49, "{common}");
    for pick in ["(best)", "(mean)", "(worst)"] {
        let row = out
            .lines()
            .find(|l| l.starts_with("kappa_E0, mean") && l.contains(pick))
            .unwrap_or_else(|| panic!("no {pick} row in {out}"));
        let ratio: f64 = row.split_whitespace().last().unwrap().parse().unwrap();
        assert!(ratio.is_finite() && ratio > 0.0, "{row}");
    }
    let html = std::fs::read_to_string(rep.join("report.html")).unwrap();
    assert!(!html.to_lowercase().contains("<script"));
    assert!(
        html.matches("src=\"").count() >= 4,
        "the figures are not referenced"
    );
    for piece in html.split("src=\"").skip(1) {
        let file = piece.split('"').next().unwrap();
        assert!(
            rep.join(file).is_file(),
            "report.html references {file}, which is missing"
        );
    }
    let (code, _, err) = run(&[
        "compare",
        "robots/artisan4/artisan4.urdf:tip=wrist:colour=red",
        "x.urdf",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("unknown key `colour`"), "{err}");
}
