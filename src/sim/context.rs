//! Everything a simulation run loads once: the kinematic model used for generation and metrics,
//! and the rapier template of the simulated description.
use crate::error::Result;
use crate::kinematics::chain::TOOL_LINK;
use crate::kinematics::{ArmChain, SerialChain, SideJoints, ToolFrame};
use crate::robot::{default_robot, load_urdf, RobotModel};
use crate::sim::arm::{ArmTemplate, GRIPPER_OPEN};
use crate::sim::geometry::ArmGeometry;
use crate::sim::runner::SimConfig;
use crate::sim::scenes::generate::{GenConfig, SceneGenerator};
use crate::solvers::ExactIk;
use std::path::Path;

#[derive(Clone)]
pub struct SimContext {
    /// The robot: scenes are generated, solved and measured with its kinematics and geometry.
    pub model: RobotModel,
    /// The description simulated instead of `model`, if any (e.g. the reference STL URDF).
    pub simulated: Option<RobotModel>,
    pub chain: ArmChain,
    /// The robot's exact solver (scenes, certificates, the sanity rule's reference).
    pub exact: ExactIk,
    pub geometry: ArmGeometry,
    pub generator: SceneGenerator,
    pub template: ArmTemplate,
    pub config: SimConfig,
}

impl SimContext {
    /// One scene, solved and simulated alone with its trace recorded (for `scene` and renders).
    pub fn run_traced(
        &self,
        solver: &dyn crate::solvers::IkSolver,
        scene: &crate::sim::Scene,
    ) -> Result<(crate::sim::SceneResult, crate::sim::Trace)> {
        let sol = crate::sim::solve_scenes(
            solver,
            &self.exact,
            std::slice::from_ref(scene),
            self.config.waypoints,
        )?;
        let mut trace = crate::sim::Trace::default();
        let r = crate::sim::run_episode(
            &self.template,
            &self.exact,
            scene,
            &sol[0],
            &self.config,
            Some(&mut trace),
        )?;
        Ok((r, trace))
    }

    /// Every scene with its solutions, simulated in parallel on `pool` (results in scene order);
    /// `on_done` is called once per finished scene (progress bars).
    pub fn run_scenes(
        &self,
        scenes: &[crate::sim::Scene],
        solutions: &[Vec<crate::solvers::IkSolution>],
        pool: &rayon::ThreadPool,
        on_done: &(dyn Fn() + Sync),
    ) -> Result<Vec<crate::sim::SceneResult>> {
        crate::sim::run_scenes(
            &self.template,
            &self.exact,
            scenes,
            solutions,
            &self.config,
            pool,
            on_done,
        )
    }

    /// The robot described by `robot_urdf` (the project's OpenManipulator-X when `None`),
    /// simulated as itself.
    pub fn load(robot_urdf: Option<&Path>) -> Result<Self> {
        let model = match robot_urdf {
            Some(path) => load_urdf(path)?,
            None => default_robot()?,
        };
        Self::new(model, None)
    }

    /// The OpenManipulator-X (or a description of the same arm, tool `end_effector_link`): see
    /// [`SimContext::with_tool`].
    pub fn new(model: RobotModel, simulated: Option<RobotModel>) -> Result<Self> {
        let chain = ArmChain::from_model(&model, GRIPPER_OPEN)?;
        let tool = ToolFrame::Link(TOOL_LINK.into());
        Self::from_chain(model, chain, &tool, simulated)
    }

    /// `model`: the robot, loaded once by the caller, whose chain ends at `tool`. `simulated`: a
    /// description to simulate instead (e.g. the reference STL URDF); scenes are always
    /// generated with `model`, so a scene is the same whichever description is simulated.
    pub fn with_tool(
        model: RobotModel,
        tool: &ToolFrame,
        simulated: Option<RobotModel>,
    ) -> Result<Self> {
        let chain = ArmChain::new(&model, tool, Self::side())?;
        Self::from_chain(model, chain, tool, simulated)
    }

    /// Side links held as the simulator holds them: fingers open.
    fn side() -> SideJoints {
        SideJoints {
            opening: GRIPPER_OPEN,
        }
    }

    fn from_chain(
        model: RobotModel,
        chain: ArmChain,
        tool: &ToolFrame,
        simulated: Option<RobotModel>,
    ) -> Result<Self> {
        let serial = SerialChain::from_model(&model, tool, Self::side())?;
        let exact = ExactIk::new(&model, &chain, serial);
        let geometry = ArmGeometry::new(&model, &chain)?;
        let gen = GenConfig::for_chain(&chain, &exact);
        let generator = SceneGenerator::new(exact.clone(), geometry.clone(), gen);
        let mut config = SimConfig::new(&chain);
        config.servo = crate::sim::servo::ServoConfig::for_arm(&chain, &exact);
        config.executor.geometry = Some(crate::sim::executor::SharedGeometry(std::sync::Arc::new(
            geometry.clone(),
        )));
        let template = ArmTemplate::load(
            simulated.as_ref().unwrap_or(&model),
            &chain,
            &geometry,
            &config.servo,
            &config.engine,
        )?;
        Ok(SimContext {
            model,
            simulated,
            chain,
            exact,
            geometry,
            generator,
            template,
            config,
        })
    }

    /// Rebuilds the rapier template after the servo gains or engine settings changed.
    pub fn reload_template(&mut self) -> Result<()> {
        self.template = ArmTemplate::load(
            self.simulated.as_ref().unwrap_or(&self.model),
            &self.chain,
            &self.geometry,
            &self.config.servo,
            &self.config.engine,
        )?;
        Ok(())
    }
}
