//! The robot every command works on: the global `--robot` (a shipped name or a URDF path) and
//! `--tool-link`, loaded once.
use crate::error::{Error, Result};
use crate::kinematics::{ArmChain, SerialChain, SideJoints, ToolFrame};
use crate::robot::{load_urdf, RobotModel, RobotSource};

pub struct Robot {
    pub source: RobotSource,
    pub model: RobotModel,
    pub chain: SerialChain,
}

impl Robot {
    /// `tool_link` overrides the shipped robot's tool frame (a user URDF's default is the
    /// chain's rule, `SerialChain::default_tool`).
    pub fn load(source: &RobotSource, tool_link: Option<&str>) -> Result<Self> {
        let model = load_urdf(&source.urdf)?;
        let tool = match tool_link.or(source.tool_link.as_deref()) {
            Some(name) => ToolFrame::Link(name.into()),
            None => ToolFrame::Default,
        };
        // Fingers closed, as the 4-DoF chain's datasets have them (they carry no DoF here).
        let chain = SerialChain::from_model(&model, &tool, SideJoints { opening: 0.0 })?;
        Ok(Robot {
            source: source.clone(),
            model,
            chain,
        })
    }

    /// The chain in the solvers' fixed-capacity form (revolute joints only, at most 8).
    pub fn arm_chain(&self) -> Result<ArmChain> {
        ArmChain::from_serial(self.chain.clone())
            .map_err(|m| Error::Kinematics(format!("{}: {m}", self.model.source.display())))
    }

    pub fn joint_names(&self) -> Vec<String> {
        self.chain.dofs.iter().map(|d| d.name.clone()).collect()
    }
}
