//! The result files' typed rows: one module per file family, shared by the applications that
//! write them (`bench`, `simulate`, `explain`) and the report that reads them.
pub mod accuracy;
pub mod attribution;
pub mod bench_scenes;
pub mod correlation;
pub mod estimate_columns;
pub mod failure_attribution;
pub mod leaderboard;
pub mod paper2d;
pub mod scenes;
pub mod timings;
pub mod zoo;

#[cfg(test)]
mod tests {
    use crate::nets::{Architecture, InputEncoding};
    use crate::schema::correlation::{Design, Outcome};
    use crate::schema::failure_attribution::Contrast;
    use crate::schema::scenes::EpisodeStatus;
    use crate::sim::executor::planned::PlanStatus;
    use crate::sim::runner::EndReason;
    use crate::sim::{Executor, ReferencePath, Stratum, Suite};

    /// The text serde writes for a unit variant.
    fn text<T: serde::Serialize>(v: T) -> String {
        serde_json::to_value(v)
            .unwrap()
            .as_str()
            .unwrap()
            .to_string()
    }

    /// Every enum column writes the same text as the name the code prints elsewhere (the two are
    /// written separately: serde attributes and `as_str`/`name`).
    #[test]
    fn enum_columns_write_their_names() {
        let mut pairs: Vec<(String, &str)> = Vec::new();
        pairs.extend(Suite::ALL.map(|v| (text(v), v.name())));
        pairs.extend(Executor::ALL.map(|v| (text(v), v.name())));
        pairs.extend(Architecture::ALL.map(|v| (text(v), v.as_str())));
        pairs.extend(Outcome::ALL.map(|v| (text(v), v.as_str())));
        pairs.extend(Contrast::ALL.map(|v| (text(v), v.as_str())));
        let strata = [
            Stratum::Straight,
            Stratum::Detour,
            Stratum::Narrow,
            Stratum::Infeasible,
        ];
        pairs.extend(strata.map(|v| (text(v), v.as_str())));
        let paths = [
            ReferencePath::Straight,
            ReferencePath::Planned,
            ReferencePath::None,
        ];
        pairs.extend(paths.map(|v| (text(v), v.as_str())));
        let ends = [EndReason::Settled, EndReason::Timeout, EndReason::Diverged];
        pairs.extend(ends.map(|v| (text(v), v.as_str())));
        let plans = [
            PlanStatus::NotPlanned,
            PlanStatus::Planned,
            PlanStatus::Failed,
            PlanStatus::GoalInCollision,
        ];
        pairs.extend(plans.map(|v| (text(v), v.as_str())));
        let designs = [
            Design::Marginal,
            Design::MarginalReference,
            Design::Partial,
            Design::WithinScene,
            Design::AcrossModels,
            Design::BetweenSeeds,
            Design::AcrossArchitectures,
        ];
        pairs.extend(designs.map(|v| (text(v), v.as_str())));
        pairs
            .extend([InputEncoding::Quaternion, InputEncoding::Rot6d].map(|v| (text(v), v.name())));
        for (written, name) in &pairs {
            assert_eq!(written, name);
        }
        assert_eq!(text(EpisodeStatus::Ok), "ok");
        assert_eq!(text(EpisodeStatus::Diverged), "diverged");
    }
}
