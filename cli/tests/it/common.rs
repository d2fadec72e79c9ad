//! Helpers shared by the binary's tests.

use std::path::PathBuf;
use std::process::Command;

/// The `splice` binary under test.
pub(crate) fn splice() -> Command {
    Command::new(env!("CARGO_BIN_EXE_splice"))
}

/// The shipped example data (4 demonstrations x 100 steps, 11 channels).
pub(crate) fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/lfd_grasp_empty.csv")
}

/// A fresh scratch folder, unique to this test process and `name`.
pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("splice-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A CSV `t,y` of 40 rows whose y values are around 1e200: too large for the GP's arithmetic.
pub(crate) fn huge_values_csv(dir: &std::path::Path) -> PathBuf {
    let data = dir.join("huge.csv");
    let mut text = String::from("t,y\n");
    for i in 0..40 {
        let t = i as f64 / 39.0;
        text.push_str(&format!("{t},{:e}\n", (1.0 + (6.0 * t).sin()) * 1e200));
    }
    std::fs::write(&data, text).unwrap();
    data
}
