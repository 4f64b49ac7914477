//! Line charts for `c3c bench`: a median line per series with an optional shaded band, written
//! as PNG and SVG with plotters.
//!
//! CI machines have no system fonts, so the text is drawn with the embedded DejaVu Sans
//! (`assets/DejaVuSans.ttf`), registered as plotters' `sans-serif` family.

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The embedded font (DejaVu Sans, see `assets/DejaVuSans-LICENSE.txt`).
const FONT: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");

/// Width of a character of the notes' font, about (pixels).
const NOTE_CHAR_PX: usize = 7;

/// Pixel size of the PNG and SVG figures.
pub const SIZE: (u32, u32) = (900, 600);

/// One colour per contract mode, and one per doorway count.
pub const BLUE: RGBColor = RGBColor(31, 119, 180);
pub const ORANGE: RGBColor = RGBColor(230, 110, 0);
pub const GREEN: RGBColor = RGBColor(44, 160, 44);
pub const PURPLE: RGBColor = RGBColor(128, 70, 180);
pub const RED: RGBColor = RGBColor(200, 30, 40);
pub const GREY: RGBColor = RGBColor(90, 90, 90);

/// Registers the embedded font once; later calls return the first result.
pub fn register_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font assets/DejaVuSans.ttf is not a valid font".to_string())
    })
    .clone()
}

/// How the y axis is scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
    /// Logarithmic when the positive values span more than [`AUTO_LOG_RATIO`].
    Auto,
}

/// Ratio of the largest to the smallest value above which [`Scale::Auto`] goes logarithmic.
pub const AUTO_LOG_RATIO: f64 = 20.0;

/// A line through (x, median) points, with an optional (x, low, high) band.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub color: RGBColor,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
    pub band: Vec<(f64, f64, f64)>,
    /// Small print at an x: above the series' point there, or at the bottom of the plot with a
    /// cross when the series has no point there (e.g. "1/3 solved", "0/3 solved").
    pub notes: Vec<(f64, String)>,
}

#[derive(Clone, Debug)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub y_scale: Scale,
    /// Fixed y range (linear scale only), e.g. 0 to 100 for a percentage.
    pub y_range: Option<(f64, f64)>,
    pub series: Vec<Series>,
    /// A line of small print under the title (what the band is, how many runs).
    pub note: String,
    /// What the plot says when no series has a point.
    pub empty: String,
    /// Legend in the lower left corner instead of the upper left one.
    pub legend_below: bool,
}

impl Figure {
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.series.iter().flat_map(|s| {
            s.points
                .iter()
                .map(|p| p.1)
                .chain(s.band.iter().flat_map(|b| [b.1, b.2]))
        })
    }

    fn xs(&self) -> impl Iterator<Item = f64> + '_ {
        self.series
            .iter()
            .flat_map(|s| {
                s.points
                    .iter()
                    .map(|p| p.0)
                    .chain(s.band.iter().map(|b| b.0))
            })
            .filter(|x| x.is_finite())
    }

    /// Whether the y axis is drawn logarithmic.
    pub fn is_log(&self) -> bool {
        match self.y_scale {
            Scale::Linear => false,
            Scale::Log => true,
            Scale::Auto => {
                let (lo, hi) = positive_range(self.values());
                lo.is_finite() && hi / lo > AUTO_LOG_RATIO
            }
        }
    }
}

fn positive_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// Writes `DIR/STEM.png` and `DIR/STEM.svg`; returns their paths.
pub fn write(fig: &Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, String> {
    register_font()?;
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    {
        let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
        draw(&root, fig)?;
        root.present()
            .map_err(|e| format!("cannot write `{}`: {e}", png.display()))?;
    }
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw(&root, fig)?;
        root.present()
            .map_err(|e| format!("cannot write `{}`: {e}", svg.display()))?;
    }
    Ok(vec![png, svg])
}

fn err<E: std::fmt::Display>(e: E) -> String {
    format!("cannot draw a figure: {e}")
}

/// Axis numbers: integers without decimals, small values with enough digits to tell them apart.
pub fn number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (v - v.round()).abs() < 1e-9 && a < 1e7 {
        format!("{}", v.round() as i64)
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 1.0 {
        trim(format!("{v:.2}"))
    } else {
        // Two significant digits.
        let digits = (-a.log10().floor()) as usize + 1;
        trim(format!("{v:.digits$}"))
    }
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Labelled and light grid values of a log axis from `lo` to `hi`: 1, 2 and 5 times the
/// powers of ten over up to about two decades, the powers of ten (every other one beyond eight
/// decades) otherwise; light lines at 1 to 9 times the powers of ten.
pub fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return (vec![], vec![]);
    }
    let decades = (hi / lo).log10();
    let mults: &[f64] = if decades <= 2.5 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let step = if decades > 8.0 { 2 } else { 1 };
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let (mut bold, mut light) = (vec![], vec![]);
    for k in k0..=k1 {
        let p = 10f64.powi(k);
        if k.rem_euclid(step) == 0 {
            bold.extend(
                mults
                    .iter()
                    .map(|m| m * p)
                    .filter(|v| (lo..=hi).contains(v)),
            );
        }
        light.extend(
            (1..=9)
                .map(|m| f64::from(m) * p)
                .filter(|v| (lo..=hi).contains(v)),
        );
    }
    (bold, light)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let (title_area, plot_area) = root.split_vertically(64);
    title_area
        .draw(&Text::new(
            fig.title.clone(),
            (20, 10),
            ("sans-serif", 24).into_font().color(&BLACK),
        ))
        .map_err(err)?;
    title_area
        .draw(&Text::new(
            fig.note.clone(),
            (20, 40),
            ("sans-serif", 15).into_font().color(&GREY),
        ))
        .map_err(err)?;

    let (mut x0, mut x1) = fig
        .xs()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !x0.is_finite() {
        (x0, x1) = (0.0, 1.0);
    }
    let pad = ((x1 - x0) * 0.04).max(0.5);
    let xmax = x1;
    let (x0, mut x1) = (x0 - pad, x1 + pad);
    // Notes at the last x go right of their point: widen the axis to make room for them.
    let need = fig
        .series
        .iter()
        .flat_map(|s| s.notes.iter())
        .filter(|(x, _)| (x - xmax).abs() < 1e-9)
        .map(|(_, t)| (t.chars().count() * NOTE_CHAR_PX + 16) as f64)
        .fold(0.0, f64::max);
    let plot_px = f64::from(SIZE.0) - 125.0;
    if need > 0.0 && need < plot_px / 2.0 {
        let extra = need * (xmax - x0) / (plot_px - need);
        x1 = x1.max(xmax + extra);
    }

    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .margin_left(10)
        .margin_right(30)
        .margin_bottom(10)
        .x_label_area_size(55)
        .y_label_area_size(85);
    let empty = fig.series.iter().all(|s| s.points.is_empty());
    if fig.is_log() {
        let (lo, hi) = positive_range(fig.values());
        let (lo, hi) = if lo.is_finite() {
            (lo, hi)
        } else {
            (1e-3, 1.0)
        };
        // Room above the data for the legend (a third of the span, at least half a decade)
        // and below it for the "k/n solved" notes of unsolved points.
        let span = (hi / lo).log10().max(1.0);
        let (lo, hi) = (
            lo / 10f64.powf((0.15 * span).max(0.3)),
            hi * 10f64.powf((0.35 * span).max(0.5)),
        );
        let (bold, light) = log_ticks(lo, hi);
        let mut chart = builder
            .build_cartesian_2d(
                x0..x1,
                (lo..hi)
                    .log_scale()
                    .with_key_points(bold)
                    .with_light_points(light),
            )
            .map_err(err)?;
        body(&mut chart, fig, empty)
    } else {
        let (lo, hi) = match fig.y_range {
            Some(r) => r,
            None => {
                let (lo, hi) = fig
                    .values()
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                if lo.is_finite() {
                    let lo = lo.min(0.0);
                    let hi = if hi > lo { hi } else { lo + 1.0 };
                    (lo, hi + (hi - lo) * 0.3)
                } else {
                    (0.0, 1.0)
                }
            }
        };
        let mut chart = builder.build_cartesian_2d(x0..x1, lo..hi).map_err(err)?;
        body(&mut chart, fig, empty)
    }
}

fn body<'a, DB, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    fig: &Figure,
    empty: bool,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let xs: Vec<f64> = {
        let mut v: Vec<f64> = fig.xs().collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    // Every integer on a short axis, else about five to eleven round numbers.
    let span = match (xs.first(), xs.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    let x_labels = if span <= 10.0 {
        span as usize + 1
    } else {
        xs.len().clamp(5, 11)
    };
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .x_labels(x_labels)
        .y_labels(10)
        .x_label_formatter(&|v| {
            if (v - v.round()).abs() < 1e-6 {
                format!("{}", v.round() as i64)
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|v| number(*v))
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.15))
        .draw()
        .map_err(err)?;

    for s in &fig.series {
        let color = s.color;
        if s.band.len() >= 2 {
            let mut ring: Vec<(f64, f64)> = s.band.iter().map(|b| (b.0, b.2)).collect();
            ring.extend(s.band.iter().rev().map(|b| (b.0, b.1)));
            chart
                .draw_series(std::iter::once(Polygon::new(
                    ring,
                    color.mix(0.16).filled(),
                )))
                .map_err(err)?;
        } else if let Some(b) = s.band.first() {
            // A single point: the band is a vertical bar.
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(b.0, b.1), (b.0, b.2)],
                    color.mix(0.35).stroke_width(6),
                )))
                .map_err(err)?;
        }
    }
    for s in &fig.series {
        let color = s.color;
        let style = color.stroke_width(2);
        let dashed = s.dashed;
        let anno = if dashed {
            chart
                .draw_series(DashedLineSeries::new(s.points.clone(), 9, 6, style))
                .map_err(err)?
        } else {
            chart
                .draw_series(LineSeries::new(s.points.clone(), style))
                .map_err(err)?
        };
        anno.label(s.label.clone()).legend(move |(x, y)| {
            // The legend shows the line's look: dashes and hollow markers for dashed series.
            if dashed {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(-2, 0), (5, 0)], color.stroke_width(2))
                    + PathElement::new(vec![(17, 0), (24, 0)], color.stroke_width(2))
                    + Circle::new((11, 0), 4, color.stroke_width(2))
            } else {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(-2, 0), (24, 0)], color.stroke_width(2))
                    + PathElement::new(vec![(-2, 0), (24, 0)], color.stroke_width(2))
                    + Circle::new((11, 0), 4, color.filled())
            }
        });
        let marker_style = if dashed {
            color.stroke_width(2)
        } else {
            color.filled()
        };
        chart
            .draw_series(s.points.iter().map(|p| Circle::new(*p, 4, marker_style)))
            .map_err(err)?;
    }
    let bottom = chart.y_range().start;
    let xlast = fig.xs().fold(f64::NEG_INFINITY, f64::max);
    for s in &fig.series {
        let color = s.color;
        for (x, text) in &s.notes {
            let font = ("sans-serif", 13).into_font().color(&color);
            // Above right of the point; at the last x, right of it (the axis has room there).
            let (dx, dy) = if (x - xlast).abs() < 1e-9 {
                (9, -7)
            } else {
                (6, -20)
            };
            let at = s.points.iter().find(|p| (p.0 - x).abs() < 1e-9);
            let element = match at {
                Some(p) => {
                    EmptyElement::at(*p)
                        + Cross::new((0, 0), 0, color.stroke_width(1))
                        + Text::new(text.clone(), (dx, dy), font)
                }
                None => {
                    EmptyElement::at((*x, bottom))
                        + Cross::new((0, -8), 5, color.stroke_width(2))
                        + Text::new(text.clone(), (dx, dy - 8), font)
                }
            };
            chart.draw_series(std::iter::once(element)).map_err(err)?;
        }
    }
    if empty {
        let (xr, yr) = (chart.x_range(), chart.y_range());
        let at = ((xr.start + xr.end) / 2.0, (yr.start + yr.end) / 2.0);
        chart
            .draw_series(std::iter::once(Text::new(
                fig.empty.clone(),
                at,
                ("sans-serif", 20).into_font().color(&GREY),
            )))
            .map_err(err)?;
    } else {
        chart
            .configure_series_labels()
            .position(if fig.legend_below {
                SeriesLabelPosition::LowerLeft
            } else {
                SeriesLabelPosition::UpperLeft
            })
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .legend_area_size(34)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(20.0), "20");
        assert_eq!(number(0.05), "0.05");
        assert_eq!(number(0.0123), "0.012");
        assert_eq!(number(2.5), "2.5");
        assert_eq!(number(1e-4), "1e-4");
    }

    #[test]
    fn log_axis_ticks() {
        let (bold, light) = log_ticks(0.15, 30.0);
        assert_eq!(bold, vec![0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        assert!(light.contains(&3.0) && light.contains(&0.9));
        let (bold, _) = log_ticks(1e-4, 10.0);
        assert_eq!(bold.len(), 6);
        assert!(log_ticks(0.0, 1.0).0.is_empty());
    }

    #[test]
    fn auto_scale_goes_log_over_decades() {
        let mut fig = Figure {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            y_scale: Scale::Auto,
            y_range: None,
            series: vec![Series {
                label: "a".into(),
                color: BLUE,
                dashed: false,
                points: vec![(0.0, 1.0), (1.0, 2.0)],
                band: vec![],
                notes: vec![],
            }],
            note: String::new(),
            empty: String::new(),
            legend_below: false,
        };
        assert!(!fig.is_log());
        fig.series[0].points.push((2.0, 1000.0));
        assert!(fig.is_log());
    }
}
