//! The reproducers with their exact answers, and the edges of the contract, each
//! tested by the name of its rule.

use glam::{DAffine2, DVec2};
use srt2d::{
    Aabb, CastInput, Circle, Control, Inside, Polygon, Ray2, RayCast2, RayError, Segment, Shape2,
    ShapeError, World, MAX_MAGNITUDE, MIN_MAGNITUDE,
};

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn square() -> Polygon {
    Polygon::new(&[v(-1.0, -1.0), v(1.0, -1.0), v(1.0, 1.0), v(-1.0, 1.0)]).unwrap()
}

fn u_shape() -> Polygon {
    Polygon::new(&[
        v(-2.0, -1.0),
        v(2.0, -1.0),
        v(2.0, 2.0),
        v(1.0, 2.0),
        v(1.0, 0.0),
        v(-1.0, 0.0),
        v(-1.0, 2.0),
        v(-2.0, 2.0),
    ])
    .unwrap()
}

#[test]
fn reproducer_ray_exactly_through_a_segment_end_from_a_full_mantissa_origin() {
    let seg = Segment::new(v(8483.0, 8497.0), v(8491.0, 8497.0)).unwrap();
    let ray = Ray2::new(
        v(8142.480096747365, 7663.278231112049),
        v(42.564987906579404, 104.21522111099387),
    );
    // origin + 8·dir is exactly (8483, 8497).
    let hit = seg
        .cast(&ray)
        .expect("the ray passes exactly through the end");
    assert_eq!(hit.t, 8.0);
    assert_eq!(hit.point, v(8483.0, 8497.0));
    assert_eq!((hit.normal, hit.edge), (v(0.0, -1.0), Some(0)));
    assert_eq!(seg.cast_all(&ray, f64::INFINITY), vec![hit]);
}

#[test]
fn reproducer_graze_at_a_vertex_is_one_contact() {
    let poly = Polygon::new(&[v(8489.0, 8756.0), v(8469.0, 8872.0), v(8293.0, 8784.0)]).unwrap();
    let ray = Ray2::new(
        v(8067.438109662812, 7837.464326931251),
        v(112.78094516859392, 473.2678365343745),
    );
    let all = poly.cast_all(&ray, f64::INFINITY);
    assert_eq!(all.len(), 1, "one graze, not two crossings: {all:?}");
    let hit = all[0];
    assert_eq!((hit.t, hit.point), (2.0, v(8293.0, 8784.0)));
    // Both neighbours are right of the ray: edge 2 (vertex 2 to 0) is the one whose outward
    // normal faces it.
    assert_eq!((hit.edge, hit.normal), (Some(2), poly.normals()[2]));
    assert!(hit.normal.dot(ray.dir) < 0.0);
    assert_eq!(poly.cast(&ray), Some(hit));
}

#[test]
fn reproducer_direction_below_an_ulp_of_the_origin_touches_nothing() {
    let poly = Polygon::new(&[v(4927.0, 7311.0), v(4887.0, 7299.0), v(4887.0, 7295.0)]).unwrap();
    let ray = Ray2::new(v(4911.5739278793335, 7323.0), v(2f64.powi(-41), -0.0));
    assert_eq!(
        ray.origin + ray.dir,
        ray.origin,
        "the rounded second point is the origin"
    );
    assert_eq!(poly.cast(&ray), None);
    assert!(poly.cast_all(&ray, f64::INFINITY).is_empty());
    // The same tiny direction along the row of a vertex does hit it, exactly there.
    let along = Ray2::new(v(4911.5739278793335, 7311.0), v(2f64.powi(-41), -0.0));
    let hit = poly.cast(&along).unwrap();
    assert_eq!(hit.point, v(4927.0, 7311.0));
    assert_eq!(hit.t, (4927.0 - 4911.5739278793335) * 2f64.powi(41));
}

#[test]
fn world_keeps_axis_aligned_rays_along_a_box_side() {
    let world = World::new(vec![Shape2::Aabb(
        Aabb::new(v(0.0, 0.0), v(1.0, 1.0)).unwrap(),
    )]);
    let ray = Ray2::new(v(-1.0, 0.0), v(1.0, 0.0));
    let alone = world.shapes()[0].cast(&ray).unwrap();
    assert_eq!(
        (alone.t, alone.point, alone.edge),
        (1.0, v(0.0, 0.0), Some(3))
    );
    assert_eq!(world.cast_closest(&ray, f64::INFINITY), Some((0, alone)));
    for control in [Control::Continue, Control::Stop, Control::Clip] {
        let mut seen = Vec::new();
        world.cast_all(&ray, f64::INFINITY, |id, h| {
            seen.push((id, *h));
            control
        });
        assert_eq!(seen, vec![(0, alone)], "{control:?}");
    }
    // Along the top side, the right side, downward along the left side.
    for (o, d, t) in [
        (v(-2.0, 1.0), v(1.0, 0.0), 2.0),
        (v(1.0, -3.0), v(0.0, 1.0), 3.0),
        (v(0.0, 5.0), v(0.0, -2.0), 2.0),
    ] {
        let hit = world.cast_closest(&Ray2::new(o, d), f64::INFINITY);
        assert_eq!(hit.map(|h| h.1.t), Some(t), "{o} {d}");
    }
}

#[test]
fn normals_face_the_ray_on_concave_re_entry_from_inside() {
    let all = u_shape().cast_all(&Ray2::new(v(-1.5, 1.0), v(1.0, 0.0)), f64::INFINITY);
    let got: Vec<(f64, Option<usize>, DVec2)> =
        all.iter().map(|h| (h.t, h.edge, h.normal)).collect();
    assert_eq!(
        got,
        vec![
            (0.5, Some(5), v(-1.0, 0.0)), // leaves the left arm: inward normal
            (2.5, Some(3), v(-1.0, 0.0)), // enters the right arm: outward normal
            (3.5, Some(1), v(-1.0, 0.0)), // leaves it: inward normal
        ]
    );
}

#[test]
fn crossings_are_appended_with_inside_miss_from_inside() {
    let ray = Ray2::new(v(-1.5, 1.0), v(1.0, 0.0));
    let mut miss = Vec::new();
    let first = u_shape().cast_input(
        &CastInput::new(ray).with_inside(Inside::Miss),
        Some(&mut miss),
    );
    assert_eq!(first, None);
    assert_eq!(miss, u_shape().cast_all(&ray, f64::INFINITY));
    assert_eq!(miss.len(), 3);
    let mut solid = Vec::new();
    let hit = square().cast_input(
        &CastInput::new(Ray2::new(v(0.0, 0.0), v(1.0, 0.0))),
        Some(&mut solid),
    );
    assert_eq!(hit.map(|h| (h.t, h.edge)), Some((0.0, None)));
    assert_eq!(solid.iter().map(|h| h.t).collect::<Vec<_>>(), vec![1.0]);
}

#[test]
fn t_is_positive_zero_at_origin_contacts() {
    let is_pos_zero = |t: f64| t.to_bits() == 0;
    // At a vertex, leaving along negative directions ((v - o) / d = 0 / -1 = -0 unless fixed).
    let at_vertex = square()
        .cast(&Ray2::new(v(1.0, 1.0), v(-1.0, -1.0)))
        .unwrap();
    assert!(is_pos_zero(at_vertex.t));
    // Inside an edge, crossing it; inside an edge, along it.
    let crossing = square()
        .cast(&Ray2::new(v(1.0, 0.5), v(-1.0, -0.25)))
        .unwrap();
    assert!(is_pos_zero(crossing.t));
    let along = square()
        .cast(&Ray2::new(v(0.5, 1.0), v(-1.0, 0.0)))
        .unwrap();
    assert!(is_pos_zero(along.t));
    let seg = Segment::new(v(0.0, -1.0), v(0.0, 1.0)).unwrap();
    assert!(is_pos_zero(
        seg.cast(&Ray2::new(v(0.0, 0.5), v(0.0, -1.0))).unwrap().t
    ));
    assert!(is_pos_zero(
        seg.cast(&Ray2::new(v(0.0, 0.5), v(-1.0, -1.0))).unwrap().t
    ));
    let circle = Circle::new(v(0.0, 0.0), 1.0).unwrap();
    assert!(is_pos_zero(
        circle
            .cast(&Ray2::new(v(1.0, 0.0), v(-1.0, 0.0)))
            .unwrap()
            .t
    ));
    assert!(is_pos_zero(
        circle
            .cast(&Ray2::new(v(1.0, 0.0), v(1.0, -1.0)))
            .unwrap()
            .t
    ));
    let b = Aabb::new(v(0.0, 0.0), v(1.0, 1.0)).unwrap();
    assert!(is_pos_zero(
        b.cast(&Ray2::new(v(1.0, 1.0), v(-2.0, -1.0))).unwrap().t
    ));
}

#[test]
fn origin_inside_an_edge_along_it_gets_the_outward_normal_either_way() {
    for dir in [v(1.0, 0.0), v(-1.0, 0.0), v(-0.25, 0.0)] {
        let hit = square().cast(&Ray2::new(v(0.0, 1.0), dir)).unwrap();
        assert_eq!(
            (hit.t, hit.edge, hit.normal),
            (0.0, Some(2), v(0.0, 1.0)),
            "{dir}"
        );
    }
    // A clockwise polygon gives the same: the outward normal, not a winding-dependent one.
    let cw = Polygon::new(&[v(-1.0, 1.0), v(1.0, 1.0), v(1.0, -1.0), v(-1.0, -1.0)]).unwrap();
    for dir in [v(1.0, 0.0), v(-1.0, 0.0)] {
        let hit = cw.cast(&Ray2::new(v(0.0, 1.0), dir)).unwrap();
        assert_eq!(
            (hit.t, hit.edge, hit.normal),
            (0.0, Some(0), v(0.0, 1.0)),
            "{dir}"
        );
    }
    // A segment's normal along it is its right perpendicular, whichever way.
    let seg = Segment::new(v(-1.0, 0.0), v(1.0, 0.0)).unwrap();
    for dir in [v(1.0, 0.0), v(-1.0, 0.0)] {
        assert_eq!(
            seg.cast(&Ray2::new(v(0.0, 0.0), dir)).unwrap().normal,
            v(0.0, -1.0)
        );
    }
}

#[test]
fn a_vertex_passed_through_takes_the_edge_facing_the_ray_most_the_ending_one_on_a_tie() {
    let all = square().cast_all(&Ray2::new(v(-3.0, -3.0), v(1.0, 1.0)), f64::INFINITY);
    let got: Vec<(f64, Option<usize>, DVec2)> =
        all.iter().map(|h| (h.t, h.edge, h.normal)).collect();
    // In at (-1, -1): edges 3 and 0 face the diagonal equally, 3 ends there. Out at (1, 1):
    // the inward normals of edges 1 and 2 tie, 1 ends there.
    assert_eq!(
        got,
        vec![(2.0, Some(3), v(-1.0, 0.0)), (4.0, Some(1), v(-1.0, 0.0))]
    );
    // A tall box's diagonal (1, 3): the bottom edge (normal · dir = -3) beats the left one
    // (-1) going in; the top edge's inward normal (-3) beats the right one's (-1) going out.
    let tall = Polygon::new(&[v(-1.0, -3.0), v(1.0, -3.0), v(1.0, 3.0), v(-1.0, 3.0)]).unwrap();
    let steep = tall.cast_all(&Ray2::new(v(-2.0, -6.0), v(1.0, 3.0)), f64::INFINITY);
    let got: Vec<(f64, Option<usize>, DVec2)> =
        steep.iter().map(|h| (h.t, h.edge, h.normal)).collect();
    assert_eq!(
        got,
        vec![(1.0, Some(0), v(0.0, -1.0)), (3.0, Some(2), v(0.0, -1.0))]
    );
}

#[test]
fn cast_transformed_under_non_uniform_scale_picks_the_vertex_edge_in_shape_space() {
    let stretch = DAffine2::from_scale(v(3.0, 1.0));
    let placed_square =
        Polygon::new(&[v(-3.0, -1.0), v(3.0, -1.0), v(3.0, 1.0), v(-3.0, 1.0)]).unwrap();
    // Through the corner (-3, -1) along (3, 3): in world space the left and bottom edges face
    // it equally (the ending edge, 3, wins the tie); in shape space the ray is (1, 3), which
    // the bottom edge (0) faces more. The shape-space choice is the answer.
    let ray = Ray2::new(v(-6.0, -4.0), v(3.0, 3.0));
    let placed = square()
        .cast_transformed(&stretch, &CastInput::new(ray))
        .unwrap();
    assert_eq!(
        (placed.t, placed.point, placed.edge),
        (1.0, v(-3.0, -1.0), Some(0))
    );
    assert_eq!(
        placed.normal,
        v(0.0, -1.0),
        "the bottom edge's world normal"
    );
    let world = placed_square.cast(&ray).unwrap();
    assert_eq!(
        (world.t, world.edge, world.normal),
        (1.0, Some(3), v(-1.0, 0.0))
    );
    // Away from vertices, and where one edge alone faces the ray, both spaces agree.
    for (o, d) in [
        (v(-6.0, 0.0), v(3.0, 1.0)),
        (v(-6.0, 1.0), v(3.0, 0.0)),
        (v(-9.0, -4.0), v(3.0, 1.0)),
    ] {
        let ray = Ray2::new(o, d);
        let placed = square()
            .cast_transformed(&stretch, &CastInput::new(ray))
            .unwrap();
        let world = placed_square.cast(&ray).unwrap();
        assert_eq!((placed.edge, placed.t), (world.edge, world.t), "{o} {d}");
        assert!((placed.normal - world.normal).length() < 1e-15, "{o} {d}");
        assert!(placed.normal.dot(d) <= 0.0);
    }
}

#[test]
fn coordinates_outside_the_supported_range_are_errors_not_wrong_answers() {
    let unit = [v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)];
    let huge: Vec<DVec2> = unit.iter().map(|&p| p * 1e300).collect();
    assert_eq!(Polygon::new(&huge), Err(ShapeError::OutOfRange));
    let tiny: Vec<DVec2> = unit.iter().map(|&p| p * 1e-300).collect();
    assert_eq!(Polygon::new(&tiny), Err(ShapeError::OutOfRange));
    assert_eq!(
        Aabb::new(v(0.0, 0.0), v(1e155, 1.0)),
        Err(ShapeError::OutOfRange)
    );
    assert_eq!(
        Circle::new(v(0.0, 0.0), 1e-130),
        Err(ShapeError::OutOfRange)
    );
    assert_eq!(
        Segment::new(v(0.0, 0.0), v(2e150, 4e150)),
        Err(ShapeError::OutOfRange)
    );
    let far = Ray2::new(v(-1e155, 0.5), v(1.0, 0.0));
    assert_eq!(far.validate(), Err(RayError::OutOfRange));
    assert_eq!(
        Aabb::new(v(0.0, 0.0), v(1.0, 1.0)).unwrap().cast(&far),
        None
    );
    assert_eq!(
        Ray2::new(v(0.0, 0.0), v(1e-130, 1.0)).validate(),
        Err(RayError::OutOfRange)
    );
    assert_eq!(
        Ray2::new(v(0.0, 0.0), DVec2::ZERO).validate(),
        Err(RayError::ZeroDirection)
    );
    assert_eq!(
        Ray2::new(v(f64::NAN, 0.0), v(1.0, 0.0)).validate(),
        Err(RayError::NotFinite)
    );
}

#[test]
fn the_ends_of_the_supported_range_are_exact() {
    assert_eq!(MAX_MAGNITUDE, 2f64.powi(500));
    assert_eq!(MIN_MAGNITUDE, 2f64.powi(-400));
    // A square of side 2^498 and a ray from 2^500 away, in steps of 2^490: t = 2^10 - 2^8.
    let s = 2f64.powi(498);
    let big = Polygon::new(&[v(-s, -s), v(s, -s), v(s, s), v(-s, s)]).unwrap();
    let hit = big
        .cast(&Ray2::new(v(-MAX_MAGNITUDE, 0.0), v(2f64.powi(490), 0.0)))
        .unwrap();
    assert_eq!((hit.t, hit.edge), (768.0, Some(3)));
    // Through its corner exactly, at the top of the range.
    let corner = big
        .cast_all(
            &Ray2::new(v(-MAX_MAGNITUDE, -MAX_MAGNITUDE), v(s, s)),
            f64::INFINITY,
        )
        .iter()
        .map(|h| (h.t, h.point))
        .collect::<Vec<_>>();
    assert_eq!(corner, vec![(3.0, v(-s, -s)), (5.0, v(s, s))]);
    let b = Aabb::new(v(-s, -s), v(s, s)).unwrap();
    let hit = b
        .cast(&Ray2::new(v(-MAX_MAGNITUDE, 0.5), v(1.0, 0.0)))
        .unwrap();
    assert_eq!(hit.t, MAX_MAGNITUDE - s);
    // The smallest direction from far away: a finite t of about 2^500, not infinity.
    let hit = square()
        .cast(&Ray2::new(v(-2f64.powi(99), 0.0), v(MIN_MAGNITUDE, 0.0)))
        .unwrap();
    assert_eq!(hit.t, (2f64.powi(99) - 1.0) * 2f64.powi(400));
    // A circle of radius 2^490 from 2^500 away (sqrt(|d|² disc) used to overflow).
    let circle = Circle::new(v(0.0, 0.0), 2f64.powi(490)).unwrap();
    let hit = circle
        .cast(&Ray2::new(v(-MAX_MAGNITUDE, 0.0), v(1.0, 0.0)))
        .unwrap();
    assert_eq!(hit.t, MAX_MAGNITUDE - 2f64.powi(490));
    // A polygon of size 2^-390 at the bottom of the range, and a ray along its edge.
    let e = 2f64.powi(-390);
    let small = Polygon::new(&[v(0.0, 0.0), v(e, 0.0), v(e, e), v(0.0, e)]).unwrap();
    let hit = small
        .cast(&Ray2::new(v(-e, e), v(MIN_MAGNITUDE, 0.0)))
        .unwrap();
    assert_eq!((hit.t, hit.point, hit.edge), (1024.0, v(0.0, e), Some(3)));
}
