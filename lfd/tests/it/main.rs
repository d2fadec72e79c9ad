//! Integration tests of `splice-lfd` (one binary, one module per topic).

mod coupling;
mod demo_align;
mod demo_io;
mod demo_validate;
mod fusion;
mod fuzz_regressions;
mod lasa;
mod lasa_loo;
mod product_errors;
mod product_props;
mod reproduce;
mod robustness;
mod skill;
mod synth;

use std::path::PathBuf;

/// A fresh scratch directory for one test (under the system temp dir, unique per process).
pub(crate) fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("splice-lfd-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The committed test data (`lfd/tests/data`).
pub(crate) fn data(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(file)
}
