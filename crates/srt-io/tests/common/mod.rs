//! A SceneSink that records the calls a loader makes.
#![allow(dead_code)]

use srt_api::{ApiResult, SceneSink};
use srt_core::light::Light;
use srt_core::material::Material;
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::shape::TriangleAttributes;

/// One recorded call.
#[derive(Debug, PartialEq, Clone)]
pub enum Call {
    Size(u32, u32),
    Perspective(Real, Real, Real),
    LookAt(Vec3, Vec3, Vec3),
    Clear(Rgba),
    Ambient(Rgba),
    Depth(u32),
    Begin,
    LightIndex(usize),
    Enable(usize, bool),
    LightAmbient(Rgba),
    LightDiffuse(Rgba),
    LightSpecular(Rgba),
    LightPosition(Vec4),
    AddLight(Light),
    Material(Material),
    Sphere(Vec3, Real),
    Polygon(Vec<Vec3>),
    Cone(Vec3, Real, Vec3, Real),
    Triangle([Vec3; 3], bool),
    Texture(srt_core::texture::Texture),
    End,
}

#[derive(Default)]
pub struct Recorder(pub Vec<Call>);

impl SceneSink for Recorder {
    fn set_size(&mut self, w: u32, h: u32) -> ApiResult {
        self.0.push(Call::Size(w, h));
        Ok(())
    }
    fn perspective(&mut self, f: Real, a: Real, n: Real) -> ApiResult {
        self.0.push(Call::Perspective(f, a, n));
        Ok(())
    }
    fn look_at(&mut self, e: Vec3, c: Vec3, u: Vec3) -> ApiResult {
        self.0.push(Call::LookAt(e, c, u));
        Ok(())
    }
    fn clear_color(&mut self, c: Rgba) -> ApiResult {
        self.0.push(Call::Clear(c));
        Ok(())
    }
    fn light_model_ambient(&mut self, c: Rgba) -> ApiResult {
        self.0.push(Call::Ambient(c));
        Ok(())
    }
    fn max_depth(&mut self, d: u32) -> ApiResult {
        self.0.push(Call::Depth(d));
        Ok(())
    }
    fn begin_scene(&mut self) -> ApiResult {
        self.0.push(Call::Begin);
        Ok(())
    }
    fn light_index(&mut self, i: usize) -> ApiResult {
        self.0.push(Call::LightIndex(i));
        Ok(())
    }
    fn enable_light(&mut self, i: usize, on: bool) -> ApiResult {
        self.0.push(Call::Enable(i, on));
        Ok(())
    }
    fn light_ambient(&mut self, c: Rgba) -> ApiResult {
        self.0.push(Call::LightAmbient(c));
        Ok(())
    }
    fn light_diffuse(&mut self, c: Rgba) -> ApiResult {
        self.0.push(Call::LightDiffuse(c));
        Ok(())
    }
    fn light_specular(&mut self, c: Rgba) -> ApiResult {
        self.0.push(Call::LightSpecular(c));
        Ok(())
    }
    fn light_position(&mut self, p: Vec4) -> ApiResult {
        self.0.push(Call::LightPosition(p));
        Ok(())
    }
    fn add_light(&mut self, l: Light) -> ApiResult {
        self.0.push(Call::AddLight(l));
        Ok(())
    }
    fn set_material(&mut self, m: Material) -> ApiResult {
        self.0.push(Call::Material(m));
        Ok(())
    }
    fn create_sphere(&mut self, c: Vec3, r: Real) -> ApiResult {
        self.0.push(Call::Sphere(c, r));
        Ok(())
    }
    fn create_polygon(&mut self, v: &[Vec3]) -> ApiResult {
        self.0.push(Call::Polygon(v.to_vec()));
        Ok(())
    }
    fn create_cone(&mut self, b: Vec3, br: Real, a: Vec3, ar: Real) -> ApiResult {
        self.0.push(Call::Cone(b, br, a, ar));
        Ok(())
    }
    fn create_triangle(&mut self, v: [Vec3; 3], a: TriangleAttributes) -> ApiResult {
        self.0.push(Call::Triangle(v, a.normals.is_some()));
        Ok(())
    }
    fn create_texture(&mut self, t: srt_core::texture::Texture) -> ApiResult<u32> {
        self.0.push(Call::Texture(t));
        Ok(self
            .0
            .iter()
            .filter(|c| matches!(c, Call::Texture(_)))
            .count() as u32
            - 1)
    }
    fn end_scene(&mut self) -> ApiResult {
        self.0.push(Call::End);
        Ok(())
    }
}
