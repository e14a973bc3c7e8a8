//! The plane of operational-point positions a task map covers.

use artisan_dynamics::{JointKind, Model};
use artisan_opspace::Settings;
use artisan_workspace::{Error, Result};
use serde::{Deserialize, Serialize};

/// A rectangular grid of operational-point positions in a plane, world coordinates (m).
///
/// Point (i, j) is `origin + s_i u + t_j v` with `s_i` spaced evenly over `extent_u` (both
/// ends included; the midpoint when `nu = 1`) and `t_j` likewise over `extent_v`. Points are
/// numbered `k = j·nu + i` (u fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlaneGrid {
    /// A point of the plane, world coordinates, m.
    pub origin: [f64; 3],
    /// First in-plane direction, unit, world axes.
    pub u: [f64; 3],
    /// Second in-plane direction, unit and orthogonal to `u`, world axes.
    pub v: [f64; 3],
    /// Number of points along `u` (≥ 1).
    pub nu: usize,
    /// Number of points along `v` (≥ 1).
    pub nv: usize,
    /// Range of the coordinate along `u`, m (lower ≤ upper).
    pub extent_u: (f64, f64),
    /// Range of the coordinate along `v`, m (lower ≤ upper).
    pub extent_v: (f64, f64),
}

impl PlaneGrid {
    /// The world x–z plane at y = `y0` (m): u = world x, v = world z, `nx × nz` points over
    /// `extent_x × extent_z` (m). At joint 1 = 0 this is the vertical plane of an arm whose
    /// first joint is vertical and whose links lie in that plane (ARTISAN, the planar 2R arm).
    pub fn xz(y0: f64, extent_x: (f64, f64), extent_z: (f64, f64), nx: usize, nz: usize) -> Self {
        PlaneGrid {
            origin: [0.0, y0, 0.0],
            u: [1.0, 0.0, 0.0],
            v: [0.0, 0.0, 1.0],
            nu: nx,
            nv: nz,
            extent_u: extent_x,
            extent_v: extent_z,
        }
    }

    /// The x–z plane at y = `y0` (m), `n × n` points over a square centred on the first
    /// joint's origin (x and z) with half-width 1.02 × [`reach_bound`] of `model` with the
    /// operational point of `settings`: the whole reachable section of the plane.
    pub fn covering_reach(model: &Model, settings: &Settings, y0: f64, n: usize) -> Self {
        let c = model
            .joints()
            .first()
            .map(|j| [j.origin_translation.x, j.origin_translation.z])
            .unwrap_or([0.0, 0.0]);
        let r = 1.02 * reach_bound(model, settings);
        Self::xz(y0, (c[0] - r, c[0] + r), (c[1] - r, c[1] + r), n, n)
    }

    /// The arm's vertical plane at joint 1 = 0 (SPEC §7): [`PlaneGrid::covering_reach`] at
    /// y0 = the world y of the operational point at q = 0 (each joint clamped into its
    /// limits): 0 for ARTISAN and the planar 2R arm, the shoulder offset for the PUMA 560.
    pub fn arm_plane(model: &Model, settings: &Settings, n: usize) -> Self {
        let y0 = crate::positions::arm_frame(model, settings)[1];
        Self::covering_reach(model, settings, y0, n)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.nu * self.nv
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The in-plane coordinates (s, t) of point (i, j), m.
    pub fn coords(&self, i: usize, j: usize) -> (f64, f64) {
        let lerp = |(a, b): (f64, f64), k: usize, n: usize| {
            if n <= 1 {
                0.5 * (a + b)
            } else {
                a + (b - a) * (k as f64 / (n - 1) as f64)
            }
        };
        (
            lerp(self.extent_u, i, self.nu),
            lerp(self.extent_v, j, self.nv),
        )
    }

    /// Point number `k = j·nu + i`: its indices (i, j) and world position, m.
    pub fn point(&self, k: usize) -> ([usize; 2], [f64; 3]) {
        let (i, j) = (k % self.nu, k / self.nu);
        let (s, t) = self.coords(i, j);
        let p = std::array::from_fn(|a| self.origin[a] + s * self.u[a] + t * self.v[a]);
        ([i, j], p)
    }

    /// Checks sizes, finiteness, ordering of the extents and orthonormality of u, v (1e-9).
    ///
    /// # Errors
    /// [`Error::InvalidOptions`] naming the offending field.
    pub fn validate(&self) -> Result<()> {
        let bad = |s: String| Err(Error::InvalidOptions(format!("plane grid: {s}")));
        if self.nu == 0 || self.nv == 0 {
            return bad(format!("{} x {} points", self.nu, self.nv));
        }
        let all = self
            .origin
            .iter()
            .chain(&self.u)
            .chain(&self.v)
            .chain(&[
                self.extent_u.0,
                self.extent_u.1,
                self.extent_v.0,
                self.extent_v.1,
            ])
            .all(|x| x.is_finite());
        if !all {
            return bad("non-finite origin, direction or extent".into());
        }
        if self.extent_u.0 > self.extent_u.1 || self.extent_v.0 > self.extent_v.1 {
            return bad(format!(
                "extents {:?}, {:?} must be (lower, upper)",
                self.extent_u, self.extent_v
            ));
        }
        let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        if (dot(&self.u, &self.u) - 1.0).abs() > 1e-9
            || (dot(&self.v, &self.v) - 1.0).abs() > 1e-9
            || dot(&self.u, &self.v).abs() > 1e-9
        {
            return bad(format!(
                "u {:?} and v {:?} must be orthonormal",
                self.u, self.v
            ));
        }
        Ok(())
    }
}

/// An upper bound of the distance of the operational point from the first joint's origin, m:
/// the sum of the distances between consecutive joint origins, plus the operational point's
/// distance from the last one, plus the largest |travel| of each prismatic joint.
pub fn reach_bound(model: &Model, settings: &Settings) -> f64 {
    let joints = model.joints();
    let mut r: f64 = joints
        .iter()
        .skip(1)
        .map(|j| j.origin_translation.norm())
        .sum();
    r += joints
        .iter()
        .filter(|j| j.kind == JointKind::Prismatic)
        .map(|j| j.lower.abs().max(j.upper.abs()))
        .filter(|x| x.is_finite())
        .sum::<f64>();
    r + model.operational_point(&settings.point.into()).norm()
}
