//! Typed errors of model loading and validation.

use std::fmt;
use std::path::PathBuf;

/// Where in an input file an error was found.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Location {
    /// The file, when the input came from one.
    pub file: Option<PathBuf>,
    /// 1-based line number, when it could be determined.
    pub line: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.line) {
            (Some(p), Some(l)) => write!(f, "{}, line {l}", p.display()),
            (Some(p), None) => write!(f, "{}", p.display()),
            (None, Some(l)) => write!(f, "line {l}"),
            (None, None) => write!(f, "<input>"),
        }
    }
}

/// An error found while reading a robot description or building a [`crate::Model`].
///
/// Its `Display` reads `file:line: what is wrong, naming the element`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// Where the error was found.
    pub location: Location,
    /// What went wrong.
    pub kind: ErrorKind,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, self.kind)
    }
}

impl std::error::Error for ModelError {}

impl ModelError {
    /// An error without a known location.
    pub fn new(kind: ErrorKind) -> Self {
        ModelError {
            location: Location::default(),
            kind,
        }
    }
    /// The same error with a file attached to its location.
    pub fn in_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.location.file = Some(file.into());
        self
    }
    /// The same error with a line attached, when none was known.
    pub fn at_line(mut self, line: Option<usize>) -> Self {
        if self.location.line.is_none() {
            self.location.line = line;
        }
        self
    }
}

/// What is wrong with a robot description, an actuator file or a chain selection.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ErrorKind {
    /// The file could not be read.
    #[error("cannot read file: {0}")]
    Io(String),
    /// The XML is not a well-formed URDF document.
    #[error("not a valid URDF document: {0}")]
    Xml(String),
    /// The URDF has no `<link>`.
    #[error("the robot has no link")]
    Empty,
    /// Two `<link>` elements share a name.
    #[error("link `{0}` is defined twice")]
    DuplicateLink(String),
    /// Two `<joint>` elements share a name.
    #[error("joint `{0}` is defined twice")]
    DuplicateJoint(String),
    /// A joint names a parent or child link that does not exist.
    #[error("joint `{joint}` names {role} link `{link}`, which is not defined")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// "parent" or "child".
        role: &'static str,
        /// The missing link.
        link: String,
    },
    /// A link is the child of more than one joint, or the joints form a cycle.
    #[error("link `{link}` closes a kinematic loop (it is the child of joints {joints}); only trees are supported")]
    Loop {
        /// The link.
        link: String,
        /// The joints that name it as child.
        joints: String,
    },
    /// No link, or more than one link, has no parent joint.
    #[error(
        "the robot must have exactly one root link (a link that is no joint's child); found {0}"
    )]
    Roots(String),
    /// A joint's type is not supported on the selected chain.
    #[error("joint `{joint}` of type {kind} is on the chain to the tip; only revolute, continuous, prismatic and fixed joints can be (lock it or choose another tip)")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A mimic joint is on the selected chain.
    #[error("joint `{0}` mimics another joint and is on the chain to the tip; mimic joints are not supported there (lock it)")]
    MimicOnChain(String),
    /// A joint is malformed.
    #[error("joint `{joint}`: {reason}")]
    InvalidJoint {
        /// The joint.
        joint: String,
        /// What is wrong, with the offending value.
        reason: String,
    },
    /// A link's `<inertial>` is not physical.
    #[error("link `{link}`: {reason}")]
    InvalidInertial {
        /// The link.
        link: String,
        /// What is wrong, with the offending value.
        reason: String,
    },
    /// The tip link is not in the robot.
    #[error("tip link `{0}` is not defined")]
    UnknownTip(String),
    /// The robot has several leaves and no tip was given.
    #[error("the robot has several end links ({0}); choose one with --tip")]
    AmbiguousTip(String),
    /// No movable joint lies between the root and the tip.
    #[error("no active joint between the root and tip link `{0}`")]
    NoActiveJoint(String),
    /// A joint moves no mass, so the joint-space mass matrix is singular.
    #[error("joint `{0}` moves no mass (the joint-space mass matrix is singular): give the links it carries an <inertial>, or add rotor inertia in the actuator file")]
    MassMatrixSingular(String),
    /// A locked joint does not exist or is not movable.
    #[error("cannot lock joint `{joint}`: {reason}")]
    InvalidLock {
        /// The joint named by the lock.
        joint: String,
        /// Why it cannot be locked.
        reason: String,
    },
    /// The actuator file is not valid TOML or has a wrong value.
    #[error("actuator file: {0}")]
    ActuatorSyntax(String),
    /// The actuator file names a joint the URDF lacks.
    #[error("actuator file names joint `{0}`, which the URDF does not define")]
    UnknownActuatorJoint(String),
    /// An actuator value is not physical.
    #[error("actuator of joint `{joint}`: {field} = {value} {reason}")]
    InvalidActuator {
        /// The joint.
        joint: String,
        /// The field name.
        field: &'static str,
        /// The value found.
        value: f64,
        /// What was expected.
        reason: &'static str,
    },
}

impl From<ErrorKind> for ModelError {
    fn from(kind: ErrorKind) -> Self {
        ModelError::new(kind)
    }
}
