//! `splice gp fit` on bad input.

use super::{absent, dir, existing_output, fails, file, refused, s, says, survives};

const GOOD: &str = "t,y\n0,0.1\n0.25,0.9\n0.5,0.2\n0.75,-0.6\n1,0.05\n";

#[test]
fn a_missing_csv_is_named() {
    let d = dir("gp-missing");
    let grid = file(&d, "grid.csv", "t\n0.5\n");
    let out = existing_output(&d, "pred.csv");
    let line = fails(&[
        "gp",
        "fit",
        "no/such/data.csv",
        "--x",
        "t",
        "--y",
        "y",
        "--predict",
        s(&grid),
        "--out",
        s(&out),
    ]);
    says(&line, &["no/such/data.csv", "No such file"]);
    survives(&out);
}

#[test]
fn a_malformed_csv_gives_the_line_and_column() {
    let d = dir("gp-malformed");
    let data = file(&d, "data.csv", "t,y\n0,0.1\n0.5,zero\n1,0.3\n");
    let grid = file(&d, "grid.csv", "t\n0.5\n");
    let out = d.join("pred.csv");
    let line = fails(&[
        "gp",
        "fit",
        s(&data),
        "--x",
        "t",
        "--y",
        "y",
        "--predict",
        s(&grid),
        "--out",
        s(&out),
    ]);
    says(
        &line,
        &["data.csv line 3, column 'y': 'zero' is not a number"],
    );
    absent(&out);
    let ragged = file(&d, "ragged.csv", "t,y\n0,0.1\n0.5\n");
    says(
        &fails(&["gp", "fit", s(&ragged), "--x", "t", "--y", "y"]),
        &["ragged.csv", "line 3"],
    );
    let inf = file(&d, "inf.csv", "t,y\n0,0.1\n0.5,inf\n");
    says(
        &fails(&["gp", "fit", s(&inf), "--x", "t", "--y", "y"]),
        &["inf.csv line 3, column 'y': value inf is not finite"],
    );
    let empty = file(&d, "empty.csv", "t,y\n");
    says(
        &fails(&["gp", "fit", s(&empty), "--x", "t", "--y", "y"]),
        &["empty.csv has no data rows"],
    );
}

#[test]
fn an_unknown_column_lists_the_columns() {
    let d = dir("gp-column");
    let data = file(&d, "data.csv", GOOD);
    says(
        &fails(&["gp", "fit", s(&data), "--x", "time", "--y", "y"]),
        &["column 'time' not in", "data.csv", "columns: t, y"],
    );
}

#[test]
fn a_bad_prediction_grid_fails_before_fitting_and_keeps_the_output() {
    let d = dir("gp-grid");
    let data = file(&d, "data.csv", GOOD);
    let grid = file(&d, "grid.csv", "t\n0.5\nNaN\n");
    let out = existing_output(&d, "pred.csv");
    let line = fails(&[
        "gp",
        "fit",
        s(&data),
        "--x",
        "t",
        "--y",
        "y",
        "--predict",
        s(&grid),
        "--out",
        s(&out),
    ]);
    says(&line, &["grid.csv line 3, column 't'", "not finite"]);
    survives(&out);
}

#[test]
fn out_of_range_arguments_are_refused() {
    let d = dir("gp-range");
    let data = file(&d, "data.csv", GOOD);
    says(
        &fails(&[
            "gp",
            "fit",
            s(&data),
            "--x",
            "t",
            "--y",
            "y",
            "--restarts",
            "10001",
        ]),
        &["restarts", "10000"],
    );
    says(
        &refused(&[
            "gp",
            "fit",
            s(&data),
            "--x",
            "t",
            "--y",
            "y",
            "--kernel",
            "rbf",
        ]),
        &[
            "invalid value 'rbf' for '--kernel <KERNEL>'",
            "possible values: se, matern32, matern52",
        ],
    );
    says(
        &refused(&[
            "gp",
            "fit",
            s(&data),
            "--x",
            "t",
            "--y",
            "y",
            "--max-iter",
            "3",
        ]),
        &["--hetero"],
    );
}

#[test]
fn too_many_distinct_inputs_for_a_dense_fit_are_refused_and_the_output_kept() {
    let d = dir("gp-large");
    let mut text = String::from("t,y\n");
    for i in 0..=10_000 {
        let t = f64::from(i) / 10_000.0;
        text.push_str(&format!("{t},{}\n", (6.0 * t).sin()));
    }
    let data = file(&d, "large.csv", &text);
    let grid = file(&d, "grid.csv", "t\n0.5\n");
    let out = existing_output(&d, "pred.csv");
    let line = fails(&[
        "gp",
        "fit",
        s(&data),
        "--x",
        "t",
        "--y",
        "y",
        "--predict",
        s(&grid),
        "--out",
        s(&out),
    ]);
    says(
        &line,
        &[
            "large.csv",
            "10001 distinct inputs are too many for the dense GP solver (at most 10000",
        ],
    );
    survives(&out);
}

#[test]
fn an_empty_file_asks_for_the_header() {
    let d = dir("gp-empty-file");
    let empty = file(&d, "nothing.csv", "");
    says(
        &fails(&["gp", "fit", s(&empty), "--x", "t", "--y", "y"]),
        &["nothing.csv is empty: expected a header row naming the columns t, y"],
    );
}
