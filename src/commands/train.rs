//! `train`: one IKNet trained into a model folder.
use crate::error::Result;
use crate::kinematics::ArmChain;
use crate::robot::load_urdf;
use crate::train::{train_model, TrainArgs};
use std::path::Path;

pub fn train(urdf: &Path, args: &TrainArgs, out: &Path) -> Result<String> {
    let chain = ArmChain::from_model(&load_urdf(urdf)?, 0.0)?;
    let report = train_model(&chain, args, out)?;
    Ok(format!(
        "model written to {}\n{}",
        out.display(),
        report.to_text("synthetic test split")
    ))
}
