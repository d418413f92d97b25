//! Analytic IK round trip FK(IK(FK(q))) on 100,000 seeded reachable poses plus a proptest, and the
//! DLS solver's convergence rate on the same kind of sweep.
use iknet_bench::kinematics::{ArmChain, Pose};
use iknet_bench::robot::default_robot;
use iknet_bench::solvers::{AnalyticIk, DlsConfig, DlsIk, IkStatus};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};

fn chain() -> ArmChain {
    ArmChain::from_model(&default_robot().unwrap(), 0.0).unwrap()
}

fn random_q(chain: &ArmChain, rng: &mut impl Rng) -> [f64; 4] {
    [0, 1, 2, 3].map(|k| rng.random_range(chain.lower[k]..=chain.upper[k]))
}

#[test]
fn round_trip_on_100k_seeded_poses() {
    let chain = chain();
    let ik = AnalyticIk::new(chain.clone()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2024);
    let (mut max_p, mut max_o) = (0.0f64, 0.0f64);
    for _ in 0..100_000 {
        let q = random_q(&chain, &mut rng);
        let target = chain.fk(&q);
        let sol = ik.solve_one(&target);
        assert_eq!(sol.status, IkStatus::Ok, "q = {q:?}");
        assert!(chain.within_limits(&sol.joints, 1e-9));
        let (dp, dq) = chain.fk(&sol.joints).error_to(&target);
        max_p = max_p.max(dp);
        max_o = max_o.max(dq);
    }
    eprintln!("analytic round trip over 100,000 poses: max position error {max_p:.3e} m, orientation {max_o:.3e} rad");
    assert!(max_p <= 1e-9, "{max_p}");
    assert!(max_o <= 1e-9, "{max_o}");
}

#[test]
fn both_elbow_branches_solve_fk_and_limits_pick_one() {
    // Without limits, both elbow branches of the orientation-consistent yaw reproduce the pose
    // exactly; the reversed yaw reaches the position but not the orientation (a roll of π).
    // With this arm's joint-3 limits the second elbow is almost never feasible, so the limits
    // usually leave one solution — we count how often two survive.
    use iknet_bench::solvers::analytic::PlanarGeometry;
    let chain = chain();
    let geometry = PlanarGeometry::from_chain(&chain).unwrap();
    let ik = AnalyticIk::new(chain.clone()).unwrap();
    let free = ([-10.0; 4], [10.0; 4]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut two_feasible = 0;
    for _ in 0..2_000 {
        let target = chain.fk(&random_q(&chain, &mut rng));
        let cands = geometry.candidates(&target, &free.0, &free.1);
        let valid: Vec<_> = cands.iter().filter(|(_, ok)| *ok).collect();
        assert_eq!(valid.len(), 2, "two elbow branches without limits");
        for (q, _) in &valid {
            let (dp, dq) = chain.fk(q).error_to(&target);
            assert!(dp < 1e-9 && dq < 1e-9, "branch {q:?}: {dp} m, {dq} rad");
        }
        for (q, ok) in &cands {
            if !ok {
                let (dp, dq) = chain.fk(q).error_to(&target);
                assert!(
                    dp < 1e-9 && (dq - std::f64::consts::PI).abs() < 1e-6,
                    "reversed yaw: {dp} m, {dq} rad"
                );
            }
        }
        let all = ik.solve_all(&target);
        assert!(!all.is_empty());
        two_feasible += (all.len() == 2) as usize;
    }
    eprintln!("{two_feasible} of 2000 poses have both elbow branches inside the joint limits");
}

#[test]
fn unreachable_targets_are_reported() {
    let ik = AnalyticIk::new(chain()).unwrap();
    let far = Pose {
        position: nalgebra::Vector3::new(1.0, 0.0, 0.2),
        orientation: nalgebra::UnitQuaternion::identity(),
    };
    let s = ik.solve_one(&far);
    assert_eq!(s.status, IkStatus::Unreachable);
    assert!(
        ik.chain().within_limits(&s.joints, 0.0),
        "best effort stays inside the limits"
    );
}

#[test]
fn dls_converges_on_seeded_sweep() {
    let chain = chain();
    let dls = DlsIk::new(chain.clone(), DlsConfig::default());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2024);
    let n = 20_000;
    let mut converged = 0;
    let mut errors = Vec::new();
    for _ in 0..n {
        let target = chain.fk(&random_q(&chain, &mut rng));
        let r = dls.solve_detailed(&target);
        converged += r.converged as usize;
        errors.push(r.position_error);
    }
    errors.sort_by(f64::total_cmp);
    let rate = converged as f64 / n as f64;
    eprintln!(
        "DLS over {n} poses: converged {:.2}%, median position error {:.2e} m, p99 {:.2e} m",
        100.0 * rate,
        errors[n / 2],
        errors[n * 99 / 100]
    );
    assert!(rate > 0.95, "convergence rate {rate}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn round_trip_property(u in proptest::array::uniform4(0.0f64..=1.0)) {
        let chain = chain();
        let q = [0, 1, 2, 3].map(|k| chain.lower[k] + u[k] * (chain.upper[k] - chain.lower[k]));
        let target = chain.fk(&q);
        let ik = AnalyticIk::new(chain.clone()).unwrap();
        let sol = ik.solve_one(&target);
        prop_assert_eq!(sol.status, IkStatus::Ok);
        let (dp, dq) = chain.fk(&sol.joints).error_to(&target);
        prop_assert!(dp <= 1e-9 && dq <= 1e-9, "dp {} dq {}", dp, dq);
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    // Independent truth: central differences of FK position and of the orientation (as the
    // rotation vector of R(q + h e_k) R(q − h e_k)ᵀ / 2h).
    let chain = chain();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let h = 1e-6;
    for _ in 0..200 {
        let q = random_q(&chain, &mut rng);
        let j = chain.jacobian(&q);
        for k in 0..4 {
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let (pp, pm) = (chain.fk(&qp), chain.fk(&qm));
            let dv = (pp.position - pm.position) / (2.0 * h);
            let dw = (pp.orientation * pm.orientation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                assert!(
                    (j[(r, k)] - dv[r]).abs() < 1e-7,
                    "linear row {r} col {k}: {} vs {}",
                    j[(r, k)],
                    dv[r]
                );
                assert!(
                    (j[(r + 3, k)] - dw[r]).abs() < 1e-7,
                    "angular row {r} col {k}"
                );
            }
        }
    }
}
