//! Figure: two LASA *Angle* demonstrations on the normalised time axis, resampled to 100 steps,
//! without and with DTW alignment (demo 1 warped onto demo 0).
//!
//! ```sh
//! cargo run -p splice-lfd --example lasa_dtw -- lfd/docs/lasa_dtw.svg
//! ```
//! Writes a self-contained SVG (no plotting dependency): y(s) of both demonstrations, left
//! unaligned, right aligned, and prints the warp and the mean distance between the two paths.

use std::fmt::Write as _;
use std::path::PathBuf;

use splice_lfd::demo::{Alignment, DtwParams, Prepared, prepare, read_set};

const W: f64 = 360.0;
const H: f64 = 240.0;
const PAD: f64 = 36.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("lasa_dtw.svg"), PathBuf::from);
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let demos = read_set(&[data.join("lasa_angle_0.csv"), data.join("lasa_angle_1.csv")])?;
    let plain = prepare(&demos, 100, &Alignment::None)?;
    let dtw = prepare(&demos, 100, &Alignment::Dtw(DtwParams::default()))?;

    let (lo, hi) = demos
        .iter()
        .flat_map(|d| d.channel(1).iter().copied())
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let mut svg = String::new();
    writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="11">"#,
        2.0 * W,
        H
    )?;
    panel(&mut svg, 0.0, "unaligned (time normalised)", &plain, lo, hi)?;
    let title = format!(
        "DTW onto demo 0 (mean shift {:.3})",
        dtw.warps[1].mean_shift
    );
    panel(&mut svg, W, &title, &dtw, lo, hi)?;
    svg.push_str("</svg>\n");
    std::fs::write(&out, svg)?;
    println!(
        "mean distance between the two paths: {:.2} mm unaligned, {:.2} mm after DTW; warp of demo 1: mean {:.4}, max {:.4} (normalised time); wrote {}",
        mean_distance(&plain),
        mean_distance(&dtw),
        dtw.warps[1].mean_shift,
        dtw.warps[1].max_shift,
        out.display()
    );
    Ok(())
}

fn mean_distance(p: &Prepared) -> f64 {
    let (a, b) = (&p.demos[0].channels, &p.demos[1].channels);
    let n = a[0].len();
    (0..n)
        .map(|k| (a[0][k] - b[0][k]).hypot(a[1][k] - b[1][k]))
        .sum::<f64>()
        / n as f64
}

fn panel(
    svg: &mut String,
    x0: f64,
    title: &str,
    p: &Prepared,
    lo: f64,
    hi: f64,
) -> std::fmt::Result {
    let sx = |s: f64| x0 + PAD + s * (W - 1.5 * PAD);
    let sy = |v: f64| H - PAD - (v - lo) / (hi - lo) * (H - 2.0 * PAD);
    writeln!(svg, r#"<text x="{}" y="16">{title}</text>"#, x0 + PAD)?;
    writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#999"/>"##,
        sx(0.0),
        sy(hi),
        sx(1.0) - sx(0.0),
        sy(lo) - sy(hi)
    )?;
    writeln!(
        svg,
        r#"<text x="{}" y="{}">s</text>"#,
        sx(1.0) - 6.0,
        H - PAD + 14.0
    )?;
    writeln!(
        svg,
        r#"<text x="{}" y="{}">y (mm)</text>"#,
        x0 + 2.0,
        sy(hi) - 4.0
    )?;
    for (d, colour) in p.demos.iter().zip(["#1f77b4", "#d62728"]) {
        let points: Vec<String> =
            d.s.iter()
                .zip(&d.channels[1])
                .map(|(s, v)| format!("{:.1},{:.1}", sx(*s), sy(*v)))
                .collect();
        writeln!(
            svg,
            r#"<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{}"/>"#,
            points.join(" ")
        )?;
    }
    writeln!(
        svg,
        r##"<text x="{}" y="{}" fill="#1f77b4">demo 0</text><text x="{}" y="{}" fill="#d62728">demo 1</text>"##,
        sx(0.75),
        sy(lo) - 20.0,
        sx(0.75),
        sy(lo) - 8.0
    )
}
