//! `policies.svg`, the paper's Fig. 2: every frame's learned policy, one panel per frame
//! (rows) and coordinate (columns), mean with the ±2σ band of the total predictive variance and,
//! darker inside it, the band of the latent variance alone. What lies between the two is the
//! noise term r(t): how much the demonstrations disagree, the quantity the splicer keeps or cuts
//! by (method notes §1.7).

use anyhow::{Result, bail};
use plotters::prelude::*;
use splice_lfd::estimates::StepModel;

use super::style::{self, Area, LegendEntry, Swatch};

/// One coordinate of one frame, per step.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CoordSeries {
    /// Its name (`x`, `y`, `z`, or the skill's own column name).
    pub(crate) name: String,
    /// Mean per step.
    pub(crate) mean: Vec<f64>,
    /// Latent variance v(t) per step.
    pub(crate) latent_var: Vec<f64>,
    /// Noise term r(t) per step.
    pub(crate) noise_var: Vec<f64>,
}

/// One frame: the end effector relative to one object.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FrameSeries {
    /// The object's name.
    pub(crate) object: String,
    /// Its coordinates.
    pub(crate) coords: Vec<CoordSeries>,
}

/// What `policies.svg` shows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PoliciesPlot {
    /// What the figure is of, one line under the title.
    pub(crate) subtitle: String,
    /// Time of every step (s).
    pub(crate) times: Vec<f64>,
    /// Unit of the coordinates (`m`; empty when unknown, as for a robot-free skill).
    pub(crate) unit: String,
    /// The frames, one row of panels each.
    pub(crate) frames: Vec<FrameSeries>,
}

/// Width and height of one panel (pixels).
const PANEL: (u32, u32) = (400, 270);

impl PoliciesPlot {
    /// The frames of a skill's per-step model, their coordinates named by `coord_names`
    /// (`x`, `y`, `z` for a robot's end effector, a robot-free skill's columns); `c0`, `c1`, …
    /// past its end.
    pub(crate) fn from_model(model: &StepModel, coord_names: &[String], unit: &str) -> Self {
        let times = model.s().iter().map(|s| s * model.duration()).collect();
        let frames = model
            .frames()
            .iter()
            .map(|f| {
                let dim = f.steps.first().map_or(0, |e| e.dim());
                let coords = (0..dim)
                    .map(|i| CoordSeries {
                        name: coord_name(i, coord_names),
                        mean: f.steps.iter().map(|e| e.mean[i]).collect(),
                        latent_var: f.steps.iter().map(|e| e.latent_var[i]).collect(),
                        noise_var: f.steps.iter().map(|e| e.noise_var[i]).collect(),
                    })
                    .collect();
                FrameSeries {
                    object: f.object.clone(),
                    coords,
                }
            })
            .collect();
        Self {
            subtitle: String::new(),
            times,
            unit: unit.to_owned(),
            frames,
        }
    }

    /// The figure as SVG text.
    ///
    /// # Errors
    /// No frame, a frame without coordinates, series whose length is not the number of
    /// steps (named), or a drawing failure.
    pub(crate) fn render(&self) -> Result<String> {
        let rows = self.frames.len();
        let cols = self
            .frames
            .iter()
            .map(|f| f.coords.len())
            .max()
            .unwrap_or(0);
        if rows == 0 || cols == 0 {
            bail!("policies.svg: the skill has no frame to draw");
        }
        for f in &self.frames {
            for c in &f.coords {
                for (part, v) in [
                    ("mean", &c.mean),
                    ("latent variance", &c.latent_var),
                    ("noise variance", &c.noise_var),
                ] {
                    if v.len() != self.times.len() {
                        bail!(
                            "policies.svg: frame {} coordinate {}: {} {} values for {} steps",
                            f.object,
                            c.name,
                            v.len(),
                            part,
                            self.times.len()
                        );
                    }
                }
            }
        }
        let size = (
            PANEL.0 * cols as u32 + 20,
            PANEL.1 * rows as u32 + style::HEADER_HEIGHT,
        );
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE)?;
            let body = style::header(
                &root,
                "Learned policy of each object frame (paper, Fig. 2)",
                &self.subtitle,
                &[
                    LegendEntry::new(Swatch::Line(style::MEAN), "mean"),
                    LegendEntry::new(
                        Swatch::Fill(style::TOTAL_BAND, 0.45),
                        "±2σ total (latent + noise r(t))",
                    ),
                    LegendEntry::new(
                        Swatch::Fill(style::LATENT_BAND, 0.55),
                        "±2σ latent (GP's uncertainty of the mean)",
                    ),
                ],
            )?;
            let body = body.margin(0, 0, 10, 24);
            let panels = body.split_evenly((rows, cols));
            for (r, f) in self.frames.iter().enumerate() {
                for (c, coord) in f.coords.iter().enumerate() {
                    self.panel(&panels[r * cols + c], f, coord)?;
                }
            }
            root.present()?;
        }
        Ok(svg)
    }

    fn panel(&self, area: &Area<'_>, frame: &FrameSeries, c: &CoordSeries) -> Result<()> {
        let total: Vec<f64> = c
            .latent_var
            .iter()
            .zip(&c.noise_var)
            .map(|(v, r)| v + r)
            .collect();
        let (t0, t1) = time_range(&self.times);
        let (y0, y1) = style::padded_range(style::band_values(&c.mean, &total));
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{} frame: {}", frame.object, c.name),
                style::text(style::CAPTION_SIZE),
            )
            .margin(6)
            .x_label_area_size(38)
            .y_label_area_size(62)
            .build_cartesian_2d(t0..t1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(style::with_unit(
                &format!("{} rel. {}", c.name, frame.object),
                &self.unit,
            ))
            .x_labels(6)
            .y_labels(6)
            .label_style(style::text(style::LABEL_SIZE))
            .x_label_formatter(&style::tick)
            .y_label_formatter(&style::tick)
            .axis_desc_style(style::text(style::LABEL_SIZE))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .draw()?;
        chart.draw_series(std::iter::once(Polygon::new(
            style::band(&self.times, &c.mean, &total),
            style::TOTAL_BAND.mix(0.45).filled(),
        )))?;
        chart.draw_series(std::iter::once(Polygon::new(
            style::band(&self.times, &c.mean, &c.latent_var),
            style::LATENT_BAND.mix(0.55).filled(),
        )))?;
        chart.draw_series(LineSeries::new(
            self.times
                .iter()
                .zip(&c.mean)
                .filter(|(t, m)| t.is_finite() && m.is_finite())
                .map(|(t, m)| (*t, *m)),
            style::MEAN.stroke_width(2),
        ))?;
        Ok(())
    }
}

/// The time axis' range: the steps' times, or [0, 1] if they are degenerate.
pub(crate) fn time_range(times: &[f64]) -> (f64, f64) {
    let finite = times.iter().copied().filter(|t| t.is_finite());
    let lo = finite.clone().fold(f64::INFINITY, f64::min);
    let hi = finite.fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

fn coord_name(i: usize, names: &[String]) -> String {
    names.get(i).cloned().unwrap_or_else(|| format!("c{i}"))
}
