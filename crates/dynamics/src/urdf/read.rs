//! Reading a URDF document into its raw elements and attributes, each with its line (one pass
//! of a position-aware XML parser); validation is the parent module's.

use super::{err, UrdfJointType};
use crate::error::{ErrorKind, ModelError};
use std::path::PathBuf;

/// Byte offsets of line starts, for line numbers in O(log n) (a per-element scan from the start
/// of the document is quadratic).
struct Lines(Vec<usize>);

impl Lines {
    fn new(text: &str) -> Self {
        let mut v = vec![0];
        v.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        Lines(v)
    }
    /// 1-based line of a byte offset.
    fn at(&self, offset: usize) -> usize {
        self.0.partition_point(|&start| start <= offset)
    }
}

/// The URDF as read, before validation: the elements and attributes the model uses, each with
/// its line. Defaults as urdfdom: origin and `<limit>` values 0, axis (1, 0, 0), no
/// `<inertial>` a massless link; `<visual>`, `<collision>`, `<material>` and unknown elements
/// are not read.
pub(super) mod raw {
    pub struct Robot {
        pub name: String,
        pub links: Vec<Link>,
        pub joints: Vec<Joint>,
    }
    pub struct Link {
        pub name: String,
        pub line: usize,
        pub inertial: Inertial,
    }
    #[derive(Default)]
    pub struct Pose {
        pub xyz: V3,
        pub rpy: V3,
    }
    #[derive(Default, Clone, Copy)]
    pub struct V3(pub [f64; 3]);
    #[derive(Default)]
    pub struct Inertial {
        pub origin: Pose,
        pub mass: Mass,
        pub inertia: Inertia,
    }
    #[derive(Default)]
    pub struct Mass {
        pub value: f64,
    }
    #[derive(Default)]
    pub struct Inertia {
        pub ixx: f64,
        pub ixy: f64,
        pub ixz: f64,
        pub iyy: f64,
        pub iyz: f64,
        pub izz: f64,
    }
    pub struct Joint {
        pub name: String,
        pub line: usize,
        pub joint_type: super::UrdfJointType,
        pub origin: Pose,
        pub parent: String,
        pub child: String,
        pub axis: V3,
        pub limit: Limit,
        pub has_limit: bool,
        pub mimic: Option<String>,
    }
    #[derive(Default)]
    pub struct Limit {
        pub lower: f64,
        pub upper: f64,
        pub effort: f64,
        pub velocity: f64,
    }
}

const JOINT_TYPES: [(&str, UrdfJointType); 7] = [
    ("revolute", UrdfJointType::Revolute),
    ("continuous", UrdfJointType::Continuous),
    ("prismatic", UrdfJointType::Prismatic),
    ("fixed", UrdfJointType::Fixed),
    ("floating", UrdfJointType::Floating),
    ("planar", UrdfJointType::Planar),
    ("spherical", UrdfJointType::Spherical),
];

/// The first child element named `tag`.
fn first_child<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// Reads the URDF document (one pass of a position-aware XML parser, linear in its size).
pub(super) fn read_robot(text: &str, file: &Option<PathBuf>) -> Result<raw::Robot, ModelError> {
    if text.trim().is_empty() {
        return Err(err(ErrorKind::Xml("the file is empty".into()), file, None));
    }
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let pos = e.pos();
        err(ErrorKind::Xml(e.to_string()), file, Some(pos.row as usize))
    })?;
    let lines = Lines::new(text);
    let line_of = |n: roxmltree::Node| lines.at(n.range().start);
    let xml = |msg: String, n: roxmltree::Node| err(ErrorKind::Xml(msg), file, Some(line_of(n)));
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(xml(
            format!(
                "the root element is <{}>, expected <robot>",
                root.tag_name().name()
            ),
            root,
        ));
    }
    let child = first_child;
    let number = |n: roxmltree::Node, attr: &str, required: bool| -> Result<f64, ModelError> {
        match n.attribute(attr) {
            None if required => Err(xml(
                format!("<{}> has no `{attr}` attribute", n.tag_name().name()),
                n,
            )),
            None => Ok(0.0),
            Some(v) => v.trim().parse::<f64>().map_err(|_| {
                xml(
                    format!(
                        "<{} {attr}=\"{v}\">: expected a number",
                        n.tag_name().name()
                    ),
                    n,
                )
            }),
        }
    };
    let vector = |n: Option<roxmltree::Node>, attr: &str, default: [f64; 3]| {
        let Some(n) = n else {
            return Ok(raw::V3(default));
        };
        let Some(v) = n.attribute(attr) else {
            return Ok(raw::V3(default));
        };
        let parts: Vec<&str> = v.split_whitespace().collect();
        let parsed: Vec<f64> = parts.iter().filter_map(|t| t.parse().ok()).collect();
        if parts.len() != 3 || parsed.len() != 3 {
            return Err(xml(
                format!(
                    "<{} {attr}=\"{v}\">: expected 3 numbers",
                    n.tag_name().name()
                ),
                n,
            ));
        }
        Ok(raw::V3([parsed[0], parsed[1], parsed[2]]))
    };
    let pose = |n: Option<roxmltree::Node>| -> Result<raw::Pose, ModelError> {
        Ok(raw::Pose {
            xyz: vector(n, "xyz", [0.0; 3])?,
            rpy: vector(n, "rpy", [0.0; 3])?,
        })
    };
    let name_of = |n: roxmltree::Node| {
        n.attribute("name").map(str::to_string).ok_or_else(|| {
            xml(
                format!("<{}> has no `name` attribute", n.tag_name().name()),
                n,
            )
        })
    };
    let mut robot = raw::Robot {
        name: root.attribute("name").unwrap_or("").to_string(),
        links: Vec::new(),
        joints: Vec::new(),
    };
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => {
                let inertial = match child(node, "inertial") {
                    None => raw::Inertial::default(),
                    Some(i) => {
                        let mass = child(i, "mass")
                            .ok_or_else(|| xml("<inertial> has no <mass>".into(), i))?;
                        let t = child(i, "inertia")
                            .ok_or_else(|| xml("<inertial> has no <inertia>".into(), i))?;
                        raw::Inertial {
                            origin: pose(child(i, "origin"))?,
                            mass: raw::Mass {
                                value: number(mass, "value", true)?,
                            },
                            inertia: raw::Inertia {
                                ixx: number(t, "ixx", true)?,
                                ixy: number(t, "ixy", true)?,
                                ixz: number(t, "ixz", true)?,
                                iyy: number(t, "iyy", true)?,
                                iyz: number(t, "iyz", true)?,
                                izz: number(t, "izz", true)?,
                            },
                        }
                    }
                };
                robot.links.push(raw::Link {
                    name: name_of(node)?,
                    line: line_of(node),
                    inertial,
                });
            }
            "joint" => {
                let name = name_of(node)?;
                let bad = |reason: String| {
                    err(
                        ErrorKind::InvalidJoint {
                            joint: name.clone(),
                            reason,
                        },
                        file,
                        Some(line_of(node)),
                    )
                };
                let t = node
                    .attribute("type")
                    .ok_or_else(|| bad("<joint> has no `type` attribute".into()))?;
                let joint_type = JOINT_TYPES
                    .iter()
                    .find(|(n, _)| *n == t)
                    .map(|(_, k)| *k)
                    .ok_or_else(|| {
                        bad(format!(
                            "unknown type `{t}` (expected one of {})",
                            JOINT_TYPES.map(|(n, _)| n).join(", ")
                        ))
                    })?;
                let link_of = |tag: &str| {
                    child(node, tag)
                        .and_then(|c| c.attribute("link"))
                        .map(str::to_string)
                        .ok_or_else(|| bad(format!("<joint> has no <{tag} link=\"...\">")))
                };
                let limit_node = child(node, "limit");
                let limit = match limit_node {
                    None => raw::Limit::default(),
                    Some(l) => raw::Limit {
                        lower: number(l, "lower", false)?,
                        upper: number(l, "upper", false)?,
                        effort: number(l, "effort", false)?,
                        velocity: number(l, "velocity", false)?,
                    },
                };
                robot.joints.push(raw::Joint {
                    line: line_of(node),
                    joint_type,
                    origin: pose(child(node, "origin"))?,
                    parent: link_of("parent")?,
                    child: link_of("child")?,
                    axis: vector(child(node, "axis"), "xyz", [1.0, 0.0, 0.0])?,
                    limit,
                    has_limit: limit_node.is_some(),
                    mimic: child(node, "mimic")
                        .map(|m| m.attribute("joint").unwrap_or("").to_string()),
                    name,
                });
            }
            _ => {}
        }
    }
    Ok(robot)
}
