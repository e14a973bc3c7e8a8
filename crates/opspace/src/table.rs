//! The table of scalar metrics: for each, its name (JSON key, table row, design-file name),
//! unit (m = 3), the [`Request`] groups it needs, a one-line description, and how its value is
//! read from an evaluated [`Metrics`] buffer in any scalar.
//!
//! Every consumer reads this table: the `metrics` JSON writer, the `analyze` table and JSON
//! units, the workspace integrand (one output per entry, in this order), the design study's
//! evaluator, and the test that checks the README's metric table.

use crate::{Metrics, Request};
use artisan_dynamics::Scalar;

/// One scalar metric of a configuration: an entry of [`METRICS`].
///
/// # Adding a metric
///
/// A metric is one entry of the `metric_table!` list in `crates/opspace/src/table.rs`; the
/// `metrics` JSON, the `analyze` table, the workspace integrand and the design files take it
/// from there. The entry of `a_min_v` reads:
///
/// ```text
/// /// a_min at maximum velocity, worst sign vector.
/// AMinV {
///     name: "a_min_v",
///     unit: "m/s²",
///     needs: [polytope_velocity],
///     value: |m| m.a_min_v,
/// },
/// ```
///
/// The doc line becomes [`MetricDef::doc`] (and the README row's meaning), `AMinV` the
/// [`MetricId`] variant, `needs` the [`Request`] fields that make [`evaluate`](crate::evaluate)
/// compute the value, and `value` the expression that reads it from the buffer `m`
/// (`&Metrics<T, M>`). A new metric also needs its row in the README's metric table (a test
/// compares the two).
///
/// ```
/// use artisan_opspace::{metric, MetricId, METRICS};
///
/// let d = metric("a_min_v").unwrap();
/// assert_eq!((d.id, d.unit), (MetricId::AMinV, "m/s²"));
/// assert!(d.needs.polytope_velocity);
/// assert_eq!(METRICS[MetricId::AMinV as usize].name, "a_min_v");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricDef {
    /// Its identifier (`METRICS[id as usize]` is this entry).
    pub id: MetricId,
    /// Name: JSON key, table row, design-file metric.
    pub name: &'static str,
    /// Unit for a position task (m = 3).
    pub unit: &'static str,
    /// The groups [`evaluate`](crate::evaluate) must be asked for to compute it.
    pub needs: Request,
    /// What it is, in one line.
    pub doc: &'static str,
}

impl MetricDef {
    /// Its value in an evaluated buffer.
    #[inline]
    pub fn value<T: Scalar, const M: usize>(&self, m: &Metrics<T, M>) -> T {
        self.id.value(m)
    }

    /// Whether an evaluation that computed `done` ([`Metrics::computed`]) computed it.
    pub fn computed(&self, done: &Request) -> bool {
        contains(done, &self.needs)
    }
}

/// The entry of metric `name`, if there is one.
pub fn metric(name: &str) -> Option<&'static MetricDef> {
    METRICS.iter().find(|d| d.name == name)
}

/// No group.
const NONE: Request = Request {
    conditioning: false,
    lambda: false,
    spectrum: false,
    ellipsoid: false,
    jbar: false,
    mu: false,
    accel: false,
    velocity: false,
    polytope: false,
    polytope_velocity: false,
    manipulability: false,
    cost: false,
};

/// Every group of `a` and of `b`.
pub const fn union(a: Request, b: Request) -> Request {
    let Request {
        conditioning,
        lambda,
        spectrum,
        ellipsoid,
        jbar,
        mu,
        accel,
        velocity,
        polytope,
        polytope_velocity,
        manipulability,
        cost,
    } = b;
    Request {
        conditioning: a.conditioning | conditioning,
        lambda: a.lambda | lambda,
        spectrum: a.spectrum | spectrum,
        ellipsoid: a.ellipsoid | ellipsoid,
        jbar: a.jbar | jbar,
        mu: a.mu | mu,
        accel: a.accel | accel,
        velocity: a.velocity | velocity,
        polytope: a.polytope | polytope,
        polytope_velocity: a.polytope_velocity | polytope_velocity,
        manipulability: a.manipulability | manipulability,
        cost: a.cost | cost,
    }
}

/// Whether `a` has every group of `b`.
fn contains(a: &Request, b: &Request) -> bool {
    union(*a, *b) == *a
}

/// The union of the needs of every metric: what the whole table needs (no μ, no J̄, no
/// eigenvectors).
pub const METRICS_REQUEST: Request = {
    let mut r = NONE;
    let mut k = 0;
    while k < METRICS.len() {
        r = union(r, METRICS[k].needs);
        k += 1;
    }
    r
};

macro_rules! metric_table {
    ($(
        $(#[doc = $doc:literal])+
        $id:ident {
            name: $name:literal,
            unit: $unit:literal,
            needs: [$($flag:ident),+ $(,)?],
            value: |$m:ident| $value:expr $(,)?
        }
    ),+ $(,)?) => {
        /// A scalar metric; [`METRICS`] holds its entry at index `id as usize`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum MetricId {
            $($(#[doc = $doc])+ $id,)+
        }

        /// Every scalar metric, in the order of [`MetricId`].
        pub const METRICS: [MetricDef; [$(MetricId::$id),+].len()] = [$(
            MetricDef {
                id: MetricId::$id,
                name: $name,
                unit: $unit,
                needs: Request { $($flag: true,)+ ..NONE },
                doc: concat!($($doc),+).trim_ascii(),
            },
        )+];

        /// Every metric's value in an evaluated buffer, in table order, into the first
        /// `METRICS.len()` entries of `out` (one store per metric, no lookup).
        #[inline]
        pub fn write_values<T: Scalar, const M: usize>(m: &Metrics<T, M>, out: &mut [T]) {
            let out = &mut out[..METRICS.len()];
            $(out[MetricId::$id as usize] = {
                let $m = m;
                $value
            };)+
        }

        impl MetricId {
            /// Its value in an evaluated buffer, in any scalar.
            #[inline]
            pub fn value<T: Scalar, const M: usize>(self, m: &Metrics<T, M>) -> T {
                match self {
                    $(MetricId::$id => {
                        let $m = m;
                        $value
                    })+
                }
            }
        }
    };
}

impl MetricId {
    /// Its entry of [`METRICS`].
    pub fn def(self) -> &'static MetricDef {
        &METRICS[self as usize]
    }
}

metric_table! {
    /// ‖Λ‖, the norm of the operational-space inertia.
    NormLambda {
        name: "norm_Lambda",
        unit: "kg",
        needs: [lambda, spectrum],
        value: |m| m.norm_lambda,
    },
    /// κ(Λ).
    KappaLambda {
        name: "kappa_Lambda",
        unit: "1",
        needs: [lambda, spectrum],
        value: |m| m.kappa_lambda,
    },
    /// trace(Λ)/m, the mean effective inertia.
    MeanEffectiveInertia {
        name: "mean_effective_inertia",
        unit: "kg",
        // The spectrum too: a numerically singular Λ⁻¹ is flagged as for ‖Λ‖.
        needs: [lambda, spectrum],
        value: |m| m.mean_effective_inertia,
    },
    /// ‖E0‖, E0 = W E N0 (eq. 18).
    NormE0 {
        name: "norm_E0",
        unit: "m/s²",
        needs: [accel],
        value: |m| m.norm_e0,
    },
    /// κ(E0).
    KappaE0 {
        name: "kappa_E0",
        unit: "1",
        needs: [accel],
        value: |m| m.kappa_e0,
    },
    /// σ_min(E0), the isotropic acceleration bound (ellipsoid).
    SigmaMinE0 {
        name: "sigma_min_E0",
        unit: "m/s²",
        needs: [accel],
        value: |m| m.sigma_e0[0],
    },
    /// ‖Ev‖, Ev = W E Nv (eq. 19).
    NormEv {
        name: "norm_Ev",
        unit: "m/s²",
        needs: [velocity],
        value: |m| m.norm_ev,
    },
    /// κ(Ev).
    KappaEv {
        name: "kappa_Ev",
        unit: "1",
        needs: [velocity],
        value: |m| m.kappa_ev,
    },
    /// Exact minimum available acceleration in every direction at zero velocity (largest ball
    /// about ẍ = 0 in the acceleration zonotope); ≤ 0: cannot hold itself.
    AMin {
        name: "a_min",
        unit: "m/s²",
        needs: [polytope],
        value: |m| m.a_min,
    },
    /// a_min at maximum velocity, worst sign vector.
    AMinV {
        name: "a_min_v",
        unit: "m/s²",
        needs: [polytope_velocity],
        value: |m| m.a_min_v,
    },
    /// κ(WJ), the kinematic condition number.
    KappaJ {
        name: "kappa_J",
        unit: "1",
        needs: [conditioning],
        value: |m| m.kappa_j,
    },
    /// Yoshikawa's dynamic manipulability √det(E Eᵀ).
    Manipulability {
        name: "manipulability",
        unit: "m/(N·m·s²)",
        needs: [manipulability],
        value: |m| m.manipulability,
    },
    /// C1 = ‖Λ‖ + α1 κ(Λ).
    C1 {
        name: "C1",
        unit: "kg",
        needs: [cost],
        value: |m| m.cost_terms[0],
    },
    /// C2 = 1/‖E0‖ + α2 κ(E0).
    C2 {
        name: "C2",
        unit: "s²/m",
        needs: [cost],
        value: |m| m.cost_terms[1],
    },
    /// C3 = 1/‖Ev‖ + α3 κ(Ev).
    C3 {
        name: "C3",
        unit: "s²/m",
        needs: [cost],
        value: |m| m.cost_terms[2],
    },
    /// C = Σ wᵢ Cᵢ, the design cost.
    C {
        name: "C",
        unit: "1",
        needs: [cost],
        value: |m| m.cost,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_index_the_table_and_names_are_unique() {
        for (k, d) in METRICS.iter().enumerate() {
            assert_eq!(d.id as usize, k);
            assert_eq!(d.id.def(), d);
            assert_eq!(metric(d.name), Some(d));
            assert!(!d.doc.is_empty() && !d.doc.starts_with(' '));
        }
        assert_eq!(metric("no such metric"), None);
    }

    #[test]
    fn the_table_needs_no_mu_jbar_or_eigenvectors() {
        let r = METRICS_REQUEST;
        assert!(!r.mu && !r.jbar && !r.ellipsoid);
        assert_eq!(
            Request {
                mu: false,
                jbar: false,
                ellipsoid: false,
                ..Request::all()
            },
            r
        );
        assert!(METRICS[0].computed(&Request::all()));
        assert!(!METRICS[0].computed(&Request::lambda()));
    }

    /// The README's metric table is this table: name, meaning (the doc line) and unit, row
    /// for row.
    #[test]
    fn readme_metric_table_is_the_table() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md");
        let readme = std::fs::read_to_string(path).unwrap();
        let head = "| metric | meaning | unit (m = 3) |\n|---|---|---|\n";
        let start = readme.find(head).expect("the README has a metric table") + head.len();
        let rows: Vec<Vec<String>> = readme[start..]
            .lines()
            .take_while(|l| l.starts_with('|'))
            .map(|l| {
                l.trim_matches('|')
                    .split(" | ")
                    .map(|c| c.trim().to_string())
                    .collect()
            })
            .collect();
        let expected: Vec<Vec<String>> = METRICS
            .iter()
            .map(|d| {
                vec![
                    format!("`{}`", d.name),
                    d.doc.trim_end_matches('.').to_string(),
                    d.unit.to_string(),
                ]
            })
            .collect();
        assert_eq!(rows, expected);
    }
}
