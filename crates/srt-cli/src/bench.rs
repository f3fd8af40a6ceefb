//! `srt bench MESH.obj`: raw ray throughput of the scene's intersection queries on a mesh, with
//! the workloads, camera and random rays of `shared/bench/embree_bench.c`, so that its output
//! lines up with `shared/bench/embree.sh MESH.obj` run beside it on the same machine.
//!
//! The workloads (each timed over `--runs` passes after 2 warm-up passes; median and best):
//!
//! - `build`: [`Scene::new`] over the loaded parts (`--build-runs` times), and the bytes the
//!   scene and its acceleration structure hold per triangle.
//! - `primary`: one coherent camera ray per pixel, closest hit, in 8×8 pixel tiles (the rays are
//!   made inside the timed loop, as embree_bench's `primary1` does).
//! - `shadow`: an any-hit ray from each primary hit (offset `1e-4·radius` along the normal turned
//!   towards the eye) to a point light at `eye + radius·(up + right)`, ending at the light.
//! - `diffuse`: a closest-hit ray from each primary hit, cosine-distributed about that normal.
//! - `random`: `--random` rays with origins uniform in the bounds and directions uniform on the
//!   sphere, closest hit; `random-occluded`: the same rays, any hit.
//!
//! Secondary and random rays are made before the timing, in blocks of 256 per work item. The
//! camera: it looks at the bounds' centre from direction (0.35, 0.25, 1), with a 40° vertical
//! field of view, at 0.9 times the distance at which the bounding sphere would just fill that
//! field (`radius / sin(fov/2) · 0.9`, embree_bench's formula: the sphere overfills it a little,
//! the mesh inside it usually does not); `--eye`, `--target` and `--fov` override that. The random numbers are embree_bench's splitmix64 stream (seed 12345),
//! drawn by index (counter-based), so every ray is the same for any thread count.

use crate::{safety, Failure};
use clap::{Args, ValueEnum};
use rayon::prelude::*;
use srt_core::math::{Aabb, Ray, Real, Vec3};
use srt_core::scene::Scene;
use srt_core::shape::Shape;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The options of `srt bench`.
#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// The mesh: a Wavefront OBJ file.
    mesh: PathBuf,
    /// Image size of the camera workloads, WIDTHxHEIGHT.
    #[arg(long, value_parser = crate::parse_size, default_value = "1024x1024")]
    size: (u32, u32),
    /// Threads that trace and build (default: all cores).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=1024))]
    threads: u16,
    /// Timed passes per workload, after 2 warm-up passes; the median is reported.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1000))]
    runs: u32,
    /// Timed scene builds (no warm-up); the median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
    build_runs: u32,
    /// Number of random rays (embree_bench's -r).
    #[arg(long, default_value_t = 1 << 20, value_parser = clap::value_parser!(u64).range(1..=1 << 28))]
    random: u64,
    /// Only these workloads, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    only: Vec<Workload>,
    /// Camera position X,Y,Z instead of the default framing.
    #[arg(long, value_parser = crate::parse_vec3, allow_hyphen_values = true)]
    eye: Option<[f64; 3]>,
    /// Point looked at, X,Y,Z, instead of the bounds' centre.
    #[arg(long, value_parser = crate::parse_vec3, allow_hyphen_values = true)]
    target: Option<[f64; 3]>,
    /// Vertical field of view in degrees.
    #[arg(long, default_value_t = 40.0, value_parser = crate::parse_fov)]
    fov: f64,
    #[command(flatten)]
    safety: safety::Safety,
}

/// One measured workload.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Workload {
    /// Scene build time and bytes per triangle.
    Build,
    /// Camera rays, closest hit.
    Primary,
    /// From each primary hit to the light, any hit.
    Shadow,
    /// From each primary hit, cosine-distributed, closest hit.
    Diffuse,
    /// Random rays in the bounds, closest hit.
    Random,
    /// The same random rays, any hit.
    RandomOccluded,
}

/// Rays per work item of the precomputed ray sets (embree_bench's `ABLK`).
const BLOCK: usize = 256;
/// The side of the pixel tiles of the primary workload.
const TILE: u32 = 8;
/// Untimed passes before the timed ones.
const WARM_UP: u32 = 2;
/// embree_bench's seed of its random number stream.
const SEED: u64 = 12345;

/// embree_bench's camera: rays leave `eye` along `normalize(w + fx·u + fy·v)`, with `fx` and
/// `fy` from -1 to 1 across the image (`fy` up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BenchCamera {
    pub eye: Vec3,
    pub target: Vec3,
    /// The unit view direction.
    pub w: Vec3,
    /// Unit right (view × world up).
    pub right: Vec3,
    /// Unit up, perpendicular to the view.
    pub up: Vec3,
    /// `right · tan(fov/2) · aspect`.
    pub u: Vec3,
    /// `up · tan(fov/2)`.
    pub v: Vec3,
    /// Half the bounds' diagonal.
    pub radius: Real,
    width: u32,
    height: u32,
}

impl BenchCamera {
    /// The camera for `bounds` and a `width`×`height` image; `eye`, `target` replace the
    /// default position and the bounds' centre; `fov_deg` is the vertical field of view.
    pub fn new(
        bounds: &Aabb,
        (width, height): (u32, u32),
        eye: Option<Vec3>,
        target: Option<Vec3>,
        fov_deg: Real,
    ) -> Result<Self, String> {
        let centre = bounds.center();
        let radius = 0.5 * (bounds.max - bounds.min).length();
        let fov = fov_deg.to_radians();
        let view_dir = Vec3::new(0.35, 0.25, 1.0).normalize();
        let world_up = Vec3::new(0.0, 1.0, 0.0);
        let eye = eye.unwrap_or(centre + view_dir * (radius / (fov / 2.0).sin() * 0.9));
        let target = target.unwrap_or(centre);
        let w = (target - eye).normalize_or_zero();
        if w == Vec3::ZERO {
            return Err("the eye is at the target: no view direction".into());
        }
        let right = w.cross(world_up).normalize_or_zero();
        if right == Vec3::ZERO || !right.is_finite() {
            return Err(
                "the view is along the up axis (0,1,0): move --eye or --target sideways".into(),
            );
        }
        let up = right.cross(w);
        let th = (fov / 2.0).tan();
        let aspect = width as Real / height as Real;
        Ok(Self {
            eye,
            target,
            w,
            right,
            up,
            u: right * (th * aspect),
            v: up * th,
            radius,
            width,
            height,
        })
    }

    /// The unit direction of the ray through the centre of pixel (`x`, `y`), row 0 at the top.
    #[inline]
    pub fn dir(&self, x: u32, y: u32) -> Vec3 {
        let fx = (x as Real + 0.5) / self.width as Real * 2.0 - 1.0;
        let fy = 1.0 - (y as Real + 0.5) / self.height as Real * 2.0;
        (self.w + self.u * fx + self.v * fy).normalize()
    }

    /// The point light of the shadow workload.
    pub fn light(&self) -> Vec3 {
        self.eye + (self.up + self.right) * self.radius
    }
}

/// The `k`-th output (from 1) of splitmix64 started at `seed`: the generator is a counter, so
/// any output can be drawn on its own, in any order, on any thread.
#[inline]
pub(crate) fn splitmix64(seed: u64, k: u64) -> u64 {
    let mut z = seed.wrapping_add(k.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// embree_bench's `rnd`: the `k`-th number of the stream, uniform in [0, 1) on 24 bits.
#[inline]
fn rnd(k: u64) -> Real {
    (splitmix64(SEED, k) >> 40) as Real * (1.0 / 16_777_216.0)
}

/// A ray of a precomputed set: origin, unit direction and the end of its interval.
#[derive(Clone, Copy, Debug)]
struct BenchRay {
    origin: Vec3,
    dir: Vec3,
    t_max: Real,
}

/// What a timed workload measured.
#[derive(Clone, Copy, Debug)]
struct Timing {
    hits: u64,
    median: Duration,
    best: Duration,
}

/// The median (the mean of the middle two for an even count) and the minimum.
fn median_and_best(mut times: Vec<Duration>) -> (Duration, Duration) {
    times.sort();
    let n = times.len();
    if n == 0 {
        return (Duration::ZERO, Duration::ZERO);
    }
    let median = if n % 2 == 1 {
        times[n / 2]
    } else {
        (times[n / 2 - 1] + times[n / 2]) / 2
    };
    (median, times[0])
}

/// Runs `pass` (which returns its hit count) `WARM_UP` times untimed, then `runs` times timed.
fn time(runs: u32, pass: impl Fn() -> u64) -> Timing {
    for _ in 0..WARM_UP {
        pass();
    }
    let mut hits = 0;
    let times = (0..runs)
        .map(|_| {
            let start = Instant::now();
            hits = pass();
            start.elapsed()
        })
        .collect();
    let (median, best) = median_and_best(times);
    Timing { hits, median, best }
}

/// The engine's name in the result lines: SRT and its `Real`.
fn engine() -> &'static str {
    if std::mem::size_of::<Real>() == 4 {
        "srt-f32"
    } else {
        "srt-f64"
    }
}

/// One result line, in embree_bench's columns (the engine column is shorter by as much as the
/// name column is longer, to fit `random-occluded`).
fn result_line(threads: usize, name: &str, rays: u64, t: &Timing) -> String {
    let med = t.median.as_secs_f64().max(1e-12);
    let best = t.best.as_secs_f64().max(1e-12);
    format!(
        "RESULT {:<9} threads={threads} {name:<15} rays={rays:>8} hit%={:>5.1}  wall median {:>8.3} ms {:>7.2} Mrays/s (best {:>7.2})",
        engine(),
        100.0 * t.hits as f64 / rays.max(1) as f64,
        med * 1e3,
        rays as f64 / med * 1e-6,
        rays as f64 / best * 1e-6,
    )
}

/// The bytes the scene holds for its geometry and BVH: shapes, mesh store and BVH, as
/// [`Scene::memory`] counts them (textures and materials are not geometry).
fn scene_bytes(scene: &Scene) -> usize {
    let m = scene.memory();
    m.shapes + m.meshes + m.bvh
}

/// `srt bench`: loads the mesh as `srt render` does, then measures and prints each workload.
pub fn run(args: BenchArgs) -> Result<(), Failure> {
    let threads = match args.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n as usize,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::render(format!("cannot start {threads} threads: {e}")))?;
    let selected = |w: Workload| args.only.is_empty() || args.only.contains(&w);

    let start = Instant::now();
    let scene = pool.install(|| load(&args))?;
    let load_secs = start.elapsed().as_secs_f64();
    let shapes = scene.shapes();
    let tris = scene.meshes().triangle_count()
        + shapes
            .iter()
            .filter(|s| matches!(s, Shape::Triangle(_)))
            .count();
    let primitives = scene.primitive_count();
    let bounds = scene.bounds();
    let name = args.mesh.display();
    if primitives == 0 || bounds.is_empty() || !bounds.min.is_finite() || !bounds.max.is_finite() {
        return Err(Failure::scene(format!(
            "{name}: no triangles to trace (the file has no faces, or only degenerate ones)"
        )));
    }
    let others = primitives - tris;
    let others = if others > 0 {
        format!(" and {others} other shapes")
    } else {
        String::new()
    };
    println!("mesh {name}: {tris} triangles{others} (load {load_secs:.2} s)");
    let (lo, hi) = (bounds.min, bounds.max);
    println!(
        "bounds ({} {} {}) - ({} {} {})",
        lo.x, lo.y, lo.z, hi.x, hi.y, hi.z
    );
    let v = |a: [f64; 3]| Vec3::new(a[0] as Real, a[1] as Real, a[2] as Real);
    let cam = BenchCamera::new(
        &bounds,
        args.size,
        args.eye.map(v),
        args.target.map(v),
        args.fov as Real,
    )
    .map_err(Failure::usage)?;
    println!(
        "camera eye ({} {} {}) target ({} {} {}) fov {} size {}x{}; {} threads, {} runs after {WARM_UP} warm-up",
        cam.eye.x, cam.eye.y, cam.eye.z, cam.target.x, cam.target.y, cam.target.z, args.fov,
        args.size.0, args.size.1, threads, args.runs
    );

    if selected(Workload::Build) {
        let times = (0..args.build_runs)
            .map(|_| {
                let parts = scene.parts().clone();
                let start = Instant::now();
                let built = pool.install(|| Scene::new(parts));
                let elapsed = start.elapsed();
                drop(built);
                elapsed
            })
            .collect();
        let (median, best) = median_and_best(times);
        let bytes = scene_bytes(&scene);
        let med = median.as_secs_f64().max(1e-12);
        println!(
            "BUILD  {:<14} threads={threads} tris={} wall median {:.1} ms (best {:.1} ms, {} reps) {:.2} Mtris/s | scene mem {:.1} MB, {:.1} bytes/tri",
            engine(),
            primitives,
            med * 1e3,
            best.as_secs_f64() * 1e3,
            args.build_runs,
            primitives as f64 / med * 1e-6,
            bytes as f64 / 1_048_576.0,
            bytes as f64 / primitives as f64,
        );
    }

    pool.install(|| workloads(&scene, &cam, &args, threads, &selected));
    Ok(())
}

/// Reads and loads the OBJ through srt-io into a context, as `srt render` does, and ends the
/// scene (building its BVH).
fn load(args: &BenchArgs) -> Result<std::sync::Arc<Scene>, Failure> {
    let path = &args.mesh;
    let name = path.display().to_string();
    let policy = args.safety.policy(path);
    let text = safety::read_scene(path, &policy).map_err(Failure::scene)?;
    match srt_io::detect_format(&text) {
        Some(srt_io::Format::Obj) => {}
        Some(srt_io::Format::Nff) => {
            return Err(Failure::scene(format!(
                "{name}: an NFF scene; srt bench measures Wavefront OBJ meshes (time NFF scenes with srt render, or shared/bench/peers.sh)"
            )))
        }
        None => {
            return Err(Failure::scene(format!(
                "{name}: not a Wavefront OBJ mesh (no v or f lines)"
            )))
        }
    }
    let mut ctx = srt_api::Context::default();
    let report = srt_io::load_obj_with(
        path,
        &text,
        srt_io::ObjOptions::default(),
        &policy,
        &mut ctx,
    )
    .map_err(Failure::scene)?;
    for w in &report.warnings {
        eprintln!("srt: {w}");
    }
    // Shapes the API refused (degenerate ones) were reported as warnings just above.
    ctx.get_error();
    ctx.end_scene().map_err(Failure::scene)
}

/// The ray workloads: prints one line per selected workload.
fn workloads(
    scene: &Scene,
    cam: &BenchCamera,
    args: &BenchArgs,
    threads: usize,
    selected: &dyn Fn(Workload) -> bool,
) {
    let (w, h) = args.size;
    let pixels = w as u64 * h as u64;
    let (tiles_x, tiles_y) = (w.div_ceil(TILE), h.div_ceil(TILE));
    let tiles = tiles_x as u64 * tiles_y as u64;

    if selected(Workload::Primary) {
        let t = time(args.runs, || {
            (0..tiles)
                .into_par_iter()
                .map(|tile| {
                    let x0 = (tile % tiles_x as u64) as u32 * TILE;
                    let y0 = (tile / tiles_x as u64) as u32 * TILE;
                    let mut hits = 0;
                    for y in y0..(y0 + TILE).min(h) {
                        for x in x0..(x0 + TILE).min(w) {
                            let ray = Ray::new(cam.eye, cam.dir(x, y));
                            hits += u64::from(scene.intersect(&ray, 0.0, Real::INFINITY).is_some());
                        }
                    }
                    hits
                })
                .sum()
        });
        println!("{}", result_line(threads, "primary", pixels, &t));
    }

    let secondary = selected(Workload::Shadow) || selected(Workload::Diffuse);
    let random = selected(Workload::Random) || selected(Workload::RandomOccluded);
    if !secondary && !random {
        return;
    }
    // The primary hits (pixel, distance, unit geometric normal), in pixel order: they place
    // the secondary rays and, by their count, where the random rays' numbers start.
    let hits: Vec<(u32, u32, Real, Vec3)> = (0..pixels)
        .into_par_iter()
        .filter_map(|p| {
            let (x, y) = ((p % w as u64) as u32, (p / w as u64) as u32);
            let ray = Ray::new(cam.eye, cam.dir(x, y));
            let (id, t) = scene.intersect(&ray, 0.0, Real::INFINITY)?;
            Some((x, y, t, scene.surface(id, &ray, t).normal.normalize()))
        })
        .collect();
    let nh = hits.len() as u64;

    if secondary {
        if hits.is_empty() {
            println!("(no primary hits: shadow and diffuse have no rays)");
        } else {
            let (shadow, diffuse) = secondary_rays(cam, &hits);
            if selected(Workload::Shadow) {
                let t = time(args.runs, || trace(scene, &shadow, true));
                println!("{}", result_line(threads, "shadow", nh, &t));
            }
            if selected(Workload::Diffuse) {
                let t = time(args.runs, || trace(scene, &diffuse, false));
                println!("{}", result_line(threads, "diffuse", nh, &t));
            }
        }
    }

    if random {
        let rays = random_rays(&scene.bounds(), nh, args.random);
        let n = rays.len() as u64;
        if selected(Workload::Random) {
            let t = time(args.runs, || trace(scene, &rays, false));
            println!("{}", result_line(threads, "random", n, &t));
        }
        if selected(Workload::RandomOccluded) {
            let t = time(args.runs, || trace(scene, &rays, true));
            println!("{}", result_line(threads, "random-occluded", n, &t));
        }
    }
}

/// Traces a ray set in blocks of [`BLOCK`] rays: any hit (`occluded`) or closest hit; returns
/// the number of rays that hit.
fn trace(scene: &Scene, rays: &[BenchRay], occluded: bool) -> u64 {
    rays.par_chunks(BLOCK)
        .map(|block| {
            let mut hits = 0;
            for r in block {
                let ray = Ray::new(r.origin, r.dir);
                let hit = if occluded {
                    scene.occluded(&ray, 0.0, r.t_max)
                } else {
                    scene.intersect(&ray, 0.0, r.t_max).is_some()
                };
                hits += u64::from(hit);
            }
            hits
        })
        .sum()
}

/// embree_bench's shadow and diffuse rays from the primary hits: the `j`-th hit's diffuse
/// direction uses the stream's numbers `2j + 1` and `2j + 2`.
fn secondary_rays(
    cam: &BenchCamera,
    hits: &[(u32, u32, Real, Vec3)],
) -> (Vec<BenchRay>, Vec<BenchRay>) {
    let light = cam.light();
    let eps = 1e-4 * cam.radius;
    hits.par_iter()
        .enumerate()
        .map(|(j, &(x, y, t, n))| {
            let d = cam.dir(x, y);
            let n = if n.dot(d) > 0.0 { -n } else { n };
            let p = cam.eye + d * t + n * eps;
            let to_light = light - p;
            let dist = to_light.length();
            let shadow = BenchRay {
                origin: p,
                dir: to_light / dist,
                t_max: dist,
            };
            let (u1, u2) = (rnd(2 * j as u64 + 1), rnd(2 * j as u64 + 2));
            let (r, phi) = (u1.sqrt(), 2.0 * std::f64::consts::PI as Real * u2);
            let a = if n.x.abs() > 0.5 {
                Vec3::new(0.0, 1.0, 0.0)
            } else {
                Vec3::new(1.0, 0.0, 0.0)
            };
            let t1 = a.cross(n).normalize();
            let t2 = n.cross(t1);
            let dir =
                (t1 * (r * phi.cos()) + t2 * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt())
                    .normalize();
            let diffuse = BenchRay {
                origin: p,
                dir,
                t_max: Real::INFINITY,
            };
            (shadow, diffuse)
        })
        .unzip()
}

/// embree_bench's random rays: ray `i` uses the stream's numbers after the `2·primary_hits`
/// that the diffuse rays drew, five each (origin x, y, z, then z and the angle of the direction).
fn random_rays(bounds: &Aabb, primary_hits: u64, n: u64) -> Vec<BenchRay> {
    let (lo, ext) = (bounds.min, bounds.max - bounds.min);
    (0..n)
        .into_par_iter()
        .map(|i| {
            let k = 2 * primary_hits + 5 * i;
            let origin = Vec3::new(
                lo.x + ext.x * rnd(k + 1),
                lo.y + ext.y * rnd(k + 2),
                lo.z + ext.z * rnd(k + 3),
            );
            let z = 2.0 * rnd(k + 4) - 1.0;
            let phi = 2.0 * std::f64::consts::PI as Real * rnd(k + 5);
            let s = (1.0 - z * z).max(0.0).sqrt();
            BenchRay {
                origin,
                dir: Vec3::new(s * phi.cos(), s * phi.sin(), z),
                t_max: Real::INFINITY,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3, tol: Real) -> bool {
        (a - b).abs().max_element() <= tol
    }

    #[test]
    fn the_default_camera_is_embree_benchs() {
        // Bounds (0,0,0)-(2,4,6): centre (1,2,3), radius sqrt(4+16+36)/2 = sqrt(14).
        let bounds = Aabb {
            min: Vec3::ZERO,
            max: Vec3::new(2.0, 4.0, 6.0),
        };
        let cam = BenchCamera::new(&bounds, (200, 100), None, None, 40.0).unwrap();
        let radius = (14.0 as Real).sqrt();
        assert!((cam.radius - radius).abs() < 1e-6);
        // eye = centre + normalize(0.35, 0.25, 1) · radius / sin(20°) · 0.9, by hand:
        // |(0.35, 0.25, 1)| = sqrt(0.1225 + 0.0625 + 1) = sqrt(1.185).
        let len = (1.185 as Real).sqrt();
        let dist = radius / (20.0 as Real).to_radians().sin() * 0.9;
        let eye = Vec3::new(
            1.0 + 0.35 / len * dist,
            2.0 + 0.25 / len * dist,
            3.0 + dist / len,
        );
        let tol = 1e-4;
        assert!(close(cam.eye, eye, tol), "{:?} vs {eye:?}", cam.eye);
        assert!(close(cam.target, Vec3::new(1.0, 2.0, 3.0), tol));
        // Looking back along the view direction; right = w × (0,1,0) = (-wz, 0, wx) normalised.
        let w = -Vec3::new(0.35, 0.25, 1.0) / len;
        assert!(close(cam.w, w, tol));
        let right = Vec3::new(-w.z, 0.0, w.x) / (w.z * w.z + w.x * w.x).sqrt();
        assert!(close(cam.right, right, tol));
        assert!(close(cam.up, right.cross(w), tol) && cam.up.y > 0.0);
        // Half-extents of the image plane at distance 1: tan 20° up, tan 20° · 2 across.
        let th = (20.0 as Real).to_radians().tan();
        assert!(close(cam.v, cam.up * th, tol) && close(cam.u, right * (th * 2.0), tol));
        // The centre of the image looks at the target; the top edge 20° above it.
        let centre = (cam.dir(99, 49) + cam.dir(100, 50)).normalize();
        assert!(close(centre, w, 1e-3));
        let top = (cam.w + cam.v).normalize();
        assert!((top.dot(w).acos().to_degrees() - 20.0).abs() < 1e-3);
        // At 0.9 of the distance where the bounding sphere would just fill the vertical field
        // (embree_bench's code): the sphere's angular radius has sine sin(20°) / 0.9.
        let half = (cam.radius / (cam.eye - cam.target).length()).asin();
        assert!((half.sin() - (20.0 as Real).to_radians().sin() / 0.9).abs() < 1e-5);
        // The light: eye + radius · (up + right).
        assert!(close(cam.light(), eye + (cam.up + right) * radius, tol));
    }

    #[test]
    fn eye_target_and_fov_override_and_bad_views_are_refused() {
        let bounds = Aabb {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
        let eye = Vec3::new(0.0, 0.0, 10.0);
        let cam = BenchCamera::new(&bounds, (64, 64), Some(eye), None, 90.0).unwrap();
        assert_eq!((cam.eye, cam.target), (eye, Vec3::ZERO));
        assert!(close(
            cam.dir(0, 0),
            Vec3::new(-1.0, 1.0, -1.0).normalize(),
            0.03
        ));
        let target = Vec3::new(0.0, 0.0, 9.0);
        let err = BenchCamera::new(&bounds, (64, 64), Some(target), Some(target), 40.0);
        assert!(err.unwrap_err().contains("eye is at the target"));
        let above = Some(Vec3::new(0.0, 5.0, 0.0));
        let err = BenchCamera::new(&bounds, (64, 64), above, None, 40.0);
        assert!(err.unwrap_err().contains("up axis"));
    }

    #[test]
    fn the_counter_generator_is_embree_benchs_sequential_splitmix64() {
        // splitmix64 from state 0: the reference outputs of the published generator.
        assert_eq!(splitmix64(0, 1), 0xe220_a839_7b1d_cdaf);
        assert_eq!(splitmix64(0, 2), 0x6e78_9e6a_a1b9_65f4);
        assert_eq!(splitmix64(0, 3), 0x06c4_5d18_8009_454f);
        // The sequential form embree_bench runs: state += gamma; mix(state).
        let mut state = SEED;
        for k in 1..=1000 {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            assert_eq!(splitmix64(SEED, k), z ^ (z >> 31));
        }
        assert!((0..10_000).map(rnd).all(|x| (0.0..1.0).contains(&x)));
    }

    #[test]
    fn random_rays_fill_the_bounds_with_unit_directions() {
        let bounds = Aabb {
            min: Vec3::new(-1.0, 0.0, 2.0),
            max: Vec3::new(1.0, 1.0, 4.0),
        };
        let rays = random_rays(&bounds, 7, 4000);
        assert_eq!(rays.len(), 4000);
        let mean: Vec3 = rays.iter().map(|r| r.dir).sum::<Vec3>() / 4000.0;
        assert!(mean.length() < 0.05, "directions uniform: mean {mean:?}");
        for r in &rays {
            assert!((r.dir.length() - 1.0).abs() < 1e-5);
            assert!(r.origin.cmpge(bounds.min).all() && r.origin.cmple(bounds.max).all());
        }
        // Ray i draws after the diffuse rays' numbers: a different hit count shifts the stream.
        let shifted = random_rays(&bounds, 8, 4000);
        assert_ne!(rays[0].origin, shifted[0].origin);
        assert_eq!(rays[2].origin, random_rays(&bounds, 7, 3)[2].origin);
    }

    #[test]
    fn medians_of_odd_and_even_counts() {
        let ms = |v: &[u64]| v.iter().map(|&m| Duration::from_millis(m)).collect();
        assert_eq!(
            median_and_best(ms(&[5, 1, 3])),
            (Duration::from_millis(3), Duration::from_millis(1))
        );
        assert_eq!(
            median_and_best(ms(&[4, 1, 2, 8])),
            (Duration::from_millis(3), Duration::from_millis(1))
        );
    }
}
