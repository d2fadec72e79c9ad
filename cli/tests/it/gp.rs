//! `splice gp fit` on the shipped example (data/lfd_grasp_empty.csv).

use crate::common::{example, scratch, splice};

#[test]
fn fit_json_has_the_documented_fields() {
    let out = splice()
        .args(["gp", "fit"])
        .arg(example())
        .args(["--x", "t", "--y", "c0", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["kernel"], "se");
    let h = &v["hyperparameters"];
    for k in ["signal_variance", "length_scale", "noise_variance"] {
        assert!(h[k].as_f64().unwrap() > 0.0, "{k}");
    }
    // scikit-learn's optimum on this channel (fixture sklearn_lfd.json, original units)
    assert!(v["log_marginal_likelihood"].as_f64().unwrap() >= 107.31362335829238 - 1e-3);
    let r = &v["report"];
    assert_eq!(r["converged"], true);
    assert_eq!(r["reduced"], true);
    assert_eq!(r["n_points"], 400);
    assert_eq!(r["n_distinct"], 100);
    assert_eq!(r["restarts"], 3);
    assert!(r["iterations"].as_u64().unwrap() > 0 && r["evaluations"].as_u64().unwrap() > 0);
    assert!(r["grad_norm"].as_f64().unwrap() < 1e-2);
    assert_eq!(r["per_restart"].as_array().unwrap().len(), 4);
    assert_eq!(r["solver"], "dense");
}

#[test]
fn matern52_on_time_is_fitted_in_state_space_form() {
    let fit = |kernel: &str| {
        let out = splice()
            .args(["gp", "fit"])
            .arg(example())
            .args(["--x", "t", "--y", "c3", "--json", "--kernel", kernel])
            .output()
            .unwrap();
        assert!(out.status.success());
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let v = fit("matern52");
    assert_eq!(v["report"]["solver"], "state-space");
    assert_eq!(v["report"]["n_distinct"], 100);
    assert!(v["log_marginal_likelihood"].as_f64().unwrap().is_finite());
}

#[test]
fn text_output_names_hyperparameters_and_lml() {
    let out = splice()
        .args(["gp", "fit"])
        .arg(example())
        .args([
            "--x",
            "t",
            "--y",
            "c5",
            "--kernel",
            "matern32",
            "--restarts",
            "1",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    for k in [
        "signal_variance",
        "length_scale",
        "noise_variance",
        "log marginal likelihood",
        "matern32",
        "evaluations",
    ] {
        assert!(s.contains(k), "missing {k} in {s}");
    }
}

#[test]
fn predict_writes_the_grid() {
    let dir = scratch("predict");
    let grid = dir.join("grid.csv");
    std::fs::write(&grid, "t,other\n0.0,1\n0.25,2\n0.5,3\n1.0,4\n").unwrap();
    let pred = dir.join("pred.csv");
    let out = splice()
        .args(["gp", "fit"])
        .arg(example())
        .args(["--x", "t", "--y", "c1", "--predict"])
        .arg(&grid)
        .arg("--out")
        .arg(&pred)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&pred).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "x,mean,sd,noise_sd,total_sd");
    assert_eq!(lines.len(), 5);
    for l in &lines[1..] {
        let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
        assert!(
            (v[4] * v[4] - v[2] * v[2] - v[3] * v[3]).abs() < 1e-9,
            "{l}"
        );
        assert!(v[2] > 0.0 && v[3] > 0.0);
    }
    // no temporary file left behind
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn errors_exit_non_zero_and_write_nothing() {
    let dir = scratch("errors");
    let pred = dir.join("pred.csv");
    let bad_grid = dir.join("bad.csv");
    std::fs::write(&bad_grid, "t\n0.1\nabc\n").unwrap();
    let nan_data = dir.join("nan.csv");
    std::fs::write(&nan_data, "t,y\n0,1\n0.5,NaN\n1,2\n").unwrap();
    let cases: Vec<(Vec<std::ffi::OsString>, &str)> = vec![
        (
            vec![
                example().into(),
                "--x".into(),
                "t".into(),
                "--y".into(),
                "nope".into(),
            ],
            "column 'nope'",
        ),
        (
            vec![
                "/does/not/exist.csv".into(),
                "--x".into(),
                "t".into(),
                "--y".into(),
                "y".into(),
            ],
            "exist.csv",
        ),
        (
            vec![
                nan_data.clone().into(),
                "--x".into(),
                "t".into(),
                "--y".into(),
                "y".into(),
            ],
            "line 3",
        ),
        (
            vec![
                example().into(),
                "--x".into(),
                "t".into(),
                "--y".into(),
                "c0".into(),
                "--predict".into(),
                bad_grid.clone().into(),
                "--out".into(),
                pred.clone().into(),
            ],
            "'abc' is not a number",
        ),
    ];
    for (args, msg) in cases {
        let out = splice().args(["gp", "fit"]).args(&args).output().unwrap();
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
        assert!(!pred.exists());
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// Issue 9, item 3: the plain fit on y values around 1e200 said "optimisation failed after 0
/// iterations (last value -inf)"; it now names the value and what to do. A test input that is
/// too large fails the prediction, and an existing `--out` stays as it was.
#[test]
fn values_too_large_name_the_cause_and_keep_the_output_file() {
    let dir = scratch("huge");
    let data = crate::common::huge_values_csv(&dir);
    let big_grid = dir.join("grid.csv");
    std::fs::write(&big_grid, "t\n0.5\n1e200\n").unwrap();
    let pred = dir.join("pred.csv");
    let before = "x,mean,sd,noise_sd,total_sd\n0.5,1,1,1,1\n";
    std::fs::write(&pred, before).unwrap();
    let cases: Vec<(std::ffi::OsString, &str, [&str; 3])> = vec![
        (
            data.clone().into(),
            "y",
            ["column 'y'", "too large", "rescale y"],
        ),
        (
            example().into(),
            "c0",
            ["predicting column 'c0'", "test inputs", "too large"],
        ),
    ];
    for (file, y, needles) in cases {
        for kernel in ["se", "matern52"] {
            let out = splice()
                .args(["gp", "fit"])
                .arg(&file)
                .args(["--x", "t", "--y", y, "--kernel", kernel])
                .arg("--predict")
                .arg(&big_grid)
                .arg("--out")
                .arg(&pred)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!out.status.success(), "{y} {kernel}: exit 0; {err}");
            for needle in needles {
                assert!(err.contains(needle), "{y} {kernel}: no '{needle}' in {err}");
            }
            assert!(out.stdout.is_empty(), "{y} {kernel}");
            assert_eq!(std::fs::read_to_string(&pred).unwrap(), before);
        }
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
    std::fs::remove_dir_all(dir).unwrap();
}

/// Issue 9, item 4: `--restarts 1000000000000` used to allocate every start and run out of
/// memory; it is rejected at once with the documented maximum.
#[test]
fn restarts_above_the_maximum_are_rejected() {
    for extra in [&[][..], &["--hetero"][..]] {
        let out = splice()
            .args(["gp", "fit"])
            .arg(example())
            .args(["--x", "t", "--y", "c0", "--restarts", "1000000000000"])
            .args(extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{extra:?}: exit 0");
        assert!(
            err.contains("1000000000000 random restarts requested, at most 10000"),
            "{extra:?}: {err}"
        );
        assert!(out.stdout.is_empty(), "{extra:?}");
    }
}
