//! Training loop (paper §3.1.4): Adam (lr 1e-3, weight decay 1e-5 as L2 like
//! `torch.optim.Adam`), batch 128, ReduceLROnPlateau (factor 0.5, patience 5, PyTorch's
//! default relative threshold 1e-4) and early stopping on validation loss (patience 10,
//! best weights restored). Determinism: `tch::manual_seed(seed)` before initialisation
//! (also drives dropout) and a ChaCha8 RNG seeded with `seed` for shuffling; with one
//! intra-op thread the same seed and data give bit-identical weights.
use crate::error::{bail_as, err_as, Context, Result};
use crate::kinematics::Joints;
use crate::nets::architectures::arch::ArchSpec;
use crate::nets::architectures::input::{joints_to_tensor, poses_to_tensor};
use crate::nets::architectures::model::IkNet;
use crate::nets::architectures::normalization::Normalization;
use crate::nets::training::config::TrainConfig;
use crate::nets::training::torch_fk::TorchFk;
use crate::nets::training::train_step::Trainer;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::PathBuf;
use tch::{nn, Tensor};

/// Poses and joints of one split (the caller decides the train/val split).
#[derive(Clone, Copy, Debug)]
pub struct Dataset<'a> {
    pub poses: &'a [[f64; 7]],
    pub joints: &'a [Joints],
}

impl Dataset<'_> {
    fn check(&self, what: &str) -> Result<()> {
        if self.poses.is_empty() || self.poses.len() != self.joints.len() {
            bail_as!(
                Training,
                "{what} set: need equally many (>0) poses and joints, got {} and {}",
                self.poses.len(),
                self.joints.len()
            );
        }
        Ok(())
    }

    /// sha256 over the poses then the joints as little-endian f64 bytes.
    pub fn sha256(&self) -> String {
        let mut h = Sha256::new();
        for p in self.poses {
            p.iter().for_each(|v| h.update(v.to_le_bytes()));
        }
        for j in self.joints {
            j.iter().for_each(|v| h.update(v.to_le_bytes()));
        }
        format!("{:x}", h.finalize())
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    pub epoch: usize,
    pub train_loss: f64,
    pub val_loss: f64,
    pub val_joint_mse: f64,
    pub lr: f64,
}

pub struct TrainOutcome {
    /// Best-validation weights, finalized for inference.
    pub net: IkNet,
    pub history: Vec<EpochRecord>,
    pub best_epoch: usize,
    pub best_val_loss: f64,
    pub dataset_sha256: String,
}

/// PyTorch ReduceLROnPlateau(mode="min", threshold=1e-4 relative, cooldown 0).
struct Plateau {
    best: f64,
    bad: usize,
    patience: usize,
    factor: f64,
}

impl Plateau {
    fn new(cfg: &TrainConfig) -> Self {
        Plateau {
            best: f64::INFINITY,
            bad: 0,
            patience: cfg.plateau_patience,
            factor: cfg.plateau_factor,
        }
    }

    fn step(&mut self, metric: f64, lr: f64) -> f64 {
        if metric < self.best * (1.0 - 1e-4) {
            self.best = metric;
            self.bad = 0;
        } else {
            self.bad += 1;
        }
        if self.bad > self.patience {
            self.bad = 0;
            return lr * self.factor;
        }
        lr
    }
}

fn snapshot(vs: &nn::VarStore) -> Vec<(String, Tensor)> {
    let mut v: Vec<(String, Tensor)> = vs
        .variables()
        .into_iter()
        .map(|(k, t)| (k, t.detach().copy()))
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

fn restore(vs: &nn::VarStore, snap: &[(String, Tensor)]) -> Result<()> {
    let vars = vs.variables();
    tch::no_grad(|| -> Result<()> {
        for (k, t) in snap {
            let mut v = vars
                .get(k)
                .ok_or_else(|| err_as!(Training, "restore: variable {k} vanished"))?
                .shallow_clone();
            v.f_copy_(t)?;
        }
        Ok(())
    })
}

/// A split as the trainer takes it: input and joint tensors and the f64 poses they came from.
struct SplitTensors<'a> {
    inputs: Tensor,
    joints: Tensor,
    poses: &'a [[f64; 7]],
}

impl<'a> SplitTensors<'a> {
    fn new(set: Dataset<'a>) -> Result<Self> {
        Ok(SplitTensors {
            inputs: poses_to_tensor(set.poses)?,
            joints: joints_to_tensor(set.joints)?,
            poses: set.poses,
        })
    }
}

/// Early stopping: the best validation loss so far, its epoch, the epochs since, and the
/// weights that reached it.
struct Best {
    val_loss: f64,
    epoch: usize,
    since: usize,
    weights: Vec<(String, Tensor)>,
}

impl Best {
    /// Takes this epoch's validation loss, snapshotting the weights on a new best; true once
    /// `patience` epochs in a row brought none.
    fn stop_after(
        &mut self,
        epoch: usize,
        val_loss: f64,
        trainer: &Trainer,
        patience: usize,
    ) -> bool {
        if val_loss < self.val_loss {
            self.val_loss = val_loss;
            self.epoch = epoch;
            self.since = 0;
            self.weights = snapshot(trainer.net().var_store());
            false
        } else {
            self.since += 1;
            self.since >= patience
        }
    }
}

/// The per-epoch CSV of `TrainConfig::curve_csv`, flushed after every row.
struct Curve {
    writer: csv::Writer<std::fs::File>,
    path: PathBuf,
}

impl Curve {
    /// Creates the file with its header, if the configuration asks for one.
    fn create(cfg: &TrainConfig) -> Result<Option<Curve>> {
        let Some(p) = &cfg.curve_csv else {
            return Ok(None);
        };
        let mut w = csv::Writer::from_path(p)
            .with_context(|| format!("creating training curve {}", p.display()))?;
        w.write_record(["epoch", "train_loss", "val_loss", "val_joint_mse", "lr"])?;
        Ok(Some(Curve {
            writer: w,
            path: p.clone(),
        }))
    }

    fn write(&mut self, rec: &EpochRecord) -> Result<()> {
        self.writer
            .write_record([
                rec.epoch.to_string(),
                rec.train_loss.to_string(),
                rec.val_loss.to_string(),
                rec.val_joint_mse.to_string(),
                rec.lr.to_string(),
            ])
            .with_context(|| format!("writing {}", self.path.display()))?;
        self.writer.flush()?;
        Ok(())
    }
}

fn check_inputs(train_set: &Dataset, val_set: &Dataset, cfg: &TrainConfig) -> Result<()> {
    train_set.check("training")?;
    val_set.check("validation")?;
    if cfg.batch_size == 0 || cfg.max_epochs == 0 {
        bail_as!(
            Training,
            "TrainConfig: batch_size and max_epochs must be > 0"
        );
    }
    if !(cfg.lr > 0.0 && cfg.lr.is_finite()) {
        bail_as!(Training, "TrainConfig: lr must be positive, got {}", cfg.lr);
    }
    Ok(())
}

fn progress_bar(spec: &ArchSpec, cfg: &TrainConfig) -> ProgressBar {
    let bar = ProgressBar::new(cfg.max_epochs as u64);
    if !cfg.show_progress {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix(spec.architecture_name());
    bar
}

/// One pass over the training split in batches of `order`: the sample-weighted mean batch loss.
fn train_epoch(
    trainer: &mut Trainer,
    train: &SplitTensors,
    order: &[i64],
    batch_size: usize,
    epoch: usize,
) -> Result<f64> {
    let n = train.poses.len();
    let (mut sum, mut count) = (0.0, 0usize);
    for batch in order.chunks(batch_size) {
        let len = batch.len();
        // BatchNorm cannot normalise a batch of one sample in training mode; drop such a
        // trailing batch (PyTorch would raise).
        if len < 2 && n >= 2 {
            continue;
        }
        let l = trainer.step(&train.inputs, &train.joints, train.poses, batch)?;
        if !l.is_finite() {
            bail_as!(
                Training,
                "training diverged: non-finite loss at epoch {epoch}"
            );
        }
        sum += l * len as f64;
        count += len;
    }
    Ok(sum / count.max(1) as f64)
}

pub fn train(
    spec: &ArchSpec,
    fk: &TorchFk,
    train_set: Dataset,
    val_set: Dataset,
    cfg: &TrainConfig,
) -> Result<TrainOutcome> {
    check_inputs(&train_set, &val_set, cfg)?;
    let norm = if cfg.normalize {
        Normalization::from_data(train_set.poses, train_set.joints)?
    } else {
        Normalization::identity(fk.dof())
    };
    let train_data = SplitTensors::new(train_set)?;
    let val_data = SplitTensors::new(val_set)?;

    let _rng_guard = crate::nets::architectures::model::torch_rng_lock();
    tch::manual_seed(cfg.seed as i64);
    let mut trainer = Trainer::new_rng_locked(spec, norm, fk, cfg)?;
    let mut lr = cfg.lr;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let mut plateau = Plateau::new(cfg);
    let bar = progress_bar(spec, cfg);
    let mut curve = Curve::create(cfg)?;

    let mut order: Vec<i64> = (0..train_set.poses.len() as i64).collect();
    let mut history = Vec::new();
    let mut best = Best {
        val_loss: f64::INFINITY,
        epoch: 0,
        since: 0,
        weights: snapshot(trainer.net().var_store()),
    };
    for epoch in 1..=cfg.max_epochs {
        order.shuffle(&mut rng);
        let train_loss = train_epoch(&mut trainer, &train_data, &order, cfg.batch_size, epoch)?;
        let (val_loss, val_mse) =
            trainer.evaluate(&val_data.inputs, &val_data.joints, val_data.poses)?;
        let rec = EpochRecord {
            epoch,
            train_loss,
            val_loss,
            val_joint_mse: val_mse,
            lr,
        };
        if let Some(c) = &mut curve {
            c.write(&rec)?;
        }
        history.push(rec);
        bar.set_message(format!(
            "loss {train_loss:.5} val {val_loss:.5} val_mse {val_mse:.5} lr {lr:.1e}"
        ));
        bar.inc(1);

        if best.stop_after(epoch, val_loss, &trainer, cfg.early_stop_patience) {
            break;
        }
        let new_lr = plateau.step(val_loss, lr);
        if new_lr != lr {
            lr = new_lr;
            trainer.set_lr(lr);
        }
    }
    bar.finish_and_clear();
    let mut net = trainer.into_net();
    restore(net.var_store(), &best.weights)?;
    net.finalize()?;
    Ok(TrainOutcome {
        net,
        history,
        best_epoch: best.epoch,
        best_val_loss: best.val_loss,
        dataset_sha256: train_set.sha256(),
    })
}

/// Poses and the joints that produce them.
pub type PosesAndJoints = (Vec<[f64; 7]>, Vec<Joints>);

/// Seeded synthetic dataset: joints drawn by the project's one sampler
/// ([`crate::datasets::generate::sample_joints`]) within the FK's limits, poses from this
/// differentiable FK in f64.
pub fn synthetic_dataset(fk: &TorchFk, n: usize, seed: u64) -> Result<PosesAndJoints> {
    let spec = fk.joints();
    let lower = Joints::from_fn(spec.len(), |k| spec[k].lower);
    let upper = Joints::from_fn(spec.len(), |k| spec[k].upper);
    let joints = crate::datasets::generate::sample_joints(&lower, &upper, n, seed);
    let poses = fk.poses_f64(&joints)?;
    Ok((poses, joints))
}
