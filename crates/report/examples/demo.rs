//! Writes a report of two made-up designs with every figure into the directory given as the
//! first argument (default `target/report-demo`): a look at the figures without a robot.
//!
//! `cargo run --release -p artisan-report --example demo -- /tmp/demo`

use artisan_report::*;

fn design(name: &str, k: f64) -> DesignFigureData {
    let mut positions = Vec::new();
    for j in 0..9 {
        for i in 0..9 {
            let x = [-0.8 + 0.2 * i as f64, -0.8 + 0.2 * j as f64];
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            if !(0.25..=0.85).contains(&r) {
                continue;
            }
            let radial = x[1].atan2(x[0]);
            let e = |a: f64, b: f64, t: f64| {
                Some(Ellipse2 {
                    semi_axes: [a, b],
                    angle: t,
                })
            };
            let a = k * (10.0 + 4.0 / r);
            positions.push(PositionSample {
                x,
                ellipse_max: e(a, 0.4 * a, radial),
                ellipse_min: e(0.7 * a, 0.35 * a, radial + 0.2),
                a_min: Some(12.0 / k * (1.0 - r)),
                sigma_min_e0: Some(8.0 / k * (1.0 - r)),
                kappa_e0: Some(if r > 0.8 {
                    f64::INFINITY
                } else {
                    1.0 + 4.0 * r * k
                }),
                cannot_hold: x[0] > 0.6 && k > 1.0,
            });
        }
    }
    DesignFigureData {
        name: name.into(),
        stick_postures: vec![
            vec![[0.0, 0.0], [0.3, 0.3], [0.7, 0.2]],
            vec![[0.0, 0.0], [-0.2, 0.35], [-0.6, 0.1]],
        ],
        positions,
        selection: "made up".into(),
    }
}

fn main() -> Result<()> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "target/report-demo".into());
    let designs = [design("baseline", 1.5), design("optimized", 1.0)];
    let dist = |m: &str, u: &str, s: f64| MetricDistribution {
        metric: m.into(),
        unit: u.into(),
        designs: [("baseline", 1.5), ("optimized", 1.0)]
            .iter()
            .map(|(n, k)| DesignDistribution {
                design: n.to_string(),
                samples: Samples::Weighted(
                    (1..200)
                        .map(|i| (s * k * (i as f64).powf(1.5), 1.0))
                        .collect(),
                ),
                infinite_fraction: 0.0,
            })
            .collect(),
    };
    let history = OptimizationHistory {
        steps: [
            "1: inertia (C1)",
            "2: acceleration (C2, C3)",
            "3: overall (C)",
        ]
        .iter()
        .enumerate()
        .map(|(s, name)| StepHistory {
            name: name.to_string(),
            iterations: (0..=(6 + 3 * s))
                .map(|k| IterationRow {
                    iter: k,
                    cost: 1.0 + 1.0 / (1.0 + k as f64),
                    violation: if k > 3 {
                        0.0
                    } else {
                        0.1f64.powi(k as i32 + 1)
                    },
                    kkt: 0.3f64.powi(2 * k as i32),
                })
                .collect(),
        })
        .collect(),
    };
    let report = Report {
        title: "Demo: baseline against optimized".into(),
        summary: "Made-up numbers that exercise every figure.".into(),
        designs: vec!["baseline".into(), "optimized".into()],
        parameters: vec![ParameterRow {
            name: "link 2 length".into(),
            unit: "m".into(),
            before: 0.45,
            after: 0.38,
            bounds: Some((0.2, 0.6)),
        }],
        statistics: Vec::new(),
        statistics_note: String::new(),
        tables: Vec::new(),
        figures: vec![
            inertia_figure(&designs)?.0,
            acceleration_figure(&designs, AccelerationMeasure::AMin)?.0,
            conditioning_figure(&designs)?,
            optimization_figure(&history)?,
            distribution_figure(&[dist("norm_Lambda", "kg", 1.0), dist("a_min", "m/s²", 0.01)])?,
        ],
        settings: vec![("demo".into(), "yes".into())],
        command: "cargo run --release -p artisan-report --example demo".into(),
    };
    for p in write_report(std::path::Path::new(&dir), &report)? {
        println!("{}", p.display());
    }
    Ok(())
}
