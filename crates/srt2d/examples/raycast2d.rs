//! Draws a concave polygon, a fan of rays cast at it, their contact points (light green) and
//! the edge normals there (purple) to `raycast2d.png`:
//! `cargo run --example raycast2d -p srt2d [-- OUT.png]`.

use glam::DVec2;
use srt2d::{Polygon, Ray2, RayCast2};

const W: usize = 640;
const H: usize = 480;

struct Canvas {
    rgb: Vec<u8>,
}

impl Canvas {
    fn plot(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < W && (y as usize) < H {
            let i = 3 * (y as usize * W + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    /// A line from `a` to `b` in pixels, one sample per pixel step.
    fn line(&mut self, a: DVec2, b: DVec2, c: [u8; 3]) {
        let steps = (b - a).abs().max_element().ceil().max(1.0) as i64;
        for k in 0..=steps {
            let p = a + (b - a) * (k as f64 / steps as f64);
            self.plot(p.x.round() as i64, p.y.round() as i64, c);
        }
    }

    fn disc(&mut self, p: DVec2, r: f64, c: [u8; 3]) {
        let ri = r.ceil() as i64;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if ((dx * dx + dy * dy) as f64) <= r * r {
                    self.plot(p.x.round() as i64 + dx, p.y.round() as i64 + dy, c);
                }
            }
        }
    }
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "raycast2d.png".into());
    // World units to pixels: y up in the world, down in the image.
    let to_px = |p: DVec2| DVec2::new(W as f64 / 2.0 + p.x * 40.0, H as f64 / 2.0 - p.y * 40.0);
    // A concave "C" with a collinear run along its back, clockwise (the winding is detected).
    let outline: Vec<DVec2> = [
        (-3.0, -3.0),
        (-3.0, 3.0),
        (3.0, 3.0),
        (3.0, 1.5),
        (-1.0, 1.5),
        (-1.0, -1.5),
        (3.0, -1.5),
        (3.0, -3.0),
        (0.0, -3.0),
    ]
    .iter()
    .map(|&(x, y)| DVec2::new(x, y))
    .collect();
    let polygon = Polygon::new(&outline).expect("the outline is a simple polygon");
    let mut canvas = Canvas {
        rgb: vec![24; W * H * 3],
    };
    let eye = DVec2::new(6.5, 0.4);
    let rays = 72;
    let mut hits = Vec::new();
    for k in 0..rays {
        let a = std::f64::consts::PI * (0.55 + 0.9 * k as f64 / (rays - 1) as f64);
        let ray = Ray2::new(eye, DVec2::new(a.cos(), a.sin()));
        match polygon.cast(&ray) {
            Some(hit) => {
                canvas.line(to_px(eye), to_px(hit.point), [200, 190, 90]);
                hits.push(hit);
            }
            None => canvas.line(to_px(eye), to_px(ray.at(12.0)), [70, 70, 90]),
        }
    }
    let n = outline.len();
    for i in 0..n {
        canvas.line(
            to_px(outline[i]),
            to_px(outline[(i + 1) % n]),
            [235, 235, 235],
        );
    }
    for hit in &hits {
        canvas.line(
            to_px(hit.point),
            to_px(hit.point + hit.normal * 0.6),
            [160, 60, 220],
        );
        canvas.disc(to_px(hit.point), 2.5, [144, 238, 144]);
    }
    canvas.disc(to_px(eye), 4.0, [255, 120, 60]);
    let file = std::fs::File::create(&out).expect("can create the output file");
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), W as u32, H as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .and_then(|mut w| w.write_image_data(&canvas.rgb))
        .expect("can write the PNG");
    println!("{out}: {} of {rays} rays hit the polygon", hits.len());
}
