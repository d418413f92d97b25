//! What the bench computes from `scenes.csv` alone: the leaderboard, the balance ↔ safety study and
//! the failure attribution.
pub mod balance_analysis;
pub mod balance_designs;
pub mod balance_study;
pub mod failure_attribution;
pub mod leaderboard;
pub mod pairwise;
pub mod worst_scenes;
