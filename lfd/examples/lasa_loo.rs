//! LASA leave-one-out against the peers (issue 10, deliver 7; protocol of `shared/peers/lfd/`).
//!
//! ```sh
//! /work/shared/peers/lfd/run_lasa.sh /tmp/peers.csv      # the peers, same sitting
//! cargo run --release -p splice-lfd --example lasa_loo -- /work/shared/fixtures/lasa [/tmp/peers.csv]
//! ```
//! For every shape file in the directory and every held-out demonstration: learn from the other
//! 6 (T = 100), reproduce from the held-out start to the goal (0, 0), compare on the 100 steps.
//! Prints the peers' table (start error, end error, RMSE median and 90th percentile, DTW median,
//! time median) per shape and pooled, for our configurations (with and without the start
//! coupling, a few shrinkages, the fast Matérn-5/2 homoscedastic configuration the test uses)
//! and, given the peers' CSV, for the peers.

use std::collections::BTreeMap;
use std::path::PathBuf;

use splice_lfd::coupling::{Context, CouplingConfig, Shrinkage};
use splice_lfd::lasa::{Held, leave_one_out, median, p90, read_shape};
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{KernelChoice, LearnConfig, Regression};

/// Per method, per shape: (start, end, rmse, dtw, time s) per reproduction.
type Table = BTreeMap<String, BTreeMap<String, Vec<[f64; 5]>>>;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args_os().skip(1);
    let dir = args
        .next()
        .map_or_else(|| PathBuf::from("../shared/fixtures/lasa"), PathBuf::from);
    let peers = args.next().map(PathBuf::from);
    let mut shapes: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    shapes.sort();

    let with = |shrinkage: Shrinkage, context: Context| LearnConfig {
        coupling: CouplingConfig {
            enabled: true,
            shrinkage,
            context,
            ..CouplingConfig::default()
        },
        ..LearnConfig::default()
    };
    let fast = LearnConfig {
        regression: Regression::Homoscedastic,
        kernel: KernelChoice::Matern52,
        ..LearnConfig::default()
    };
    let mut variants: Vec<(String, LearnConfig, Space)> = vec![
        (
            "ours default (task)".into(),
            LearnConfig::default(),
            Space::Task,
        ),
        (
            "ours default (both)".into(),
            LearnConfig::default(),
            Space::Both,
        ),
        (
            "ours default, GP-mean intercept (task)".into(),
            LearnConfig {
                coupling: CouplingConfig {
                    intercept: false,
                    ..CouplingConfig::default()
                },
                ..LearnConfig::default()
            },
            Space::Task,
        ),
        (
            "ours uncoupled (task)".into(),
            LearnConfig {
                coupling: CouplingConfig::off(),
                ..LearnConfig::default()
            },
            Space::Task,
        ),
    ];
    for context in [Context::Own, Context::OwnAndJoint, Context::All] {
        for shrinkage in [
            Shrinkage::Auto,
            Shrinkage::Evidence,
            Shrinkage::Fixed(0.0),
            Shrinkage::Fixed(0.1),
            Shrinkage::Fixed(0.25),
            Shrinkage::Fixed(0.5),
        ] {
            variants.push((
                format!("ours {} {shrinkage:?} (task)", context.name()),
                with(shrinkage, context),
                Space::Task,
            ));
        }
    }
    variants.push(("ours fast M52 homo (task)".into(), fast, Space::Task));
    let mut table = Table::new();
    for (name, config, space) in &variants {
        for path in &shapes {
            let shape = path
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            let demos = read_shape(path)?;
            let held: Vec<Held> = leave_one_out(&demos, config, *space)?;
            table.entry(name.clone()).or_default().insert(
                shape,
                held.iter()
                    .map(|h| {
                        [
                            h.start_error,
                            h.end_error,
                            h.rmse,
                            h.dtw,
                            h.time.as_secs_f64(),
                        ]
                    })
                    .collect(),
            );
        }
    }
    if let Some(peers) = peers {
        let text = std::fs::read_to_string(&peers)?;
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let header = reader.headers()?.clone();
        let col = |name: &str| header.iter().position(|h| h == name).ok_or(name.to_owned());
        let (shape, method) = (col("shape")?, col("method")?);
        let metrics = [
            col("start_err")?,
            col("end_err")?,
            col("rmse")?,
            col("dtw")?,
            col("time_s")?,
        ];
        for record in reader.records() {
            let r = record?;
            let values = metrics.map(|i| r[i].parse::<f64>().unwrap_or(f64::NAN));
            table
                .entry(format!("peer {}", &r[method]))
                .or_default()
                .entry(r[shape].to_owned())
                .or_default()
                .push(values);
        }
    }
    let shape_names: Vec<String> = table
        .values()
        .flat_map(|m| m.keys().cloned())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    for shape in shape_names.iter().map(Some).chain([None]) {
        println!(
            "\n### {} (leave-one-out, T = 100)\n",
            shape.map_or("pooled over the shapes", |s| s.as_str())
        );
        println!(
            "| method | n | start med (mm) | end med (mm) | RMSE med (mm) | RMSE p90 (mm) | DTW med (mm) | time med (s) |"
        );
        println!("|---|---|---|---|---|---|---|---|");
        for (method, by_shape) in &table {
            let rows: Vec<[f64; 5]> = by_shape
                .iter()
                .filter(|(s, _)| shape.is_none_or(|want| *s == want))
                .flat_map(|(_, r)| r.iter().copied())
                .collect();
            if rows.is_empty() {
                continue;
            }
            let column = |i: usize| rows.iter().map(|r| r[i]).collect::<Vec<_>>();
            println!(
                "| {method} | {} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} | {:.4} |",
                rows.len(),
                median(&column(0)),
                median(&column(1)),
                median(&column(2)),
                p90(&column(2)),
                median(&column(3)),
                median(&column(4)),
            );
        }
    }
    Ok(())
}
