//! `cargo bench -p srt2d`: srt2d against parry2d (f64) in the same run: 1,000 rays against a
//! 16-gon, and 1,000 rays against a world of 1,000 random segments.

use divan::black_box;
use glam::DVec2;
use parry2d_f64::math::Vector as PVec;
use parry2d_f64::query::{Ray as PRay, RayCast};
use parry2d_f64::shape::{ConvexPolygon, Polyline};
use srt2d::{Polygon, Ray2, RayCast2, Segment, Shape2, World};

fn main() {
    divan::main();
}

fn hash(i: u64) -> f64 {
    let mut z = i.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn rays(n: u64, spread: f64) -> Vec<Ray2> {
    (0..n)
        .map(|i| {
            let o = DVec2::new(hash(4 * i) - 0.5, hash(4 * i + 1) - 0.5) * spread;
            let a = hash(4 * i + 2) * std::f64::consts::TAU;
            Ray2::new(o, DVec2::new(a.cos(), a.sin()))
        })
        .collect()
}

fn sixteen_gon() -> Vec<DVec2> {
    (0..16)
        .map(|i| {
            let a = i as f64 / 16.0 * std::f64::consts::TAU;
            DVec2::new(a.cos(), a.sin()) * 2.0
        })
        .collect()
}

#[divan::bench]
fn polygon16_srt2d(b: divan::Bencher) {
    let poly = Polygon::new(&sixteen_gon()).unwrap();
    let rays = rays(1000, 10.0);
    b.counter(divan::counter::ItemsCount::new(rays.len()))
        .bench(|| rays.iter().filter_map(|r| poly.cast(black_box(r))).count());
}

#[divan::bench]
fn polygon16_parry2d(b: divan::Bencher) {
    let pts: Vec<PVec> = sixteen_gon().iter().map(|v| PVec::new(v.x, v.y)).collect();
    let poly = ConvexPolygon::from_convex_polyline(pts).unwrap();
    let rays: Vec<PRay> = rays(1000, 10.0)
        .iter()
        .map(|r| {
            PRay::new(
                PVec::new(r.origin.x, r.origin.y),
                PVec::new(r.dir.x, r.dir.y),
            )
        })
        .collect();
    b.counter(divan::counter::ItemsCount::new(rays.len()))
        .bench(|| {
            rays.iter()
                .filter_map(|r| poly.cast_local_ray_and_get_normal(black_box(r), f64::MAX, true))
                .count()
        });
}

fn segments() -> Vec<(DVec2, DVec2)> {
    (0..1000u64)
        .map(|i| {
            let c = DVec2::new(hash(7 * i + 100), hash(7 * i + 101)) * 100.0;
            let a = hash(7 * i + 102) * std::f64::consts::TAU;
            let d = DVec2::new(a.cos(), a.sin()) * (0.5 + 2.0 * hash(7 * i + 103));
            (c - d, c + d)
        })
        .collect()
}

#[divan::bench]
fn world1000_srt2d(b: divan::Bencher) {
    let world = World::new(
        segments()
            .iter()
            .map(|&(a, c)| Shape2::Segment(Segment::new(a, c).unwrap()))
            .collect(),
    );
    let rays: Vec<Ray2> = rays(1000, 100.0)
        .iter()
        .map(|r| Ray2::new(r.origin + DVec2::splat(50.0), r.dir))
        .collect();
    b.counter(divan::counter::ItemsCount::new(rays.len()))
        .bench(|| {
            rays.iter()
                .filter_map(|r| world.cast_closest(black_box(r), f64::INFINITY))
                .count()
        });
}

#[divan::bench]
fn world1000_parry2d(b: divan::Bencher) {
    let segs = segments();
    let vertices: Vec<PVec> = segs
        .iter()
        .flat_map(|&(a, c)| [PVec::new(a.x, a.y), PVec::new(c.x, c.y)])
        .collect();
    let indices: Vec<[u32; 2]> = (0..segs.len() as u32).map(|i| [2 * i, 2 * i + 1]).collect();
    let polyline = Polyline::new(vertices, Some(indices));
    let rays: Vec<PRay> = rays(1000, 100.0)
        .iter()
        .map(|r| {
            PRay::new(
                PVec::new(r.origin.x + 50.0, r.origin.y + 50.0),
                PVec::new(r.dir.x, r.dir.y),
            )
        })
        .collect();
    b.counter(divan::counter::ItemsCount::new(rays.len()))
        .bench(|| {
            rays.iter()
                .filter_map(|r| {
                    polyline.cast_local_ray_and_get_normal(black_box(r), f64::MAX, true)
                })
                .count()
        });
}
