//! `splice fk` end to end.

use std::process::Command;

fn splice(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_splice"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn urdf(name: &str) -> String {
    format!(
        "{}/../kinematics/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn katana_json_matches_the_closed_form() {
    let (ok, out, err) = splice(&[
        "fk",
        "--robot",
        "katana",
        "--q",
        "0,0,0,0,0",
        "--json",
        "--frames",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p: Vec<f64> = serde_json::from_value(v["position"].clone()).unwrap();
    assert!((p[0] - (0.19 + 0.139 + 0.3028)).abs() < 1e-12);
    assert!((p[2] - 0.2015).abs() < 1e-12);
    let quat: Vec<f64> = serde_json::from_value(v["quaternion_wxyz"].clone()).unwrap();
    assert!((quat[0].abs() - 1.0).abs() < 1e-12);
    assert_eq!(v["rpy"].as_array().unwrap().len(), 3);
    let frames = v["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 6);
    assert_eq!(frames[5]["name"], "katana_gripper_tool_frame");
}

#[test]
fn urdf_and_builtin_agree_and_human_output_is_a_table() {
    let q = "0.1,-0.5,0.3,-2.0,0.2,1.6,0.7";
    let (ok1, a, _) = splice(&["fk", "--robot", "panda", "--q", q, "--json"]);
    let (ok2, b, e) = splice(&["fk", "--urdf", &urdf("panda"), "--q", q, "--json"]);
    assert!(ok1 && ok2, "{e}");
    let pa: Vec<f64> = serde_json::from_value(
        serde_json::from_str::<serde_json::Value>(&a).unwrap()["position"].clone(),
    )
    .unwrap();
    let pb: Vec<f64> = serde_json::from_value(
        serde_json::from_str::<serde_json::Value>(&b).unwrap()["position"].clone(),
    )
    .unwrap();
    for (x, y) in pa.iter().zip(&pb) {
        assert!((x - y).abs() < 1e-12);
    }
    let (ok, human, _) = splice(&["fk", "--robot", "panda", "--q", q, "--frames"]);
    assert!(ok);
    assert!(human.contains("position (m)") && human.contains("panda_link8"));
}

#[test]
fn bad_input_fails_with_a_message() {
    let cases: [(&[&str], &str); 7] = [
        (&["fk", "--robot", "ur5", "--q", "0"], "unknown robot `ur5`"),
        (
            &["fk", "--robot", "katana", "--q", "0,0,0"],
            "expected 5 joint values, got 3",
        ),
        (
            &["fk", "--robot", "katana", "--q", "0,NaN,0,0,0"],
            "joint value 1 is not finite",
        ),
        (
            &["fk", "--robot", "katana", "--q", "0,x,0,0,0"],
            "value 1 (`x`) is not a number",
        ),
        (
            &["fk", "--robot", "katana", "--q", "5,0,0,0,0"],
            "joint 0 value 5 is outside its limits",
        ),
        (
            &["fk", "--urdf", "/nonexistent.urdf", "--q", "0"],
            "cannot read",
        ),
        (&["fk", "--q", "0"], "required"),
    ];
    for (args, msg) in cases {
        let (ok, out, err) = splice(args);
        assert!(!ok, "{args:?} should fail");
        assert!(out.is_empty());
        assert!(err.contains(msg), "{args:?}: stderr `{err}` lacks `{msg}`");
    }
    // The flag lets FK evaluate out-of-limit values.
    let (ok, _, err) = splice(&[
        "fk",
        "--robot",
        "katana",
        "--q",
        "5,0,0,0,0",
        "--allow-out-of-limits",
    ]);
    assert!(ok, "{err}");
    let (ok, _, err) = splice(&["fk", "--robot", "katana", "--q", "-0.5,0.1,-0.2,0,0"]);
    assert!(ok, "negative values parse: {err}");
}

#[test]
fn malformed_urdf_is_named() {
    let dir = std::env::temp_dir().join(format!("splice-fk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.urdf");
    std::fs::write(
        &path,
        r#"<robot name="b"><link name="a"/><link name="c"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="c"/><origin xyz="1 2"/>
        <limit lower="-1" upper="1"/></joint></robot>"#,
    )
    .unwrap();
    let (ok, _, err) = splice(&["fk", "--urdf", path.to_str().unwrap(), "--q", "0"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(!ok);
    assert!(err.contains("joint[j]/origin"), "{err}");
}
