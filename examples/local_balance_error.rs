//! How far the bench's per-scene local balance is from a 256-row-background reference: on 200
//! scenes of a suite, the target-pose and the 4-waypoint path entropy with the bench's background
//! size against the same quantity with 256 background rows (mean |Δentropy|, max, Spearman).
//!
//! `cargo run --release --example local_balance_error -- [SOLVER] [SUITE] [BACKGROUND]`
//! (defaults: upstream, static, 16). Prints one line per quantity; writes nothing.
use iknet_bench::bench::run::local_balance::{local_balances, LocalPlan};
use iknet_bench::robot::default_robot;
use iknet_bench::sim::{SimContext, Suite};
use iknet_bench::solvers::registry::resolve;

fn main() -> iknet_bench::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let spec = args.first().map_or("upstream", String::as_str);
    let suite = Suite::parse(args.get(1).map_or("static", String::as_str))?;
    let small: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(16);
    let ctx = SimContext::new(default_robot()?, None)?;
    let solver = resolve(spec, &ctx.chain)?;
    let scenes: Vec<_> = (0..200)
        .map(|i| ctx.generator.generate(suite, 0, i))
        .collect::<iknet_bench::Result<_>>()?;
    let plan = |background| LocalPlan {
        background,
        path_points: 4,
        sim_waypoints: 20,
        stride: 1,
        baseline_stride: 1,
        seed: 0,
    };
    let t = std::time::Instant::now();
    let a = local_balances(solver.as_ref(), &ctx.exact, &scenes, &plan(small))?;
    let small_s = t.elapsed().as_secs_f64();
    let b = local_balances(solver.as_ref(), &ctx.exact, &scenes, &plan(256))?;
    type Col = fn(&iknet_bench::schema::bench_scenes::LocalBalanceColumns) -> f64;
    let cols: [(&str, Col); 2] = [
        ("target-pose entropy", |c| c.local_entropy),
        ("path entropy (4 waypoints)", |c| c.local_path_entropy),
    ];
    for (name, f) in cols {
        let (x, y): (Vec<f64>, Vec<f64>) = a
            .iter()
            .zip(&b)
            .map(|(p, q)| (f(p), f(q)))
            .filter(|(p, q)| p.is_finite() && q.is_finite())
            .unzip();
        if x.is_empty() {
            println!("{}: {name}: not computed", solver.name());
            continue;
        }
        let d: Vec<f64> = x.iter().zip(&y).map(|(p, q)| (p - q).abs()).collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let max = d.iter().cloned().fold(0.0, f64::max);
        let rho = iknet_bench::stats::spearman(&x, &y).unwrap_or(f64::NAN);
        println!(
            "{}: {name}, {small} vs 256 background rows over {} scenes: mean |Δ| {mean:.4}, max |Δ| {max:.4}, Spearman {rho:.3}",
            solver.name(),
            x.len()
        );
    }
    println!(
        "{}: {small}-row local stage {small_s:.2} s for 200 scenes",
        solver.name()
    );
    Ok(())
}
