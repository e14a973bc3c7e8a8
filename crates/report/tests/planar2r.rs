//! The inertia ellipses drawn for the planar 2R arm (robots/planar2r, vertical x–z plane)
//! against the eigen-decomposition of its closed-form Λ = (J A⁻¹ Jᵀ)⁻¹ at the configurations
//! the task map chose, read back from the SVG to the drawing's precision (vertices are whole
//! pixels).

mod common;

use artisan_analysis::taskmap::{
    figure_points, plane_posture, sample_postures, task_map, PlaneGrid, TaskMapOptions,
};
use artisan_dynamics::{ChainOptions, RobotDescription};
use artisan_opspace::{CostWeights, Settings};
use artisan_report::figures::style;
use artisan_report::{inertia_figure, DesignFigureData, Ellipse2, PositionSample};
use common::*;
use nalgebra::{Matrix2, SymmetricEigen};

/// Λ of the URDF header's closed form (links only, no rotor inertia) at q, kg.
fn lambda_2r(q: &[f64]) -> Matrix2<f64> {
    let (l1, l2, m1, m2) = (1.0, 0.8, 2.0, 1.5);
    let (c1, c2) = (l1 / 2.0, l2 / 2.0);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let cq2 = q[1].cos();
    let a11 = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * cq2);
    let a12 = i2 + m2 * (c2 * c2 + l1 * c2 * cq2);
    let a22 = i2 + m2 * c2 * c2;
    let a = Matrix2::new(a11, a12, a12, a22);
    let (s1, s12) = (q[0].sin(), (q[0] + q[1]).sin());
    let (k1, k12) = (q[0].cos(), (q[0] + q[1]).cos());
    let j = Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * k1 + l2 * k12, l2 * k12);
    (j * a.try_inverse().unwrap() * j.transpose())
        .try_inverse()
        .unwrap()
}

#[test]
fn planar2r_ellipses_match_the_eigen_decomposition_of_lambda() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots/planar2r/planar2r.urdf");
    let model = RobotDescription::from_file(&path)
        .unwrap()
        .build_model(&ChainOptions {
            tip: Some("tip".into()),
            locks: vec![],
            actuators: None,
        })
        .unwrap();
    let settings = Settings::default();
    let grid = PlaneGrid::xz(0.0, (-1.8, 1.8), (-1.8, 1.8), 7, 7);
    let map = task_map(
        &model,
        &settings,
        &CostWeights::default(),
        [0, 2],
        &grid,
        &TaskMapOptions::default(),
    )
    .unwrap();
    let points = figure_points(&model, &settings, [0, 2], &map).unwrap();
    let postures: Vec<Vec<[f64; 2]>> = sample_postures(&map)
        .iter()
        .map(|q| plane_posture(&model, &settings, &grid, q))
        .collect();
    assert_eq!(postures.len(), 3);
    // Base, elbow, tip: two segments each; the tip is at the grid point it was chosen for.
    assert!(postures.iter().all(|p| p.len() == 3));
    let mut positions = Vec::new();
    let mut configs = Vec::new();
    for (pt, f) in map.points.iter().zip(&points) {
        if !pt.reachable {
            continue;
        }
        positions.push(PositionSample {
            x: f.plane,
            ellipse_max: f.shape_max.and_then(Ellipse2::from_shape),
            ellipse_min: None,
            a_min: f.a_min,
            sigma_min_e0: f.sigma_min_e0,
            kappa_e0: f.kappa_e0,
            cannot_hold: f.cannot_hold,
        });
        configs.push(pt.extremes.as_ref().map(|e| e.max_config.clone()));
    }
    assert!(positions.len() >= 20, "{} reachable", positions.len());
    let design = DesignFigureData {
        name: "planar2r".into(),
        stick_postures: postures,
        positions: positions.clone(),
        selection: "IK branch with the largest ‖Λ‖".into(),
    };
    let (fig, scale) = inertia_figure(&[design]).unwrap();
    let (lines, _) = shapes(&fig.svg);
    assert_eq!(arm_segments(&lines), 6);
    let drawn = ellipses(&lines, style::ELLIPSE_MAX);
    assert!(ellipses(&lines, style::ELLIPSE_MIN).is_empty());

    // The positions whose ellipse fits the drawing, in drawing order.
    let cap = 1.5 * scale.spacing;
    let expected: Vec<(usize, &PositionSample)> = positions
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            p.ellipse_max
                .is_some_and(|e| e.semi_axes[0] * scale.m_per_unit <= cap)
        })
        .collect();
    assert_eq!(drawn.len(), expected.len());
    assert!(drawn.len() >= 16, "{} drawn", drawn.len());
    let k = scale.m_per_unit * scale.px_per_m; // px per kg
    let fits: Vec<_> = drawn.iter().map(|s| fit_ellipse(s)).collect();
    // Centres: one affine map s ↦ px, t ↦ py (y down) with the same px per m on both axes.
    let (c0, p0) = (fits[0].0, expected[0].1.x);
    for (f, (i, p)) in fits.iter().zip(&expected) {
        let want = (
            c0.0 + scale.px_per_m * (p.x[0] - p0[0]),
            c0.1 - scale.px_per_m * (p.x[1] - p0[1]),
        );
        assert!(
            (f.0 .0 - want.0).abs() < 1.0 && (f.0 .1 - want.1).abs() < 1.0,
            "position {i}: centre {:?} vs {want:?}",
            f.0
        );
        // Semi-axes and direction: the eigenvalues and eigenvectors of Λ at the chosen
        // configuration (Λ is the 2×2 of the x–z rows; P = I in this plane).
        let q = configs[*i].as_ref().unwrap();
        let eig = SymmetricEigen::new(lambda_2r(q));
        let (big, small) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let (l1, l2) = (eig.eigenvalues[big], eig.eigenvalues[small]);
        let v = eig.eigenvectors.column(big);
        let angle = v[1].atan2(v[0]);
        let (a_px, b_px) = (l1 * k, l2 * k);
        assert!(
            (f.1[0] - a_px).abs() < 1.0 && (f.1[1] - b_px).abs() < 1.0,
            "position {i} at q {q:?}: semi-axes {:?} px vs {a_px}, {b_px} (λ = {l1}, {l2} kg)",
            f.1
        );
        if a_px - b_px > 4.0 {
            let tol = 2.0 / (a_px - b_px);
            let d = axis_angle_diff(f.2, angle);
            assert!(
                d < tol,
                "position {i}: angle {} vs {angle} (tol {tol})",
                f.2
            );
        }
    }
}
