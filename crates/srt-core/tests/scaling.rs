//! Nothing is quadratic: over 100,000 spheres the BVH has O(n) nodes and a closest-hit query
//! tests a few dozen shapes, not a fraction of all of them. (Timings are in the `many_spheres`
//! example and the benchmarks, never in a test.)

use srt_core::accel::{list, Bvh};
use srt_core::math::{Aabb, Ray, Real, Transform, Vec3};
use srt_core::render::hash3;
use srt_core::shape::{Shape, Sphere};

#[test]
fn a_ray_tests_few_of_100k_spheres() {
    let n = 100_000u64;
    let unit = |i: u64, k: u64| (hash3(3, i, k) >> 40) as Real / (1u64 << 24) as Real;
    let shapes: Vec<Shape> = (0..n)
        .map(|i| {
            let c = Vec3::new(unit(i, 0), unit(i, 1), unit(i, 2)) * 100.0;
            Shape::Sphere(Sphere::new(&Transform::IDENTITY, c, 0.3).unwrap())
        })
        .collect();
    let bounds: Vec<Aabb> = shapes.iter().map(Shape::bounds).collect();
    let bvh = Bvh::build(&bounds);
    assert!(
        bvh.node_count() < 2 * n as usize,
        "{} nodes",
        bvh.node_count()
    );
    let (rays, mut tested, mut hits) = (2000u64, 0usize, 0);
    for k in 0..rays {
        let o = Vec3::new(unit(k, 10), unit(k, 11), unit(k, 12)) * 100.0;
        let d = Vec3::new(unit(k, 13) - 0.5, unit(k, 14) - 0.5, unit(k, 15) - 0.5);
        let ray = Ray::new(o, d.normalize());
        let mut count = 0;
        let got = bvh.closest(&ray, 0.0, Real::INFINITY, |i, t_max| {
            count += 1;
            shapes[i as usize].intersect(&ray, 0.0, t_max)
        });
        tested += count;
        hits += usize::from(got.is_some());
        if k % 100 == 0 {
            let reference = list::closest(shapes.len(), Real::INFINITY, |i, t_max| {
                shapes[i as usize].intersect(&ray, 0.0, t_max)
            });
            assert_eq!(got, reference);
        }
    }
    let mean = tested as f64 / rays as f64;
    assert!(
        hits > rays as usize / 2,
        "most rays should hit something ({hits})"
    );
    assert!(mean < 200.0, "a ray tests {mean} shapes on average");
}
