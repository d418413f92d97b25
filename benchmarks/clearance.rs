//! One clearance query: exact minimum distance over every (link collider, obstacle) pair.
use criterion::{criterion_group, criterion_main, Criterion};
use iknet_bench::sim::measure::{ClearanceMeter, EventCollector};
use iknet_bench::sim::{SimContext, SimWorld, Suite};

fn clearance(c: &mut Criterion) {
    let ctx = SimContext::load(None).expect("default robot");
    let scene = (0..50)
        .map(|i| ctx.generator.generate(Suite::Static, 1, i).expect("scene"))
        .max_by_key(|s| s.obstacles.len())
        .expect("scenes");
    let mut world = SimWorld::build(&ctx.template, &scene, ctx.config.dt).expect("world");
    world.step(&EventCollector::default());
    let mut meter = ClearanceMeter::new(&world);
    c.bench_function(
        &format!("clearance_{}_obstacles", scene.obstacles.len()),
        |b| b.iter(|| meter.measure(&world)),
    );
}

criterion_group!(benches, clearance);
criterion_main!(benches);
