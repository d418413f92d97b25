//! `scene --render`: one episode rendered to SVG has the three panels' elements and names the
//! critical link.
use iknet_bench::figures::scene_render;
use iknet_bench::sim::{run_episode, solve_scenes, SimContext, Suite, Trace};
use iknet_bench::solvers::AnalyticIk;

#[test]
fn render_writes_an_svg_with_views_arm_polygons_and_the_critical_link() {
    let mut ctx = SimContext::load(None).unwrap();
    ctx.config.timeout = 1.0;
    let solver = AnalyticIk::new(ctx.chain.clone()).unwrap();
    let scene = ctx.generator.generate(Suite::Dynamic, 1, 0).unwrap();
    let sol = solve_scenes(
        &solver,
        &ctx.exact,
        std::slice::from_ref(&scene),
        ctx.config.waypoints,
    )
    .unwrap();
    let mut trace = Trace::default();
    let r = run_episode(
        &ctx.template,
        &ctx.exact,
        &scene,
        &sol[0],
        &ctx.config,
        Some(&mut trace),
    )
    .unwrap();
    assert!(!r.critical_link.is_empty(), "{r:?}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("scene.svg");
    scene_render::render_episode(&out, &ctx, &scene, &trace, &r).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.contains("<svg"),
        "not an SVG"
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(
        svg.matches("<polygon").count() >= 6 * 10,
        "arm snapshots missing"
    );
    assert!(svg.contains("<text"));
    for needle in ["top view", "side view", "close-up", "clearance", "obstacle"] {
        assert!(svg.contains(needle), "missing `{needle}`");
    }
    assert!(
        svg.contains(&format!("link: {}", r.critical_link)),
        "critical link `{}` not annotated",
        r.critical_link
    );
    // No temporary file left next to the output.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}
