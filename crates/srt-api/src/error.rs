use thiserror::Error;

/// An API error, with OpenGL's codes. A call that fails changes nothing; the first error is
/// also kept in the context until [`crate::Context::get_error`] takes it (GL's sticky flag).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Error)]
pub enum ApiError {
    /// An enum argument is not one of the allowed values.
    #[error("invalid enum")]
    InvalidEnum,
    /// A numeric argument is out of range or degenerate (zero radius, NaN, collinear polygon).
    #[error("invalid value")]
    InvalidValue,
    /// The call is not allowed in the current state (a shape outside begin/end scene, nesting).
    #[error("invalid operation")]
    InvalidOperation,
    /// A push on a full matrix stack.
    #[error("stack overflow")]
    StackOverflow,
    /// A pop of the last matrix on a stack.
    #[error("stack underflow")]
    StackUnderflow,
    /// Memory could not be had.
    #[error("out of memory")]
    OutOfMemory,
    /// A shape's input was degenerate; the reason says what and, where one is at fault,
    /// which vertex. OpenGL would say `INVALID_VALUE`, and [`ApiError::code`] does.
    #[error("{0}")]
    InvalidShape(srt_core::shape::InvalidShape),
}

impl ApiError {
    /// The OpenGL code: `INVALID_ENUM` 0x0500 … `OUT_OF_MEMORY` 0x0505.
    pub fn code(self) -> u32 {
        match self {
            ApiError::InvalidEnum => 0x0500,
            ApiError::InvalidValue | ApiError::InvalidShape(_) => 0x0501,
            ApiError::InvalidOperation => 0x0502,
            ApiError::StackOverflow => 0x0503,
            ApiError::StackUnderflow => 0x0504,
            ApiError::OutOfMemory => 0x0505,
        }
    }
}

impl From<std::collections::TryReserveError> for ApiError {
    fn from(_: std::collections::TryReserveError) -> Self {
        ApiError::OutOfMemory
    }
}

impl From<srt_core::shape::InvalidShape> for ApiError {
    /// Keeps the reason: [`ApiError::InvalidShape`].
    fn from(e: srt_core::shape::InvalidShape) -> Self {
        ApiError::InvalidShape(e)
    }
}

impl From<srt_core::render::RenderError> for ApiError {
    /// Memory or threads that could not be had are `OutOfMemory`; a size or camera the
    /// renderer refuses is `InvalidValue`.
    fn from(e: srt_core::render::RenderError) -> Self {
        use srt_core::render::RenderError;
        match e {
            RenderError::Threads(_) | RenderError::OutOfMemory(_) => ApiError::OutOfMemory,
            RenderError::BadSize(..)
            | RenderError::SingularCamera
            | RenderError::OutsideImage(_) => ApiError::InvalidValue,
        }
    }
}
