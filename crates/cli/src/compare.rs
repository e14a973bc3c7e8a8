//! `artisan-design compare`: designs side by side over their own joint workspaces (SPEC §7 (a))
//! and over common wrist positions (SPEC §7 (b), [`artisan_analysis::positions`]).

use crate::designs::{design_figures, design_stats, write_designs_report, DesignCase};
use crate::robot::{bad_input, input_error, InputError};
use anyhow::Result;
use artisan_analysis::results::COMPARISON_ROWS;
use artisan_dynamics::{ActuatorTable, ChainOptions, Inertia, Model, RobotDescription};
use artisan_opspace::{CostWeights, Settings};
use artisan_workspace::Stats;
use clap::Args;
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

/// Arguments of `compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Designs: `PATH[:tip=LINK][:point=X,Y,Z][:lock=JOINT=VALUE]...[:payload=KG][:name=NAME]`,
    /// PATH a URDF (its actuators.toml beside it is used) or an `optimize` output folder (its
    /// robot.urdf, actuators.toml, tip and point). The first is the baseline of the ratios.
    #[arg(required = true, num_args = 2..)]
    pub designs: Vec<String>,
    /// Sobol points per replicate (4 replicates).
    #[arg(long, default_value_t = 16384)]
    pub samples: u64,
    /// Seed of the scrambling.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Keep the operational point this far from the shoulder, m (every design).
    #[arg(long, value_name = "METRES")]
    pub min_radius: Option<f64>,
    /// Grid points per side of the comparison over common positions (SPEC §7 (b)); 0 skips it.
    #[arg(long, value_name = "N", default_value_t = 21)]
    pub grid: usize,
    /// Also write report.html, report.md and figures into this folder.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

/// One parsed design argument.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpec {
    /// Name in tables.
    pub name: String,
    /// URDF file.
    pub urdf: PathBuf,
    /// Actuator file, if any.
    pub actuators: Option<PathBuf>,
    /// Tip link.
    pub tip: Option<String>,
    /// Operational point in the tip frame, m.
    pub point: [f64; 3],
    /// Locked joints.
    pub locks: Vec<(String, f64)>,
    /// Payload at the operational point, kg.
    pub payload: f64,
}

/// Parses `PATH[:key=value]...`.
pub fn parse_spec(s: &str) -> Result<DesignSpec> {
    let mut parts = s.split(':');
    let path = PathBuf::from(parts.next().unwrap_or_default());
    let mut spec = DesignSpec {
        name: String::new(),
        urdf: path.clone(),
        actuators: None,
        tip: None,
        point: [0.0; 3],
        locks: Vec::new(),
        payload: 0.0,
    };
    if path.is_dir() {
        let result = path.join("result.json");
        let text = std::fs::read_to_string(&result).map_err(|e| {
            InputError(format!(
                "{}: {e} (not an optimize output folder)",
                result.display()
            ))
        })?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| InputError(format!("{}: {e}", result.display())))?;
        let r = &v["robot"];
        spec.urdf = path.join("robot.urdf");
        spec.actuators = Some(path.join("actuators.toml"));
        spec.tip = r["tip"].as_str().map(str::to_string);
        if let Some(p) = r["point"].as_array() {
            for (k, x) in p.iter().enumerate().take(3) {
                spec.point[k] = x.as_f64().unwrap_or(0.0);
            }
        }
        spec.name = v["study"]["name"]
            .as_str()
            .unwrap_or("optimized")
            .to_string();
    } else {
        let beside = path.with_file_name("actuators.toml");
        spec.actuators = beside.is_file().then_some(beside);
        spec.name = path
            .file_stem()
            .and_then(|n| n.to_str())
            .unwrap_or("design")
            .to_string();
    }
    for kv in parts {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| InputError(format!("`{kv}` in `{s}`: expected KEY=VALUE")))?;
        let num = |x: &str| -> Result<f64> {
            x.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| InputError(format!("`{x}` in `{s}` is not a finite number")).into())
        };
        match k {
            "tip" => spec.tip = Some(v.to_string()),
            "name" => spec.name = v.to_string(),
            "payload" => {
                spec.payload = num(v)?;
                if spec.payload < 0.0 {
                    return bad_input(format!("payload in `{s}` must be >= 0"));
                }
            }
            "point" => {
                let p: Vec<f64> = v.split(',').map(num).collect::<Result<_>>()?;
                if p.len() != 3 {
                    return bad_input(format!("point in `{s}` takes 3 numbers"));
                }
                spec.point = [p[0], p[1], p[2]];
            }
            "lock" => {
                let (j, x) = v
                    .split_once('=')
                    .ok_or_else(|| InputError(format!("lock in `{s}`: expected JOINT=VALUE")))?;
                spec.locks.push((j.to_string(), num(x)?));
            }
            _ => {
                return bad_input(format!(
                    "unknown key `{k}` in `{s}` (expected tip, point, lock, payload, name)"
                ))
            }
        }
    }
    Ok(spec)
}

/// The chain of a design with its payload (a point mass at the operational point, carried by
/// the tip link).
pub fn spec_model(spec: &DesignSpec) -> Result<Model> {
    let d = RobotDescription::from_file(&spec.urdf).map_err(input_error)?;
    let table = spec
        .actuators
        .as_ref()
        .map(ActuatorTable::from_file)
        .transpose()
        .map_err(input_error)?;
    let opts = ChainOptions {
        tip: spec.tip.clone(),
        locks: spec.locks.clone(),
        actuators: table.clone(),
    };
    let layout = d.chain_layout(&opts).map_err(input_error)?;
    let mut parts = d.chain_parts(&layout, table.as_ref());
    if spec.payload > 0.0 {
        let tip = d.resolve_tip(spec.tip.as_deref()).map_err(input_error)?;
        let load = Inertia {
            mass: spec.payload,
            com: Vector3::from(spec.point),
            inertia_com: Matrix3::zeros(),
        };
        let slot = &mut parts.link_inertias[tip];
        *slot = Some(match slot {
            Some(i) => i.merged(&load),
            None => load,
        });
    }
    Ok(layout.model(&parts))
}

/// The comparison table: per design the metrics of SPEC §7 and their ratios to the first.
pub fn comparison_table(names: &[String], stats: &[Stats]) -> String {
    use std::fmt::Write as _;
    let values: Vec<Vec<f64>> = COMPARISON_ROWS
        .iter()
        .map(|&(_, id, f)| {
            stats
                .iter()
                .map(|st| st.metric(id.def().name).map_or(f64::NAN, f))
                .collect()
        })
        .collect();
    let rows: Vec<(&str, &str, &[f64])> = COMPARISON_ROWS
        .iter()
        .zip(&values)
        .map(|(&(label, id, _), v)| (label, id.def().unit, v.as_slice()))
        .collect();
    let mut s = artisan_analysis::results::ratio_table("(a) own joint workspace", 30, names, &rows);
    // The error estimate of the means: one standard error from the independent scrambles.
    let _ = write!(s, "{:<37}", "largest standard error of a mean");
    for st in stats {
        let e = COMPARISON_ROWS
            .iter()
            .filter_map(|&(_, id, _)| st.metric(id.def().name))
            .filter_map(|m| m.error.map(|e| e / m.mean.abs()))
            .fold(0.0, f64::max);
        let _ = write!(s, " {:>13.2}%", 100.0 * e);
    }
    let _ = writeln!(s);
    s
}

/// Statistics of several designs over their own workspaces with the same weighting rules.
pub fn compare_specs(
    specs: &[DesignSpec],
    samples: u64,
    seed: u64,
    min_radius: Option<f64>,
) -> Result<(Vec<Model>, Vec<Stats>)> {
    let models = specs.iter().map(spec_model).collect::<Result<Vec<_>>>()?;
    let cost_weights = CostWeights::default();
    let mut stats = Vec::new();
    for (spec, model) in specs.iter().zip(&models) {
        let case = DesignCase {
            name: spec.name.clone(),
            model,
            settings: Settings::default().with_point(spec.point),
            ranges: None,
            min_radius,
        };
        stats.push(design_stats(&case, cost_weights, samples, seed)?);
    }
    Ok((models, stats))
}

/// Runs `compare`.
pub fn run(args: &CompareArgs) -> Result<()> {
    let specs = args
        .designs
        .iter()
        .map(|s| parse_spec(s))
        .collect::<Result<Vec<_>>>()?;
    if args.samples == 0 || args.samples > 1 << 24 {
        return bad_input("--samples must be in 1..=16777216");
    }
    if let Some(dir) = &args.report {
        std::fs::create_dir_all(dir)
            .map_err(|e| InputError(format!("cannot create {}: {e}", dir.display())))?;
    }
    let (models, stats) = compare_specs(&specs, args.samples, args.seed, args.min_radius)?;
    let names: Vec<String> = specs.iter().map(|s| s.name.clone()).collect();
    outln!("{}", comparison_table(&names, &stats));
    let mut positions = None;
    if args.grid > 0 {
        use artisan_analysis::positions::{
            common_positions, position_rows, position_statement, position_table, PositionOptions,
        };
        let designs: Vec<_> = specs
            .iter()
            .zip(&models)
            .map(|(s, m)| (m, Settings::default().with_point(s.point)))
            .collect();
        let options = PositionOptions {
            n: args.grid,
            min_radius: args.min_radius,
            ..PositionOptions::default()
        };
        let common = common_positions(&designs, &options).map_err(input_error)?;
        let rows = position_rows(&common);
        let statement = position_statement(&common, &options);
        outln!("{statement}:");
        outln!("{}", position_table(&names, &common, &rows));
        positions = Some((statement, rows));
    }
    if let Some(dir) = &args.report {
        let tables = crate::designs::comparison_tables(
            &names,
            &artisan_analysis::results::comparison_rows(&names, &stats),
            positions.as_ref().map(|(s, r)| (s.as_str(), r.as_slice())),
        );
        write_compare_report(dir, &specs, &models, &stats, args.min_radius, tables)?;
        eprintln!("report written to {}", dir.join("report.html").display());
    }
    Ok(())
}

fn write_compare_report(
    dir: &Path,
    specs: &[DesignSpec],
    models: &[Model],
    stats: &[Stats],
    min_radius: Option<f64>,
    tables: Vec<artisan_report::Table>,
) -> Result<()> {
    let cases: Vec<DesignCase> = specs
        .iter()
        .zip(models)
        .map(|(s, m)| DesignCase {
            name: s.name.clone(),
            model: m,
            settings: Settings::default().with_point(s.point),
            ranges: None,
            min_radius,
        })
        .collect();
    let figures = design_figures(&cases, stats, CostWeights::default(), 11)?;
    let settings = specs
        .iter()
        .map(|s| {
            (
                s.name.clone(),
                format!(
                    "{} (tip {}, point {:?} m, payload {} kg, locks {:?})",
                    s.urdf.display(),
                    s.tip.as_deref().unwrap_or("the only leaf"),
                    s.point,
                    s.payload,
                    s.locks
                ),
            )
        })
        .collect();
    write_designs_report(
        dir,
        "Designs compared".into(),
        "Each design over its own joint workspace with the same weighting rules (SPEC §4, §7 (a)), \
         and over the wrist positions all reach (§7 (b)); ratios to the first design."
            .into(),
        &cases,
        stats,
        tables,
        figures,
        Vec::new(),
        settings,
    )
}
