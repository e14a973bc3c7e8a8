//! `artisan-design`: dynamic design optimization of robot manipulators.
//!
//! Exit codes: 0 success, 1 an optimization that did not converge (its report is still
//! written), 2 bad input (a file, an option or a value), 3 an internal error or unwritable
//! output (a closed pipe ends the output with 0), 130 interrupted by Ctrl-C (the partial result
//! is reported).

/// `println!` that returns the write error (as [`OutputError`]) instead of panicking: a closed
/// pipe (`| head`) or a full disk must not abort the program.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*).map_err($crate::OutputError)?
    }};
}

mod analyze;
mod compare;
mod designs;
mod figures;
mod inspect;
mod interrupt;
mod merge;
mod metrics;
mod optimize;
mod output;
mod robot;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

const EXAMPLES: &str = "\
Examples:
  artisan-design optimize robots/artisan4/design.toml
  artisan-design inspect robots/puma560/puma560.urdf --tip link6
  artisan-design inspect robots/puma560/puma560.urdf --tip link3 --json
  artisan-design metrics robots/puma560/puma560.urdf --tip link6 --q 0,0,0,0,0,0
  artisan-design metrics robots/artisan4/artisan4.urdf --tip wrist --configs configs.json

Exit codes: 0 success, 1 optimization not converged (report written), 2 bad input, 3 internal error
or unwritable output, 130 interrupted (partial results reported).";

/// Dynamic design optimization of robot manipulators (operational-space formulation).
#[derive(Parser, Debug)]
#[command(name = "artisan-design", version, about, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the joints, bodies, masses, actuators and the chain to the tip of a robot.
    #[command(
        after_help = "Example:\n  artisan-design inspect robots/puma560/puma560.urdf --tip link6 --lock joint4=0"
    )]
    Inspect(inspect::InspectArgs),
    /// Print J, J̇q̇, A, g, b (and more) at given configurations, as JSON.
    #[command(
        after_help = "Examples:\n  artisan-design metrics robots/puma560/puma560.urdf --tip link6 --q 0.3,-0.7,0.9,0.2,-0.4,0.6 --task pose\n  artisan-design metrics robots/planar2r/planar2r.urdf --tip tip --configs configs.json\n\nconfigs.json: [{\"q\": [0.1, 0.2], \"qd\": [1.0, 0.0]}, {\"q\": [0.5, -0.3]}]"
    )]
    Metrics(metrics::MetricsArgs),
    /// Statistics of every metric over the joint workspace (weighted means, spread, extremes).
    #[command(
        after_help = "Examples:\n  artisan-design analyze robots/artisan4/artisan4.urdf --tip wrist --samples 65536 --json artisan4.json\n  artisan-design analyze robots/artisan4/artisan4.urdf --tip wrist --report out/artisan4   (then open out/artisan4/report.html)\n  artisan-design analyze robots/puma560/puma560.urdf --tip link3 --point -0.0203,-0.4331,0 --method gauss\n\nCtrl-C stops the run; what was computed is reported as partial (exit code 130)."
    )]
    Analyze(analyze::AnalyzeArgs),
    /// Optimize a design (SPEC §6): the steps of a design file, each an SQP run; writes the
    /// optimized URDF, its actuator file, result.json and a summary.
    #[command(
        after_help = "Examples:\n  artisan-design optimize robots/artisan4/design.toml\n  artisan-design optimize my-arm.toml --out results/my-arm --threads 2\n\nExit codes: 0 every step converged, 1 a step did not (results written), 2 bad input (the\nmessage names the file, line and key), 130 interrupted by Ctrl-C (the last iterate is written)."
    )]
    Optimize(optimize::OptimizeArgs),
    /// Designs side by side over their own joint workspaces, with ratios to the first.
    #[command(
        after_help = "Examples:\n  artisan-design compare robots/puma560/puma560.urdf:tip=link3:point=-0.0203,-0.4331,0:payload=2.5:name=PUMA reports/artisan4\n  artisan-design compare a.urdf:tip=wrist b.urdf:tip=wrist --report cmp/"
    )]
    Compare(compare::CompareArgs),
    /// Gather the points of a cost-weight sweep (`optimize --sweep-index K`) into the
    /// trade-off front: a table, front.json and front.svg.
    #[command(
        after_help = "Example:\n  for k in 0 1 2 3 4; do artisan-design optimize robots/artisan4/design.toml --sweep-index $k --quiet; done\n  artisan-design merge reports/artisan4"
    )]
    Merge(merge::MergeArgs),
}

/// Standard output could not be written.
#[derive(Debug)]
pub struct OutputError(pub std::io::Error);

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write to standard output: {}", self.0)
    }
}

impl std::error::Error for OutputError {}

fn main() -> ExitCode {
    output::ignore_file_size_signal();
    interrupt::install();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Inspect(a) => inspect::run(a).map(|()| Some(true)),
        Command::Metrics(a) => metrics::run(a).map(|done| done.then_some(true)),
        Command::Analyze(a) => analyze::run(a).map(|done| done.then_some(true)),
        Command::Optimize(a) => optimize::run(a),
        Command::Compare(a) => compare::run(a).map(|()| Some(true)),
        Command::Merge(a) => merge::run(a).map(|()| Some(true)),
    };
    let result = result.map(|r| match r {
        Some(true) => 0,
        Some(false) => 1,
        None => 130,
    });
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            // A reader that went away (`| head`) ends the output, as for any Unix filter.
            if let Some(OutputError(io)) = e.downcast_ref::<OutputError>() {
                if io.kind() == std::io::ErrorKind::BrokenPipe {
                    return ExitCode::SUCCESS;
                }
            }
            eprintln!("error: {e:#}");
            if e.downcast_ref::<robot::InputError>().is_some() {
                ExitCode::from(2)
            } else {
                ExitCode::from(3)
            }
        }
    }
}
