//! Helpers shared by fmu-build's integration tests.

use std::path::PathBuf;

/// The cdylib cargo built next to this test binary (the lib's crate types include cdylib).
pub fn cdylib() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    [
        deps.join("libdriveline.so"),
        deps.parent().unwrap().join("libdriveline.so"),
    ]
    .into_iter()
    .find(|p| p.exists())
    .expect("cargo builds libdriveline.so (crate-type cdylib) for the tests")
}
