//! `srt slurm` as a user runs it, with stand-ins for Slurm's commands on `PATH` (shell scripts
//! that log their arguments and answer as sbatch and squeue do): what is submitted, in which
//! order, the ids printed and recorded, and the errors when sbatch is missing, refuses, or the
//! last submission is still queued. The real cluster is `scripts/test-slurm.sh`.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 40 30\nb 0 0 0.5\nl 3 3 5\nf 1 0 0 0.8 0.2 20 0 1\ns 0 0 0 1\n";

/// A fresh folder for one test with the scene `ball.nff` and an empty `bin/` for stand-ins.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("srt-slurm-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("bin")).unwrap();
    std::fs::write(dir.join("ball.nff"), SCENE).unwrap();
    dir
}

/// Puts an executable shell script `name` with `body` in `dir/bin`.
fn stand_in(dir: &Path, name: &str, body: &str) {
    let path = dir.join("bin").join(name);
    std::fs::write(&path, format!("#!/bin/sh\n{body}\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// `srt slurm ball.nff --tasks 3 -o out.png EXTRA…` in `dir`, with `dir/bin` and the system's
/// folders as PATH (`system: false`: `dir/bin` alone).
fn srt_slurm(dir: &Path, extra: &[&str], system: bool) -> Output {
    let bin = dir.join("bin");
    let path = if system {
        format!("{}:/usr/bin:/bin", bin.display())
    } else {
        bin.display().to_string()
    };
    Command::new(env!("CARGO_BIN_EXE_srt"))
        .current_dir(dir)
        .env("PATH", path)
        .args(["slurm", "ball.nff", "--tasks", "3", "-o", "out.png"])
        .args(extra)
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn without_sbatch_it_says_what_to_install_and_suggests_print() {
    let dir = scratch("no-sbatch");
    let out = srt_slurm(&dir, &[], false);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = text(&out.stderr);
    assert!(err.contains("sbatch is not on PATH"), "{err}");
    assert!(
        err.contains("slurm-client") && err.contains("--print"),
        "{err}"
    );
    assert!(!dir.join("out.parts").exists(), "nothing is written");
    // --print needs no Slurm, and writes nothing either.
    let out = srt_slurm(&dir, &["--print"], false);
    assert!(out.status.success(), "{out:?}");
    assert!(text(&out.stdout).contains("--array=0-2 "));
    assert!(!dir.join("out.parts").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn it_submits_the_array_then_the_merge_after_it_and_records_the_ids() {
    let dir = scratch("submit");
    let log = dir.join("calls.log");
    // sbatch answers 41 for the array (the first call), 42 for the merge.
    stand_in(
        &dir,
        "sbatch",
        &format!(
            "echo \"sbatch $*\" >> '{log}'\ncase \"$*\" in *--array*) echo 41;; *) echo '42;cluster';; esac",
            log = log.display()
        ),
    );
    stand_in(&dir, "squeue", "exit 0");
    // A part of an earlier render, which a fresh submission removes.
    std::fs::create_dir_all(dir.join("out.parts")).unwrap();
    std::fs::write(dir.join("out.parts/part-1-of-3.srtpart"), "old").unwrap();
    let out = srt_slurm(&dir, &["--ss", "2", "--partition", "fast"], true);
    assert!(out.status.success(), "{out:?}");
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("render job 41: 3 of 3 tasks (array 0-2)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("merge job 42 (when every task of 41 has succeeded)"),
        "{stdout}"
    );
    let parts = dir.canonicalize().unwrap().join("out.parts");
    let calls = std::fs::read_to_string(&log).unwrap();
    let calls: Vec<&str> = calls.lines().collect();
    assert_eq!(calls.len(), 2, "{calls:?}");
    assert!(calls[0].contains("--array=0-2 ") && calls[0].contains("--partition=fast"));
    assert!(
        calls[0].ends_with(&format!("{}/render.sbatch", parts.display())),
        "{calls:?}"
    );
    assert!(calls[1].contains("--dependency=afterok:41 --kill-on-invalid-dep=yes"));
    assert!(calls[1].ends_with("/merge.sbatch"), "{calls:?}");
    let script = std::fs::read_to_string(parts.join("render.sbatch")).unwrap();
    assert!(
        script.contains(" render ") && script.contains(" --ss 2 --tile \"$i/3\" "),
        "{script}"
    );
    assert_eq!(
        std::fs::read_to_string(parts.join("jobs")).unwrap(),
        "41 42\n"
    );
    assert!(
        !parts.join("part-1-of-3.srtpart").exists(),
        "the earlier part is removed"
    );

    // While squeue still lists job 41, neither a new submission nor a resume goes out.
    stand_in(&dir, "squeue", "echo 41");
    for extra in [&[][..], &["--resume"]] {
        let out = srt_slurm(&dir, extra, true);
        assert_eq!(out.status.code(), Some(2), "{out:?}");
        let err = text(&out.stderr);
        assert!(err.contains("job 41 of the last submission"), "{err}");
        assert!(err.contains("scancel 41 42"), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&log).unwrap().lines().count(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_resume_with_every_part_there_submits_the_merge_alone() {
    let dir = scratch("resume-all");
    let log = dir.join("calls.log");
    stand_in(
        &dir,
        "sbatch",
        &format!("echo \"sbatch $*\" >> '{}'\necho 7", log.display()),
    );
    stand_in(&dir, "squeue", "exit 0");
    std::fs::create_dir_all(dir.join("out.parts")).unwrap();
    for i in 0..3 {
        let rendered = Command::new(env!("CARGO_BIN_EXE_srt"))
            .current_dir(&dir)
            .args([
                "render",
                "ball.nff",
                "--quiet",
                "--tile",
                &format!("{i}/3"),
                "-o",
            ])
            .arg(format!("out.parts/part-{i}-of-3.srtpart"))
            .status()
            .unwrap();
        assert!(rendered.success());
    }
    let out = srt_slurm(&dir, &["--resume"], true);
    assert!(out.status.success(), "{out:?}");
    let calls = std::fs::read_to_string(&log).unwrap();
    assert_eq!(calls.lines().count(), 1, "{calls}");
    assert!(
        calls.contains("merge.sbatch") && !calls.contains("--dependency"),
        "{calls}"
    );
    assert!(text(&out.stdout).contains("all 3 parts are in"), "{out:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sbatch_refusing_the_job_is_exit_4_with_its_message() {
    let dir = scratch("refused");
    stand_in(
        &dir,
        "sbatch",
        "echo 'sbatch: error: invalid partition specified: nope' >&2; exit 1",
    );
    stand_in(&dir, "squeue", "exit 0");
    let out = srt_slurm(&dir, &["--partition", "nope"], true);
    assert_eq!(out.status.code(), Some(4), "{out:?}");
    let err = text(&out.stderr);
    assert!(
        err.contains("sbatch refused the job") && err.contains("invalid partition"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
