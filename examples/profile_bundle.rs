//! Runs the whole metric bundle many times, for profiling (valgrind --tool=callgrind).
use artisan_dynamics::*;
use artisan_opspace::*;

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/");
    let model = RobotDescription::from_file(format!("{root}artisan4/artisan4.urdf"))
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some("wrist".into()),
            locks: vec![],
            actuators: Some(
                ActuatorTable::from_file(format!("{root}artisan4/actuators.toml")).unwrap(),
            ),
        })
        .unwrap();
    let mut data = Data::new(&model);
    let mut m = Metrics::<f64, 3>::new(&model);
    let (s, w) = (Settings::default(), CostWeights::default());
    let mut acc = 0.0;
    let iterations: usize = std::env::var("ITERATIONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20000);
    if std::env::var("BASELINE").is_ok() {
        // FK + CRBA + Jacobian + Cholesky of the dynamics crate, the Λ-alone reference.
        for k in 0..iterations {
            let t = k as f64 * 1e-4;
            let q = [0.3 + t, -0.7, 0.9 - t, 0.5];
            forward_kinematics(&model, &mut data, &q);
            crba(&model, &mut data);
            jacobian(&model, &mut data, &nalgebra::Vector3::zeros());
            cholesky(&mut data).unwrap();
            acc += data.mass_cholesky[(3, 3)] + data.jacobian[(0, 0)];
        }
        println!("{acc}");
        return;
    }
    let lambda_only = std::env::var("LAMBDA_ONLY").is_ok();
    for k in 0..iterations {
        let t = k as f64 * 1e-4;
        let q = [0.3 + t, -0.7, 0.9 - t, 0.5];
        let req = if lambda_only {
            Request::lambda()
        } else {
            Request::all()
        };
        evaluate(&model, &mut data, &mut m, &s, &w, &q, &[0.0; 4], req);
        acc += m.cost + m.lambda[(0, 0)];
    }
    println!("{acc}");
}
