//! The paper's three IKNet architectures and what they share: the layer spec, input encoding and
//! normalisation, and the network type behind [`crate::nets::PoseToJoints`].
pub mod arch;
pub mod build;
pub mod focused;
pub mod improved;
pub mod input;
pub mod input_encoding;
pub mod model;
pub mod normalization;
pub mod original;
