//! One physics step of a generated 5-obstacle-max static scene (arm multibody + servos + contacts).
use criterion::{criterion_group, criterion_main, Criterion};
use iknet_bench::sim::{measure::EventCollector, SimContext, SimWorld, Suite};

fn physics_step(c: &mut Criterion) {
    let ctx = SimContext::load(None).expect("default robot");
    let scene = ctx.generator.generate(Suite::Static, 1, 0).expect("scene");
    let mut world = SimWorld::build(&ctx.template, &scene, ctx.config.dt).expect("world");
    let events = EventCollector::default();
    c.bench_function("physics_step", |b| {
        b.iter(|| {
            world.command(&scene.start, &[0.0; 4], &ctx.config.servo);
            world.step(&events);
        })
    });
}

criterion_group!(benches, physics_step);
criterion_main!(benches);
