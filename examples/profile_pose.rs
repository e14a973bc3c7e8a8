//! The whole metric bundle of the PUMA 560 with the 6-D task, for profiling.
use artisan_dynamics::*;
use artisan_opspace::*;

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/puma560/");
    let model = RobotDescription::from_file(format!("{root}puma560.urdf"))
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some("link6".into()),
            locks: vec![],
            actuators: Some(ActuatorTable::from_file(format!("{root}actuators.toml")).unwrap()),
        })
        .unwrap();
    let mut data = Data::new(&model);
    let mut m = Metrics::<f64, 6>::new(&model);
    let (s, w) = (Settings::default(), CostWeights::default());
    let mut acc = 0.0;
    let iters: usize = std::env::var("ITERATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    let req = if std::env::var("LAMBDA_ONLY").is_ok() {
        Request::lambda()
    } else {
        Request::all()
    };
    for k in 0..iters {
        let t = k as f64 * 1e-4;
        let q = [0.3 + t, -0.7, 0.9 - t, 0.2, -0.4, 0.6];
        evaluate(&model, &mut data, &mut m, &s, &w, &q, &[0.0; 6], req);
        acc += m.cost + m.lambda[(0, 0)];
    }
    println!("{acc}");
}
