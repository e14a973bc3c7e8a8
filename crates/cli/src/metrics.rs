//! `artisan-design metrics`: every kinematic and dynamic quantity at given configurations.

use crate::robot::{bad_input, parse_list, read_configs, Numbers, RobotArgs};
use anyhow::Result;
use artisan_dynamics::{
    coriolis_centrifugal, crba, forward_kinematics, gravity, jacobian, jdot_qd, Data, Model,
};
use clap::{Args, ValueEnum};
use nalgebra::Vector3;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

/// What the operational point controls.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// Position of the point (m = 3).
    Position,
    /// Position of the point and orientation of the tip body (m = 6).
    Pose,
}

impl Task {
    /// The task dimension m.
    pub fn dim(self) -> usize {
        match self {
            Task::Position => 3,
            Task::Pose => 6,
        }
    }
}

/// Arguments of `metrics`.
#[derive(Args, Debug)]
pub struct MetricsArgs {
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Operational point in the tip link's frame, metres.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_list, default_value = "0,0,0")]
    pub point: Numbers,
    /// Task: the point's position (m = 3) or the tip's pose (m = 6).
    #[arg(long, value_enum, default_value = "position")]
    pub task: Task,
    /// Joint configuration (rad or m), in the chain's joint order.
    #[arg(long, value_name = "Q1,Q2,...", value_parser = parse_list, conflicts_with = "configs")]
    pub q: Option<Numbers>,
    /// Joint velocities (rad/s or m/s); zero by default.
    #[arg(long, value_name = "QD1,QD2,...", value_parser = parse_list, requires = "q")]
    pub qd: Option<Numbers>,
    /// JSON file with a list of configurations `{"q": [...], "qd": [...]}` (qd optional).
    #[arg(long, value_name = "FILE.json")]
    pub configs: Option<PathBuf>,
    /// Print JSON (the only output format for now; kept for scripts).
    #[arg(long)]
    pub json: bool,
}

fn matrix_rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// The issue-2 keys of one configuration.
pub fn dynamics_entry(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    point: &Vector3<f64>,
    m: usize,
) -> Map<String, Value> {
    forward_kinematics(model, data, q);
    jacobian(model, data, point);
    crba(model, data);
    gravity(model, data);
    coriolis_centrifugal(model, data, qd);
    let jdqd = jdot_qd(model, data, qd, point);
    let j = data.jacobian.rows(0, m).into_owned();
    let mut e = Map::new();
    e.insert("q".into(), json!(q));
    e.insert("qd".into(), json!(qd));
    e.insert("position".into(), json!(data.op_position.as_slice()));
    e.insert(
        "J".into(),
        json!(matrix_rows(&nalgebra::DMatrix::from_iterator(
            m,
            model.nq(),
            j.iter().copied()
        ))),
    );
    e.insert("Jdot_qd".into(), json!(&jdqd.as_slice()[..m]));
    e.insert("A".into(), json!(matrix_rows(&data.mass_matrix)));
    e.insert("g".into(), json!(data.gravity.as_slice()));
    e.insert("b".into(), json!(data.coriolis.as_slice()));
    e
}

/// Runs `metrics`.
pub fn run(args: &MetricsArgs) -> Result<()> {
    if args.robot.tip.is_none() {
        return bad_input("metrics needs --tip LINK (the link that carries the operational point)");
    }
    let (_, model) = args.robot.model()?;
    let n = model.nq();
    let p = &args.point.0;
    if p.len() != 3 {
        return bad_input(format!("--point takes 3 numbers, got {}", p.len()));
    }
    let point = Vector3::new(p[0], p[1], p[2]);
    let configs = match (&args.q, &args.configs) {
        (Some(Numbers(q)), None) => {
            let qd = args.qd.clone().map_or_else(|| vec![0.0; n], |v| v.0);
            if q.len() != n || qd.len() != n {
                return bad_input(format!(
                    "--q has {} values{}; the chain has {n} joints ({})",
                    q.len(),
                    args.qd
                        .as_ref()
                        .map_or(String::new(), |v| format!(" and --qd {}", v.0.len())),
                    model
                        .joints()
                        .iter()
                        .map(|j| j.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            vec![(q.clone(), qd)]
        }
        (None, Some(path)) => read_configs(path, n)?,
        _ => return bad_input("give the configuration with --q Q1,Q2,... or --configs FILE.json"),
    };
    for (k, (q, _)) in configs.iter().enumerate() {
        for (j, (&v, joint)) in q.iter().zip(model.joints()).enumerate() {
            if v < joint.lower || v > joint.upper {
                eprintln!(
                    "warning: configuration {k}: q[{j}] = {v} is outside the limits [{}, {}] of `{}`",
                    joint.lower, joint.upper, joint.name
                );
            }
        }
    }
    let mut data = Data::new(&model);
    let m = args.task.dim();
    let entries: Vec<Value> = configs
        .iter()
        .map(|(q, qd)| Value::Object(dynamics_entry(&model, &mut data, q, qd, &point, m)))
        .collect();
    let out = json!({
        "joints": model.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
        "configs": entries,
    });
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}
