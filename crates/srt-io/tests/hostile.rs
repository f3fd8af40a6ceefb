//! Hostile input to the loaders (issue 10): textures decoded once and within their limits,
//! and a bounded proptest corpus of mutated bytes for NFF, OBJ, MTL and textures, which must
//! load or fail with a located error, never panic.

use proptest::prelude::*;
use srt_api::Context;
use srt_io::FilePolicy;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("io-hostile")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A `w`×`h` image in `format` (PNG or JPEG), made by the `image` crate.
fn image_bytes(w: u32, h: u32, format: image::ImageFormat) -> Vec<u8> {
    let img = image::RgbImage::from_fn(w, h, |x, y| {
        image::Rgb([(x * 40) as u8, (y * 40) as u8, 99])
    });
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, format).unwrap();
    out.into_inner()
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";

fn load(
    dir: &Path,
    obj: &str,
    policy: &FilePolicy,
) -> (Result<srt_io::LoadReport, srt_io::LoadError>, Context) {
    let path = dir.join("scene.obj");
    std::fs::write(&path, obj).unwrap();
    let mut ctx = Context::with_size(16, 12).unwrap();
    let r = srt_io::load_obj_with(&path, obj, Default::default(), policy, &mut ctx);
    (r, ctx)
}

#[test]
fn a_texture_named_by_many_materials_and_libraries_is_decoded_once() {
    let dir = scratch("once");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(
        dir.join("tex.png"),
        image_bytes(4, 4, image::ImageFormat::Png),
    )
    .unwrap();
    std::fs::write(
        dir.join("a.mtl"),
        "newmtl a\nmap_Kd tex.png\nnewmtl b\nKd 1 0 0\nmap_Kd ./tex.png\n",
    )
    .unwrap();
    std::fs::write(dir.join("sub/c.mtl"), "newmtl c\nmap_Kd ../tex.png\n").unwrap();
    let obj = format!("mtllib a.mtl sub/c.mtl\n{QUAD}usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 4/4\nusemtl c\nf 1/1 2/2 4/4\n");
    // A budget of one 4x4 texture: decoding it a second time would go past it.
    let policy = FilePolicy {
        texture_budget_texels: 16,
        ..FilePolicy::default()
    };
    let (report, mut ctx) = load(&dir, &obj, &policy);
    let report = report.unwrap();
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    let scene = ctx.end_scene().unwrap();
    assert_eq!(scene.parts().textures.len(), 1);
    let ids: Vec<Option<u32>> = scene.parts().materials.iter().map(|m| m.texture).collect();
    assert_eq!(ids, vec![Some(0); 3]);
}

#[test]
fn textures_past_the_limit_or_the_budget_are_skipped_with_a_warning() {
    let dir = scratch("budget");
    for name in ["a", "b", "c"] {
        std::fs::write(
            dir.join(format!("{name}.jpg")),
            image_bytes(8, 8, image::ImageFormat::Jpeg),
        )
        .unwrap();
    }
    std::fs::write(
        dir.join("m.mtl"),
        "newmtl a\nmap_Kd a.jpg\nnewmtl b\nmap_Kd b.jpg\nnewmtl c\nmap_Kd c.jpg\n",
    )
    .unwrap();
    let obj = format!("mtllib m.mtl\n{QUAD}usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 4/4\nusemtl c\nf 1/1 2/2 4/4\n");
    let policy = FilePolicy {
        texture_budget_texels: 2 * 64,
        ..FilePolicy::default()
    };
    let (report, mut ctx) = load(&dir, &obj, &policy);
    let warnings: Vec<String> = report
        .unwrap()
        .warnings
        .iter()
        .map(|w| w.to_string())
        .collect();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("c.jpg (8x8) would take the textures past their budget of 128 texels"),
        "{warnings:?}"
    );
    assert_eq!(ctx.end_scene().unwrap().parts().textures.len(), 2);
    let policy = FilePolicy {
        max_texture_texels: 63,
        ..FilePolicy::default()
    };
    let (report, _) = load(&dir, &obj, &policy);
    assert_eq!(report.unwrap().warnings.len(), 3);
}

/// Applies byte edits (insert, delete, replace) at positions taken modulo the length.
fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8, Vec<u8>)]) -> Vec<u8> {
    for (pos, kind, s) in edits {
        let p = pos % (bytes.len() + 1);
        let end = (p + s.len()).min(bytes.len());
        match kind {
            0 => {
                bytes.splice(p..p, s.iter().copied());
            }
            1 => {
                bytes.drain(p..end);
            }
            _ => {
                bytes.splice(p..end, s.iter().copied());
            }
        }
    }
    bytes
}

fn edits() -> impl Strategy<Value = Vec<(usize, u8, Vec<u8>)>> {
    prop::collection::vec(
        (
            0usize..4000,
            0u8..3,
            prop::collection::vec(any::<u8>(), 1..4),
        ),
        1..8,
    )
}

const NFF: &str = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 16 12\nb 0 0 0\nl 1 1 1\nf 1 0 0 0.5 0.5 10 0.5 1.5\ns 0 0 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\nc 0 0 0 1 0 1 0 0.5\n";
const MTL: &str = "newmtl a\nKa 0.1 0.1 0.1\nKd 1 0.5 0\nKs 0.5 0.5 0.5\nNs 30\nNi 1.5\nd 0.8\nillum 7\nmap_Kd t.png\nnewmtl b\nKd 0 0 1\nTr 0.2\nmap_Kd -clamp on t.jpg\n";

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// NFF bytes mutated at random (not only printable text): decoded and loaded, or an
    /// error at a location; never a panic.
    #[test]
    fn mutated_nff_bytes_fail_cleanly(edits in edits()) {
        let bytes = mutate(NFF.as_bytes().to_vec(), &edits);
        let mut ctx = Context::with_size(8, 8).unwrap();
        let loaded = srt_io::decode_text("m.nff", &bytes, true)
            .and_then(|text| srt_io::load_nff("m.nff", &text, Default::default(), &mut ctx));
        if let Err(e) = loaded {
            prop_assert!(e.to_string().starts_with("m.nff:"), "{e}");
            prop_assert!(e.loc.line >= 1 && e.loc.column >= 1);
        }
    }

    /// OBJ, MTL and texture bytes mutated together: the OBJ loads (with warnings for what is
    /// not usable) or fails at a location in the OBJ or the MTL; never a panic.
    #[test]
    fn mutated_obj_mtl_and_textures_fail_cleanly(
        obj_edits in edits(),
        mtl_edits in edits(),
        png_edits in edits(),
        jpg_edits in edits(),
    ) {
        let dir = scratch("fuzz");
        std::fs::write(dir.join("t.png"), mutate(image_bytes(5, 3, image::ImageFormat::Png), &png_edits)).unwrap();
        std::fs::write(dir.join("t.jpg"), mutate(image_bytes(5, 3, image::ImageFormat::Jpeg), &jpg_edits)).unwrap();
        std::fs::write(dir.join("m.mtl"), mutate(MTL.as_bytes().to_vec(), &mtl_edits)).unwrap();
        let obj = format!("mtllib m.mtl\n{QUAD}vn 0 0 1\nusemtl a\nf 1/1/1 2/2/1 3/3/1\ns 1\nusemtl b\nf -4/-4 -3/-3 -2/-2 -1/-1\n");
        let bytes = mutate(obj.into_bytes(), &obj_edits);
        let path = dir.join("scene.obj");
        let policy = FilePolicy::sandboxed_to(&path);
        let mut ctx = Context::with_size(8, 8).unwrap();
        let name = path.display().to_string();
        let loaded = srt_io::decode_text(&name, &bytes, true)
            .and_then(|text| srt_io::load_obj_with(&path, &text, Default::default(), &policy, &mut ctx));
        if let Err(e) = loaded {
            let shown = e.to_string();
            prop_assert!(shown.starts_with(&name) || shown.starts_with(&dir.join("m.mtl").display().to_string()), "{shown}");
        }
    }
}
