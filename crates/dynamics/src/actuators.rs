//! The actuator file: TOML, one table per joint name (SPEC §3 "Actuators").
//!
//! ```toml
//! [joint1]
//! gear_ratio = -62.6111   # motor turns per joint turn
//! rotor_inertia = 291e-6  # kg·m², motor side
//! peak_torque = 97.6      # N·m, joint side
//! max_speed = 1.92        # rad/s, joint side
//! no_load_speed = 4.0     # optional, rad/s, joint side: τ(ω) = τ (1 − |ω|/ω0)
//! torsional_stiffness = 2.5e4  # optional, N·m/rad, joint side (deflection checks only)
//! ```

use crate::error::{ErrorKind, ModelError};
use std::collections::BTreeMap;
use std::path::Path;

/// One joint's entry in an actuator file; every field is required except `no_load_speed` and
/// `torsional_stiffness`.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Gear ratio G (motor turns per joint turn); 1 for a direct drive.
    pub gear_ratio: f64,
    /// Rotor inertia, motor side, kg·m².
    pub rotor_inertia: f64,
    /// Peak joint torque, N·m (N for prismatic joints).
    pub peak_torque: f64,
    /// Maximum joint speed, rad/s (m/s).
    pub max_speed: f64,
    /// No-load joint speed of a linear torque-speed line, rad/s (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_load_speed: Option<f64>,
    /// Torsional stiffness of the gear, joint side, N·m/rad (N/m): what a static deflection
    /// check reads; the dynamics treat the joint as rigid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torsional_stiffness: Option<f64>,
}

/// A parsed actuator file: joint name → actuator.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ActuatorTable {
    /// Entries by joint name.
    pub entries: BTreeMap<String, ActuatorSpec>,
    /// 1-based line of each joint's table header, for error messages.
    pub lines: BTreeMap<String, usize>,
    /// The file it came from, if any.
    pub file: Option<std::path::PathBuf>,
}

impl ActuatorTable {
    /// Reads and validates an actuator file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let text = crate::input::read_input_file(path)?;
        let mut t = Self::from_toml(&text).map_err(|e| e.in_file(path))?;
        t.file = Some(path.to_path_buf());
        Ok(t)
    }

    /// Parses and validates actuator TOML text.
    pub fn from_toml(text: &str) -> Result<Self, ModelError> {
        let entries: BTreeMap<String, ActuatorSpec> = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| line_of_offset(text, s.start));
            let source = line
                .and_then(|l| text.lines().nth(l - 1))
                .map(|s| format!(" in `{}`", excerpt(s.trim())))
                .unwrap_or_default();
            ModelError::new(ErrorKind::ActuatorSyntax(format!(
                "{}{source}",
                e.message()
            )))
            .at_line(line)
        })?;
        let lines = entries
            .keys()
            .filter_map(|k| header_line(text, k).map(|l| (k.clone(), l)))
            .collect();
        let table = ActuatorTable {
            entries,
            lines,
            file: None,
        };
        for (name, spec) in &table.entries {
            table.validate(name, spec)?;
        }
        Ok(table)
    }

    fn validate(&self, name: &str, a: &ActuatorSpec) -> Result<(), ModelError> {
        let bad = |field, value, reason| {
            ModelError::new(ErrorKind::InvalidActuator {
                joint: name.to_string(),
                field,
                value,
                reason,
            })
            .at_line(self.lines.get(name).copied())
        };
        let fields = [
            ("gear_ratio", a.gear_ratio),
            ("rotor_inertia", a.rotor_inertia),
            ("peak_torque", a.peak_torque),
            ("max_speed", a.max_speed),
            ("no_load_speed", a.no_load_speed.unwrap_or(0.0)),
            ("torsional_stiffness", a.torsional_stiffness.unwrap_or(0.0)),
        ];
        if let Some(&(field, value)) = fields
            .iter()
            .find(|(_, v)| v.is_finite() && v.abs() > crate::urdf::MAX_VALUE)
        {
            return Err(bad(field, value, "is too large (the limit is 1e12)"));
        }
        if !(a.gear_ratio.is_finite() && a.gear_ratio != 0.0) {
            return Err(bad(
                "gear_ratio",
                a.gear_ratio,
                "must be finite and non-zero",
            ));
        }
        if !(a.rotor_inertia.is_finite() && a.rotor_inertia >= 0.0) {
            return Err(bad(
                "rotor_inertia",
                a.rotor_inertia,
                "must be finite and >= 0",
            ));
        }
        if !(a.peak_torque.is_finite() && a.peak_torque > 0.0) {
            return Err(bad("peak_torque", a.peak_torque, "must be finite and > 0"));
        }
        if !(a.max_speed.is_finite() && a.max_speed > 0.0) {
            return Err(bad("max_speed", a.max_speed, "must be finite and > 0"));
        }
        if let Some(w0) = a.no_load_speed {
            if !(w0.is_finite() && w0 > 0.0) {
                return Err(bad("no_load_speed", w0, "must be finite and > 0"));
            }
        }
        if let Some(k) = a.torsional_stiffness {
            if !(k.is_finite() && k > 0.0) {
                return Err(bad("torsional_stiffness", k, "must be finite and > 0"));
            }
        }
        Ok(())
    }
}

/// 1-based line of a byte offset.
pub(crate) fn line_of_offset(text: &str, offset: usize) -> usize {
    line_of_offset_bytes(text.as_bytes(), offset)
}

/// 1-based line of a byte offset in bytes.
pub(crate) fn line_of_offset_bytes(bytes: &[u8], offset: usize) -> usize {
    bytes[..offset.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// At most 80 characters of a line, for a message.
fn excerpt(s: &str) -> String {
    match s.char_indices().nth(80) {
        Some((k, _)) => format!("{}...", &s[..k]),
        None => s.to_string(),
    }
}

fn header_line(text: &str, key: &str) -> Option<usize> {
    let plain = format!("[{key}]");
    let quoted = format!("[\"{key}\"]");
    text.lines()
        .position(|l| {
            let t = l.trim();
            t.starts_with(&plain) || t.starts_with(&quoted)
        })
        .map(|i| i + 1)
}
