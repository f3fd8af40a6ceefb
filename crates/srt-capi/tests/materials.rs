//! The material calls beyond GL's from C: a Phong highlight with an exponent above 128 and a
//! coloured glass filter give the same bytes as the Rust API's scene, and the calls check
//! their arguments.

mod common;

use common::{cc, include_dir, lib_dir, precision_flags};
use srt_api::{ApiResult, Context};
use srt_core::material::SpecularModel;
use srt_core::math::{Rgba, Vec3, Vec4};
use std::process::Command;

const PROGRAM: &str = r#"
#include <stdio.h>
#include "srt.h"

static int failures = 0;

static void expect(int got, int want, const char *what)
{
    if (got != want) {
        fprintf(stderr, "%s: got 0x%x, want 0x%x\n", what, got, want);
        failures++;
    }
}

static void floor_square(srtReal half, srtReal z)
{
    srtVector3 v[4];
    v[0].x = -half; v[0].y = -half; v[0].z = z;
    v[1].x = half;  v[1].y = -half; v[1].z = z;
    v[2].x = half;  v[2].y = half;  v[2].z = z;
    v[3].x = -half; v[3].y = half;  v[3].z = z;
    srtCreatePolygon(v, 4);
}

int main(int argc, char **argv)
{
    if (argc != 3) return 2;
    srtCreateWindow(33, 33, "materials");
    srtPerspective(40, 1, 0.1);

    /* A Phong highlight, exponent 300, on a floor. */
    srtLookAt(-1, -1, 2, 0, 0, 0, 0, 0, 1);
    srtBeginScene();
    srtLightPosition3(1, 1, 2);
    srtLightDiffuse4(0, 0, 0, 1);
    srtLightSpecular4(1, 1, 1, 1);
    srtMatAmbient4(0, 0, 0, 1);
    srtMatDiffuse4(0, 0, 0, 1);
    srtMatSpecular4(0.9, 0.9, 0.9, 1);
    srtMatShininess(300);
    expect(srtGetError(), SRT_INVALID_VALUE, "srtMatShininess(300), GL's limit");
    srtMatSpecularModel(12345);
    expect(srtGetError(), SRT_INVALID_ENUM, "srtMatSpecularModel(12345)");
    srtMatSpecularModel(SRT_PHONG);
    srtMatSpecularExponent(300);
    expect(srtGetError(), SRT_NO_ERROR, "Phong with exponent 300");
    floor_square(50, 0);
    srtEndScene();
    if (!srtSaveImage(argv[1])) return 1;

    /* Coloured glass in front of a white background. */
    srtClearColor3(1, 1, 1);
    srtLookAt(0, 0, 5, 0, 0, 0, 0, 1, 0);
    srtBeginScene();
    srtMatSpecularModel(SRT_BLINN_PHONG);
    srtMatSpecular4(0, 0, 0, 1);
    srtMatTransmission(0.5);
    srtMatFilter3(1, -0.5, 0.25);
    expect(srtGetError(), SRT_INVALID_VALUE, "srtMatFilter3 with a negative channel");
    srtMatFilter3(1, 0.5, 0.25);
    floor_square(1, 0);
    srtEndScene();
    if (!srtSaveImage(argv[2])) return 1;
    expect(srtGetError(), SRT_NO_ERROR, "the end");
    if (failures == 0) printf("material checks passed\n");
    return failures != 0;
}
"#;

fn square(ctx: &mut Context, half: f64, z: f64) -> ApiResult {
    let (h, z) = (half as srt_core::math::Real, z as srt_core::math::Real);
    ctx.create_polygon(&[
        Vec3::new(-h, -h, z),
        Vec3::new(h, -h, z),
        Vec3::new(h, h, z),
        Vec3::new(-h, h, z),
    ])
}

/// The C program's two scenes through the Rust API, as PNG bytes.
fn rust_pngs() -> ApiResult<(Vec<u8>, Vec<u8>)> {
    let black = Rgba::new(0.0, 0.0, 0.0, 1.0);
    let mut ctx = Context::with_size(33, 33)?;
    ctx.perspective(40.0, 1.0, 0.1)?;
    ctx.look_at(Vec3::new(-1.0, -1.0, 2.0), Vec3::ZERO, Vec3::Z)?;
    ctx.begin_scene()?;
    ctx.light_position(Vec4::new(1.0, 1.0, 2.0, 1.0))?;
    ctx.light_diffuse(black)?;
    ctx.light_specular(Rgba::ONE)?;
    ctx.mat_ambient(black)?;
    ctx.mat_diffuse(black)?;
    ctx.mat_specular(Rgba::new(0.9, 0.9, 0.9, 1.0))?;
    ctx.mat_specular_model(SpecularModel::Phong)?;
    ctx.mat_specular_exponent(300.0)?;
    square(&mut ctx, 50.0, 0.0)?;
    ctx.end_scene()?;
    let png = |ctx: &mut Context| -> ApiResult<Vec<u8>> {
        Ok(ctx.render()?.image.encode_png(Default::default()).unwrap())
    };
    let highlight = png(&mut ctx)?;
    ctx.clear_color(Rgba::ONE)?;
    ctx.look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y)?;
    ctx.begin_scene()?;
    ctx.mat_specular_model(SpecularModel::BlinnPhong)?;
    ctx.mat_specular(black)?;
    ctx.mat_transmission(0.5)?;
    ctx.mat_filter(Vec3::new(1.0, 0.5, 0.25))?;
    square(&mut ctx, 1.0, 0.0)?;
    ctx.end_scene()?;
    Ok((highlight, png(&mut ctx)?))
}

#[test]
fn phong_and_filter_calls_from_c_match_the_rust_api() {
    let dir = common::out_dir("materials");
    let src = dir.join("materials.c");
    std::fs::write(&src, PROGRAM).unwrap();
    let exe = dir.join("materials");
    let out = Command::new(cc())
        .args(["-std=c89", "-Wall", "-Wextra", "-pedantic", "-Werror"])
        .args(precision_flags())
        .arg("-I")
        .arg(include_dir())
        .arg(&src)
        .arg("-o")
        .arg(&exe)
        .arg(lib_dir().join("libsrt.a"))
        .args(["-lpthread", "-ldl", "-lm"])
        .output()
        .expect("a C compiler (cc) runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (dir.join("highlight.png"), dir.join("glass.png"));
    let run = Command::new(&exe)
        .arg(&a)
        .arg(&b)
        .env("SRT_HEADLESS", "1")
        .output()
        .unwrap();
    assert!(
        run.status.success() && String::from_utf8_lossy(&run.stdout).contains("passed"),
        "{}{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    let (highlight, glass) = rust_pngs().unwrap();
    assert!(
        std::fs::read(&a).unwrap() == highlight,
        "the Phong image differs"
    );
    assert!(
        std::fs::read(&b).unwrap() == glass,
        "the filtered image differs"
    );
    // And the filter had its effect (untinted glass would be grey).
    assert_eq!(
        centre_rgb(&glass),
        [128, 64, 32],
        "half of white through (1, 0.5, 0.25)"
    );
}

/// The centre pixel's RGB of a 33×33 RGB PNG.
fn centre_rgb(png_bytes: &[u8]) -> Vec<u8> {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    let centre = (16 * 33 + 16) * 3;
    buf[centre..centre + 3].to_vec()
}
