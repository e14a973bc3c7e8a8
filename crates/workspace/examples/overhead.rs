//! Per-sample overhead of the integrator with a trivial integrand (run with `--release`).

use std::time::Instant;

use artisan_workspace::{integrate, Domain, FnIntegrand, Options, SampleInfo, Sampler, Weight};

fn main() {
    let d = Domain::new(vec![-3.0; 4], vec![3.0; 4]).unwrap();
    let f = FnIntegrand::new(["a", "b", "c"], |q: &[f64], out: &mut [f64]| {
        out[0] = q[0] * q[1] + 2.0;
        out[1] = q[2] - q[3];
        out[2] = q[0] + q[3] + 10.0;
        SampleInfo::with_conditioning(0.5 + 0.1 * q[1])
    });
    let n = 1u64 << 22;
    for (name, s) in [
        ("sobol", Sampler::sobol(n)),
        ("mc", Sampler::monte_carlo(n, 1)),
        ("gauss", Sampler::gauss_legendre(45)),
    ] {
        for threads in [1, 2] {
            let o = Options {
                threads: Some(threads),
                ..Options::default()
            };
            let t = Instant::now();
            let st = integrate(&d, &Weight::default(), &s, &f, &o).unwrap();
            let dt = t.elapsed().as_secs_f64();
            println!(
                "{name:6} threads {threads}: {:.1} ns/sample ({} samples, mean {:.6})",
                dt * 1e9 / st.n_samples as f64,
                st.n_samples,
                st.metrics[0].mean
            );
        }
    }
}
