//! Bytes per triangle (mesh store plus BVH) and BVH build time for a triangle OBJ:
//! `cargo run --release -p srt-core --example mesh_memory -- MESH.obj`.

use srt_core::material::Material;
use srt_core::math::{Real, Transform, Vec3};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::MeshData;
use std::time::Instant;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: mesh_memory MESH.obj");
        std::process::exit(2);
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("mesh_memory: {path}: {e}");
            std::process::exit(1);
        }
    };
    let mut d = MeshData::default();
    for line in text.lines() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let c: Vec<Real> = w.filter_map(|x| x.parse().ok()).collect();
                if c.len() >= 3 {
                    d.positions.push(Vec3::new(c[0], c[1], c[2]));
                }
            }
            Some("f") => {
                let i: Vec<u32> = w
                    .filter_map(|x| x.split('/').next()?.parse::<u32>().ok()?.checked_sub(1))
                    .collect();
                for k in 1..i.len().saturating_sub(1) {
                    d.triangles.push([i[0], i[k], i[k + 1]]);
                }
            }
            _ => {}
        }
    }
    let mut parts = SceneParts::default();
    let m = parts.add_material(Material::default());
    if let Err(e) = parts.add_mesh(&Transform::IDENTITY, &d, m) {
        eprintln!("mesh_memory: {path}: {e}");
        std::process::exit(1);
    }
    let mut best = f64::INFINITY;
    let mut scene = None;
    for _ in 0..5 {
        let p = parts.clone();
        let start = Instant::now();
        let s = Scene::new(p).expect("one material");
        best = best.min(start.elapsed().as_secs_f64());
        scene = Some(s);
    }
    let scene = scene.expect("built");
    let mem = scene.memory();
    let n = scene.meshes().triangle_count().max(1) as f64;
    println!(
        "{path}: {} triangles, {} vertices; mesh {:.1} B/tri, BVH {:.1} B/tri ({} nodes, depth {}), total {:.1} B/tri; build (bounds + BVH) best of 5: {:.1} ms on {} threads",
        scene.meshes().triangle_count(),
        d.positions.len(),
        mem.meshes as f64 / n,
        mem.bvh as f64 / n,
        scene.bvh_nodes(),
        scene.bvh_depth(),
        (mem.meshes + mem.bvh + mem.shapes) as f64 / n,
        best * 1e3,
        rayon::current_num_threads()
    );
}
