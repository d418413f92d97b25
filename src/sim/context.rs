//! Everything a simulation run loads once: the kinematic model used for generation and metrics,
//! and the rapier template of the simulated description.
use super::arm::{ArmTemplate, GRIPPER_OPEN};
use super::generate::{GenConfig, SceneGenerator};
use super::geometry::ArmGeometry;
use super::runner::SimConfig;
use crate::error::Result;
use crate::kinematics::ArmChain;
use crate::robot::{default_robot, load_urdf, RobotModel};
use std::path::Path;

pub struct SimContext {
    pub model: RobotModel,
    pub chain: ArmChain,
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
            &self.chain,
            std::slice::from_ref(scene),
            self.config.waypoints,
        )?;
        let mut trace = crate::sim::Trace::default();
        let r = crate::sim::run_episode(
            &self.template,
            &self.chain,
            scene,
            &sol[0],
            &self.config,
            Some(&mut trace),
        )?;
        Ok((r, trace))
    }

    /// `sim_urdf`: the description simulated (the project's primitive URDF by default, or the
    /// reference STL URDF). Scenes are always generated with the project's primitive model, so a
    /// scene is the same whichever description is simulated.
    pub fn load(sim_urdf: Option<&Path>) -> Result<Self> {
        let model = default_robot()?;
        let chain = ArmChain::from_model(&model, GRIPPER_OPEN)?;
        let geometry = ArmGeometry::new(&model, &chain);
        let generator = SceneGenerator::new(chain.clone(), geometry.clone(), GenConfig::default())?;
        let config = SimConfig::new(&chain);
        let (template_chain, path) = match sim_urdf {
            Some(p) => (
                ArmChain::from_model(&load_urdf(p)?, GRIPPER_OPEN)?,
                p.to_path_buf(),
            ),
            None => (chain.clone(), model.source.clone()),
        };
        let template = ArmTemplate::load(
            &path,
            &template_chain.joint_names,
            &config.servo,
            &config.solver,
        )?;
        Ok(SimContext {
            model,
            chain,
            geometry,
            generator,
            template,
            config,
        })
    }

    /// Rebuilds the rapier template after the servo gains or solver settings changed.
    pub fn reload_template(&mut self, sim_urdf: Option<&Path>) -> Result<()> {
        let path = sim_urdf
            .map(Path::to_path_buf)
            .unwrap_or_else(|| self.model.source.clone());
        self.template = ArmTemplate::load(
            &path,
            &self.chain.joint_names,
            &self.config.servo,
            &self.config.solver,
        )?;
        Ok(())
    }
}
