//! Dense vector and row-major matrix helpers of the solver.

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(super) fn norm_inf(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// `out += Jᵀ λ` for a row-major `m × n` Jacobian.
pub(super) fn add_jt_lambda(jac: &[f64], lam: &[f64], n: usize, out: &mut [f64]) {
    for (i, &l) in lam.iter().enumerate() {
        if l != 0.0 {
            let row = &jac[i * n..(i + 1) * n];
            for (o, r) in out.iter_mut().zip(row) {
                *o += l * r;
            }
        }
    }
}

/// `J d` for a row-major `m × n` Jacobian.
pub(super) fn jac_times(jac: &[f64], d: &[f64], m: usize, n: usize) -> Vec<f64> {
    (0..m).map(|i| dot(&jac[i * n..(i + 1) * n], d)).collect()
}

pub(super) fn identity(n: usize) -> Vec<f64> {
    let mut b = vec![0.0; n * n];
    for i in 0..n {
        b[i * n + i] = 1.0;
    }
    b
}

/// Weighted l1 violation `Σ μ_i |c_E,i| + Σ μ_j max(c_I,j, 0)` (scaled).
pub(super) fn l1(ce: &[f64], ci: &[f64], mu_e: &[f64], mu_i: &[f64]) -> f64 {
    ce.iter().zip(mu_e).map(|(c, m)| m * c.abs()).sum::<f64>()
        + ci.iter()
            .zip(mu_i)
            .map(|(c, m)| m * c.max(0.0))
            .sum::<f64>()
}
