//! `artisan-design metrics`: every kinematic and dynamic quantity at given configurations.

use crate::robot::{
    bad_input, check_chain_size, fmt_num, parse_list, read_configs, require_torques, Numbers,
    RobotArgs,
};
use anyhow::Result;
use artisan_analysis::results::{ConfigurationResult, MetricValues, OpspaceResult};
use artisan_dynamics::{
    coriolis_centrifugal, crba, forward_kinematics, gravity, jacobian, jdot_qd, Data, Model,
};
use artisan_opspace::{
    evaluate, CostWeights, GravityBound, Metrics, Norm, Request, Settings, METRICS,
};
use clap::{Args, ValueEnum};
use nalgebra::Vector3;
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
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_list, allow_hyphen_values = true, default_value = "0,0,0")]
    pub point: Numbers,
    /// Task: the point's position (m = 3) or the tip's pose (m = 6). Giving it implies --all.
    #[arg(long, value_enum)]
    pub task: Option<Task>,
    /// Also print the operational-space metrics (Λ, J̄, E, N0, Nv, E0, Ev, a_min, costs...).
    #[arg(long)]
    pub all: bool,
    #[command(flatten)]
    pub metric: MetricOptions,
    /// Joint configuration (rad or m), in the chain's joint order.
    #[arg(long, value_name = "Q1,Q2,...", value_parser = parse_list, allow_hyphen_values = true, conflicts_with = "configs")]
    pub q: Option<Numbers>,
    /// Joint velocities (rad/s or m/s); zero by default.
    #[arg(long, value_name = "QD1,QD2,...", value_parser = parse_list, allow_hyphen_values = true, requires = "q")]
    pub qd: Option<Numbers>,
    /// JSON file with a list of configurations `{"q": [...], "qd": [...]}` (qd optional).
    #[arg(long, value_name = "FILE.json")]
    pub configs: Option<PathBuf>,
}

/// Options of the operational-space metrics, shared with `analyze`.
#[derive(Args, Debug, Clone)]
pub struct MetricOptions {
    /// α1 (kg), α2, α3 (s²/m) of C1 = ‖Λ‖ + α1 κ(Λ), C2 = 1/‖E0‖ + α2 κ(E0), C3 = 1/‖Ev‖ + α3 κ(Ev).
    /// Default: 1, 1, 1 for `metrics`; for `analyze`, the values that balance each term's two
    /// halves over the workspace (SPEC §4), printed.
    #[arg(long, value_name = "A1,A2,A3", value_parser = parse_list, allow_hyphen_values = true)]
    pub alpha: Option<Numbers>,
    /// Weights w1, w2, w3 of C = w1 C1 + w2 C2 + w3 C3 (0 switches a term off). Default: 1, 1, 1
    /// for `metrics`; for `analyze`, 1 / mean Cᵢ so that every term is 1 (printed).
    #[arg(long, value_name = "W1,W2,W3", value_parser = parse_list, allow_hyphen_values = true)]
    pub weights: Option<Numbers>,
    /// Characteristic length L (m) weighting angular accelerations for --task pose.
    #[arg(
        long,
        value_name = "L",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub length: f64,
    /// Matrix norm and condition number.
    #[arg(long, value_enum, default_value = "spectral")]
    pub norm: NormArg,
    /// Gravity torque in N0 and Nv: the paper's projected ḡ = JᵀJ̄ᵀg, or the full g.
    #[arg(long, value_enum, default_value = "projected")]
    pub gravity_bound: GravityArg,
    /// Fraction of the maximum joint speeds at which Nv and a_min_v are evaluated.
    #[arg(
        long,
        value_name = "F",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub speed_fraction: f64,
    /// Flag a configuration as singular below this σ_min(WJ)/σ_max(WJ) (in [1e-7, 1)).
    #[arg(
        long,
        value_name = "R",
        default_value_t = 1e-4,
        allow_hyphen_values = true
    )]
    pub singular_ratio: f64,
}

/// `--norm`.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum NormArg {
    /// Largest singular value.
    Spectral,
    /// Frobenius norm.
    Frobenius,
}

/// `--gravity-bound`.
#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum GravityArg {
    /// ḡ = Jᵀ J̄ᵀ g (the paper's definition).
    Projected,
    /// The physical g(q).
    Full,
}

impl MetricOptions {
    /// Validated metric settings and cost weights for the operational point `point`.
    pub fn settings(&self, point: [f64; 3]) -> Result<(Settings, CostWeights)> {
        let three = |v: &Option<Numbers>, what: &str| -> Result<[f64; 3]> {
            match v.as_ref().map(|n| n.0.as_slice()) {
                None => Ok([1.0; 3]),
                Some(&[a, b, c]) => Ok([a, b, c]),
                Some(other) => bad_input(format!("--{what} takes 3 numbers, got {}", other.len())),
            }
        };
        let settings = Settings::default()
            .with_point(point)
            .with_length(self.length)
            .with_norm(match self.norm {
                NormArg::Spectral => Norm::Spectral,
                NormArg::Frobenius => Norm::Frobenius,
            })
            .with_gravity_bound(match self.gravity_bound {
                GravityArg::Projected => GravityBound::Projected,
                GravityArg::Full => GravityBound::Full,
            })
            .with_speed_fraction(self.speed_fraction)
            .with_singular_ratio(self.singular_ratio);
        if let Err(e) = settings.validate() {
            return bad_input(e.to_string());
        }
        let weights = CostWeights {
            alpha: three(&self.alpha, "alpha")?,
            w: three(&self.weights, "weights")?,
        };
        // κ reaches ~1e7 before it is infinite: α κ and w C stay finite below 1e100.
        if weights
            .alpha
            .iter()
            .chain(&weights.w)
            .any(|x| !(0.0..=1e100).contains(x))
        {
            return bad_input("--alpha and --weights must be >= 0 and at most 1e100");
        }
        Ok((settings, weights))
    }
}

fn matrix_rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// The SPEC's m×n matrix whose n×m transpose is stored.
fn rows_of_transpose<const M: usize>(
    t: &nalgebra::OMatrix<f64, nalgebra::Dyn, nalgebra::Const<M>>,
) -> Vec<Vec<f64>> {
    (0..M)
        .map(|a| (0..t.nrows()).map(|i| t[(i, a)]).collect())
        .collect()
}

fn n_by_m<const M: usize>(
    t: &nalgebra::OMatrix<f64, nalgebra::Dyn, nalgebra::Const<M>>,
) -> Vec<Vec<f64>> {
    (0..t.nrows())
        .map(|i| (0..M).map(|a| t[(i, a)]).collect())
        .collect()
}

fn square<const M: usize>(m: &nalgebra::SMatrix<f64, M, M>) -> Vec<Vec<f64>> {
    (0..M)
        .map(|r| (0..M).map(|c| m[(r, c)]).collect())
        .collect()
}

/// Why a configuration is flagged, in words, or `None`.
pub fn flag_reason<const M: usize>(m: &Metrics<f64, M>, settings: &Settings) -> Option<String> {
    let f = &m.flags;
    let mut reasons = Vec::new();
    if f.task_exceeds_joints {
        reasons.push(format!(
            "the task has {M} dimensions but the chain only {} joints",
            m.jt.nrows()
        ));
    }
    if f.kinematic_singularity {
        reasons.push(format!(
            "kinematic singularity: sigma_min(WJ)/sigma_max(WJ) = {:.3e} < {:.1e} (sigma_min = {:.3e})",
            m.conditioning, settings.singular_ratio, m.sigma_j[0]
        ));
    }
    if f.mass_matrix_singular {
        reasons.push("the mass matrix A(q) is not positive definite".into());
    }
    if f.cannot_hold {
        reasons.push(format!(
            "cannot hold itself against gravity: a_min = {:.4} m/s^2",
            m.a_min
        ));
    }
    if f.cannot_hold_at_speed {
        reasons.push(format!(
            "no acceleration available at maximum speed: a_min_v = {:.4} m/s^2",
            m.a_min_v
        ));
    }
    if f.torque_saturated {
        reasons.push("gravity uses up a joint's whole torque (some N0_i = 0)".into());
    }
    if f.torque_saturated_at_speed {
        reasons.push("a joint has no torque left at maximum speed (some Nv_i = 0)".into());
    }
    if f.e0_rank_deficient {
        reasons.push(
            "E0 has fewer independent columns than joints with torque left (kappa_E0 is infinite)"
                .into(),
        );
    }
    if f.ev_rank_deficient {
        reasons.push("Ev has fewer independent columns than joints with torque left at speed (kappa_Ev is infinite)".into());
    }
    (!reasons.is_empty()).then(|| reasons.join("; "))
}

/// The operational-space quantities of one configuration (`None` where not computed).
pub fn opspace_entry<const M: usize>(
    model: &Model,
    data: &mut Data,
    m: &mut Metrics<f64, M>,
    (settings, weights): (&Settings, &CostWeights),
    (q, qd): (&[f64], &[f64]),
) -> OpspaceResult {
    evaluate(model, data, m, settings, weights, q, qd, Request::all());
    let c = m.computed;
    let m = &*m;
    OpspaceResult {
        singular: flag_reason(m, settings),
        flags: m.flags,
        metrics: MetricValues(std::array::from_fn(|k| {
            let d = &METRICS[k];
            d.computed(&c).then(|| d.value(m))
        })),
        conditioning: c.conditioning.then_some(m.conditioning),
        lambda_inv: c.lambda.then(|| square(&m.lambda_inv)),
        lambda: c.lambda.then(|| square(&m.lambda)),
        lambda_eigenvalues: c.spectrum.then(|| m.lambda_eigenvalues.as_slice().to_vec()),
        lambda_eigenvectors: c.ellipsoid.then(|| square(&m.lambda_eigenvectors)),
        jbar: c.jbar.then(|| n_by_m(&m.jbar)),
        n_t: c.jbar.then(|| matrix_rows(&m.n_t)),
        p: c.jbar.then(|| m.p.as_slice().to_vec()),
        gbar: c.jbar.then(|| m.gbar.as_slice().to_vec()),
        mu: c.mu.then(|| m.mu.as_slice().to_vec()),
        bbar: c.mu.then(|| m.bbar.as_slice().to_vec()),
        e: c.accel.then(|| rows_of_transpose(&m.et)),
        n0: c.accel.then(|| m.n0.as_slice().to_vec()),
        e0: c.accel.then(|| rows_of_transpose(&m.e0t)),
        nv: c.velocity.then(|| m.nv.as_slice().to_vec()),
        ev: c.velocity.then(|| rows_of_transpose(&m.evt)),
        manipulability_torque: c.manipulability.then_some(m.manipulability_torque),
    }
}

/// The kinematic and dynamic quantities of one configuration (no operational-space keys).
pub fn dynamics_entry(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    point: &Vector3<f64>,
    m: usize,
) -> ConfigurationResult {
    forward_kinematics(model, data, q);
    jacobian(model, data, point);
    crba(model, data);
    gravity(model, data);
    coriolis_centrifugal(model, data, qd);
    let jdqd = jdot_qd(model, data, qd, point);
    let j = data.jacobian.rows(0, m).into_owned();
    ConfigurationResult {
        q: q.to_vec(),
        qd: qd.to_vec(),
        position: data.op_position.as_slice().to_vec(),
        j: matrix_rows(&nalgebra::DMatrix::from_iterator(
            m,
            model.nq(),
            j.iter().copied(),
        )),
        jdot_qd: jdqd.as_slice()[..m].to_vec(),
        a: matrix_rows(&data.mass_matrix),
        g: data.gravity.as_slice().to_vec(),
        b: data.coriolis.as_slice().to_vec(),
        opspace: None,
    }
}

/// Runs `metrics`; returns whether every configuration was computed (not interrupted).
pub fn run(args: &MetricsArgs) -> Result<bool> {
    let (_, model) = args.robot.model()?;
    let n = model.nq();
    let task = args.task.unwrap_or(Task::Position);
    let all = args.all || args.task.is_some();
    check_chain_size(&model, &args.robot.robot, all.then_some(task.dim()))?;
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
    // The first few values outside the limits, then a count (not a line per value).
    const SHOWN: usize = 5;
    let mut outside = 0usize;
    for (k, (q, _)) in configs.iter().enumerate() {
        for (j, (&v, joint)) in q.iter().zip(model.joints()).enumerate() {
            if v < joint.lower || v > joint.upper {
                if outside < SHOWN {
                    eprintln!(
                        "warning: configuration {k}: q[{j}] = {} is outside the limits [{}, {}] \
                         of `{}`",
                        fmt_num(v),
                        fmt_num(joint.lower),
                        fmt_num(joint.upper),
                        joint.name
                    );
                }
                outside += 1;
            }
        }
    }
    if outside > SHOWN {
        eprintln!(
            "warning: {} more joint values outside their limits ({outside} in all)",
            outside - SHOWN
        );
    }
    let mut data = Data::new(&model);
    if all {
        require_torques(&model, &args.robot.robot)?;
    }
    let (settings, weights) = args.metric.settings([p[0], p[1], p[2]])?;
    let mut m3 = Metrics::<f64, 3>::new(&model);
    let mut m6 = Metrics::<f64, 6>::new(&model);
    let one = |k: usize,
               q: &[f64],
               qd: &[f64],
               m3: &mut Metrics<f64, 3>,
               m6: &mut Metrics<f64, 6>,
               data: &mut Data|
     -> Result<ConfigurationResult> {
        let mut e = dynamics_entry(&model, data, q, qd, &point, task.dim());
        // JSON has no infinity: a quantity that overflows at an absurd q̇ would print as a
        // null nothing explains.
        let overflowed = e.non_finite();
        if !overflowed.is_empty() {
            return bad_input(format!(
                "configuration {k}: {} not finite (q̇ or q too large to represent?)",
                overflowed.join(", ")
            ));
        }
        if all {
            e.opspace = Some(match task {
                Task::Position => opspace_entry(&model, data, m3, (&settings, &weights), (q, qd)),
                Task::Pose => opspace_entry(&model, data, m6, (&settings, &weights), (q, qd)),
            });
        }
        Ok(e)
    };
    // A `MetricsOutput` streamed as computed (the keys in serde_json's sorted order: configs,
    // joints, partial), so that an interrupted run ends its output at once.
    use std::io::Write as _;
    let stdout = std::io::stdout();
    let mut w = std::io::BufWriter::new(stdout.lock());
    let io = crate::OutputError;
    let mut done = 0;
    // A configuration that is bad input (an overflow) stops the run: the first one leaves
    // stdout empty (the opening is written with the first entry), a later one ends the
    // output as a partial result.
    let mut refused = None;
    crate::interrupt::cancellable(|| -> Result<()> {
        for (k, (q, qd)) in configs.iter().enumerate() {
            if crate::interrupt::cancelled() {
                break;
            }
            let e = match one(k, q, qd, &mut m3, &mut m6, &mut data) {
                Ok(e) => e,
                Err(e) if k == 0 => return Err(e),
                Err(e) => {
                    refused = Some(e);
                    break;
                }
            };
            w.write_all(if k == 0 { b"{\"configs\":[" } else { b"," })
                .map_err(io)?;
            // Through a `Value`: its keys are sorted.
            let e = serde_json::to_value(&e)?;
            serde_json::to_writer(&mut w, &e).map_err(|e| io(e.into()))?;
            done += 1;
        }
        Ok(())
    })?;
    let joints: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    if done == 0 {
        w.write_all(b"{\"configs\":[").map_err(io)?;
    }
    write!(w, "],\"joints\":{}", serde_json::to_string(&joints)?).map_err(io)?;
    let complete = done == configs.len();
    if !complete {
        w.write_all(b",\"partial\":true").map_err(io)?;
    }
    w.write_all(b"}\n").map_err(io)?;
    w.flush().map_err(io)?;
    if let Some(e) = refused {
        return Err(e);
    }
    if !complete {
        eprintln!(
            "interrupted: {done} of {} configurations computed (the output has \"partial\": true)",
            configs.len()
        );
    }
    Ok(complete)
}
