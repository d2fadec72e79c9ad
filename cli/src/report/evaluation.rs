//! `evaluation.svg` (`splice evaluate --report DIR`): per mode, the success rate and the
//! collision rate of the feasible scenes against the size of the largest unknown obstacle in
//! the scene (its bounding radius), in equal-width bins. One run has one obstacle count, so
//! size is the axis that varies within it.

use anyhow::{Result, bail};
use plotters::prelude::*;
use plotters::style::RGBColor;
use splice_hybrid::evaluate::Evaluation;

use super::style::{self, Area, LegendEntry, Swatch};

/// Bins of obstacle size on the x axis.
const BINS: usize = 4;
/// Width and height of one panel (pixels).
const PANEL: (u32, u32) = (520, 380);

/// One mode's rates per bin (`None` for a bin without feasible scenes).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ModeSeries {
    /// The mode's key (`gp`, `hybrid`, `plan_only`).
    pub(crate) key: String,
    /// Success rate per bin.
    pub(crate) success: Vec<Option<f64>>,
    /// Collision rate per bin.
    pub(crate) collision: Vec<Option<f64>>,
}

/// What `evaluation.svg` shows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EvaluationPlot {
    /// One line under the title.
    pub(crate) subtitle: String,
    /// Bin centres (cm).
    pub(crate) centres: Vec<f64>,
    /// Feasible scenes per bin.
    pub(crate) counts: Vec<usize>,
    /// Per mode.
    pub(crate) modes: Vec<ModeSeries>,
}

/// A mode's colour and its name in the legend.
fn look(key: &str) -> (RGBColor, &str) {
    match key {
        "gp" => (style::GP_ONLY, "GP only"),
        "hybrid" => (style::KEPT, "hybrid (splicer)"),
        "plan_only" => (style::PLANNED, "plan only (RRT-Connect)"),
        _ => (style::OVERLAY, "other"),
    }
}

impl EvaluationPlot {
    /// The rates of `eval`'s feasible scenes in [`BINS`] bins of the largest obstacle's size.
    pub(crate) fn from_evaluation(eval: &Evaluation) -> Self {
        let feasible: Vec<_> = eval
            .records
            .iter()
            .filter(|r| r.label.is_feasible())
            .collect();
        let sizes = feasible.iter().map(|r| r.largest_obstacle);
        let (lo, hi) = sizes.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let (lo, hi) = if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (0.0, lo.max(0.0) + 1e-3)
        };
        let width = (hi - lo) / BINS as f64;
        let bin = |x: f64| (((x - lo) / width) as usize).min(BINS - 1);
        let mut counts = vec![0; BINS];
        for r in &feasible {
            counts[bin(r.largest_obstacle)] += 1;
        }
        let modes = eval
            .modes
            .keys()
            .map(|key| {
                let mut ok = vec![0usize; BINS];
                let mut hit = vec![0usize; BINS];
                for r in &feasible {
                    if let Some(o) = r.modes.get(key) {
                        ok[bin(r.largest_obstacle)] += usize::from(o.success);
                        hit[bin(r.largest_obstacle)] += usize::from(o.collided);
                    }
                }
                let rate = |n: &[usize]| -> Vec<Option<f64>> {
                    n.iter()
                        .zip(&counts)
                        .map(|(&k, &c)| (c > 0).then(|| k as f64 / c as f64))
                        .collect()
                };
                ModeSeries {
                    key: key.clone(),
                    success: rate(&ok),
                    collision: rate(&hit),
                }
            })
            .collect();
        Self {
            subtitle: format!(
                "{} on the {}: {} scenes ({} feasible), {} unknown obstacle(s) each, seed {}; \
                 rates of the feasible scenes per bin of the largest obstacle's size.",
                eval.task, eval.robot, eval.scenes, eval.feasible, eval.obstacles, eval.seed
            ),
            centres: (0..BINS)
                .map(|b| 100.0 * (lo + width * (b as f64 + 0.5)))
                .collect(),
            counts,
            modes,
        }
    }

    /// The SVG text.
    ///
    /// # Errors
    /// No mode, series whose length is not the number of bins (named), or a drawing failure.
    pub(crate) fn render(&self) -> Result<String> {
        if self.modes.is_empty() {
            bail!("evaluation.svg: no mode to draw");
        }
        for m in &self.modes {
            if m.success.len() != self.centres.len() || m.collision.len() != self.centres.len() {
                bail!(
                    "evaluation.svg: mode {}: {} and {} rates for {} bins",
                    m.key,
                    m.success.len(),
                    m.collision.len(),
                    self.centres.len()
                );
            }
        }
        let legend: Vec<LegendEntry> = self
            .modes
            .iter()
            .map(|m| {
                let (colour, name) = look(&m.key);
                LegendEntry::new(Swatch::Line(colour), name)
            })
            .collect();
        let size = (2 * PANEL.0 + 20, PANEL.1 + style::HEADER_HEIGHT);
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE)?;
            let body = style::header(
                &root,
                "Success and collision rates per mode",
                &self.subtitle,
                &legend,
            )?;
            let body = body.margin(0, 0, 10, 24);
            let panels = body.split_evenly((1, 2));
            self.panel(&panels[0], "success rate", |m| &m.success)?;
            self.panel(&panels[1], "collision rate", |m| &m.collision)?;
            root.present()?;
        }
        Ok(svg)
    }

    fn panel(
        &self,
        area: &Area<'_>,
        what: &str,
        series: impl Fn(&ModeSeries) -> &Vec<Option<f64>>,
    ) -> Result<()> {
        let (x0, x1) = style::padded_range(self.centres.iter().copied());
        let counts: Vec<String> = self.counts.iter().map(|c| c.to_string()).collect();
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{what} (scenes per bin: {})", counts.join(", ")),
                style::text(style::CAPTION_SIZE),
            )
            .margin(6)
            .x_label_area_size(38)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, -0.02..1.02)?;
        chart
            .configure_mesh()
            .x_desc("largest obstacle, bounding radius (cm)")
            .y_desc(what)
            .x_labels(6)
            .y_labels(6)
            .label_style(style::text(style::LABEL_SIZE))
            .x_label_formatter(&style::tick)
            .y_label_formatter(&style::tick)
            .axis_desc_style(style::text(style::LABEL_SIZE))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .draw()?;
        for m in &self.modes {
            let (colour, _) = look(&m.key);
            let points: Vec<(f64, f64)> = self
                .centres
                .iter()
                .zip(series(m))
                .filter_map(|(&x, y)| y.map(|y| (x, y)))
                .collect();
            chart.draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?;
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot() -> EvaluationPlot {
        EvaluationPlot {
            subtitle: "test".into(),
            centres: vec![3.0, 4.0, 5.0, 6.0],
            counts: vec![2, 0, 3, 1],
            modes: vec![ModeSeries {
                key: "gp".into(),
                success: vec![Some(0.0), None, Some(0.5), Some(1.0)],
                collision: vec![Some(1.0), None, Some(0.5), Some(0.0)],
            }],
        }
    }

    #[test]
    fn renders_both_panels_with_the_legend() {
        let svg = plot().render().unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("success rate") && svg.contains("collision rate"));
        assert!(svg.contains("GP only"));
    }

    #[test]
    fn refuses_series_of_the_wrong_length() {
        let mut p = plot();
        p.modes[0].success.pop();
        let e = p.render().unwrap_err().to_string();
        assert!(e.contains("mode gp"), "{e}");
        p.modes.clear();
        assert!(p.render().is_err());
    }
}
