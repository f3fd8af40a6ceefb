//! The BVH agrees with the plain list on closest hits and shadow queries, for random rays in
//! random scenes of every shape kind, including coincident shapes (copies) and touching ones
//! (cubes sharing faces), where the closest hit is a tie that must go to the lowest id; and
//! with triangle meshes among the shapes (copies of a mesh are coincident triangles), so
//! the 8-wide nodes, their leaf ranges, the nearest-first walk (closest hit, shadows through
//! glass) and the any-hit walk with its early exit (opaque shadows) are all compared.

use proptest::prelude::*;
use srt_core::material::Material;
use srt_core::math::{Mat4, Ray, Real, Transform, Vec3};
use srt_core::scene::{Scene, SceneParts};
use srt_core::shape::{
    Cone, MeshData, OrientedBox, Polygon, Shape, Sphere, Triangle, TriangleAttributes,
};

fn v3() -> impl Strategy<Value = Vec3> {
    (
        -10.0..10.0 as Real,
        -10.0..10.0 as Real,
        -10.0..10.0 as Real,
    )
        .prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn small() -> impl Strategy<Value = Vec3> {
    (-1.5..1.5 as Real, -1.5..1.5 as Real, -1.5..1.5 as Real)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// One random shape of a random kind, or `None` when the random input was degenerate.
fn shape() -> impl Strategy<Value = Option<Shape>> {
    (
        0..6u8,
        v3(),
        small(),
        small(),
        small(),
        0.05..1.5 as Real,
        0.0..1.0 as Real,
        0.0..6.3 as Real,
    )
        .prop_map(|(kind, c, a, b, e, r, r2, angle)| {
            let id = Transform::IDENTITY;
            match kind {
                0 => Sphere::new(&id, c, r).ok().map(Shape::Sphere),
                1 => {
                    let m = Mat4::from_translation(c)
                        * Mat4::from_rotation_z(angle)
                        * Mat4::from_scale(Vec3::new(1.0, 0.3 + r2, 0.7));
                    Sphere::new(&Transform::new(m)?, Vec3::ZERO, r)
                        .ok()
                        .map(Shape::Sphere)
                }
                2 => {
                    // A star-shaped (concave) polygon in a random plane.
                    let n = (a.normalize_or_zero() + Vec3::splat(1e-3)).normalize();
                    let u = n.any_orthonormal_vector();
                    let w = n.cross(u);
                    let pts: Vec<Vec3> = (0..7)
                        .map(|k| {
                            let t = k as Real / 7.0 * std::f64::consts::TAU as Real;
                            let rad = if k % 2 == 0 { r } else { r * (0.3 + 0.5 * r2) };
                            c + (u * t.cos() + w * t.sin()) * rad
                        })
                        .collect();
                    Polygon::new(&id, &pts)
                        .ok()
                        .map(|p| Shape::Polygon(Box::new(p)))
                }
                3 => OrientedBox::new(
                    &id,
                    c,
                    a.abs() + Vec3::splat(0.05),
                    &Transform::new(Mat4::from_rotation_y(angle)).unwrap(),
                )
                .ok()
                .map(|b| Shape::Box(Box::new(b))),
                4 => Triangle::new(&id, [c, c + a, c + b], TriangleAttributes::default())
                    .ok()
                    .map(Shape::Triangle),
                _ => Cone::new(&id, c, r, c + e * 2.0, r * r2)
                    .ok()
                    .map(|k| Shape::Cone(Box::new(k))),
            }
        })
}

fn scene(shapes: Vec<Option<Shape>>, transmissions: Vec<Real>) -> Scene {
    let mut parts = SceneParts::default();
    for (s, t) in shapes.into_iter().flatten().zip(transmissions) {
        let m = parts.add_material(Material {
            transmission: t,
            // A coloured filter, so that the channels differ.
            filter: Vec3::new(1.0, 0.5 + t * 0.5, t),
            ..Material::default()
        });
        parts.add_shape(s, m);
    }
    Scene::new(parts).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn closest_hit_and_shadows_agree(
        shapes in prop::collection::vec(shape(), 1..120),
        transmissions in prop::collection::vec(prop_oneof![Just(0.0 as Real), 0.1..0.9 as Real], 120),
        rays in prop::collection::vec((v3(), v3(), 0.5..30.0 as Real), 64),
    ) {
        let scene = scene(shapes, transmissions);
        for (o, target, t_max) in rays {
            let dir = target - o;
            if dir.length() < 1e-3 { continue; }
            let ray = Ray::new(o, dir.normalize());
            let a = scene.intersect(&ray, 0.0, Real::INFINITY);
            let b = scene.intersect_reference(&ray, 0.0, Real::INFINITY);
            prop_assert_eq!(a, b, "closest hit differs for {:?}", ray);
            let sa = scene.transmittance(&ray, 0.0, t_max);
            let sb = scene.transmittance_reference(&ray, 0.0, t_max);
            prop_assert!((sa - sb).abs().max_element() <= 1e-5, "transmittance {} vs {}", sa, sb);
            let occluded = scene.intersect_reference(&ray, 0.0, t_max).is_some();
            prop_assert_eq!(scene.occluded(&ray, 0.0, t_max), occluded);
        }
    }
}

fn unit_cube(centre: Vec3) -> Shape {
    let b = OrientedBox::new(
        &Transform::IDENTITY,
        centre,
        Vec3::splat(0.5),
        &Transform::IDENTITY,
    );
    Shape::Box(Box::new(b.expect("a unit cube is valid")))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn ties_on_coincident_and_touching_shapes_go_to_the_lowest_id(
        shapes in prop::collection::vec(shape(), 0..30),
        copies in prop::collection::vec((0..64usize, 1..4usize), 1..40),
        rays in prop::collection::vec((small(), v3()), 64),
    ) {
        // A 3x3x3 block of unit cubes sharing faces, random shapes, then copies of some of
        // them (later in the list, so with higher ids) spread through the BVH's leaves.
        let mut all: Vec<Shape> = Vec::new();
        for (x, y, z) in (0..27).map(|k| (k % 3, k / 3 % 3, k / 9)) {
            all.push(unit_cube(Vec3::new(x as Real - 1.0, y as Real - 1.0, z as Real - 1.0)));
        }
        all.extend(shapes.into_iter().flatten());
        for (i, k) in copies {
            let s = all[i % all.len()].clone();
            all.extend(std::iter::repeat_n(s, k));
        }
        let n = all.len();
        let scene = scene(all.into_iter().map(Some).collect(), vec![0.0; n]);
        for (o, target) in rays {
            let dir = target - o;
            if dir.length() < 1e-3 { continue; }
            let ray = Ray::new(o, dir.normalize());
            let a = scene.intersect(&ray, 0.0, Real::INFINITY);
            let b = scene.intersect_reference(&ray, 0.0, Real::INFINITY);
            prop_assert_eq!(a, b, "closest hit differs for {:?}", ray);
        }
    }
}

/// A bumpy n×n grid of triangles from corner `c` along `a` and `b`, some corners duplicated
/// (so there are degenerate triangles to leave out) when `pinch` is set.
fn mesh() -> impl Strategy<Value = MeshData> {
    (
        v3(),
        small(),
        small(),
        1..7u32,
        prop::collection::vec(-0.5..0.5 as Real, 64),
        any::<bool>(),
    )
        .prop_map(|(c, a, b, n, bumps, pinch)| {
            let (a, b) = (a * 3.0, b * 3.0);
            let up = a.cross(b).normalize_or_zero();
            let mut d = MeshData::default();
            for y in 0..=n {
                for x in 0..=n {
                    let k = (y * (n + 1) + x) as usize;
                    let (fx, fy) = (x as Real / n as Real, y as Real / n as Real);
                    d.positions.push(c + a * fx + b * fy + up * bumps[k % 64]);
                }
            }
            for y in 0..n {
                for x in 0..n {
                    let i = y * (n + 1) + x;
                    d.triangles.push([i, i + 1, i + n + 2]);
                    d.triangles
                        .push([i, i + n + 2, if pinch { i } else { i + n + 1 }]);
                }
            }
            d
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn meshes_agree_with_the_list(
        shapes in prop::collection::vec(shape(), 0..40),
        meshes in prop::collection::vec((mesh(), 0..3usize), 1..8),
        transmissions in prop::collection::vec(prop_oneof![Just(0.0 as Real), 0.1..0.9 as Real], 48),
        rays in prop::collection::vec((v3(), v3(), 0.5..30.0 as Real), 64),
    ) {
        let mut parts = SceneParts::default();
        let mut t = transmissions.iter().cycle();
        let mut material = |parts: &mut SceneParts| {
            let t = *t.next().unwrap();
            parts.add_material(Material {
                transmission: t,
                filter: Vec3::new(1.0, 0.5 + t * 0.5, t),
                ..Material::default()
            })
        };
        for s in shapes.into_iter().flatten() {
            let m = material(&mut parts);
            parts.add_shape(s, m);
        }
        for (d, copies) in &meshes {
            for _ in 0..=*copies {
                let m = material(&mut parts);
                parts.add_mesh(&Transform::IDENTITY, d, m).unwrap();
            }
        }
        let scene = Scene::new(parts).unwrap();
        prop_assert!(scene.meshes().triangle_count() > 0);
        for (o, target, t_max) in rays {
            let dir = target - o;
            if dir.length() < 1e-3 { continue; }
            let ray = Ray::new(o, dir.normalize());
            let a = scene.intersect(&ray, 0.0, Real::INFINITY);
            let b = scene.intersect_reference(&ray, 0.0, Real::INFINITY);
            prop_assert_eq!(a, b, "closest hit differs for {:?}", ray);
            if let Some((id, t)) = a {
                // The shading point is on the ray, at the hit.
                let sp = scene.surface(id, &ray, t);
                prop_assert!((sp.point - ray.at(t)).length() <= 1e-9 * (1.0 + t));
            }
            let sa = scene.transmittance(&ray, 0.0, t_max);
            let sb = scene.transmittance_reference(&ray, 0.0, t_max);
            prop_assert!((sa - sb).abs().max_element() <= 1e-5, "transmittance {} vs {}", sa, sb);
            let occluded = scene.intersect_reference(&ray, 0.0, t_max).is_some();
            prop_assert_eq!(scene.occluded(&ray, 0.0, t_max), occluded);
        }
    }
}
