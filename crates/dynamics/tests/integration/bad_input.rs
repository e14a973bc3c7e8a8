//! Every malformed file under tests/fixtures/bad gives a typed error naming the element.

use crate::util::try_load;
use artisan_dynamics::*;
use std::path::PathBuf;

#[derive(serde::Deserialize)]
struct Cases {
    case: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    urdf: String,
    actuators: Option<String>,
    tip: String,
    expect: String,
}

fn load(dir: &std::path::Path, c: &Case) -> Result<Model, ModelError> {
    let a = c.actuators.as_ref().map(|a| dir.join(a));
    try_load(&dir.join(&c.urdf), a.as_deref(), &c.tip, &[])
}

#[test]
fn malformed_inputs_give_clear_errors() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/bad");
    let text = std::fs::read_to_string(dir.join("expected.toml")).unwrap();
    let cases: Cases = toml::from_str(&text).unwrap();
    assert!(cases.case.len() >= 20);
    let mut failures = Vec::new();
    for c in &cases.case {
        match load(&dir, c) {
            Ok(_) => failures.push(format!("{}: loaded without error", c.urdf)),
            Err(e) => {
                let msg = e.to_string();
                eprintln!("{msg}");
                if !msg.contains(&c.expect) {
                    failures.push(format!(
                        "{} {:?}: `{msg}` lacks `{}`",
                        c.urdf, c.actuators, c.expect
                    ));
                }
                // Every error names its file.
                if !msg.contains(".urdf") && !msg.contains(".toml") {
                    failures.push(format!("{}: `{msg}` names no file", c.urdf));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
