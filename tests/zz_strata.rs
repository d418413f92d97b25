use iknet_bench::sim::{scene_unreachable_waypoints, SimContext, Suite};
#[test]
fn strata() {
    let ctx = SimContext::load(None).unwrap();
    for suite in Suite::ALL {
        let t0 = std::time::Instant::now();
        let mut m = std::collections::BTreeMap::new();
        let (mut redraws, mut unreach, mut unreach_scenes) = (0, 0, 0);
        for i in 0..500 {
            let s = ctx.generator.generate(suite, 0, i).unwrap();
            *m.entry(s.certificate.stratum.as_str()).or_insert(0) += 1;
            redraws += s.certificate.redraws;
            let u = scene_unreachable_waypoints(&ctx.chain, &s, 20);
            unreach += u;
            unreach_scenes += (u > 0) as u32;
        }
        println!("{}: {:?} redraws {redraws} unreachable {unreach} in {unreach_scenes} scenes; {:.1} scenes/s", suite.name(), m, 500.0 / t0.elapsed().as_secs_f64());
    }
}
