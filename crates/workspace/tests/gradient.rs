//! `integrate_gradient` against central differences of its own means and against
//! `integrate` on the same points, on a closed-form integrand whose metrics, conditioning and
//! task factor all depend on the parameters.

use artisan_workspace::*;

/// C0 = η0 q0 + η1 q1², C1 = exp(η0 q1); r = 0.3 + 0.5 η1 (q0 − 0.5) + 0.1 η2 q1 (partly in
/// the band [0.2, 0.6]); task factor 0.5 + 0.4 sin(η2 q0).
struct Closed {
    eta: [f64; 3],
}

impl Closed {
    fn values(&self, q: &[f64], out: &mut [f64]) -> SampleInfo {
        let e = self.eta;
        out[0] = e[0] * q[0] + e[1] * q[1] * q[1];
        out[1] = (e[0] * q[1]).exp();
        SampleInfo {
            conditioning: 0.3 + 0.5 * e[1] * (q[0] - 0.5) + 0.1 * e[2] * q[1],
            task_factor: 0.5 + 0.4 * (e[2] * q[0]).sin(),
            valid: true,
        }
    }
}

impl Integrand for Closed {
    type Scratch = ();
    fn scratch(&self) {}
    fn metric_names(&self) -> Vec<String> {
        vec!["linear".into(), "exponential".into()]
    }
    fn eval(&self, q: &[f64], _: &mut (), out: &mut [f64]) -> SampleInfo {
        self.values(q, out)
    }
}

impl DifferentiableIntegrand for Closed {
    fn parameters(&self) -> usize {
        3
    }
    fn eval_gradient(
        &self,
        q: &[f64],
        _: &mut (),
        out: &mut [f64],
        g: SampleGradients<'_>,
    ) -> SampleInfo {
        let e = self.eta;
        g.metrics[0] = q[0];
        g.metrics[1] = q[1] * q[1];
        g.metrics[3] = q[1] * (e[0] * q[1]).exp();
        g.conditioning[1] = 0.5 * (q[0] - 0.5);
        g.conditioning[2] = 0.1 * q[1];
        g.task_factor[2] = 0.4 * q[0] * (e[2] * q[0]).cos();
        self.values(q, out)
    }
}

fn setup() -> (Domain, Weight, PointSet) {
    let domain = Domain::new(vec![0.0, 0.0], vec![1.0, 2.0]).unwrap();
    let weight = Weight::default()
        .with_conditioning(0.2, 0.6)
        .with_task_space(true);
    let points = PointSet::new(&domain, &Sampler::sobol(4096), 0).unwrap();
    (domain, weight, points)
}

#[test]
fn gradients_match_central_differences() {
    let (domain, weight, points) = setup();
    let eta = [0.7, 1.3, 0.4];
    let at =
        |e: [f64; 3]| integrate_gradient(&domain, &weight, &points, &Closed { eta: e }).unwrap();
    let g = at(eta);
    for j in 0..3 {
        let h = 1e-6;
        let (mut up, mut dn) = (eta, eta);
        up[j] += h;
        dn[j] -= h;
        let (u, d) = (at(up), at(dn));
        for k in 0..2 {
            let fd = (u[k].mean - d[k].mean) / (2.0 * h);
            let exact = g[k].mean_gradient[j];
            assert!(
                (fd - exact).abs() <= 1e-7 * exact.abs().max(1.0),
                "{} mean / η{j}: {exact} vs {fd}",
                g[k].name
            );
            let fd = (u[k].std_over_mean - d[k].std_over_mean) / (2.0 * h);
            let exact = g[k].std_over_mean_gradient[j];
            assert!(
                (fd - exact).abs() <= 1e-7 * exact.abs().max(1.0),
                "{} std/mean / η{j}: {exact} vs {fd}",
                g[k].name
            );
        }
        // Every parameter moves the weight or a metric here.
        assert!(g.iter().any(|m| m.mean_gradient[j] != 0.0));
    }
}

#[test]
fn means_equal_the_integrators_on_the_same_points() {
    let (domain, weight, points) = setup();
    let f = Closed {
        eta: [0.7, 1.3, 0.4],
    };
    let g = integrate_gradient(&domain, &weight, &points, &f).unwrap();
    let options = Options {
        replicates: 1,
        ..Options::default()
    };
    let stats = integrate(&domain, &weight, &Sampler::sobol(4096), &f, &options).unwrap();
    for (a, b) in g.iter().zip(&stats.metrics) {
        assert!(
            (a.mean - b.mean).abs() <= 1e-12 * b.mean.abs(),
            "{} {}",
            a.mean,
            b.mean
        );
        let rel = b.std / b.mean.abs();
        assert!(
            (a.std_over_mean - rel).abs() <= 1e-9 * rel,
            "{} {rel}",
            a.std_over_mean
        );
    }
}
