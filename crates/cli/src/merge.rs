//! `artisan-design merge`: gathers the points of a cost-weight sweep (`optimize --sweep-index`)
//! into the trade-off front between the three ratios of SPEC §7 (mean effective inertia,
//! minimum available acceleration, κ(E0)) to the first baseline.

use crate::optimize::SweepPoint;
use crate::output::write_atomic;
use crate::robot::InputError;
use anyhow::Result;
use artisan_analysis::results::ComparisonRow;
use clap::Args;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Arguments of `merge`.
#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The folder holding `sweep-K/result.json` (the `--out` of the sweep runs, default
    /// `reports/<name>/`).
    pub dir: PathBuf,
}

#[derive(Deserialize)]
struct SweepResult {
    sweep: SweepPoint,
    comparison: Vec<ComparisonRow>,
}

/// One point of the front.
#[derive(Debug, Serialize)]
struct FrontRow {
    index: usize,
    multipliers: [f64; 3],
    /// Optimized / baseline: mean effective inertia, a_min mean, κ(E0) mean.
    ratios: [f64; 3],
}

/// Runs `merge`.
pub fn run(args: &MergeArgs) -> Result<()> {
    let entries = std::fs::read_dir(&args.dir)
        .map_err(|e| InputError(format!("{}: {e}", args.dir.display())))?;
    let mut rows = Vec::new();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if !name.starts_with("sweep-") {
            continue;
        }
        let p = e.path().join("result.json");
        let text = match std::fs::read_to_string(&p) {
            Ok(t) => t,
            Err(_) => continue, // a point not run (yet)
        };
        let r: SweepResult = serde_json::from_str(&text)
            .map_err(|e| InputError(format!("{}: not a sweep result: {e}", p.display())))?;
        let (Some(base), Some(opt)) = (r.comparison.first(), r.comparison.last()) else {
            return Err(
                InputError(format!("{}: no comparison (no [[baseline]])", p.display())).into(),
            );
        };
        let ratio = |k: usize| opt.values[k] / base.values[k];
        rows.push(FrontRow {
            index: r.sweep.index,
            multipliers: r.sweep.multipliers,
            ratios: [ratio(0), ratio(1), ratio(3)],
        });
    }
    if rows.is_empty() {
        return Err(InputError(format!(
            "{}: no sweep-K/result.json (run `optimize DESIGN --sweep-index K` first)",
            args.dir.display()
        ))
        .into());
    }
    rows.sort_by_key(|r| r.index);
    let mut table = String::from(
        "  K   w1 x  w2 x  w3 x   inertia ratio   a_min ratio   kappa_E0 ratio   (optimized / first baseline)\n",
    );
    for r in &rows {
        table.push_str(&format!(
            "{:>3}  {:>5.2} {:>5.2} {:>5.2}   {:>13.3}   {:>11.3}   {:>14.3}\n",
            r.index,
            r.multipliers[0],
            r.multipliers[1],
            r.multipliers[2],
            r.ratios[0],
            r.ratios[1],
            r.ratios[2]
        ));
    }
    let points: Vec<artisan_report::FrontPoint> = rows
        .iter()
        .map(|r| artisan_report::FrontPoint {
            label: format!("K {}", r.index),
            x: r.ratios[0],
            y: r.ratios[1],
            z: r.ratios[2],
        })
        .collect();
    let fig = artisan_report::front_figure(
        &points,
        "mean effective inertia / baseline's",
        "mean a_min / baseline's",
        "κ(E0) ratio",
    )
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    write_atomic(&args.dir.join("front.svg"), fig.svg.as_bytes())?;
    write_atomic(&args.dir.join("front.txt"), table.as_bytes())?;
    write_atomic(
        &args.dir.join("front.json"),
        (serde_json::to_string_pretty(&rows)? + "\n").as_bytes(),
    )?;
    outln!("{table}");
    eprintln!(
        "wrote {}/{{front.txt, front.json, front.svg}} ({} points)",
        args.dir.display(),
        rows.len()
    );
    Ok(())
}
