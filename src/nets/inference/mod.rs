//! Fast CPU inference: a network folded into f32 matrices with SIMD kernels, and libtorch's thread
//! settings.
pub mod fold;
pub mod gemm;
pub mod threads;
