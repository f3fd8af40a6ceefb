//! The original's global objects: its constants, and the variables a program may assign.

use crate::srtReal;
use srt_api::original::{color, matrix, vector, Color, Vector3};
use std::ffi::c_int;

/// `SRT_PI`: 3.1415926536, the original's ten decimals.
#[no_mangle]
pub static SRT_PI: srtReal = srt_api::original::PI;
/// `SRT_ONE_THIRD`.
#[no_mangle]
pub static SRT_ONE_THIRD: srtReal = srt_api::original::ONE_THIRD;

/// `SRT_VECTOR3_ZERO`.
#[no_mangle]
pub static SRT_VECTOR3_ZERO: Vector3 = vector::ZERO;
/// `SRT_VECTOR3_UNIT_X`.
#[no_mangle]
pub static SRT_VECTOR3_UNIT_X: Vector3 = vector::UNIT_X;
/// `SRT_VECTOR3_UNIT_Y`.
#[no_mangle]
pub static SRT_VECTOR3_UNIT_Y: Vector3 = vector::UNIT_Y;
/// `SRT_VECTOR3_UNIT_Z`.
#[no_mangle]
pub static SRT_VECTOR3_UNIT_Z: Vector3 = vector::UNIT_Z;

/// `SRT_RED`.
#[no_mangle]
pub static SRT_RED: Color = color::RED;
/// `SRT_GREEN`.
#[no_mangle]
pub static SRT_GREEN: Color = color::GREEN;
/// `SRT_BLUE`.
#[no_mangle]
pub static SRT_BLUE: Color = color::BLUE;
/// `SRT_WHITE`.
#[no_mangle]
pub static SRT_WHITE: Color = color::WHITE;
/// `SRT_BLACK`.
#[no_mangle]
pub static SRT_BLACK: Color = color::BLACK;
/// `SRT_ZERO`.
#[no_mangle]
pub static SRT_ZERO: Color = color::ZERO;
/// `SRT_YELLOW`.
#[no_mangle]
pub static SRT_YELLOW: Color = color::YELLOW;
/// `SRT_PURPLE`.
#[no_mangle]
pub static SRT_PURPLE: Color = color::PURPLE;

/// `SRT_MATRIX44_IDENTITY`.
#[no_mangle]
pub static SRT_MATRIX44_IDENTITY: matrix::Matrix44 = matrix::IDENTITY;

/// `SRT_LIGHT0`: a plain modifiable int, 0, as in the original (usable with `srtLightIndex`).
#[no_mangle]
pub static mut SRT_LIGHT0: c_int = 0;
/// `SRT_LIGHT1`: 1.
#[no_mangle]
pub static mut SRT_LIGHT1: c_int = 1;
/// `SRT_LIGHT2`: 2.
#[no_mangle]
pub static mut SRT_LIGHT2: c_int = 2;
/// `SRT_LIGHT3`: 3.
#[no_mangle]
pub static mut SRT_LIGHT3: c_int = 3;
/// `SRT_LIGHT4`: 4.
#[no_mangle]
pub static mut SRT_LIGHT4: c_int = 4;

/// `SRT_MODELVIEW`: the original's modifiable int 0 (the compatibility `srtMatrixMode` takes
/// 0 and 1, and `srt.h`'s codes).
#[no_mangle]
pub static mut SRT_MODELVIEW: c_int = 0;
/// `SRT_PROJECTION`: the original's modifiable int 1.
#[no_mangle]
pub static mut SRT_PROJECTION: c_int = 1;
