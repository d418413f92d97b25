//! Networks from files: the project's checkpoints, PyTorch pickles, TorchScript, ONNX and the
//! upstream IKNet's weights.
pub mod checkpoint;
pub mod onnx;
pub mod onnx_fold;
pub mod pth;
pub mod torchscript;
pub mod upstream;
