//! The metric bundle of the PUMA 560, for profiling (valgrind --tool=callgrind): the 6-D task
//! (default) or, with WRIST_LOCKED set, the position task with joints 4-6 locked; Λ alone
//! with LAMBDA_ONLY, or FK + CRBA + Jacobian + Cholesky (the Λ-alone reference) with
//! BASELINE. ITERATIONS poses (default 2000).
use artisan_dynamics::*;
use artisan_opspace::*;

fn run<const M: usize>(model: &Model, q0: &[f64], iters: usize) -> f64 {
    let mut data = Data::new(model);
    let mut m = Metrics::<f64, M>::new(model);
    let (s, w) = (Settings::default(), CostWeights::default());
    let n = model.nq();
    let mut acc = 0.0;
    let req = if std::env::var("LAMBDA_ONLY").is_ok() {
        Request::lambda()
    } else {
        Request::all()
    };
    let baseline = std::env::var("BASELINE").is_ok();
    let qd = vec![0.0; n];
    let mut q = q0.to_vec();
    for k in 0..iters {
        let t = k as f64 * 1e-4;
        q[0] = q0[0] + t;
        q[2] = q0[2] - t;
        if baseline {
            forward_kinematics(model, &mut data, &q);
            crba(model, &mut data);
            jacobian(model, &mut data, &nalgebra::Vector3::zeros());
            cholesky(&mut data).unwrap();
            acc += data.mass_cholesky[(n - 1, n - 1)] + data.jacobian[(0, 0)];
        } else {
            evaluate(model, &mut data, &mut m, &s, &w, &q, &qd, req);
            acc += m.cost + m.lambda[(0, 0)];
        }
    }
    acc
}

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/puma560/");
    let locked = std::env::var("WRIST_LOCKED").is_ok();
    let model = RobotDescription::from_file(format!("{root}puma560.urdf"))
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some("link6".into()),
            locks: if locked {
                ["joint4", "joint5", "joint6"]
                    .iter()
                    .map(|j| (j.to_string(), 0.0))
                    .collect()
            } else {
                vec![]
            },
            actuators: Some(ActuatorTable::from_file(format!("{root}actuators.toml")).unwrap()),
        })
        .unwrap();
    let iters: usize = std::env::var("ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    let acc = if locked {
        run::<3>(&model, &[0.3, -0.7, 0.9], iters)
    } else {
        run::<6>(&model, &[0.3, -0.7, 0.9, 0.2, -0.4, 0.6], iters)
    };
    println!("{acc}");
}
