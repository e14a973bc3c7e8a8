//! Selecting a serial chain of a [`RobotDescription`] into a [`Model`]: the tip, the joints on
//! the path to it, locks, the merging of rigid links into bodies, and the actuators.

use super::{err, LinkDesc, RobotDescription, UrdfJointType, TRIANGLE_WARN_FRACTION};
use crate::actuators::ActuatorTable;
use crate::error::{ErrorKind, Location, ModelError};
use crate::model::{Actuator, JointKind, Model};
use crate::template::{ActiveJoint, ChainLayout, ChainParts, Placement, Visit};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use std::collections::HashMap;

/// Which chain to build and how (tip, locks, actuators).
#[derive(Debug, Clone, Default)]
pub struct ChainOptions {
    /// Tip link; `None` picks the only leaf of the tree (an error if there are several).
    pub tip: Option<String>,
    /// Joints held rigid at the given value (rad or m).
    pub locks: Vec<(String, f64)>,
    /// Actuator data; `None` takes peak torque and speed from the URDF `<limit>`, rotor inertia 0.
    pub actuators: Option<ActuatorTable>,
}

impl RobotDescription {
    /// The tip link a chain would use: the given one, or the only leaf.
    pub fn resolve_tip(&self, tip: Option<&str>) -> Result<usize, ModelError> {
        match tip {
            Some(t) => self
                .link_index(t)
                .ok_or_else(|| err(ErrorKind::UnknownTip(t.to_string()), &self.file, None)),
            None => {
                let leaves = self.leaves();
                if leaves.len() == 1 {
                    Ok(self.link_index(leaves[0]).unwrap_or(self.root))
                } else {
                    Err(err(
                        ErrorKind::AmbiguousTip(leaves.join(", ")),
                        &self.file,
                        None,
                    ))
                }
            }
        }
    }

    fn joint_err(&self, j: usize, kind: ErrorKind) -> ModelError {
        err(kind, &self.file, self.joints[j].line)
    }

    /// Builds the serial-chain model from the root to the tip (SPEC §1): joints off the path and
    /// locked joints become rigid, their links merged into the body that carries them.
    pub fn build_model(&self, opts: &ChainOptions) -> Result<Model<f64>, ModelError> {
        let tip = self.resolve_tip(opts.tip.as_deref())?;
        let path = self.path_to(tip);
        let mut on_path = vec![false; self.joints.len()];
        for &j in &path {
            on_path[j] = true;
        }
        let mut lock_value: Vec<Option<f64>> = vec![None; self.joints.len()];
        for (name, v) in &opts.locks {
            let j = self.joint_index(name);
            let bad = |reason: String| {
                err(
                    ErrorKind::InvalidLock {
                        joint: name.clone(),
                        reason,
                    },
                    &self.file,
                    j.and_then(|j| self.joints[j].line),
                )
            };
            let j = j.ok_or_else(|| bad("the URDF has no such joint".into()))?;
            let jd = &self.joints[j];
            if !jd.kind.is_one_dof() {
                return Err(bad(format!("it is a {} joint", jd.kind.name())));
            }
            if !v.is_finite() || *v < jd.lower || *v > jd.upper {
                return Err(bad(format!(
                    "value {v} is outside its limits [{}, {}]",
                    jd.lower, jd.upper
                )));
            }
            if lock_value[j].is_some() {
                return Err(bad("it is locked twice".into()));
            }
            lock_value[j] = Some(*v);
        }
        let mut active = vec![false; self.joints.len()];
        let mut any_active = false;
        for &j in &path {
            let jd = &self.joints[j];
            if lock_value[j].is_some() || jd.kind == UrdfJointType::Fixed {
                continue;
            }
            // A floating or planar joint above the first active joint (world → base) places
            // the base: it is held at its origin (a note of `findings`).
            if !jd.kind.is_one_dof() && !any_active && !self.strict {
                continue;
            }
            if !jd.kind.is_one_dof() {
                return Err(self.joint_err(
                    j,
                    ErrorKind::UnsupportedJoint {
                        joint: jd.name.clone(),
                        kind: jd.kind.name().to_string(),
                    },
                ));
            }
            if jd.mimic {
                return Err(self.joint_err(j, ErrorKind::MimicOnChain(jd.name.clone())));
            }
            active[j] = true;
            any_active = true;
        }
        if !active.iter().any(|&a| a) {
            return Err(err(
                ErrorKind::NoActiveJoint(self.links[tip].name.clone()),
                &self.file,
                self.links[tip].line,
            ));
        }
        if let Some(table) = &opts.actuators {
            for name in table.entries.keys() {
                if self.joint_index(name).is_none() {
                    return Err(ModelError {
                        location: Location {
                            file: table.file.clone(),
                            line: table.lines.get(name).copied(),
                        },
                        kind: ErrorKind::UnknownActuatorJoint(name.clone()),
                    });
                }
            }
        }

        let layout = self.layout(tip, &active, &lock_value, &opts.locks);
        let model = layout.model(&self.chain_parts(&layout, opts.actuators.as_ref()));
        self.check_moving_inertias(&model)?;
        if let Some(j) = crate::dynamics::joint_moving_no_mass(&model) {
            let k = self.joint_index(&model.joints[j].name).unwrap_or(0);
            return Err(self.joint_err(
                k,
                ErrorKind::MassMatrixSingular(model.joints[j].name.clone()),
            ));
        }
        Ok(model)
    }

    /// The chain's layout (which links go into which body, through which joints) with the
    /// same checks as [`Self::build_model`], for rebuilding models from edited
    /// [`ChainParts`] (see [`Self::chain_parts`]).
    pub fn chain_layout(&self, opts: &ChainOptions) -> Result<ChainLayout, ModelError> {
        let model = self.build_model(opts)?;
        let tip = self.resolve_tip(opts.tip.as_deref())?;
        let mut active = vec![false; self.joints.len()];
        let mut lock_value: Vec<Option<f64>> = vec![None; self.joints.len()];
        for j in model.joints() {
            if let Some(k) = self.joint_index(&j.name) {
                active[k] = true;
            }
        }
        for (name, v) in &opts.locks {
            if let Some(k) = self.joint_index(name) {
                lock_value[k] = Some(*v);
            }
        }
        Ok(self.layout(tip, &active, &lock_value, &opts.locks))
    }

    /// The description's own values for `layout`: URDF joint origins and link inertias, the
    /// actuators from `table` (or the URDF `<limit>`), gravity (0, 0, −9.81) m/s².
    pub fn chain_parts(
        &self,
        layout: &ChainLayout,
        table: Option<&ActuatorTable>,
    ) -> ChainParts<f64> {
        ChainParts {
            joint_origins: self.joints.iter().map(|j| j.origin_translation).collect(),
            link_inertias: self.links.iter().map(|l| l.inertial.clone()).collect(),
            actuators: layout
                .active
                .iter()
                .map(|a| self.actuator_for(a.urdf_joint, table))
                .collect(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }

    /// Depth-first walk from the root: every link is visited after the link that carries it,
    /// children in file order, so the active joints come in path order (each is discovered
    /// only after the body of the one before it).
    fn layout(
        &self,
        tip: usize,
        active: &[bool],
        lock_value: &[Option<f64>],
        locks: &[(String, f64)],
    ) -> ChainLayout {
        let mut visits: Vec<Visit> = Vec::new();
        let mut joints: Vec<ActiveJoint> = Vec::new();
        let mut tip_visit = 0;
        let mut stack: Vec<(usize, Option<usize>, Placement)> =
            vec![(self.root, None, Placement::BodyFrame)];
        while let Some((l, body, placement)) = stack.pop() {
            let here = visits.len();
            visits.push(Visit {
                link: l,
                body,
                placement,
            });
            if l == tip {
                tip_visit = here;
            }
            // Push children in reverse so that they are visited in file order.
            for &j in self.child_joints[l].iter().rev() {
                let jd = &self.joints[j];
                if active[j] {
                    joints.push(ActiveJoint {
                        urdf_joint: j,
                        parent_visit: here,
                        kind: if jd.kind == UrdfJointType::Prismatic {
                            JointKind::Prismatic
                        } else {
                            JointKind::Revolute
                        },
                        axis: jd.axis,
                        lower: jd.lower,
                        upper: jd.upper,
                    });
                    stack.push((jd.child, Some(joints.len() - 1), Placement::BodyFrame));
                } else {
                    let v = lock_value[j].unwrap_or_else(|| {
                        if jd.kind.is_one_dof() {
                            0.0f64.clamp(jd.lower, jd.upper)
                        } else {
                            0.0
                        }
                    });
                    let (motion, translation) = match jd.kind {
                        UrdfJointType::Revolute | UrdfJointType::Continuous => (
                            Rotation3::from_axis_angle(&Unit::new_unchecked(jd.axis), v)
                                .into_inner(),
                            None,
                        ),
                        UrdfJointType::Prismatic => (Matrix3::identity(), Some(jd.axis * v)),
                        _ => (Matrix3::identity(), None),
                    };
                    stack.push((
                        jd.child,
                        body,
                        Placement::Rigid {
                            parent: here,
                            joint: j,
                            motion,
                            translation,
                        },
                    ));
                }
            }
        }
        ChainLayout {
            name: self.name.clone(),
            link_names: self.links.iter().map(|l| l.name.clone()).collect(),
            joint_names: self.joints.iter().map(|j| j.name.clone()).collect(),
            origin_rotations: self.joints.iter().map(|j| j.origin_rotation).collect(),
            visits,
            active: joints,
            tip_visit,
            locked: locks.to_vec(),
        }
    }

    /// Refuses an inertia that is not positive semi-definite, or violates the triangle
    /// inequality by more than [`TRIANGLE_WARN_FRACTION`], on a body that moves.
    fn check_moving_inertias(&self, model: &Model<f64>) -> Result<(), ModelError> {
        if self.links.iter().all(|l| l.inertial_issue.is_none()) {
            return Ok(());
        }
        let by_name: HashMap<&str, &LinkDesc> =
            self.links.iter().map(|l| (l.name.as_str(), l)).collect();
        for name in model.bodies().iter().flat_map(|b| &b.links) {
            let Some(l) = by_name.get(name.as_str()) else {
                continue;
            };
            if let Some(issue) = &l.inertial_issue {
                if issue.not_psd || issue.excess > TRIANGLE_WARN_FRACTION {
                    return Err(self.inertial_error(l));
                }
            }
        }
        Ok(())
    }

    fn actuator_for(&self, j: usize, table: Option<&ActuatorTable>) -> Actuator<f64> {
        let jd = &self.joints[j];
        match table.and_then(|t| t.entries.get(&jd.name)) {
            Some(a) => Actuator {
                gear_ratio: a.gear_ratio,
                rotor_inertia: a.rotor_inertia,
                peak_torque: a.peak_torque,
                max_speed: a.max_speed,
                no_load_speed: a.no_load_speed,
            },
            None => Actuator {
                gear_ratio: 1.0,
                rotor_inertia: 0.0,
                peak_torque: jd.effort,
                max_speed: jd.velocity,
                no_load_speed: None,
            },
        }
    }
}
