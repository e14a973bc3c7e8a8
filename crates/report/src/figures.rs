//! The figures, as SVG strings (plotters, SVG backend).
//!
//! Spatial figures ([`inertia_figure`], [`acceleration_figure`], [`conditioning_figure`]) draw
//! one panel per design, side by side, in plane coordinates (m, equal scale on both axes and
//! the same in every panel). Colours of the drawn elements are the constants of [`style`], so
//! that a reader of the SVG can tell them apart.

use crate::data::{DesignFigureData, MetricDistribution, OptimizationHistory, PositionSample};
use crate::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Colours (SVG `#RRGGBB`) and sizes of the drawn elements.
pub mod style {
    use plotters::style::RGBColor;
    /// Inertia ellipse of the configuration with the largest eigenvalue of Λ.
    pub const ELLIPSE_MAX: RGBColor = RGBColor(0x1F, 0x5F, 0xB4);
    /// Inertia ellipse of the configuration with the smallest one (second layer).
    pub const ELLIPSE_MIN: RGBColor = RGBColor(0xE6, 0x7E, 0x0E);
    /// Arm segments and joints of the stick figures.
    pub const ARM: RGBColor = RGBColor(0x3C, 0x3C, 0x3C);
    /// Acceleration circles.
    pub const CIRCLE: RGBColor = RGBColor(0x2C, 0x8C, 0x3C);
    /// Cross at a position where the arm cannot hold itself.
    pub const CROSS: RGBColor = RGBColor(0xD6, 0x27, 0x28);
    /// Marker of an element too large to draw at the figure's scale.
    pub const OVERSIZE: RGBColor = RGBColor(0x88, 0x44, 0xAA);
    /// Cell where κ is infinite.
    pub const INFINITE: RGBColor = RGBColor(0x50, 0x50, 0x50);
    /// `#RRGGBB` of a colour, as the SVG backend writes it.
    pub fn hex(c: RGBColor) -> String {
        format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
    }
    /// Vertices of a drawn ellipse (the polyline closes with a repeat of the first).
    pub const ELLIPSE_VERTICES: usize = 72;
    /// Line colours of designs in the distribution and optimization figures.
    pub const SERIES: [RGBColor; 6] = [
        RGBColor(0x1F, 0x5F, 0xB4),
        RGBColor(0xE6, 0x7E, 0x0E),
        RGBColor(0x2C, 0x8C, 0x3C),
        RGBColor(0xD6, 0x27, 0x28),
        RGBColor(0x88, 0x44, 0xAA),
        RGBColor(0x8C, 0x56, 0x4B),
    ];
}

/// A rendered figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File stem (the report writes `{id}.svg`).
    pub id: String,
    /// Title.
    pub title: String,
    /// The SVG document.
    pub svg: String,
    /// What is drawn, in which units (one paragraph).
    pub caption: String,
}

/// Which acceleration measure the circles of [`acceleration_figure`] show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AccelerationMeasure {
    /// a_min: the largest ball about ẍ = 0 inside the acceleration polytope (exact).
    #[default]
    AMin,
    /// σ_min(E0): the isotropic bound from the acceleration ellipsoid.
    SigmaMinE0,
}

/// Scales of a spatial figure, shared by its panels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialScale {
    /// Drawing pixels per metre of the plane (both axes).
    pub px_per_m: f64,
    /// Metres of the drawing per unit of the drawn quantity (kg for ellipses, m/s² for
    /// circles); 0 for the conditioning figure.
    pub m_per_unit: f64,
    /// The grid spacing, m.
    pub spacing: f64,
}

const FONT: &str = "sans-serif";
const PANEL_MAX: u32 = 760;
const FIG_WIDTH: u32 = 1240;
const TITLE_H: u32 = 34;
const STRIP_H: u32 = 78;
const MARGIN: u32 = 12;
const X_LABEL: u32 = 44;
const Y_LABEL: u32 = 62;

fn err<E: std::fmt::Display>(e: E) -> Error {
    Error::Draw(e.to_string())
}

/// The largest of 1, 2, 5 × 10^k not above `x` (> 0).
pub fn nice_below(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let f = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    f * p
}

/// A number with 4 significant digits, plain for 1e-3 ≤ |x| < 1e5, else scientific.
pub fn fmt_num(x: f64) -> String {
    if x.is_nan() {
        "–".into()
    } else if x.is_infinite() {
        if x > 0.0 { "∞" } else { "−∞" }.into()
    } else if x == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&x.abs()) {
        let d = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

/// The smallest distance between two distinct positions of the designs, m (1 when fewer
/// than two).
fn grid_spacing(designs: &[DesignFigureData]) -> f64 {
    let mut best = f64::INFINITY;
    for d in designs {
        let p = &d.positions;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let dx = p[i].x[0] - p[j].x[0];
                let dy = p[i].x[1] - p[j].x[1];
                let r = (dx * dx + dy * dy).sqrt();
                if r > 1e-12 && r < best {
                    best = r;
                }
            }
        }
    }
    if best.is_finite() {
        best
    } else {
        1.0
    }
}

/// The bounding box of every position (padded by one spacing) and stick-figure point.
fn extent(designs: &[DesignFigureData], pad: f64) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut add = |p: [f64; 2], r: f64| {
        for a in 0..2 {
            if p[a].is_finite() {
                lo[a] = lo[a].min(p[a] - r);
                hi[a] = hi[a].max(p[a] + r);
            }
        }
    };
    for d in designs {
        for s in &d.positions {
            add(s.x, pad);
        }
        for p in d.stick_postures.iter().flatten() {
            add(*p, 0.05 * pad);
        }
    }
    for a in 0..2 {
        if !(lo[a].is_finite() && hi[a] > lo[a]) {
            lo[a] = -1.0;
            hi[a] = 1.0;
        }
    }
    (lo, hi)
}

/// The `q`-quantile (0..1) of the finite positive values, or `None`.
fn quantile(mut v: Vec<f64>, q: f64) -> Option<f64> {
    v.retain(|x| x.is_finite() && *x > 0.0);
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let k = ((v.len() - 1) as f64 * q).round() as usize;
    Some(v[k])
}

struct Panels {
    n: usize,
    panel_w: u32,
    panel_h: u32,
    lo: [f64; 2],
    hi: [f64; 2],
    px_per_m: f64,
    spacing: f64,
}

/// Panel layout of a spatial figure: one square panel per design, the same data range and
/// pixels per metre in each.
fn layout(designs: &[DesignFigureData]) -> Panels {
    let n = designs.len().max(1);
    let panel_w = (FIG_WIDTH / n as u32).min(PANEL_MAX);
    let spacing = grid_spacing(designs);
    let (lo, hi) = extent(designs, 0.6 * spacing);
    let plot_w = (panel_w - 2 * MARGIN - Y_LABEL) as f64;
    let dx = hi[0] - lo[0];
    let dy = hi[1] - lo[1];
    let px_per_m = plot_w / dx;
    let plot_h = (dy * px_per_m).ceil() as u32;
    let panel_h = plot_h + 2 * MARGIN + X_LABEL + TITLE_H + STRIP_H;
    Panels {
        n,
        panel_w,
        panel_h,
        lo,
        hi,
        px_per_m,
        spacing,
    }
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws the title and the axes of one panel; returns the chart (plot area) and the strip
/// below it for scale bars and legends.
fn spatial_panel<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    p: &Panels,
    title: &str,
) -> Result<(Chart<'a, 'b>, DrawingArea<SVGBackend<'b>, Shift>, f64)> {
    let (top, strip) = area.split_vertically(p.panel_h - STRIP_H);
    let body = top.titled(title, (FONT, 20).into_font()).map_err(err)?;
    let build = |lo: f64, hi: f64| {
        ChartBuilder::on(&body)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL)
            .y_label_area_size(Y_LABEL)
            .build_cartesian_2d(p.lo[0]..p.hi[0], lo..hi)
            .map_err(err)
    };
    // Equal scale on both axes: fit the vertical range to the plot area plotters gives.
    let span = |c: &Chart<'_, '_>| {
        let a = c.backend_coord(&(p.lo[0], p.lo[1]));
        let b = c.backend_coord(&(p.hi[0], p.hi[1]));
        ((b.0 - a.0) as f64, (a.1 - b.1) as f64)
    };
    let (sx, sy) = span(&build(p.lo[1], p.hi[1])?);
    let px_per_m = sx / (p.hi[0] - p.lo[0]);
    let mid = 0.5 * (p.lo[1] + p.hi[1]);
    let half = 0.5 * sy / px_per_m;
    let mut chart = build(mid - half, mid + half)?;
    chart
        .configure_mesh()
        .x_desc("horizontal position in the arm's plane (m)")
        .y_desc("height (m)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .bold_line_style(RGBColor(0xE4, 0xE4, 0xE4))
        .light_line_style(WHITE)
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&axis_label)
        .y_label_formatter(&axis_label)
        .draw()
        .map_err(err)?;
    Ok((chart, strip, px_per_m))
}

/// A tick label in metres: two decimals at most, no "−0".
fn axis_label(v: &f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    if r == 0.0 {
        "0".into()
    } else {
        fmt_num(r)
    }
}

fn text_left(size: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font()).pos(Pos::new(HPos::Left, VPos::Center))
}

/// A horizontal scale bar of `len_px` pixels at (x, y) in `strip`, labelled; returns the x
/// after the label.
fn scale_bar(
    strip: &DrawingArea<SVGBackend<'_>, Shift>,
    x: i32,
    y: i32,
    len_px: f64,
    label: &str,
    color: RGBColor,
) -> Result<i32> {
    let l = len_px.round().max(1.0) as i32;
    let st = color.stroke_width(3);
    strip
        .draw(&PathElement::new(vec![(x, y), (x + l, y)], st))
        .map_err(err)?;
    for xe in [x, x + l] {
        strip
            .draw(&PathElement::new(
                vec![(xe, y - 6), (xe, y + 6)],
                color.stroke_width(2),
            ))
            .map_err(err)?;
    }
    strip
        .draw(&Text::new(label.to_string(), (x + l + 8, y), text_left(14)))
        .map_err(err)?;
    Ok(x + l + 16 + (label.chars().count() as i32) * 8)
}

/// A legend entry (a short line in `color`, then the label) at (x, y); returns the x after it.
fn legend_line(
    strip: &DrawingArea<SVGBackend<'_>, Shift>,
    x: i32,
    y: i32,
    label: &str,
    color: RGBColor,
) -> Result<i32> {
    strip
        .draw(&PathElement::new(
            vec![(x, y), (x + 22, y)],
            color.stroke_width(2),
        ))
        .map_err(err)?;
    strip
        .draw(&Text::new(label.to_string(), (x + 28, y), text_left(14)))
        .map_err(err)?;
    Ok(x + 40 + (label.chars().count() as i32) * 7)
}

/// A legend entry with a cross marker; returns the x after it.
fn legend_cross(
    strip: &DrawingArea<SVGBackend<'_>, Shift>,
    x: i32,
    y: i32,
    label: &str,
) -> Result<i32> {
    for seg in [
        vec![(x + 5, y - 6), (x + 17, y + 6)],
        vec![(x + 5, y + 6), (x + 17, y - 6)],
    ] {
        strip
            .draw(&PathElement::new(seg, style::CROSS.stroke_width(2)))
            .map_err(err)?;
    }
    strip
        .draw(&Text::new(label.to_string(), (x + 28, y), text_left(14)))
        .map_err(err)?;
    Ok(x + 40 + (label.chars().count() as i32) * 7)
}

fn draw_sticks(chart: &mut Chart<'_, '_>, d: &DesignFigureData) -> Result<()> {
    for posture in &d.stick_postures {
        let pts: Vec<(f64, f64)> = posture.iter().map(|p| (p[0], p[1])).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                pts.clone(),
                style::ARM.mix(0.75).stroke_width(4),
            )))
            .map_err(err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, 4, style::ARM.mix(0.9).filled())),
            )
            .map_err(err)?;
    }
    Ok(())
}

fn oversize_marker(chart: &mut Chart<'_, '_>, x: [f64; 2], h: f64) -> Result<()> {
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x[0] - h, x[1] - h), (x[0] + h, x[1] + h)],
            style::OVERSIZE.stroke_width(2),
        )))
        .map_err(err)?;
    Ok(())
}

/// The inertia figure (Khatib & Agrawal's Fig. 2): per design, the arm as a stick figure in
/// its postures and, at each position, the projection onto the plane of the inertia ellipsoid
/// {Λu : ‖u‖ = 1} of the configuration with the largest eigenvalue of Λ (blue) and, as a
/// second layer, with the smallest (orange). One length scale (m) and one inertia scale
/// (drawn metres per kg) for every panel, with scale bars. An ellipse whose largest drawn
/// semi-axis exceeds 1.5 grid spacings is left out and its position marked by a square.
///
/// # Errors
/// [`Error::Draw`] when plotters fails; [`Error::Input`] without designs.
pub fn inertia_figure(designs: &[DesignFigureData]) -> Result<(Figure, SpatialScale)> {
    if designs.is_empty() {
        return Err(Error::Input("inertia figure: no design".into()));
    }
    let mut p = layout(designs);
    let semi: Vec<f64> = designs
        .iter()
        .flat_map(|d| d.positions.iter())
        .filter_map(|s| s.ellipse_max.map(|e| e.semi_axes[0]))
        .collect();
    let ref_kg = quantile(semi, 0.9).unwrap_or(1.0);
    let m_per_kg = 0.45 * p.spacing / ref_kg;
    let cap = 1.5 * p.spacing;
    let mut svg = String::new();
    let mut omitted = vec![0usize; designs.len()];
    let mut drawn = vec![[0usize; 2]; designs.len()];
    {
        let root = SVGBackend::with_string(&mut svg, (p.panel_w * p.n as u32, p.panel_h))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((1, p.n));
        for (k, (d, area)) in designs.iter().zip(&areas).enumerate() {
            let (mut chart, strip, px_per_m) = spatial_panel(area, &p, &d.name)?;
            p.px_per_m = px_per_m;
            draw_sticks(&mut chart, d)?;
            for s in &d.positions {
                let mut over = false;
                for (layer, (e, color)) in [
                    (s.ellipse_max, style::ELLIPSE_MAX),
                    (s.ellipse_min, style::ELLIPSE_MIN),
                ]
                .into_iter()
                .enumerate()
                {
                    let Some(e) = e else { continue };
                    if e.semi_axes[0] * m_per_kg > cap {
                        over = true;
                        continue;
                    }
                    let mut pts: Vec<(f64, f64)> = e
                        .points(s.x, m_per_kg, style::ELLIPSE_VERTICES)
                        .into_iter()
                        .map(|q| (q[0], q[1]))
                        .collect();
                    pts.push(pts[0]);
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            pts,
                            color.stroke_width(2),
                        )))
                        .map_err(err)?;
                    drawn[k][layer] += 1;
                }
                if over {
                    omitted[k] += 1;
                    oversize_marker(&mut chart, s.x, 0.12 * p.spacing)?;
                }
            }
            let len_m = nice_below(0.3 * (p.hi[0] - p.lo[0]));
            let x = scale_bar(
                &strip,
                20,
                22,
                len_m * p.px_per_m,
                &format!("{} m", fmt_num(len_m)),
                style::ARM,
            )?;
            let kg = nice_below(ref_kg * 1.5);
            scale_bar(
                &strip,
                x + 10,
                22,
                kg * m_per_kg * p.px_per_m,
                &format!("{} kg (semi-axis)", fmt_num(kg)),
                style::ELLIPSE_MAX,
            )?;
            let x = legend_line(
                &strip,
                20,
                54,
                "configuration with the largest ‖Λ‖",
                style::ELLIPSE_MAX,
            )?;
            let x = legend_line(&strip, x, 54, "with the smallest ‖Λ‖", style::ELLIPSE_MIN)?;
            if omitted[k] > 0 {
                strip
                    .draw(&Rectangle::new(
                        [(x, 48), (x + 12, 60)],
                        style::OVERSIZE.stroke_width(2),
                    ))
                    .map_err(err)?;
                strip
                    .draw(&Text::new("too large to draw", (x + 18, 54), text_left(14)))
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    let per: Vec<String> = designs
        .iter()
        .zip(&omitted)
        .zip(&drawn)
        .map(|((d, o), n)| {
            format!(
                "{}: {} positions, {} + {} ellipses drawn{}",
                d.name,
                d.positions.len(),
                n[0],
                n[1],
                if *o > 0 {
                    format!(", {o} too large to draw (squares)")
                } else {
                    String::new()
                }
            )
        })
        .collect();
    let caption = format!(
        "Inertia ellipses: at each grid position of the operational point (spacing {} m) the \
         projection onto the arm's plane of the ellipsoid {{Λu : ‖u‖ = 1}} (semi-axes the \
         eigenvalues of Λ, kg), for the configuration with the largest eigenvalue of Λ (blue) \
         and, drawn over it, with the smallest (orange). Axes in metres in the arm's vertical plane; one \
         inertia scale for every panel: 1 kg of semi-axis is drawn as {} m. The grey stick \
         figures are the arm in a few postures (joints as dots). {}.",
        fmt_num(p.spacing),
        fmt_num(m_per_kg),
        per.join("; ")
    );
    Ok((
        Figure {
            id: "inertia".into(),
            title: "Inertia ellipses over the workspace".into(),
            svg,
            caption,
        },
        SpatialScale {
            px_per_m: p.px_per_m,
            m_per_unit: m_per_kg,
            spacing: p.spacing,
        },
    ))
}

fn accel_value(s: &PositionSample, m: AccelerationMeasure) -> Option<f64> {
    match m {
        AccelerationMeasure::AMin => s.a_min,
        AccelerationMeasure::SigmaMinE0 => s.sigma_min_e0,
    }
}

/// The acceleration figure (Fig. 3): at each position a circle of radius a_min (or
/// σ_min(E0)), the acceleration available in every direction at zero velocity; a red cross
/// where the arm cannot hold itself against gravity. One acceleration scale (drawn metres per
/// m/s²) for every panel, with scale bars.
///
/// # Errors
/// As [`inertia_figure`].
pub fn acceleration_figure(
    designs: &[DesignFigureData],
    measure: AccelerationMeasure,
) -> Result<(Figure, SpatialScale)> {
    if designs.is_empty() {
        return Err(Error::Input("acceleration figure: no design".into()));
    }
    let mut p = layout(designs);
    let vals: Vec<f64> = designs
        .iter()
        .flat_map(|d| d.positions.iter())
        .filter(|s| !s.cannot_hold)
        .filter_map(|s| accel_value(s, measure))
        .collect();
    let ref_a = quantile(vals, 0.9).unwrap_or(1.0);
    let m_per_a = 0.45 * p.spacing / ref_a;
    let cap = 1.5 * p.spacing;
    let (name, what) = match measure {
        AccelerationMeasure::AMin => (
            "a_min",
            "the minimum available acceleration a_min (radius of the largest ball about ẍ = 0 \
             inside the acceleration polytope at zero velocity, exact)",
        ),
        AccelerationMeasure::SigmaMinE0 => (
            "σ_min(E0)",
            "the isotropic acceleration bound σ_min(E0) (from the acceleration ellipsoid, a \
             lower bound of a_min)",
        ),
    };
    let mut svg = String::new();
    let mut counts = vec![[0usize; 3]; designs.len()];
    {
        let root = SVGBackend::with_string(&mut svg, (p.panel_w * p.n as u32, p.panel_h))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((1, p.n));
        for (k, (d, area)) in designs.iter().zip(&areas).enumerate() {
            let (mut chart, strip, px_per_m) = spatial_panel(area, &p, &d.name)?;
            p.px_per_m = px_per_m;
            for s in &d.positions {
                if s.cannot_hold {
                    let h = 0.2 * p.spacing;
                    let (x, y) = (s.x[0], s.x[1]);
                    for seg in [
                        vec![(x - h, y - h), (x + h, y + h)],
                        vec![(x - h, y + h), (x + h, y - h)],
                    ] {
                        chart
                            .draw_series(std::iter::once(PathElement::new(
                                seg,
                                style::CROSS.stroke_width(2),
                            )))
                            .map_err(err)?;
                    }
                    counts[k][1] += 1;
                    continue;
                }
                let Some(a) = accel_value(s, measure).filter(|a| a.is_finite() && *a > 0.0) else {
                    continue;
                };
                if a * m_per_a > cap {
                    oversize_marker(&mut chart, s.x, 0.12 * p.spacing)?;
                    counts[k][2] += 1;
                    continue;
                }
                let r = (a * m_per_a * p.px_per_m).round().max(1.0) as i32;
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (s.x[0], s.x[1]),
                        r,
                        style::CIRCLE.stroke_width(2),
                    )))
                    .map_err(err)?;
                counts[k][0] += 1;
            }
            let len_m = nice_below(0.3 * (p.hi[0] - p.lo[0]));
            let x = scale_bar(
                &strip,
                20,
                22,
                len_m * p.px_per_m,
                &format!("{} m", fmt_num(len_m)),
                style::ARM,
            )?;
            let a = nice_below(ref_a * 1.5);
            scale_bar(
                &strip,
                x + 10,
                22,
                a * m_per_a * p.px_per_m,
                &format!("{} m/s² (radius)", fmt_num(a)),
                style::CIRCLE,
            )?;
            let x = legend_line(
                &strip,
                20,
                54,
                &format!("{name} (circle radius)"),
                style::CIRCLE,
            )?;
            let x = legend_cross(&strip, x, 54, "cannot hold itself")?;
            if counts[k][2] > 0 {
                strip
                    .draw(&Rectangle::new(
                        [(x, 48), (x + 12, 60)],
                        style::OVERSIZE.stroke_width(2),
                    ))
                    .map_err(err)?;
                strip
                    .draw(&Text::new("too large to draw", (x + 18, 54), text_left(14)))
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    let per: Vec<String> = designs
        .iter()
        .zip(&counts)
        .map(|(d, c)| {
            format!(
                "{}: {} circles, {} positions where it cannot hold itself{} ({})",
                d.name,
                c[0],
                c[1],
                if c[2] > 0 {
                    format!(", {} too large to draw (squares)", c[2])
                } else {
                    String::new()
                },
                d.selection
            )
        })
        .collect();
    let caption = format!(
        "Acceleration available in every direction: at each grid position (spacing {} m) a \
         circle whose radius is {what}, m/s², drawn at {} m per m/s² in every panel. A red \
         cross marks a position where the arm cannot hold itself against gravity (a_min ≤ 0). \
         Axes in metres in the arm's vertical plane. {}.",
        fmt_num(p.spacing),
        fmt_num(m_per_a),
        per.join("; ")
    );
    Ok((
        Figure {
            id: "acceleration".into(),
            title: "Acceleration available over the workspace".into(),
            svg,
            caption,
        },
        SpatialScale {
            px_per_m: p.px_per_m,
            m_per_unit: m_per_a,
            spacing: p.spacing,
        },
    ))
}

/// A perceptually ordered colour map (dark blue → teal → yellow) at t in [0, 1].
pub fn colormap(t: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = STOPS.iter().position(|s| s.0 >= t).unwrap_or(4).max(1);
    let (t0, c0) = STOPS[k - 1];
    let (t1, c1) = STOPS[k];
    let f = (t - t0) / (t1 - t0);
    let c = |a: usize| (c0[a] + f * (c1[a] - c0[a])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// Round tick values in [1, top] for a log axis: 1, 2, 5 × 10^k (1 and 10^k alone when that
/// gives more than 9; 1, 1.5, 2, 3, 5, 7 × 10^k when fewer than 3).
fn log_ticks(top: f64) -> Vec<f64> {
    let within = |m: &[f64]| -> Vec<f64> {
        let mut v = Vec::new();
        let mut p = 1.0;
        while p <= top * (1.0 + 1e-9) {
            for f in m {
                let x = f * p;
                if x <= top * (1.0 + 1e-9) {
                    v.push(x);
                }
            }
            p *= 10.0;
        }
        v
    };
    let v = within(&[1.0, 2.0, 5.0]);
    if v.len() > 9 {
        within(&[1.0])
    } else if v.len() < 3 {
        within(&[1.0, 1.5, 2.0, 3.0, 5.0, 7.0])
    } else {
        v
    }
}

/// Mean and std/mean of the finite values (plain, over positions).
fn uniformity(v: &[f64]) -> Option<(f64, f64)> {
    let v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    Some((mean, var.sqrt() / mean.abs()))
}

/// The conditioning figure (Fig. 4): κ(E0) at each position as a coloured cell (log scale
/// from κ = 1), with a colour bar; dark grey where κ(E0) is infinite. The caption gives each
/// design's uniformity std/mean of κ(E0) over the positions (finite values, unweighted).
///
/// # Errors
/// As [`inertia_figure`].
pub fn conditioning_figure(designs: &[DesignFigureData]) -> Result<Figure> {
    if designs.is_empty() {
        return Err(Error::Input("conditioning figure: no design".into()));
    }
    let mut p = layout(designs);
    let all: Vec<f64> = designs
        .iter()
        .flat_map(|d| d.positions.iter())
        .filter_map(|s| s.kappa_e0)
        .filter(|k| k.is_finite() && *k >= 1.0)
        .collect();
    let top = all.iter().fold(1.0f64, |a, &b| a.max(b)).log10().max(0.1);
    let top = (top * 10.0).ceil() / 10.0;
    let color_of = |k: f64| colormap(k.max(1.0).log10() / top);
    let h = 0.5 * p.spacing;
    let mut svg = String::new();
    let mut stats = Vec::new();
    {
        let root = SVGBackend::with_string(&mut svg, (p.panel_w * p.n as u32, p.panel_h))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((1, p.n));
        for (d, area) in designs.iter().zip(&areas) {
            let (mut chart, strip, px_per_m) = spatial_panel(area, &p, &d.name)?;
            p.px_per_m = px_per_m;
            let mut vals = Vec::new();
            let mut n_inf = 0;
            for s in &d.positions {
                let Some(k) = s.kappa_e0 else { continue };
                let c = if k.is_finite() {
                    vals.push(k);
                    color_of(k)
                } else {
                    n_inf += 1;
                    style::INFINITE
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(s.x[0] - h, s.x[1] - h), (s.x[0] + h, s.x[1] + h)],
                        c.filled(),
                    )))
                    .map_err(err)?;
            }
            draw_sticks(&mut chart, d)?;
            stats.push((uniformity(&vals), vals.len(), n_inf));
            // Colour bar: κ from 1 to 10^top, log scale.
            let (x0, w, y0, hb) = (20i32, (p.panel_w as i32 - 60).min(420), 10i32, 16i32);
            let steps = 64;
            for i in 0..steps {
                let t = (i as f64 + 0.5) / steps as f64;
                let xa = x0 + (w * i) / steps;
                let xb = x0 + (w * (i + 1)) / steps;
                strip
                    .draw(&Rectangle::new(
                        [(xa, y0), (xb, y0 + hb)],
                        colormap(t).filled(),
                    ))
                    .map_err(err)?;
            }
            strip
                .draw(&Rectangle::new(
                    [(x0, y0), (x0 + w, y0 + hb)],
                    BLACK.stroke_width(1),
                ))
                .map_err(err)?;
            for v in log_ticks(10f64.powf(top)) {
                let x = x0 + (w as f64 * v.log10() / top).round() as i32;
                strip
                    .draw(&PathElement::new(
                        vec![(x, y0 + hb), (x, y0 + hb + 4)],
                        BLACK.stroke_width(1),
                    ))
                    .map_err(err)?;
                strip
                    .draw(&Text::new(
                        fmt_num(v),
                        (x, y0 + hb + 14),
                        TextStyle::from((FONT, 13).into_font())
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    ))
                    .map_err(err)?;
            }
            strip
                .draw(&Text::new(
                    "κ(E0), dimensionless, log scale",
                    (x0 + w + 12, y0 + hb / 2),
                    text_left(14),
                ))
                .map_err(err)?;
            strip
                .draw(&Rectangle::new(
                    [(x0, 54), (x0 + 14, 68)],
                    style::INFINITE.filled(),
                ))
                .map_err(err)?;
            strip
                .draw(&Text::new("κ(E0) = ∞", (x0 + 20, 61), text_left(14)))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    let per: Vec<String> = designs
        .iter()
        .zip(&stats)
        .map(|(d, (u, n, inf))| {
            let u = u.map_or("no finite value".to_string(), |(m, cv)| {
                format!("mean {} , std/mean {}", fmt_num(m), fmt_num(cv))
            });
            format!(
                "{}: {u} over {n} positions{} ({})",
                d.name,
                if *inf > 0 {
                    format!(", κ = ∞ at {inf}")
                } else {
                    String::new()
                },
                d.selection
            )
        })
        .collect();
    let caption = format!(
        "Conditioning of the acceleration characteristics: κ(E0) = σ_max/σ_min of E0 = W E N0 \
         (dimensionless) at each grid position (cells of {} m), colour on a log scale from 1 \
         (isotropic) to {}; dark grey where κ(E0) = ∞ (a torque bound used up). Axes in \
         metres in the arm's vertical plane. Uniformity (std/mean over the positions, \
         unweighted): {}.",
        fmt_num(p.spacing),
        fmt_num(10f64.powf(top)),
        per.join("; ")
    );
    Ok(Figure {
        id: "conditioning".into(),
        title: "Conditioning κ(E0) over the workspace".into(),
        svg,
        caption,
    })
}

/// Log-scale floor of the optimization figures.
const LOG_FLOOR: f64 = 1e-12;

/// The optimization figure: per iteration of each step, the cost relative to the step's
/// first iterate, the constraint violation and the KKT residual (the last two on log scales,
/// values below 1e-12 drawn at 1e-12), one line per step.
///
/// # Errors
/// [`Error::Input`] when no step has an iteration; [`Error::Draw`].
pub fn optimization_figure(history: &OptimizationHistory) -> Result<Figure> {
    let steps: Vec<_> = history
        .steps
        .iter()
        .filter(|s| !s.iterations.is_empty())
        .collect();
    if steps.is_empty() {
        return Err(Error::Input("optimization figure: no iteration".into()));
    }
    let max_iter = steps
        .iter()
        .flat_map(|s| s.iterations.iter().map(|r| r.iter))
        .max()
        .unwrap_or(1)
        .max(1) as f64;
    type Getter = fn(&crate::IterationRow, f64) -> f64;
    let panels: [(&str, Getter, bool); 3] = [
        (
            "cost / cost at the step's start (1)",
            |r, c0| r.cost / c0,
            false,
        ),
        ("constraint violation (log)", |r, _| r.violation, true),
        ("KKT residual (log)", |r, _| r.kkt, true),
    ];
    // One legend for the three panels, above them (a legend inside a panel hides its
    // curves), in rows of what fits the width.
    let entry_width = |name: &str| 40 + name.chars().count() as i32 * 7;
    let mut rows = vec![Vec::new()];
    let mut used = MARGIN as i32;
    for (k, s) in steps.iter().enumerate() {
        let wk = entry_width(&s.name) + 16;
        if used + wk > FIG_WIDTH as i32 - MARGIN as i32 && !rows[rows.len() - 1].is_empty() {
            rows.push(Vec::new());
            used = MARGIN as i32;
        }
        used += wk;
        let last = rows.len() - 1;
        rows[last].push(k);
    }
    let legend_h = 26 * rows.len() as u32 + 8;
    let (w, h) = (FIG_WIDTH, 400u32 + legend_h);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (strip, body) = root.split_vertically(legend_h);
        for (r, row) in rows.iter().enumerate() {
            let mut x = MARGIN as i32 + 8;
            for &k in row {
                let c = style::SERIES[k % style::SERIES.len()];
                x = legend_line(&strip, x, 18 + 26 * r as i32, &steps[k].name, c)? + 16;
            }
        }
        let areas = body.split_evenly((1, 3));
        for (area, (label, get, log)) in areas.iter().zip(panels) {
            let series: Vec<(String, Vec<(f64, f64)>)> = steps
                .iter()
                .map(|s| {
                    let c0 = s.iterations[0].cost;
                    let c0 = if c0 != 0.0 && c0.is_finite() {
                        c0.abs()
                    } else {
                        1.0
                    };
                    let pts = s
                        .iterations
                        .iter()
                        .map(|r| {
                            let v = get(r, c0);
                            let v = if log {
                                v.abs().max(LOG_FLOOR).log10()
                            } else {
                                v
                            };
                            (r.iter as f64, v)
                        })
                        .filter(|p| p.1.is_finite())
                        .collect();
                    (s.name.clone(), pts)
                })
                .collect();
            let (mut lo, mut hi) = series
                .iter()
                .flat_map(|s| s.1.iter().map(|p| p.1))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            if !(lo.is_finite() && hi.is_finite()) {
                (lo, hi) = (0.0, 1.0);
            }
            if log {
                lo = lo.floor();
                hi = hi.ceil().max(lo + 1.0);
            } else {
                let pad = 0.05 * (hi - lo).max(1e-9 * hi.abs().max(1.0));
                lo -= pad;
                hi += pad;
            }
            let mut chart = ChartBuilder::on(area)
                .margin(MARGIN)
                .caption(label, (FONT, 17))
                .x_label_area_size(X_LABEL)
                .y_label_area_size(Y_LABEL + 8)
                .build_cartesian_2d(0.0..max_iter, lo..hi)
                .map_err(err)?;
            let fmt_y = move |v: &f64| {
                if log {
                    format!("1e{}", v.round() as i32)
                } else {
                    fmt_num(*v)
                }
            };
            chart
                .configure_mesh()
                .x_desc("iteration")
                .label_style((FONT, 14))
                .axis_desc_style((FONT, 15))
                .bold_line_style(RGBColor(0xE4, 0xE4, 0xE4))
                .light_line_style(WHITE)
                .y_labels(if log { (hi - lo) as usize + 1 } else { 8 })
                .y_label_formatter(&fmt_y)
                .x_label_formatter(&|v| format!("{}", v.round() as i64))
                .draw()
                .map_err(err)?;
            for (k, (_, pts)) in series.into_iter().enumerate() {
                let c = style::SERIES[k % style::SERIES.len()];
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        pts.clone(),
                        c.stroke_width(2),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    let names: Vec<String> = steps
        .iter()
        .map(|s| {
            format!(
                "{} ({} iterations)",
                s.name,
                s.iterations.len().saturating_sub(1)
            )
        })
        .collect();
    Ok(Figure {
        id: "optimization".into(),
        title: "Optimization history".into(),
        svg,
        caption: format!(
            "Per SQP iteration of each step: the cost divided by its value at the step's start \
             (dimensionless), the constraint violation (in the constraints' units) and the KKT \
             residual, both on log scales (values below 1e-12 drawn at 1e-12). Steps: {}.",
            names.join("; ")
        ),
    })
}

/// The distribution figure: per metric a panel with the empirical CDF over the workspace
/// (weighted fraction of the workspace with a value ≤ x) of every design, overlaid. The value
/// axis is logarithmic when every value is positive and they span more than a factor 50.
///
/// # Errors
/// [`Error::Input`] without metrics; [`Error::Draw`].
pub fn distribution_figure(metrics: &[MetricDistribution]) -> Result<Figure> {
    if metrics.is_empty() {
        return Err(Error::Input("distribution figure: no metric".into()));
    }
    let cols = 2usize.min(metrics.len());
    let rows = metrics.len().div_ceil(cols);
    let (pw, ph) = (FIG_WIDTH / cols as u32, 330u32);
    let mut svg = String::new();
    let designs: Vec<&str> = metrics[0]
        .designs
        .iter()
        .map(|d| d.design.as_str())
        .collect();
    {
        let root = SVGBackend::with_string(&mut svg, (pw * cols as u32, ph * rows as u32))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((rows, cols));
        for (m, area) in metrics.iter().zip(&areas) {
            let cdfs: Vec<Vec<[f64; 2]>> = (0..m.designs.len()).map(|k| m.cdf(k)).collect();
            let (lo, hi) = cdfs
                .iter()
                .flatten()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p[0]), b.max(p[0]))
                });
            let log = lo > 0.0 && hi / lo > 50.0;
            let tr = |x: f64| if log { x.log10() } else { x };
            let (mut a, mut b) = if lo.is_finite() {
                (tr(lo), tr(hi))
            } else {
                (0.0, 1.0)
            };
            if log {
                a = a.floor();
                b = b.ceil();
            } else {
                let pad = 0.03 * (b - a).max(1e-9 * a.abs().max(1e-300));
                a -= pad;
                b += pad;
            }
            if a >= b {
                a -= 0.5;
                b += 0.5;
            }
            let n_labels = if log { (b - a) as usize + 1 } else { 6 };
            let unit = if m.unit == "1" {
                "dimensionless".to_string()
            } else {
                m.unit.clone()
            };
            let x_desc = format!(
                "{} ({}{})",
                m.metric,
                unit,
                if log { ", log scale" } else { "" }
            );
            let mut chart = ChartBuilder::on(area)
                .margin(MARGIN)
                .caption(&m.metric, (FONT, 17))
                .x_label_area_size(X_LABEL)
                .y_label_area_size(Y_LABEL)
                .build_cartesian_2d(a..b, 0.0..1.02)
                .map_err(err)?;
            let fmt_x = move |v: &f64| {
                if log {
                    fmt_num(10f64.powf(*v))
                } else {
                    fmt_num(*v)
                }
            };
            chart
                .configure_mesh()
                .x_desc(x_desc)
                .y_desc("fraction of workspace")
                .label_style((FONT, 13))
                .axis_desc_style((FONT, 14))
                .bold_line_style(RGBColor(0xE4, 0xE4, 0xE4))
                .light_line_style(WHITE)
                .x_labels(n_labels)
                .y_labels(6)
                .x_label_formatter(&fmt_x)
                .draw()
                .map_err(err)?;
            for (k, (d, cdf)) in m.designs.iter().zip(&cdfs).enumerate() {
                let c = style::SERIES[k % style::SERIES.len()];
                let mut pts = Vec::with_capacity(2 * cdf.len() + 1);
                let mut prev = 0.0;
                for p in cdf {
                    pts.push((tr(p[0]), prev));
                    pts.push((tr(p[0]), p[1]));
                    prev = p[1];
                }
                chart
                    .draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(2))))
                    .map_err(err)?
                    .label(d.design.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .label_font((FONT, 13))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(0xA0, 0xA0, 0xA0))
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    let names: Vec<String> = metrics
        .iter()
        .map(|m| format!("{} ({})", m.metric, m.unit))
        .collect();
    Ok(Figure {
        id: "distributions".into(),
        title: "Distributions over the workspace".into(),
        svg,
        caption: format!(
            "Empirical distribution functions over the workspace: for each metric, the \
             fraction of the workspace (by the weight w(q)) where the metric is at most the \
             value on the horizontal axis, for {}. A curve that ends below 1 has the rest of \
             its weight at +∞. Metrics: {}.",
            designs.join(", "),
            names.join(", ")
        ),
    })
}

/// One point of a trade-off front: a label and three ratios to a baseline (dimensionless).
#[derive(Debug, Clone, PartialEq)]
pub struct FrontPoint {
    /// Label drawn beside the point (e.g. the sweep index).
    pub label: String,
    /// Ratio on the horizontal axis.
    pub x: f64,
    /// Ratio on the vertical axis.
    pub y: f64,
    /// Third ratio, written in the label.
    pub z: f64,
}

/// The trade-off front between three ratios to a baseline: `x` against `y` with each point's
/// label and its `z`; the axis names carry the ratios' meaning.
pub fn front_figure(
    points: &[FrontPoint],
    x_name: &str,
    y_name: &str,
    z_name: &str,
) -> Result<Figure> {
    let pts: Vec<&FrontPoint> = points
        .iter()
        .filter(|p| p.x.is_finite() && p.y.is_finite())
        .collect();
    if pts.is_empty() {
        return Err(Error::Input("front figure: no finite point".into()));
    }
    let span = |f: fn(&FrontPoint) -> f64| {
        let (lo, hi) = pts
            .iter()
            .map(|p| f(p))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let pad = 0.08 * (hi - lo).max(0.05 * hi.abs().max(1e-3));
        (lo - pad, hi + pad)
    };
    let (x0, x1) = span(|p| p.x);
    let (y0, y1) = span(|p| p.y);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(MARGIN + 8)
            .caption("trade-off front (ratios to the baseline)", (FONT, 18))
            .x_label_area_size(X_LABEL)
            .y_label_area_size(Y_LABEL + 8)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x_name)
            .y_desc(y_name)
            .label_style((FONT, 13))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Circle::new((p.x, p.y), 5, BLUE.filled())),
            )
            .map_err(err)?;
        chart
            .draw_series(pts.iter().map(|p| {
                // Labels of points in the right half end at the point, so none leaves the plot.
                let h = if p.x > 0.5 * (x0 + x1) {
                    HPos::Right
                } else {
                    HPos::Left
                };
                Text::new(
                    format!("  {} ({z_name} {})  ", p.label, fmt_num(p.z)),
                    (p.x, p.y),
                    (FONT, 12)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(h, VPos::Bottom)),
                )
            }))
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(Figure {
        id: "front".into(),
        title: "Trade-off front".into(),
        svg,
        caption: format!(
            "One point per sweep point of the cost weights: {x_name} against {y_name}, both as \
             ratios to the baseline (dimensionless); the label gives the sweep index and {z_name}."
        ),
    })
}
