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
pub mod robots;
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

    /// Every variant writes (serde) the same text as its name (`as_str`/`name`): the two are
    /// written separately, as serde attributes and as match arms.
    fn check<T: serde::Serialize + Copy>(variants: &[T], name: fn(T) -> &'static str) {
        for &v in variants {
            let written = serde_json::to_value(v).unwrap();
            assert_eq!(written.as_str(), Some(name(v)));
        }
    }

    #[test]
    fn enum_columns_write_their_names() {
        use PlanStatus::*;
        check(&Suite::ALL, |v| v.name());
        check(&Executor::ALL, |v| v.name());
        check(&Architecture::ALL, Architecture::as_str);
        check(&Outcome::ALL, Outcome::as_str);
        check(&Contrast::ALL, Contrast::as_str);
        check(
            &[InputEncoding::Quaternion, InputEncoding::Rot6d],
            InputEncoding::name,
        );
        check(
            &[
                Stratum::Straight,
                Stratum::Detour,
                Stratum::Narrow,
                Stratum::Infeasible,
            ],
            |v| v.as_str(),
        );
        check(
            &[
                ReferencePath::Straight,
                ReferencePath::Planned,
                ReferencePath::None,
            ],
            |v| v.as_str(),
        );
        check(
            &[EndReason::Settled, EndReason::Timeout, EndReason::Diverged],
            |v| v.as_str(),
        );
        check(&[NotPlanned, Planned, Failed, GoalInCollision], |v| {
            v.as_str()
        });
        check(
            &[Design::Marginal, Design::MarginalReference, Design::Partial],
            Design::as_str,
        );
        check(&[Design::WithinScene, Design::AcrossModels], Design::as_str);
        check(
            &[Design::BetweenSeeds, Design::AcrossArchitectures],
            Design::as_str,
        );
        check(&[EpisodeStatus::Ok, EpisodeStatus::Diverged], |v| match v {
            EpisodeStatus::Ok => "ok",
            EpisodeStatus::Diverged => "diverged",
        });
    }
}
