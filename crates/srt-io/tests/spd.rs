//! The five SPD scenes against the SPD's own reference images: the same coverage (background
//! versus objects) within 4% of the pixels, and the same picture within an RMSE bound per
//! scene. Four of them ship in the repository's `scenes/`; gears (1.3 MB) is read from
//! ../shared/data/spd, and skipped with a message on the terminal (not the captured output)
//! when that is absent, as in a user's clone.
//!
//! Coverage here is geometric, not a colour guess: a pixel is covered when its centre ray
//! reaches an opaque object, directly or through glass along the refracted path (the reference
//! images show the plain background wherever glass shows the sky). In the reference a pixel is
//! covered when it is not the background colour. A diff image is written to target/tmp for
//! every scene. The budget is 4%: mount's glass spheres differ on about 3% (their rims, where
//! the reference shows reflections at grazing angles, as a Fresnel term would, and SRT's
//! straight refraction sees the sky); the others on 0 to 2% (balls 0.00, gears 1.51, teapot
//! 0.33, tetra 2.04 with the edge-to-edge view angle).

use srt_api::Context;
use srt_core::math::{Ray, Real, OFFSET_RELATIVE};
use srt_core::render::{reflect, refract};
use srt_core::scene::Scene;
use std::path::PathBuf;

/// The reference image as 8-bit RGB, with its size.
fn reference(dir: &std::path::Path, name: &str) -> (Vec<u8>, u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(dir.join(format!("{name}.reference.png"))).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert!(channels >= 3 && info.bit_depth == png::BitDepth::Eight);
    let rgb = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (rgb, info.width, info.height)
}

/// The folder holding `name`.nff and its reference: the repository's scenes/, else
/// ../shared/data/spd.
fn spd_dir(name: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    [
        root.join("../../scenes"),
        root.join("../../../shared/data/spd"),
    ]
    .into_iter()
    .find(|d| d.join(format!("{name}.nff")).is_file())
}

/// Whether a ray sees an opaque object, directly or through glass along the refracted path
/// (the reflected one under total internal reflection), depth 5 as the SPD's.
fn sees_opaque(scene: &Scene, ray: Ray, depth: u32) -> bool {
    let Some((id, t)) = scene.intersect(&ray, 0.0, Real::INFINITY) else {
        return false;
    };
    let m = scene.material(id);
    if m.transmission <= 0.0 || depth >= 5 {
        return true;
    }
    let sp = scene.shapes()[id as usize].surface(&ray, t);
    let d = ray.dir.normalize();
    let entering = sp.normal.dot(d) < 0.0;
    let n = if entering { sp.normal } else { -sp.normal };
    let eta = if entering {
        1.0 / m.refraction_index
    } else {
        m.refraction_index
    };
    let eps = OFFSET_RELATIVE * (sp.point.abs().max_element() + t);
    match refract(d, n, eta) {
        None => sees_opaque(
            scene,
            Ray::new(sp.point + n * eps, reflect(d, n)),
            depth + 1,
        ),
        Some(dir) => sees_opaque(scene, Ray::new(sp.point - n * eps, dir), depth + 1),
    }
}

#[test]
fn spd_scenes_cover_what_the_reference_images_cover() {
    for name in ["balls", "gears", "mount", "teapot", "tetra"] {
        let Some(dir) = spd_dir(name) else {
            // Written to the terminal directly: the test harness would hide an eprintln.
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "skipped: the SPD scene {name} (not in scenes/ and ../shared/data/spd is not here)"
            );
            continue;
        };
        let text = std::fs::read_to_string(dir.join(format!("{name}.nff"))).unwrap();
        let mut ctx = Context::default();
        let report = srt_io::load_nff(name, &text, Default::default(), &mut ctx).unwrap();
        let scene = ctx.end_scene().unwrap();
        let (w, h) = report.size;
        let (buf, rw, rh) = reference(&dir, name);
        assert_eq!(
            (rw, rh),
            (w, h),
            "{name}: the reference is the scene's resolution"
        );
        let channels = 3;
        let bg = scene.parts().background;
        let bg8 = [bg.x, bg.y, bg.z].map(|v| (v * 255.0).round() as i32);
        let rays = scene.camera().ray_generator(w, h).unwrap();
        let mut mismatched = 0;
        // The diff image: red where only we see an object, green where only the reference does.
        let mut diff = vec![0u8; (w * h * 3) as usize];
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize * channels;
                let reference = (0..3).any(|c| (buf[i + c] as i32 - bg8[c]).abs() > 3);
                let ours = sees_opaque(&scene, rays.ray(x as Real + 0.5, y as Real + 0.5), 1);
                mismatched += usize::from(reference != ours);
                let o = (y * w + x) as usize * 3;
                diff[o..o + 3].copy_from_slice(&match (ours, reference) {
                    (true, false) => [255, 0, 0],
                    (false, true) => [0, 255, 0],
                    (true, true) => [110, 110, 110],
                    (false, false) => [30, 30, 30],
                });
            }
        }
        let diff_path = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("spd-{name}-coverage-diff.png"));
        let mut enc = png::Encoder::new(std::fs::File::create(&diff_path).unwrap(), w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.write_header().unwrap().write_image_data(&diff).unwrap();
        let fraction = mismatched as f64 / (w * h) as f64;
        eprintln!(
            "{name}: coverage differs from the reference on {:.2}% of pixels",
            100.0 * fraction
        );
        assert!(
            fraction < 0.04,
            "{name}: coverage differs on {:.2}% of the pixels; see {}",
            100.0 * fraction,
            diff_path.display()
        );
    }
}

/// The root-mean-square difference of two 8-bit RGB images, on a 0..1 scale (ImageMagick's
/// `compare -metric RMSE`, normalised).
fn rmse(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let sum: f64 = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| ((x as f64 - y as f64) / 255.0).powi(2))
        .sum();
    (sum / a.len() as f64).sqrt()
}

/// `srt render X.nff` without super sampling against the SPD's reference image of X, which
/// POV-Ray rendered from the SPD generators' own POV output. The bounds are those of the issue
/// "NFF as the SPD draws it", a little above what SRT measures (0.140, 0.087, 0.039, 0.027,
/// 0.064); POV-Ray 3.7 on the SPD's POV files, also without anti-aliasing, is at 0.085, 0.064,
/// 0.039, 0.028 and 0.064. Before the SPD's mapping (the readme's light intensity, ambient,
/// Blinn highlights, untinted glass) SRT was at 0.223, 0.200, 0.154, 0.131 and 0.096. What
/// remains on balls and gears is what NFF does not carry (the balls floor's ambient, the gears
/// floor's highlight weight).
#[test]
fn spd_scenes_look_like_the_reference_images() {
    let bounds = [
        ("balls", 0.15),
        ("gears", 0.10),
        ("mount", 0.05),
        ("teapot", 0.035),
        ("tetra", 0.07),
    ];
    let mut failures = Vec::new();
    for (name, bound) in bounds {
        let Some(dir) = spd_dir(name) else {
            // Written to the terminal directly: the test harness would hide an eprintln.
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr(),
                "skipped: the SPD reference image of {name} (not in scenes/ and ../shared/data/spd is not here)"
            );
            continue;
        };
        let text = std::fs::read_to_string(dir.join(format!("{name}.nff"))).unwrap();
        let mut ctx = Context::default();
        srt_io::load_nff(name, &text, Default::default(), &mut ctx).unwrap();
        ctx.end_scene().unwrap();
        let image = ctx.render().unwrap().image;
        let ours: Vec<u8> = image
            .to_rgba8(false)
            .chunks(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        let (theirs, w, h) = reference(&dir, name);
        assert_eq!((image.width(), image.height()), (w, h), "{name}");
        let e = rmse(&ours, &theirs);
        eprintln!("{name}: RMSE {e:.4} against the reference (at most {bound})");
        if e > bound {
            let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("spd-{name}.png"));
            image.write_png(&path, Default::default()).unwrap();
            failures.push(format!(
                "{name}: {e:.4} > {bound} (image: {})",
                path.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
