use crate::ApiError;

/// Which matrix stack the matrix calls edit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MatrixMode {
    /// Places shapes and lights (GL's `MODELVIEW`, code 0x1700).
    ModelView,
    /// **The camera's pose**, camera to world (code 0x1701). Unlike GL, this is not the lens:
    /// the lens is set by `perspective`, `frustum` and `ortho`.
    Projection,
}

impl MatrixMode {
    /// The C API's code.
    pub fn code(self) -> u32 {
        match self {
            MatrixMode::ModelView => 0x1700,
            MatrixMode::Projection => 0x1701,
        }
    }
}

impl TryFrom<u32> for MatrixMode {
    type Error = ApiError;
    fn try_from(code: u32) -> Result<Self, ApiError> {
        match code {
            0x1700 => Ok(MatrixMode::ModelView),
            0x1701 => Ok(MatrixMode::Projection),
            _ => Err(ApiError::InvalidEnum),
        }
    }
}

/// What `begin` … `end` assembles from its vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// Every three vertices make a triangle (code 0x0004); leftovers are dropped, as in GL.
    Triangles,
    /// Every four vertices make a quad, traced as two triangles (code 0x0007).
    Quads,
    /// All vertices make one polygon (code 0x0009).
    Polygon,
}

impl Primitive {
    /// The C API's code (GL's values).
    pub fn code(self) -> u32 {
        match self {
            Primitive::Triangles => 0x0004,
            Primitive::Quads => 0x0007,
            Primitive::Polygon => 0x0009,
        }
    }
}

impl TryFrom<u32> for Primitive {
    type Error = ApiError;
    fn try_from(code: u32) -> Result<Self, ApiError> {
        match code {
            0x0004 => Ok(Primitive::Triangles),
            0x0007 => Ok(Primitive::Quads),
            0x0009 => Ok(Primitive::Polygon),
            _ => Err(ApiError::InvalidEnum),
        }
    }
}

/// How super sampling places its `n`×`n` samples when it is on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SuperSamplingMode {
    /// A regular grid centred in the pixel (the default).
    Grid,
    /// One random point per grid cell, from a seed.
    Jittered {
        /// The seed.
        seed: u64,
    },
    /// POV-Ray-style adaptive: super sample only where neighbours differ by more than the
    /// threshold (sum of absolute RGB differences; 0.3 is POV-Ray's default).
    Adaptive {
        /// The threshold.
        threshold: srt_core::math::Real,
    },
}
