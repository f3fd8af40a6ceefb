//! Primitives between `begin` and `end`: vertices with their normals and texture coordinates
//! (Mesa's `vbo_exec`).

use super::*;

/// One vertex between `begin` and `end`, with the modelview it was given under.
#[derive(Clone, Copy, Debug)]
pub(super) struct PendingVertex {
    object: Vec3,
    transform: Transform,
    normal: Option<Vec3>,
    uv: Option<Vec2>,
}

impl Context {
    /// Starts a primitive; `InvalidOperation` outside a scene or inside another primitive.
    pub fn begin(&mut self, primitive: Primitive) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            if self.building.is_none() {
                return Err(ApiError::InvalidOperation);
            }
            self.primitive = Some((primitive, Vec::new()));
            self.normal_given = false;
            self.uv_given = false;
            Ok(())
        });
        self.check(r)
    }

    /// `begin` from the C API's code; an unknown code is `InvalidEnum`.
    pub fn begin_code(&mut self, code: u32) -> ApiResult {
        let r = Primitive::try_from(code);
        let p = self.check(r)?;
        self.begin(p)
    }

    /// Sets the current normal. Vertices given after a normal inside `begin`/`end` carry it
    /// (smooth shading); a triangle without normals on all its vertices is shaded flat.
    pub fn normal3(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        let r = finite(&[x, y, z]).map(|_| {
            self.current_normal = Vec3::new(x, y, z);
            self.normal_given |= self.primitive.is_some();
        });
        self.check(r)
    }

    /// Sets the current texture coordinates; like normals, vertices after it carry them.
    pub fn tex_coord2(&mut self, s: Real, t: Real) -> ApiResult {
        let r = finite(&[s, t]).map(|_| {
            self.current_uv = Vec2::new(s, t);
            self.uv_given |= self.primitive.is_some();
        });
        self.check(r)
    }

    /// Adds a vertex, placed by the modelview current now; `InvalidOperation` outside
    /// `begin`/`end`.
    pub fn vertex3(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        let r = (|| {
            finite(&[x, y, z])?;
            let transform = self.modelview.transform().ok_or(ApiError::InvalidValue)?;
            let (normal, uv) = (
                self.normal_given.then_some(self.current_normal),
                self.uv_given.then_some(self.current_uv),
            );
            let (_, vertices) = self.primitive.as_mut().ok_or(ApiError::InvalidOperation)?;
            vertices.try_reserve(1)?;
            vertices.push(PendingVertex {
                object: Vec3::new(x, y, z),
                transform,
                normal,
                uv,
            });
            Ok(())
        })();
        self.check(r)
    }

    /// Ends the primitive and creates its shapes. Triangles and quads (two triangles each) keep
    /// per-vertex normals and texture coordinates; a polygon without them becomes one planar
    /// polygon, with them a fan of triangles (GL polygons are convex). `InvalidOperation` outside
    /// `begin`/`end`; `InvalidValue` if a shape is degenerate (the others are still made).
    pub fn end(&mut self) -> ApiResult {
        let Some((primitive, vertices)) = self.primitive.take() else {
            return self.check(Err(ApiError::InvalidOperation));
        };
        let mut result = Ok(());
        let mut triangle = |ctx: &mut Self, a: usize, b: usize, c: usize| {
            let r = ctx.triangle_from(&vertices, [a, b, c]);
            if result.is_ok() {
                result = r;
            }
        };
        match primitive {
            Primitive::Triangles => {
                for k in (0..vertices.len() / 3).map(|k| 3 * k) {
                    triangle(self, k, k + 1, k + 2);
                }
            }
            Primitive::Quads => {
                for k in (0..vertices.len() / 4).map(|k| 4 * k) {
                    triangle(self, k, k + 1, k + 2);
                    triangle(self, k, k + 2, k + 3);
                }
            }
            Primitive::Polygon => {
                let smooth = vertices
                    .iter()
                    .any(|v| v.normal.is_some() || v.uv.is_some());
                if smooth {
                    for k in 1..vertices.len().saturating_sub(1) {
                        triangle(self, 0, k, k + 1);
                    }
                } else {
                    let world: Vec<Vec3> = vertices
                        .iter()
                        .map(|v| v.transform.point(v.object))
                        .collect();
                    result = self.add_shape(|_| {
                        Ok(Shape::Polygon(Box::new(Polygon::new(
                            &Transform::IDENTITY,
                            &world,
                        )?)))
                    });
                }
                if vertices.len() < 3 {
                    result = result.and(Err(ApiError::InvalidValue));
                }
            }
        }
        if let Err(e) = result {
            self.record_error(e);
        }
        result
    }

    fn triangle_from(&mut self, v: &[PendingVertex], idx: [usize; 3]) -> ApiResult {
        let p = idx.map(|i| v[i].transform.point(v[i].object));
        let normals = idx
            .iter()
            .all(|&i| v[i].normal.is_some())
            .then(|| idx.map(|i| v[i].transform.normal(v[i].normal.expect("checked"))));
        let uvs = idx
            .iter()
            .all(|&i| v[i].uv.is_some())
            .then(|| idx.map(|i| v[i].uv.expect("checked")));
        self.add_shape(|_| {
            Ok(Shape::Triangle(Triangle::new(
                &Transform::IDENTITY,
                p,
                TriangleAttributes { normals, uvs },
            )?))
        })
    }
}
