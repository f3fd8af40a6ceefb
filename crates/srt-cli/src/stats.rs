//! `--stats`: the counts a benchmarker wants, on stderr after the render.

use srt_core::math::Real;
use srt_core::render::RayCounts;
use srt_core::scene::Scene;
use srt_core::shape::Shape;

/// The statistics of a scene and its render.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Shapes by kind: sphere, polygon, box, triangle, cone.
    pub shapes: [usize; 5],
    /// Lights.
    pub lights: usize,
    /// BVH nodes.
    pub bvh_nodes: usize,
    /// Depth of the deepest BVH leaf.
    pub bvh_depth: usize,
    /// Rays by kind.
    pub rays: RayCounts,
    /// Shape intersection tests per camera ray through a pixel centre (closest hit).
    pub tests_per_ray: f64,
}

/// Counts the scene, and measures shape tests per ray by re-tracing the camera rays through
/// the pixel centres of a `width`×`height` image with a counting closest-hit query.
pub fn gather(scene: &Scene, rays: RayCounts, width: u32, height: u32) -> Stats {
    let mut shapes = [0; 5];
    for s in scene.shapes() {
        shapes[match s {
            Shape::Sphere(_) => 0,
            Shape::Polygon(_) => 1,
            Shape::Box(_) => 2,
            Shape::Triangle(_) => 3,
            Shape::Cone(_) => 4,
        }] += 1;
    }
    shapes[3] += scene.meshes().triangle_count();
    let (mut tests, mut count) = (0u64, 0u64);
    if let Some(generator) = scene.camera().ray_generator(width, height) {
        for y in 0..height {
            for x in 0..width {
                let ray = generator.ray(x as Real + 0.5, y as Real + 0.5);
                scene.intersect_counting(&ray, 0.0, Real::INFINITY, &mut tests);
                count += 1;
            }
        }
    }
    Stats {
        shapes,
        lights: scene.parts().lights.len(),
        bvh_nodes: scene.bvh_nodes(),
        bvh_depth: scene.bvh_depth(),
        rays,
        tests_per_ray: tests as f64 / count.max(1) as f64,
    }
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [sph, poly, boxes, tri, cone] = self.shapes;
        let r = &self.rays;
        writeln!(
            f,
            "srt: stats: shapes {} (spheres {sph}, polygons {poly}, boxes {boxes}, triangles {tri}, cones {cone}), lights {}",
            self.shapes.iter().sum::<usize>(),
            self.lights
        )?;
        writeln!(
            f,
            "srt: stats: BVH {} nodes, depth {}",
            self.bvh_nodes, self.bvh_depth
        )?;
        writeln!(
            f,
            "srt: stats: rays {}: primary {}, shadow {}, reflected {}, refracted {}",
            r.total(),
            r.primary,
            r.shadow,
            r.reflected,
            r.refracted
        )?;
        write!(
            f,
            "srt: stats: {:.2} shape tests per camera ray (closest hit through pixel centres)",
            self.tests_per_ray
        )
    }
}
