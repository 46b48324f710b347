//! Plots of the readable reports (`report.html`, `plan.html`), drawn by `plotters` into inline
//! SVG strings: line plots, horizontal (grouped) bar charts and a polar plot.
//!
//! The tick positions are chosen here and handed to plotters as its key points, so that every
//! label is the exact value at its position ([`fmt_tick`] prints the shortest decimal of the
//! value, never a rounded one) and no two labels of an axis are equal. Linear axes get 1-2-5
//! steps; logarithmic axes decades (with 2 and 5 in between when the data spans fewer than two
//! decades, light grid lines at 2…9). Legends are drawn in their own strip below the plotting
//! area, so that they never cover a curve.
//!
//! Each plot is wrapped in a `<figure>` whose `data-x-scale` / `data-y-scale` attributes name
//! the scale of each axis (`linear`, `log`, `category`, `none`); `tests/report_plots.rs` checks
//! every numeric tick label against its position with those scales.
//!
//! Text: plotters is built without its font features, so it lays text out with its built-in
//! size estimate and writes SVG `<text>` elements that the browser renders: no font file is read
//! at any point, on any machine.

use plotters::coord::ranged1d::{
    AsRangedCoord, DefaultFormatting, KeyPointHint, Ranged, ValueFormatter,
};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Width of every plot, px.
pub const W: u32 = 680;
/// Height of the plotting part (without the legend strip), px.
pub const H: u32 = 320;
const FONT: &str = "sans-serif";
const LABEL_SIZE: u32 = 15;
const LEGEND_ROW: u32 = 18;

/// Colours of the series, in order (colour-blind-safe "tab10" start).
pub const COLOURS: [(u8, u8, u8); 8] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (255, 127, 14),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (23, 190, 207),
];

fn colour(i: usize) -> RGBColor {
    let (r, g, b) = COLOURS[i % COLOURS.len()];
    RGBColor(r, g, b)
}

/// Scale of an axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

impl Scale {
    pub fn as_str(self) -> &'static str {
        match self {
            Scale::Linear => "linear",
            Scale::Log => "log",
        }
    }

    /// Logarithmic when every value is positive and they span at least `decades` decades
    /// (max/min ≥ 10^decades), linear otherwise.
    pub fn auto(values: impl IntoIterator<Item = f64>, decades: f64) -> Scale {
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for v in values.into_iter().filter(|v| v.is_finite()) {
            if v <= 0.0 {
                return Scale::Linear;
            }
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if hi > 0.0 && hi / lo >= 10f64.powf(decades) {
            Scale::Log
        } else {
            Scale::Linear
        }
    }
}

/// One axis of a plot.
#[derive(Debug, Clone)]
pub struct Axis {
    pub label: String,
    pub scale: Scale,
    /// Linear axes: extend the range to 0.
    pub include_zero: bool,
}

impl Axis {
    pub fn linear(label: &str) -> Axis {
        Axis {
            label: label.into(),
            scale: Scale::Linear,
            include_zero: false,
        }
    }
    pub fn log(label: &str) -> Axis {
        Axis {
            label: label.into(),
            scale: Scale::Log,
            include_zero: false,
        }
    }
    pub fn from_zero(mut self) -> Axis {
        self.include_zero = true;
        self
    }
    pub fn with_scale(mut self, s: Scale) -> Axis {
        self.scale = s;
        self
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    Solid,
    Dashed,
    Dotted,
}

/// Marker at each point of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    None,
    Circle,
    Cross,
}

/// A data series of a line plot.
#[derive(Debug, Clone)]
pub struct Line {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub stroke: Stroke,
    pub mark: Mark,
    /// Index into [`COLOURS`]; `None`: black (reference lines).
    pub colour: Option<usize>,
}

impl Line {
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, colour: usize) -> Line {
        Line {
            name: name.into(),
            points,
            stroke: Stroke::Solid,
            mark: Mark::None,
            colour: Some(colour),
        }
    }
    pub fn stroke(mut self, s: Stroke) -> Line {
        self.stroke = s;
        self
    }
    pub fn mark(mut self, m: Mark) -> Line {
        self.mark = m;
        self
    }
}

/// A straight reference line across the plot (design life, recommended interval, a bound).
#[derive(Debug, Clone)]
pub enum Ref {
    /// Vertical line at x.
    X(f64, String),
    /// Horizontal line at y.
    Y(f64, String),
}

/// A rendered plot: SVG and the scales of its axes.
#[derive(Debug, Clone)]
pub struct Figure {
    pub svg: String,
    pub x_scale: &'static str,
    pub y_scale: &'static str,
}

impl Figure {
    /// `<figure id=… data-x-scale=… data-y-scale=…>svg</figure>`.
    pub fn html(&self, id: &str) -> String {
        format!(
            "<figure id=\"{id}\" data-x-scale=\"{}\" data-y-scale=\"{}\">{}</figure>",
            self.x_scale, self.y_scale, self.svg
        )
    }

    fn message(title: &str, text: &str) -> Figure {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (W, 80)).into_drawing_area();
            let _ = root.fill(&WHITE);
            let style = (FONT, LABEL_SIZE + 2)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            let _ = root.draw(&Text::new(
                title.to_string(),
                (W as i32 / 2, 8),
                style.clone(),
            ));
            let _ = root.draw(&Text::new(text.to_string(), (W as i32 / 2, 40), style));
            let _ = root.present();
        }
        Figure {
            svg,
            x_scale: "none",
            y_scale: "none",
        }
    }
}

/// The value printed exactly: 12 significant digits at most (so that 0.1 + 0.2 reads "0.3"),
/// plain decimals between 1e-3 and 1e5, otherwise `1.5e8`.
pub fn fmt_tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            format!("{v}")
        };
    }
    let v: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn pow10(e: i32) -> f64 {
    // Parsing gives the closest double to 10^e (powi accumulates rounding for large |e|).
    format!("1e{e}").parse().unwrap_or(10f64.powi(e))
}

/// Range and tick values of one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    pub lo: f64,
    pub hi: f64,
    /// Labelled ticks (with grid lines).
    pub bold: Vec<f64>,
    /// Unlabelled grid lines.
    pub light: Vec<f64>,
}

/// 1-2-5 ticks covering [min, max] with about `target` intervals.
pub fn linear_ticks(min: f64, max: f64, target: usize) -> Ticks {
    let (mut min, mut max) = (min, max);
    if !(min.is_finite() && max.is_finite()) {
        (min, max) = (0.0, 1.0);
    }
    if max <= min {
        let d = if min == 0.0 { 1.0 } else { 0.1 * min.abs() };
        (min, max) = (min - d, max + d);
    }
    let raw = (max - min) / target.max(1) as f64;
    let e = raw.log10().floor() as i32;
    let mag = pow10(e);
    let m = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|m| m * mag >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0);
    let step = m * mag;
    let k0 = (min / step + 1e-9).floor() as i64;
    let k1 = (max / step - 1e-9).ceil() as i64;
    let clean = |k: i64| -> f64 {
        let v = k as f64 * step;
        format!("{v:.11e}").parse().unwrap_or(v)
    };
    let bold: Vec<f64> = (k0..=k1).map(clean).collect();
    Ticks {
        lo: clean(k0),
        hi: clean(k1),
        bold,
        light: Vec::new(),
    }
}

/// Decade ticks covering [min, max] (both > 0), with 2 and 5 labelled too when the range spans
/// fewer than three decades; light lines at 2…9 of each decade.
pub fn log_ticks(min: f64, max: f64) -> Ticks {
    let (mut min, mut max) = (min, max);
    if !(min > 0.0 && min.is_finite()) {
        min = 1.0;
    }
    if !(max > min && max.is_finite()) {
        max = min * 10.0;
    }
    let e0 = (min.log10() + 1e-12).floor() as i32;
    let mut e1 = (max.log10() - 1e-12).ceil() as i32;
    if e1 <= e0 {
        e1 = e0 + 1;
    }
    let decades = (e1 - e0) as usize;
    let stride = decades.div_ceil(8).max(1);
    let mut bold = Vec::new();
    let mut light = Vec::new();
    for e in e0..=e1 {
        let d = pow10(e);
        if ((e - e0) as usize).is_multiple_of(stride) {
            bold.push(d);
        } else {
            light.push(d);
        }
        if e == e1 {
            break;
        }
        for m in 2..=9 {
            let v: f64 = format!("{m}e{e}").parse().unwrap_or(m as f64 * d);
            if decades < 3 && (m == 2 || m == 5) {
                bold.push(v);
            } else if stride == 1 {
                light.push(v);
            }
        }
    }
    Ticks {
        lo: pow10(e0),
        hi: pow10(e1),
        bold,
        light,
    }
}

fn ticks_for(axis: &Axis, values: &[f64]) -> Ticks {
    let vals: Vec<f64> = values
        .iter()
        .copied()
        .filter(|v| v.is_finite() && (axis.scale == Scale::Linear || *v > 0.0))
        .collect();
    let mut lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
    let mut hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    match axis.scale {
        Scale::Linear => {
            if axis.include_zero {
                lo = lo.min(0.0);
                hi = hi.max(0.0);
            }
            linear_ticks(lo, hi, 6)
        }
        Scale::Log => log_ticks(lo, hi),
    }
}

type Err = String;

fn err<E: std::fmt::Debug>(e: E) -> Err {
    format!("{e:?}")
}

/// Legend entries: name, colour, stroke, mark.
struct Entry {
    name: String,
    colour: RGBColor,
    stroke: Stroke,
    mark: Mark,
    /// A filled box instead of a line sample (bar charts).
    boxed: bool,
}

fn legend_columns(entries: &[Entry]) -> u32 {
    let longest = entries
        .iter()
        .map(|e| e.name.chars().count())
        .max()
        .unwrap_or(0);
    if longest > 34 {
        1
    } else if longest > 20 {
        2
    } else {
        3
    }
}

fn legend_height(entries: &[Entry]) -> u32 {
    if entries.is_empty() {
        return 0;
    }
    let cols = legend_columns(entries);
    (entries.len() as u32).div_ceil(cols) * LEGEND_ROW + 10
}

/// Draw the legend strip (below the plotting area: it covers nothing).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[Entry],
    left: i32,
) -> Result<(), Err> {
    let cols = legend_columns(entries) as i32;
    let (w, _) = area.dim_in_pixel();
    let col_w = (w as i32 - left - 10) / cols;
    for (i, e) in entries.iter().enumerate() {
        let (c, r) = (i as i32 % cols, i as i32 / cols);
        let x = left + c * col_w;
        let y = 6 + r * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        let style = ShapeStyle::from(&e.colour).stroke_width(2);
        if e.boxed {
            area.draw(&Rectangle::new(
                [(x, y - 5), (x + 24, y + 5)],
                e.colour.filled(),
            ))
            .map_err(err)?;
        } else {
            match e.stroke {
                Stroke::Solid => area
                    .draw(&PathElement::new(vec![(x, y), (x + 24, y)], style))
                    .map_err(err)?,
                Stroke::Dashed | Stroke::Dotted => {
                    let (on, off) = if e.stroke == Stroke::Dashed {
                        (6, 3)
                    } else {
                        (2, 3)
                    };
                    let mut a = x;
                    while a < x + 24 {
                        area.draw(&PathElement::new(
                            vec![(a, y), ((a + on).min(x + 24), y)],
                            style,
                        ))
                        .map_err(err)?;
                        a += on + off;
                    }
                }
            }
            draw_mark(area, e.mark, (x + 12, y), e.colour)?;
        }
        area.draw(&Text::new(
            e.name.clone(),
            (x + 30, y),
            (FONT, LABEL_SIZE)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
    }
    Ok(())
}

fn draw_mark<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    mark: Mark,
    at: (i32, i32),
    c: RGBColor,
) -> Result<(), Err> {
    match mark {
        Mark::None => Ok(()),
        Mark::Circle => area.draw(&Circle::new(at, 3, c.filled())).map_err(err),
        Mark::Cross => area
            .draw(&Cross::new(at, 4, c.stroke_width(2)))
            .map_err(err),
    }
}

fn entry(l: &Line) -> Entry {
    Entry {
        name: l.name.clone(),
        colour: l.colour.map_or(BLACK, colour),
        stroke: l.stroke,
        mark: l.mark,
        boxed: false,
    }
}

/// A line plot titled `title`; reference lines are drawn dashed black (grey for a second one)
/// and listed in the legend.
pub fn line_plot(title: &str, x: &Axis, y: &Axis, lines: &[Line], refs: &[Ref]) -> Figure {
    let ok = |p: &(f64, f64)| {
        p.0.is_finite()
            && p.1.is_finite()
            && (x.scale == Scale::Linear || p.0 > 0.0)
            && (y.scale == Scale::Linear || p.1 > 0.0)
    };
    let lines: Vec<Line> = lines
        .iter()
        .map(|l| Line {
            points: l.points.iter().copied().filter(ok).collect(),
            ..l.clone()
        })
        .filter(|l| !l.points.is_empty())
        .collect();
    if lines.is_empty() {
        return Figure::message(title, "no data");
    }
    let mut xs: Vec<f64> = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.0))
        .collect();
    let mut ys: Vec<f64> = lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1))
        .collect();
    for r in refs {
        match r {
            Ref::X(v, _) => xs.push(*v),
            Ref::Y(v, _) => ys.push(*v),
        }
    }
    let tx = ticks_for(x, &xs);
    let ty = ticks_for(y, &ys);
    let mut ref_lines = Vec::new();
    for (i, r) in refs.iter().enumerate() {
        let (pts, name) = match r {
            Ref::X(v, n) => (vec![(*v, ty.lo), (*v, ty.hi)], n),
            Ref::Y(v, n) => (vec![(tx.lo, *v), (tx.hi, *v)], n),
        };
        ref_lines.push(Line {
            name: name.clone(),
            points: pts,
            stroke: if i == 0 {
                Stroke::Dashed
            } else {
                Stroke::Dotted
            },
            mark: Mark::None,
            colour: None,
        });
    }
    let all: Vec<Line> = lines.into_iter().chain(ref_lines).collect();
    // Unnamed series (the second edge of a band) have no legend entry.
    let entries: Vec<Entry> = all
        .iter()
        .filter(|l| !l.name.is_empty())
        .map(entry)
        .collect();
    let r = match (x.scale, y.scale) {
        (Scale::Linear, Scale::Linear) => draw_xy(title, x, y, &tx, &ty, &all, &entries, lin, lin),
        (Scale::Log, Scale::Linear) => draw_xy(title, x, y, &tx, &ty, &all, &entries, log, lin),
        (Scale::Linear, Scale::Log) => draw_xy(title, x, y, &tx, &ty, &all, &entries, lin, log),
        (Scale::Log, Scale::Log) => draw_xy(title, x, y, &tx, &ty, &all, &entries, log, log),
    };
    match r {
        Ok(svg) => Figure {
            svg,
            x_scale: x.scale.as_str(),
            y_scale: y.scale.as_str(),
        },
        Err(e) => Figure::message(title, &format!("plot failed: {e}")),
    }
}

/// An axis with the ticks of [`Ticks`] (plotters' `WithKeyPoints` does not keep the f64
/// formatter; the labels come from [`fmt_tick`] anyway).
struct Ticked<R> {
    inner: R,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl<R: Ranged<ValueType = f64>> Ranged for Ticked<R> {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(v, limit)
    }
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
    fn axis_pixel_range(&self, limit: (i32, i32)) -> std::ops::Range<i32> {
        self.inner.axis_pixel_range(limit)
    }
}

fn lin(t: &Ticks) -> Ticked<RangedCoordf64> {
    Ticked {
        inner: (t.lo..t.hi).into(),
        bold: t.bold.clone(),
        light: t.light.clone(),
    }
}

fn log(t: &Ticks) -> Ticked<LogCoord<f64>> {
    Ticked {
        inner: (t.lo..t.hi).log_scale().into(),
        bold: t.bold.clone(),
        light: t.light.clone(),
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_xy<X, Y, FX, FY>(
    title: &str,
    x: &Axis,
    y: &Axis,
    tx: &Ticks,
    ty: &Ticks,
    lines: &[Line],
    entries: &[Entry],
    fx: FX,
    fy: FY,
) -> Result<String, Err>
where
    X: Ranged<ValueType = f64>
        + ValueFormatter<f64>
        + AsRangedCoord<CoordDescType = X, Value = f64>,
    Y: Ranged<ValueType = f64>
        + ValueFormatter<f64>
        + AsRangedCoord<CoordDescType = Y, Value = f64>,
    FX: Fn(&Ticks) -> X,
    FY: Fn(&Ticks) -> Y,
{
    let lh = legend_height(entries);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (W, H + lh)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (upper, lower) = root.split_vertically(H);
        let mut chart = ChartBuilder::on(&upper)
            .caption(title, (FONT, LABEL_SIZE + 3))
            .margin(12)
            .margin_right(24)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(fx(tx), fy(ty))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x.label.as_str())
            .y_desc(y.label.as_str())
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_label_formatter(&|v| fmt_tick(*v))
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .bold_line_style(RGBColor(200, 200, 200))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()
            .map_err(err)?;
        for l in lines {
            let c = l.colour.map_or(BLACK, colour);
            let style = c.stroke_width(2);
            match l.stroke {
                Stroke::Solid => {
                    chart
                        .draw_series(LineSeries::new(l.points.iter().copied(), style))
                        .map_err(err)?;
                }
                Stroke::Dashed => {
                    chart
                        .draw_series(DashedLineSeries::new(l.points.iter().copied(), 7, 4, style))
                        .map_err(err)?;
                }
                Stroke::Dotted => {
                    chart
                        .draw_series(DashedLineSeries::new(l.points.iter().copied(), 2, 4, style))
                        .map_err(err)?;
                }
            }
            match l.mark {
                Mark::None => {}
                Mark::Circle => {
                    chart
                        .draw_series(l.points.iter().map(|p| Circle::new(*p, 3, c.filled())))
                        .map_err(err)?;
                }
                Mark::Cross => {
                    chart
                        .draw_series(
                            l.points
                                .iter()
                                .map(|p| Cross::new(*p, 4, c.stroke_width(2))),
                        )
                        .map_err(err)?;
                }
            }
        }
        draw_legend(&lower, entries, 70)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Horizontal bars: one bar per category and group (grouped side by side), values on the x
/// axis (linear from 0, or logarithmic), the categories top to bottom in the given order;
/// reference values as vertical lines.
pub fn bar_plot(
    title: &str,
    categories: &[String],
    groups: &[(String, Vec<f64>)],
    value: &Axis,
    refs: &[Ref],
) -> Figure {
    let vals: Vec<f64> = groups
        .iter()
        .flat_map(|g| g.1.iter().copied())
        .filter(|v| v.is_finite() && (value.scale == Scale::Linear || *v > 0.0))
        .chain(refs.iter().filter_map(|r| match r {
            Ref::X(v, _) => Some(*v),
            Ref::Y(..) => None,
        }))
        .collect();
    if categories.is_empty() || vals.is_empty() {
        return Figure::message(title, "no data");
    }
    let axis = Axis {
        include_zero: value.scale == Scale::Linear,
        ..value.clone()
    };
    let t = ticks_for(&axis, &vals);
    let mut entries: Vec<Entry> = if groups.len() > 1 {
        groups
            .iter()
            .enumerate()
            .map(|(i, g)| Entry {
                name: g.0.clone(),
                colour: colour(i),
                stroke: Stroke::Solid,
                mark: Mark::None,
                boxed: true,
            })
            .collect()
    } else {
        Vec::new()
    };
    for (i, r) in refs.iter().enumerate() {
        if let Ref::X(_, n) = r {
            entries.push(Entry {
                name: n.clone(),
                colour: BLACK,
                stroke: if i == 0 {
                    Stroke::Dashed
                } else {
                    Stroke::Dotted
                },
                mark: Mark::None,
                boxed: false,
            });
        }
    }
    let r = match value.scale {
        Scale::Linear => draw_bars(title, categories, groups, value, &t, refs, &entries, lin),
        Scale::Log => draw_bars(title, categories, groups, value, &t, refs, &entries, log),
    };
    match r {
        Ok(svg) => Figure {
            svg,
            x_scale: value.scale.as_str(),
            y_scale: "category",
        },
        Err(e) => Figure::message(title, &format!("plot failed: {e}")),
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_bars<X, FX>(
    title: &str,
    categories: &[String],
    groups: &[(String, Vec<f64>)],
    value: &Axis,
    t: &Ticks,
    refs: &[Ref],
    entries: &[Entry],
    fx: FX,
) -> Result<String, Err>
where
    X: Ranged<ValueType = f64>
        + ValueFormatter<f64>
        + AsRangedCoord<CoordDescType = X, Value = f64>,
    FX: Fn(&Ticks) -> X,
{
    let n = categories.len();
    let lh = legend_height(entries);
    let per = (22 * groups.len().max(1)) as u32 + 8;
    let h = (n as u32 * per + 110).clamp(220, 700);
    let longest = categories
        .iter()
        .map(|c| c.chars().count())
        .max()
        .unwrap_or(4) as u32;
    let label_w = (longest * 8 + 16).clamp(60, 240);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (W, h + lh)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (upper, lower) = root.split_vertically(h);
        // Category i occupies [n−1−i, n−i] on the y axis (the first on top).
        let yt = Ticks {
            lo: 0.0,
            hi: n as f64,
            bold: (0..n).map(|i| i as f64 + 0.5).collect(),
            light: Vec::new(),
        };
        let mut chart = ChartBuilder::on(&upper)
            .caption(title, (FONT, LABEL_SIZE + 3))
            .margin(12)
            .margin_right(24)
            .x_label_area_size(44)
            .y_label_area_size(label_w)
            .build_cartesian_2d(fx(t), lin(&yt))
            .map_err(err)?;
        let name_of = |v: &f64| -> String {
            let k = v.floor();
            if k >= 0.0 && (k as usize) < n {
                categories[n - 1 - k as usize].clone()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc(value.label.as_str())
            .x_label_formatter(&|v| fmt_tick(*v))
            .y_label_formatter(&name_of)
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE))
            .bold_line_style(RGBColor(200, 200, 200))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()
            .map_err(err)?;
        let g = groups.len().max(1) as f64;
        let band = 0.8 / g;
        for (gi, (_, values)) in groups.iter().enumerate() {
            let c = colour(gi);
            let bars = values.iter().enumerate().filter_map(|(i, &v)| {
                if i >= n || !v.is_finite() || (value.scale == Scale::Log && v <= 0.0) {
                    return None;
                }
                let base = (n - 1 - i) as f64 + 0.9 - band * gi as f64;
                Some(Rectangle::new(
                    [(t.lo, base - band), (v.min(t.hi), base)],
                    c.filled(),
                ))
            });
            chart.draw_series(bars).map_err(err)?;
        }
        for (i, r) in refs.iter().enumerate() {
            if let Ref::X(v, _) = r {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(*v, 0.0), (*v, n as f64)],
                        if i == 0 { 7 } else { 2 },
                        4,
                        BLACK.stroke_width(2),
                    ))
                    .map_err(err)?;
            }
        }
        draw_legend(&lower, entries, label_w as i32)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// Polar plot of values around a circle: each series is (angle in degrees clockwise from the
/// top, radius) and is drawn closed. Rings at linear radius ticks, labelled along the downward
/// radius (the unloaded side of a load zone, where the labels cover no curve).
pub fn polar_plot(title: &str, radius_label: &str, series: &[(String, Vec<(f64, f64)>)]) -> Figure {
    let rmax = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    if series.iter().all(|s| s.1.is_empty()) || rmax <= 0.0 {
        return Figure::message(title, "no data");
    }
    let t = linear_ticks(0.0, rmax, 5);
    let entries: Vec<Entry> = series
        .iter()
        .enumerate()
        .map(|(i, s)| Entry {
            name: s.0.clone(),
            colour: colour(i),
            stroke: if i == 0 {
                Stroke::Solid
            } else {
                Stroke::Dashed
            },
            mark: if i == 0 { Mark::Circle } else { Mark::Cross },
            boxed: false,
        })
        .collect();
    match draw_polar(title, radius_label, series, &t, &entries) {
        Ok(svg) => Figure {
            svg,
            x_scale: "none",
            y_scale: "linear",
        },
        Err(e) => Figure::message(title, &format!("plot failed: {e}")),
    }
}

fn draw_polar(
    title: &str,
    radius_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
    t: &Ticks,
    entries: &[Entry],
) -> Result<String, Err> {
    let side = 420u32;
    let lh = legend_height(entries);
    let r = t.hi;
    let xy = |deg: f64, rad: f64| {
        let a = deg.to_radians();
        (rad * a.sin(), rad * a.cos())
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (W, side + lh)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (upper, lower) = root.split_vertically(side);
        let (left, _) = upper.split_horizontally(side + 40);
        let m = 1.18 * r;
        let mut chart = ChartBuilder::on(&left)
            .caption(title, (FONT, LABEL_SIZE + 3))
            .margin(8)
            .margin_left(40)
            .build_cartesian_2d(-m..m, -m..m)
            .map_err(err)?;
        let grey = RGBColor(200, 200, 200);
        for &ring in t.bold.iter().filter(|v| **v > 0.0) {
            chart
                .draw_series(LineSeries::new(
                    (0..=120).map(|k| xy(k as f64 * 3.0, ring)),
                    grey.stroke_width(1),
                ))
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    fmt_tick(ring),
                    (0.02 * r, -ring),
                    (FONT, LABEL_SIZE - 2)
                        .into_font()
                        .color(&RGBColor(90, 90, 90))
                        .pos(Pos::new(HPos::Left, VPos::Bottom)),
                )))
                .map_err(err)?;
        }
        for deg in [0.0, 90.0, 180.0, 270.0] {
            chart
                .draw_series(LineSeries::new(
                    vec![(0.0, 0.0), xy(deg, r)],
                    grey.stroke_width(1),
                ))
                .map_err(err)?;
            let (px, py) = xy(deg, 1.1 * r);
            let name = match deg as i32 {
                0 => "0° (top)".to_string(),
                180 => "180° (bottom)".to_string(),
                d => format!("{d}°"),
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    name,
                    (px, py),
                    (FONT, LABEL_SIZE - 2)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                )))
                .map_err(err)?;
        }
        for (i, (_, pts)) in series.iter().enumerate() {
            let c = colour(i);
            let mut p: Vec<(f64, f64)> = pts
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(d, v)| xy(d, v.max(0.0)))
                .collect();
            let marks = p.clone();
            if let Some(&first) = p.first() {
                p.push(first);
            }
            if i == 0 {
                chart
                    .draw_series(LineSeries::new(p, c.stroke_width(2)))
                    .map_err(err)?;
                chart
                    .draw_series(marks.iter().map(|q| Circle::new(*q, 3, c.filled())))
                    .map_err(err)?;
            } else {
                chart
                    .draw_series(DashedLineSeries::new(p, 7, 4, c.stroke_width(2)))
                    .map_err(err)?;
                chart
                    .draw_series(marks.iter().map(|q| Cross::new(*q, 4, c.stroke_width(2))))
                    .map_err(err)?;
            }
        }
        // The radius label beside the plot.
        upper
            .draw(&Text::new(
                radius_label.to_string(),
                (side as i32 + 50, side as i32 / 2),
                (FONT, LABEL_SIZE)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
        draw_legend(&lower, entries, 40)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_exact() {
        assert_eq!(fmt_tick(1.5e8), "1.5e8");
        assert_eq!(fmt_tick(2.5e7), "2.5e7");
        assert_eq!(fmt_tick(7.5e7), "7.5e7");
        assert_eq!(fmt_tick(0.1 + 0.2), "0.3");
        assert_eq!(fmt_tick(150.0), "150");
        assert_eq!(fmt_tick(-20.0), "-20");
        assert_eq!(fmt_tick(0.0), "0");
    }

    #[test]
    fn linear_ticks_cover_the_range_with_distinct_labels() {
        let t = linear_ticks(0.0, 1.33e8, 6);
        assert_eq!(t.lo, 0.0);
        assert!(t.hi >= 1.33e8);
        let labels: Vec<String> = t.bold.iter().map(|v| fmt_tick(*v)).collect();
        let mut u = labels.clone();
        u.dedup();
        assert_eq!(u, labels);
        assert_eq!(labels, ["0", "5e7", "1e8", "1.5e8"]);
        let t = linear_ticks(0.3, 0.9, 6);
        assert_eq!(
            t.bold.iter().map(|v| fmt_tick(*v)).collect::<Vec<_>>(),
            ["0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9"]
        );
    }

    #[test]
    fn log_ticks_are_decades_and_distinct() {
        let t = log_ticks(4.76e6, 1.33e8);
        assert_eq!((t.lo, t.hi), (1e6, 1e9));
        assert_eq!(
            t.bold.iter().map(|v| fmt_tick(*v)).collect::<Vec<_>>(),
            ["1e6", "1e7", "1e8", "1e9"]
        );
        let t = log_ticks(3.0, 40.0);
        assert_eq!(
            t.bold.iter().map(|v| fmt_tick(*v)).collect::<Vec<_>>(),
            ["1", "2", "5", "10", "20", "50", "100"]
        );
        assert!(!t.light.iter().any(|v| t.bold.contains(v)));
    }

    #[test]
    fn auto_scale() {
        assert_eq!(Scale::auto([1.0, 5.0], 1.0), Scale::Linear);
        assert_eq!(Scale::auto([1.0, 50.0], 1.0), Scale::Log);
        assert_eq!(Scale::auto([0.0, 50.0], 1.0), Scale::Linear);
    }
}
