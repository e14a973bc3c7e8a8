//! End-to-end tests of the `artisan-design` binary: every command is run as a user would run
//! it, from the workspace root, and its exit code, stdout and stderr are checked.
//!
//! Reference values: the closed forms in the header of `robots/planar2r/planar2r.urdf`, the
//! masses in the header of `robots/test/branched.urdf`, and the PUMA 560 values of
//! `../shared/reference/puma560-values.md` (computed by an independent rigid-body library).

use artisan_analysis::results::{AnalyzeResult, MetricsOutput};
use artisan_opspace::{MetricId, METRICS};
use serde::Deserialize;
use serde_json::{json, Value};
use std::collections::BTreeSet;
use std::fs;
use std::path::Path;
use std::process::Command;

mod util;
use util::run;

const PUMA: &str = "robots/puma560/puma560.urdf";
const PLANAR: &str = "robots/planar2r/planar2r.urdf";
const BRANCHED: &str = "robots/test/branched.urdf";
const BAD_DIR: &str = "tests/fixtures/bad";
const PUMA_Q0: &str = "0,0,0,0,0,0";
const PUMA_TOTAL_MASS: f64 = 23.45;

/// Runs a command that must succeed; returns its stdout.
fn run_ok(args: &[&str]) -> String {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "artisan-design {args:?} failed:\n{err}");
    out
}

/// Runs a command that must succeed and print JSON; returns the parsed JSON.
fn run_json(args: &[&str]) -> Value {
    let out = run_ok(args);
    serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("artisan-design {args:?}: stdout is not JSON ({e}):\n{out}"))
}

/// What is wrong with the way a command refused bad input (empty when it did it right): the
/// exit code must be 2, stdout empty, stderr free of panics and containing every needle.
fn bad_input_problems(args: &[&str], needles: &[&str]) -> Vec<String> {
    let (code, out, err) = run(args);
    let mut problems = Vec::new();
    if code != 2 {
        problems.push(format!("exit code {code}, expected 2"));
    }
    if !out.is_empty() {
        problems.push(format!("stdout is not empty: {out:?}"));
    }
    for bad in ["panicked", "RUST_BACKTRACE"] {
        if err.contains(bad) {
            problems.push(format!("stderr contains {bad:?}"));
        }
    }
    for needle in needles {
        if !err.contains(needle) {
            problems.push(format!("stderr lacks {needle:?}"));
        }
    }
    problems
        .into_iter()
        .map(|p| format!("artisan-design {args:?}: {p}; stderr: {err:?}"))
        .collect()
}

/// Asserts that a command is refused as bad input (see `bad_input_problems`).
fn assert_bad_input(args: &[&str], needles: &[&str]) {
    let problems = bad_input_problems(args, needles);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, expected {want} (difference {:e} > {tol:e})",
        (got - want).abs()
    );
}

fn assert_all_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        assert_close(&format!("{what}[{i}]"), g, w, tol);
    }
}

/// A JSON array of numbers.
fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("not a number: {x}")))
        .collect()
}

/// A JSON matrix (a list of rows); checks its shape.
fn matrix(v: &Value, rows: usize, cols: usize) -> Vec<Vec<f64>> {
    let m: Vec<Vec<f64>> = v
        .as_array()
        .unwrap_or_else(|| panic!("not a matrix: {v}"))
        .iter()
        .map(numbers)
        .collect();
    assert_eq!(m.len(), rows, "row count of {v}");
    for row in &m {
        assert_eq!(row.len(), cols, "column count of {v}");
    }
    m
}

fn names(v: &Value) -> Vec<&str> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_str().unwrap_or_else(|| panic!("not a string: {x}")))
        .collect()
}

/// The chain's actuator entry of `joint` in `inspect --json`.
fn actuator<'a>(inspect: &'a Value, joint: &str) -> &'a Value {
    inspect["chain"]["actuators"]
        .as_array()
        .expect("chain.actuators")
        .iter()
        .find(|a| a["joint"] == joint)
        .unwrap_or_else(|| panic!("no actuator for {joint}"))
}

/// Writes `text` to `name` in `dir`; returns the path as a string.
fn write_file(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    fs::write(&path, text).expect("cannot write a temporary file");
    path.to_str()
        .expect("temporary path is not UTF-8")
        .to_string()
}

// ------------------------------------------------------------------------------------------
// 1. Malformed robot and actuator files (tests/fixtures/bad/expected.toml)
// ------------------------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BadCase {
    urdf: String,
    actuators: Option<String>,
    tip: String,
    expect: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BadCases {
    case: Vec<BadCase>,
}

#[test]
fn every_bad_fixture_exits_2_naming_the_file_and_the_culprit() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(BAD_DIR);
    let text = fs::read_to_string(dir.join("expected.toml")).expect("expected.toml");
    let cases: BadCases = toml::from_str(&text).expect("expected.toml does not parse");

    // Every fixture in the folder has a case (a new fixture without one would go untested).
    let covered: BTreeSet<String> = cases
        .case
        .iter()
        .flat_map(|c| [Some(&c.urdf), c.actuators.as_ref()])
        .flatten()
        .cloned()
        .collect();
    for entry in fs::read_dir(&dir).expect("tests/fixtures/bad") {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(
            name == "expected.toml" || covered.contains(&name),
            "{BAD_DIR}/{name} has no [[case]] in expected.toml"
        );
    }

    let mut problems = Vec::new();
    for case in &cases.case {
        let urdf = format!("{BAD_DIR}/{}", case.urdf);
        let actuators = case.actuators.as_ref().map(|a| format!("{BAD_DIR}/{a}"));
        let mut args = vec!["inspect", urdf.as_str(), "--tip", case.tip.as_str()];
        if let Some(a) = &actuators {
            args.extend(["--actuators", a.as_str()]);
        }
        let culprit = actuators.as_deref().unwrap_or(&urdf);
        let file_name = Path::new(culprit).file_name().unwrap().to_str().unwrap();
        problems.extend(bad_input_problems(&args, &[&case.expect, file_name]));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

// ------------------------------------------------------------------------------------------
// 2. inspect on the PUMA 560
// ------------------------------------------------------------------------------------------

#[test]
fn inspect_puma_json_reports_mass_chain_and_actuators() {
    let v = run_json(&["inspect", PUMA, "--tip", "link6", "--json"]);
    assert_close(
        "total_mass",
        v["total_mass"].as_f64().unwrap(),
        PUMA_TOTAL_MASS,
        1e-12,
    );
    let chain = &v["chain"];
    assert_eq!(chain["tip"], "link6");
    assert_eq!(
        names(&chain["joints"]),
        ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6"]
    );
    let chain_mass = chain["total_mass"].as_f64().unwrap();
    assert_close("chain.total_mass", chain_mass, PUMA_TOTAL_MASS, 1e-12);

    // actuators.toml: joint2 gear_ratio = 107.815, rotor_inertia = 409e-6.
    let reflected = actuator(&v, "joint2")["reflected_inertia"]
        .as_f64()
        .unwrap();
    assert_close("joint2 G²Jm", reflected, 107.815_f64.powi(2) * 409e-6, 1e-9);

    let file = v["actuator_file"].as_str().expect("actuator_file");
    assert!(
        file.starts_with("robots/puma560/actuators.toml") && file.contains("beside the URDF"),
        "actuator_file = {file:?}"
    );
}

#[test]
fn inspect_puma_text_prints_the_total_mass() {
    let out = run_ok(&["inspect", PUMA, "--tip", "link6"]);
    assert!(out.contains("total mass 23.4500 kg"), "{out}");
}

#[test]
fn no_actuators_ignores_the_file_beside_the_urdf() {
    let v = run_json(&[
        "inspect",
        PUMA,
        "--tip",
        "link6",
        "--no-actuators",
        "--json",
    ]);
    assert_eq!(v["actuator_file"], Value::Null);
    let reflected = actuator(&v, "joint2")["reflected_inertia"]
        .as_f64()
        .unwrap();
    assert_eq!(reflected, 0.0);
}

// ------------------------------------------------------------------------------------------
// 3. metrics on the PUMA 560
// ------------------------------------------------------------------------------------------

/// Keys every configuration of `metrics` has (later issues may add more).
const CONFIG_KEYS: [&str; 8] = ["q", "qd", "position", "J", "Jdot_qd", "A", "g", "b"];

/// Published PUMA 560 values (tests/fixtures/puma560-reference.toml, shared with the dynamics
/// crate's tests).
#[derive(Deserialize)]
struct PumaReference {
    q: [f64; 6],
    a: [[f64; 6]; 6],
    g: [f64; 6],
    wrist: [f64; 3],
}

#[derive(Deserialize)]
struct PumaReferenceFile {
    tolerance: f64,
    case: Vec<PumaReference>,
}

fn puma_reference() -> PumaReferenceFile {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/puma560-reference.toml");
    toml::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn metrics_puma_at_zero_has_the_documented_shape_and_mass_matrix() {
    // The output is JSON: there is no --json flag.
    assert_bad_input(
        &["metrics", PUMA, "--tip", "link6", "--q", PUMA_Q0, "--json"],
        &["--json"],
    );
    let v = run_json(&["metrics", PUMA, "--tip", "link6", "--q", PUMA_Q0]);
    let top: BTreeSet<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(top, BTreeSet::from(["joints", "configs"]));
    assert_eq!(
        names(&v["joints"]),
        ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6"]
    );
    let configs = v["configs"].as_array().unwrap();
    assert_eq!(configs.len(), 1);
    let c = &configs[0];
    for key in CONFIG_KEYS {
        assert!(c.get(key).is_some(), "configuration lacks {key:?}: {c}");
    }
    assert_eq!(numbers(&c["q"]), [0.0; 6]);
    assert_eq!(numbers(&c["qd"]), [0.0; 6]);
    assert_eq!(numbers(&c["position"]).len(), 3);
    assert_eq!(numbers(&c["Jdot_qd"]).len(), 3);
    matrix(&c["J"], 3, 6);

    let a = matrix(&c["A"], 6, 6);
    let file = puma_reference();
    let (reference, tol) = (&file.case[0], file.tolerance);
    let diagonal: Vec<f64> = (0..6).map(|i| a[i][i]).collect();
    let expected: Vec<f64> = (0..6).map(|i| reference.a[i][i]).collect();
    assert_all_close("diag A(0)", &diagonal, &expected, tol);
    assert_all_close("g(0)", &numbers(&c["g"]), &reference.g, tol);
}

#[test]
fn metrics_pose_task_gives_a_6x6_jacobian() {
    let v = run_json(&[
        "metrics", PUMA, "--tip", "link6", "--q", PUMA_Q0, "--task", "pose",
    ]);
    let c = &v["configs"][0];
    matrix(&c["J"], 6, 6);
    assert_eq!(numbers(&c["Jdot_qd"]).len(), 6);
    assert_eq!(numbers(&c["position"]).len(), 3);
}

#[test]
fn metrics_position_of_link4_at_zero_is_the_wrist_point() {
    let v = run_json(&["metrics", PUMA, "--tip", "link4", "--q", "0,0,0,0"]);
    let position = numbers(&v["configs"][0]["position"]);
    assert_all_close("wrist", &position, &puma_reference().case[0].wrist, 1e-6);
}

#[test]
fn metrics_puma_matches_every_published_reference_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let file = puma_reference();
    let tol = file.tolerance;
    let qs = |n: usize| {
        let list: Vec<Value> = file.case.iter().map(|r| json!({ "q": r.q[..n] })).collect();
        Value::Array(list).to_string()
    };
    let six = write_file(dir.path(), "six.json", &qs(6));
    let four = write_file(dir.path(), "four.json", &qs(4));

    // The third configuration has q3 = -1.2, below joint3's lower limit: a warning, not an error.
    let (code, out, err) = run(&["metrics", PUMA, "--tip", "link6", "--configs", &six]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("joint3") && err.contains("outside the limits"),
        "no limit warning: {err:?}"
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    let wrists = run_json(&["metrics", PUMA, "--tip", "link4", "--configs", &four]);
    for (k, r) in file.case.iter().enumerate() {
        let c = &v["configs"][k];
        let a = matrix(&c["A"], 6, 6);
        for (i, (row, want)) in a.iter().zip(&r.a).enumerate() {
            assert_all_close(&format!("A(q{k}) row {i}"), row, want, tol);
        }
        assert_all_close(&format!("g(q{k})"), &numbers(&c["g"]), &r.g, tol);
        let wrist = numbers(&wrists["configs"][k]["position"]);
        assert_all_close(&format!("wrist(q{k})"), &wrist, &r.wrist, tol);
    }
}

// ------------------------------------------------------------------------------------------
// 4. Numbers read back exactly (planar 2R, closed form)
// ------------------------------------------------------------------------------------------

/// The number tokens of a JSON text, in order (the contents of strings are skipped; the
/// output has no escaped quotes).
fn number_tokens(text: &str) -> Vec<&str> {
    let mut tokens = Vec::new();
    let mut in_string = false;
    let mut start = None;
    for (i, ch) in text.char_indices() {
        let part = !in_string && (ch.is_ascii_digit() || "+-.eE".contains(ch));
        let first = !in_string && (ch.is_ascii_digit() || ch == '-');
        match start {
            None if first => start = Some(i),
            Some(s) if !part => {
                tokens.push(&text[s..i]);
                start = None;
            }
            _ => {}
        }
        if ch == '"' {
            in_string = !in_string;
        }
    }
    tokens.extend(start.map(|s| &text[s..]));
    tokens
}

/// Every number of a JSON value, in the order serde_json prints them.
fn json_numbers(v: &Value, out: &mut Vec<serde_json::Number>) {
    match v {
        Value::Number(n) => out.push(n.clone()),
        Value::Array(items) => items.iter().for_each(|x| json_numbers(x, out)),
        Value::Object(map) => map.values().for_each(|x| json_numbers(x, out)),
        _ => {}
    }
}

/// The significant digits of a decimal number ("0.0120" and "1.2e-2" both give "12").
fn significant_digits(s: &str) -> String {
    let mantissa = s.split(['e', 'E']).next().unwrap();
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits
        .trim_start_matches('0')
        .trim_end_matches('0')
        .to_string()
}

#[test]
fn metrics_planar2r_mass_matrix_matches_the_closed_form_and_reads_back_exactly() {
    let (q, qd) = ([0.7, -1.3], [0.4, 2.0]);
    let out = run_ok(&[
        "metrics", PLANAR, "--tip", "tip", "--q", "0.7,-1.3", "--qd", "0.4,2",
    ]);
    let v: Value = serde_json::from_str(&out).unwrap();
    let c = &v["configs"][0];
    assert_eq!(numbers(&c["q"]), q);
    assert_eq!(numbers(&c["qd"]), qd);

    let (l1, l2, m1, m2) = (1.0_f64, 0.8_f64, 2.0, 1.5);
    let (c1, c2) = (l1 / 2.0, l2 / 2.0);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let cos2 = q[1].cos();
    let a11 = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * cos2);
    let a12 = i2 + m2 * (c2 * c2 + l1 * c2 * cos2);
    let a22 = i2 + m2 * c2 * c2;
    let a = matrix(&c["A"], 2, 2);
    assert_all_close("A row 0", &a[0], &[a11, a12], 1e-13);
    assert_all_close("A row 1", &a[1], &[a12, a22], 1e-13);

    // Every printed number is the shortest text that reads back to the same f64.
    let tokens = number_tokens(&out);
    let mut parsed = Vec::new();
    json_numbers(&v, &mut parsed);
    assert_eq!(tokens.len(), parsed.len(), "number tokens of {out}");
    for (token, n) in tokens.iter().zip(&parsed) {
        let Some(x) = n.as_f64().filter(|_| n.is_f64()) else {
            continue;
        };
        assert_eq!(serde_json::to_string(&x).unwrap(), *token, "re-serialized");
        assert_eq!(
            token.parse::<f64>().unwrap().to_bits(),
            x.to_bits(),
            "{token}"
        );
        let shortest = significant_digits(&format!("{x:e}"));
        assert_eq!(
            significant_digits(token),
            shortest,
            "{token} is not shortest"
        );
    }
    assert!(tokens.len() > 20, "too few numbers checked: {tokens:?}");
}

// ------------------------------------------------------------------------------------------
// 5. --configs FILE.json
// ------------------------------------------------------------------------------------------

#[test]
fn metrics_configs_file_gives_one_entry_per_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_file(
        dir.path(),
        "configs.json",
        r#"[{"q": [0.1, 0.2], "qd": [1.0, -0.5]}, {"q": [0.5, -0.3]}]"#,
    );
    let v = run_json(&["metrics", PLANAR, "--tip", "tip", "--configs", &file]);
    let configs = v["configs"].as_array().unwrap();
    assert_eq!(configs.len(), 2);
    assert_eq!(numbers(&configs[0]["q"]), [0.1, 0.2]);
    assert_eq!(numbers(&configs[0]["qd"]), [1.0, -0.5]);
    assert_eq!(numbers(&configs[1]["q"]), [0.5, -0.3]);
    assert_eq!(numbers(&configs[1]["qd"]), [0.0, 0.0]);

    // The same configuration given with --q gives the same entry.
    let single = run_json(&["metrics", PLANAR, "--tip", "tip", "--q", "0.5,-0.3"]);
    assert_eq!(single["configs"][0], configs[1]);
}

#[test]
fn metrics_malformed_configs_file_exits_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("wrong_length.json", r#"[{"q": [0.1, 0.2, 0.3]}]"#),
        (
            "wrong_qd_length.json",
            r#"[{"q": [0.1, 0.2], "qd": [1.0]}]"#,
        ),
        ("second_wrong.json", r#"[{"q": [0.1, 0.2]}, {"q": [0.1]}]"#),
        ("not_json.json", "this is not JSON"),
        ("empty_list.json", "[]"),
        ("empty_file.json", ""),
        ("string_in_q.json", r#"[{"q": [0.1, "a"]}]"#),
        ("not_a_list.json", r#"{"q": [0.1, 0.2]}"#),
        (
            "unknown_key.json",
            r#"[{"q": [0.1, 0.2], "qdd": [0.0, 0.0]}]"#,
        ),
    ];
    for (name, text) in cases {
        let file = write_file(dir.path(), name, text);
        assert_bad_input(
            &["metrics", PLANAR, "--tip", "tip", "--configs", &file],
            &[name],
        );
    }
    let missing = dir.path().join("missing.json");
    let missing = missing.to_str().unwrap();
    assert_bad_input(
        &["metrics", PLANAR, "--tip", "tip", "--configs", missing],
        &["missing.json"],
    );
}

// ------------------------------------------------------------------------------------------
// 6. Bad options
// ------------------------------------------------------------------------------------------

#[test]
fn bad_options_exit_2_without_panicking() {
    // (command line, split at spaces; substrings stderr must contain)
    let m = format!("metrics {PUMA} --tip link6");
    let cases: Vec<(String, &[&str])> = vec![
        (format!("{m} --q 1,abc"), &["abc"]),
        (format!("{m} --q 0,0,0"), &["--q", "6 joints"]),
        (format!("{m} --q 0,0,0,0,0,0,0"), &["--q", "6 joints"]),
        (format!("{m} --q {PUMA_Q0} --qd 0,0"), &["--qd"]),
        (format!("{m} --q 0,0,0,0,0,nan"), &["nan"]),
        (format!("{m} --qd {PUMA_Q0}"), &["--q"]),
        (m.clone(), &["--q", "--configs"]),
        (format!("{m} --q {PUMA_Q0} --point 1,2"), &["--point"]),
        (format!("{m} --q {PUMA_Q0} --task nosuch"), &["nosuch"]),
        (format!("{m} --q {PUMA_Q0} --lock joint4"), &["joint4"]),
        (format!("{m} --q {PUMA_Q0} --lock nosuch=0"), &["nosuch"]),
        (
            format!("{m} --q 0,0,0,0,0 --lock joint2=99"),
            &["joint2", "99"],
        ),
        (format!("{m} --q 0,0,0,0,0 --lock joint2=x"), &["joint2"]),
        (format!("metrics {PUMA} --tip nosuch --q 0"), &["nosuch"]),
        (format!("inspect {PUMA} --tip nosuch"), &["nosuch"]),
        (
            format!("inspect {PUMA} --tip link6 --lock nosuch=0"),
            &["nosuch"],
        ),
        ("inspect robots/none/none.urdf".into(), &["none.urdf"]),
        (
            "metrics robots/none/none.urdf --tip l --q 0".into(),
            &["none.urdf"],
        ),
        (
            format!("{m} --q {PUMA_Q0} --alpha -1,0,0"),
            &["--alpha", ">= 0"],
        ),
        (
            format!("{m} --q {PUMA_Q0} --qd 1e200,1e200,1e200,1e200,1e200,1e200"),
            &["configuration 0", "b not finite"],
        ),
        (
            format!("{m} --q {PUMA_Q0} --all --singular-ratio 0"),
            &["singular ratio", "1e-7"],
        ),
        (
            format!("inspect {PUMA} --tip link6 --lock joint2=0 --lock joint2=0.5"),
            &["joint2", "locked twice"],
        ),
        (format!("metrics {BRANCHED} --q 0,0,0"), &["--tip"]),
        (
            format!("inspect {BRANCHED} --lock nosuch=5"),
            &["--lock", "--tip"],
        ),
        (
            format!("inspect {PUMA} --actuators robots/none/a.toml"),
            &["a.toml"],
        ),
        ("frobnicate".into(), &["frobnicate"]),
    ];
    let problems: Vec<String> = cases
        .iter()
        .flat_map(|(line, needles)| {
            let args: Vec<&str> = line.split(' ').collect();
            bad_input_problems(&args, needles)
        })
        .collect();
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn lock_errors_name_the_urdf_not_input() {
    for lock in ["nosuch=0", "joint2=99"] {
        let (code, _, err) = run(&["inspect", PUMA, "--tip", "link6", "--lock", lock]);
        assert_eq!(code, 2);
        assert!(!err.contains("<input>"), "{err}");
        assert!(err.contains("puma560.urdf"), "{err}");
    }
}

// ------------------------------------------------------------------------------------------
// 7. Locked joints
// ------------------------------------------------------------------------------------------

#[test]
fn locking_the_puma_wrist_leaves_a_3_joint_chain_with_the_same_mass() {
    let locks = [
        "--lock", "joint4=0", "--lock", "joint5=0", "--lock", "joint6=0",
    ];
    let mut args = vec!["inspect", PUMA, "--tip", "link6", "--json"];
    args.extend(locks);
    let v = run_json(&args);
    let chain = &v["chain"];
    assert_eq!(names(&chain["joints"]), ["joint1", "joint2", "joint3"]);
    assert_eq!(
        chain["locked"],
        json!([
            {"joint": "joint4", "value": 0.0},
            {"joint": "joint5", "value": 0.0},
            {"joint": "joint6", "value": 0.0},
        ])
    );
    let mass = chain["total_mass"].as_f64().unwrap();
    assert_close("locked total_mass", mass, PUMA_TOTAL_MASS, 1e-12);

    // metrics on the locked chain: a 3×3 A equal to the top-left block of the full A at the
    // same configuration (the wrist held at 0 carries the same mass either way).
    let mut args = vec!["metrics", PUMA, "--tip", "link6", "--q", "0.3,-0.7,0.9"];
    args.extend(locks);
    let locked = run_json(&args);
    let q6 = "0.3,-0.7,0.9,0,0,0";
    let full = run_json(&["metrics", PUMA, "--tip", "link6", "--q", q6]);
    let a3 = matrix(&locked["configs"][0]["A"], 3, 3);
    let a6 = matrix(&full["configs"][0]["A"], 6, 6);
    for (i, (row, full_row)) in a3.iter().zip(&a6).enumerate() {
        assert_all_close(&format!("locked A row {i}"), row, &full_row[..3], 1e-12);
    }
}

// ------------------------------------------------------------------------------------------
// 8. Help
// ------------------------------------------------------------------------------------------

#[test]
fn help_exits_0_with_examples() {
    for args in [
        &["--help"][..],
        &["metrics", "--help"],
        &["inspect", "--help"],
    ] {
        let out = run_ok(args);
        assert!(out.contains("Example"), "artisan-design {args:?}:\n{out}");
    }
}

// ------------------------------------------------------------------------------------------
// 9. Determinism
// ------------------------------------------------------------------------------------------

#[test]
fn identical_runs_give_byte_identical_output() {
    let commands = [
        format!(
            "metrics {PUMA} --tip link6 --q 0.3,-0.7,0.9,0.2,-0.4,0.6 --qd 0.5,-1,0.25,2,-0.3,1.5 \
             --task pose --point 0.01,0.02,0.1"
        ),
        format!("inspect {BRANCHED} --tip finger_left --json"),
    ];
    for line in &commands {
        let args: Vec<&str> = line.split_whitespace().collect();
        let first = run_ok(&args);
        assert!(!first.is_empty());
        assert_eq!(first, run_ok(&args), "artisan-design {line}");
    }
}

// ------------------------------------------------------------------------------------------
// 10. The branched test arm
// ------------------------------------------------------------------------------------------

/// Link masses from the header comment of robots/test/branched.urdf (kg; 0 without <inertial>).
const BRANCHED_MASSES: [(&str, f64); 10] = [
    ("world", 0.0),
    ("base_link", 5.0),
    ("l1", 2.0),
    ("l2", 1.5),
    ("sensor_link", 0.3),
    ("l3", 1.0),
    ("palm", 0.4),
    ("finger_left", 0.1),
    ("finger_right", 0.1),
    ("tool0", 0.0),
];
const BRANCHED_LEAVES: [&str; 4] = ["sensor_link", "finger_left", "finger_right", "tool0"];

#[test]
fn inspect_branched_without_tip_lists_the_end_links() {
    let out = run_ok(&["inspect", BRANCHED]);
    let line = out
        .lines()
        .find(|l| l.starts_with("end links:"))
        .unwrap_or_else(|| panic!("no `end links:` line:\n{out}"));
    for leaf in BRANCHED_LEAVES {
        assert!(line.contains(leaf), "{leaf} missing from {line:?}");
    }

    let v = run_json(&["inspect", BRANCHED, "--json"]);
    let leaves: BTreeSet<&str> = names(&v["leaves"]).into_iter().collect();
    assert_eq!(leaves, BTreeSet::from(BRANCHED_LEAVES));
    assert_eq!(v["chain"], Value::Null);
}

#[test]
fn inspect_branched_with_a_finger_tip_counts_every_link_mass() {
    let comment_total: f64 = BRANCHED_MASSES.iter().map(|(_, m)| m).sum();
    assert_close("comment total", comment_total, 10.4, 1e-12);

    let v = run_json(&["inspect", BRANCHED, "--tip", "finger_left", "--json"]);
    for (name, mass) in BRANCHED_MASSES {
        let link = v["links"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["name"] == name)
            .unwrap_or_else(|| panic!("link {name} missing"));
        assert_close(name, link["mass"].as_f64().unwrap(), mass, 1e-12);
    }
    let chain = &v["chain"];
    assert_eq!(chain["tip"], "finger_left");
    assert_eq!(
        names(&chain["joints"]),
        ["joint1", "joint2", "joint3", "finger_left_joint"]
    );
    let total = chain["total_mass"].as_f64().unwrap();
    assert_close("chain total_mass", total, comment_total, 1e-12);
    assert_close(
        "total_mass",
        v["total_mass"].as_f64().unwrap(),
        comment_total,
        1e-12,
    );

    // The header: mass moved by joint1 = 5.4 kg, by joint2 = 3.4 kg, by joint3 = 1.6 kg.
    let tool = run_json(&["inspect", BRANCHED, "--tip", "tool0", "--json"]);
    assert_eq!(
        names(&tool["chain"]["joints"]),
        ["joint1", "joint2", "joint3"]
    );
    let bodies: Vec<f64> = tool["chain"]["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["mass"].as_f64().unwrap())
        .collect();
    let moved: Vec<f64> = (0..3).map(|k| bodies[k..].iter().sum()).collect();
    assert_all_close("mass moved by each joint", &moved, &[5.4, 3.4, 1.6], 1e-12);
}

// ---- analyze ----

const ARTISAN: &str = "robots/artisan4/artisan4.urdf";

#[test]
fn analyze_writes_json_identical_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let paths: Vec<String> = (1..=2)
        .map(|t| dir.path().join(format!("a{t}.json")).display().to_string())
        .collect();
    let mut tables = Vec::new();
    for (t, p) in paths.iter().enumerate() {
        let threads = (t + 1).to_string();
        let args = [
            "analyze",
            ARTISAN,
            "--tip",
            "wrist",
            "--samples",
            "2048",
            "--threads",
            &threads,
            "--json",
            p,
        ];
        let out = run_ok(&args);
        // The table minus its timing.
        tables.push(
            out.lines()
                .filter(|l| !l.ends_with(" s"))
                .collect::<Vec<_>>()
                .join("\n"),
        );
    }
    let (a, b) = (
        fs::read_to_string(&paths[0]).unwrap(),
        fs::read_to_string(&paths[1]).unwrap(),
    );
    assert_eq!(a, b, "the JSON result must not depend on the thread count");
    assert_eq!(tables[0], tables[1]);
    let v: Value = serde_json::from_str(&a).unwrap();
    assert_eq!(
        v["stats"]["dropped"][0]["index"],
        json!(0),
        "joint1 is vertical"
    );
    assert!(tables[0].contains("integrated out"));
    let names: Vec<&str> = v["stats"]["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for key in ["norm_Lambda", "kappa_Lambda", "a_min", "C1", "C"] {
        assert!(names.contains(&key), "{key} missing");
    }
    // Calibrated weights make the mean of every active cost term 1 (SPEC §4); with the same
    // samples the mean C1 of the final pass is exactly what the calibration balanced.
    let c1 = v["stats"]["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "C1")
        .unwrap();
    let w1 = v["cost_weights"]["w"][0].as_f64().unwrap();
    assert!((w1 * c1["mean"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    assert!(v["stats"]["mean_weight"].as_f64().unwrap() <= 1.0);
    // The typed result reads the file back whole.
    let typed: AnalyzeResult = serde_json::from_str(&a).unwrap();
    assert_eq!(serde_json::to_value(&typed).unwrap(), v);
    assert_eq!(typed.stats.metrics.len(), METRICS.len());
    assert_eq!(typed.units["a_min"], "m/s²");
}

#[test]
fn analyze_rejects_bad_options() {
    let mut problems = Vec::new();
    for (args, needle) in [
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--samples", "0"],
            "samples",
        ),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--point", "1,2"],
            "point",
        ),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--alpha", "1,2"],
            "alpha",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--speed-fraction",
                "2",
            ],
            "speed fraction",
        ),
        (vec!["analyze", ARTISAN, "--tip", "nowhere"], "nowhere"),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--method", "magic"],
            "magic",
        ),
        // Checked before the run, not after it.
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--map",
                "m.json",
                "--map-step",
                "0",
            ],
            "map-step",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--json",
                "/nonexistent/dir/a.json",
            ],
            "does not exist",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--replicates",
                "1000000000",
            ],
            "replicates",
        ),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--threads", "100000"],
            "threads",
        ),
        // Ranges that would exhaust memory (a 2 TB grid) or run without end.
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--map",
                "m.json",
                "--map-grid",
                "30000",
            ],
            "map-grid",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--map",
                "m.json",
                "--map-step",
                "1e-9",
            ],
            "map-step",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--samples",
                "10000000000",
            ],
            "points",
        ),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--length", "-1"],
            "length",
        ),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--min-radius", "NaN"],
            "min-radius",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--min-radius",
                "1e300",
            ],
            "min-radius",
        ),
    ] {
        for p in bad_input_problems(&args, &[needle]) {
            problems.push(format!("{args:?}: {p}"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn analyze_stops_cleanly_on_ctrl_c_with_a_partial_result() {
    let dir = tempfile::tempdir().unwrap();
    let json_path = dir.path().join("partial.json");
    let child = Command::new(env!("CARGO_BIN_EXE_artisan-design"))
        .args([
            "analyze",
            "robots/puma560/puma560.urdf",
            "--tip",
            "link6",
            "--task",
            "pose",
        ])
        .args([
            "--samples",
            "4000000",
            "--replicates",
            "1",
            "--threads",
            "1",
            "--alpha",
            "1,1,1",
        ])
        .arg("--json")
        .arg(&json_path)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "stderr: {err}");
    assert!(err.contains("partial"), "{err}");
    let v: Value = serde_json::from_str(&fs::read_to_string(&json_path).unwrap()).unwrap();
    assert_eq!(v["stats"]["partial"], json!(true));
    let done = v["stats"]["n_samples"].as_u64().unwrap();
    assert!(done > 0 && done < 4_000_000, "{done}");
}

/// Output that cannot be written is an error, not a panic: a full disk (/dev/full) exits 3
/// with a message; a reader that goes away (`| head`) ends the run quietly with exit 0.
#[test]
fn unwritable_output_is_an_error_and_a_closed_pipe_is_not() {
    use std::process::Stdio;
    let bin = env!("CARGO_BIN_EXE_artisan-design");
    let args = ["inspect", PUMA, "--tip", "link6"];
    if let Ok(full) = fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = Command::new(bin)
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(full)
            .output()
            .expect("cannot start artisan-design");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(3), "stderr: {err}");
        assert!(err.contains("cannot write to standard output") && !err.contains("panicked"));
    }
    let mut child = Command::new(bin)
        .args([
            "metrics",
            PUMA,
            "--tip",
            "link6",
            "--task",
            "pose",
            "--configs",
        ])
        .arg(write_file(
            &std::env::temp_dir(),
            "artisan-pipe-configs.json",
            &serde_json::to_string(&vec![json!({"q": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}); 3000])
                .unwrap(),
        ))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start artisan-design");
    drop(child.stdout.take()); // the reader goes away before anything is read
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The acceleration metrics need torques and speeds: a URDF whose `<limit effort>` is 0 (or
/// missing) with no actuator file is refused by `analyze` and `metrics --all`, naming the
/// joint (it used to run, with a_min < 0 and κ(E0) = ∞ everywhere); a task with more
/// dimensions than the chain has joints is refused by `analyze` up front.
#[test]
fn missing_torques_and_a_too_large_task_are_bad_input() {
    // The ARTISAN-like arm without its actuator file, joint3's <limit effort> set to 0.
    let text = fs::read_to_string("robots/artisan4/artisan4.urdf").unwrap();
    let line = r#"<limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="89.4" velocity="2.40"/>"#;
    assert!(text.contains(line), "the test's URDF line is gone");
    let dir = std::env::temp_dir().join("artisan-zero-effort");
    fs::create_dir_all(&dir).unwrap();
    let urdf = write_file(
        &dir,
        "zero_effort.urdf",
        &text.replace(line, &line.replace("89.4", "0")),
    );
    let common = ["--tip", "wrist"];
    let mut analyze = vec!["analyze", urdf.as_str(), "--samples", "64"];
    analyze.extend(common);
    assert_bad_input(&analyze, &["joint3", "peak torque"]);
    let mut metrics = vec!["metrics", urdf.as_str(), "--q", "0.1,0.2,0.3,0.4", "--all"];
    metrics.extend(common);
    assert_bad_input(&metrics, &["joint3", "peak torque"]);
    // Without the acceleration metrics the same file is fine.
    let mut dynamics = vec!["metrics", urdf.as_str(), "--q", "0.1,0.2,0.3,0.4"];
    dynamics.extend(common);
    run_ok(&dynamics);
    assert_bad_input(&["analyze", PLANAR], &["3 dimensions", "2 joints"]);
}

/// An actuator file without an entry for a chain joint is used, with a warning naming the joint
/// (it silently fell back to the URDF's <limit> and no rotor inertia).
#[test]
fn an_actuator_file_missing_a_joint_is_warned_about() {
    let text = fs::read_to_string("robots/artisan4/actuators.toml").unwrap();
    let cut = text
        .find("[joint4]")
        .expect("the file has a [joint4] table");
    let dir = std::env::temp_dir().join("artisan-missing-actuator");
    fs::create_dir_all(&dir).unwrap();
    let file = write_file(&dir, "actuators.toml", &text[..cut]);
    let (code, _, err) = run(&["inspect", ARTISAN, "--tip", "wrist", "--actuators", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning") && err.contains("joint4"), "{err}");
    let (_, _, err) = run(&["inspect", ARTISAN, "--tip", "wrist"]);
    assert!(!err.contains("warning"), "{err}");
}

/// A joint whose lower and upper limits are equal cannot move: `analyze` holds it there and
/// says so (it failed with "dimension 2: lower bound 0.5 is not below upper bound 0.5").
#[test]
fn a_joint_with_equal_limits_is_held_still() {
    let text = fs::read_to_string(ARTISAN).unwrap();
    let line = r#"<limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="40" velocity="3.25"/>"#;
    assert!(text.contains(line), "the test's URDF line is gone");
    let dir = std::env::temp_dir().join("artisan-equal-limits");
    fs::create_dir_all(&dir).unwrap();
    fs::copy("robots/artisan4/actuators.toml", dir.join("actuators.toml")).unwrap();
    let pinned = line
        .replace("-2.6179938779914944", "0.5")
        .replace("upper=\"2.6179938779914944\"", "upper=\"0.5\"");
    let urdf = write_file(&dir, "equal.urdf", &text.replace(line, &pinned));
    let out = run_ok(&["analyze", &urdf, "--tip", "wrist", "--samples", "256"]);
    assert!(
        out.contains("joint4 has equal lower and upper limits") && out.contains("held at 0.5"),
        "{out}"
    );
}

// ------------------------------------------------------------------------------------------
// Robustness: long chains, hostile files, option ranges (issue 11)
// ------------------------------------------------------------------------------------------

/// A serial chain of `n` revolute joints (axes z, y, x in turn), 0.1 m, 1 kg links.
fn chain_urdf(n: usize) -> String {
    let mut s = String::from("<robot name=\"chain\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        let axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3];
        s += &format!(
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 0.1\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-2\" upper=\"2\" effort=\"100000\" velocity=\"1\"/></joint>\n\
             <link name=\"l{i}\"><inertial><origin xyz=\"0.05 0 0.05\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>\
             </inertial></link>\n",
            i - 1
        );
    }
    s + "</robot>\n"
}

/// Chains past the exact sign-vector limit (16 joints) get finite, conservative velocity
/// bounds with a warning (no 2ⁿ⁻¹-entry allocation, no wrapped shift); 300 joints are refused.
#[test]
fn long_chains_get_conservative_velocity_bounds_not_an_abort() {
    let dir = tempfile::tempdir().unwrap();
    for n in [30usize, 70] {
        let urdf = write_file(dir.path(), &format!("chain{n}.urdf"), &chain_urdf(n));
        let tip = format!("l{n}");
        let q = vec!["0.3"; n].join(",");
        let args = ["metrics", &urdf, "--tip", &tip, "--q", &q, "--all"];
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{n} joints: {err}");
        assert!(err.contains("conservative bounds"), "{n} joints: {err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let c = &v["configs"][0];
        let nv = numbers(&c["Nv"]);
        let n0 = numbers(&c["N0"]);
        assert_eq!(nv.len(), n);
        for (a, b) in nv.iter().zip(&n0) {
            assert!(*a >= 0.0 && a <= b, "{n} joints: Nv {a} above N0 {b}");
        }
        for key in ["a_min", "a_min_v", "kappa_Ev"] {
            assert!(c[key].is_number(), "{n} joints: {key} = {}", c[key]);
        }
        let (code, _, err) = run(&[
            "analyze",
            &urdf,
            "--tip",
            &tip,
            "--samples",
            "16",
            "--replicates",
            "1",
        ]);
        assert_eq!(code, 0, "{n} joints: {err}");
    }
    let urdf = write_file(dir.path(), "chain300.urdf", &chain_urdf(300));
    let q = vec!["0"; 300].join(",");
    assert_bad_input(
        &["metrics", &urdf, "--tip", "l300", "--q", &q, "--all"],
        &["300 active joints", "at most 256"],
    );
}

/// Runs the binary with a deadline; panics (after killing it) if it is still running then.
fn run_within(args: &[&str], secs: u64) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_artisan-design"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("cannot start artisan-design");
    let start = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return (status.code().unwrap_or(-1), err);
        }
        if start.elapsed().as_secs() >= secs {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("artisan-design {args:?} still running after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Deep nesting, endless devices, FIFOs and huge files are refused quickly with exit 2 (no
/// stack overflow, no endless read, no blocking open).
#[test]
fn hostile_input_files_are_refused_quickly() {
    let dir = tempfile::tempdir().unwrap();
    let deep = format!(
        "<robot name=\"r\"><link name=\"a\">{}{}</link></robot>",
        "<x>".repeat(20_000),
        "</x>".repeat(20_000)
    );
    let deep = write_file(dir.path(), "deep.urdf", &deep);
    let huge = dir.path().join("huge.json");
    fs::File::create(&huge)
        .unwrap()
        .set_len(65 << 20 | 1)
        .unwrap();
    let huge = huge.to_str().unwrap();
    let fifo = dir.path().join("fifo");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let fifo = fifo.to_str().unwrap();
    let mut cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["inspect", &deep], "nest more than 256"),
        (vec!["inspect", "/dev/zero"], "not a regular file"),
        (
            vec!["inspect", PLANAR, "--actuators", "/dev/zero"],
            "not a regular file",
        ),
        (vec!["metrics", PLANAR, "--configs", huge], "more than"),
        (vec!["inspect", huge], "more than"),
    ];
    if made {
        cases.push((vec!["inspect", fifo], "not a regular file"));
        cases.push((
            vec!["inspect", PLANAR, "--actuators", fifo],
            "not a regular file",
        ));
        cases.push((
            vec!["metrics", PLANAR, "--configs", fifo],
            "not a regular file",
        ));
    }
    for (args, needle) in cases {
        let (code, err) = run_within(&args, 10);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    // A deeply nested actuator file is a syntax error, and its line is not echoed whole.
    let toml = write_file(
        dir.path(),
        "deep.toml",
        &format!("a = {}{}", "[".repeat(20_000), "]".repeat(20_000)),
    );
    let (code, err) = run_within(&["inspect", PLANAR, "--actuators", &toml], 10);
    assert!(code == 2 && err.len() < 1000, "{code}: {err}");
}

/// Option values so large that they would overflow into a false "kinematic singularity" or
/// an unexplained null are bad input.
#[test]
fn metric_options_beyond_any_robot_are_bad_input() {
    let q = [
        "metrics",
        ARTISAN,
        "--tip",
        "wrist",
        "--q",
        "0.1,0.2,0.3,0.4",
        "--all",
    ];
    for (extra, needle) in [
        (["--point", "1e300,0,0"], "within 1e6"),
        (["--length", "1e300"], "length"),
        (["--alpha", "1e308,1,1"], "1e100"),
        (["--weights", "1,1,1e308"], "1e100"),
    ] {
        let mut args = q.to_vec();
        args.extend(extra);
        assert_bad_input(&args, &[needle]);
    }
}

// ------------------------------------------------------------------------------------------
// Real-world URDF patterns (tests/fixtures/real)
// ------------------------------------------------------------------------------------------

const REAL: &str = "tests/fixtures/real";

/// A finger link 3 % past the triangle inequality is used, with a warning naming the link and
/// the size; --strict refuses it.
#[test]
fn a_slight_triangle_excess_is_a_warning() {
    let urdf = format!("{REAL}/gripper_triangle.urdf");
    let (code, out, err) = run(&["inspect", &urdf]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning") && err.contains("finger") && err.contains("3.0 %"),
        "{err}"
    );
    assert!(out.contains("2 active joints"), "{out}");
    assert_bad_input(&["inspect", &urdf, "--strict"], &["finger", "triangle"]);
    // The 96 % excess of the bad fixture stays an error.
    assert_bad_input(
        &[
            "inspect",
            "tests/fixtures/bad/inertia_triangle.urdf",
            "--tip",
            "flat_link",
        ],
        &["flat_link"],
    );
}

/// Placeholder inertias on links fixed to the world are ignored with a note in `inspect`;
/// an actuator for a fixed joint is a warning; --strict refuses both.
#[test]
fn placeholder_inertias_fixed_to_the_world_are_ignored_with_a_note() {
    let urdf = format!("{REAL}/base_placeholders.urdf");
    let (code, out, err) = run(&["inspect", &urdf, "--tip", "upper"]);
    assert_eq!(code, 0, "{err}");
    for link in ["base_link", "antenna"] {
        assert!(
            out.lines()
                .any(|l| l.contains(link) && l.contains("ignored: the link is fixed to the world")),
            "{out}"
        );
    }
    assert!(!err.contains("warning"), "{err}");
    let v = run_json(&["inspect", &urdf, "--tip", "upper", "--json"]);
    assert_eq!(v["notes"].as_array().unwrap().len(), 2, "{v}");
    let metrics = run_json(&["metrics", &urdf, "--tip", "upper", "--q", "0.5"]);
    assert_eq!(numbers(&metrics["configs"][0]["q"]), [0.5]);
    assert_bad_input(
        &["inspect", &urdf, "--tip", "upper", "--strict"],
        &["base_link"],
    );
    let act = format!("{REAL}/fixed_joint_actuators.toml");
    let (code, _, err) = run(&["inspect", &urdf, "--tip", "upper", "--actuators", &act]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning") && err.contains("antenna_mount"),
        "{err}"
    );
    // With sound inertias, --strict still refuses the actuator of the fixed joint.
    let dir = tempfile::tempdir().unwrap();
    let text = fs::read_to_string(&urdf)
        .unwrap()
        .replace("ixy=\"1e-6\" ixz=\"1e-6\"", "ixy=\"0\" ixz=\"0\"")
        .replace("iyz=\"1e-6\"", "iyz=\"0\"")
        .replace("izz=\"-3.5e-8\"", "izz=\"1e-5\"");
    let sound = write_file(dir.path(), "sound.urdf", &text);
    assert_bad_input(
        &[
            "inspect",
            &sound,
            "--tip",
            "upper",
            "--actuators",
            &act,
            "--strict",
        ],
        &["antenna_mount", "fixed joint"],
    );
}

/// `<texture/>` without a filename loads (urdfdom treats it as optional); an all-zero `<limit>`
/// is a joint that cannot move, not a missing `<limit>`.
#[test]
fn an_empty_texture_and_an_all_zero_limit_load() {
    let urdf = format!("{REAL}/texture_zero_limit.urdf");
    let v = run_json(&["inspect", &urdf, "--json"]);
    let stuck = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["name"] == "stuck")
        .unwrap();
    assert_eq!(
        (stuck["lower"].as_f64(), stuck["upper"].as_f64()),
        (Some(0.0), Some(0.0))
    );
    assert_bad_input(
        &[
            "inspect",
            "tests/fixtures/bad/revolute_no_limit.urdf",
            "--tip",
            "forearm_link",
        ],
        &["limit"],
    );
}

/// A floating joint world → base is above the chain: the base is taken as fixed, with a note;
/// --strict refuses it.
#[test]
fn a_floating_joint_above_the_chain_places_the_base() {
    let urdf = format!("{REAL}/floating_base.urdf");
    let (code, out, err) = run(&["inspect", &urdf, "--tip", "fore"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("world_to_base") && out.contains("above the chain"),
        "{out}"
    );
    let m = run_json(&["metrics", &urdf, "--tip", "fore", "--q", "0.1,0.2"]);
    assert_eq!(matrix(&m["configs"][0]["A"], 2, 2).len(), 2);
    assert_bad_input(
        &["inspect", &urdf, "--tip", "fore", "--strict"],
        &["world_to_base", "floating"],
    );
}

/// A robot of one link is listed, with no chain.
#[test]
fn inspect_of_a_one_link_robot() {
    let urdf = format!("{REAL}/one_link.urdf");
    let out = run_ok(&["inspect", &urdf]);
    assert!(out.contains("1 links") || out.contains("1 link"), "{out}");
    assert!(out.contains("no chain"), "{out}");
    let v = run_json(&["inspect", &urdf, "--json"]);
    assert!(v["chain"].is_null(), "{v}");
}

// ------------------------------------------------------------------------------------------
// Numbers at the edges
// ------------------------------------------------------------------------------------------

/// Values near 1e300 are "value too large", not an overflow read as "moves no mass"; a real
/// 1 g link with 1e-10 kg·m² of inertia is not massless beside a 1 kg one.
#[test]
fn huge_values_are_too_large_and_tiny_real_links_are_not_massless() {
    let dir = tempfile::tempdir().unwrap();
    let good = fs::read_to_string("tests/fixtures/good_arm.urdf").unwrap();
    let mut problems = Vec::new();
    for (from, to) in [
        ("<mass value=\"1.0\"/>", "<mass value=\"1e300\"/>"),
        ("ixx=\"0.002\"", "ixx=\"1e300\""),
        ("<origin xyz=\"0.4 0 0\"", "<origin xyz=\"1e300 0 0\""),
        ("upper=\"2.0\"", "upper=\"1e300\""),
        ("effort=\"50\"", "effort=\"1e300\""),
    ] {
        assert!(good.contains(from), "good_arm.urdf lacks {from}");
        let urdf = write_file(dir.path(), "big.urdf", &good.replacen(from, to, 1));
        problems.extend(bad_input_problems(&["inspect", &urdf], &["too large"]));
    }
    let act = write_file(
        dir.path(),
        "act.toml",
        "[shoulder_joint]\ngear_ratio = 1.0\nrotor_inertia = 0.0\npeak_torque = 1e300\nmax_speed = 1.0\n",
    );
    problems.extend(bad_input_problems(
        &[
            "inspect",
            "tests/fixtures/good_arm.urdf",
            "--actuators",
            &act,
        ],
        &["peak_torque", "too large"],
    ));
    assert!(problems.is_empty(), "{}", problems.join("\n"));

    // A 1 g finger on a seventh PUMA joint, 1e-10 kg·m² about its axis (A_77 = 1e-10 beside
    // A_11 ≈ 3 kg·m²: a test relative to the largest diagonal would call it massless).
    let puma = fs::read_to_string(PUMA).unwrap();
    let end = puma
        .rfind("</robot>")
        .expect("the PUMA URDF ends with </robot>");
    let finger = "<joint name=\"finger_joint\" type=\"revolute\"><parent link=\"link6\"/>\
         <child link=\"finger\"/><axis xyz=\"0 0 1\"/>\
         <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\
         <link name=\"finger\"><inertial><mass value=\"0.001\"/>\
         <inertia ixx=\"1e-10\" ixy=\"0\" ixz=\"0\" iyy=\"1e-10\" iyz=\"0\" izz=\"1e-10\"/>\
         </inertial></link>\n";
    let text = format!("{}{finger}{}", &puma[..end], &puma[end..]);
    let urdf = write_file(dir.path(), "finger.urdf", &text);
    let out = run_ok(&["inspect", &urdf, "--tip", "finger", "--no-actuators"]);
    assert!(out.contains("7 active joints"), "{out}");
}

// ------------------------------------------------------------------------------------------
// Output files
// ------------------------------------------------------------------------------------------

/// A file-size limit makes the JSON write fail with exit 3, and the destination keeps its old
/// content (written to a temporary file and renamed, never half-written); an unwritable
/// destination is found before the run.
#[test]
fn output_files_are_written_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("a.json");
    fs::write(&json, "old\n").unwrap();
    let bin = env!("CARGO_BIN_EXE_artisan-design");
    let script = format!(
        "ulimit -f 1 && exec {bin} analyze {ARTISAN} --tip wrist --samples 64 --json {}",
        json.display()
    );
    let out = Command::new("sh")
        .args(["-c", &script])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.contains("cannot write") && err.contains("a.json"),
        "{err}"
    );
    assert_eq!(fs::read_to_string(&json).unwrap(), "old\n");
    let left: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "a temporary file was left behind");
    // Written whole without the limit.
    run_ok(&[
        "analyze",
        ARTISAN,
        "--tip",
        "wrist",
        "--samples",
        "64",
        "--json",
        json.to_str().unwrap(),
    ]);
    serde_json::from_str::<Value>(&fs::read_to_string(&json).unwrap()).unwrap();
    // A directory, or a path under a regular file, is refused before the run.
    let d = dir.path().to_str().unwrap();
    assert_bad_input(
        &["analyze", ARTISAN, "--tip", "wrist", "--json", d],
        &["is a directory"],
    );
    let under = format!("{}/x.json", json.display());
    assert_bad_input(
        &["analyze", ARTISAN, "--tip", "wrist", "--json", &under],
        &["does not exist"],
    );
}

// ------------------------------------------------------------------------------------------
// Ctrl-C
// ------------------------------------------------------------------------------------------

/// Starts the binary, sends SIGINT after `after_ms`, and returns (exit code, stdout, stderr,
/// seconds from the signal to the exit).
fn interrupt(args: &[&str], after_ms: u64) -> (i32, String, String, f64) {
    let child = Command::new(env!("CARGO_BIN_EXE_artisan-design"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(after_ms));
    let sent = std::time::Instant::now();
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        sent.elapsed().as_secs_f64(),
    )
}

/// `metrics --configs` with many configurations, the calibration pass of `analyze` and
/// `analyze --map` stop within a second of Ctrl-C with exit 130 and report what they have.
#[test]
fn ctrl_c_stops_every_long_command_with_partial_results() {
    let dir = tempfile::tempdir().unwrap();
    let configs = write_file(
        dir.path(),
        "many.json",
        &serde_json::to_string(&vec![json!({"q": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}); 400_000])
            .unwrap(),
    );
    let (code, out, err, took) = interrupt(
        &[
            "metrics",
            PUMA,
            "--tip",
            "link6",
            "--task",
            "pose",
            "--configs",
            &configs,
        ],
        1500,
    );
    assert_eq!(code, 130, "{err}");
    assert!(took < 1.0, "took {took} s");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["partial"], json!(true));
    let n = v["configs"].as_array().unwrap().len();
    assert!(n > 0 && n < 400_000, "{n}");

    // The calibration pass (no --alpha/--weights): the partial table is printed.
    let (code, out, err, took) = interrupt(
        &[
            "analyze",
            PUMA,
            "--tip",
            "link6",
            "--task",
            "pose",
            "--samples",
            "4000000",
            "--replicates",
            "1",
            "--threads",
            "1",
        ],
        1500,
    );
    assert_eq!(code, 130, "{err}");
    assert!(took < 1.0, "took {took} s");
    assert!(
        err.contains("calibration") && out.contains("norm_Lambda"),
        "{out}\n{err}"
    );

    // The task-space map of the redundant ARTISAN arm.
    let map = dir.path().join("map.json");
    let (code, _, err, took) = interrupt(
        &[
            "analyze",
            ARTISAN,
            "--tip",
            "wrist",
            "--samples",
            "64",
            "--alpha",
            "1,1,1",
            "--map",
            map.to_str().unwrap(),
            "--map-grid",
            "201",
        ],
        2500,
    );
    assert_eq!(code, 130, "{err}");
    assert!(took < 1.0, "took {took} s");
    assert!(err.contains("map") && !map.exists(), "{err}");
}

/// 20 000 configurations outside the limits give a few warnings and a count, with numbers of
/// sensible precision, not a line per value; one active joint is "1 active joint".
#[test]
fn warnings_are_few_and_readable() {
    let dir = tempfile::tempdir().unwrap();
    let configs = write_file(
        dir.path(),
        "outside.json",
        &serde_json::to_string(&vec![
            json!({"q": [0.1, 3.100000000000001, 4.123456789, 0.2]});
            20_000
        ])
        .unwrap(),
    );
    let (code, _, err) = run(&["metrics", ARTISAN, "--tip", "wrist", "--configs", &configs]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.lines().count() <= 8,
        "{} lines: {}",
        err.lines().count(),
        &err[..500.min(err.len())]
    );
    assert!(
        err.contains("more joint values outside their limits"),
        "{err}"
    );
    assert!(err.contains("= 3.1 ") && err.contains("4.12346"), "{err}");
    let one = run_ok(&["inspect", PLANAR, "--tip", "tip", "--lock", "joint2=0"]);
    assert!(one.contains("1 active joint:"), "{one}");
}

/// One joint's peak torque 1e8 times its design value: σ_min(E0) stays finite and E0 is not
/// flagged rank-deficient (the small singular values are resolved, not floored).
#[test]
fn a_huge_torque_ratio_keeps_sigma_min_of_e0() {
    let text = fs::read_to_string("robots/artisan4/actuators.toml").unwrap();
    assert!(
        text.contains("peak_torque = 97.6 "),
        "the test's actuator line is gone"
    );
    let dir = tempfile::tempdir().unwrap();
    let act = write_file(
        dir.path(),
        "act.toml",
        &text.replacen("peak_torque = 97.6 ", "peak_torque = 97.6e8 ", 1),
    );
    let args = [
        "metrics",
        ARTISAN,
        "--tip",
        "wrist",
        "--q",
        "0.3,-0.7,0.9,0.5",
        "--all",
        "--actuators",
    ];
    let mut a = args.to_vec();
    a.push(&act);
    let v = run_json(&a);
    let c = &v["configs"][0];
    assert!(
        c["sigma_min_E0"].as_f64().unwrap() > 1.0,
        "{}",
        c["sigma_min_E0"]
    );
    assert_eq!(c["flags"]["e0_rank_deficient"], json!(false));
    assert!(c["kappa_E0"].is_number());
    // The typed result reads the output back whole.
    let typed: MetricsOutput = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(serde_json::to_value(&typed).unwrap(), v);
    let o = typed.configs[0].opspace.as_ref().unwrap();
    assert!(o.metrics.get(MetricId::SigmaMinE0).unwrap() > 1.0);
    assert!(!o.flags.e0_rank_deficient && !typed.partial);
    // Without --all there are no operational-space keys.
    let plain: MetricsOutput = serde_json::from_value(run_json(&args[..args.len() - 2])).unwrap();
    assert!(plain.configs[0].opspace.is_none());
}

/// Ctrl-C while a large file loads exits at once with 130.
#[test]
fn ctrl_c_during_a_slow_load_exits_130_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write_file(dir.path(), "big.urdf", &chain_urdf(120_000));
    let (code, _, err, took) = interrupt(&["inspect", &urdf], 150);
    assert_eq!(code, 130, "{err}");
    assert!(took < 1.0, "took {took} s");
}

/// A later configuration that is bad input ends the streamed output as valid JSON marked
/// partial, with exit 2 naming it.
#[test]
fn a_bad_later_configuration_ends_the_output_as_partial() {
    let dir = tempfile::tempdir().unwrap();
    let configs = write_file(
        dir.path(),
        "c.json",
        r#"[{"q": [0.1, 0.2, 0.3, 0.4]}, {"q": [0.1, 0.2, 0.3, 0.4], "qd": [1e200, 1e200, 1e200, 1e200]}]"#,
    );
    let (code, out, err) = run(&["metrics", ARTISAN, "--tip", "wrist", "--configs", &configs]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("configuration 1"), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["partial"], json!(true));
    assert_eq!(v["configs"].as_array().unwrap().len(), 1);
}

// ---- analyze --report ----

/// The report of a small ARTISAN run (512 samples, 5×5 figure grid) into a fresh directory.
fn artisan_report(dir: &Path, extra: &[&str]) {
    let d = dir.display().to_string();
    let mut args = vec![
        "analyze",
        ARTISAN,
        "--tip",
        "wrist",
        "--samples",
        "512",
        "--replicates",
        "2",
        "--report-grid",
        "5",
        "--report",
        &d,
    ];
    args.extend_from_slice(extra);
    run_ok(&args);
}

/// Counts in an SVG: polylines of `stroke` with `n_points` points (any when 0), and circles
/// of `stroke`.
fn svg_counts(svg: &str, stroke: &str, n_points: usize) -> (usize, usize) {
    let doc = roxmltree::Document::parse(svg).expect("SVG is not well-formed XML");
    let mut lines = 0;
    let mut circles = 0;
    for n in doc.descendants() {
        if n.attribute("stroke") != Some(stroke) {
            continue;
        }
        match n.tag_name().name() {
            "polyline" => {
                let k = n
                    .attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .count();
                if n_points == 0 || k == n_points {
                    lines += 1;
                }
            }
            "circle" => circles += 1,
            _ => {}
        }
    }
    (lines, circles)
}

/// The number right before `word` in `text` (e.g. "12 circles").
fn number_before(text: &str, word: &str) -> usize {
    let i = text
        .find(word)
        .unwrap_or_else(|| panic!("no {word:?} in {text}"));
    text[..i]
        .split_whitespace()
        .last()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn analyze_report_writes_figures_that_match_their_captions() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("artisan");
    let json_a = tmp.path().join("a.json");
    let json_b = tmp.path().join("b.json");
    artisan_report(&dir, &["--json", json_a.to_str().unwrap()]);
    for f in [
        "report.html",
        "report.md",
        "inertia.svg",
        "acceleration.svg",
        "conditioning.svg",
        "distributions.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let html = fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(!html.to_lowercase().contains("<script"));
    for part in html.split("src=\"").skip(1) {
        let f = &part[..part.find('"').unwrap()];
        assert!(dir.join(f).is_file(), "report.html references {f}, missing");
    }
    assert!(
        html.contains("artisan-design analyze"),
        "the command is in the report"
    );
    let md = fs::read_to_string(dir.join("report.md")).unwrap();
    // Figure 1's caption gives the number of ellipses drawn; the SVG holds that many.
    let inertia = fs::read_to_string(dir.join("inertia.svg")).unwrap();
    let caption = md.split("### Figure 1.").nth(1).unwrap();
    let n_max = number_before(caption, "+ ");
    let (drawn_max, _) = svg_counts(&inertia, "#1F5FB4", 73);
    let (drawn_min, _) = svg_counts(&inertia, "#E67E0E", 73);
    assert_eq!(drawn_max, n_max);
    assert!(drawn_max > 0 && drawn_min > 0);
    // Three postures of the 4-joint arm: joints and the wrist point, 4 segments each.
    let (sticks, _) = svg_counts(&inertia, "#3C3C3C", 5);
    assert_eq!(sticks, 3);
    let accel = fs::read_to_string(dir.join("acceleration.svg")).unwrap();
    let caption = md.split("### Figure 2.").nth(1).unwrap();
    let (_, circles) = svg_counts(&accel, "#2C8C3C", 0);
    assert_eq!(circles, number_before(caption, "circles"));
    assert!(circles > 0);
    for f in ["conditioning.svg", "distributions.svg"] {
        roxmltree::Document::parse(&fs::read_to_string(dir.join(f)).unwrap())
            .unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    // σ_min(E0) circles instead of a_min on request: never larger (a lower bound).
    let sigma = tmp.path().join("sigma");
    artisan_report(&sigma, &["--report-circles", "sigma-min-e0"]);
    let md = fs::read_to_string(sigma.join("report.md")).unwrap();
    assert!(md.contains("isotropic acceleration bound σ_min(E0)"));
    // --report leaves the JSON as it is without it.
    let b = json_b.display().to_string();
    run_ok(&[
        "analyze",
        ARTISAN,
        "--tip",
        "wrist",
        "--samples",
        "512",
        "--replicates",
        "2",
        "--json",
        &b,
    ]);
    assert_eq!(
        fs::read_to_string(&json_a).unwrap(),
        fs::read_to_string(&json_b).unwrap()
    );
}

#[test]
fn analyze_report_rejects_bad_options() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("file");
    fs::write(&file, "x").unwrap();
    let f = file.display().to_string();
    let nested = tmp.path().join("no/such/dir").display().to_string();
    for (args, needle) in [
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--report", &f],
            "not a directory",
        ),
        (
            vec!["analyze", ARTISAN, "--tip", "wrist", "--report", &nested],
            "does not exist",
        ),
        (
            vec![
                "analyze", PUMA, "--tip", "link6", "--task", "pose", "--report", "out",
            ],
            "--report needs --task position",
        ),
        (
            vec![
                "analyze",
                ARTISAN,
                "--tip",
                "wrist",
                "--report",
                "out",
                "--report-grid",
                "1",
            ],
            "--report-grid",
        ),
    ] {
        let problems = bad_input_problems(&args, &[needle]);
        assert!(problems.is_empty(), "{args:?}: {problems:?}");
    }
}

/// Decoded RGB(A) image: width, height, channels, bytes.
fn read_png(path: &Path) -> (usize, usize, usize, Vec<u8>) {
    let file = std::io::BufReader::new(fs::File::open(path).unwrap());
    let decoder = png::Decoder::new_with_limits(file, png::Limits { bytes: 1 << 30 });
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        c => panic!("unexpected PNG colour type {c:?}"),
    };
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    buf.truncate(info.buffer_size());
    (info.width as usize, info.height as usize, channels, buf)
}

/// The browser found on PATH, if any.
fn chromium() -> Option<String> {
    ["chromium", "chromium-browser"].into_iter().find_map(|b| {
        Command::new(b)
            .arg("--version")
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|_| b.to_string())
    })
}

/// Renders report.html headless at 1280 px and checks that the page is not blank and that
/// every figure's frame (the 1 px #DDDDDD border of its image) holds a picture, not a
/// uniform area. Without a browser the test is skipped with a message, or fails when
/// ARTISAN_REQUIRE_BROWSER is set (as .ci/run does when it could install one).
#[test]
fn analyze_report_renders_in_a_browser() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("ARTISAN_REQUIRE_BROWSER").is_none(),
            "ARTISAN_REQUIRE_BROWSER is set but no chromium is on PATH"
        );
        eprintln!("SKIPPED analyze_report_renders_in_a_browser: no chromium on PATH");
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("artisan");
    artisan_report(&dir, &[]);
    let shot = tmp.path().join("page.png");
    let profile = tmp.path().join("profile");
    let out = Command::new("timeout")
        .arg("180")
        .arg(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1280,7000")
        .arg(format!("file://{}", dir.join("report.html").display()))
        .output()
        .expect("cannot run the browser");
    assert!(
        out.status.success() && shot.is_file(),
        "{browser} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (w, h, ch, px) = read_png(&shot);
    assert_eq!(w, 1280);
    let at = |x: usize, y: usize| {
        let k = (y * w + x) * ch;
        [px[k], px[k + 1], px[k + 2]]
    };
    let white = (0..h)
        .step_by(4)
        .flat_map(|y| (0..w).step_by(4).map(move |x| (x, y)))
        .filter(|&(x, y)| at(x, y) == [255, 255, 255])
        .count();
    let total = h.div_ceil(4) * w.div_ceil(4);
    assert!(white < total * 99 / 100, "the page is blank");
    // Frame rows: a run of ≥ 300 border-grey pixels. Consecutive rows pair up as the top and
    // bottom borders of one image.
    let border = [0xDD, 0xDD, 0xDD];
    let mut frames: Vec<(usize, usize, usize)> = Vec::new(); // (y, x0, x1)
    for y in 0..h {
        let (mut best, mut run, mut start, mut best_start) = (0, 0, 0, 0);
        for x in 0..w {
            if at(x, y) == border {
                if run == 0 {
                    start = x;
                }
                run += 1;
                if run > best {
                    best = run;
                    best_start = start;
                }
            } else {
                run = 0;
            }
        }
        if best >= 300 {
            frames.push((y, best_start, best_start + best));
        }
    }
    let n_figures = fs::read_to_string(dir.join("report.html"))
        .unwrap()
        .matches("<figure")
        .count();
    assert_eq!(n_figures, 4);
    assert_eq!(
        frames.len(),
        2 * n_figures,
        "expected the top and bottom border of {n_figures} figures in the screenshot, found \
         frame rows {frames:?}"
    );
    for pair in frames.chunks(2) {
        let ((y0, x0, x1), (y1, _, _)) = (pair[0], pair[1]);
        assert!(y1 > y0 + 100, "figure frame {y0}..{y1} too short");
        let mut colours = BTreeSet::new();
        let mut non_white = 0;
        let mut n = 0;
        for y in (y0 + 2..y1 - 1).step_by(2) {
            for x in (x0 + 2..x1 - 2).step_by(2) {
                let c = at(x, y);
                colours.insert(c);
                non_white += usize::from(c != [255, 255, 255]);
                n += 1;
            }
        }
        assert!(
            colours.len() > 20 && non_white > n / 100,
            "figure at rows {y0}..{y1} looks uniform: {} colours, {non_white} of {n} not white",
            colours.len()
        );
    }
}
