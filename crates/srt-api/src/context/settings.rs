//! Render settings: clear colour, super sampling, depth, threads, debug channels (Mesa's `enable.c`).

use super::*;

impl Context {
    /// The clear colour: what rays that hit nothing see; its alpha is the background alpha.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// The colour is not changed on error.
    pub fn clear_color(&mut self, c: Rgba) -> ApiResult {
        self.set_state(c.is_finite(), |ctx| ctx.clear_color = c)
    }

    /// The clear colour.
    pub fn clear_value(&self) -> Rgba {
        self.clear_color
    }

    /// Super sampling on or off (off by default, as in the seed).
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] between `begin` and `end`; the switch is not changed.
    pub fn super_sampling_enabled(&mut self, on: bool) -> ApiResult {
        self.set_state(true, |c| c.super_sampling = on)
    }

    /// The super-sampling grid: `n`×`n` samples per pixel, 1 to 16 (2 by default).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `n` is outside 1 to 16.
    ///
    /// The grid is not changed on error.
    pub fn super_sampling(&mut self, n: u32) -> ApiResult {
        self.set_state((1..=16).contains(&n), |c| c.super_sampling_n = n)
    }

    /// How the super samples are placed (regular grid by default).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] for [`SuperSamplingMode::Adaptive`] with a `threshold` that is
    ///   negative or not finite.
    ///
    /// The mode is not changed on error.
    pub fn super_sampling_mode(&mut self, mode: SuperSamplingMode) -> ApiResult {
        let valid = match mode {
            SuperSamplingMode::Adaptive { threshold } => threshold.is_finite() && threshold >= 0.0,
            _ => true,
        };
        self.set_state(valid, |c| c.super_sampling_mode = mode)
    }

    /// Depth limit of the recursion, 1 to 64 (6 by default; primary rays are depth 1).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `depth` is outside 1 to 64.
    ///
    /// The limit is not changed on error.
    pub fn max_depth(&mut self, depth: u32) -> ApiResult {
        self.set_state((1..=64).contains(&depth), |c| c.max_depth = depth)
    }

    /// Worker threads for rendering; 0 means one per core (the default).
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `n` is over 1024.
    ///
    /// The count is not changed on error.
    pub fn threads(&mut self, n: usize) -> ApiResult {
        self.set_state(n <= 1024, |c| c.threads = n)
    }

    /// Renders a debug channel (depth, normal, shape id) of the centre rays instead of the
    /// colour, or the colour again with `None`.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] between `begin` and `end`; the channel is not changed.
    pub fn aov(&mut self, aov: Option<Aov>) -> ApiResult {
        self.set_state(true, |c| c.aov = aov)
    }

    /// Makes camera rays that hit nothing transparent (alpha 0) and edges coverage-weighted
    /// with straight alpha, for images composited later
    /// ([`RenderSettings::transparent_background`]); off by default.
    ///
    /// # Errors
    ///
    /// [`ApiError::InvalidOperation`] between `begin` and `end`; the switch is not changed.
    pub fn transparent_background(&mut self, on: bool) -> ApiResult {
        self.set_state(true, |c| c.transparent_background = on)
    }

    /// The render settings that the state describes.
    pub fn render_settings(&self) -> RenderSettings {
        let n = self.super_sampling_n;
        let sampling = match (self.super_sampling, self.super_sampling_mode) {
            (false, _) => Sampling::Single,
            (true, SuperSamplingMode::Grid) => Sampling::Grid { n },
            (true, SuperSamplingMode::Jittered { seed }) => Sampling::Jittered { n, seed },
            (true, SuperSamplingMode::Adaptive { threshold }) => {
                Sampling::Adaptive { n, threshold }
            }
        };
        RenderSettings {
            width: self.width,
            height: self.height,
            sampling,
            max_depth: self.max_depth,
            threads: self.threads,
            aov: self.aov,
            transparent_background: self.transparent_background,
            ..RenderSettings::default()
        }
    }
}
