//! One physics step of the arm holding its start joints among a scene's obstacles.
//! `physics_step_5_obstacles` is the scene `scripts/anchor-physics.sh` also steps in MuJoCo.
use criterion::{criterion_group, criterion_main, Criterion};
use iknet_bench::kinematics::Joints;
use iknet_bench::sim::{measure::EventCollector, SimContext, SimWorld, Suite};

fn step_scene(c: &mut Criterion, name: &str, seed: u64, index: u64) {
    let ctx = SimContext::load(None).expect("default robot");
    let scene = ctx
        .generator
        .generate(Suite::Static, seed, index)
        .expect("scene");
    let mut world = SimWorld::build(&ctx.template, &scene, ctx.config.dt).expect("world");
    let events = EventCollector::default();
    c.bench_function(name, |b| {
        b.iter(|| {
            world.command(&scene.start, &Joints::zeros(4), &ctx.config.servo);
            world.step(&events);
        })
    });
}

fn physics_step(c: &mut Criterion) {
    step_scene(c, "physics_step", 1, 0);
    // static seed 1 index 1: the first scene of that stream with five obstacles.
    step_scene(c, "physics_step_5_obstacles", 1, 1);
}

criterion_group!(benches, physics_step);
criterion_main!(benches);
