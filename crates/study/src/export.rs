//! The optimized robot as files any tool reads: a URDF whose link inertias carry every part
//! of the design (tubes, lumped masses, actuators, payload) and an actuator file.

use crate::design::Design;
use artisan_dynamics::{ChainParts, UrdfJointType};
use nalgebra::Rotation3;
use std::fmt::Write as _;

fn v3(v: &[f64]) -> String {
    format!("{:?} {:?} {:?}", v[0], v[1], v[2])
}

impl Design {
    /// URDF text of design η (visual and collision elements are not carried over).
    pub fn urdf(&self, eta: &[f64]) -> String {
        let parts: ChainParts<f64> = self.parts(eta);
        let d = &self.description;
        let mut s = String::new();
        let _ = writeln!(s, "<?xml version=\"1.0\"?>");
        let _ = writeln!(
            s,
            "<!-- Written by `artisan-design optimize` for study `{}`: the preliminary robot with the\n     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the\n     inertia of the link that carries it. Parameters: {} -->",
            self.file.name,
            self.parameters
                .iter()
                .zip(eta)
                .map(|(p, v)| format!("{} = {v:?} {}", p.name, p.unit))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let _ = writeln!(s, "<robot name=\"{}\">", xml(&d.name));
        for (k, l) in d.links.iter().enumerate() {
            match &parts.link_inertias[k] {
                Some(i) => {
                    let t = &i.inertia_com;
                    let _ = writeln!(
                        s,
                        "  <link name=\"{}\">\n    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      <mass value=\"{:?}\"/>\n      <inertia ixx=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyy=\"{:?}\" iyz=\"{:?}\" izz=\"{:?}\"/>\n    </inertial>\n  </link>",
                        xml(&l.name),
                        v3(i.com.as_slice()),
                        i.mass,
                        t[(0, 0)],
                        t[(0, 1)],
                        t[(0, 2)],
                        t[(1, 1)],
                        t[(1, 2)],
                        t[(2, 2)]
                    );
                }
                None => {
                    let _ = writeln!(s, "  <link name=\"{}\"/>", xml(&l.name));
                }
            }
        }
        for (k, j) in d.joints.iter().enumerate() {
            let kind = match j.kind {
                UrdfJointType::Revolute => "revolute",
                UrdfJointType::Continuous => "continuous",
                UrdfJointType::Prismatic => "prismatic",
                UrdfJointType::Fixed => "fixed",
                UrdfJointType::Floating => "floating",
                UrdfJointType::Planar => "planar",
                UrdfJointType::Spherical => "spherical",
            };
            let (r, p, y) = Rotation3::from_matrix_unchecked(j.origin_rotation).euler_angles();
            let active = (0..self.nq()).find(|&i| self.layout.urdf_joint(i) == k);
            let (effort, velocity) = match active {
                Some(i) => (parts.actuators[i].peak_torque, parts.actuators[i].max_speed),
                None => (j.effort, j.velocity),
            };
            let _ = writeln!(
                s,
                "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    <origin xyz=\"{}\" rpy=\"{}\"/>",
                xml(&j.name),
                xml(&d.links[j.parent].name),
                xml(&d.links[j.child].name),
                v3(parts.joint_origins[k].as_slice()),
                v3(&[r, p, y]),
            );
            if kind != "fixed" {
                let _ = writeln!(s, "    <axis xyz=\"{}\"/>", v3(j.axis.as_slice()));
            }
            // An active joint's limits are the design's (narrowed) workspace range.
            let (lower, upper) = match active {
                Some(i) => (self.ranges[i][0], self.ranges[i][1]),
                None => (j.lower, j.upper),
            };
            match j.kind {
                UrdfJointType::Revolute | UrdfJointType::Prismatic => {
                    let _ = writeln!(
                        s,
                        "    <limit lower=\"{lower:?}\" upper=\"{upper:?}\" effort=\"{effort:?}\" velocity=\"{velocity:?}\"/>"
                    );
                }
                UrdfJointType::Continuous => {
                    let _ = writeln!(
                        s,
                        "    <limit effort=\"{effort:?}\" velocity=\"{velocity:?}\"/>"
                    );
                }
                _ => {}
            }
            let _ = writeln!(s, "  </joint>");
        }
        let _ = writeln!(s, "</robot>");
        s
    }

    /// Actuator file (TOML) of design η, one table per active joint.
    pub fn actuator_toml(&self, eta: &[f64]) -> String {
        let parts = self.parts(eta);
        let values = self.part_values(eta);
        let mut s = format!(
            "# Actuators of study `{}` (written by `artisan-design optimize`).\n",
            self.file.name
        );
        for (i, a) in parts.actuators.iter().enumerate() {
            let name = self.layout.joint_name(self.layout.urdf_joint(i));
            let _ = writeln!(
                s,
                "\n[{name}]\ngear_ratio = {:?}\nrotor_inertia = {:?}\npeak_torque = {:?}\nmax_speed = {:?}",
                a.gear_ratio, a.rotor_inertia, a.peak_torque, a.max_speed
            );
            if let Some(w0) = a.no_load_speed {
                let _ = writeln!(s, "no_load_speed = {w0:?}");
            }
            // The gear stiffness of a family actuator, as the deflection constraint used it.
            let stiffness = self
                .actuators
                .iter()
                .enumerate()
                .find(|(_, c)| c.joint == i)
                .and_then(|(k, c)| c.family.size(values.act_tau[k], values.act_g[k]).stiffness);
            if let Some(k) = stiffness {
                let _ = writeln!(s, "torsional_stiffness = {k:?}");
            }
        }
        s
    }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
