//! Figures and reports of manipulator design studies, drawn from plain numbers.
//!
//! The crate knows nothing of robots: a caller fills the data structs of [`data`] (positions
//! in the arm's plane, inertia ellipses, acceleration bounds, condition numbers, iteration
//! histories, distributions, statistics) and gets SVG figures ([`figures`], plotters' SVG
//! backend) and a report (`report.html`, `report.md`, one SVG file per figure) that opens in
//! any browser without script ([`write_report`]).

#![warn(missing_docs)]

pub mod data;
pub mod figures;
mod report;

pub use data::{
    DesignDistribution, DesignFigureData, Ellipse2, IterationRow, MetricDistribution, MetricRow,
    MetricSummary, OptimizationHistory, ParameterRow, PositionSample, Samples, StepHistory,
};
pub use figures::{
    acceleration_figure, conditioning_figure, distribution_figure, front_figure, inertia_figure,
    optimization_figure, AccelerationMeasure, Figure, FrontPoint, SpatialScale,
};
pub use report::{render_html, render_markdown, write_atomic, write_report, Report, Table};

/// Errors of the crate.
#[derive(Debug)]
pub enum Error {
    /// The input cannot be drawn (e.g. no design).
    Input(String),
    /// plotters failed.
    Draw(String),
    /// A file could not be written.
    Io(std::path::PathBuf, std::io::Error),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Input(s) => write!(f, "report: {s}"),
            Error::Draw(s) => write!(f, "report: drawing failed: {s}"),
            Error::Io(p, e) => write!(f, "cannot write {}: {e}", p.display()),
        }
    }
}

impl std::error::Error for Error {}

/// Result of the crate.
pub type Result<T> = std::result::Result<T, Error>;
