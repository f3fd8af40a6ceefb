//! Generates the C header with cbindgen into OUT_DIR; with SRT_UPDATE_HEADER set, also writes
//! it to include/srt.h (the checked-in copy, which a test keeps current).

use std::path::PathBuf;

fn main() {
    // libsrt.so carries a SONAME (libsrt.so.MAJOR, or libsrt.so.0.MINOR before 1.0), so
    // programs record that name and install.sh can keep versions side by side.
    println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{}", soname());
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-env-changed=SRT_UPDATE_HEADER");
    let crate_dir =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("srt.h");
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml"))
        .expect("cbindgen.toml is valid");
    match cbindgen::Builder::new()
        .with_crate(&crate_dir)
        .with_config(config)
        .generate()
    {
        Ok(bindings) => {
            bindings.write_to_file(&out);
            if std::env::var_os("SRT_UPDATE_HEADER").is_some() {
                bindings.write_to_file(crate_dir.join("include/srt.h"));
            }
        }
        // A header that cannot be generated is reported by the header test, not here: the
        // library itself still builds.
        Err(e) => println!("cargo:warning=cbindgen could not generate srt.h: {e}"),
    }
}

/// The shared library's SONAME from the package version: libsrt.so.1 for 1.x, libsrt.so.0.1
/// for 0.1.x (before 1.0 a minor version may break the ABI, as in Cargo's semver).
fn soname() -> String {
    let major = std::env::var("CARGO_PKG_VERSION_MAJOR").unwrap_or_default();
    let minor = std::env::var("CARGO_PKG_VERSION_MINOR").unwrap_or_default();
    match major.as_str() {
        "0" => format!("libsrt.so.0.{minor}"),
        _ => format!("libsrt.so.{major}"),
    }
}
