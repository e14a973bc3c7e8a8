//! The compiled design: a design file checked against its robot, and the parametrization
//! η ↦ [`ChainParts<T>`] ↦ [`Model<T>`] for any scalar (SPEC §6.1).

use crate::error::StudyError;
use crate::family::Family;
use crate::file::{ConstraintKind, DesignFile, ParameterKind, Statistic, TaskKind, WorkspaceSpec};
use artisan_dynamics::{
    joint_moving_no_mass, lit, ActuatorTable, ChainLayout, ChainOptions, ChainParts, Inertia,
    Model, RobotDescription, Scalar,
};
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

/// A tube link (SPEC §6.1), from the link origin to its distal joint's origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Tube {
    /// URDF link index.
    pub link: usize,
    /// URDF joint whose origin is the far end.
    pub distal: usize,
    /// Outer diameter D, m.
    pub outer_diameter: f64,
    /// Wall t, m.
    pub wall: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    /// Add to (true) or replace (false) the URDF inertia.
    pub keep_urdf_inertia: bool,
}

/// A lumped mass on a link.
#[derive(Debug, Clone, PartialEq)]
pub struct Lump {
    /// Name.
    pub name: String,
    /// URDF link index.
    pub link: usize,
    /// URDF joint whose origin sets the link's length.
    pub distal: usize,
    /// Mass, kg.
    pub mass: f64,
    /// Position fraction along the link.
    pub at: f64,
    /// Solid-sphere radius, m.
    pub radius: f64,
}

/// An actuator from a family.
#[derive(Debug, Clone)]
pub struct ActuatorChoice {
    /// Active joint index (q order).
    pub joint: usize,
    /// URDF joint index.
    pub urdf_joint: usize,
    /// URDF link carrying the actuator (the joint's parent link).
    pub carrier: usize,
    /// The family.
    pub family: Family,
    /// Peak torque, N·m.
    pub peak_torque: f64,
    /// Gear ratio.
    pub gear_ratio: f64,
    /// Extra mass at the joint, kg.
    pub extra_mass: f64,
    /// Whether its mass rides on a moving body.
    pub moving: bool,
}

/// Where a parameter's value goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Slot {
    /// The origin of URDF joint `joint` is `dir · η`.
    Length {
        /// URDF joint index.
        joint: usize,
        /// Unit direction (parent link frame).
        dir: Vector3<f64>,
    },
    /// Tube `k`'s outer diameter.
    TubeDiameter(usize),
    /// Tube `k`'s wall.
    TubeWall(usize),
    /// Lump `k`'s mass.
    Mass(usize),
    /// Lump `k`'s position fraction.
    MassPosition(usize),
    /// Actuator `k`'s peak torque.
    PeakTorque(usize),
    /// Actuator `k`'s gear ratio.
    GearRatio(usize),
    /// Component `axis` of URDF joint `joint`'s origin.
    JointOrigin {
        /// URDF joint index.
        joint: usize,
        /// 0, 1, 2.
        axis: usize,
    },
    /// URDF link's mass.
    LinkMass(usize),
    /// URDF link's centre of mass component.
    LinkCom(usize, usize),
    /// URDF link's inertia entry (row, column), kept symmetric.
    LinkInertia(usize, usize, usize),
}

/// A design parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Name.
    pub name: String,
    /// What it changes.
    pub kind: ParameterKind,
    /// Where.
    pub slot: Slot,
    /// Start value η0.
    pub start: f64,
    /// Bounds.
    pub lower: f64,
    /// Bounds.
    pub upper: f64,
    /// Unit, for reports.
    pub unit: &'static str,
}

/// A constraint of the design: `lower ≤ value ≤ upper` (equal bounds: an equality).
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// A label, e.g. `reach` or `gravity_holding joint2`.
    pub label: String,
    /// What is constrained.
    pub quantity: ConstrainedQuantity,
    /// `equal`, or `min`/`max`.
    pub sense: Sense,
    /// Unit, for reports.
    pub unit: &'static str,
}

/// `value = target`, `value ≤ bound` or `value ≥ bound`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sense {
    /// value = target.
    Equal(f64),
    /// value ≤ bound.
    Max(f64),
    /// value ≥ bound.
    Min(f64),
}

/// A resolved constrained quantity.
#[derive(Debug, Clone, PartialEq)]
pub enum ConstrainedQuantity {
    /// Operational point to shoulder distance at `q`.
    Reach {
        /// Configuration.
        q: Vec<f64>,
        /// Active joint whose frame origin is the shoulder.
        shoulder: usize,
    },
    /// Moving mass.
    MovingMass,
    /// Σ τ.
    TorqueSum,
    /// (1 + margin) smax|g_i| − τ_i for active joint i.
    GravityHolding {
        /// Joint.
        joint: usize,
        /// Margin.
        margin: f64,
    },
    /// Deflection at `q`.
    Deflection {
        /// Configuration.
        q: Vec<f64>,
    },
    /// Σ c_k η_k over (parameter index, coefficient).
    Linear(Vec<(usize, f64)>),
    /// A workspace statistic of metric index `metric` (into [`crate::METRICS`]).
    Metric {
        /// Index into [`crate::METRICS`].
        metric: usize,
        /// Mean or std/mean.
        statistic: Statistic,
    },
}

/// One step of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Name.
    pub name: String,
    /// Indices of the free parameters.
    pub free: Vec<usize>,
    /// Which of C1, C2, C3 count.
    pub terms: [bool; 3],
    /// Whether the uniformity term counts.
    pub uniformity: bool,
}

/// The values of a design's tubes, lumped masses and actuators at one η (in design order).
#[derive(Debug, Clone, PartialEq)]
pub struct PartValues<T> {
    /// Tube outer diameters D, m.
    pub tube_d: Vec<T>,
    /// Tube walls t, m.
    pub tube_t: Vec<T>,
    /// Lumped masses, kg.
    pub lump_m: Vec<T>,
    /// Their position fractions along their links.
    pub lump_s: Vec<T>,
    /// Actuator peak torques, N·m.
    pub act_tau: Vec<T>,
    /// Actuator gear ratios.
    pub act_g: Vec<T>,
}

/// A design file checked against its robot: everything a study needs.
#[derive(Debug, Clone)]
pub struct Design {
    /// The file as read.
    pub file: DesignFile,
    /// Its path.
    pub path: Option<PathBuf>,
    /// The robot.
    pub description: RobotDescription,
    /// The chain's layout.
    pub layout: ChainLayout,
    /// The robot's own parts (URDF and actuator file), before the design's edits.
    pub base: ChainParts<f64>,
    /// Tubes.
    pub tubes: Vec<Tube>,
    /// Lumped masses.
    pub lumps: Vec<Lump>,
    /// Actuators from families.
    pub actuators: Vec<ActuatorChoice>,
    /// Payload at the operational point: (mass, principal moments).
    pub payload: Option<(f64, [f64; 3])>,
    /// Parameters.
    pub parameters: Vec<Parameter>,
    /// Constraints.
    pub constraints: Vec<Constraint>,
    /// Steps.
    pub steps: Vec<Step>,
    /// Task rows (3 or 6).
    pub task: TaskKind,
    /// Joint ranges (narrowed), per active joint.
    pub ranges: Vec<[f64; 2]>,
}

fn here(
    path: Option<&Path>,
    text: &str,
    span: std::ops::Range<usize>,
    key: String,
) -> impl Fn(String) -> StudyError {
    let file = path.map(Path::to_path_buf);
    let line = crate::file::line_of(text, span.start);
    move |message| StudyError::Input {
        file: file.clone(),
        line: Some(line),
        key: Some(key.clone()),
        message,
    }
}

impl Design {
    /// Reads a design file and everything it names.
    pub fn from_file(path: &Path) -> Result<Self, StudyError> {
        let text = crate::read_text(path)?;
        Self::from_toml(&text, Some(path))
    }

    /// Checks design TOML against its robot; relative paths are taken from `path`'s folder.
    pub fn from_toml(text: &str, path: Option<&Path>) -> Result<Self, StudyError> {
        let file = DesignFile::from_toml(text).map_err(|(line, message)| StudyError::Input {
            file: path.map(Path::to_path_buf),
            line,
            key: None,
            message,
        })?;
        let dir = path
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let top = |key: &str, message: String| StudyError::Input {
            file: path.map(Path::to_path_buf),
            line: find_key_line(text, key),
            key: Some(key.to_string()),
            message,
        };
        let urdf_path = dir.join(&file.robot.urdf);
        let description = RobotDescription::from_file(&urdf_path)?;
        let act_path = match &file.robot.actuators {
            Some(a) => Some(dir.join(a)),
            None => {
                let p = urdf_path.with_file_name("actuators.toml");
                p.is_file().then_some(p)
            }
        };
        let table = act_path
            .as_ref()
            .map(ActuatorTable::from_file)
            .transpose()?;
        let opts = ChainOptions {
            tip: Some(file.robot.tip.clone()),
            locks: file
                .robot
                .lock
                .iter()
                .map(|(k, v)| (k.clone(), *v))
                .collect(),
            actuators: table.clone(),
        };
        let layout = description.chain_layout(&opts)?;
        let base = description.chain_parts(&layout, table.as_ref());
        let n = layout.nq();
        if !file.robot.point.iter().all(|x| x.is_finite()) {
            return Err(top("robot.point", "must be three finite numbers".into()));
        }
        let tip = description
            .link_index(&file.robot.tip)
            .ok_or_else(|| top("robot.tip", "no such link".into()))?;
        let m = file.robot.task.dim();
        if m > n {
            return Err(top(
                "robot.task",
                format!("the task has {m} dimensions but the chain only {n} joints"),
            ));
        }
        let active_names: Vec<String> = (0..n)
            .map(|i| layout.joint_name(layout.urdf_joint(i)).to_string())
            .collect();
        let active_index = |name: &str| active_names.iter().position(|a| a == name);
        // The joint at the far end of a link: given, or its child joint on the chain.
        let chain_child = |link: usize| -> Option<usize> {
            description
                .joints
                .iter()
                .position(|j| j.parent == link && on_path(&description, tip, j.child))
        };
        let resolve_distal = |link: usize, given: &Option<String>| -> Result<usize, String> {
            match given {
                Some(j) => {
                    let k = description
                        .joint_index(j)
                        .ok_or_else(|| format!("distal_joint `{j}`: no such joint"))?;
                    if description.joints[k].parent != link {
                        return Err(format!(
                            "distal_joint `{j}` does not start on link `{}`",
                            description.links[link].name
                        ));
                    }
                    Ok(k)
                }
                None => chain_child(link).ok_or_else(|| {
                    format!(
                        "link `{}` has no child joint on the chain to `{}`: name its distal_joint",
                        description.links[link].name, file.robot.tip
                    )
                }),
            }
        };
        let find_link = |name: &str| -> Result<usize, String> {
            let k = description
                .link_index(name)
                .ok_or_else(|| format!("no link `{name}` in the URDF"))?;
            if layout.body_of_link(k).is_none() {
                return Err(format!("link `{name}` is not part of the chain to the tip"));
            }
            Ok(k)
        };

        // Tubes.
        let mut tubes = Vec::new();
        for (k, t) in file.tube.iter().enumerate() {
            let bad = here(
                path,
                text,
                t.span(),
                format!("tube[{k}] (link \"{}\")", t.get_ref().link),
            );
            let t = t.get_ref();
            let link = find_link(&t.link).map_err(&bad)?;
            let distal = resolve_distal(link, &t.distal_joint).map_err(&bad)?;
            let pos = |v: f64, what: &str| -> Result<(), StudyError> {
                if v.is_finite() && v > 0.0 {
                    Ok(())
                } else {
                    Err(bad(format!("{what} = {v} must be > 0")))
                }
            };
            pos(t.outer_diameter, "outer_diameter")?;
            pos(t.wall, "wall")?;
            pos(t.density, "density")?;
            pos(t.youngs_modulus, "youngs_modulus")?;
            if t.wall > t.outer_diameter / 2.0 {
                return Err(bad(format!(
                    "wall = {} is more than half the outer diameter {}",
                    t.wall, t.outer_diameter
                )));
            }
            if base.joint_origins[distal].norm() == 0.0 {
                return Err(bad(format!(
                    "its distal joint `{}` has a zero origin: the tube has no length",
                    description.joints[distal].name
                )));
            }
            if tubes.iter().any(|x: &Tube| x.link == link) {
                return Err(bad("a second tube on the same link".into()));
            }
            tubes.push(Tube {
                link,
                distal,
                outer_diameter: t.outer_diameter,
                wall: t.wall,
                density: t.density,
                youngs_modulus: t.youngs_modulus,
                keep_urdf_inertia: t.keep_urdf_inertia,
            });
        }

        // Lumped masses.
        let mut lumps: Vec<Lump> = Vec::new();
        for (k, s) in file.mass.iter().enumerate() {
            let bad = here(
                path,
                text,
                s.span(),
                format!("mass[{k}] (\"{}\")", s.get_ref().name),
            );
            let s = s.get_ref();
            let link = find_link(&s.link).map_err(&bad)?;
            let distal = resolve_distal(link, &s.distal_joint).map_err(&bad)?;
            if !(s.mass.is_finite() && s.mass >= 0.0) {
                return Err(bad(format!("mass = {} must be >= 0", s.mass)));
            }
            if !(s.at.is_finite() && s.radius.is_finite() && s.radius >= 0.0) {
                return Err(bad("at and radius must be finite (radius >= 0)".into()));
            }
            if lumps.iter().any(|l| l.name == s.name) {
                return Err(bad(format!("a second mass named `{}`", s.name)));
            }
            lumps.push(Lump {
                name: s.name.clone(),
                link,
                distal,
                mass: s.mass,
                at: s.at,
                radius: s.radius,
            });
        }

        // Actuators.
        let mut actuators: Vec<ActuatorChoice> = Vec::new();
        for (k, a) in file.actuator.iter().enumerate() {
            let bad = here(
                path,
                text,
                a.span(),
                format!("actuator[{k}] (joint \"{}\")", a.get_ref().joint),
            );
            let a = a.get_ref();
            let joint = active_index(&a.joint)
                .ok_or_else(|| bad(format!("`{}` is not an active joint of the chain", a.joint)))?;
            if actuators.iter().any(|x| x.joint == joint) {
                return Err(bad("a second actuator for the same joint".into()));
            }
            let family = Family::from_file(&dir.join(&a.family))?;
            let g = a.gear_ratio.unwrap_or(family.gear_ratio());
            if !(a.peak_torque.is_finite() && a.peak_torque > 0.0 && g.is_finite() && g > 0.0) {
                return Err(bad("peak_torque and gear_ratio must be > 0".into()));
            }
            if !(a.extra_mass.is_finite() && a.extra_mass >= 0.0) {
                return Err(bad(format!("extra_mass = {} must be >= 0", a.extra_mass)));
            }
            let urdf_joint = layout.urdf_joint(joint);
            actuators.push(ActuatorChoice {
                joint,
                urdf_joint,
                carrier: description.joints[urdf_joint].parent,
                family,
                peak_torque: a.peak_torque,
                gear_ratio: g,
                extra_mass: a.extra_mass,
                moving: a.moving,
            });
        }

        let payload = match &file.payload {
            Some(p) => {
                let bad = here(path, text, p.span(), "payload".into());
                let p = p.get_ref();
                if !(p.mass.is_finite()
                    && p.mass >= 0.0
                    && p.inertia.iter().all(|x| x.is_finite() && *x >= 0.0))
                {
                    return Err(bad("mass and inertia must be finite and >= 0".into()));
                }
                Some((p.mass, p.inertia))
            }
            None => None,
        };

        // Parameters.
        let mut parameters: Vec<Parameter> = Vec::new();
        for (k, p) in file.parameter.iter().enumerate() {
            let bad = here(
                path,
                text,
                p.span(),
                format!("parameter[{k}] (\"{}\")", p.get_ref().name),
            );
            let p = p.get_ref();
            if parameters.iter().any(|q| q.name == p.name) {
                return Err(bad(format!("a second parameter named `{}`", p.name)));
            }
            let need = |v: &Option<String>, key: &str| -> Result<String, StudyError> {
                v.clone()
                    .ok_or_else(|| bad(format!("kind = {:?} needs `{key}`", p.kind)))
            };
            let tube_of = |link: &str| -> Result<usize, StudyError> {
                tubes
                    .iter()
                    .position(|t| description.links[t.link].name == link)
                    .ok_or_else(|| bad(format!("no [[tube]] on link `{link}`")))
            };
            let lump_of = |name: &str| -> Result<usize, StudyError> {
                lumps
                    .iter()
                    .position(|l| l.name == name)
                    .ok_or_else(|| bad(format!("no [[mass]] named `{name}`")))
            };
            let act_of = |joint: &str| -> Result<usize, StudyError> {
                actuators
                    .iter()
                    .position(|a| active_names[a.joint] == joint)
                    .ok_or_else(|| bad(format!("no [[actuator]] for joint `{joint}`")))
            };
            let (slot, current, unit) = match p.kind {
                ParameterKind::Length => {
                    let j = need(&p.joint, "joint")?;
                    let k = description
                        .joint_index(&j)
                        .ok_or_else(|| bad(format!("no joint `{j}` in the URDF")))?;
                    let o = base.joint_origins[k];
                    if o.norm() == 0.0 {
                        return Err(bad(format!(
                            "joint `{j}` has a zero origin: a length needs a direction (use kind = \"urdf\")"
                        )));
                    }
                    (
                        Slot::Length {
                            joint: k,
                            dir: o / o.norm(),
                        },
                        o.norm(),
                        "m",
                    )
                }
                ParameterKind::TubeDiameter => {
                    let t = tube_of(&need(&p.link, "link")?)?;
                    (Slot::TubeDiameter(t), tubes[t].outer_diameter, "m")
                }
                ParameterKind::TubeWall => {
                    let t = tube_of(&need(&p.link, "link")?)?;
                    (Slot::TubeWall(t), tubes[t].wall, "m")
                }
                ParameterKind::Mass => {
                    let l = lump_of(&need(&p.mass, "mass")?)?;
                    (Slot::Mass(l), lumps[l].mass, "kg")
                }
                ParameterKind::MassPosition => {
                    let l = lump_of(&need(&p.mass, "mass")?)?;
                    (Slot::MassPosition(l), lumps[l].at, "1")
                }
                ParameterKind::PeakTorque => {
                    let a = act_of(&need(&p.joint, "joint")?)?;
                    (Slot::PeakTorque(a), actuators[a].peak_torque, "N·m")
                }
                ParameterKind::GearRatio => {
                    let a = act_of(&need(&p.joint, "joint")?)?;
                    (Slot::GearRatio(a), actuators[a].gear_ratio, "1")
                }
                ParameterKind::Urdf => {
                    let f = need(&p.field, "field")?;
                    let (slot, v, unit) = urdf_slot(&description, &base, &f).map_err(&bad)?;
                    (slot, v, unit)
                }
            };
            let [lower, upper] = p.bounds;
            if !(lower.is_finite() && upper.is_finite()) || lower > upper {
                return Err(bad(format!(
                    "bounds [{lower}, {upper}] must be finite with lower <= upper"
                )));
            }
            let start = p.start.unwrap_or(current);
            if !(lower..=upper).contains(&start) {
                return Err(bad(format!(
                    "start value {start} is outside its bounds [{lower}, {upper}]"
                )));
            }
            let positive = matches!(
                p.kind,
                ParameterKind::Length
                    | ParameterKind::TubeDiameter
                    | ParameterKind::TubeWall
                    | ParameterKind::PeakTorque
                    | ParameterKind::GearRatio
            );
            if positive && lower <= 0.0 {
                return Err(bad(format!(
                    "lower bound {lower} must be > 0 for kind {:?}",
                    p.kind
                )));
            }
            if p.kind == ParameterKind::Mass && lower < 0.0 {
                return Err(bad(format!("lower bound {lower} of a mass must be >= 0")));
            }
            parameters.push(Parameter {
                name: p.name.clone(),
                kind: p.kind,
                slot,
                start,
                lower,
                upper,
                unit,
            });
        }
        // Walls no thicker than half the diameter anywhere in the box.
        for (t, tube) in tubes.iter().enumerate() {
            let d_min = parameters
                .iter()
                .find(|p| p.slot == Slot::TubeDiameter(t))
                .map_or(tube.outer_diameter, |p| p.lower);
            let t_max = parameters
                .iter()
                .find(|p| p.slot == Slot::TubeWall(t))
                .map_or(tube.wall, |p| p.upper);
            if t_max > d_min / 2.0 {
                return Err(top(
                    "parameter",
                    format!(
                        "tube on link `{}`: the wall can reach {t_max} m but the outer diameter can be as small as {d_min} m (wall <= D/2)",
                        description.links[tube.link].name
                    ),
                ));
            }
        }

        // Constraints.
        let mut constraints = Vec::new();
        for (k, c) in file.constraint.iter().enumerate() {
            let bad = here(
                path,
                text,
                c.span(),
                format!("constraint[{k}] ({:?})", c.get_ref().kind),
            );
            let c = c.get_ref();
            let sense = match (c.equal, c.max, c.min) {
                (Some(v), None, None) => Sense::Equal(v),
                (None, Some(v), None) => Sense::Max(v),
                (None, None, Some(v)) => Sense::Min(v),
                _ => return Err(bad("give exactly one of `equal`, `max`, `min`".into())),
            };
            let bound = match sense {
                Sense::Equal(v) | Sense::Max(v) | Sense::Min(v) => v,
            };
            if !bound.is_finite() {
                return Err(bad(format!("bound {bound} must be finite")));
            }
            let config = |at: &Option<Vec<f64>>| -> Result<Vec<f64>, StudyError> {
                match at {
                    None => Ok(vec![0.0; n]),
                    Some(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v.clone()),
                    Some(v) => Err(bad(format!(
                        "`at` has {} values; the chain has {n} joints",
                        v.len()
                    ))),
                }
            };
            let unused = |keys: &[(&str, bool)]| -> Result<(), StudyError> {
                match keys.iter().find(|(_, given)| *given) {
                    Some((key, _)) => {
                        Err(bad(format!("`{key}` does not apply to kind {:?}", c.kind)))
                    }
                    None => Ok(()),
                }
            };
            let (label, quantity, unit) = match c.kind {
                ConstraintKind::Reach => {
                    unused(&[
                        ("margin", c.margin.is_some()),
                        ("terms", c.terms.is_some()),
                        ("metric", c.metric.is_some()),
                    ])?;
                    let shoulder = match &c.from_joint {
                        Some(j) => active_index(j)
                            .ok_or_else(|| bad(format!("`{j}` is not an active joint")))?,
                        None => 1.min(n - 1),
                    };
                    (
                        "reach".to_string(),
                        ConstrainedQuantity::Reach {
                            q: config(&c.at)?,
                            shoulder,
                        },
                        "m",
                    )
                }
                ConstraintKind::MovingMass => {
                    ("moving_mass".into(), ConstrainedQuantity::MovingMass, "kg")
                }
                ConstraintKind::TorqueSum => {
                    ("torque_sum".into(), ConstrainedQuantity::TorqueSum, "N·m")
                }
                ConstraintKind::GravityHolding => {
                    let margin = c.margin.unwrap_or(0.0);
                    if !(margin.is_finite() && margin >= 0.0) {
                        return Err(bad(format!("margin = {margin} must be >= 0")));
                    }
                    for (j, name) in active_names.iter().enumerate() {
                        constraints.push(Constraint {
                            label: format!("gravity_holding {name}"),
                            quantity: ConstrainedQuantity::GravityHolding { joint: j, margin },
                            sense,
                            unit: "N·m",
                        });
                    }
                    continue;
                }
                ConstraintKind::Deflection => {
                    if tubes.is_empty() && actuators.iter().all(|a| a.family.stiffness.is_none()) {
                        return Err(bad(
                            "the design has no [[tube]] and no gear stiffness: nothing deflects"
                                .into(),
                        ));
                    }
                    (
                        "deflection".into(),
                        ConstrainedQuantity::Deflection { q: config(&c.at)? },
                        "m",
                    )
                }
                ConstraintKind::Linear => {
                    let terms = c
                        .terms
                        .as_ref()
                        .ok_or_else(|| bad("kind linear needs `terms`".into()))?;
                    let mut v = Vec::new();
                    for (name, coef) in terms {
                        let i = parameters
                            .iter()
                            .position(|p| &p.name == name)
                            .ok_or_else(|| bad(format!("no parameter `{name}`")))?;
                        v.push((i, *coef));
                    }
                    // Σ c_k η_k over the parameter box: a bound it cannot reach is infeasible.
                    let (lo, hi) = v
                        .iter()
                        .fold((0.0, 0.0), |(lo, hi), &(i, c): &(usize, f64)| {
                            let p = &parameters[i];
                            let (a, b) = (c * p.lower, c * p.upper);
                            (lo + a.min(b), hi + a.max(b))
                        });
                    let reachable = match sense {
                        Sense::Equal(t) => (lo..=hi).contains(&t),
                        Sense::Max(b) => lo <= b,
                        Sense::Min(b) => hi >= b,
                    };
                    if !reachable {
                        return Err(bad(format!(
                            "infeasible: over the parameters' bounds the sum ranges over [{lo}, {hi}]"
                        )));
                    }
                    ("linear".into(), ConstrainedQuantity::Linear(v), "")
                }
                ConstraintKind::Metric => {
                    let name = c
                        .metric
                        .as_ref()
                        .ok_or_else(|| bad("kind metric needs `metric`".into()))?;
                    let i = crate::METRICS
                        .iter()
                        .position(|d| d.name == name)
                        .ok_or_else(|| {
                            bad(format!(
                                "unknown metric `{name}` (expected one of {})",
                                crate::METRICS
                                    .iter()
                                    .map(|d| d.name)
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ))
                        })?;
                    let statistic = c.statistic.unwrap_or_default();
                    (
                        format!("{name} {statistic:?}").to_lowercase(),
                        ConstrainedQuantity::Metric {
                            metric: i,
                            statistic,
                        },
                        crate::METRICS[i].unit,
                    )
                }
            };
            constraints.push(Constraint {
                label,
                quantity,
                sense,
                unit,
            });
        }

        // Steps.
        let mut steps = Vec::new();
        let all: Vec<usize> = (0..parameters.len()).collect();
        let by_kind = |kinds: &[ParameterKind]| -> Vec<usize> {
            all.iter()
                .copied()
                .filter(|&i| kinds.contains(&parameters[i].kind))
                .collect()
        };
        if file.step.is_empty() {
            use ParameterKind as K;
            let geometry = by_kind(&[
                K::Length,
                K::TubeDiameter,
                K::TubeWall,
                K::Mass,
                K::MassPosition,
                K::Urdf,
            ]);
            let acts = by_kind(&[K::PeakTorque, K::GearRatio]);
            let uni = file.cost.uniformity.is_some();
            for (name, free, terms) in [
                (
                    "1: inertial (C1; geometry and mass distribution)",
                    geometry,
                    [true, false, false],
                ),
                (
                    "2: acceleration (C2 + C3; actuators)",
                    acts,
                    [false, true, true],
                ),
                (
                    "3: overall (C; all parameters)",
                    all.clone(),
                    [true, true, true],
                ),
            ] {
                if !free.is_empty() {
                    steps.push(Step {
                        name: name.into(),
                        free,
                        terms,
                        uniformity: uni && terms == [true; 3],
                    });
                }
            }
            if steps.is_empty() {
                return Err(top(
                    "parameter",
                    "the design has no [[parameter]]: nothing to optimize".into(),
                ));
            }
        }
        for (k, s) in file.step.iter().enumerate() {
            let bad = here(
                path,
                text,
                s.span(),
                format!("step[{k}] (\"{}\")", s.get_ref().name),
            );
            let s = s.get_ref();
            let free = if s.free.iter().any(|f| f == "*") {
                all.clone()
            } else {
                let mut v = Vec::new();
                for f in &s.free {
                    v.push(
                        parameters
                            .iter()
                            .position(|p| &p.name == f)
                            .ok_or_else(|| bad(format!("free: no parameter `{f}`")))?,
                    );
                }
                v
            };
            if free.is_empty() {
                return Err(bad("the step has no free parameter".into()));
            }
            let mut terms = [false; 3];
            let mut uniformity = false;
            for t in &s.terms {
                match t.as_str() {
                    "C1" => terms[0] = true,
                    "C2" => terms[1] = true,
                    "C3" => terms[2] = true,
                    "uniformity" if file.cost.uniformity.is_some() => uniformity = true,
                    other => {
                        return Err(bad(format!(
                            "terms: unknown term `{other}` (expected C1, C2, C3{})",
                            if file.cost.uniformity.is_some() {
                                ", uniformity"
                            } else {
                                ""
                            }
                        )))
                    }
                }
            }
            if !terms.iter().any(|&t| t) && !uniformity {
                return Err(bad("the step has no cost term".into()));
            }
            steps.push(Step {
                name: s.name.clone(),
                free,
                terms,
                uniformity,
            });
        }

        let ranges = workspace_ranges(&file.workspace, &layout, &active_names)
            .map_err(|(key, m)| top(&key, m))?;
        check_workspace(&file.workspace).map_err(|(key, m)| top(&key, m))?;
        check_cost(&file).map_err(|(key, m)| top(&key, m))?;
        let design = Design {
            file: file.clone(),
            path: path.map(Path::to_path_buf),
            description,
            layout,
            base,
            tubes,
            lumps,
            actuators,
            payload,
            parameters,
            constraints,
            steps,
            task: file.robot.task,
            ranges,
        };
        design
            .check_physical(&design.start())
            .map_err(|e| top("parameter", format!("at the start values: {e}")))?;
        Ok(design)
    }

    /// The start values η0.
    pub fn start(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.start).collect()
    }

    /// Number of parameters.
    pub fn dim(&self) -> usize {
        self.parameters.len()
    }

    /// Number of active joints.
    pub fn nq(&self) -> usize {
        self.layout.nq()
    }

    /// The URDF link index of the tip.
    pub fn tip_link(&self) -> usize {
        self.description
            .link_index(&self.file.robot.tip)
            .unwrap_or(0)
    }

    /// The parts of design η (SPEC §6.1): URDF-field and length edits, then tubes (replacing or
    /// adding to the link inertias), lumped masses, actuator masses at their joints and the
    /// actuators themselves, and the payload at the operational point.
    pub fn parts<T: Scalar>(&self, eta: &[T]) -> ChainParts<T> {
        let mut parts = self.base.cast::<T>();
        for (p, &v) in self.parameters.iter().zip(eta) {
            match &p.slot {
                Slot::Length { joint, dir } => parts.joint_origins[*joint] = dir.map(lit::<T>) * v,
                Slot::JointOrigin { joint, axis } => parts.joint_origins[*joint][*axis] = v,
                Slot::LinkMass(l) => link_inertia(&mut parts, *l).mass = v,
                Slot::LinkCom(l, a) => link_inertia(&mut parts, *l).com[*a] = v,
                Slot::LinkInertia(l, r, c) => {
                    let i = link_inertia(&mut parts, *l);
                    i.inertia_com[(*r, *c)] = v;
                    i.inertia_com[(*c, *r)] = v;
                }
                _ => {}
            }
        }
        let PartValues {
            tube_d,
            tube_t,
            lump_m,
            lump_s,
            act_tau,
            act_g,
        } = self.part_values(eta);
        for (k, t) in self.tubes.iter().enumerate() {
            let tube = tube_inertia(
                &parts.joint_origins[t.distal],
                tube_d[k],
                tube_t[k],
                lit(t.density),
            );
            let slot = &mut parts.link_inertias[t.link];
            *slot = Some(match (t.keep_urdf_inertia, slot.as_ref()) {
                (true, Some(old)) => old.merged(&tube),
                _ => tube,
            });
        }
        for (k, l) in self.lumps.iter().enumerate() {
            let at = parts.joint_origins[l.distal] * lump_s[k];
            let r2: T = lit(0.4 * l.radius * l.radius);
            add_mass(
                &mut parts,
                l.link,
                lump_m[k],
                at,
                Matrix3::identity() * (lump_m[k] * r2),
            );
        }
        for (k, a) in self.actuators.iter().enumerate() {
            let sized = a.family.size(act_tau[k], act_g[k]);
            if a.moving {
                let at = parts.joint_origins[a.urdf_joint];
                add_mass(
                    &mut parts,
                    a.carrier,
                    sized.mass + lit(a.extra_mass),
                    at,
                    Matrix3::zeros(),
                );
            }
            let act = &mut parts.actuators[a.joint];
            act.gear_ratio = act_g[k];
            act.rotor_inertia = sized.rotor_inertia;
            act.peak_torque = act_tau[k];
            act.max_speed = sized.max_speed;
            act.no_load_speed = None;
        }
        if let Some((m, i)) = self.payload {
            let p = self.file.robot.point;
            let at = Vector3::new(lit(p[0]), lit(p[1]), lit(p[2]));
            let inertia = Matrix3::from_diagonal(&Vector3::new(lit(i[0]), lit(i[1]), lit(i[2])));
            add_mass(&mut parts, self.tip_link(), lit(m), at, inertia);
        }
        parts
    }

    /// The model of design η.
    pub fn model<T: Scalar>(&self, eta: &[T]) -> Model<T> {
        self.layout.model(&self.parts(eta))
    }

    /// The values of the design's own parts at η: each the parameter that sets it, or the
    /// design file's value.
    pub fn part_values<T: Scalar>(&self, eta: &[T]) -> PartValues<T> {
        let mut v = PartValues {
            tube_d: self.tubes.iter().map(|t| lit(t.outer_diameter)).collect(),
            tube_t: self.tubes.iter().map(|t| lit(t.wall)).collect(),
            lump_m: self.lumps.iter().map(|l| lit(l.mass)).collect(),
            lump_s: self.lumps.iter().map(|l| lit(l.at)).collect(),
            act_tau: self.actuators.iter().map(|a| lit(a.peak_torque)).collect(),
            act_g: self.actuators.iter().map(|a| lit(a.gear_ratio)).collect(),
        };
        for (p, &x) in self.parameters.iter().zip(eta) {
            match p.slot {
                Slot::TubeDiameter(k) => v.tube_d[k] = x,
                Slot::TubeWall(k) => v.tube_t[k] = x,
                Slot::Mass(k) => v.lump_m[k] = x,
                Slot::MassPosition(k) => v.lump_s[k] = x,
                Slot::PeakTorque(k) => v.act_tau[k] = x,
                Slot::GearRatio(k) => v.act_g[k] = x,
                _ => {}
            }
        }
        v
    }

    /// Checks that design η gives a computable model: masses ≥ 0, inertias PSD, no joint that
    /// moves no mass.
    pub fn check_physical(&self, eta: &[f64]) -> Result<(), String> {
        let parts = self.parts(eta);
        for (k, i) in parts.link_inertias.iter().enumerate() {
            if let Some(i) = i {
                let ev = nalgebra::SymmetricEigen::new(i.inertia_com).eigenvalues;
                let scale = ev.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                if i.mass.is_nan()
                    || i.mass < 0.0
                    || ev.iter().any(|&e| e < -1e-9 * scale.max(1e-12))
                {
                    return Err(format!(
                        "link `{}` has mass {} and principal moments {:?}",
                        self.description.links[k].name,
                        i.mass,
                        ev.as_slice()
                    ));
                }
            }
        }
        let model = self.layout.model(&parts);
        if let Some(j) = joint_moving_no_mass(&model) {
            return Err(format!("joint `{}` moves no mass", model.joints()[j].name));
        }
        Ok(())
    }
}

fn on_path(d: &RobotDescription, tip: usize, link: usize) -> bool {
    link == tip || d.path_to(tip).iter().any(|&j| d.joints[j].child == link)
}

fn link_inertia<T: Scalar>(parts: &mut ChainParts<T>, l: usize) -> &mut Inertia<T> {
    parts.link_inertias[l].get_or_insert_with(Inertia::zero)
}

fn add_mass<T: Scalar>(
    parts: &mut ChainParts<T>,
    link: usize,
    m: T,
    at: Vector3<T>,
    inertia: Matrix3<T>,
) {
    let lump = Inertia {
        mass: m,
        com: at,
        inertia_com: inertia,
    };
    let slot = &mut parts.link_inertias[link];
    *slot = Some(match slot.as_ref() {
        Some(old) => old.merged(&lump),
        None => lump,
    });
}

/// Mass properties of a tube from the link origin to `end` (link frame, m), outer diameter D,
/// wall t, density ρ (SPEC §6.1): m = ρ π (D² − d²)/4 L, centre at L/2, axial moment
/// m(D² + d²)/8, transverse m(3(D² + d²)/4 + L²)/12, d = D − 2t.
pub fn tube_inertia<T: Scalar>(end: &Vector3<T>, d_out: T, wall: T, density: T) -> Inertia<T> {
    let len = end.norm();
    let u = end / len;
    let d_in = d_out - wall * lit(2.0);
    let sq = d_out * d_out + d_in * d_in;
    let area = (d_out * d_out - d_in * d_in) * lit(std::f64::consts::FRAC_PI_4);
    let m = density * area * len;
    let axial = m * sq / lit(8.0);
    let transverse = m * (sq * lit(0.75) + len * len) / lit(12.0);
    let uut = u * u.transpose();
    Inertia {
        mass: m,
        com: end * lit::<T>(0.5),
        inertia_com: (Matrix3::identity() - uut) * transverse + uut * axial,
    }
}

/// Second moment of area of a tube, m⁴: π(D⁴ − d⁴)/64.
pub fn tube_area_moment<T: Scalar>(d_out: T, wall: T) -> T {
    let d_in = d_out - wall * lit(2.0);
    let d2 = d_out * d_out;
    let i2 = d_in * d_in;
    (d2 * d2 - i2 * i2) * lit(std::f64::consts::PI / 64.0)
}

fn urdf_slot(
    d: &RobotDescription,
    base: &ChainParts<f64>,
    field: &str,
) -> Result<(Slot, f64, &'static str), String> {
    let parts: Vec<&str> = field.split('.').collect();
    let axis = |s: &str| match s {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    };
    let expected = "expected joint.NAME.origin.x|y|z, link.NAME.mass, link.NAME.com.x|y|z or link.NAME.inertia.ixx|iyy|izz|ixy|ixz|iyz";
    match parts.as_slice() {
        ["joint", name, "origin", a] => {
            let j = d
                .joint_index(name)
                .ok_or_else(|| format!("field `{field}`: no joint `{name}`"))?;
            let a = axis(a).ok_or_else(|| format!("field `{field}`: {expected}"))?;
            Ok((
                Slot::JointOrigin { joint: j, axis: a },
                base.joint_origins[j][a],
                "m",
            ))
        }
        ["link", name, rest @ ..] => {
            let l = d
                .link_index(name)
                .ok_or_else(|| format!("field `{field}`: no link `{name}`"))?;
            let cur = base.link_inertias[l].clone().unwrap_or_else(Inertia::zero);
            match rest {
                ["mass"] => Ok((Slot::LinkMass(l), cur.mass, "kg")),
                ["com", a] => {
                    let a = axis(a).ok_or_else(|| format!("field `{field}`: {expected}"))?;
                    Ok((Slot::LinkCom(l, a), cur.com[a], "m"))
                }
                ["inertia", e] => {
                    let (r, c) = match *e {
                        "ixx" => (0, 0),
                        "iyy" => (1, 1),
                        "izz" => (2, 2),
                        "ixy" => (0, 1),
                        "ixz" => (0, 2),
                        "iyz" => (1, 2),
                        _ => return Err(format!("field `{field}`: {expected}")),
                    };
                    Ok((Slot::LinkInertia(l, r, c), cur.inertia_com[(r, c)], "kg·m²"))
                }
                _ => Err(format!("field `{field}`: {expected}")),
            }
        }
        _ => Err(format!("field `{field}`: {expected}")),
    }
}

fn workspace_ranges(
    w: &WorkspaceSpec,
    layout: &ChainLayout,
    names: &[String],
) -> Result<Vec<[f64; 2]>, (String, String)> {
    let mut ranges: Vec<[f64; 2]> = (0..layout.nq())
        .map(|i| {
            let (lower, upper) = layout_joint_limits(layout, i);
            artisan_analysis::robot::joint_range(lower, upper)
        })
        .collect();
    for (name, r) in &w.ranges {
        let key = format!("workspace.ranges.{name}");
        let i = names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| (key.clone(), format!("`{name}` is not an active joint")))?;
        if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
            return Err((
                key,
                format!("[{}, {}] must be finite with lower < upper", r[0], r[1]),
            ));
        }
        let [lo, hi] = ranges[i];
        if r[0] < lo || r[1] > hi {
            return Err((
                key,
                format!(
                    "[{}, {}] is wider than the joint's limits [{lo}, {hi}]",
                    r[0], r[1]
                ),
            ));
        }
        ranges[i] = *r;
    }
    Ok(ranges)
}

fn layout_joint_limits(layout: &ChainLayout, i: usize) -> (f64, f64) {
    let (lo, hi) = layout.limits();
    (lo[i], hi[i])
}

fn check_workspace(w: &WorkspaceSpec) -> Result<(), (String, String)> {
    let e = |k: &str, m: String| Err((format!("workspace.{k}"), m));
    if w.samples == 0 || w.samples > 1 << 20 {
        return e("samples", format!("{} must be in 1..=1048576", w.samples));
    }
    if !(w.limit_margin.is_finite() && (0.0..=0.5).contains(&w.limit_margin)) {
        return e(
            "limit_margin",
            format!("{} must be in [0, 0.5]", w.limit_margin),
        );
    }
    let [lo, hi] = w.conditioning;
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
        return e(
            "conditioning",
            format!("[{lo}, {hi}] must satisfy 0 <= r_lo < r_hi"),
        );
    }
    if let Some(r) = w.min_radius {
        if !(r.is_finite() && r >= 0.0) {
            return e("min_radius", format!("{r} must be >= 0"));
        }
    }
    if !(w.blend.is_finite() && w.blend > 0.0) {
        return e("blend", format!("{} must be > 0", w.blend));
    }
    Ok(())
}

fn check_cost(f: &DesignFile) -> Result<(), (String, String)> {
    let c = &f.cost;
    let e = |k: &str, m: String| Err((format!("cost.{k}"), m));
    for (key, v) in [("weights", c.weights), ("alpha", c.alpha)] {
        if let Some(v) = v {
            if !v.iter().all(|x| x.is_finite() && *x >= 0.0) {
                return e(key, format!("{v:?} must be finite and >= 0"));
            }
        }
    }
    if !(c.length.is_finite() && c.length > 0.0) {
        return e("length", format!("{} must be > 0", c.length));
    }
    if !(c.speed_fraction.is_finite() && (0.0..=1.0).contains(&c.speed_fraction)) {
        return e(
            "speed_fraction",
            format!("{} must be in [0, 1]", c.speed_fraction),
        );
    }
    if let Some(u) = &c.uniformity {
        if !crate::METRICS.iter().any(|d| d.name == u.metric) {
            return e(
                "uniformity.metric",
                format!("unknown metric `{}`", u.metric),
            );
        }
        if !(u.weight.is_finite() && u.weight >= 0.0) {
            return e("uniformity.weight", format!("{} must be >= 0", u.weight));
        }
    }
    if c.form == crate::CostForm::Task && f.robot.task != TaskKind::Position {
        return e(
            "form",
            "the task form needs a position task (robot.task = \"position\")".into(),
        );
    }
    if !(2..=101).contains(&c.task_grid) {
        return e("task_grid", format!("{} must be in 2..=101", c.task_grid));
    }
    if !(1..=256).contains(&c.task_configurations) {
        return e(
            "task_configurations",
            format!("{} must be in 1..=256", c.task_configurations),
        );
    }
    if !(c.task_temperature.is_finite() && c.task_temperature > 0.0 && c.task_temperature <= 1.0) {
        return e(
            "task_temperature",
            format!("{} must be in (0, 1]", c.task_temperature),
        );
    }
    Ok(())
}

/// The line of the first occurrence of a top-level key or table header in TOML text.
fn find_key_line(text: &str, key: &str) -> Option<usize> {
    let last = key.rsplit('.').next().unwrap_or(key);
    let head = key.split('.').next().unwrap_or(key);
    text.lines()
        .position(|l| {
            let t = l.split('#').next().unwrap_or("");
            t.contains(&format!("{last} =")) || t.contains(&format!("{last}="))
        })
        .or_else(|| {
            text.lines().position(|l| {
                let t = l.trim_start();
                t.starts_with(&format!("[{head}]")) || t.starts_with(&format!("[[{head}]]"))
            })
        })
        .map(|i| i + 1)
}
