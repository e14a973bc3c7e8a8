//! The figures and the report on a small hand-made case: every SVG is well-formed XML and
//! holds the expected ellipses, circles, crosses and arm segments; the report has no script
//! and every file it references exists.

mod common;

use artisan_report::figures::style;
use artisan_report::*;
use common::*;

fn ellipse(a: f64, b: f64, angle: f64) -> Option<Ellipse2> {
    Some(Ellipse2 {
        semi_axes: [a, b],
        angle,
    })
}

fn sample(x: [f64; 2]) -> PositionSample {
    PositionSample {
        x,
        ellipse_max: None,
        ellipse_min: None,
        a_min: None,
        sigma_min_e0: None,
        kappa_e0: None,
        cannot_hold: false,
    }
}

/// Design A: a 3×3 grid (spacing 0.1 m), 8 max ellipses, 3 min ellipses, 6 circles, 2
/// positions that cannot hold, two postures of 3 and 4 points (2 + 3 segments).
fn design_a() -> DesignFigureData {
    let mut positions = Vec::new();
    for j in 0..3 {
        for i in 0..3 {
            let k = 3 * j + i;
            let mut s = sample([0.1 * i as f64, 0.1 * j as f64]);
            if k != 4 {
                s.ellipse_max = ellipse(4.0 + k as f64, 1.0 + 0.2 * k as f64, 0.3 * k as f64);
            }
            if k < 3 {
                s.ellipse_min = ellipse(2.0, 1.0, 0.0);
            }
            if k < 6 {
                s.a_min = Some(1.0 + k as f64);
                s.sigma_min_e0 = Some(0.5 + k as f64);
                s.kappa_e0 = Some(1.0 + 0.5 * k as f64);
            } else if k < 8 {
                s.a_min = Some(-1.0);
                s.cannot_hold = true;
                s.kappa_e0 = Some(f64::INFINITY);
            }
            positions.push(s);
        }
    }
    DesignFigureData {
        name: "A".into(),
        stick_postures: vec![
            vec![[0.0, 0.0], [0.1, 0.1], [0.2, 0.1]],
            vec![[0.0, 0.0], [0.0, 0.1], [0.1, 0.2], [0.2, 0.2]],
        ],
        positions,
        selection: "hand-made".into(),
    }
}

/// Design B: 2 positions, each with both ellipses and a circle; one posture of 2 points.
fn design_b() -> DesignFigureData {
    let mut p: Vec<PositionSample> = [[0.05, 0.05], [0.15, 0.05]].map(sample).to_vec();
    for s in &mut p {
        s.ellipse_max = ellipse(8.0, 2.0, 1.0);
        s.ellipse_min = ellipse(3.0, 2.0, -1.0);
        s.a_min = Some(3.0);
        s.kappa_e0 = Some(2.0);
    }
    DesignFigureData {
        name: "B".into(),
        stick_postures: vec![vec![[0.0, 0.0], [0.15, 0.05]]],
        positions: p,
        selection: "hand-made".into(),
    }
}

#[test]
fn inertia_figure_holds_every_ellipse_and_arm_segment() {
    let (fig, scale) = inertia_figure(&[design_a(), design_b()]).unwrap();
    let (lines, _) = shapes(&fig.svg);
    assert_eq!(ellipses(&lines, style::ELLIPSE_MAX).len(), 8 + 2);
    assert_eq!(ellipses(&lines, style::ELLIPSE_MIN).len(), 3 + 2);
    assert_eq!(arm_segments(&lines), 2 + 3 + 1);
    assert!(fig.caption.contains(" m") && fig.caption.contains("kg"));
    // Both panels share the scale: the same ellipse is drawn the same size in each.
    assert!(scale.px_per_m > 0.0 && scale.m_per_unit > 0.0);
    let b: Vec<_> = ellipses(&lines, style::ELLIPSE_MAX)
        .into_iter()
        .map(fit_ellipse)
        .filter(|e| (e.2 - 1.0).abs() < 0.05)
        .collect();
    assert_eq!(b.len(), 2);
    for e in &b {
        let want = 8.0 * scale.m_per_unit * scale.px_per_m;
        assert!((e.1[0] - want).abs() < 1.0, "{e:?} vs {want}");
    }
}

#[test]
fn acceleration_figure_holds_a_circle_per_position_that_holds_and_a_cross_per_other() {
    let (fig, scale) =
        acceleration_figure(&[design_a(), design_b()], AccelerationMeasure::AMin).unwrap();
    let (lines, circles) = shapes(&fig.svg);
    let circles: Vec<_> = circles
        .iter()
        .filter(|c| c.stroke == hex(style::CIRCLE))
        .collect();
    assert_eq!(circles.len(), 6 + 2);
    // Two strokes per cross in the plot, two for the legend's cross in each panel.
    let crosses = lines
        .iter()
        .filter(|l| l.stroke == hex(style::CROSS))
        .count();
    assert_eq!(crosses, 2 * 2 + 2 * 2);
    // Radii: a_min × (m per m/s²) × (px per m), to a pixel.
    for c in &circles {
        let r = c.r / (scale.m_per_unit * scale.px_per_m);
        let nearest = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
            .iter()
            .map(|a| (a - r).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest * scale.m_per_unit * scale.px_per_m <= 0.5 + 1e-9,
            "radius {}",
            c.r
        );
    }
    let (fig, _) = acceleration_figure(&[design_a()], AccelerationMeasure::SigmaMinE0).unwrap();
    assert!(fig.caption.contains("σ_min(E0)"));
}

#[test]
fn conditioning_figure_has_a_cell_per_position_and_its_uniformity() {
    let fig = conditioning_figure(&[design_a()]).unwrap();
    let doc = roxmltree::Document::parse(&fig.svg).unwrap();
    let inf = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "rect")
        .filter(|n| n.attribute("fill") == Some(&hex(style::INFINITE)))
        .count();
    // Two cells and the legend's swatch.
    assert_eq!(inf, 2 + 1);
    assert!(fig.caption.contains("std/mean"));
    let (lines, _) = shapes(&fig.svg);
    assert_eq!(arm_segments(&lines), 5);
}

fn history() -> OptimizationHistory {
    let step = |name: &str, n: usize| StepHistory {
        name: name.into(),
        iterations: (0..=n)
            .map(|k| IterationRow {
                iter: k,
                cost: 10.0 / (1.0 + k as f64),
                violation: if k > 2 { 0.0 } else { 0.1 / (1.0 + k as f64) },
                kkt: 10f64.powi(-(k as i32)),
            })
            .collect(),
    };
    OptimizationHistory {
        steps: vec![step("1: inertia", 5), step("2: acceleration", 8)],
    }
}

fn distributions() -> Vec<MetricDistribution> {
    let d = |name: &str, k: f64| DesignDistribution {
        design: name.into(),
        samples: Samples::Weighted((1..=50).map(|i| (k * i as f64, 1.0)).collect()),
        infinite_fraction: 0.0,
    };
    vec![
        MetricDistribution {
            metric: "norm_Lambda".into(),
            unit: "kg".into(),
            designs: vec![d("A", 1.0), d("B", 2.0)],
        },
        MetricDistribution {
            metric: "kappa_E0".into(),
            unit: "1".into(),
            designs: vec![
                d("A", 0.1),
                DesignDistribution {
                    design: "B".into(),
                    samples: Samples::Quantiles(vec![(0.0, 1.0), (0.5, 2.0), (1.0, 3.0)]),
                    infinite_fraction: 0.25,
                },
            ],
        },
    ]
}

#[test]
fn optimization_and_distribution_figures_have_a_line_per_series() {
    let fig = optimization_figure(&history()).unwrap();
    let (lines, _) = shapes(&fig.svg);
    for (k, c) in style::SERIES[..2].iter().enumerate() {
        // One line per panel and one line in the legend the panels share.
        let n = lines.iter().filter(|l| l.stroke == hex(*c)).count();
        assert_eq!(n, 3 + 1, "series {k}");
    }
    let fig = distribution_figure(&distributions()).unwrap();
    let (lines, _) = shapes(&fig.svg);
    for c in &style::SERIES[..2] {
        assert_eq!(lines.iter().filter(|l| l.stroke == hex(*c)).count(), 2 + 2);
    }
    assert!(optimization_figure(&OptimizationHistory::default()).is_err());
}

#[test]
fn cdf_of_weighted_samples_and_quantiles() {
    let d = distributions();
    let a = d[0].cdf(0);
    assert_eq!(a.len(), 50);
    assert!((a[24][1] - 0.5).abs() < 1e-12 && (a[49][1] - 1.0).abs() < 1e-12);
    let b = d[1].cdf(1);
    assert_eq!(b.last().unwrap(), &[3.0, 0.75]);
}

#[test]
fn ellipse_from_a_shape_matrix() {
    // S = R diag(9, 4) Rᵀ at 30°: semi-axes 3 and 2 along 30°.
    let t = 30f64.to_radians();
    let (c, s) = (t.cos(), t.sin());
    let m = [
        [9.0 * c * c + 4.0 * s * s, 5.0 * c * s],
        [5.0 * c * s, 9.0 * s * s + 4.0 * c * c],
    ];
    let e = Ellipse2::from_shape(m).unwrap();
    assert!((e.semi_axes[0] - 3.0).abs() < 1e-12 && (e.semi_axes[1] - 2.0).abs() < 1e-12);
    assert!((e.angle - t).abs() < 1e-12);
    assert!(Ellipse2::from_shape([[1.0, 0.0], [0.0, -1.0]]).is_none());
    assert!(Ellipse2::from_shape([[f64::NAN, 0.0], [0.0, 1.0]]).is_none());
}

#[test]
fn report_has_no_script_and_references_only_files_it_wrote() {
    let dir = std::env::temp_dir().join(format!("artisan-report-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let designs = [design_a(), design_b()];
    let report = Report {
        title: "A against B".into(),
        summary: "Two hand-made designs <with> & without.".into(),
        designs: vec!["A".into(), "B".into()],
        parameters: vec![ParameterRow {
            name: "l1".into(),
            unit: "m".into(),
            before: 1.0,
            after: 0.8,
            bounds: Some((0.5, 1.5)),
        }],
        statistics: vec![MetricRow {
            metric: "norm_Lambda".into(),
            unit: "kg".into(),
            values: vec![
                Some(MetricSummary {
                    mean: 2.0,
                    median: 1.5,
                    min: 1.0,
                    max: 9.0,
                    std: 1.0,
                    cv: 0.5,
                    infinite_fraction: 0.0,
                }),
                None,
            ],
        }],
        statistics_note: "joint workspace".into(),
        tables: Vec::new(),
        figures: vec![
            inertia_figure(&designs).unwrap().0,
            acceleration_figure(&designs, AccelerationMeasure::AMin)
                .unwrap()
                .0,
            conditioning_figure(&designs).unwrap(),
            optimization_figure(&history()).unwrap(),
            distribution_figure(&distributions()).unwrap(),
        ],
        settings: vec![("samples".into(), "64".into())],
        command: "artisan-design compare a.urdf b.urdf --report out".into(),
    };
    let written = write_report(&dir, &report).unwrap();
    assert_eq!(written.len(), 5 + 2);
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(!html.to_lowercase().contains("<script"));
    assert!(html.contains("&lt;with&gt; &amp; without"));
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for (text, key) in [(&html, "src=\""), (&md, "](")] {
        let mut n = 0;
        for part in text.split(key).skip(1) {
            let end = part.find(['"', ')']).unwrap();
            let f = &part[..end];
            assert!(dir.join(f).is_file(), "{f} is referenced but missing");
            n += 1;
        }
        assert_eq!(n, 5);
    }
    for p in &written {
        if p.extension().is_some_and(|e| e == "svg") {
            shapes(&std::fs::read_to_string(p).unwrap());
        }
    }
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_ellipse_or_circle_too_large_for_the_scale_is_marked_not_drawn() {
    // 20 positions alike, and one with 1000 times their inertia and acceleration: far beyond
    // 1.5 grid spacings at the scale the others set.
    let mut positions = Vec::new();
    for k in 0..21 {
        let mut s = sample([0.1 * (k % 5) as f64, 0.1 * (k / 5) as f64]);
        let f = if k == 7 { 1000.0 } else { 1.0 };
        s.ellipse_max = ellipse(3.0 * f, 1.0, 0.5);
        s.a_min = Some(2.0 * f);
        positions.push(s);
    }
    let d = DesignFigureData {
        name: "outlier".into(),
        stick_postures: vec![],
        positions,
        selection: "hand-made".into(),
    };
    let squares = |svg: &str| {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.tag_name().name() == "rect")
            .filter(|n| n.attribute("stroke") == Some(&hex(style::OVERSIZE)))
            .count()
    };
    let (fig, _) = inertia_figure(std::slice::from_ref(&d)).unwrap();
    let (lines, _) = shapes(&fig.svg);
    assert_eq!(ellipses(&lines, style::ELLIPSE_MAX).len(), 20);
    // One marker in the plot, one in the legend.
    assert_eq!(squares(&fig.svg), 2);
    assert!(fig.caption.contains("1 too large to draw"));
    let (fig, _) = acceleration_figure(&[d], AccelerationMeasure::AMin).unwrap();
    let (_, circles) = shapes(&fig.svg);
    let n = circles
        .iter()
        .filter(|c| c.stroke == hex(style::CIRCLE))
        .count();
    assert_eq!(n, 20);
    assert_eq!(squares(&fig.svg), 2);
}
