//! The paper's figures (SPEC section 7) as PNG files, drawn with `plotters`
//! on its bitmap backend.
//!
//! [`draw_all`] writes, from one run and optionally a second run of the same
//! scenario with `observer.order = 2`:
//!
//! | file | paper | content |
//! | --- | --- | --- |
//! | [`TRAJECTORY_3D`] | figs 3, 5b | 3-D path (x, y, height) coloured by phase, and the x–height side view |
//! | [`TRACKING_XYH`] | fig 4 | x, y, height against the reference, and their errors |
//! | [`THETA`] | fig 5a | θ against θ_d, and its error, phases shaded |
//! | `observer_X.png` … `observer_M.png` | figs 6, 7 | estimate against applied disturbance, and the error in % of max \|d\| |
//! | [`CONTROL`] | fig 8 | τ X, Y, Z, M |
//!
//! Text is drawn with DejaVu Sans embedded from `assets/fonts/` through
//! plotters' `ab_glyph` feature: no system font or font library is used.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;

use super::metrics::{OBSERVER_BAND, OBSERVER_CHANNELS, OBSERVER_SKIP_S};
use super::{ReportError, Table};

/// File name of the 3-D trajectory figure.
pub const TRAJECTORY_3D: &str = "trajectory_3d.png";
/// File name of the x, y, height tracking figure.
pub const TRACKING_XYH: &str = "tracking_xyh.png";
/// File name of the pitch tracking figure.
pub const THETA: &str = "tracking_theta.png";
/// File name of the control-signal figure.
pub const CONTROL: &str = "control.png";

/// File name of the observer figure of channel `c` (X, Y, Z or M).
pub fn observer_file(c: &str) -> String {
    format!("observer_{c}.png")
}

/// Font family name under which the embedded font is registered.
const FONT: &str = "sans-serif";
/// DejaVu Sans 2.37 (Bitstream Vera licence, `assets/fonts/LICENSE-DejaVu.txt`).
static FONT_BYTES: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font with plotters (once per process).
fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(ReportError::Font(
            "the embedded DejaVu Sans (assets/fonts/DejaVuSans.ttf) is not a valid TrueType font"
                .into(),
        ))
    }
}

/// Result of the drawing code: plotters' errors, or a [`ReportError`], boxed.
type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;
/// A drawing area on the PNG backend.
type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// The paper's observer run.
const RUN1: RGBColor = RGBColor(0, 90, 181);
/// The `observer.order = 2` run.
const RUN2: RGBColor = RGBColor(220, 50, 32);
/// References and applied disturbances.
const REFERENCE: RGBColor = RGBColor(0, 0, 0);
/// Colour of phase 1, 2, 3 (submerged, crossing, in air).
const PHASE_COLOURS: [RGBColor; 3] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
];
/// Names of phase 1, 2, 3.
const PHASE_NAMES: [&str; 3] = ["submerged", "crossing", "in air"];

/// Colour of a phase code (1…3; anything else grey).
fn phase_colour(phase: i32) -> RGBColor {
    match phase {
        1..=3 => PHASE_COLOURS[phase as usize - 1],
        _ => RGBColor(128, 128, 128),
    }
}

/// A maximal time interval of constant phase.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    t0: f64,
    t1: f64,
    phase: i32,
}

/// The intervals of constant phase; each ends where the next begins.
fn phase_intervals(time: &[f64], phases: &[i32]) -> Vec<Interval> {
    let mut out: Vec<Interval> = Vec::new();
    for (&t, &p) in time.iter().zip(phases) {
        match out.last_mut() {
            Some(last) if last.phase == p => last.t1 = t,
            Some(last) => {
                last.t1 = t;
                out.push(Interval {
                    t0: t,
                    t1: t,
                    phase: p,
                })
            }
            None => out.push(Interval {
                t0: t,
                t1: t,
                phase: p,
            }),
        }
    }
    out
}

/// Number of buckets of [`decimate`]: about one per pixel column pair.
const MAX_BUCKETS: usize = 700;

/// At most ~2·`buckets` points of (t, y) that keep its shape: the series
/// is cut into `buckets` runs of consecutive samples and each run keeps its
/// smallest and largest y (in time order), so peaks survive. Thick lines of
/// plotters' bitmap backend look ragged when drawn through thousands of
/// sub-pixel segments; this avoids that without losing extremes.
fn decimate(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * buckets.max(1) {
        return t.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (start, start);
        for k in start..end {
            // NaN compares false: a NaN sample is never chosen unless first.
            if y[k] < y[lo] {
                lo = k;
            }
            if y[k] > y[hi] {
                hi = k;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
    }
    if out.last().map(|p| p.0) != Some(t[n - 1]) {
        out.push((t[n - 1], y[n - 1]));
    }
    out
}

/// The points of `points` whose pixels, under `coord`, lie at least
/// [`MIN_SEGMENT_PX`] from the previously kept one, and the last point.
/// plotters' bitmap backend outlines a thick line as a polygon with vertices
/// on whole pixels; sub-pixel segments make that outline spiky, so a line
/// is drawn through pixel-spaced points only.
fn pixel_thin<C: CoordTranslate>(
    coord: &C,
    points: impl IntoIterator<Item = C::From>,
) -> Vec<C::From>
where
    C::From: Clone,
{
    let mut out: Vec<C::From> = Vec::new();
    let mut last_px: Option<(i32, i32)> = None;
    let mut pending: Option<C::From> = None;
    for p in points {
        let px = coord.translate(&p);
        let far = last_px.is_none_or(|(a, b)| {
            let (dx, dy) = ((px.0 - a) as f64, (px.1 - b) as f64);
            dx * dx + dy * dy >= MIN_SEGMENT_PX * MIN_SEGMENT_PX
        });
        if far {
            out.push(p);
            last_px = Some(px);
            pending = None;
        } else {
            pending = Some(p);
        }
    }
    out.extend(pending);
    out
}

/// Smallest distance between consecutive vertices of a drawn line (px).
const MIN_SEGMENT_PX: f64 = 3.0;

/// One curve of a time panel.
struct Curve {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    width: u32,
    dashed: bool,
}

impl Curve {
    /// A solid curve of `y` against `t`, thinned by [`decimate`].
    fn new(t: &[f64], y: &[f64], colour: RGBColor) -> Curve {
        Curve {
            points: decimate(t, y, MAX_BUCKETS),
            colour,
            width: 2,
            dashed: false,
        }
    }

    /// The same curve dashed.
    fn dashed(mut self) -> Curve {
        self.dashed = true;
        self
    }
}

/// One panel of curves against time.
struct Panel<'p> {
    title: String,
    y_desc: String,
    curves: Vec<Curve>,
    phases: Option<&'p [Interval]>,
    /// A shaded horizontal band (lo, hi).
    band: Option<(f64, f64)>,
    /// Vertical marker lines (t, colour).
    vlines: Vec<(f64, RGBColor)>,
    /// Fixed y range; otherwise fitted to the curves.
    y_range: Option<(f64, f64)>,
    /// The smallest y span of a fitted range.
    min_span: f64,
}

impl<'p> Panel<'p> {
    /// A panel with a title, a y-axis description and curves.
    fn new(title: impl Into<String>, y_desc: impl Into<String>, curves: Vec<Curve>) -> Self {
        Panel {
            title: title.into(),
            y_desc: y_desc.into(),
            curves,
            phases: None,
            band: None,
            vlines: Vec::new(),
            y_range: None,
            min_span: 1e-9,
        }
    }
}

/// (lo, hi) of the finite values, widened to at least `min_span` and padded
/// by 6 %.
fn fit_range(values: impl IntoIterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        (lo, hi) = (-1.0, 1.0);
    }
    let min_span = min_span.max(1e-12 * lo.abs().max(hi.abs()));
    if hi - lo < min_span {
        let mid = 0.5 * (lo + hi);
        lo = mid - 0.5 * min_span;
        hi = mid + 0.5 * min_span;
    }
    let pad = 0.06 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Shape style of a line.
fn line_style(colour: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: colour.to_rgba(),
        filled: false,
        stroke_width: width,
    }
}

/// Draws one time panel over [t0, t1] (no legend: the figure has one, see
/// [`titled`]).
fn draw_panel(area: &Area<'_>, (t0, t1): (f64, f64), p: &Panel<'_>) -> DrawResult<()> {
    let (y0, y1) = p.y_range.unwrap_or_else(|| {
        fit_range(
            p.curves
                .iter()
                .flat_map(|c| c.points.iter().map(|&(_, y)| y)),
            p.min_span,
        )
    });
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 21))
        .margin(10)
        .margin_right(24)
        .x_label_area_size(46)
        .y_label_area_size(86)
        .build_cartesian_2d(t0..t1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc(&p.y_desc)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .max_light_lines(4)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;
    if let Some(intervals) = p.phases {
        chart.draw_series(intervals.iter().map(|iv| {
            Rectangle::new(
                [(iv.t0, y0), (iv.t1, y1)],
                phase_colour(iv.phase).mix(PHASE_ALPHA).filled(),
            )
        }))?;
    }
    if let Some((lo, hi)) = p.band {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(t0, lo), (t1, hi)],
            BAND.mix(0.2).filled(),
        )))?;
    }
    for &(t, c) in &p.vlines {
        chart.draw_series(DashedLineSeries::new(
            [(t, y0), (t, y1)],
            5,
            4,
            line_style(c, 2),
        ))?;
    }
    for c in &p.curves {
        let style = line_style(c.colour, c.width);
        let points = pixel_thin(chart.as_coord_spec(), c.points.iter().copied());
        if c.dashed {
            chart.draw_series(DashedLineSeries::new(points, 9, 6, style))?;
        } else {
            chart.draw_series(LineSeries::new(points, style))?;
        }
    }
    Ok(())
}

/// Opacity of the phase shading.
const PHASE_ALPHA: f64 = 0.14;
/// Colour of the observer's ±3 % band.
const BAND: RGBColor = RGBColor(110, 110, 110);

/// A sample drawn before a legend label.
#[derive(Debug, Clone, Copy)]
enum Key {
    /// A solid line.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor, u32),
    /// A filled patch (colour, opacity).
    Patch(RGBColor, f64),
    /// A filled dot.
    Dot(RGBColor),
}

/// Splits a figure into a strip with its title and, below it, the legend
/// `entries` shared by all panels (wrapped onto as many rows as needed), and
/// the rest.
fn titled<'a>(area: &Area<'a>, title: &str, entries: &[(Key, String)]) -> DrawResult<Area<'a>> {
    const ROW: i32 = 28;
    let font = (FONT, 17).into_font().color(&BLACK);
    let width = area.dim_in_pixel().0 as i32;
    // Lay the entries out first: (x, row) of each.
    let mut places = Vec::with_capacity(entries.len());
    let (mut x, mut row) = (24, 0);
    for (_, label) in entries {
        let (w, _) = area.estimate_text_size(label, &font)?;
        let needed = 38 + w as i32;
        if x > 24 && x + needed > width - 16 {
            x = 24;
            row += 1;
        }
        places.push((x, row));
        x += needed + 30;
    }
    let rows = if entries.is_empty() { 0 } else { row + 1 };
    let (top, rest) = area.split_vertically(50 + ROW * rows + 6);
    top.draw(&Text::new(
        title.to_string(),
        (20, 10),
        (FONT, 26).into_font().color(&BLACK),
    ))?;
    for ((key, label), &(x, row)) in entries.iter().zip(&places) {
        let y = 50 + ROW * row + ROW / 2;
        match *key {
            Key::Line(c, w) => top.draw(&PathElement::new(
                vec![(x, y), (x + 30, y)],
                line_style(c, w + 1),
            ))?,
            Key::Dashed(c, w) => {
                for k in 0..3 {
                    let a = x + 11 * k;
                    top.draw(&PathElement::new(
                        vec![(a, y), (a + 7, y)],
                        line_style(c, w + 1),
                    ))?;
                }
            }
            Key::Patch(c, alpha) => top.draw(&Rectangle::new(
                [(x, y - 8), (x + 30, y + 8)],
                c.mix(alpha).filled(),
            ))?,
            Key::Dot(c) => top.draw(&Circle::new((x + 15, y), 7, c.filled()))?,
        }
        top.draw(&Text::new(label.clone(), (x + 38, y - 9), font.clone()))?;
    }
    Ok(rest)
}

/// Legend entries of the three phases that occur in `intervals`.
fn phase_keys(intervals: &[Interval]) -> Vec<(Key, String)> {
    (1..=3)
        .filter(|p| intervals.iter().any(|iv| iv.phase == *p))
        .map(|p| {
            (
                Key::Patch(phase_colour(p), 2.5 * PHASE_ALPHA),
                PHASE_NAMES[p as usize - 1].to_string(),
            )
        })
        .collect()
}

/// Everything a figure needs from one run.
struct RunData<'a> {
    table: &'a Table,
    phases: Vec<Interval>,
    nose_out: Option<f64>,
    fully_out: Option<f64>,
}

impl<'a> RunData<'a> {
    fn new(table: &'a Table) -> Result<Self, ReportError> {
        let t = table.time();
        let phases = table.phases()?;
        let first = |p: i32| {
            t.iter()
                .zip(&phases)
                .find(|(_, &q)| q >= p)
                .map(|(&t, _)| t)
        };
        Ok(RunData {
            table,
            phases: phase_intervals(t, &phases),
            nose_out: first(2),
            fully_out: first(3),
        })
    }

    fn t(&self) -> &'a [f64] {
        self.table.time()
    }

    fn col(&self, name: &str) -> Result<&'a [f64], ReportError> {
        self.table.require(name)
    }

    fn time_range(&self) -> (f64, f64) {
        let t = self.t();
        let (a, b) = (t[0], t[t.len() - 1]);
        if b > a {
            (a, b)
        } else {
            (a, a + 1.0)
        }
    }

    /// Dashed vertical lines at nose-out and fully-out.
    fn exit_lines(&self) -> Vec<(f64, RGBColor)> {
        [
            self.nose_out.map(|t| (t, PHASE_COLOURS[1])),
            self.fully_out.map(|t| (t, PHASE_COLOURS[2])),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Legend entries of [`RunData::exit_lines`].
    fn exit_keys(&self) -> Vec<(Key, String)> {
        [
            self.nose_out.map(|t| {
                (
                    Key::Dashed(PHASE_COLOURS[1], 2),
                    format!("nose out, {t:.3} s"),
                )
            }),
            self.fully_out.map(|t| {
                (
                    Key::Dashed(PHASE_COLOURS[2], 2),
                    format!("fully out, {t:.3} s"),
                )
            }),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

/// Height h = −z from `plant.height`, else from `plant.eta.z`.
fn height(table: &Table) -> Result<Vec<f64>, ReportError> {
    match table.column("plant.height") {
        Some(h) => Ok(h.to_vec()),
        None => Ok(table.require("plant.eta.z")?.iter().map(|z| -z).collect()),
    }
}

/// Draws all figures into `out_dir` (created if missing) and returns their
/// paths. `run` is the run with the paper's observer; `order2`, if given,
/// the same scenario with `observer.order = 2`, drawn over it (tracking,
/// control) or beside it (observer figures).
///
/// Needs the columns of SPEC section 5: `plant.eta.{x,y,z,theta}`,
/// `plant.immersion` (or `plant.phase`), `plant.disturbance.{X,Y,Z,M}`,
/// `controller.{tau,disturbanceEstimate}.{X,Y,Z,M}` and
/// `controller.reference.{x,y,z,theta}`; `plant.height` is used when present.
pub fn draw_all(
    run: &Table,
    order2: Option<&Table>,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    ensure_font()?;
    std::fs::create_dir_all(out_dir).map_err(|source| ReportError::Io {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let r1 = RunData::new(run)?;
    let r2 = order2.map(RunData::new).transpose()?;
    let mut written = Vec::new();
    let mut figure = |name: &str,
                      size: (u32, u32),
                      draw: &dyn Fn(&Area<'_>) -> DrawResult<()>|
     -> Result<(), ReportError> {
        let path = out_dir.join(name);
        let result = (|| -> DrawResult<()> {
            let root = BitMapBackend::new(&path, size).into_drawing_area();
            root.fill(&WHITE)?;
            draw(&root)?;
            root.present()?;
            Ok(())
        })();
        result.map_err(|e| match e.downcast::<ReportError>() {
            Ok(r) => *r,
            Err(e) => ReportError::Draw {
                path: path.clone(),
                message: e.to_string(),
            },
        })?;
        written.push(path);
        Ok(())
    };
    figure(TRAJECTORY_3D, (1700, 800), &|a| trajectory(a, &r1))?;
    figure(TRACKING_XYH, (1600, 1150), &|a| {
        tracking_xyh(a, &r1, r2.as_ref())
    })?;
    figure(THETA, (1400, 850), &|a| tracking_theta(a, &r1, r2.as_ref()))?;
    for c in OBSERVER_CHANNELS {
        figure(&observer_file(c), (1400, 900), &|a| {
            observer(a, c, &r1, r2.as_ref())
        })?;
    }
    figure(CONTROL, (1400, 1300), &|a| control(a, &r1, r2.as_ref()))?;
    Ok(written)
}

/// Label of the paper's observer run in legends.
const LABEL1: &str = "paper's observer (order 1)";
/// Label of the order-2 run in legends.
const LABEL2: &str = "observer order 2";

/// Legend entries of the runs drawn (`reference`: label of a dashed black
/// reference curve, if any).
fn run_keys(reference: Option<&str>, two: bool) -> Vec<(Key, String)> {
    let mut keys = Vec::new();
    if let Some(r) = reference {
        keys.push((Key::Dashed(REFERENCE, 2), r.to_string()));
    }
    keys.push((Key::Line(RUN1, 2), LABEL1.to_string()));
    if two {
        keys.push((Key::Dashed(RUN2, 2), LABEL2.to_string()));
    }
    keys
}

/// Every `stride`-th index of 0..n, and n − 1, so a 3-D path has at most
/// about [`MAX_BUCKETS`] segments.
fn thinned(a: usize, b: usize) -> impl Iterator<Item = usize> + Clone {
    let stride = ((b + 1 - a) / MAX_BUCKETS).max(1);
    (a..=b).step_by(stride).chain(std::iter::once(b))
}

/// Fig (a): 3-D trajectory coloured by phase, and the x–height side view.
fn trajectory(area: &Area<'_>, r: &RunData<'_>) -> DrawResult<()> {
    let t = r.t();
    let x = r.col("plant.eta.x")?;
    let y = r.col("plant.eta.y")?;
    let h = height(r.table)?;
    let xd = r.col("controller.reference.x")?;
    let yd = r.col("controller.reference.y")?;
    let hd: Vec<f64> = r
        .col("controller.reference.z")?
        .iter()
        .map(|z| -z)
        .collect();
    let phases = r.table.phases()?;
    let index_of = |tt: Option<f64>| tt.and_then(|tt| t.iter().position(|&s| s >= tt));
    let marks: Vec<(usize, &str, RGBColor)> = [
        index_of(r.nose_out).map(|k| (k, "nose out", PHASE_COLOURS[1])),
        index_of(r.fully_out).map(|k| (k, "fully out", PHASE_COLOURS[2])),
    ]
    .into_iter()
    .flatten()
    .collect();
    let water = RGBColor(80, 160, 230);
    let mut keys = vec![(Key::Dashed(REFERENCE, 1), "reference".to_string())];
    for p in 1..=3 {
        if phases.contains(&p) {
            let name = PHASE_NAMES[p as usize - 1];
            keys.push((Key::Line(phase_colour(p), 3), format!("phase {p}: {name}")));
        }
    }
    for &(k, name, c) in &marks {
        keys.push((Key::Dot(c), format!("{name}, t = {:.3} s", t[k])));
    }
    keys.push((Key::Patch(water, 0.3), "water, h < 0".to_string()));
    let body = titled(
        area,
        "Water-exit trajectory through the three phases (paper figs 3, 5b)",
        &keys,
    )?;
    let (left, right) = body.split_horizontally(850);
    let (x0, x1) = fit_range(x.iter().chain(xd).copied(), 0.2);
    let (h0, h1) = fit_range(h.iter().chain(&hd).copied().chain([0.0]), 0.5);
    let (y0, y1) = fit_range(y.iter().chain(yd).copied(), 0.4);

    // Runs of samples with one phase, each joined to the next sample so that
    // the coloured pieces connect.
    let mut pieces: Vec<(i32, usize, usize)> = Vec::new();
    for (k, &p) in phases.iter().enumerate() {
        match pieces.last_mut() {
            Some(last) if last.0 == p => last.2 = k,
            Some(last) => {
                last.2 = k;
                pieces.push((p, k, k));
            }
            None => pieces.push((p, k, k)),
        }
    }

    // Left: 3-D, plotters' (X, Y, Z) = (x, height, y) so that height is up.
    let mut chart = ChartBuilder::on(&left)
        .caption("3-D view: x north, y east, height up", (FONT, 20))
        .margin(30)
        .build_cartesian_3d(x0..x1, h0..h1, y0..y1)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.65;
        pb.pitch = 0.25;
        pb.scale = 0.78;
        pb.into_matrix()
    });
    chart
        .configure_axes()
        .label_style((FONT, 14))
        .light_grid_style(RGBColor(235, 235, 235))
        .max_light_lines(2)
        .draw()?;
    // Calm free surface h = 0.
    chart.draw_series(std::iter::once(Polygon::new(
        vec![(x0, 0.0, y0), (x1, 0.0, y0), (x1, 0.0, y1), (x0, 0.0, y1)],
        water.mix(0.2).filled(),
    )))?;
    let reference_3d = pixel_thin(
        chart.as_coord_spec(),
        thinned(0, t.len() - 1).map(|k| (xd[k], hd[k], yd[k])),
    );
    chart.draw_series(DashedLineSeries::new(
        reference_3d,
        8,
        6,
        line_style(REFERENCE, 1),
    ))?;
    for &(p, a, b) in &pieces {
        let piece = pixel_thin(
            chart.as_coord_spec(),
            thinned(a, b).map(|k| (x[k], h[k], y[k])),
        );
        chart.draw_series(LineSeries::new(piece, line_style(phase_colour(p), 3)))?;
    }
    let text = (FONT, 16).into_font().color(&BLACK);
    for &(k, name, c) in &marks {
        chart.draw_series(std::iter::once(Circle::new(
            (x[k], h[k], y[k]),
            7,
            c.filled(),
        )))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((x[k], h[k], y[k]))
                + Text::new(format!("{name}, {:.3} s", t[k]), (12, -4), text.clone()),
        ))?;
    }
    // Axis names beside the tick labels (plotters draws 3-D ticks without
    // axis titles): x ticks run along (·, h0, y1), y ticks along
    // (x1, h0, ·), height ticks along (x0, ·, y1) in this projection.
    let axis = (FONT, 18).into_font().color(&BLACK);
    let xm = 0.5 * (x0 + x1);
    let ym = 0.5 * (y0 + y1);
    chart.draw_series([
        EmptyElement::at((xm, h0, y1)) + Text::new("x (m)", (-10, 30), axis.clone()),
        EmptyElement::at((x1, h0, ym)) + Text::new("y (m)", (40, 24), axis.clone()),
        EmptyElement::at((x0, h1, y1)) + Text::new("height (m)", (-40, -34), axis.clone()),
    ])?;

    // Right: side view x–height.
    let mut side = ChartBuilder::on(&right)
        .caption("Side view: height against x", (FONT, 20))
        .margin(20)
        .margin_right(30)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, h0..h1)?;
    side.configure_mesh()
        .x_desc("x (m)")
        .y_desc("height h = −z (m)")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .max_light_lines(4)
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    side.draw_series(std::iter::once(Rectangle::new(
        [(x0, h0), (x1, 0.0)],
        water.mix(0.13).filled(),
    )))?;
    let reference_side = pixel_thin(
        side.as_coord_spec(),
        thinned(0, t.len() - 1).map(|k| (xd[k], hd[k])),
    );
    side.draw_series(DashedLineSeries::new(
        reference_side,
        8,
        6,
        line_style(REFERENCE, 1),
    ))?;
    for &(p, a, b) in &pieces {
        let piece = pixel_thin(side.as_coord_spec(), thinned(a, b).map(|k| (x[k], h[k])));
        side.draw_series(LineSeries::new(piece, line_style(phase_colour(p), 3)))?;
    }
    for &(k, _, c) in &marks {
        side.draw_series(std::iter::once(Circle::new((x[k], h[k]), 7, c.filled())))?;
    }
    Ok(())
}

/// Fig (b): x, y and height against the reference, and their errors.
fn tracking_xyh(area: &Area<'_>, r: &RunData<'_>, r2: Option<&RunData<'_>>) -> DrawResult<()> {
    let mut keys = run_keys(Some("reference"), r2.is_some());
    keys.extend(phase_keys(&r.phases));
    keys.extend(r.exit_keys());
    let body = titled(
        area,
        "Position tracking: x, y and height (paper fig 4)",
        &keys,
    )?;
    let rows = body.split_evenly((3, 2));
    // (axis, name, sign to the plotted quantity, min span)
    let axes: [(&str, &str, f64, f64); 3] = [
        ("x", "x", 1.0, 0.1),
        ("y", "y", 1.0, 0.1),
        ("z", "height", -1.0, 0.5),
    ];
    for (i, (axis, name, sign, min_span)) in axes.into_iter().enumerate() {
        let series = |rd: &RunData<'_>| -> Result<(Vec<f64>, Vec<f64>), ReportError> {
            let value = if axis == "z" {
                height(rd.table)?
            } else {
                rd.col(&format!("plant.eta.{axis}"))?.to_vec()
            };
            let reference: Vec<f64> = rd
                .col(&format!("controller.reference.{axis}"))?
                .iter()
                .map(|v| sign * v)
                .collect();
            Ok((value, reference))
        };
        let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p - q).collect::<Vec<_>>();
        let (v1, ref1) = series(r)?;
        let mut curves = vec![
            Curve::new(r.t(), &ref1, REFERENCE).dashed(),
            Curve::new(r.t(), &v1, RUN1),
        ];
        let mut errs = vec![Curve::new(r.t(), &diff(&v1, &ref1), RUN1)];
        if let Some(r2) = r2 {
            let (v2, ref2) = series(r2)?;
            curves.push(Curve::new(r2.t(), &v2, RUN2).dashed());
            errs.push(Curve::new(r2.t(), &diff(&v2, &ref2), RUN2).dashed());
        }
        let y_desc = if axis == "z" {
            "height h = −z (m)"
        } else {
            name
        };
        let mut p = Panel::new(
            format!("{name} and its reference {name}_d"),
            if axis == "z" {
                y_desc.to_string()
            } else {
                format!("{name} (m)")
            },
            curves,
        );
        p.phases = Some(&r.phases);
        p.min_span = min_span;
        draw_panel(&rows[2 * i], r.time_range(), &p)?;
        let mut pe = Panel::new(
            format!("tracking error {name} − {name}_d"),
            format!("error in {name} (m)"),
            errs,
        );
        pe.vlines = r.exit_lines();
        pe.min_span = 1e-3;
        draw_panel(&rows[2 * i + 1], r.time_range(), &pe)?;
    }
    Ok(())
}

/// Fig (c): θ against θ_d with the phases shaded, and the error.
fn tracking_theta(area: &Area<'_>, r: &RunData<'_>, r2: Option<&RunData<'_>>) -> DrawResult<()> {
    let mut keys = run_keys(Some("reference θ_d"), r2.is_some());
    keys.extend(phase_keys(&r.phases));
    let body = titled(
        area,
        "Pitch tracking through the three phases (paper fig 5a)",
        &keys,
    )?;
    let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 as i32 * 55 / 100);
    let deg = |v: &[f64]| v.iter().map(|a| a.to_degrees()).collect::<Vec<f64>>();
    let err = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<f64>>();
    let th = deg(r.col("plant.eta.theta")?);
    let thd = deg(r.col("controller.reference.theta")?);
    let mut curves = vec![
        Curve::new(r.t(), &thd, REFERENCE).dashed(),
        Curve::new(r.t(), &th, RUN1),
    ];
    let mut errs = vec![Curve::new(r.t(), &err(&th, &thd), RUN1)];
    if let Some(r2) = r2 {
        let th2 = deg(r2.col("plant.eta.theta")?);
        let thd2 = deg(r2.col("controller.reference.theta")?);
        errs.push(Curve::new(r2.t(), &err(&th2, &thd2), RUN2).dashed());
        curves.push(Curve::new(r2.t(), &th2, RUN2).dashed());
    }
    let exit = match (r.nose_out, r.fully_out) {
        (Some(a), Some(b)) => format!("nose out at {a:.3} s, fully out at {b:.3} s"),
        (Some(a), None) => format!("nose out at {a:.3} s, never fully out"),
        _ => "never leaves the water".to_string(),
    };
    let mut p = Panel::new(format!("pitch θ ({exit})"), "pitch θ (deg)", curves);
    p.phases = Some(&r.phases);
    p.min_span = 1.0;
    draw_panel(&top, r.time_range(), &p)?;
    let mut pe = Panel::new("pitch tracking error θ − θ_d", "error in θ (deg)", errs);
    pe.phases = Some(&r.phases);
    pe.min_span = 1e-3;
    draw_panel(&bottom, r.time_range(), &pe)?;
    Ok(())
}

/// Fig (d): disturbance estimate against applied on channel `c`, and the
/// estimation error in % of max |d|.
fn observer(area: &Area<'_>, c: &str, r: &RunData<'_>, r2: Option<&RunData<'_>>) -> DrawResult<()> {
    let (what, unit, fig) = match c {
        "X" => ("surge force X", "N", "6"),
        "Y" => ("sway force Y", "N", "6"),
        "Z" => ("heave force Z", "N", "6"),
        _ => ("pitch moment M", "N·m", "7"),
    };
    let d_name = format!("plant.disturbance.{c}");
    let e_name = format!("controller.disturbanceEstimate.{c}");
    // Error in % of max |d| of the run's own applied disturbance, and its
    // largest magnitude after the skip window.
    let rel = |rd: &RunData<'_>| -> Result<(Vec<f64>, f64), ReportError> {
        let d = rd.col(&d_name)?;
        let dh = rd.col(&e_name)?;
        let peak = super::metrics::max_abs(d.iter().copied());
        let scale = if peak > 0.0 { 100.0 / peak } else { f64::NAN };
        let e: Vec<f64> = dh.iter().zip(d).map(|(a, b)| (a - b) * scale).collect();
        let late = super::metrics::max_abs(
            rd.t()
                .iter()
                .zip(&e)
                .filter(|(&t, _)| t >= OBSERVER_SKIP_S)
                .map(|(_, &v)| v),
        );
        Ok((e, late))
    };
    let band = 100.0 * OBSERVER_BAND;
    let skip = RGBColor(90, 90, 90);
    let mut keys = vec![(Key::Line(REFERENCE, 3), "applied d".to_string())];
    keys.push((Key::Line(RUN1, 2), format!("estimate, {LABEL1}")));
    if r2.is_some() {
        keys.push((Key::Dashed(RUN2, 2), format!("estimate, {LABEL2}")));
    }
    keys.extend(phase_keys(&r.phases));
    keys.push((Key::Patch(BAND, 0.4), format!("±{band:.0} % of max |d|")));
    keys.push((Key::Dashed(skip, 2), format!("t = {OBSERVER_SKIP_S} s")));
    let body = titled(
        area,
        &format!("Disturbance observer, {what} (paper fig {fig})"),
        &keys,
    )?;
    let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 as i32 / 2);
    let mut curves = vec![
        Curve::new(r.t(), r.col(&d_name)?, REFERENCE),
        Curve::new(r.t(), r.col(&e_name)?, RUN1),
    ];
    curves[0].width = 3;
    let (e1, late1) = rel(r)?;
    let mut errs = vec![Curve::new(r.t(), &e1, RUN1)];
    let mut late = format!("order 1 {late1:.1} %");
    let mut late_max = late1;
    if let Some(r2) = r2 {
        curves.push(Curve::new(r2.t(), r2.col(&e_name)?, RUN2).dashed());
        let (e2, late2) = rel(r2)?;
        late_max = late_max.max(late2);
        late.push_str(&format!(", order 2 {late2:.1} %"));
        errs.push(Curve::new(r2.t(), &e2, RUN2).dashed());
    }
    let mut p = Panel::new(
        format!("estimate and applied disturbance, {what}"),
        format!("{c} ({unit})"),
        curves,
    );
    p.phases = Some(&r.phases);
    p.vlines = vec![(OBSERVER_SKIP_S, skip)];
    draw_panel(&top, r.time_range(), &p)?;
    let lim = if late_max.is_finite() {
        (1.3 * late_max).max(2.0 * band)
    } else {
        2.0 * band
    };
    let mut pe = Panel::new(
        format!(
            "estimation error (estimate − d) / max |d|; max for t ≥ {OBSERVER_SKIP_S} s: {late}"
        ),
        "error (% of max |d|)",
        errs,
    );
    pe.band = Some((-band, band));
    pe.vlines = vec![(OBSERVER_SKIP_S, skip)];
    pe.y_range = Some((-lim, lim));
    draw_panel(&bottom, r.time_range(), &pe)?;
    Ok(())
}

/// Fig (e): control signals τ X, Y, Z, M.
fn control(area: &Area<'_>, r: &RunData<'_>, r2: Option<&RunData<'_>>) -> DrawResult<()> {
    let mut keys = run_keys(None, r2.is_some());
    keys.extend(phase_keys(&r.phases));
    let body = titled(area, "Control signals τ (paper fig 8)", &keys)?;
    let panels = body.split_evenly((4, 1));
    let channels = [
        ("X", "surge force", "N"),
        ("Y", "sway force", "N"),
        ("Z", "heave force", "N"),
        ("M", "pitch moment", "N·m"),
    ];
    for (i, (c, what, unit)) in channels.into_iter().enumerate() {
        let name = format!("controller.tau.{c}");
        let mut curves = vec![Curve::new(r.t(), r.col(&name)?, RUN1)];
        if let Some(r2) = r2 {
            curves.push(Curve::new(r2.t(), r2.col(&name)?, RUN2).dashed());
        }
        let mut p = Panel::new(format!("τ {c}: {what}"), format!("τ {c} ({unit})"), curves);
        p.phases = Some(&r.phases);
        p.min_span = 1.0;
        draw_panel(&panels[i], r.time_range(), &p)?;
    }
    Ok(())
}
