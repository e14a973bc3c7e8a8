//! Hock–Schittkowski test problems (W. Hock, K. Schittkowski, "Test Examples
//! for Nonlinear Programming Codes", 1981), shared by tests and benchmarks.
//!
//! Inequalities are transcribed in the book's form `g(x) ≥ 0`; the
//! [`Problem`] implementation passes `c_I = −g ≤ 0` to the solver.

use crate::Problem;

type Fun = fn(&[f64]) -> f64;
type VecFun = fn(&[f64], &mut [f64]);

/// A test problem with exact derivatives and reference data.
#[derive(Clone)]
pub struct TestProblem {
    /// Name, e.g. `"HS071"`.
    pub name: &'static str,
    /// Number of variables.
    pub n: usize,
    /// Number of equalities `h(x) = 0`.
    pub m_eq: usize,
    /// Number of inequalities `g(x) ≥ 0`.
    pub m_ineq: usize,
    /// Standard start point.
    pub x0: Vec<f64>,
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// Known optimal objective value.
    pub f_opt: f64,
    /// Known (approximate) optimal point.
    pub x_opt: Vec<f64>,
    /// Objective evaluations of SciPy SLSQP (default settings) from `x0`.
    pub slsqp_nfev: usize,
    f: Fun,
    grad: VecFun,
    h: VecFun,
    jh: VecFun,
    g: VecFun,
    jg: VecFun,
}

fn none(_: &[f64], _: &mut [f64]) {}

impl Problem for TestProblem {
    fn dim(&self) -> usize {
        self.n
    }
    fn num_eq(&self) -> usize {
        self.m_eq
    }
    fn num_ineq(&self) -> usize {
        self.m_ineq
    }
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&self.lower);
        upper.copy_from_slice(&self.upper);
    }
    fn objective(&self, x: &[f64]) -> f64 {
        (self.f)(x)
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        (self.grad)(x, grad)
    }
    fn eq_constraints(&self, x: &[f64], c: &mut [f64]) {
        (self.h)(x, c)
    }
    fn eq_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        (self.jh)(x, jac)
    }
    fn ineq_constraints(&self, x: &[f64], c: &mut [f64]) {
        (self.g)(x, c);
        c.iter_mut().for_each(|v| *v = -*v);
    }
    fn ineq_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        (self.jg)(x, jac);
        jac.iter_mut().for_each(|v| *v = -*v);
    }
}

const INF: f64 = f64::INFINITY;

fn free(n: usize) -> (Vec<f64>, Vec<f64>) {
    (vec![-INF; n], vec![INF; n])
}

/// HS006: min (1−x1)² s.t. 10(x2 − x1²) = 0. f* = 0 at (1, 1).
pub fn hs006() -> TestProblem {
    let (lower, upper) = free(2);
    TestProblem {
        name: "HS006",
        n: 2,
        m_eq: 1,
        m_ineq: 0,
        x0: vec![-1.2, 1.0],
        lower,
        upper,
        f_opt: 0.0,
        x_opt: vec![1.0, 1.0],
        slsqp_nfev: 11,
        f: |x| (1.0 - x[0]).powi(2),
        grad: |x, g| {
            g[0] = -2.0 * (1.0 - x[0]);
            g[1] = 0.0;
        },
        h: |x, c| c[0] = 10.0 * (x[1] - x[0] * x[0]),
        jh: |x, j| {
            j[0] = -20.0 * x[0];
            j[1] = 10.0;
        },
        g: none,
        jg: none,
    }
}

/// HS007: min ln(1+x1²) − x2 s.t. (1+x1²)² + x2² − 4 = 0. f* = −√3.
pub fn hs007() -> TestProblem {
    let (lower, upper) = free(2);
    TestProblem {
        name: "HS007",
        n: 2,
        m_eq: 1,
        m_ineq: 0,
        x0: vec![2.0, 2.0],
        lower,
        upper,
        f_opt: -3f64.sqrt(),
        x_opt: vec![0.0, 3f64.sqrt()],
        slsqp_nfev: 12,
        f: |x| (1.0 + x[0] * x[0]).ln() - x[1],
        grad: |x, g| {
            g[0] = 2.0 * x[0] / (1.0 + x[0] * x[0]);
            g[1] = -1.0;
        },
        h: |x, c| c[0] = (1.0 + x[0] * x[0]).powi(2) + x[1] * x[1] - 4.0,
        jh: |x, j| {
            j[0] = 4.0 * x[0] * (1.0 + x[0] * x[0]);
            j[1] = 2.0 * x[1];
        },
        g: none,
        jg: none,
    }
}

/// HS010: min x1 − x2 s.t. −3x1² + 2x1x2 − x2² + 1 ≥ 0. f* = −1 at (0, 1).
pub fn hs010() -> TestProblem {
    let (lower, upper) = free(2);
    TestProblem {
        name: "HS010",
        n: 2,
        m_eq: 0,
        m_ineq: 1,
        x0: vec![-10.0, 10.0],
        lower,
        upper,
        f_opt: -1.0,
        x_opt: vec![0.0, 1.0],
        slsqp_nfev: 12,
        f: |x| x[0] - x[1],
        grad: |_, g| {
            g[0] = 1.0;
            g[1] = -1.0;
        },
        h: none,
        jh: none,
        g: |x, c| c[0] = -3.0 * x[0] * x[0] + 2.0 * x[0] * x[1] - x[1] * x[1] + 1.0,
        jg: |x, j| {
            j[0] = -6.0 * x[0] + 2.0 * x[1];
            j[1] = 2.0 * x[0] - 2.0 * x[1];
        },
    }
}

/// HS021: min 0.01x1² + x2² − 100 s.t. 10x1 − x2 − 10 ≥ 0, 2 ≤ x1 ≤ 50,
/// −50 ≤ x2 ≤ 50. f* = −99.96 at (2, 0).
pub fn hs021() -> TestProblem {
    TestProblem {
        name: "HS021",
        n: 2,
        m_eq: 0,
        m_ineq: 1,
        x0: vec![-1.0, -1.0],
        lower: vec![2.0, -50.0],
        upper: vec![50.0, 50.0],
        f_opt: -99.96,
        x_opt: vec![2.0, 0.0],
        slsqp_nfev: 3,
        f: |x| 0.01 * x[0] * x[0] + x[1] * x[1] - 100.0,
        grad: |x, g| {
            g[0] = 0.02 * x[0];
            g[1] = 2.0 * x[1];
        },
        h: none,
        jh: none,
        g: |x, c| c[0] = 10.0 * x[0] - x[1] - 10.0,
        jg: |_, j| {
            j[0] = 10.0;
            j[1] = -1.0;
        },
    }
}

/// HS028: min (x1+x2)² + (x2+x3)² s.t. x1 + 2x2 + 3x3 − 1 = 0. f* = 0.
pub fn hs028() -> TestProblem {
    let (lower, upper) = free(3);
    TestProblem {
        name: "HS028",
        n: 3,
        m_eq: 1,
        m_ineq: 0,
        x0: vec![-4.0, 1.0, 1.0],
        lower,
        upper,
        f_opt: 0.0,
        x_opt: vec![0.5, -0.5, 0.5],
        slsqp_nfev: 5,
        f: |x| (x[0] + x[1]).powi(2) + (x[1] + x[2]).powi(2),
        grad: |x, g| {
            g[0] = 2.0 * (x[0] + x[1]);
            g[1] = 2.0 * (x[0] + x[1]) + 2.0 * (x[1] + x[2]);
            g[2] = 2.0 * (x[1] + x[2]);
        },
        h: |x, c| c[0] = x[0] + 2.0 * x[1] + 3.0 * x[2] - 1.0,
        jh: |_, j| {
            j[0] = 1.0;
            j[1] = 2.0;
            j[2] = 3.0;
        },
        g: none,
        jg: none,
    }
}

/// HS035: min 9 − 8x1 − 6x2 − 4x3 + 2x1² + 2x2² + x3² + 2x1x2 + 2x1x3
/// s.t. 3 − x1 − x2 − 2x3 ≥ 0, x ≥ 0. f* = 1/9 at (4/3, 7/9, 4/9).
pub fn hs035() -> TestProblem {
    TestProblem {
        name: "HS035",
        n: 3,
        m_eq: 0,
        m_ineq: 1,
        x0: vec![0.5, 0.5, 0.5],
        lower: vec![0.0; 3],
        upper: vec![INF; 3],
        f_opt: 1.0 / 9.0,
        x_opt: vec![4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0],
        slsqp_nfev: 7,
        f: |x| {
            9.0 - 8.0 * x[0] - 6.0 * x[1] - 4.0 * x[2]
                + 2.0 * x[0] * x[0]
                + 2.0 * x[1] * x[1]
                + x[2] * x[2]
                + 2.0 * x[0] * x[1]
                + 2.0 * x[0] * x[2]
        },
        grad: |x, g| {
            g[0] = -8.0 + 4.0 * x[0] + 2.0 * x[1] + 2.0 * x[2];
            g[1] = -6.0 + 4.0 * x[1] + 2.0 * x[0];
            g[2] = -4.0 + 2.0 * x[2] + 2.0 * x[0];
        },
        h: none,
        jh: none,
        g: |x, c| c[0] = 3.0 - x[0] - x[1] - 2.0 * x[2],
        jg: |_, j| {
            j[0] = -1.0;
            j[1] = -1.0;
            j[2] = -2.0;
        },
    }
}

/// HS039: min −x1 s.t. x2 − x1³ − x3² = 0, x1² − x2 − x4² = 0. f* = −1.
pub fn hs039() -> TestProblem {
    let (lower, upper) = free(4);
    TestProblem {
        name: "HS039",
        n: 4,
        m_eq: 2,
        m_ineq: 0,
        x0: vec![2.0; 4],
        lower,
        upper,
        f_opt: -1.0,
        x_opt: vec![1.0, 1.0, 0.0, 0.0],
        slsqp_nfev: 13,
        f: |x| -x[0],
        grad: |_, g| {
            g.fill(0.0);
            g[0] = -1.0;
        },
        h: |x, c| {
            c[0] = x[1] - x[0].powi(3) - x[2] * x[2];
            c[1] = x[0] * x[0] - x[1] - x[3] * x[3];
        },
        jh: |x, j| {
            j[..4].copy_from_slice(&[-3.0 * x[0] * x[0], 1.0, -2.0 * x[2], 0.0]);
            j[4..].copy_from_slice(&[2.0 * x[0], -1.0, 0.0, -2.0 * x[3]]);
        },
        g: none,
        jg: none,
    }
}

/// HS040: min −x1x2x3x4 s.t. x1³ + x2² − 1 = 0, x1²x4 − x3 = 0, x4² − x2 = 0.
/// f* = −0.25.
pub fn hs040() -> TestProblem {
    let (lower, upper) = free(4);
    TestProblem {
        name: "HS040",
        n: 4,
        m_eq: 3,
        m_ineq: 0,
        x0: vec![0.8; 4],
        lower,
        upper,
        f_opt: -0.25,
        x_opt: vec![
            2f64.powf(-1.0 / 3.0),
            2f64.powf(-0.5),
            2f64.powf(-11.0 / 12.0),
            2f64.powf(-0.25),
        ],
        slsqp_nfev: 6,
        f: |x| -x[0] * x[1] * x[2] * x[3],
        grad: |x, g| {
            g[0] = -x[1] * x[2] * x[3];
            g[1] = -x[0] * x[2] * x[3];
            g[2] = -x[0] * x[1] * x[3];
            g[3] = -x[0] * x[1] * x[2];
        },
        h: |x, c| {
            c[0] = x[0].powi(3) + x[1] * x[1] - 1.0;
            c[1] = x[0] * x[0] * x[3] - x[2];
            c[2] = x[3] * x[3] - x[1];
        },
        jh: |x, j| {
            j[..4].copy_from_slice(&[3.0 * x[0] * x[0], 2.0 * x[1], 0.0, 0.0]);
            j[4..8].copy_from_slice(&[2.0 * x[0] * x[3], 0.0, -1.0, x[0] * x[0]]);
            j[8..].copy_from_slice(&[0.0, -1.0, 0.0, 2.0 * x[3]]);
        },
        g: none,
        jg: none,
    }
}

/// HS043 (Rosen–Suzuki): min x1² + x2² + 2x3² + x4² − 5x1 − 5x2 − 21x3 + 7x4
/// s.t. three quadratic inequalities. f* = −44 at (0, 1, 2, −1).
pub fn hs043() -> TestProblem {
    let (lower, upper) = free(4);
    TestProblem {
        name: "HS043",
        n: 4,
        m_eq: 0,
        m_ineq: 3,
        x0: vec![0.0; 4],
        lower,
        upper,
        f_opt: -44.0,
        x_opt: vec![0.0, 1.0, 2.0, -1.0],
        slsqp_nfev: 12,
        f: |x| {
            x[0] * x[0] + x[1] * x[1] + 2.0 * x[2] * x[2] + x[3] * x[3]
                - 5.0 * x[0]
                - 5.0 * x[1]
                - 21.0 * x[2]
                + 7.0 * x[3]
        },
        grad: |x, g| {
            g[0] = 2.0 * x[0] - 5.0;
            g[1] = 2.0 * x[1] - 5.0;
            g[2] = 4.0 * x[2] - 21.0;
            g[3] = 2.0 * x[3] + 7.0;
        },
        h: none,
        jh: none,
        g: |x, c| {
            let s: f64 = x.iter().map(|v| v * v).sum();
            c[0] = 8.0 - s - x[0] + x[1] - x[2] + x[3];
            c[1] = 10.0 - x[0] * x[0] - 2.0 * x[1] * x[1] - x[2] * x[2] - 2.0 * x[3] * x[3]
                + x[0]
                + x[3];
            c[2] = 5.0 - 2.0 * x[0] * x[0] - x[1] * x[1] - x[2] * x[2] - 2.0 * x[0] + x[1] + x[3];
        },
        jg: |x, j| {
            j[..4].copy_from_slice(&[
                -2.0 * x[0] - 1.0,
                -2.0 * x[1] + 1.0,
                -2.0 * x[2] - 1.0,
                -2.0 * x[3] + 1.0,
            ]);
            j[4..8].copy_from_slice(&[
                -2.0 * x[0] + 1.0,
                -4.0 * x[1],
                -2.0 * x[2],
                -4.0 * x[3] + 1.0,
            ]);
            j[8..].copy_from_slice(&[-4.0 * x[0] - 2.0, -2.0 * x[1] + 1.0, -2.0 * x[2], 1.0]);
        },
    }
}

/// HS048: min (x1−1)² + (x2−x3)² + (x4−x5)² s.t. Σx − 5 = 0,
/// x3 − 2(x4+x5) + 3 = 0. f* = 0 at (1, …, 1).
pub fn hs048() -> TestProblem {
    let (lower, upper) = free(5);
    TestProblem {
        name: "HS048",
        n: 5,
        m_eq: 2,
        m_ineq: 0,
        x0: vec![3.0, 5.0, -3.0, 2.0, -2.0],
        lower,
        upper,
        f_opt: 0.0,
        x_opt: vec![1.0; 5],
        slsqp_nfev: 7,
        f: |x| (x[0] - 1.0).powi(2) + (x[1] - x[2]).powi(2) + (x[3] - x[4]).powi(2),
        grad: |x, g| {
            g[0] = 2.0 * (x[0] - 1.0);
            g[1] = 2.0 * (x[1] - x[2]);
            g[2] = -2.0 * (x[1] - x[2]);
            g[3] = 2.0 * (x[3] - x[4]);
            g[4] = -2.0 * (x[3] - x[4]);
        },
        h: |x, c| {
            c[0] = x.iter().sum::<f64>() - 5.0;
            c[1] = x[2] - 2.0 * (x[3] + x[4]) + 3.0;
        },
        jh: |_, j| {
            j[..5].fill(1.0);
            j[5..].copy_from_slice(&[0.0, 0.0, 1.0, -2.0, -2.0]);
        },
        g: none,
        jg: none,
    }
}

/// HS071: min x1x4(x1+x2+x3) + x3 s.t. x1x2x3x4 − 25 ≥ 0, Σx² − 40 = 0,
/// 1 ≤ x ≤ 5. f* = 17.0140173.
pub fn hs071() -> TestProblem {
    TestProblem {
        name: "HS071",
        n: 4,
        m_eq: 1,
        m_ineq: 1,
        x0: vec![1.0, 5.0, 5.0, 1.0],
        lower: vec![1.0; 4],
        upper: vec![5.0; 4],
        f_opt: 17.014017289,
        x_opt: vec![1.0, 4.742_999_64, 3.821_149_98, 1.379_408_29],
        slsqp_nfev: 5,
        f: |x| x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
        grad: |x, g| {
            g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
            g[1] = x[0] * x[3];
            g[2] = x[0] * x[3] + 1.0;
            g[3] = x[0] * (x[0] + x[1] + x[2]);
        },
        h: |x, c| c[0] = x.iter().map(|v| v * v).sum::<f64>() - 40.0,
        jh: |x, j| {
            for k in 0..4 {
                j[k] = 2.0 * x[k];
            }
        },
        g: |x, c| c[0] = x[0] * x[1] * x[2] * x[3] - 25.0,
        jg: |x, j| {
            j[0] = x[1] * x[2] * x[3];
            j[1] = x[0] * x[2] * x[3];
            j[2] = x[0] * x[1] * x[3];
            j[3] = x[0] * x[1] * x[2];
        },
    }
}

/// HS076: min x1² + 0.5x2² + x3² + 0.5x4² − x1x3 + x3x4 − x1 − 3x2 + x3 − x4
/// s.t. three linear inequalities, x ≥ 0. f* = −4.6818182.
pub fn hs076() -> TestProblem {
    TestProblem {
        name: "HS076",
        n: 4,
        m_eq: 0,
        m_ineq: 3,
        x0: vec![0.5; 4],
        lower: vec![0.0; 4],
        upper: vec![INF; 4],
        f_opt: -4.681_818_181_8,
        x_opt: vec![0.272_727_3, 2.090_909_1, 0.0, 0.545_454_5],
        slsqp_nfev: 6,
        f: |x| {
            x[0] * x[0] + 0.5 * x[1] * x[1] + x[2] * x[2] + 0.5 * x[3] * x[3] - x[0] * x[2]
                + x[2] * x[3]
                - x[0]
                - 3.0 * x[1]
                + x[2]
                - x[3]
        },
        grad: |x, g| {
            g[0] = 2.0 * x[0] - x[2] - 1.0;
            g[1] = x[1] - 3.0;
            g[2] = 2.0 * x[2] - x[0] + x[3] + 1.0;
            g[3] = x[3] + x[2] - 1.0;
        },
        h: none,
        jh: none,
        g: |x, c| {
            c[0] = 5.0 - x[0] - 2.0 * x[1] - x[2] - x[3];
            c[1] = 4.0 - 3.0 * x[0] - x[1] - 2.0 * x[2] + x[3];
            c[2] = x[1] + 4.0 * x[2] - 1.5;
        },
        jg: |_, j| {
            j[..4].copy_from_slice(&[-1.0, -2.0, -1.0, -1.0]);
            j[4..8].copy_from_slice(&[-3.0, -1.0, -2.0, 1.0]);
            j[8..].copy_from_slice(&[0.0, 1.0, 4.0, 0.0]);
        },
    }
}

/// HS100: min (x1−10)² + 5(x2−12)² + x3⁴ + 3(x4−11)² + 10x5⁶ + 7x6² + x7⁴
/// − 4x6x7 − 10x6 − 8x7 s.t. four nonlinear inequalities. f* = 680.6300573.
pub fn hs100() -> TestProblem {
    let (lower, upper) = free(7);
    TestProblem {
        name: "HS100",
        n: 7,
        m_eq: 0,
        m_ineq: 4,
        x0: vec![1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0],
        lower,
        upper,
        f_opt: 680.630_057_374_4,
        x_opt: vec![
            2.330_499,
            1.951_372,
            -0.477_541_4,
            4.365_726,
            -0.624_487_0,
            1.038_131,
            1.594_227,
        ],
        slsqp_nfev: 20,
        f: |x| {
            (x[0] - 10.0).powi(2)
                + 5.0 * (x[1] - 12.0).powi(2)
                + x[2].powi(4)
                + 3.0 * (x[3] - 11.0).powi(2)
                + 10.0 * x[4].powi(6)
                + 7.0 * x[5] * x[5]
                + x[6].powi(4)
                - 4.0 * x[5] * x[6]
                - 10.0 * x[5]
                - 8.0 * x[6]
        },
        grad: |x, g| {
            g[0] = 2.0 * (x[0] - 10.0);
            g[1] = 10.0 * (x[1] - 12.0);
            g[2] = 4.0 * x[2].powi(3);
            g[3] = 6.0 * (x[3] - 11.0);
            g[4] = 60.0 * x[4].powi(5);
            g[5] = 14.0 * x[5] - 4.0 * x[6] - 10.0;
            g[6] = 4.0 * x[6].powi(3) - 4.0 * x[5] - 8.0;
        },
        h: none,
        jh: none,
        g: |x, c| {
            c[0] = 127.0
                - 2.0 * x[0] * x[0]
                - 3.0 * x[1].powi(4)
                - x[2]
                - 4.0 * x[3] * x[3]
                - 5.0 * x[4];
            c[1] = 282.0 - 7.0 * x[0] - 3.0 * x[1] - 10.0 * x[2] * x[2] - x[3] + x[4];
            c[2] = 196.0 - 23.0 * x[0] - x[1] * x[1] - 6.0 * x[5] * x[5] + 8.0 * x[6];
            c[3] = -4.0 * x[0] * x[0] - x[1] * x[1] + 3.0 * x[0] * x[1]
                - 2.0 * x[2] * x[2]
                - 5.0 * x[5]
                + 11.0 * x[6];
        },
        jg: |x, j| {
            j.fill(0.0);
            j[0] = -4.0 * x[0];
            j[1] = -12.0 * x[1].powi(3);
            j[2] = -1.0;
            j[3] = -8.0 * x[3];
            j[4] = -5.0;
            j[7] = -7.0;
            j[7 + 1] = -3.0;
            j[7 + 2] = -20.0 * x[2];
            j[7 + 3] = -1.0;
            j[7 + 4] = 1.0;
            j[14] = -23.0;
            j[14 + 1] = -2.0 * x[1];
            j[14 + 5] = -12.0 * x[5];
            j[14 + 6] = 8.0;
            j[21] = -8.0 * x[0] + 3.0 * x[1];
            j[21 + 1] = -2.0 * x[1] + 3.0 * x[0];
            j[21 + 2] = -4.0 * x[2];
            j[21 + 5] = -5.0;
            j[21 + 6] = 11.0;
        },
    }
}

/// HS113 (Wong No. 2): ten variables, quadratic objective, three linear and
/// five quadratic inequalities. f* = 24.3062091.
pub fn hs113() -> TestProblem {
    let (lower, upper) = free(10);
    TestProblem {
        name: "HS113",
        n: 10,
        m_eq: 0,
        m_ineq: 8,
        x0: vec![2.0, 3.0, 5.0, 5.0, 1.0, 2.0, 7.0, 3.0, 6.0, 10.0],
        lower,
        upper,
        f_opt: 24.306_209_068_2,
        x_opt: vec![
            2.171_996,
            2.363_683,
            8.773_926,
            5.095_984,
            0.990_654_8,
            1.430_574,
            1.321_644,
            9.828_726,
            8.280_092,
            8.375_927,
        ],
        slsqp_nfev: 15,
        f: |x| {
            x[0] * x[0] + x[1] * x[1] + x[0] * x[1] - 14.0 * x[0] - 16.0 * x[1]
                + (x[2] - 10.0).powi(2)
                + 4.0 * (x[3] - 5.0).powi(2)
                + (x[4] - 3.0).powi(2)
                + 2.0 * (x[5] - 1.0).powi(2)
                + 5.0 * x[6] * x[6]
                + 7.0 * (x[7] - 11.0).powi(2)
                + 2.0 * (x[8] - 10.0).powi(2)
                + (x[9] - 7.0).powi(2)
                + 45.0
        },
        grad: |x, g| {
            g[0] = 2.0 * x[0] + x[1] - 14.0;
            g[1] = 2.0 * x[1] + x[0] - 16.0;
            g[2] = 2.0 * (x[2] - 10.0);
            g[3] = 8.0 * (x[3] - 5.0);
            g[4] = 2.0 * (x[4] - 3.0);
            g[5] = 4.0 * (x[5] - 1.0);
            g[6] = 10.0 * x[6];
            g[7] = 14.0 * (x[7] - 11.0);
            g[8] = 4.0 * (x[8] - 10.0);
            g[9] = 2.0 * (x[9] - 7.0);
        },
        h: none,
        jh: none,
        g: |x, c| {
            c[0] = 105.0 - 4.0 * x[0] - 5.0 * x[1] + 3.0 * x[6] - 9.0 * x[7];
            c[1] = -10.0 * x[0] + 8.0 * x[1] + 17.0 * x[6] - 2.0 * x[7];
            c[2] = 8.0 * x[0] - 2.0 * x[1] - 5.0 * x[8] + 2.0 * x[9] + 12.0;
            c[3] = -3.0 * (x[0] - 2.0).powi(2) - 4.0 * (x[1] - 3.0).powi(2) - 2.0 * x[2] * x[2]
                + 7.0 * x[3]
                + 120.0;
            c[4] = -5.0 * x[0] * x[0] - 8.0 * x[1] - (x[2] - 6.0).powi(2) + 2.0 * x[3] + 40.0;
            c[5] = -0.5 * (x[0] - 8.0).powi(2) - 2.0 * (x[1] - 4.0).powi(2) - 3.0 * x[4] * x[4]
                + x[5]
                + 30.0;
            c[6] = -x[0] * x[0] - 2.0 * (x[1] - 2.0).powi(2) + 2.0 * x[0] * x[1] - 14.0 * x[4]
                + 6.0 * x[5];
            c[7] = 3.0 * x[0] - 6.0 * x[1] - 12.0 * (x[8] - 8.0).powi(2) + 7.0 * x[9];
        },
        jg: |x, j| {
            j.fill(0.0);
            let r = |i: usize, k: usize| i * 10 + k;
            j[r(0, 0)] = -4.0;
            j[r(0, 1)] = -5.0;
            j[r(0, 6)] = 3.0;
            j[r(0, 7)] = -9.0;
            j[r(1, 0)] = -10.0;
            j[r(1, 1)] = 8.0;
            j[r(1, 6)] = 17.0;
            j[r(1, 7)] = -2.0;
            j[r(2, 0)] = 8.0;
            j[r(2, 1)] = -2.0;
            j[r(2, 8)] = -5.0;
            j[r(2, 9)] = 2.0;
            j[r(3, 0)] = -6.0 * (x[0] - 2.0);
            j[r(3, 1)] = -8.0 * (x[1] - 3.0);
            j[r(3, 2)] = -4.0 * x[2];
            j[r(3, 3)] = 7.0;
            j[r(4, 0)] = -10.0 * x[0];
            j[r(4, 1)] = -8.0;
            j[r(4, 2)] = -2.0 * (x[2] - 6.0);
            j[r(4, 3)] = 2.0;
            j[r(5, 0)] = -(x[0] - 8.0);
            j[r(5, 1)] = -4.0 * (x[1] - 4.0);
            j[r(5, 4)] = -6.0 * x[4];
            j[r(5, 5)] = 1.0;
            j[r(6, 0)] = -2.0 * x[0] + 2.0 * x[1];
            j[r(6, 1)] = -4.0 * (x[1] - 2.0) + 2.0 * x[0];
            j[r(6, 4)] = -14.0;
            j[r(6, 5)] = 6.0;
            j[r(7, 0)] = 3.0;
            j[r(7, 1)] = -6.0;
            j[r(7, 8)] = -24.0 * (x[8] - 8.0);
            j[r(7, 9)] = 7.0;
        },
    }
}

/// All fourteen Hock–Schittkowski problems of the test set.
pub fn all() -> Vec<TestProblem> {
    vec![
        hs006(),
        hs007(),
        hs010(),
        hs021(),
        hs028(),
        hs035(),
        hs039(),
        hs040(),
        hs043(),
        hs048(),
        hs071(),
        hs076(),
        hs100(),
        hs113(),
    ]
}
