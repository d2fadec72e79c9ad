//! `splice gp fit … --hetero` on the shipped example.

use crate::common::{example, scratch, splice};

#[test]
fn hetero_json_adds_noise_gp_and_em() {
    let out = splice()
        .args(["gp", "fit"])
        .arg(example())
        .args(["--x", "t", "--y", "c5", "--hetero", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["model"], "heteroscedastic");
    for k in ["signal_variance", "length_scale"] {
        assert!(v["hyperparameters"][k].as_f64().unwrap() > 0.0, "{k}");
    }
    for k in ["signal_variance", "length_scale", "prior_mean"] {
        assert!(v["noise_gp"][k].as_f64().unwrap().is_finite(), "{k}");
    }
    // the replicate estimator's z-noise is known (ψ'(ν/2)), not a fitted hyperparameter
    assert!(v["noise_gp"]["noise_variance"].is_null());
    let em = &v["em"];
    let n = em["iterations"].as_u64().unwrap() as usize;
    assert!(n >= 1);
    // four demonstrations at every step: the automatic E-step is the replicate estimator
    assert_eq!(em["estimator"], "replicates");
    assert_eq!(
        em["log_marginal_likelihood_history"]
            .as_array()
            .unwrap()
            .len(),
        n
    );
    // the heteroscedastic model explains the data far better than one noise level
    let lml = v["log_marginal_likelihood"].as_f64().unwrap();
    assert!(
        lml > em["homoscedastic_log_marginal_likelihood"]
            .as_f64()
            .unwrap()
            + 10.0
    );
    assert_eq!(v["report"]["n_distinct"], 100);
}

#[test]
fn hetero_predictions_have_input_dependent_noise() {
    let dir = scratch("hetero-predict");
    let grid = dir.join("grid.csv");
    // step 30 of 100 is inside the grasp window, step 0 and 70 outside
    std::fs::write(&grid, "t\n0.0\n0.303030303030303\n0.707070707070707\n").unwrap();
    let pred = dir.join("pred.csv");
    let out = splice()
        .args(["gp", "fit"])
        .arg(example())
        .args([
            "--x",
            "t",
            "--y",
            "c6",
            "--hetero",
            "--estimator",
            "closed-form",
        ])
        .arg("--predict")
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
    let text = String::from_utf8(out.stdout).unwrap();
    for k in [
        "noise GP",
        "EM (closed-form",
        "log marginal likelihood",
        "LML per iteration",
    ] {
        assert!(text.contains(k), "missing {k} in {text}");
    }
    let csv = std::fs::read_to_string(&pred).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    assert_eq!(csv.lines().next().unwrap(), "x,mean,sd,noise_sd,total_sd");
    assert_eq!(rows.len(), 3);
    for r in &rows {
        assert!(
            (r[4] * r[4] - r[2] * r[2] - r[3] * r[3]).abs() < 1e-12,
            "{r:?}"
        );
    }
    assert!(
        rows[0][3] > 3.0 * rows[1][3] && rows[2][3] > 3.0 * rows[1][3],
        "{rows:?}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn kerstings_uncorrected_estimator_is_available() {
    let fit = |extra: &[&str]| {
        let out = splice()
            .args(["gp", "fit"])
            .arg(example())
            .args(["--x", "t", "--y", "c8", "--hetero", "--json"])
            .args(["--estimator", "closed-form", "--max-iter", "3"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success());
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let (corrected, published) = (fit(&[]), fit(&["--no-bias-correction"]));
    assert_eq!(published["em"]["estimator"], "closed-form");
    assert_ne!(
        corrected["log_marginal_likelihood"],
        published["log_marginal_likelihood"]
    );
}

#[test]
fn hetero_only_options_need_hetero_and_bad_data_fails() {
    let out = splice()
        .args(["gp", "fit"])
        .arg(example())
        .args(["--x", "t", "--y", "c5", "--estimator", "replicates"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let dir = scratch("hetero-bad");
    let data = dir.join("two.csv");
    std::fs::write(&data, "t,y\n0,1\n0,2\n1,3\n1,5\n").unwrap();
    let out = splice()
        .args(["gp", "fit"])
        .arg(&data)
        .args(["--x", "t", "--y", "y", "--hetero"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("too few distinct inputs"), "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

/// Issue 9, item 3: `--hetero` on y values around 1e200 used to exit 0, print an infinite
/// signal variance and "converged", and overwrite `--out` with NaN rows. It must fail, say why
/// and what to do, and leave an existing output file as it was.
#[test]
fn hetero_on_values_too_large_fails_and_keeps_the_output_file() {
    let dir = scratch("hetero-huge");
    let data = crate::common::huge_values_csv(&dir);
    let grid = dir.join("grid.csv");
    std::fs::write(&grid, "t\n0.25\n0.5\n").unwrap();
    let pred = dir.join("pred.csv");
    let before = "x,mean,sd,noise_sd,total_sd\n0.5,1,1,1,1\n";
    std::fs::write(&pred, before).unwrap();
    for estimator in ["auto", "closed-form", "monte-carlo"] {
        let out = splice()
            .args(["gp", "fit"])
            .arg(&data)
            .args(["--x", "t", "--y", "y", "--hetero", "--estimator", estimator])
            .arg("--predict")
            .arg(&grid)
            .arg("--out")
            .arg(&pred)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{estimator}: exit 0; {err}");
        for needle in ["column 'y'", "too large", "rescale y"] {
            assert!(err.contains(needle), "{estimator}: no '{needle}' in {err}");
        }
        assert!(out.stdout.is_empty(), "{estimator}");
        assert_eq!(
            std::fs::read_to_string(&pred).unwrap(),
            before,
            "{estimator}"
        );
    }
    // the output file and the inputs only: no temporary file left behind
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 3);
    std::fs::remove_dir_all(dir).unwrap();
}
