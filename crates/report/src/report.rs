//! `report.html` and `report.md`: tables, figures with captions, settings and the command.

use crate::data::{MetricRow, MetricSummary, ParameterRow};
use crate::figures::{fmt_num, Figure};
use crate::{Error, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Everything a report shows. The first design is the baseline of the ratio columns.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Title (page heading).
    pub title: String,
    /// Opening paragraph: what was computed.
    pub summary: String,
    /// Design names, in the column order of [`MetricRow::values`]; the first is the baseline.
    pub designs: Vec<String>,
    /// Design parameters before and after an optimization (left out when empty).
    pub parameters: Vec<ParameterRow>,
    /// Metric statistics, one row per metric.
    pub statistics: Vec<MetricRow>,
    /// Over what the statistics are taken (e.g. "each arm's joint workspace, weight w(q)").
    pub statistics_note: String,
    /// Further tables after the statistics (e.g. comparisons), in order.
    pub tables: Vec<Table>,
    /// The figures, in order (each written as `{id}.svg`).
    pub figures: Vec<Figure>,
    /// Settings used, as (name, value) pairs.
    pub settings: Vec<(String, String)>,
    /// The shell command that regenerates the report.
    pub command: String,
}

/// A table of preformatted cells with a heading and a note.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// Heading.
    pub title: String,
    /// What the table shows (a paragraph under the heading).
    pub note: String,
    /// Rows of cells, the header row first; every row as long as the header.
    pub cells: Vec<Vec<String>>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn md_esc(s: &str) -> String {
    s.replace('|', "\\|")
}

fn ratio(a: f64, b: f64) -> String {
    if a.is_finite() && b.is_finite() && b != 0.0 {
        fmt_num(a / b)
    } else {
        "–".into()
    }
}

fn pct(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        format!("{:.2}", 100.0 * x)
    }
}

/// The statistics table as rows of cells (header first).
fn stats_cells(r: &Report) -> Vec<Vec<String>> {
    let single = r.designs.len() <= 1;
    // With three designs or more, medians are left out so the table fits 1280 px.
    let wide = r.designs.len() > 2;
    let mut head = vec!["metric".to_string(), "unit".to_string()];
    if single {
        for h in [
            "mean",
            "median",
            "min",
            "max",
            "std",
            "std/mean",
            "∞ share %",
        ] {
            head.push(h.into());
        }
    } else {
        for d in &r.designs {
            for h in ["mean", "median", "std/mean"] {
                if !(wide && h == "median") {
                    head.push(format!("{d}: {h}"));
                }
            }
        }
        for d in r.designs.iter().skip(1) {
            head.push(format!("{d} / {}: mean", r.designs[0]));
            if !wide {
                head.push(format!("{d} / {}: median", r.designs[0]));
            }
        }
    }
    let mut out = vec![head];
    for row in &r.statistics {
        let mut c = vec![row.metric.clone(), row.unit.clone()];
        let get = |k: usize| row.values.get(k).copied().flatten();
        if single {
            match get(0) {
                Some(s) => {
                    for v in [s.mean, s.median, s.min, s.max, s.std, s.cv] {
                        c.push(fmt_num(v));
                    }
                    c.push(pct(s.infinite_fraction));
                }
                None => c.extend(std::iter::repeat_n("–".to_string(), 7)),
            }
        } else {
            for k in 0..r.designs.len() {
                match get(k) {
                    Some(s) => {
                        c.push(fmt_num(s.mean));
                        if !wide {
                            c.push(fmt_num(s.median));
                        }
                        c.push(fmt_num(s.cv));
                    }
                    None => c.extend(std::iter::repeat_n("–".to_string(), 3 - usize::from(wide))),
                }
            }
            let base: Option<MetricSummary> = get(0);
            for k in 1..r.designs.len() {
                match (get(k), base) {
                    (Some(s), Some(b)) => {
                        c.push(ratio(s.mean, b.mean));
                        if !wide {
                            c.push(ratio(s.median, b.median));
                        }
                    }
                    _ => c.extend(std::iter::repeat_n("–".to_string(), 2 - usize::from(wide))),
                }
            }
        }
        out.push(c);
    }
    out
}

fn param_cells(p: &[ParameterRow]) -> Vec<Vec<String>> {
    let mut out = vec![[
        "parameter",
        "unit",
        "before",
        "after",
        "after / before",
        "bounds",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect::<Vec<_>>()];
    for r in p {
        out.push(vec![
            r.name.clone(),
            r.unit.clone(),
            fmt_num(r.before),
            fmt_num(r.after),
            ratio(r.after, r.before),
            r.bounds.map_or("–".into(), |(a, b)| {
                format!("[{}, {}]", fmt_num(a), fmt_num(b))
            }),
        ]);
    }
    out
}

fn html_table(out: &mut String, cells: &[Vec<String>]) {
    out.push_str("<table>\n<thead><tr>");
    for h in &cells[0] {
        let _ = write!(out, "<th>{}</th>", esc(h));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &cells[1..] {
        out.push_str("<tr>");
        for (k, c) in row.iter().enumerate() {
            if k < 2 {
                let _ = write!(out, "<td class=\"name\">{}</td>", esc(c));
            } else {
                let _ = write!(out, "<td>{}</td>", esc(c));
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

fn md_table(out: &mut String, cells: &[Vec<String>]) {
    let line = |r: &Vec<String>| {
        format!(
            "| {} |\n",
            r.iter().map(|c| md_esc(c)).collect::<Vec<_>>().join(" | ")
        )
    };
    out.push_str(&line(&cells[0]));
    let _ = writeln!(
        out,
        "|{}",
        (0..cells[0].len())
            .map(|k| if k < 2 { "---|" } else { "---:|" })
            .collect::<String>()
    );
    for r in &cells[1..] {
        out.push_str(&line(r));
    }
}

const CSS: &str = "body{font-family:sans-serif;max-width:1240px;margin:1em auto;padding:0 12px;\
color:#222;line-height:1.4}\ntable{border-collapse:collapse;margin:0.5em 0 1.2em;font-size:14px}\n\
th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}\nth{background:#f0f0f0}\n\
td.name{text-align:left}\nfigure{margin:1.2em 0 2em}\nfigure img{width:100%;height:auto;\
border:1px solid #ddd}\nfigcaption{font-size:14px;margin-top:0.4em}\n\
pre{background:#f6f6f6;padding:8px;white-space:pre-wrap;word-break:break-all}\n";

/// The `width` attribute of the root element of an SVG document, pixels.
fn svg_width(svg: &str) -> Option<u32> {
    let head = &svg[svg.find("<svg")?..];
    let rest = &head[head.find("width=\"")? + 7..];
    rest[..rest.find('"')?].parse().ok()
}

/// The HTML page (no script; figures referenced as `{id}.svg` beside it).
pub fn render_html(r: &Report) -> String {
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n<h1>{}</h1>\n<p>{}</p>\n",
        esc(&r.title),
        esc(&r.title),
        esc(&r.summary)
    );
    if !r.parameters.is_empty() {
        o.push_str("<h2>Design parameters</h2>\n");
        html_table(&mut o, &param_cells(&r.parameters));
    }
    if !r.statistics.is_empty() {
        let _ = writeln!(
            o,
            "<h2>Metric statistics</h2>\n<p>{}</p>",
            esc(&r.statistics_note)
        );
        html_table(&mut o, &stats_cells(r));
    }
    for t in r.tables.iter().filter(|t| !t.cells.is_empty()) {
        let _ = writeln!(o, "<h2>{}</h2>\n<p>{}</p>", esc(&t.title), esc(&t.note));
        html_table(&mut o, &t.cells);
    }
    if !r.figures.is_empty() {
        o.push_str("<h2>Figures</h2>\n");
    }
    for (k, f) in r.figures.iter().enumerate() {
        let _ = write!(
            o,
            "<figure id=\"{id}\">\n<h3>Figure {n}. {t}</h3>\n<img src=\"{id}.svg\" alt=\"{t}\" style=\"max-width:{w}px\">\n\
             <figcaption>{c}</figcaption>\n</figure>\n",
            id = esc(&f.id),
            n = k + 1,
            t = esc(&f.title),
            c = esc(&f.caption),
            w = svg_width(&f.svg).unwrap_or(1240)
        );
    }
    if !r.settings.is_empty() {
        o.push_str("<h2>Settings</h2>\n<table>\n<tbody>\n");
        for (k, v) in &r.settings {
            let _ = writeln!(
                o,
                "<tr><td class=\"name\">{}</td><td class=\"name\">{}</td></tr>",
                esc(k),
                esc(v)
            );
        }
        o.push_str("</tbody>\n</table>\n");
    }
    let _ = write!(
        o,
        "<h2>Regenerate</h2>\n<pre>{}</pre>\n</body>\n</html>\n",
        esc(&r.command)
    );
    o
}

/// The Markdown version of [`render_html`] (figures as images `{id}.svg`).
pub fn render_markdown(r: &Report) -> String {
    let mut o = format!("# {}\n\n{}\n\n", r.title, r.summary);
    if !r.parameters.is_empty() {
        o.push_str("## Design parameters\n\n");
        md_table(&mut o, &param_cells(&r.parameters));
        o.push('\n');
    }
    if !r.statistics.is_empty() {
        let _ = write!(o, "## Metric statistics\n\n{}\n\n", r.statistics_note);
        md_table(&mut o, &stats_cells(r));
        o.push('\n');
    }
    for t in r.tables.iter().filter(|t| !t.cells.is_empty()) {
        let _ = write!(o, "## {}\n\n{}\n\n", t.title, t.note);
        md_table(&mut o, &t.cells);
        o.push('\n');
    }
    if !r.figures.is_empty() {
        o.push_str("## Figures\n\n");
    }
    for (k, f) in r.figures.iter().enumerate() {
        let _ = write!(
            o,
            "### Figure {}. {}\n\n![{}]({}.svg)\n\n{}\n\n",
            k + 1,
            f.title,
            f.title,
            f.id,
            f.caption
        );
    }
    if !r.settings.is_empty() {
        o.push_str("## Settings\n\n| setting | value |\n|---|---|\n");
        for (k, v) in &r.settings {
            let _ = writeln!(o, "| {} | {} |", md_esc(k), md_esc(v));
        }
        o.push('\n');
    }
    let _ = write!(o, "## Regenerate\n\n```sh\n{}\n```\n", r.command);
    o
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so
/// that a reader sees the old file or the new one, never a part.
///
/// # Errors
/// [`Error::Io`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let io = |e| Error::Io(path.to_path_buf(), e);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Writes every figure as `{id}.svg`, then `report.html` and `report.md`, into `dir`
/// (created when missing), each atomically. Returns the paths written, the two reports last.
///
/// # Errors
/// [`Error::Io`]; [`Error::Input`] when two figures share an id.
pub fn write_report(dir: &Path, report: &Report) -> Result<Vec<PathBuf>> {
    let mut ids: Vec<&str> = report.figures.iter().map(|f| f.id.as_str()).collect();
    ids.sort_unstable();
    if ids.windows(2).any(|w| w[0] == w[1]) {
        return Err(Error::Input("two figures share a file name".into()));
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::Io(dir.to_path_buf(), e))?;
    let mut written = Vec::new();
    for f in &report.figures {
        let p = dir.join(format!("{}.svg", f.id));
        write_atomic(&p, f.svg.as_bytes())?;
        written.push(p);
    }
    for (name, text) in [
        ("report.html", render_html(report)),
        ("report.md", render_markdown(report)),
    ] {
        let p = dir.join(name);
        write_atomic(&p, text.as_bytes())?;
        written.push(p);
    }
    Ok(written)
}
