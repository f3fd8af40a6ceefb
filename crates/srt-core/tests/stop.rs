//! `write_atomically` when the program stops mid-write (its own process: stopping is global).

use srt_core::image::{remove_unfinished_files, write_atomically};
use std::fs;
use std::io::{self, Write};
use std::path::PathBuf;

#[test]
fn the_temporary_file_is_exclusive_and_removed_when_the_program_stops() {
    let dir = std::env::temp_dir().join(format!("srt-image-stop-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join("out.ppm");
    fs::write(&path, "old").unwrap();
    let mut seen: Option<PathBuf> = None;
    let r = write_atomically(&path, |w| {
        w.write_all(b"partial")?;
        w.flush()?;
        // While writing: one hidden temporary file beside the target, with a name that
        // does not come from the target's.
        let tmp: Vec<PathBuf> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p != &path)
            .collect();
        assert_eq!(tmp.len(), 1);
        let name = tmp[0].file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            name.starts_with(".srt-") && name.ends_with(".tmp"),
            "{name}"
        );
        seen = Some(tmp[0].clone());
        // A signal arrives (the handler thread calls this).
        assert_eq!(remove_unfinished_files(), 1);
        Ok(())
    });
    assert_eq!(r.unwrap_err().kind(), io::ErrorKind::Interrupted);
    assert!(!seen.unwrap().exists());
    assert_eq!(fs::read_to_string(&path).unwrap(), "old");
    // Once stopping, no write starts.
    assert!(write_atomically(&dir.join("b.ppm"), |_| Ok(())).is_err());
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
    fs::remove_dir_all(&dir).unwrap();
}
