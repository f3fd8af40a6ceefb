//! Where the image goes, decided and checked before anything is rendered: a known extension,
//! a directory that exists, not a directory itself, and never one of the render's inputs.

use srt_core::image::{ImageFormat, KNOWN_EXTENSIONS};
use std::path::{Path, PathBuf};

/// What an output file is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// An image in this format.
    Image(ImageFormat),
    /// A partial image (`.srtpart`, see [`crate::part`]) for `srt merge`.
    Part,
}

/// The extension of partial images.
pub const PART_EXTENSION: &str = "srtpart";

/// The output path: `-o` as given, else the scene's name with `.png` in the current directory
/// (as POV-Ray and Tachyon do), else `srt.png` for the demo; with what it is.
pub fn decide(explicit: Option<&Path>, scene: Option<&Path>) -> Result<(PathBuf, Target), String> {
    let path = match (explicit, scene) {
        (Some(p), _) => p.to_path_buf(),
        (None, Some(scene)) => {
            let stem = scene.file_stem().unwrap_or(scene.as_os_str());
            Path::new(stem).with_extension("png")
        }
        (None, None) => PathBuf::from("srt.png"),
    };
    if path.is_dir() {
        return Err(format!(
            "output {} is a directory: name a file in it, e.g. {}",
            path.display(),
            path.join("out.png").display()
        ));
    }
    let target = if path.extension().is_some_and(|e| e == PART_EXTENSION) {
        Target::Part
    } else {
        Target::Image(ImageFormat::from_path(&path).ok_or_else(|| {
            let what = match path.extension() {
                Some(e) => format!("has an unknown extension '.{}'", e.to_string_lossy()),
                None => "has no extension".to_string(),
            };
            format!(
                "output {} {what}: use {KNOWN_EXTENSIONS} (or .{PART_EXTENSION}, a part for srt merge)",
                path.display()
            )
        })?)
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        let why = if dir.exists() {
            "is not a directory"
        } else {
            "does not exist"
        };
        return Err(format!(
            "cannot write {}: the directory {} {why}",
            path.display(),
            dir.display()
        ));
    }
    Ok((path, target))
}

/// The files a render reads: the scene, and for OBJ its `mtllib` files and the texture maps
/// they name (a quick scan, reading MTL files by the policy's rules, so a FIFO or a file
/// outside the sandbox is not opened here; the loader reports the real errors).
pub fn inputs(scene: &Path, text: &str, policy: &srt_io::FilePolicy) -> Vec<PathBuf> {
    let mut files = vec![scene.to_path_buf()];
    let dir = scene.parent().unwrap_or(Path::new(""));
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() != Some("mtllib") {
            continue;
        }
        for name in words {
            let mtl = dir.join(name);
            if let Ok(bytes) = srt_io::read_file(&mtl, policy) {
                let mtl_text = String::from_utf8_lossy(&bytes);
                let mtl_dir = mtl.parent().unwrap_or(Path::new(""));
                for l in mtl_text.lines() {
                    let mut w = l.split_whitespace();
                    let maps = w.next().is_some_and(|k| {
                        k.starts_with("map_") || matches!(k, "bump" | "disp" | "decal" | "refl")
                    });
                    if let (true, Some(file)) = (maps, w.last()) {
                        files.push(mtl_dir.join(file));
                    }
                }
            }
            files.push(mtl);
        }
    }
    files
}

/// Refuses an output that is one of the inputs (an OBJ's own texture `model.png`, say).
pub fn check_not_an_input(out: &Path, inputs: &[PathBuf]) -> Result<(), String> {
    let Ok(out_real) = out.canonicalize() else {
        return Ok(()); // a file that does not exist yet is no input
    };
    for input in inputs {
        if input.canonicalize().is_ok_and(|i| i == out_real) {
            return Err(format!(
                "the output {} would overwrite {}, an input of this render: choose another name with -o",
                out.display(),
                input.display()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_goes_to_the_current_directory() {
        let (p, f) = decide(None, Some(Path::new("scenes/balls.nff"))).unwrap();
        assert_eq!(
            (p, f),
            (PathBuf::from("balls.png"), Target::Image(ImageFormat::Png))
        );
        let (_, f) = decide(Some(Path::new("a.srtpart")), None).unwrap();
        assert_eq!(f, Target::Part);
        let (p, _) = decide(None, None).unwrap();
        assert_eq!(p, PathBuf::from("srt.png"));
    }

    #[test]
    fn bad_outputs_are_refused_with_the_reason() {
        let tmp = std::env::temp_dir();
        let err = |p: &Path| decide(Some(p), None).unwrap_err();
        assert!(err(Path::new("x.tiff")).contains("unknown extension '.tiff'"));
        assert!(err(Path::new("image")).contains("has no extension"));
        assert!(err(&tmp.join("no-such-dir-srt/x.png")).contains("does not exist"));
        let dir = tmp.join("srt-output-dir.png");
        std::fs::create_dir_all(&dir).unwrap();
        assert!(err(&dir).contains("is a directory"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_input_is_never_overwritten() {
        let dir = std::env::temp_dir().join(format!("srt-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("m.mtl"), "newmtl a\nmap_Kd -clamp on model.png\n").unwrap();
        std::fs::write(dir.join("model.png"), b"texture").unwrap();
        let obj = dir.join("model.obj");
        let found = inputs(&obj, "mtllib m.mtl\nv 0 0 0\n", &Default::default());
        assert_eq!(
            found,
            [obj.clone(), dir.join("model.png"), dir.join("m.mtl")]
        );
        let err = check_not_an_input(&dir.join("model.png"), &found).unwrap_err();
        assert!(err.contains("model.png") && err.contains("input"), "{err}");
        assert!(check_not_an_input(&dir.join("other.png"), &found).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
