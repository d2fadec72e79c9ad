//! What the report's figures share: colours, fonts, the title-and-legend header, value ranges
//! and ±2σ bands, so that the three pictures read alike and each figure module only lays out
//! its own panels.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The drawing area of every figure: an SVG written into a string.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// The font family of every text.
pub(crate) const FONT: &str = "sans-serif";
/// Figure titles.
pub(crate) const TITLE_SIZE: f64 = 24.0;
/// Panel captions and legend entries.
pub(crate) const CAPTION_SIZE: f64 = 17.0;
/// Axis labels and tick labels.
pub(crate) const LABEL_SIZE: f64 = 14.0;
/// Height of a figure's header (title, subtitle, legend), in pixels.
pub(crate) const HEADER_HEIGHT: u32 = 86;
/// How many standard deviations the bands span on each side of the mean.
pub(crate) const BAND_SIGMAS: f64 = 2.0;

/// The mean of a policy.
pub(crate) const MEAN: RGBColor = RGBColor(20, 60, 130);
/// The ±2σ band of the total predictive variance.
pub(crate) const TOTAL_BAND: RGBColor = RGBColor(120, 170, 230);
/// The ±2σ band of the latent variance alone (the rest of the total band is the noise r(t)).
pub(crate) const LATENT_BAND: RGBColor = RGBColor(40, 90, 170);
/// Kept segments: where the demonstrations agree.
pub(crate) const KEPT: RGBColor = RGBColor(30, 150, 50);
/// Re-planned segments.
pub(crate) const PLANNED: RGBColor = RGBColor(235, 120, 10);
/// Segments no collision-free motion was found for.
pub(crate) const INFEASIBLE: RGBColor = RGBColor(210, 30, 40);
/// The GP policy alone (no splicing).
pub(crate) const GP_ONLY: RGBColor = RGBColor(40, 100, 200);
/// Low-variance steps.
pub(crate) const LOW_VARIANCE: RGBColor = RGBColor(130, 60, 170);
/// A second trajectory overlaid for comparison.
pub(crate) const OVERLAY: RGBColor = RGBColor(90, 90, 90);
/// Obstacles' fill and outline.
pub(crate) const OBSTACLE: RGBColor = RGBColor(110, 110, 110);
/// The table.
pub(crate) const TABLE: RGBColor = RGBColor(150, 105, 60);

/// A text style of the given size, anchored at its top left.
pub(crate) fn text(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A line of this colour.
    Line(RGBColor),
    /// A dashed line of this colour.
    Dashed(RGBColor),
    /// A filled box of this colour and opacity.
    Fill(RGBColor, f64),
    /// A dot of this colour.
    Dot(RGBColor),
}

/// One legend entry: its swatch and its words.
#[derive(Debug, Clone)]
pub(crate) struct LegendEntry {
    /// How it looks in the figure.
    pub(crate) swatch: Swatch,
    /// What it is.
    pub(crate) label: String,
}

impl LegendEntry {
    /// An entry.
    pub(crate) fn new(swatch: Swatch, label: impl Into<String>) -> Self {
        Self {
            swatch,
            label: label.into(),
        }
    }
}

/// Splits off and draws the figure's header (title, one line of explanation, the legend in a
/// row) and returns the area below it.
pub(crate) fn header<'a>(
    root: &Area<'a>,
    title: &str,
    subtitle: &str,
    legend: &[LegendEntry],
) -> Result<Area<'a>> {
    let (head, body) = root.split_vertically(HEADER_HEIGHT);
    head.draw(&Text::new(title.to_owned(), (16, 8), text(TITLE_SIZE)))?;
    head.draw(&Text::new(
        subtitle.to_owned(),
        (16, 36),
        text(LABEL_SIZE).color(&RGBColor(60, 60, 60)),
    ))?;
    let y = 66;
    let mut x = 16;
    for entry in legend {
        swatch(&head, entry.swatch, x, y)?;
        head.draw(&Text::new(
            entry.label.clone(),
            (x + 34, y),
            text(LABEL_SIZE).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        x += 34 + text_width(&entry.label, LABEL_SIZE) + 18;
    }
    Ok(body)
}

/// A rough width of `s` in pixels (the SVG has no font metrics; this errs on the wide side).
pub(crate) fn text_width(s: &str, size: f64) -> i32 {
    (s.chars().count() as f64 * size * 0.52).ceil() as i32
}

fn swatch(area: &Area<'_>, s: Swatch, x: i32, y: i32) -> Result<()> {
    match s {
        Swatch::Line(c) => {
            area.draw(&PathElement::new(
                vec![(x, y), (x + 26, y)],
                c.stroke_width(3),
            ))?;
        }
        Swatch::Dashed(c) => {
            for k in 0..3 {
                let x0 = x + 10 * k;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + 6, y)],
                    c.stroke_width(3),
                ))?;
            }
        }
        Swatch::Fill(c, alpha) => {
            area.draw(&Rectangle::new(
                [(x, y - 7), (x + 26, y + 7)],
                c.mix(alpha).filled(),
            ))?;
        }
        Swatch::Dot(c) => {
            area.draw(&Circle::new((x + 13, y), 4, c.filled()))?;
        }
    }
    Ok(())
}

/// A range covering every finite value, widened by 5 % on each side; a flat or empty set gets a
/// unit-sized (or ±1) range around its value so that the axis is never degenerate.
pub(crate) fn padded_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let half = (lo.abs() * 0.05).max(1e-3);
        return (lo - half, hi + half);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// The closed outline of the band mean ± [`BAND_SIGMAS`]·√var over `times`: along the upper
/// edge, then back along the lower one. Steps with a non-finite value are left out.
pub(crate) fn band(times: &[f64], mean: &[f64], var: &[f64]) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64, f64)> = times
        .iter()
        .zip(mean)
        .zip(var)
        .filter(|((t, m), v)| t.is_finite() && m.is_finite() && v.is_finite() && **v >= 0.0)
        .map(|((t, m), v)| (*t, *m, BAND_SIGMAS * v.sqrt()))
        .collect();
    let upper = pts.iter().map(|&(t, m, w)| (t, m + w));
    let lower = pts.iter().rev().map(|&(t, m, w)| (t, m - w));
    upper.chain(lower).collect()
}

/// The band's extreme values (to size an axis that shows it whole).
pub(crate) fn band_values<'a>(mean: &'a [f64], var: &'a [f64]) -> impl Iterator<Item = f64> + 'a {
    mean.iter().zip(var).flat_map(|(m, v)| {
        let w = BAND_SIGMAS * v.max(0.0).sqrt();
        [m - w, m + w]
    })
}

/// A tick label: up to 4 significant digits, without trailing zeros, and `0` rather than
/// `-0.0`.
pub(crate) fn tick(v: &f64) -> String {
    let v = *v;
    if !v.is_finite() {
        return String::new();
    }
    if v.abs() < 1e-12 {
        return "0".to_owned();
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The axis label of a quantity with a unit ("x (m)"), or the quantity alone without one.
pub(crate) fn with_unit(quantity: &str, unit: &str) -> String {
    if unit.is_empty() {
        quantity.to_owned()
    } else {
        format!("{quantity} ({unit})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_range_widens_and_never_degenerates() {
        let (lo, hi) = padded_range([1.0, 3.0, f64::NAN]);
        assert!((lo - 0.9).abs() < 1e-12 && (hi - 3.1).abs() < 1e-12);
        let (lo, hi) = padded_range([2.0, 2.0]);
        assert!(lo < 2.0 && hi > 2.0);
        assert_eq!(padded_range(std::iter::empty()), (-1.0, 1.0));
    }

    #[test]
    fn ticks_are_short_and_never_negative_zero() {
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&-1e-17), "0");
        assert_eq!(tick(&0.05), "0.05");
        assert_eq!(tick(&0.1), "0.1");
        assert_eq!(tick(&-0.35), "-0.35");
        assert_eq!(tick(&10.0), "10");
        assert_eq!(tick(&1500.0), "1500");
        assert_eq!(tick(&0.123456), "0.1235");
    }

    #[test]
    fn band_goes_out_along_the_top_and_back_along_the_bottom() {
        let b = band(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0], &[1.0, 4.0, f64::NAN]);
        assert_eq!(b, vec![(0.0, 2.0), (1.0, 5.0), (1.0, -3.0), (0.0, -2.0)]);
    }
}
