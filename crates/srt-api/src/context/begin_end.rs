//! Primitives between `begin` and `end`: vertices with their normals and texture coordinates
//! (Mesa's `vbo_exec`).

use super::*;
use srt_core::shape::MeshData;

/// One vertex between `begin` and `end`, with the modelview it was given under.
#[derive(Clone, Copy, Debug)]
pub(super) struct PendingVertex {
    object: Vec3,
    transform: Transform,
    normal: Option<Vec3>,
    uv: Option<Vec2>,
}

impl Context {
    /// Starts a primitive.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] inside another primitive (between `begin` and `end`).
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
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

    /// `begin` from the C API's code.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidEnum`] when `code` is not `GL_TRIANGLES`, `GL_QUADS` or
    /// `GL_POLYGON`; then those of [`Context::begin`].
    pub fn begin_code(&mut self, code: u32) -> ApiResult {
        let r = Primitive::try_from(code);
        let p = self.check(r)?;
        self.begin(p)
    }

    /// Sets the current normal. Vertices given after a normal inside `begin`/`end` carry it
    /// (smooth shading); a triangle without normals on all its vertices is shaded flat.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a component is not finite; the normal is not changed.
    pub fn normal3(&mut self, x: Real, y: Real, z: Real) -> ApiResult {
        let r = finite(&[x, y, z]).map(|_| {
            self.current_normal = Vec3::new(x, y, z);
            self.normal_given |= self.primitive.is_some();
        });
        self.check(r)
    }

    /// Sets the current texture coordinates; like normals, vertices after it carry them.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidValue`] when a coordinate is not finite; they are not changed.
    pub fn tex_coord2(&mut self, s: Real, t: Real) -> ApiResult {
        let r = finite(&[s, t]).map(|_| {
            self.current_uv = Vec2::new(s, t);
            self.uv_given |= self.primitive.is_some();
        });
        self.check(r)
    }

    /// Adds a vertex, placed by the modelview current now.
    ///
    /// # Errors
    ///
    /// Checked in this order; no vertex is added on error:
    /// - [`ApiError::InvalidValue`] when a coordinate is not finite.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin` … `end`.
    /// - [`ApiError::OutOfMemory`] when the primitive's vertex list cannot grow.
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
    /// polygon, with them a fan of triangles (GL polygons are convex). The triangles go into
    /// meshes over the primitive's vertices (one mesh for each run of triangles with the same
    /// attributes: normals on all three corners or not, uvs likewise), in order. Vertices
    /// left over after the last whole triangle or quad are ignored.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] outside `begin` … `end`, with nothing made. Otherwise
    /// the primitive ends, the shapes that can be made are made, and the first of these
    /// errors is returned:
    /// - for a polygon without normals or uvs: [`ApiError::InvalidValue`] when the modelview
    ///   is singular or not finite, [`ApiError::InvalidShape`] with the reason
    ///   [`Polygon::new`] gives (fewer than 3 vertices, zero area, a vertex off the plane),
    ///   or [`ApiError::OutOfMemory`] when the shape list cannot grow;
    /// - for a polygon with normals or uvs: [`ApiError::InvalidShape`] for fewer than 3
    ///   vertices;
    /// - for the triangles, in order of the meshes: [`ApiError::OutOfMemory`] when the
    ///   material list cannot grow, [`ApiError::InvalidShape`] when the mesh store would
    ///   outgrow `u32` indices, or [`ApiError::InvalidShape`] when a triangle is degenerate
    ///   (as [`Triangle::new`] would refuse it), naming the triangle's first vertex in the
    ///   order given; the other triangles are still made.
    pub fn end(&mut self) -> ApiResult {
        let Some((primitive, vertices)) = self.primitive.take() else {
            return self.check(Err(ApiError::InvalidOperation));
        };
        let mut triangles: Vec<[usize; 3]> = Vec::new();
        let mut result = Ok(());
        match primitive {
            Primitive::Triangles => {
                triangles.extend((0..vertices.len() / 3).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]));
            }
            Primitive::Quads => {
                for k in (0..vertices.len() / 4).map(|k| 4 * k) {
                    triangles.push([k, k + 1, k + 2]);
                    triangles.push([k, k + 2, k + 3]);
                }
            }
            Primitive::Polygon => {
                let smooth = vertices
                    .iter()
                    .any(|v| v.normal.is_some() || v.uv.is_some());
                if smooth {
                    triangles.extend((1..vertices.len().saturating_sub(1)).map(|k| [0, k, k + 1]));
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
                    result = result.and(Err(ApiError::InvalidShape(InvalidShape::new(
                        "a polygon needs at least 3 vertices",
                    ))));
                }
            }
        }
        if !triangles.is_empty() {
            let r = self.meshes_from(&vertices, &triangles);
            if result.is_ok() {
                result = r;
            }
        }
        if let Err(e) = result {
            self.record_error(e);
        }
        result
    }

    /// The triangles `idx` over the vertices `v`, as meshes in world space: one for each run
    /// of triangles with the same attributes. `InvalidShape` naming the first vertex (in the
    /// order given) of the first degenerate triangle, if any was.
    fn meshes_from(&mut self, v: &[PendingVertex], idx: &[[usize; 3]]) -> ApiResult {
        let positions: Vec<Vec3> = v.iter().map(|p| p.transform.point(p.object)).collect();
        let normals: Vec<Vec3> = v
            .iter()
            .map(|p| p.normal.map_or(Vec3::Z, |n| p.transform.normal(n)))
            .collect();
        let uvs: Vec<Vec2> = v.iter().map(|p| p.uv.unwrap_or(Vec2::ZERO)).collect();
        let key = |t: &[usize; 3]| {
            (
                t.iter().all(|&i| v[i].normal.is_some()),
                t.iter().all(|&i| v[i].uv.is_some()),
            )
        };
        let mut result = Ok(());
        let mut start = 0;
        while start < idx.len() {
            let k = key(&idx[start]);
            let end = start + idx[start..].iter().take_while(|t| key(t) == k).count();
            let mesh = MeshData {
                positions: positions.clone(),
                normals: k.0.then(|| normals.clone()),
                uvs: k.1.then(|| uvs.clone()),
                triangles: idx[start..end]
                    .iter()
                    .map(|t| t.map(|i| i as u32))
                    .collect(),
            };
            let r = self
                .add_mesh(&Transform::IDENTITY, &mesh)
                .and_then(|dropped| match dropped.first() {
                    None => Ok(()),
                    Some(&k) => Err(ApiError::InvalidShape(
                        InvalidShape::new("triangle has zero area or a vertex that is not finite")
                            .at_vertex(idx[start + k][0]),
                    )),
                });
            if result.is_ok() {
                result = r;
            }
            start = end;
        }
        result
    }
}
