//! Training: the loss (with differentiable FK and its pose gradient), one optimisation step and the
//! training loop.
pub mod config;
pub mod loss;
pub mod pose_loss_grad;
pub mod torch_fk;
pub mod train;
pub mod train_step;
