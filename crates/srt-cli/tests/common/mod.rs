//! What the end-to-end tests of the `srt` binary share: the binary and a fresh folder.

// Each test file uses the part it needs.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// The `srt` binary of this build.
pub fn srt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_srt"))
}

/// A fresh, empty folder `group/name` under Cargo's temporary folder for tests.
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
