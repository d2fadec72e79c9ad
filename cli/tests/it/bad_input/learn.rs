//! `splice learn` on bad input: the demonstration files, the robot, the step count; the skill
//! file is never written on failure.

use super::{absent, demos, dir, existing_output, fails, file, refused, s, says, survives};

/// A five-joint demonstration CSV whose third line is `line3`.
fn demo_with(d: &std::path::Path, name: &str, line3: &str) -> std::path::PathBuf {
    file(
        d,
        name,
        &format!("t,q0,q1,q2,q3,q4\n0,0,1.5,-1.2,0.4,0\n{line3}\n1,0,1.5,-1.2,0.4,0\n"),
    )
}

#[test]
fn a_missing_demonstration_is_named_and_the_skill_survives() {
    let d = dir("learn-missing");
    let [a, _] = demos(&d);
    let out = existing_output(&d, "skill.json");
    let line = fails(&[
        "learn",
        s(&a),
        "no/such/demo.csv",
        "--robot",
        "katana",
        "-o",
        s(&out),
    ]);
    says(&line, &["demonstration no/such/demo.csv: no such file"]);
    survives(&out);
}

#[test]
fn malformed_demonstrations_name_the_file_line_and_column() {
    let d = dir("learn-malformed");
    let [a, _] = demos(&d);
    let out = existing_output(&d, "skill.json");
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "word.csv",
            "0.5,abc,1.5,-1.2,0.4,0",
            &["word.csv: line 3, column `q0`: `abc` is not a number"],
        ),
        (
            "nan.csv",
            "0.5,NaN,1.5,-1.2,0.4,0",
            &["nan.csv: line 3, column `q0`: value NaN is not finite"],
        ),
        (
            "ragged.csv",
            "0.5,0,1.5,-1.2,0.4",
            &["ragged.csv: line 3 has 5 fields, the header has 6"],
        ),
        (
            "time.csv",
            "0,0,1.5,-1.2,0.4,0",
            &["time.csv: line 3: time 0 does not come after the previous time 0"],
        ),
    ];
    for (name, line3, parts) in cases {
        let bad = demo_with(&d, name, line3);
        let line = fails(&["learn", s(&a), s(&bad), "--robot", "katana", "-o", s(&out)]);
        says(&line, parts);
        survives(&out);
    }
    let header_only = file(&d, "header.csv", "t,q0,q1,q2,q3,q4\n");
    says(
        &fails(&[
            "learn",
            s(&a),
            s(&header_only),
            "--robot",
            "katana",
            "-o",
            s(&out),
        ]),
        &["header.csv: 0 sample(s), at least 2 are needed"],
    );
    let no_time = file(&d, "no_time.csv", "q0,t\n0,0\n1,1\n");
    says(
        &fails(&[
            "learn",
            s(&a),
            s(&no_time),
            "--robot",
            "katana",
            "-o",
            s(&out),
        ]),
        &["no_time.csv: the first column must be `t`, found `q0`"],
    );
    survives(&out);
}

#[test]
fn a_malformed_sidecar_is_named_once() {
    let d = dir("learn-sidecar");
    let [a, b] = demos(&d);
    let out = d.join("skill.json");
    let sidecar = d.join("demo2.objects.json");
    std::fs::write(
        &sidecar,
        "{\"objects\": [{\"name\": \"cup\", \"position\": [1, 2",
    )
    .unwrap();
    let line = fails(&["learn", s(&a), s(&b), "--robot", "katana", "-o", s(&out)]);
    says(
        &line,
        &["demo2.csv: malformed objects JSON: EOF while parsing a list at line 1"],
    );
    // the JSON reader's reason appears once, not once per link of the error chain
    assert_eq!(line.matches("EOF while parsing").count(), 1, "{line}");
    std::fs::write(
        &sidecar,
        r#"{"objects": [{"name": "cup", "position": [1, 2, 3], "colour": 1}]}"#,
    )
    .unwrap();
    says(
        &fails(&["learn", s(&a), s(&b), "--robot", "katana", "-o", s(&out)]),
        &["demo2.csv: malformed objects JSON: unknown field `colour`, expected one of"],
    );
    absent(&out);
}

#[test]
fn a_wrong_robot_is_named() {
    let d = dir("learn-robot");
    let [a, b] = demos(&d);
    let out = existing_output(&d, "skill.json");
    says(
        &fails(&["learn", s(&a), s(&b), "--robot", "kuka", "-o", s(&out)]),
        &["--robot kuka: not a built-in robot", "katana, panda"],
    );
    says(
        &fails(&["learn", s(&a), s(&b), "--robot", "panda", "-o", s(&out)]),
        &["robot `panda` has 7 joints, the demonstrations have 5 channels"],
    );
    says(
        &fails(&[
            "learn",
            s(&a),
            s(&b),
            "--robot",
            "no/such/arm.urdf",
            "-o",
            s(&out),
        ]),
        &["loading no/such/arm.urdf", "cannot read"],
    );
    survives(&out);
}

#[test]
fn out_of_range_step_counts_are_refused_quickly() {
    let d = dir("learn-steps");
    let [a, b] = demos(&d);
    let out = existing_output(&d, "skill.json");
    for steps in ["0", "1"] {
        says(
            &fails(&[
                "learn",
                s(&a),
                s(&b),
                "--robot",
                "katana",
                "-T",
                steps,
                "-o",
                s(&out),
            ]),
            &[&format!(
                "cannot resample to {steps} step(s), at least 2 are needed"
            )],
        );
    }
    // once an out-of-memory kill after minutes; now refused before any work
    says(
        &fails(&[
            "learn",
            s(&a),
            s(&b),
            "--robot",
            "katana",
            "-T",
            "100000000",
            "-o",
            s(&out),
        ]),
        &["cannot resample to 100000000 steps, at most 10000"],
    );
    says(
        &refused(&[
            "learn",
            s(&a),
            s(&b),
            "--robot",
            "katana",
            "-T",
            "-3",
            "-o",
            s(&out),
        ]),
        &["unexpected argument '-3'"],
    );
    survives(&out);
}

#[test]
fn an_output_in_a_missing_folder_is_named() {
    let d = dir("learn-out");
    let [a, b] = demos(&d);
    let out = d.join("no-such-folder").join("skill.json");
    says(
        &fails(&[
            "learn",
            s(&a),
            s(&b),
            "--robot",
            "katana",
            "-T",
            "20",
            "-o",
            s(&out),
        ]),
        &[
            "writing",
            "no-such-folder/skill.json",
            "No such file or directory",
        ],
    );
    absent(&out);
}

#[test]
fn a_folder_or_a_semicolon_csv_is_named_for_what_it_is() {
    let d = dir("learn-kind");
    let [a, _] = demos(&d);
    let out = d.join("skill.json");
    says(
        &fails(&["learn", s(&a), s(&d), "--robot", "katana", "-o", s(&out)]),
        &["a folder, not a CSV file"],
    );
    let semi = file(
        &d,
        "semi.csv",
        "t;q0;q1;q2;q3;q4\n0;0;1,5;-1,2;0,4;0\n1;0;1,5;-1,2;0,4;0\n",
    );
    says(
        &fails(&["learn", s(&a), s(&semi), "--robot", "katana", "-o", s(&out)]),
        &["semi.csv: the first column must be `t`", "separated by `;`"],
    );
    absent(&out);
}
