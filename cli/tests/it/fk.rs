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
    const HINT: &str = "--allow-out-of-limits";
    for (args, msg) in cases {
        let (ok, out, err) = splice(args);
        assert!(!ok, "{args:?} should fail");
        assert!(out.is_empty());
        assert!(err.contains(msg), "{args:?}: stderr `{err}` lacks `{msg}`");
        // The flag is suggested only where it helps: a value outside its limits.
        assert_eq!(
            err.contains(HINT),
            msg.contains("outside its limits"),
            "{args:?}: hint in `{err}`"
        );
    }
    for q in ["0,inf,0,0,0", "0,-inf,0,0,0", "0,0,0,0,0,0"] {
        let (ok, _, err) = splice(&["fk", "--robot", "katana", "--q", q]);
        assert!(!ok, "{q}");
        assert!(
            !err.contains(HINT),
            "{q}: no hint for what the flag cannot fix: `{err}`"
        );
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

/// A base, one revolute joint to a palm, two prismatic fingers (one with `<mimic>`) and a
/// fixed tool frame: a tree with three leaves.
const HAND: &str = r#"<robot name="hand">
  <link name="base"/>
  <link name="palm"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
  <link name="left"/><link name="right"/><link name="tcp"/>
  <joint name="wrist" type="revolute"><parent link="base"/><child link="palm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
  <joint name="left_joint" type="prismatic"><parent link="palm"/><child link="left"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04"/></joint>
  <joint name="right_joint" type="prismatic"><parent link="palm"/><child link="right"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.04"/><mimic joint="left_joint"/></joint>
  <joint name="tcp_joint" type="fixed"><parent link="palm"/><child link="tcp"/>
    <origin xyz="0.1 0 0"/></joint>
</robot>"#;

#[test]
fn a_branching_urdf_loads_with_tip_and_base() {
    let dir = std::env::temp_dir().join(format!("splice-fk-hand-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hand.urdf");
    std::fs::write(&path, HAND).unwrap();
    let p = path.to_str().unwrap();
    // Without a tip the tree is ambiguous, and the message says what to do.
    let (ok, _, err) = splice(&["fk", "--urdf", p, "--q", "0"]);
    assert!(!ok);
    assert!(
        err.contains("--tip LINK") && err.contains("\"tcp\""),
        "{err}"
    );
    // With --tip the chain ends at the tool frame: 0.1 along the palm's x, turned by q.
    let (ok, out, err) = splice(&["fk", "--urdf", p, "--tip", "tcp", "--q", "0.5", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let pos: Vec<f64> = serde_json::from_value(v["position"].clone()).unwrap();
    let want = [0.1 * 0.5f64.cos(), 0.1 * 0.5f64.sin(), 0.5];
    assert!(
        pos.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
        "{pos:?}"
    );
    // The fingers hang off the chain: held at 0 and reported, and the mimic is reported.
    assert!(
        err.contains("`left_joint` is off the chain and is held at 0"),
        "{err}"
    );
    assert!(
        err.contains("<mimic joint=\"left_joint\"> is ignored"),
        "{err}"
    );
    // --hold sets the value of an off-chain joint; no warning for it then.
    let (ok, _, err) = splice(&[
        "fk",
        "--urdf",
        p,
        "--tip",
        "tcp",
        "--hold",
        "left_joint=0.02",
        "--q",
        "0",
    ]);
    assert!(ok, "{err}");
    assert!(!err.contains("`left_joint` is off the chain"), "{err}");
    let (ok, _, err) = splice(&[
        "fk",
        "--urdf",
        p,
        "--tip",
        "tcp",
        "--hold",
        "left_joint",
        "--q",
        "0",
    ]);
    assert!(!ok && err.contains("expected NAME=VALUE"), "{err}");
    // --base starts the chain lower: palm -> left finger, one prismatic joint.
    let (ok, out, err) = splice(&[
        "fk", "--urdf", p, "--base", "palm", "--tip", "left", "--q", "0.03", "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let pos: Vec<f64> = serde_json::from_value(v["position"].clone()).unwrap();
    assert!((pos[1] - 0.03).abs() < 1e-12, "{pos:?}");
    let (ok, _, err) = splice(&["fk", "--urdf", p, "--tip", "nope", "--q", "0"]);
    assert!(!ok && err.contains("no link `nope`"), "{err}");
    // --tip needs --urdf.
    let (ok, _, err) = splice(&["fk", "--robot", "panda", "--tip", "x", "--q", "0"]);
    assert!(!ok && err.contains("--urdf"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
