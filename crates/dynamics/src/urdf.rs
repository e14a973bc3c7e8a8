//! Reading a URDF into a validated [`RobotDescription`] and selecting a chain into a [`Model`].
//!
//! The raw document is read by `read`; this module validates it into the description and
//! answers questions about the tree; `chain` selects a serial chain into a model.

mod chain;
mod read;

pub use chain::ChainOptions;
use read::{raw, read_robot};

use crate::error::{ErrorKind, Location, ModelError};
use crate::model::{Inertia, Model};
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Unit, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The URDF type of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UrdfJointType {
    /// `revolute`: rotation within limits.
    Revolute,
    /// `continuous`: rotation without limits.
    Continuous,
    /// `prismatic`: translation within limits.
    Prismatic,
    /// `fixed`.
    Fixed,
    /// `floating` (6 dof): unsupported on a chain.
    Floating,
    /// `planar` (3 dof): unsupported on a chain.
    Planar,
    /// `spherical` (3 dof): unsupported on a chain.
    Spherical,
}

impl UrdfJointType {
    /// Whether the joint has one degree of freedom the model can use.
    pub fn is_one_dof(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous | Self::Prismatic)
    }
    fn name(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Continuous => "continuous",
            Self::Prismatic => "prismatic",
            Self::Fixed => "fixed",
            Self::Floating => "floating",
            Self::Planar => "planar",
            Self::Spherical => "spherical",
        }
    }
}

/// A validated URDF link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkDesc {
    /// Link name.
    pub name: String,
    /// Mass properties in the link frame; `None` when the link has no `<inertial>` (massless).
    pub inertial: Option<Inertia<f64>>,
    /// What is physically wrong with the inertia, if anything (judged once the link's body is
    /// known: see [`RobotDescription::findings`]).
    pub inertial_issue: Option<InertialIssue>,
    /// Line of the `<link>` element.
    pub line: Option<usize>,
}

/// An inertia tensor that a rigid body cannot have, kept for the chain to judge: refused on a
/// body that moves (a small triangle-inequality excess only warned about), ignored with a note
/// on the links fixed to the world.
#[derive(Debug, Clone, PartialEq)]
pub struct InertialIssue {
    /// Not positive semi-definite (else: violates the triangle inequality).
    pub not_psd: bool,
    /// How far off, relative to the largest principal moment.
    pub excess: f64,
    /// What is wrong, with the principal moments.
    pub reason: String,
}

/// A triangle-inequality excess up to this fraction of the largest principal moment (rounded
/// or fitted hand and gripper links) is a warning on a moving body; beyond, an error.
pub const TRIANGLE_WARN_FRACTION: f64 = 0.1;

/// How much a [`Finding`] matters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// Ignored, and why.
    Note,
    /// Used, though physically implausible.
    Warning,
}

/// Something about the robot worth telling the user that does not stop the computation.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// Note or warning.
    pub severity: Severity,
    /// Line in the URDF, when known.
    pub line: Option<usize>,
    /// The message, naming the element.
    pub message: String,
}

/// A validated URDF joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDesc {
    /// Joint name.
    pub name: String,
    /// URDF type.
    pub kind: UrdfJointType,
    /// Index of the parent link in [`RobotDescription::links`].
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Rotation of the joint frame in the parent link frame (URDF rpy).
    pub origin_rotation: Matrix3<f64>,
    /// Joint frame origin in the parent link frame, m.
    pub origin_translation: Vector3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Vector3<f64>,
    /// Lower limit (rad or m); −∞ for continuous.
    pub lower: f64,
    /// Upper limit (rad or m); +∞ for continuous.
    pub upper: f64,
    /// `<limit effort>`, N·m or N.
    pub effort: f64,
    /// `<limit velocity>`, rad/s or m/s.
    pub velocity: f64,
    /// Whether the joint mimics another.
    pub mimic: bool,
    /// Whether the `<joint>` element has a `<limit>` child.
    pub has_limit: bool,
    /// Line of the `<joint>` element.
    pub line: Option<usize>,
}

/// A whole URDF robot after validation: a tree of links and joints.
#[derive(Debug, Clone)]
pub struct RobotDescription {
    /// Robot name.
    pub name: String,
    /// Links in file order.
    pub links: Vec<LinkDesc>,
    /// Joints in file order.
    pub joints: Vec<JointDesc>,
    /// Index of the root link.
    pub root: usize,
    /// The file it came from, if any.
    pub file: Option<PathBuf>,
    /// Refuse every inertia issue and any floating or planar joint between the root and the
    /// tip (see [`RobotDescription::set_strict`]).
    strict: bool,
    parent_joint: Vec<Option<usize>>,
    child_joints: Vec<Vec<usize>>,
}

fn err(kind: ErrorKind, file: &Option<PathBuf>, line: Option<usize>) -> ModelError {
    ModelError {
        location: Location {
            file: file.clone(),
            line,
        },
        kind,
    }
}

/// The largest magnitude accepted for any URDF or actuator number (SI units): beyond it,
/// products of a few of them (m r² q̇², κ) would overflow.
pub const MAX_VALUE: f64 = 1e12;

fn check_finite(v: &[f64], what: &str) -> Result<(), String> {
    if !v.iter().all(|x| x.is_finite()) {
        Err(format!("{what} has a non-finite value {v:?}"))
    } else if let Some(x) = v.iter().find(|x| x.abs() > MAX_VALUE) {
        Err(format!(
            "{what}: value too large: {x:e} (the limit is {MAX_VALUE:e})"
        ))
    } else {
        Ok(())
    }
}

fn validate_inertial(i: &raw::Inertial) -> Result<(Inertia<f64>, Option<InertialIssue>), String> {
    let m = i.mass.value;
    check_finite(&[m], "<mass value>")?;
    if m < 0.0 {
        return Err(format!("<mass value> = {m} is negative"));
    }
    check_finite(&i.origin.xyz.0, "<inertial><origin xyz>")?;
    check_finite(&i.origin.rpy.0, "<inertial><origin rpy>")?;
    let t = &i.inertia;
    check_finite(&[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz], "<inertia>")?;
    let local = Matrix3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    );
    let eig = SymmetricEigen::new(local).eigenvalues;
    let scale = eig.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let tol = 1e-9 * scale.max(1e-12);
    let mut l = eig.as_slice().to_vec();
    l.sort_by(f64::total_cmp);
    // Rounding noise of the eigen-solver reads as 0.
    for x in &mut l {
        if x.abs() <= tol {
            *x = 0.0;
        }
    }
    let moments = format!(
        "principal moments {}, {}, {}",
        sig(l[0]),
        sig(l[1]),
        sig(l[2])
    );
    let issue = if l[0] < -tol {
        Some(InertialIssue {
            not_psd: true,
            excess: -l[0] / scale,
            reason: format!("inertia tensor is not positive semi-definite ({moments})"),
        })
    } else if m > 0.0 && l[0] + l[1] < l[2] - tol {
        // A massless link with inertia is a lumped, identified parameter (the PUMA 560's link
        // 1 of Armstrong-Khatib-Burdick has only Izz): the triangle inequality of a real body
        // applies only when the link has mass.
        let excess = (l[2] - l[0] - l[1]) / l[2];
        Some(InertialIssue {
            not_psd: false,
            excess,
            reason: format!(
                "inertia tensor violates the triangle inequality by {:.1} % of the largest \
                 moment ({moments}: {} + {} < {})",
                100.0 * excess,
                sig(l[0]),
                sig(l[1]),
                sig(l[2])
            ),
        })
    } else {
        None
    };
    let r = rpy(&i.origin.rpy.0);
    Ok((
        Inertia {
            mass: m,
            com: Vector3::from(i.origin.xyz.0),
            inertia_com: r * local * r.transpose(),
        },
        issue,
    ))
}

/// A number with 4 significant digits, for messages.
fn sig(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        let digits = if x == 0.0 {
            0
        } else {
            (3 - x.abs().log10().floor() as i32).max(0) as usize
        };
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

fn rpy(v: &[f64; 3]) -> Matrix3<f64> {
    Rotation3::from_euler_angles(v[0], v[1], v[2]).into_inner()
}

impl RobotDescription {
    /// Reads and validates a URDF file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let text = crate::input::read_input_file(path)?;
        Self::parse(&text, Some(path.to_path_buf()))
    }

    /// Reads and validates URDF text.
    pub fn from_urdf_str(text: &str) -> Result<Self, ModelError> {
        Self::parse(text, None)
    }

    fn parse(text: &str, file: Option<PathBuf>) -> Result<Self, ModelError> {
        if let Some(line) = crate::input::xml_too_deep(text, crate::input::MAX_XML_DEPTH) {
            return Err(err(
                ErrorKind::Xml(format!(
                    "elements nest more than {} deep",
                    crate::input::MAX_XML_DEPTH
                )),
                &file,
                Some(line),
            ));
        }
        let robot = read_robot(text, &file)?;
        if robot.links.is_empty() {
            return Err(err(ErrorKind::Empty, &file, None));
        }
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        for (k, l) in robot.links.iter().enumerate() {
            let line = Some(l.line);
            if index.insert(l.name.as_str(), k).is_some() {
                return Err(err(ErrorKind::DuplicateLink(l.name.clone()), &file, line));
            }
            // A missing <inertial> reads as zeros: a massless link.
            let (inertial, inertial_issue) = validate_inertial(&l.inertial).map_err(|reason| {
                err(
                    ErrorKind::InvalidInertial {
                        link: l.name.clone(),
                        reason,
                    },
                    &file,
                    line,
                )
            })?;
            links.push(LinkDesc {
                name: l.name.clone(),
                inertial: (inertial.mass > 0.0 || inertial.inertia_com.abs().max() > 0.0)
                    .then_some(inertial),
                inertial_issue,
                line,
            });
        }
        let all_joints: std::collections::HashSet<&str> =
            robot.joints.iter().map(|j| j.name.as_str()).collect();
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        let mut joints = Vec::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (k, j) in robot.joints.iter().enumerate() {
            let (line, has_limit) = (Some(j.line), j.has_limit);
            let bad = |reason: String| {
                err(
                    ErrorKind::InvalidJoint {
                        joint: j.name.clone(),
                        reason,
                    },
                    &file,
                    line,
                )
            };
            if joint_names.insert(j.name.as_str(), k).is_some() {
                return Err(err(ErrorKind::DuplicateJoint(j.name.clone()), &file, line));
            }
            let find = |name: &str, role| {
                index.get(name).copied().ok_or_else(|| {
                    err(
                        ErrorKind::UnknownLink {
                            joint: j.name.clone(),
                            role,
                            link: name.to_string(),
                        },
                        &file,
                        line,
                    )
                })
            };
            let parent = find(&j.parent, "parent")?;
            let child = find(&j.child, "child")?;
            if let Some(other) = parent_joint[child] {
                return Err(err(
                    ErrorKind::Loop {
                        link: links[child].name.clone(),
                        joints: format!("`{}` and `{}`", joints_name(&joints, other), j.name),
                    },
                    &file,
                    line,
                ));
            }
            check_finite(&j.origin.xyz.0, "<origin xyz>").map_err(bad)?;
            check_finite(&j.origin.rpy.0, "<origin rpy>").map_err(bad)?;
            let kind = j.joint_type;
            let a = Vector3::from(j.axis.0);
            check_finite(a.as_slice(), "<axis xyz>").map_err(bad)?;
            let axis = if kind.is_one_dof() || kind == UrdfJointType::Planar {
                Unit::try_new(a, 1e-9)
                    .ok_or_else(|| bad(format!("<axis xyz> = {:?} has zero length", a.as_slice())))?
                    .into_inner()
            } else {
                a
            };
            let lim = &j.limit;
            let (mut lower, mut upper) = (lim.lower, lim.upper);
            if matches!(kind, UrdfJointType::Revolute | UrdfJointType::Prismatic) {
                if lower.is_nan() || upper.is_nan() {
                    return Err(bad(format!(
                        "<limit> has NaN (lower {lower}, upper {upper})"
                    )));
                }
                check_finite(&[lower, upper], "<limit lower upper>").map_err(bad)?;
                if lower > upper {
                    return Err(bad(format!(
                        "<limit lower> = {lower} is above upper = {upper}"
                    )));
                }
                if !has_limit {
                    return Err(bad(format!(
                        "{} joint has no <limit lower upper effort velocity> (URDF requires it)",
                        kind.name()
                    )));
                }
            }
            if kind == UrdfJointType::Continuous {
                lower = f64::NEG_INFINITY;
                upper = f64::INFINITY;
            }
            for (v, what) in [(lim.effort, "effort"), (lim.velocity, "velocity")] {
                if !v.is_finite() || v < 0.0 {
                    return Err(bad(format!("<limit {what}> = {v} must be finite and >= 0")));
                }
                check_finite(&[v], &format!("<limit {what}>")).map_err(bad)?;
            }
            if let Some(m) = &j.mimic {
                if *m == j.name {
                    return Err(bad("<mimic> names the joint itself".into()));
                }
                if !all_joints.contains(m.as_str()) {
                    return Err(bad(format!(
                        "<mimic joint=\"{m}\"> names a joint the URDF does not define"
                    )));
                }
            }
            parent_joint[child] = Some(k);
            child_joints[parent].push(k);
            joints.push(JointDesc {
                name: j.name.clone(),
                kind,
                parent,
                child,
                origin_rotation: rpy(&j.origin.rpy.0),
                origin_translation: Vector3::from(j.origin.xyz.0),
                axis,
                lower,
                upper,
                effort: lim.effort,
                velocity: lim.velocity,
                mimic: j.mimic.is_some(),
                has_limit,
                line,
            });
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&k| parent_joint[k].is_none())
            .collect();
        if roots.len() != 1 {
            let names = if roots.is_empty() {
                "none (the joints form a cycle)".to_string()
            } else {
                roots
                    .iter()
                    .map(|&k| format!("`{}`", links[k].name))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let line = roots.get(1).and_then(|&k| links[k].line);
            return Err(err(ErrorKind::Roots(names), &file, line));
        }
        let root = roots[0];
        // Every link must be reachable from the root; a cycle elsewhere is a loop.
        let mut seen = vec![false; links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            seen[l] = true;
            stack.extend(child_joints[l].iter().map(|&j| joints[j].child));
        }
        if let Some(k) = seen.iter().position(|s| !s) {
            return Err(err(
                ErrorKind::Loop {
                    link: links[k].name.clone(),
                    joints: "forming a cycle unreachable from the root".to_string(),
                },
                &file,
                links[k].line,
            ));
        }
        Ok(RobotDescription {
            name: robot.name,
            links,
            joints,
            root,
            file,
            strict: false,
            parent_joint,
            child_joints,
        })
    }

    /// Strict validation: every inertia issue is an error wherever the link is, and a floating
    /// or planar joint between the root and the tip is refused rather than held at its origin.
    pub fn set_strict(&mut self, strict: bool) {
        self.strict = strict;
    }

    /// Under [`Self::set_strict`], the first link with an inertia issue, as an error.
    pub fn check_strict(&self) -> Result<(), ModelError> {
        if !self.strict {
            return Ok(());
        }
        match self.links.iter().find(|l| l.inertial_issue.is_some()) {
            Some(l) => Err(self.inertial_error(l)),
            None => Ok(()),
        }
    }

    fn inertial_error(&self, l: &LinkDesc) -> ModelError {
        err(
            ErrorKind::InvalidInertial {
                link: l.name.clone(),
                reason: l
                    .inertial_issue
                    .as_ref()
                    .map_or(String::new(), |i| i.reason.clone()),
            },
            &self.file,
            l.line,
        )
    }

    /// Notes and warnings about the robot as loaded, and about `model` (a chain built from
    /// it): inertia issues ignored on links fixed to the world or warned about on moving
    /// bodies, floating or planar joints above the chain held at their origin. Without a
    /// model, every inertia issue is a warning.
    pub fn findings(&self, model: Option<&Model<f64>>) -> Vec<Finding> {
        let mut out = Vec::new();
        let base: std::collections::HashSet<&str> = model
            .map(|m| m.base().links.iter().map(String::as_str).collect())
            .unwrap_or_default();
        for l in &self.links {
            let Some(issue) = &l.inertial_issue else {
                continue;
            };
            let fixed = base.contains(l.name.as_str());
            out.push(Finding {
                severity: if fixed {
                    Severity::Note
                } else {
                    Severity::Warning
                },
                line: l.line,
                message: format!(
                    "link `{}`: {}{}",
                    l.name,
                    issue.reason,
                    if fixed {
                        "; ignored: the link is fixed to the world"
                    } else {
                        ""
                    }
                ),
            });
        }
        if let Some(m) = model {
            if let Some(tip) = self.link_index(m.tip_link()) {
                for j in self.path_to(tip) {
                    let jd = &self.joints[j];
                    if matches!(
                        jd.kind,
                        UrdfJointType::Floating | UrdfJointType::Planar | UrdfJointType::Spherical
                    ) {
                        out.push(Finding {
                            severity: Severity::Note,
                            line: jd.line,
                            message: format!(
                                "joint `{}` ({}) is above the chain: held at its origin, \
                                 `{}` taken as fixed to the world",
                                jd.name,
                                jd.kind.name(),
                                self.links[jd.child].name
                            ),
                        });
                    }
                }
            }
        }
        out
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of a joint by name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Total mass of all links, kg.
    pub fn total_mass(&self) -> f64 {
        self.links
            .iter()
            .filter_map(|l| l.inertial.as_ref())
            .map(|i| i.mass)
            .sum()
    }

    /// Links with no child joint.
    pub fn leaves(&self) -> Vec<&str> {
        (0..self.links.len())
            .filter(|&k| self.child_joints[k].is_empty())
            .map(|k| self.links[k].name.as_str())
            .collect()
    }

    /// The joints from the root to `tip`, in order (indices into [`Self::joints`]).
    pub fn path_to(&self, tip: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut l = tip;
        while let Some(j) = self.parent_joint[l] {
            path.push(j);
            l = self.joints[j].parent;
        }
        path.reverse();
        path
    }
}

fn joints_name(joints: &[JointDesc], k: usize) -> &str {
    joints.get(k).map(|j| j.name.as_str()).unwrap_or("?")
}
