//! `policy.svg`, the paper's Fig. 3: the fused policy per joint (or robot-free coordinate),
//! one panel each, mean with its ±2σ band; the steps of low variance marked along the bottom;
//! the segments behind in the colour of their kind (kept, planned, infeasible, GP only) and the
//! mean drawn in the same colour; optionally a second trajectory overlaid, dashed.
//!
//! The input is plain data ([`PolicyPlot`]), so whoever classifies and splices (the hybrid
//! splicer) feeds its own segments and low-variance marks.

use std::ops::Range;

use anyhow::{Result, bail};
use plotters::prelude::*;

use super::SegmentKind;
use super::policies::time_range;
use super::style::{self, Area, LegendEntry, Swatch};

/// One channel of the fused policy.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Channel {
    /// Its name (`q0`, or the skill's column).
    pub(crate) name: String,
    /// Its unit (`rad`; empty when unknown).
    pub(crate) unit: String,
    /// Mean per step.
    pub(crate) mean: Vec<f64>,
    /// The fused variance per step.
    pub(crate) var: Vec<f64>,
}

/// A run of steps and what became of it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SegmentMark {
    /// Its steps (end exclusive).
    pub(crate) steps: Range<usize>,
    /// Its kind.
    pub(crate) kind: SegmentKind,
}

/// A second trajectory drawn over the policy (e.g. the spliced one over the GP one).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Overlay {
    /// What it is, for the legend.
    pub(crate) label: String,
    /// Per channel, its value at every step.
    pub(crate) channels: Vec<Vec<f64>>,
}

/// What `policy.svg` shows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PolicyPlot {
    /// What the figure is of (e.g. "GP only, Katana").
    pub(crate) subtitle: String,
    /// Time of every step (s).
    pub(crate) times: Vec<f64>,
    /// One panel each.
    pub(crate) channels: Vec<Channel>,
    /// Per channel, per step, whether the step is low-variance in that channel (the paper marks
    /// each DOF's own low-variance steps; the kept segments are where all of them are); empty:
    /// no marks.
    pub(crate) low_variance: Vec<Vec<bool>>,
    /// The segments (may be empty: the mean in one colour).
    pub(crate) segments: Vec<SegmentMark>,
    /// A second trajectory, if any.
    pub(crate) overlay: Option<Overlay>,
}

/// Width and height of one panel (pixels).
const PANEL: (u32, u32) = (1100, 200);

impl PolicyPlot {
    /// The figure as SVG text.
    ///
    /// # Errors
    /// No channel; a channel, the marks or the overlay whose length is not the number of steps;
    /// a segment outside the steps (each named); a drawing failure.
    pub(crate) fn render(&self) -> Result<String> {
        self.check()?;
        let n = self.channels.len();
        let size = (PANEL.0 + 20, PANEL.1 * n as u32 + style::HEADER_HEIGHT);
        let mut legend = vec![LegendEntry::new(
            Swatch::Fill(style::TOTAL_BAND, 0.45),
            "±2σ",
        )];
        let mut kinds: Vec<SegmentKind> = self.segments.iter().map(|s| s.kind).collect();
        kinds.sort();
        kinds.dedup();
        if kinds.is_empty() {
            legend.insert(0, LegendEntry::new(Swatch::Line(style::MEAN), "mean"));
        }
        for k in &kinds {
            legend.push(LegendEntry::new(Swatch::Line(k.colour()), k.label()));
        }
        if self.low_variance.iter().flatten().any(|&b| b) {
            legend.push(LegendEntry::new(
                Swatch::Dot(style::LOW_VARIANCE),
                "low-variance step",
            ));
        }
        if let Some(o) = &self.overlay {
            legend.push(LegendEntry::new(
                Swatch::Dashed(style::OVERLAY),
                o.label.clone(),
            ));
        }
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE)?;
            let subtitle = match self.caption_of_segments() {
                c if c.is_empty() => self.subtitle.clone(),
                c => format!("{} {c}", self.subtitle),
            };
            let body = style::header(
                &root,
                "Fused policy per joint (paper, Fig. 3)",
                &subtitle,
                &legend,
            )?;
            let body = body.margin(0, 0, 10, 24);
            let panels = body.split_evenly((n, 1));
            for (i, area) in panels.iter().enumerate() {
                self.panel(area, i)?;
            }
            root.present()?;
        }
        Ok(svg)
    }

    fn check(&self) -> Result<()> {
        let t = self.times.len();
        if self.channels.is_empty() {
            bail!("policy.svg: no channel to draw");
        }
        for c in &self.channels {
            if c.mean.len() != t || c.var.len() != t {
                bail!(
                    "policy.svg: channel {} has {} means and {} variances for {t} steps",
                    c.name,
                    c.mean.len(),
                    c.var.len()
                );
            }
        }
        if !self.low_variance.is_empty() {
            if self.low_variance.len() != self.channels.len() {
                bail!(
                    "policy.svg: low-variance marks for {} channels, the policy has {}",
                    self.low_variance.len(),
                    self.channels.len()
                );
            }
            for (c, marks) in self.channels.iter().zip(&self.low_variance) {
                if marks.len() != t {
                    bail!(
                        "policy.svg: channel {}: {} low-variance marks for {t} steps",
                        c.name,
                        marks.len()
                    );
                }
            }
        }
        for (i, s) in self.segments.iter().enumerate() {
            if s.steps.start >= s.steps.end || s.steps.end > t {
                bail!(
                    "policy.svg: segment {i} ({}) covers steps {:?}, outside 0..{t} or empty",
                    s.kind.label(),
                    s.steps
                );
            }
        }
        if let Some(o) = &self.overlay
            && (o.channels.len() != self.channels.len() || o.channels.iter().any(|c| c.len() != t))
        {
            bail!(
                "policy.svg: the overlay {} needs {} channels of {t} steps",
                o.label,
                self.channels.len()
            );
        }
        Ok(())
    }

    /// The time span a segment covers: from half way to the step before it to half way to the
    /// step after it, so that adjacent segments meet.
    fn span(&self, steps: &Range<usize>) -> (f64, f64) {
        let t = &self.times;
        let mid = |k: usize| (t[k - 1] + t[k]) / 2.0;
        let lo = if steps.start == 0 {
            t[0]
        } else {
            mid(steps.start)
        };
        let hi = if steps.end >= t.len() {
            t[t.len() - 1]
        } else {
            mid(steps.end)
        };
        (lo, hi)
    }

    fn panel(&self, area: &Area<'_>, i: usize) -> Result<()> {
        let c = &self.channels[i];
        let (t0, t1) = time_range(&self.times);
        let overlay = self.overlay.as_ref().map(|o| &o.channels[i]);
        let values =
            style::band_values(&c.mean, &c.var).chain(overlay.into_iter().flatten().copied());
        let (y0, y1) = style::padded_range(values);
        let mut chart = ChartBuilder::on(area)
            .margin(6)
            .x_label_area_size(36)
            .y_label_area_size(72)
            .build_cartesian_2d(t0..t1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(if i + 1 == self.channels.len() {
                "time (s)"
            } else {
                ""
            })
            .y_desc(style::with_unit(&c.name, &c.unit))
            .x_labels(12)
            .y_labels(5)
            .label_style(style::text(style::LABEL_SIZE))
            .x_label_formatter(&style::tick)
            .y_label_formatter(&style::tick)
            .axis_desc_style(style::text(style::CAPTION_SIZE))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .draw()?;
        for s in &self.segments {
            let (a, b) = self.span(&s.steps);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(a, y0), (b, y1)],
                s.kind.colour().mix(0.10).filled(),
            )))?;
        }
        chart.draw_series(std::iter::once(Polygon::new(
            style::band(&self.times, &c.mean, &c.var),
            style::TOTAL_BAND.mix(0.45).filled(),
        )))?;
        let point = |k: usize| (self.times[k], c.mean[k]);
        let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        if self.segments.is_empty() {
            chart.draw_series(LineSeries::new(
                (0..self.times.len()).map(point).filter(finite),
                style::MEAN.stroke_width(2),
            ))?;
        }
        for s in &self.segments {
            // Each run reaches on to the next step so that the line has no gap.
            let end = (s.steps.end + 1).min(self.times.len());
            chart.draw_series(LineSeries::new(
                (s.steps.start..end).map(point).filter(finite),
                s.kind.colour().stroke_width(3),
            ))?;
        }
        if let Some(o) = overlay {
            chart.draw_series(DashedLineSeries::new(
                self.times
                    .iter()
                    .copied()
                    .zip(o.iter().copied())
                    .filter(finite),
                6,
                4,
                style::OVERLAY.stroke_width(2),
            ))?;
        }
        let rug = y0 + 0.04 * (y1 - y0);
        chart.draw_series(
            self.low_variance
                .get(i)
                .into_iter()
                .flatten()
                .enumerate()
                .filter(|(_, low)| **low)
                .map(|(k, _)| Circle::new((self.times[k], rug), 3, style::LOW_VARIANCE.filled())),
        )?;
        Ok(())
    }

    /// A count of the segments, for the subtitle (empty for fewer than two).
    fn caption_of_segments(&self) -> String {
        if self.segments.len() < 2 {
            return String::new();
        }
        let count = |k: SegmentKind| self.segments.iter().filter(|s| s.kind == k).count();
        let mut parts = Vec::new();
        for k in SegmentKind::ALL {
            let n = count(k);
            if n > 0 {
                parts.push(format!("{n} {}", k.label()));
            }
        }
        format!("{} segments: {}.", self.segments.len(), parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot() -> PolicyPlot {
        let t = 20;
        let times: Vec<f64> = (0..t).map(|k| k as f64 * 0.1).collect();
        let channel = |name: &str, phase: f64| Channel {
            name: name.into(),
            unit: "rad".into(),
            mean: times.iter().map(|x| (x + phase).sin()).collect(),
            var: times.iter().map(|x| 0.01 + 0.02 * x).collect(),
        };
        PolicyPlot {
            subtitle: "test".into(),
            channels: vec![channel("q0", 0.0), channel("q1", 1.0), channel("q2", 2.0)],
            // Each channel low at the ends, the first one also in the middle.
            low_variance: (0..3)
                .map(|c| {
                    (0..t)
                        .map(|k| !(6..15).contains(&k) || (c == 0 && k == 10))
                        .collect()
                })
                .collect(),
            segments: vec![
                SegmentMark {
                    steps: 0..6,
                    kind: SegmentKind::Kept,
                },
                SegmentMark {
                    steps: 6..15,
                    kind: SegmentKind::Planned,
                },
                SegmentMark {
                    steps: 15..20,
                    kind: SegmentKind::Kept,
                },
            ],
            overlay: Some(Overlay {
                label: "GP only".into(),
                channels: vec![vec![0.0; t]; 3],
            }),
            times,
        }
    }

    #[test]
    fn draws_a_band_per_channel_and_the_segments_and_marks() {
        let p = plot();
        let svg = p.render().unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let polygons = doc
            .descendants()
            .filter(|n| n.has_tag_name("polygon"))
            .count();
        assert_eq!(polygons, 3, "one band per channel");
        // 3 segment backgrounds per panel, and the legend's swatches.
        let rects = doc.descendants().filter(|n| n.has_tag_name("rect")).count();
        assert!(rects >= 9, "{rects}");
        let marks = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle"))
            .count();
        let low = p.low_variance.iter().flatten().filter(|&&b| b).count();
        assert_eq!(low, 3 * 11 + 1);
        assert_eq!(
            marks,
            low + 1,
            "a mark per low step of each channel, one in the legend"
        );
        let text: String = doc
            .descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text())
            .collect::<Vec<_>>()
            .join("|");
        for want in [
            "q0 (rad)", "q2 (rad)", "kept", "planned", "GP only", "time (s)",
        ] {
            assert!(text.contains(want), "{want} missing in {text}");
        }
    }

    #[test]
    fn non_finite_values_are_left_out_not_drawn_at_the_origin() {
        let mut p = plot();
        p.channels[1].mean[4] = f64::NAN;
        p.channels[1].var[5] = f64::INFINITY;
        let svg = p.render().unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        assert_eq!(
            doc.descendants()
                .filter(|n| n.has_tag_name("polygon"))
                .count(),
            3
        );
    }

    #[test]
    fn bad_inputs_are_named() {
        let mut p = plot();
        p.segments[1].steps = 6..25;
        let e = p.render().unwrap_err().to_string();
        assert!(e.contains("segment 1") && e.contains("planned"), "{e}");
        let mut p = plot();
        p.channels[2].var.pop();
        let e = p.render().unwrap_err().to_string();
        assert!(e.contains("channel q2"), "{e}");
        let mut p = plot();
        p.low_variance[1].pop();
        let e = p.render().unwrap_err().to_string();
        assert!(
            e.contains("channel q1") && e.contains("low-variance"),
            "{e}"
        );
        let mut p = plot();
        p.low_variance.pop();
        assert!(p.render().unwrap_err().to_string().contains("2 channels"));
    }
}
