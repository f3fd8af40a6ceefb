//! SPEC.md §8's conformance vectors and the API's error model.

use srt_api::{ApiError, ApiResult, Context, MatrixMode, Primitive, MAX_STACK_DEPTH};
use srt_core::math::Ray;
use srt_core::math::{Mat4, Real, Rgba, Vec3, Vec4};
use srt_core::render::Tracer;

fn approx(a: Real, b: Real, tol: Real) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn lighting_vector_default_material_and_light0() {
    // §8.1: default material and LIGHT0, n = (0,0,1), scene ambient 0.2: RGB 0.84, alpha 1.
    let mut ctx = Context::with_size(8, 8).unwrap();
    ctx.light_model_ambient(Rgba::new(0.2, 0.2, 0.2, 1.0))
        .unwrap();
    ctx.begin_scene().unwrap();
    let quad = [
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    ctx.create_polygon(&quad).unwrap();
    let scene = ctx.end_scene().unwrap();
    let mut tracer = Tracer::new(&scene, 6, 1.0 / 255.0);
    let c = tracer.trace_primary(&Ray::new(
        Vec3::new(0.1, 0.2, 5.0),
        Vec3::new(0.0, 0.0, -1.0),
    ));
    for v in [c.x, c.y, c.z] {
        assert!(approx(v, 0.84, 1e-6), "{c:?}");
    }
    assert_eq!(c.w, 1.0);
}

#[test]
fn rotation_vector() {
    // §8.2: glRotate(90, 0,0,1) maps (1,0,0,1) to (0,1,0,1).
    let mut ctx = Context::default();
    ctx.rotate(90.0, 0.0, 0.0, 1.0).unwrap();
    let p = ctx.matrix(MatrixMode::ModelView) * Vec4::new(1.0, 0.0, 0.0, 1.0);
    assert!((p - Vec4::new(0.0, 1.0, 0.0, 1.0)).length() < 1e-6, "{p:?}");
    // The axis is normalised; a zero axis is a no-op, not an error.
    let mut ctx = Context::default();
    ctx.rotate(90.0, 0.0, 0.0, 7.0).unwrap();
    assert!((ctx.matrix(MatrixMode::ModelView) * Vec4::X - Vec4::Y).length() < 1e-6);
    ctx.load_identity().unwrap();
    ctx.rotate(90.0, 0.0, 0.0, 0.0).unwrap();
    assert_eq!(ctx.matrix(MatrixMode::ModelView), Mat4::IDENTITY);
}

#[test]
fn post_multiplication_vector() {
    // §8.3: glTranslate(1,0,0); glScale(2,2,2) maps (1,0,0) to (3,0,0).
    let mut ctx = Context::default();
    ctx.translate(1.0, 0.0, 0.0).unwrap();
    ctx.scale(2.0, 2.0, 2.0).unwrap();
    let p = ctx.matrix(MatrixMode::ModelView).transform_point3(Vec3::X);
    assert!((p - Vec3::new(3.0, 0.0, 0.0)).length() < 1e-6);
    // load_matrix / mult_matrix are column-major: translation in m[12..15].
    let mut m = [0.0; 16];
    m[0] = 1.0;
    m[5] = 1.0;
    m[10] = 1.0;
    m[15] = 1.0;
    m[12] = 5.0;
    ctx.load_matrix(&m).unwrap();
    ctx.mult_matrix(&m).unwrap();
    assert_eq!(
        ctx.matrix(MatrixMode::ModelView)
            .transform_point3(Vec3::ZERO),
        Vec3::new(10.0, 0.0, 0.0)
    );
}

#[test]
fn stack_underflow_vector_and_sticky_first_error() {
    // §8.4: popping a one-entry stack is STACK_UNDERFLOW, the matrix is unchanged, and a second
    // error before get_error is not recorded.
    let mut ctx = Context::default();
    ctx.translate(1.0, 2.0, 3.0).unwrap();
    let before = ctx.matrix(MatrixMode::ModelView);
    assert_eq!(ctx.pop_matrix(), Err(ApiError::StackUnderflow));
    assert_eq!(ctx.matrix(MatrixMode::ModelView), before);
    assert_eq!(
        ctx.create_sphere(Vec3::ZERO, 1.0),
        Err(ApiError::InvalidOperation)
    );
    assert_eq!(ctx.get_error(), Some(ApiError::StackUnderflow));
    assert_eq!(ctx.get_error(), None);
}

#[test]
fn stacks_are_per_mode_and_32_deep() {
    let mut ctx = Context::default();
    for _ in 1..MAX_STACK_DEPTH {
        ctx.push_matrix().unwrap();
    }
    assert_eq!(ctx.stack_depth(MatrixMode::ModelView), 32);
    ctx.translate(1.0, 0.0, 0.0).unwrap();
    let top = ctx.matrix(MatrixMode::ModelView);
    assert_eq!(ctx.push_matrix(), Err(ApiError::StackOverflow));
    assert_eq!(ctx.stack_depth(MatrixMode::ModelView), 32);
    assert_eq!(ctx.matrix(MatrixMode::ModelView), top);
    // The projection stack is separate and still has room.
    ctx.matrix_mode(MatrixMode::Projection).unwrap();
    ctx.push_matrix().unwrap();
    assert_eq!(ctx.stack_depth(MatrixMode::Projection), 2);
    ctx.pop_matrix().unwrap();
    assert_eq!(ctx.pop_matrix(), Err(ApiError::StackUnderflow));
}

#[test]
fn bad_enums_and_values_leave_state_unchanged() {
    let mut ctx = Context::default();
    ctx.mat_shininess(10.0).unwrap();
    let material = *ctx.material();
    let mv = ctx.matrix(MatrixMode::ModelView);
    assert_eq!(ctx.matrix_mode_code(0x1234), Err(ApiError::InvalidEnum));
    assert_eq!(ctx.current_matrix_mode(), MatrixMode::ModelView);
    assert_eq!(ctx.get_error(), Some(ApiError::InvalidEnum));
    assert_eq!(ctx.mat_shininess(129.0), Err(ApiError::InvalidValue));
    assert_eq!(ctx.mat_refraction(0.0), Err(ApiError::InvalidValue));
    assert_eq!(
        ctx.mat_diffuse(Rgba::new(Real::NAN, 0.0, 0.0, 1.0)),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(*ctx.material(), material);
    assert_eq!(
        ctx.translate(Real::INFINITY, 0.0, 0.0),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(ctx.matrix(MatrixMode::ModelView), mv);
    assert_eq!(ctx.spot_cutoff(95.0), Err(ApiError::InvalidValue));
    assert_eq!(ctx.spot_exponent(-1.0), Err(ApiError::InvalidValue));
    assert_eq!(ctx.attenuation(-1.0, 0.0, 0.0), Err(ApiError::InvalidValue));
    assert_eq!(ctx.light(0).unwrap().0.spot_cutoff, 180.0);
    assert_eq!(
        ctx.light_index(srt_api::MAX_LIGHTS),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(ctx.perspective(0.0, 1.0, 1.0), Err(ApiError::InvalidValue));
    assert_eq!(
        ctx.perspective(45.0, 1.0, -1.0),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(
        ctx.frustum(1.0, 1.0, -1.0, 1.0, 1.0, 10.0),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(
        ctx.look_at(Vec3::ZERO, Vec3::ZERO, Vec3::Y),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(
        ctx.look_at(Vec3::ZERO, Vec3::Y, Vec3::Y),
        Err(ApiError::InvalidValue)
    );
    assert_eq!(ctx.super_sampling(0), Err(ApiError::InvalidValue));
    assert_eq!(ctx.max_depth(0), Err(ApiError::InvalidValue));
    assert_eq!(ctx.get_error(), Some(ApiError::InvalidValue));
}

#[test]
fn shapes_outside_a_scene_and_nesting_are_invalid_operations() {
    let mut ctx = Context::default();
    assert_eq!(
        ctx.create_sphere(Vec3::ZERO, 1.0),
        Err(ApiError::InvalidOperation)
    );
    assert_eq!(
        ctx.begin(Primitive::Triangles),
        Err(ApiError::InvalidOperation)
    );
    assert_eq!(ctx.vertex3(0.0, 0.0, 0.0), Err(ApiError::InvalidOperation));
    assert_eq!(ctx.end(), Err(ApiError::InvalidOperation));
    assert_eq!(ctx.end_scene().err(), Some(ApiError::InvalidOperation));
    assert_eq!(ctx.render().err(), Some(ApiError::InvalidOperation));
    ctx.begin_scene().unwrap();
    assert_eq!(ctx.begin_scene(), Err(ApiError::InvalidOperation));
    assert_eq!(ctx.render().err(), Some(ApiError::InvalidOperation));
    // The first error stays until it is read, as in GL.
    assert_eq!(ctx.get_error(), Some(ApiError::InvalidOperation));
    // Degenerate shapes are INVALID_VALUE, say why (and which vertex), and are not added.
    let reason = |r: ApiResult| -> String {
        let e = r.expect_err("a degenerate shape was accepted");
        assert_eq!(e.code(), 0x0501, "{e:?}");
        e.to_string()
    };
    assert_eq!(
        reason(ctx.create_sphere(Vec3::ZERO, 0.0)),
        "sphere radius must be positive and finite"
    );
    assert_eq!(
        reason(ctx.create_polygon(&[Vec3::ZERO, Vec3::X])),
        "a polygon needs at least 3 vertices"
    );
    assert_eq!(
        reason(ctx.create_polygon(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0])),
        "polygon has zero area (collinear or repeated vertices)"
    );
    assert_eq!(
        reason(ctx.create_polygon(&[Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(Real::NAN)])),
        "polygon vertices must be finite (vertex 3)"
    );
    assert_eq!(
        reason(ctx.create_polygon(&[
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 2.0, 0.0),
            Vec3::new(1.0, 3.0, 1.0),
            Vec3::new(0.0, 2.0, 0.0)
        ])),
        "polygon is not planar"
    );
    assert_eq!(
        reason(ctx.create_box(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0), None)),
        "box half size must be positive and finite"
    );
    let flat = [
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    assert_eq!(
        reason(ctx.create_box(Vec3::ZERO, Vec3::ONE, Some(&flat))),
        "box orientation matrix is singular"
    );
    assert_eq!(ctx.get_error().map(ApiError::code), Some(0x0501));
    // Inside begin/end, matrix calls are invalid, material calls are allowed.
    ctx.begin(Primitive::Triangles).unwrap();
    assert_eq!(
        ctx.translate(1.0, 0.0, 0.0),
        Err(ApiError::InvalidOperation)
    );
    assert_eq!(ctx.begin(Primitive::Quads), Err(ApiError::InvalidOperation));
    ctx.mat_reflectivity(0.5).unwrap();
    for v in [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z] {
        ctx.vertex3(v.x, v.y, v.z).unwrap();
    }
    // One triangle; the fourth vertex is dropped, as in GL.
    ctx.end().unwrap();
    // A degenerate triangle between begin and end says why and names its first vertex; the
    // good one before it is still made.
    ctx.begin(Primitive::Triangles).unwrap();
    let (o, x, y) = (Vec3::ZERO, Vec3::X, Vec3::Y);
    for v in [o, y, x, o, x, x * 2.0] {
        ctx.vertex3(v.x, v.y, v.z).unwrap();
    }
    assert_eq!(
        reason(ctx.end()),
        "triangle has zero area or a vertex that is not finite (vertex 3)"
    );
    let scene = ctx.end_scene().unwrap();
    assert_eq!(scene.primitive_count(), 2);
    assert_eq!(ctx.begin_code(0x9999), Err(ApiError::InvalidEnum));
}

#[test]
fn begin_end_builds_triangles_quads_and_polygons() {
    let mut ctx = Context::default();
    ctx.begin_scene().unwrap();
    ctx.begin(Primitive::Quads).unwrap();
    for (x, y) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
        ctx.normal3(0.0, 0.0, 1.0).unwrap();
        ctx.tex_coord2(x, y).unwrap();
        ctx.vertex3(x, y, 0.0).unwrap();
    }
    ctx.end().unwrap();
    ctx.translate(0.0, 0.0, -2.0).unwrap();
    ctx.begin(Primitive::Polygon).unwrap();
    for (x, y) in [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (1.0, 0.5), (0.0, 2.0)] {
        ctx.vertex3(x, y, 0.0).unwrap();
    }
    ctx.end().unwrap();
    let scene = ctx.end_scene().unwrap();
    // The quad's two triangles are a mesh; the polygon is the one shape.
    assert_eq!(scene.primitive_count(), 3);
    assert_eq!(scene.meshes().triangle_count(), 2);
    // The polygon took the modelview at its vertices: it lies at z = -2.
    let b = scene.shapes()[0].bounds();
    assert_eq!((b.min.z, b.max.z), (-2.0, -2.0));
}
