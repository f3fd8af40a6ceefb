//! Files a scene names (its MTL libraries and textures) and the scene file itself, read
//! within reason: run on files from strangers, SRT must not hang on a FIFO, eat memory from
//! `/dev/zero`, echo `/etc/passwd` in an error, or read outside the scene's folder when asked
//! not to.
//!
//! - Only regular files are opened (after following symlinks): a device, FIFO, socket or
//!   directory is refused by name before it is opened, and the file is opened non-blocking
//!   and checked again, so a file swapped in between does not block either.
//! - A file is read with a size cap ([`FilePolicy::max_file_bytes`], 1 GiB by default).
//! - With a sandbox ([`FilePolicy::sandbox`]), a file whose real path (symlinks resolved) is
//!   outside the sandbox's directory tree is refused. The `srt` command line sets it to the
//!   scene file's folder unless `--no-sandbox` is given.
//! - Messages name the file and what was expected, never its content: the MTL reader quotes
//!   nothing of a library's lines (see `obj.rs`).
//! - Text is UTF-8 ([`decode_text`]): a byte order mark is skipped, bytes after `#` (comments)
//!   may be anything, and any other invalid byte is an error at its `file:line:col`.
//!
//! ```
//! use srt_io::{read_file, FilePolicy};
//! let dir = std::env::temp_dir().join(format!("srt-files-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! std::fs::write(dir.join("a.mtl"), "newmtl a\n").unwrap();
//! let policy = FilePolicy { sandbox: Some(dir.clone()), ..FilePolicy::default() };
//! assert_eq!(read_file(&dir.join("a.mtl"), &policy).unwrap(), b"newmtl a\n");
//! let outside = read_file("/etc/hostname".as_ref(), &policy).unwrap_err();
//! assert!(outside.to_string().contains("outside"));
//! assert!(read_file(&dir, &FilePolicy::default()).unwrap_err().to_string().contains("a directory"));
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use crate::error::{FileLoc, LoadError};
use std::borrow::Cow;
use std::fmt;
use std::fs::{self, File};
use std::io::{self, Read};
use std::path::{Path, PathBuf};

/// What files a load may read, and how much of them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilePolicy {
    /// Refuse files whose real path is outside this directory (`None`: anywhere).
    pub sandbox: Option<PathBuf>,
    /// The largest file read, in bytes (1 GiB by default).
    pub max_file_bytes: u64,
    /// The most texels one texture may have (64 Mi by default: 1 GiB as RGBA floats).
    pub max_texture_texels: u64,
    /// The most texels all the textures of one load may have together (128 Mi by default).
    pub texture_budget_texels: u64,
}

impl Default for FilePolicy {
    fn default() -> Self {
        Self {
            sandbox: None,
            max_file_bytes: 1 << 30,
            max_texture_texels: srt_core::texture::DEFAULT_MAX_TEXTURE_TEXELS,
            texture_budget_texels: 128 << 20,
        }
    }
}

impl FilePolicy {
    /// The default policy with the sandbox set to the folder of `scene` (the current folder
    /// for a bare name).
    pub fn sandboxed_to(scene: &Path) -> Self {
        let dir = match scene.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Self {
            sandbox: Some(dir),
            ..Self::default()
        }
    }
}

/// Why a file was not read. The message names the file and the reason, never its content.
#[derive(Debug)]
pub enum FileError {
    /// The file could not be opened, examined or read.
    Io(PathBuf, io::Error),
    /// Not a regular file: what it is instead.
    NotRegular(PathBuf, &'static str),
    /// Larger than the policy allows: its size (at least) and the cap.
    TooLarge(PathBuf, u64, u64),
    /// Outside the sandbox: the file and the sandbox's folder.
    OutsideSandbox(PathBuf, PathBuf),
    /// Its bytes could not be had.
    OutOfMemory(PathBuf, u64),
}

impl FileError {
    /// The file concerned.
    pub fn path(&self) -> &Path {
        match self {
            FileError::Io(p, _)
            | FileError::NotRegular(p, _)
            | FileError::TooLarge(p, ..)
            | FileError::OutsideSandbox(p, _)
            | FileError::OutOfMemory(p, _) => p,
        }
    }

    /// Why, without the file's name.
    pub fn reason(&self) -> String {
        match self {
            FileError::Io(_, e) => e.to_string(),
            FileError::NotRegular(_, what) => format!("it is {what}, not a regular file"),
            FileError::TooLarge(_, size, cap) => {
                format!("it is {size} bytes, more than the limit of {cap}")
            }
            FileError::OutsideSandbox(_, root) => format!(
                "it is outside the scene's folder {} (the sandbox)",
                root.display()
            ),
            FileError::OutOfMemory(_, size) => format!("out of memory for its {size} bytes"),
        }
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cannot read {}: {}",
            self.path().display(),
            self.reason()
        )
    }
}

impl std::error::Error for FileError {}

/// What a file type is, for a message.
fn kind_of(t: fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

/// Checks `path` against the sandbox: its real path must lie inside the sandbox's real path.
///
/// # Errors
///
/// With a sandbox only (none: always `Ok`):
/// - [`FileError::Io`] when the sandbox's folder or `path` cannot be resolved (missing, a
///   broken symlink, no permission); the error names the one that failed;
/// - [`FileError::OutsideSandbox`] when the real path of `path` is not inside the real path of
///   the sandbox's folder.
pub fn check_sandbox(path: &Path, policy: &FilePolicy) -> Result<(), FileError> {
    let Some(root) = &policy.sandbox else {
        return Ok(());
    };
    let root_real = fs::canonicalize(root).map_err(|e| FileError::Io(root.clone(), e))?;
    let real = fs::canonicalize(path).map_err(|e| FileError::Io(path.to_path_buf(), e))?;
    if real.starts_with(&root_real) {
        Ok(())
    } else {
        Err(FileError::OutsideSandbox(path.to_path_buf(), root_real))
    }
}

/// Opens `path` for reading if it is a regular file (symlinks followed), never blocking on a
/// FIFO; returns it with its size.
///
/// # Errors
///
/// - As [`check_sandbox`].
/// - [`FileError::Io`] when `path` cannot be examined or opened.
/// - [`FileError::NotRegular`] when `path` (symlinks followed) is a directory, FIFO, socket or
///   device, before it is opened or, if one was swapped in, after.
/// - [`FileError::TooLarge`] when the file is over [`FilePolicy::max_file_bytes`].
pub fn open_regular(path: &Path, policy: &FilePolicy) -> Result<(File, u64), FileError> {
    let io = |e| FileError::Io(path.to_path_buf(), e);
    check_sandbox(path, policy)?;
    let meta = fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(FileError::NotRegular(
            path.to_path_buf(),
            kind_of(meta.file_type()),
        ));
    }
    let mut options = fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        // Non-blocking, in case a FIFO was put there since the check; reads of a regular
        // file ignore the flag.
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(FileError::NotRegular(
            path.to_path_buf(),
            kind_of(meta.file_type()),
        ));
    }
    if meta.len() > policy.max_file_bytes {
        return Err(FileError::TooLarge(
            path.to_path_buf(),
            meta.len(),
            policy.max_file_bytes,
        ));
    }
    Ok((file, meta.len()))
}

/// Reads a whole regular file within the policy (see the module's rules).
///
/// # Errors
///
/// - As [`open_regular`].
/// - [`FileError::OutOfMemory`] when the file's size in bytes cannot be reserved.
/// - [`FileError::Io`] when a read fails.
/// - [`FileError::TooLarge`] when the file grew past [`FilePolicy::max_file_bytes`] since it
///   was examined.
pub fn read_file(path: &Path, policy: &FilePolicy) -> Result<Vec<u8>, FileError> {
    let (file, size) = open_regular(path, policy)?;
    let mut bytes = Vec::new();
    bytes
        .try_reserve_exact(size as usize)
        .map_err(|_| FileError::OutOfMemory(path.to_path_buf(), size))?;
    // One byte more than the cap tells a file that grew past it since it was examined.
    let cap = policy.max_file_bytes;
    file.take(cap.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| FileError::Io(path.to_path_buf(), e))?;
    if bytes.len() as u64 > cap {
        return Err(FileError::TooLarge(
            path.to_path_buf(),
            bytes.len() as u64,
            cap,
        ));
    }
    Ok(bytes)
}

/// A scene file's bytes as text: UTF-8, with a leading byte order mark skipped. Bytes after
/// a `#` on their line (comments, in NFF, OBJ and MTL alike) may be anything and are replaced
/// by U+FFFD; any other invalid UTF-8 is an error at its `file:line:col`. With `quote` false
/// (a file the scene names, not the scene itself) the error does not show the line.
///
/// # Errors
///
/// A [`LoadError`] at the `file:line:col` of the first invalid UTF-8 byte that is not after a
/// `#` on its line, naming the byte; with `quote` it also holds the line (invalid bytes shown
/// as U+FFFD).
pub fn decode_text<'a>(
    file: &str,
    bytes: &'a [u8],
    quote: bool,
) -> Result<Cow<'a, str>, LoadError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let mut out: Option<String> = None;
    let mut rest = bytes;
    // The line and line start of `rest[0]`, counted as the scan goes (linear in all).
    let (mut line, mut line_start, mut consumed) = (1usize, 0usize, 0usize);
    loop {
        match std::str::from_utf8(rest) {
            Ok(valid) => {
                return Ok(match out {
                    None => Cow::Borrowed(valid),
                    Some(mut s) => {
                        s.push_str(valid);
                        Cow::Owned(s)
                    }
                });
            }
            Err(e) => {
                let good = e.valid_up_to();
                let bad_len = e.error_len().unwrap_or(rest.len() - good);
                let at = consumed + good;
                for (i, &b) in rest[..good].iter().enumerate() {
                    if b == b'\n' {
                        line += 1;
                        line_start = consumed + i + 1;
                    }
                }
                let line_bytes = &bytes[line_start..at];
                if line_bytes.contains(&b'#') {
                    let s = out.get_or_insert_with(String::new);
                    s.push_str(std::str::from_utf8(&rest[..good]).unwrap_or_default());
                    s.push('\u{FFFD}');
                    rest = &rest[good + bad_len..];
                    consumed = at + bad_len;
                    continue;
                }
                let prefix = String::from_utf8_lossy(line_bytes);
                let line_end = bytes[at..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(bytes.len(), |k| at + k);
                return Err(LoadError {
                    loc: FileLoc {
                        file: file.to_owned(),
                        line,
                        column: prefix.chars().count() + 1,
                    },
                    message: format!(
                        "invalid UTF-8 (byte 0x{:02X}): scene files are UTF-8 text (only comments, after '#', may hold other bytes)",
                        bytes[at]
                    ),
                    line_text: if quote {
                        String::from_utf8_lossy(&bytes[line_start..line_end])
                            .trim_end_matches('\r')
                            .to_owned()
                    } else {
                        String::new()
                    },
                });
            }
        }
    }
}

/// [`decode_text`] of bytes the caller owns: valid UTF-8 becomes the `String` in place, so a
/// large scene file is not held twice.
///
/// # Errors
///
/// As [`decode_text`].
pub fn decode_text_owned(file: &str, mut bytes: Vec<u8>, quote: bool) -> Result<String, LoadError> {
    let in_place = match decode_text(file, &bytes, quote)? {
        Cow::Borrowed(s) => Some(bytes.len() - s.len()),
        Cow::Owned(s) => return Ok(s),
    };
    if let Some(bom) = in_place {
        bytes.drain(..bom);
    }
    Ok(String::from_utf8(bytes)
        .unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bom_is_skipped_and_comment_bytes_are_opaque() {
        assert_eq!(decode_text("a", b"\xEF\xBB\xBFv\n", true).unwrap(), "v\n");
        let owned = decode_text_owned("a", b"\xEF\xBB\xBFv\n".to_vec(), true).unwrap();
        assert_eq!(owned, "v\n");
        let latin1 = b"# caf\xE9 au lait\nv 1 2 3 # \xFF\xFE\n";
        assert_eq!(
            decode_text("a", latin1, true).unwrap(),
            "# caf\u{FFFD} au lait\nv 1 2 3 # \u{FFFD}\u{FFFD}\n"
        );
    }

    #[test]
    fn invalid_bytes_outside_comments_have_a_location() {
        let e = decode_text("s.obj", b"v 1 2 3\nvn \xC3\xA9 \xE9 1\n", true).unwrap_err();
        assert_eq!((e.loc.line, e.loc.column), (2, 6));
        assert!(e.message.contains("0xE9"), "{}", e.message);
        assert_eq!(e.line_text, "vn é \u{FFFD} 1");
        let quiet = decode_text("x.mtl", b"\xFFsecret\n", false).unwrap_err();
        assert!(quiet.line_text.is_empty() && !quiet.to_string().contains("secret"));
    }

    #[test]
    fn caps_and_kinds_are_enforced() {
        let dir = std::env::temp_dir().join(format!("srt-files-test-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let f = dir.join("ten.txt");
        fs::write(&f, b"0123456789").unwrap();
        let small = FilePolicy {
            max_file_bytes: 9,
            ..FilePolicy::default()
        };
        assert!(matches!(
            read_file(&f, &small),
            Err(FileError::TooLarge(_, 10, 9))
        ));
        assert_eq!(read_file(&f, &FilePolicy::default()).unwrap().len(), 10);
        #[cfg(unix)]
        {
            let e = read_file("/dev/zero".as_ref(), &FilePolicy::default()).unwrap_err();
            assert!(e.to_string().contains("a character device"), "{e}");
        }
        fs::remove_dir_all(&dir).unwrap();
    }
}
