//! Whitted recursion with OpenGL's lighting equation at every hit (SPEC.md §1 and §4).
//!
//! ```text
//! C = e + (1 - t)(ambient + diffuse) + specular        clamped to [0, 1]  (the local part)
//!   + r · C_reflected + t · C_transmitted
//! ```
//!
//! - The viewer is the reversed ray direction, for primary and secondary rays alike (a local
//!   viewer; GL's default infinite viewer makes no sense for reflected rays).
//! - The highlight is the material's [`SpecularModel`]: GL's Blinn–Phong `(N·H)^s` by
//!   default, or Phong's `(R·V)^s`; it is not scaled by `1 - t` (highlights stay on glass).
//! - The transmitted ray is weighted by `t · filter` per colour channel, and shadow rays pass
//!   through transmitting surfaces, multiplying by `t · filter` at each crossing (POV-Ray's
//!   `filter`); the ambient terms are never shadowed.
//! - Total internal reflection sends the transmitted share to the reflected ray. With the
//!   material's `fresnel` flag the split is exact dielectric Fresnel: `(r + t F)` reflected,
//!   `t (1 - F)` transmitted.
//! - Primary rays have depth 1; a hit spawns children only while `depth < max_depth`, and not
//!   a child whose weight along the path falls below the cutoff (POV-Ray's `adc_bailout`).
//! - **The work of one camera ray is bounded.** For the cutoff, the weights of a hit's two
//!   children are `weight · r / s` and `weight · t / s` with `s = max(1, r + t)`: reflection and
//!   transmission together never weigh more than their parent (the colour still adds `r` and
//!   `t` in full). So at each depth the traced rays weigh at most 1 in all, and at most
//!   `1 / cutoff` (255) of them are traced per depth; a material with `r = t = 1` halves the
//!   weight at each hit and stops after 8 levels whatever the depth limit. On top of that, one
//!   camera ray traces at most [`MAX_SECONDARY_RAYS`] reflected and refracted rays (depth
//!   first); the rest are not traced.
//! - Secondary rays start off the surface by [`OFFSET_RELATIVE`] times the hit's magnitude, so
//!   there is no acne at any scale.

use crate::material::{Material, SpecularModel};
use crate::math::{Ray, Real, Rgba, Vec3, OFFSET_RELATIVE};
use crate::scene::Scene;

/// The most reflected and refracted rays that one camera ray may spawn (its ray tree's budget).
pub const MAX_SECONDARY_RAYS: u32 = 1024;

/// Counts of rays traced, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays.
    pub primary: u64,
    /// Reflected and refracted rays.
    pub secondary: u64,
    /// Reflected rays (part of `secondary`).
    pub reflected: u64,
    /// Refracted rays (part of `secondary`).
    pub refracted: u64,
    /// Shadow rays.
    pub shadow: u64,
}

impl RayCounts {
    /// All rays.
    pub fn total(&self) -> u64 {
        self.primary + self.secondary + self.shadow
    }

    /// Adds another count into this one.
    pub fn add(&mut self, o: &RayCounts) {
        self.primary += o.primary;
        self.secondary += o.secondary;
        self.reflected += o.reflected;
        self.refracted += o.refracted;
        self.shadow += o.shadow;
    }
}

/// Traces rays through one scene.
pub struct Tracer<'a> {
    scene: &'a Scene,
    max_depth: u32,
    cutoff: Real,
    /// Secondary rays the current camera ray may still spawn.
    budget: u32,
    /// The rays traced so far.
    pub counts: RayCounts,
}

impl<'a> Tracer<'a> {
    /// A tracer with a depth limit (primary rays are depth 1) and a contribution cutoff.
    pub fn new(scene: &'a Scene, max_depth: u32, cutoff: Real) -> Self {
        Self {
            scene,
            max_depth,
            cutoff,
            budget: MAX_SECONDARY_RAYS,
            counts: RayCounts::default(),
        }
    }

    /// The colour seen along a camera ray (not clamped).
    pub fn trace_primary(&mut self, ray: &Ray) -> Rgba {
        self.trace_primary_hit(ray)
            .unwrap_or(self.scene.parts().background)
    }

    /// [`Tracer::trace_primary`], or `None` when the camera ray hits nothing (for a
    /// transparent background). Each camera ray starts with a full ray-tree budget.
    pub fn trace_primary_hit(&mut self, ray: &Ray) -> Option<Rgba> {
        self.counts.primary += 1;
        self.budget = MAX_SECONDARY_RAYS;
        let (id, t) = self.scene.intersect(ray, 0.0, Real::INFINITY)?;
        Some(self.shade(ray, id, t, 1, 1.0))
    }

    fn trace(&mut self, ray: &Ray, depth: u32, weight: Real) -> Rgba {
        match self.scene.intersect(ray, 0.0, Real::INFINITY) {
            None => self.scene.parts().background,
            Some((id, t)) => self.shade(ray, id, t, depth, weight),
        }
    }

    fn shade(&mut self, ray: &Ray, id: u32, t: Real, depth: u32, weight: Real) -> Rgba {
        let scene = self.scene;
        // Texture coordinates only for a textured material (a sphere's costly trigonometry).
        let material = scene.material(id);
        let sp = scene.surface_with(id, ray, t, material.texture.is_some());
        let textured = scene.textured(material, sp.uv);
        let m = &textured;
        let d = ray.dir.normalize();
        // Face the normals toward the incoming ray; remember whether we were inside.
        let entering = sp.normal.dot(d) < 0.0;
        let (n, mut ns) = if entering {
            (sp.normal, sp.shading_normal)
        } else {
            (-sp.normal, -sp.shading_normal)
        };
        if ns.dot(d) >= 0.0 {
            ns = n;
        }
        let p = sp.point;
        let eps = OFFSET_RELATIVE
            * (p.abs().max_element() + ray.origin.abs().max_element() + t * ray.dir.length());
        let alpha = m.diffuse.w;

        if !scene.parts().lighting {
            return m.diffuse;
        }
        let local = self.local(m, p, n, ns, -d, eps);
        let mut color = local.clamp(Vec3::ZERO, Vec3::ONE);

        if depth < self.max_depth {
            let (mut r, mut tr) = (m.reflectivity, m.transmission);
            let mut refracted = None;
            if tr > 0.0 {
                let eta = if entering {
                    1.0 / m.refraction_index
                } else {
                    m.refraction_index
                };
                match refract(d, ns, eta) {
                    None => {
                        r += tr;
                        tr = 0.0;
                    }
                    Some(dir) => {
                        if m.fresnel {
                            let f = fresnel_dielectric(-d.dot(ns), eta);
                            r += tr * f;
                            tr *= 1.0 - f;
                        }
                        refracted = Some(dir);
                    }
                }
            }
            // Reflection and transmission together weigh at most their parent (module docs).
            let share = weight / (r + tr).max(1.0);
            if r > 0.0 && share * r >= self.cutoff && self.take_budget() {
                let mut dir = reflect(d, ns);
                if dir.dot(n) <= 0.0 {
                    dir = reflect(d, n);
                }
                self.counts.secondary += 1;
                self.counts.reflected += 1;
                let c = self.trace(&Ray::new(p + n * eps, dir), depth + 1, share * r);
                color += c.truncate() * r;
            }
            if let Some(dir) = refracted {
                // Per channel: the filter colour tints what is seen through the surface.
                // Clamped as shadow rays clamp it, so no child outweighs its parent.
                let tint = (m.filter * tr).min(Vec3::ONE);
                let w = tint.max_element();
                if w > 0.0 && share * w >= self.cutoff && self.take_budget() {
                    self.counts.secondary += 1;
                    self.counts.refracted += 1;
                    let c = self.trace(&Ray::new(p - n * eps, dir), depth + 1, share * w);
                    color += c.truncate() * tint;
                }
            }
        }
        color.extend(alpha)
    }

    /// Takes one secondary ray from the camera ray's budget; false when it is spent.
    fn take_budget(&mut self) -> bool {
        let left = self.budget > 0;
        self.budget = self.budget.saturating_sub(1);
        left
    }

    /// The local part: emission, ambient, and each light's diffuse and specular with shadows.
    fn local(&mut self, m: &Material, p: Vec3, n: Vec3, ns: Vec3, view: Vec3, eps: Real) -> Vec3 {
        let parts = self.scene.parts();
        let mut ambient_diffuse = m.ambient.truncate() * parts.ambient.truncate();
        let mut specular = Vec3::ZERO;
        for light in &parts.lights {
            let (l, dist, factor) = light.toward(p);
            if factor == 0.0 {
                continue;
            }
            ambient_diffuse += m.ambient.truncate() * light.ambient.truncate() * factor;
            let ndl = ns.dot(l);
            if ndl <= 0.0 || n.dot(l) <= 0.0 {
                continue;
            }
            self.counts.shadow += 1;
            let origin = p + n * eps;
            let reach = if dist.is_finite() {
                (light.position.truncate() / light.position.w - origin).length()
            } else {
                dist
            };
            let shadow = self.scene.transmittance(&Ray::new(origin, l), 0.0, reach);
            if shadow == Vec3::ZERO {
                continue;
            }
            let f = shadow * factor;
            ambient_diffuse += m.diffuse.truncate() * light.diffuse.truncate() * (f * ndl);
            // A material or light without specular adds exactly nothing (0 times a finite
            // product): skip the power.
            if m.specular.truncate() == Vec3::ZERO || light.specular.truncate() == Vec3::ZERO {
                continue;
            }
            let cosine = match m.specular_model {
                SpecularModel::BlinnPhong => ns.dot((l + view).normalize_or_zero()),
                SpecularModel::Phong => reflect(-l, ns).dot(view),
            };
            if cosine > 0.0 {
                specular += m.specular.truncate()
                    * light.specular.truncate()
                    * (f * cosine.powf(m.shininess));
            }
        }
        m.emission.truncate() + ambient_diffuse * (1.0 - m.transmission) + specular
    }
}

/// Mirror reflection of unit `d` about unit `n`.
#[inline]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - n * (2.0 * d.dot(n))
}

/// Snell refraction of unit `d` through unit `n` (facing against `d`) with `eta = n_from /
/// n_to`; `None` on total internal reflection.
#[inline]
pub fn refract(d: Vec3, n: Vec3, eta: Real) -> Option<Vec3> {
    let cos_i = -d.dot(n);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        return None;
    }
    Some((d * eta + n * (eta * cos_i - k.sqrt())).normalize())
}

/// Exact unpolarised Fresnel reflectance of a dielectric interface for the incident cosine
/// `cos_i` (on the incident side) and `eta = n_from / n_to`; 1 under total internal reflection.
#[inline]
pub fn fresnel_dielectric(cos_i: Real, eta: Real) -> Real {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    // With n_t / n_i = 1 / eta.
    let r_parallel = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let r_perp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (r_parallel * r_parallel + r_perp * r_perp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn refraction_obeys_snell() {
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        let t = refract(d, Vec3::Y, 1.0 / 1.5).unwrap();
        let sin_i = d.x;
        let sin_t = t.x;
        assert_relative_eq!(sin_i, 1.5 * sin_t, epsilon = 1e-6);
        // Normal incidence passes straight.
        assert_relative_eq!(refract(-Vec3::Y, Vec3::Y, 1.0 / 1.5).unwrap().y, -1.0);
    }

    #[test]
    fn total_internal_reflection_past_critical_angle() {
        // Leaving glass (1.5) into air: the critical angle is asin(1/1.5) ≈ 41.8°.
        let critical = (1.0 / 1.5 as Real).asin();
        let at = |angle: Real| Vec3::new(angle.sin(), -angle.cos(), 0.0);
        assert!(refract(at(critical - 0.01), Vec3::Y, 1.5).is_some());
        assert!(refract(at(critical + 0.01), Vec3::Y, 1.5).is_none());
        assert_eq!(fresnel_dielectric((critical + 0.01).cos(), 1.5), 1.0);
    }

    #[test]
    fn mirror_glass_ray_trees_are_bounded_at_any_depth() {
        use crate::material::Material;
        use crate::math::Transform;
        use crate::scene::{Scene, SceneParts};
        use crate::shape::{Shape, Sphere};
        // Concentric spheres of reflectivity 1 and transmission 1, the ray starting between
        // them: each hit spawns two children of the parent's full weight, so without the
        // shared cutoff a depth of 64 meant up to 2^63 rays. `mirror` adds an outer mirror
        // sphere, so that no ray ever escapes.
        let scene = |mirror: bool| {
            let mut parts = SceneParts::default();
            let glass = Material {
                reflectivity: 1.0,
                transmission: 1.0,
                refraction_index: 1.5,
                ..Material::default()
            };
            for radius in [1.0, 2.0] {
                let m = parts.add_material(glass);
                let s = Sphere::new(&Transform::IDENTITY, Vec3::ZERO, radius).unwrap();
                parts.add_shape(Shape::Sphere(s), m);
            }
            if mirror {
                let m = parts.add_material(Material {
                    reflectivity: 1.0,
                    ..Material::default()
                });
                let s = Sphere::new(&Transform::IDENTITY, Vec3::ZERO, 10.0).unwrap();
                parts.add_shape(Shape::Sphere(s), m);
            }
            Scene::new(parts).unwrap()
        };
        let ray = Ray::new(
            Vec3::new(0.0, 0.0, 1.5),
            Vec3::new(0.3, 0.1, -1.0).normalize(),
        );
        let glass = scene(false);
        let mut tracer = Tracer::new(&glass, 64, 1.0 / 255.0);
        assert!(tracer.trace_primary(&ray).is_finite());
        // Weights halve at each hit: 8 levels, at most 2 + 4 + … + 256 = 510 children.
        assert!(tracer.counts.secondary > 8, "{:?}", tracer.counts);
        assert!(tracer.counts.secondary <= 510, "{:?}", tracer.counts);
        // With no cutoff and no way out, the budget ends it.
        let closed = scene(true);
        let mut unbounded = Tracer::new(&closed, 64, 0.0);
        unbounded.trace_primary(&ray);
        assert_eq!(unbounded.counts.secondary, MAX_SECONDARY_RAYS as u64);
    }

    #[test]
    fn fresnel_at_normal_incidence() {
        // ((1 - 1.5) / (1 + 1.5))² = 0.04
        assert_relative_eq!(fresnel_dielectric(1.0, 1.0 / 1.5), 0.04, epsilon = 1e-6);
        assert_relative_eq!(fresnel_dielectric(1.0, 1.5), 0.04, epsilon = 1e-6);
    }
}
