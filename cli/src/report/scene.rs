//! `scene.svg`: the scene from above (x–y) and from the side (x–z), at equal scale on both
//! axes: the obstacles as their projected outlines with their names, the table, the objects
//! with their names, the robot's base, and any number of end-effector paths, each part in the
//! colour of its kind (kept, planned, infeasible, GP only). A 2-D (robot-free) scene has the
//! top view only.

use anyhow::{Result, bail};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use splice_kinematics::Scene;

use super::SegmentKind;
use super::geometry::{self, View};
use super::style::{self, Area, LegendEntry, Swatch};

/// An end-effector path and the kind of each of its points (the segment from point k to k+1
/// has point k's kind).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EePath {
    /// What it is (e.g. "hybrid", "GP only").
    pub(crate) label: String,
    /// Its points (m, robot base frame; z = 0 for a 2-D path).
    pub(crate) points: Vec<[f64; 3]>,
    /// Per point, its kind.
    pub(crate) kinds: Vec<SegmentKind>,
}

/// What `scene.svg` shows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ScenePlot {
    /// What the picture is of.
    pub(crate) subtitle: String,
    /// Objects, obstacles, table.
    pub(crate) scene: Scene,
    /// The paths, drawn in order (later ones on top).
    pub(crate) paths: Vec<EePath>,
    /// Unit of the coordinates (`m`; empty when unknown).
    pub(crate) unit: String,
    /// The views, side by side.
    pub(crate) views: Vec<View>,
    /// Whether to mark a robot's base at the origin.
    pub(crate) robot_base: bool,
}

/// An obstacle's name and its outline in each view of a [`ScenePlot`] (in its `views`' order).
type Outlines = Vec<(String, Vec<Vec<[f64; 2]>>)>;

/// Width and height of one view (pixels).
const PANEL: (u32, u32) = (640, 600);

/// Colour of the objects' markers.
const OBJECT: RGBColor = RGBColor(0, 0, 0);

impl ScenePlot {
    /// The figure as SVG text.
    ///
    /// # Errors
    /// No view; a path whose kinds are not one per point (named); an obstacle with a bad
    /// rotation (named); a drawing failure.
    pub(crate) fn render(&self) -> Result<String> {
        if self.views.is_empty() {
            bail!("scene.svg: no view to draw");
        }
        for p in &self.paths {
            if p.kinds.len() != p.points.len() {
                bail!(
                    "scene.svg: path {} has {} kinds for {} points",
                    p.label,
                    p.kinds.len(),
                    p.points.len()
                );
            }
        }
        let outlines = self.outlines()?;
        let size = (
            PANEL.0 * self.views.len() as u32 + 20,
            PANEL.1 + style::HEADER_HEIGHT,
        );
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE)?;
            let body = style::header(
                &root,
                "Scene and end-effector paths",
                &self.subtitle,
                &self.legend(),
            )?;
            let body = body.margin(0, 0, 10, 24);
            let panels = body.split_evenly((1, self.views.len()));
            for (area, &view) in panels.iter().zip(&self.views) {
                self.view(area, view, &outlines)?;
            }
            root.present()?;
        }
        Ok(svg)
    }

    /// Every obstacle's name and its outline in each view (in `self.views`' order).
    fn outlines(&self) -> Result<Outlines> {
        self.scene
            .obstacles
            .iter()
            .map(|o| {
                let pose = geometry::obstacle_pose(o)
                    .map_err(|e| anyhow::anyhow!("scene.svg: obstacle {}: {e}", o.name))?;
                let per_view = self
                    .views
                    .iter()
                    .map(|&v| geometry::outline(&o.shape, &pose, v))
                    .collect();
                Ok((o.name.clone(), per_view))
            })
            .collect()
    }

    fn legend(&self) -> Vec<LegendEntry> {
        let mut legend = Vec::new();
        if !self.scene.obstacles.is_empty() {
            legend.push(LegendEntry::new(
                Swatch::Fill(style::OBSTACLE, 0.4),
                "obstacle",
            ));
        }
        if !self.scene.objects.is_empty() {
            legend.push(LegendEntry::new(Swatch::Dot(OBJECT), "object"));
        }
        if let (Some(h), true) = (self.scene.table_height, self.views.contains(&View::Side)) {
            legend.push(LegendEntry::new(
                Swatch::Line(style::TABLE),
                format!("table top (z = {h:.2})"),
            ));
        }
        for p in &self.paths {
            let mut kinds = p.kinds.clone();
            kinds.sort();
            kinds.dedup();
            for k in &kinds {
                let label = if kinds.len() == 1 {
                    p.label.clone()
                } else {
                    format!("{}: {}", p.label, k.label())
                };
                legend.push(LegendEntry::new(Swatch::Line(k.colour()), label));
            }
        }
        legend
    }

    /// Everything the view must show, projected.
    fn extent(&self, view: View, outlines: &Outlines, index: usize) -> Vec<[f64; 2]> {
        let mut pts: Vec<[f64; 2]> = outlines
            .iter()
            .flat_map(|(_, o)| o[index].clone())
            .collect();
        pts.extend(self.objects().map(|(_, p)| view.project(p)));
        pts.extend(
            self.paths
                .iter()
                .flat_map(|p| p.points.iter().map(|&q| view.project(q))),
        );
        if self.robot_base {
            pts.push([0.0, 0.0]);
        }
        if let (Some(h), View::Side) = (self.scene.table_height, view) {
            pts.push([pts.first().map_or(0.0, |p| p[0]), h]);
        }
        pts
    }

    /// The objects with a 2-D or 3-D position, as 3-D points.
    fn objects(&self) -> impl Iterator<Item = (&str, [f64; 3])> {
        self.scene
            .objects
            .iter()
            .filter_map(|o| match o.position[..] {
                [x, y] => Some((o.name.as_str(), [x, y, 0.0])),
                [x, y, z] => Some((o.name.as_str(), [x, y, z])),
                _ => None,
            })
    }

    fn view(&self, area: &Area<'_>, view: View, outlines: &Outlines) -> Result<()> {
        let index = self.views.iter().position(|&v| v == view).unwrap_or(0);
        let (h, v) = view.axes();
        let title = match view {
            View::Top => format!("from above ({h}–{v})"),
            View::Side => format!("from the side ({h}–{v}, looking along +y)"),
        };
        let area = area.titled(&title, style::text(style::CAPTION_SIZE))?;
        let build = |x: (f64, f64), y: (f64, f64)| {
            ChartBuilder::on(&area)
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(64)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)
        };
        let pts = self.extent(view, outlines, index);
        let (xr, yr) = equal_scale(
            style::padded_range(pts.iter().map(|p| p[0])),
            style::padded_range(pts.iter().map(|p| p[1])),
            build((0.0, 1.0), (0.0, 1.0))?
                .plotting_area()
                .dim_in_pixel(),
        );
        let mut chart = build(xr, yr)?;
        chart
            .configure_mesh()
            .x_desc(style::with_unit(h, &self.unit))
            .y_desc(style::with_unit(v, &self.unit))
            .label_style(style::text(style::LABEL_SIZE))
            .x_label_formatter(&style::tick)
            .y_label_formatter(&style::tick)
            .axis_desc_style(style::text(style::LABEL_SIZE))
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.08))
            .draw()?;
        if let (Some(top), View::Side) = (self.scene.table_height, view) {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(xr.0, yr.0.min(top)), (xr.1, top)],
                style::TABLE.mix(0.18).filled(),
            )))?;
            chart.draw_series(LineSeries::new(
                [(xr.0, top), (xr.1, top)],
                style::TABLE.stroke_width(2),
            ))?;
        }
        for (_, per_view) in outlines {
            let o = &per_view[index];
            let poly: Vec<(f64, f64)> = o.iter().map(|p| (p[0], p[1])).collect();
            chart.draw_series(std::iter::once(Polygon::new(
                poly.clone(),
                style::OBSTACLE.mix(0.4).filled(),
            )))?;
            let mut closed = poly;
            if let Some(&first) = closed.first() {
                closed.push(first);
            }
            chart.draw_series(std::iter::once(PathElement::new(
                closed,
                style::OBSTACLE.stroke_width(2),
            )))?;
        }
        for p in &self.paths {
            self.path(&mut chart, p, view)?;
        }
        // The names last, so that no path hides them, in the middle of each outline.
        for (name, per_view) in outlines {
            if let Some((lo, hi)) = geometry::extent(&per_view[index]) {
                chart.draw_series(std::iter::once(Text::new(
                    name.clone(),
                    ((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0),
                    style::text(style::LABEL_SIZE)
                        .color(&RGBColor(30, 30, 30))
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                )))?;
            }
        }
        for (name, p) in self.objects() {
            let q = view.project(p);
            chart.draw_series(std::iter::once(
                EmptyElement::at((q[0], q[1]))
                    + Circle::new((0, 0), 5, OBJECT.filled())
                    + Text::new(
                        name.to_owned(),
                        (7, -5),
                        style::text(style::CAPTION_SIZE).pos(Pos::new(HPos::Left, VPos::Bottom)),
                    ),
            ))?;
        }
        if self.robot_base {
            let d = 0.015 * (xr.1 - xr.0);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(-d, -d), (d, d)],
                BLACK.stroke_width(2),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                "robot base".to_owned(),
                (0.0, -1.5 * d),
                style::text(style::LABEL_SIZE).pos(Pos::new(HPos::Center, VPos::Top)),
            )))?;
        }
        Ok(())
    }

    fn path<DB: DrawingBackend>(
        &self,
        chart: &mut ChartContext<
            '_,
            DB,
            Cartesian2d<
                plotters::coord::types::RangedCoordf64,
                plotters::coord::types::RangedCoordf64,
            >,
        >,
        p: &EePath,
        view: View,
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        // Points that are not finite are left out (with their kinds).
        let (pts, kinds): (Vec<(f64, f64)>, Vec<SegmentKind>) = p
            .points
            .iter()
            .zip(&p.kinds)
            .map(|(&q, &k)| {
                let v = view.project(q);
                ((v[0], v[1]), k)
            })
            .filter(|((x, y), _)| x.is_finite() && y.is_finite())
            .unzip();
        let mut start = 0;
        while start < pts.len() {
            let kind = kinds[start];
            let mut end = start + 1;
            while end < pts.len() && kinds[end] == kind {
                end += 1;
            }
            // The run reaches on to the next run's first point, so the path has no gap.
            let stop = (end + 1).min(pts.len());
            chart
                .draw_series(LineSeries::new(
                    pts[start..stop].iter().copied(),
                    // The GP-only path thinner beside others, so a spliced path over it stays
                    // readable.
                    kind.colour().stroke_width(
                        if kind == SegmentKind::Gp && self.paths.len() > 1 {
                            2
                        } else {
                            3
                        },
                    ),
                ))
                .map_err(|e| anyhow::anyhow!("scene.svg: drawing path {}: {e}", p.label))?;
            start = end;
        }
        if let (Some(&first), Some(&last)) = (pts.first(), pts.last()) {
            let colour = |k: Option<&SegmentKind>| k.map_or(style::MEAN, |k| k.colour());
            let (c0, c1) = (colour(kinds.first()), colour(kinds.last()));
            chart
                .draw_series([
                    Circle::new(first, 6, c0.stroke_width(2)),
                    Circle::new(last, 6, c1.filled()),
                ])
                .map_err(|e| anyhow::anyhow!("scene.svg: drawing path {}: {e}", p.label))?;
        }
        Ok(())
    }
}

/// Widens the narrower of the two ranges about its centre so that one unit has the same
/// length in pixels on both axes of a plot `pixels` wide and high.
pub(crate) fn equal_scale(
    x: (f64, f64),
    y: (f64, f64),
    (w, h): (u32, u32),
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let per_px = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let around = |(a, b): (f64, f64), px: f64| {
        let c = (a + b) / 2.0;
        (c - per_px * px / 2.0, c + per_px * px / 2.0)
    };
    (around(x, w), around(y, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot() -> ScenePlot {
        let scene = Scene::from_json_str(
            r#"{"objects": [{"name": "cup", "position": [0.4, 0.2, 0.0]}],
                "obstacles": [{"name": "crate", "shape": {"box": {"half_extents": [0.1, 0.1, 0.1]}},
                               "position": [0.4, 0.0, 0.1]}],
                "table_height": 0.0}"#,
        )
        .unwrap();
        let points: Vec<[f64; 3]> = (0..10).map(|k| [0.4, 0.2 - 0.05 * k as f64, 0.3]).collect();
        let mut kinds = vec![SegmentKind::Kept; 10];
        kinds[3..7].fill(SegmentKind::Planned);
        ScenePlot {
            subtitle: "test".into(),
            scene,
            paths: vec![
                EePath {
                    label: "GP only".into(),
                    points: points.clone(),
                    kinds: vec![SegmentKind::Gp; 10],
                },
                EePath {
                    label: "hybrid".into(),
                    points,
                    kinds,
                },
            ],
            unit: "m".into(),
            views: vec![View::Top, View::Side],
            robot_base: true,
        }
    }

    fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .filter_map(|n| n.text().map(|t| t.trim().to_owned()))
            .collect()
    }

    #[test]
    fn paths_come_out_per_kind_and_obstacles_per_view() {
        let svg = plot().render().unwrap();
        let t = texts(&svg);
        for want in [
            "GP only",
            "hybrid: kept",
            "hybrid: planned",
            "robot base",
            "x (m)",
            "z (m)",
        ] {
            assert!(t.iter().any(|x| x == want), "{want} in {t:?}");
        }
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert_eq!(
            doc.descendants()
                .filter(|n| n.has_tag_name("polygon"))
                .count(),
            2
        );
        assert_eq!(t.iter().filter(|x| *x == "crate").count(), 2);
        // Per view: one GP line, the hybrid's kept, planned, kept runs.
        let lines = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .count();
        assert!(lines >= 2 * 4, "{lines}");
    }

    #[test]
    fn bad_paths_and_poses_are_named_and_nan_points_left_out() {
        let mut p = plot();
        p.paths[1].kinds.pop();
        let e = p.render().unwrap_err().to_string();
        assert!(e.contains("path hybrid"), "{e}");
        let mut p = plot();
        p.scene.obstacles[0].quaternion_xyzw = Some([0.0, 0.0, 0.0, 2.0]);
        let e = p.render().unwrap_err().to_string();
        assert!(e.contains("obstacle crate"), "{e}");
        let mut p = plot();
        p.paths[0].points[2] = [f64::NAN, 0.0, 0.0];
        let svg = p.render().unwrap();
        assert!(!svg.contains("NaN"));
        let mut p = plot();
        p.views.clear();
        assert!(p.render().is_err());
    }

    #[test]
    fn equal_scale_gives_both_axes_the_same_units_per_pixel() {
        let (x, y) = equal_scale((0.0, 1.0), (0.0, 4.0), (200, 400));
        let (ux, uy) = ((x.1 - x.0) / 200.0, (y.1 - y.0) / 400.0);
        assert!((ux - uy).abs() < 1e-15, "{ux} {uy}");
        // The wider range is kept, the narrower one widened about its centre.
        assert_eq!(y, (0.0, 4.0));
        assert!(
            (x.0 + 0.5).abs() < 1e-12 && (x.1 - 1.5).abs() < 1e-12,
            "{x:?}"
        );
    }
}
