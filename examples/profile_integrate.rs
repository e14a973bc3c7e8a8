//! The integrator on one thread (MODE=integrate) or the kernel alone over the same number of
//! points (MODE=kernel), for instruction counts with callgrind.
use artisan_dynamics::*;
use artisan_opspace::{evaluate, CostWeights, Metrics, Settings};
use artisan_workspace::robot::{joint_domain, robot_request, RobotIntegrand};
use artisan_workspace::{integrate, replicate_seed, Options, Sampler, Sobol, Weight};

fn main() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/artisan4/");
    let model = RobotDescription::from_file(format!("{root}artisan4.urdf"))
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some("wrist".into()),
            locks: vec![],
            actuators: Some(ActuatorTable::from_file(format!("{root}actuators.toml")).unwrap()),
        })
        .unwrap();
    let n: u64 = std::env::var("N")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1 << 14);
    let domain = joint_domain(&model, true).unwrap();
    let (s, w) = (Settings::default(), CostWeights::default());
    if std::env::var("MODE").as_deref() == Ok("kernel") {
        let free = domain.free_dims();
        let sobol = Sobol::scrambled(free.len(), replicate_seed(0, 0)).unwrap();
        let mut u = vec![0.0; free.len()];
        let mut q = vec![0.0; model.nq()];
        let mut data = Data::new(&model);
        let mut m = Metrics::<f64, 3>::new(&model);
        let mut acc = 0.0;
        for i in 0..n as u32 {
            sobol.point(i, &mut u);
            for (j, &d) in free.iter().enumerate() {
                q[d] = domain.lower()[d] + (domain.upper()[d] - domain.lower()[d]) * u[j];
            }
            evaluate(
                &model,
                &mut data,
                &mut m,
                &s,
                &w,
                &q,
                &[0.0; 4],
                robot_request(),
            );
            acc += m.cost;
        }
        println!("{acc}");
    } else if std::env::var("MODE").as_deref() == Ok("trivial") {
        // The integrator's own cost: 16 metrics that cost nothing, a realistic conditioning.
        let f = artisan_workspace::FnIntegrand::new(
            artisan_workspace::robot::ROBOT_METRICS
                .iter()
                .map(|(n, _)| *n),
            |q: &[f64], out: &mut [f64]| {
                for (k, o) in out.iter_mut().enumerate() {
                    *o = 1.0 + q[1] * k as f64;
                }
                artisan_workspace::SampleInfo::with_conditioning(0.5)
            },
        );
        let opts = Options {
            threads: Some(1),
            ..Options::default()
        };
        let st = integrate(&domain, &Weight::default(), &Sampler::sobol(n), &f, &opts).unwrap();
        println!("{}", st.total_weight);
    } else {
        let f = RobotIntegrand::<3>::new(&model, s, w);
        let opts = Options {
            threads: Some(1),
            ..Options::default()
        };
        let st = integrate(&domain, &Weight::default(), &Sampler::sobol(n), &f, &opts).unwrap();
        println!("{}", st.total_weight);
    }
}
