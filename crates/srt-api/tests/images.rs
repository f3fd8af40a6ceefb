//! Whole images: the seed program's framing, determinism across thread counts and sampling
//! modes, scale invariance (no shadow acne), and no NaN anywhere.

use srt_api::{demo, Context, MatrixMode, SuperSamplingMode};
use srt_core::image::{Image, PngOptions};
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

fn assert_finite(img: &Image) {
    assert!(
        img.pixels().iter().flatten().all(|v| v.is_finite()),
        "NaN or infinity in the image"
    );
}

fn hash(img: &Image) -> u64 {
    let mut h = DefaultHasher::new();
    img.encode_png(PngOptions {
        alpha: true,
        srgb: false,
    })
    .unwrap()
    .hash(&mut h);
    h.finish()
}

#[test]
fn seed_program_frames_the_red_sphere() {
    let mut ctx = Context::with_size(800, 600).unwrap();
    demo::seed(&mut ctx).unwrap();
    let img = ctx.render().unwrap().image;
    assert_finite(&img);
    let clear = [0.05f32, 0.05, 0.05];
    let is_clear = |x: u32, y: u32| {
        img.pixel(x, y)[..3]
            .iter()
            .zip(clear)
            .all(|(a, b)| (a - b).abs() < 1e-6)
    };
    assert!(
        is_clear(0, 0) && is_clear(799, 0),
        "top corners show the clear colour"
    );
    // The centre (489, 368), rows counted from the top, is on the sphere and red dominates.
    let c = img.pixel(489, 368);
    assert!(!is_clear(489, 368) && c[0] > c[1] && c[0] > c[2], "{c:?}");
    // Its extent along row 368 and column 489: about 52 pixels of radius.
    let row: Vec<u32> = (0..800).filter(|&x| !is_clear(x, 368)).collect();
    let col: Vec<u32> = (0..600).filter(|&y| !is_clear(489, y)).collect();
    let (x0, x1) = (*row.first().unwrap(), *row.last().unwrap());
    let (y0, y1) = (*col.first().unwrap(), *col.last().unwrap());
    let (cx, cy) = ((x0 + x1) as f64 / 2.0, (y0 + y1) as f64 / 2.0);
    let (rx, ry) = ((x1 - x0 + 1) as f64 / 2.0, (y1 - y0 + 1) as f64 / 2.0);
    assert!(
        (cx - 489.0).abs() <= 1.5 && (cy - 368.0).abs() <= 1.5,
        "centre ({cx}, {cy})"
    );
    assert!(
        (rx - 52.0).abs() <= 2.0 && (ry - 52.0).abs() <= 2.5,
        "radius ({rx}, {ry})"
    );
}

#[test]
fn image_is_identical_for_1_2_and_7_threads_in_every_sampling_mode() {
    let modes = [
        None,
        Some(SuperSamplingMode::Grid),
        Some(SuperSamplingMode::Jittered { seed: 99 }),
        Some(SuperSamplingMode::Adaptive { threshold: 0.1 }),
    ];
    for mode in modes {
        let mut hashes = Vec::new();
        for threads in [1, 2, 7] {
            let mut ctx = Context::with_size(96, 72).unwrap();
            demo::original_demo(&mut ctx).unwrap();
            match mode {
                None => ctx.super_sampling_enabled(false).unwrap(),
                Some(m) => ctx.super_sampling_mode(m).unwrap(),
            }
            ctx.threads(threads).unwrap();
            let img = ctx.render().unwrap().image;
            assert_finite(&img);
            hashes.push(hash(&img));
        }
        assert!(
            hashes.windows(2).all(|w| w[0] == w[1]),
            "{mode:?}: {hashes:?}"
        );
    }
}

#[test]
fn sampling_modes_differ_and_jitter_depends_on_the_seed() {
    let render = |mode: Option<SuperSamplingMode>| {
        let mut ctx = Context::with_size(64, 48).unwrap();
        demo::original_demo(&mut ctx).unwrap();
        match mode {
            None => ctx.super_sampling_enabled(false).unwrap(),
            Some(m) => ctx.super_sampling_mode(m).unwrap(),
        }
        hash(&ctx.render().unwrap().image)
    };
    let single = render(None);
    let grid = render(Some(SuperSamplingMode::Grid));
    let j1 = render(Some(SuperSamplingMode::Jittered { seed: 1 }));
    let j2 = render(Some(SuperSamplingMode::Jittered { seed: 2 }));
    assert_ne!(single, grid);
    assert_ne!(grid, j1);
    assert_ne!(j1, j2);
    // Adaptive super samples where neighbours differ: with threshold 0 that is most pixels, so
    // the image changes; above 3 (the largest possible difference) no pixel is, and the image
    // is exactly the one-sample image.
    let adaptive_all = render(Some(SuperSamplingMode::Adaptive { threshold: 0.0 }));
    assert_ne!(adaptive_all, single);
    let adaptive_none = render(Some(SuperSamplingMode::Adaptive { threshold: 3.5 }));
    assert_eq!(adaptive_none, single);
}

/// The original demo with every length multiplied by `s`, through the modelview and the
/// camera pose (and the near plane, which is a length too).
fn scaled_demo(s: Real) -> Image {
    let mut ctx = Context::with_size(200, 150).unwrap();
    ctx.perspective(45.0, 4.0 / 3.0, s).unwrap();
    ctx.clear_color(Rgba::new(0.05, 0.05, 0.05, 1.0)).unwrap();
    ctx.begin_scene().unwrap();
    ctx.matrix_mode(MatrixMode::Projection).unwrap();
    ctx.translate(0.0, 0.0, 4.5 * s).unwrap();
    ctx.matrix_mode(MatrixMode::ModelView).unwrap();
    ctx.scale(s, s, s).unwrap();
    ctx.light_ambient(Rgba::new(0.065, 0.065, 0.065, 0.15))
        .unwrap();
    ctx.light_diffuse(Rgba::new(0.5, 0.5, 0.5, 1.0)).unwrap();
    ctx.light_specular(Rgba::new(0.25, 0.25, 0.25, 0.85))
        .unwrap();
    ctx.light_position(Vec4::new(-1.0, 1.1, -0.75, 1.0))
        .unwrap();
    ctx.mat_reflectivity(0.3).unwrap();
    ctx.create_polygon(&[
        Vec3::new(-4.0, -1.5, 1.0),
        Vec3::new(4.0, -1.5, 1.0),
        Vec3::new(4.0, -1.5, -18.0),
        Vec3::new(-4.0, -1.5, -18.0),
    ])
    .unwrap();
    ctx.mat_specular(Rgba::new(0.3, 0.3, 0.3, 1.0)).unwrap();
    ctx.mat_shininess(20.0).unwrap();
    ctx.create_sphere(Vec3::new(1.1, -0.85, -4.5), 0.65)
        .unwrap();
    ctx.mat_transmission(0.9).unwrap();
    ctx.mat_refraction(1.3).unwrap();
    ctx.create_sphere(Vec3::new(-0.05, -0.55, -2.5), 0.95)
        .unwrap();
    ctx.mat_transmission(0.0).unwrap();
    let turn = srt_core::math::Mat4::from_rotation_y((-20.0 as Real).to_radians()).to_cols_array();
    ctx.create_box(
        Vec3::new(0.65, -1.15, -1.05),
        Vec3::splat(0.35),
        Some(&turn),
    )
    .unwrap();
    ctx.end_scene().unwrap();
    ctx.render().unwrap().image
}

#[test]
fn no_shadow_acne_at_any_scale() {
    let reference = scaled_demo(1.0);
    assert_finite(&reference);
    let reference_bytes = reference.to_rgba8(false);
    for s in [1e-3, 1e4] {
        let img = scaled_demo(s);
        assert_finite(&img);
        let bytes = img.to_rgba8(false);
        let off = reference_bytes
            .iter()
            .zip(&bytes)
            .filter(|(a, b)| a.abs_diff(**b) > 2)
            .count();
        // A handful of pixels may round differently at silhouettes; acne would be thousands.
        assert!(
            off <= reference_bytes.len() / 1000,
            "scale {s}: {off} channel values differ by more than 2/255"
        );
    }
}
