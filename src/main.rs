//! The `iknet-bench` command line: argument parsing and dispatch only.
use clap::{Parser, Subcommand};
use iknet_bench::commands;
use iknet_bench::commands::simulate::{SimFlags, SimulateArgs};
use iknet_bench::commands::train::TrainArgs;
use iknet_bench::solvers::DlsConfig;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "iknet-bench",
    version,
    about = "Physics-backed benchmark harness for neural inverse kinematics (OpenManipulator-X, SO-101, UR5, Panda, your URDF)"
)]
struct Cli {
    /// The robot: omx | so101 | ur5 | panda (shipped in robots/) or any URDF file (alias
    /// --urdf). Default: omx. `dataset generate`, `fk`, `ik`, `train`, `eval`, `simulate`,
    /// `scene` and `bench` work for any serial chain (with any model answering its joints);
    /// `explain` needs the 4-DoF OMX so far.
    #[arg(long, global = true, alias = "urdf", value_name = "NAME|PATH.urdf")]
    robot: Option<String>,
    /// The link whose pose IK solves for (default: the shipped robot's TCP frame; for a user URDF,
    /// the link reached through the most rotational joints, see docs/robots.md).
    #[arg(long, global = true)]
    tool_link: Option<String>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Create or convert pose–joint datasets.
    Dataset {
        #[command(subcommand)]
        action: DatasetAction,
    },
    /// Forward kinematics: reads the joint columns of a CSV, writes the 11-column dataset CSV.
    Fk {
        #[arg(long)]
        input: PathBuf,
        #[arg(long)]
        out: PathBuf,
    },
    /// Attributions of one solver (exact Shapley, KernelSHAP, permutation, PDP, interactions, IG) as CSV + SVG.
    Explain {
        /// Any solver spec: analytic | dls | upstream | model folder | .safetensors | .pth |
        /// TorchScript | .onnx, optionally +mc<N> and/or +refine
        #[arg(long)]
        solver: String,
        /// exact | kernel | permutation | pdp | interaction | ig | all (comma-separated)
        #[arg(long, default_value = "all")]
        method: String,
        #[arg(long, default_value_t = 50)]
        background: usize,
        #[arg(long, default_value_t = 20)]
        test: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Explain these poses (dataset CSV with x,y,z,qx,qy,qz,qw columns; every row) instead
        /// of --test generated ones
        #[arg(long)]
        data: Option<PathBuf>,
        /// Background poses (dataset CSV; every row) instead of --background generated ones
        #[arg(long)]
        background_data: Option<PathBuf>,
        /// Output folder; points.csv and background.csv record the poses actually used
        #[arg(long)]
        out: PathBuf,
    },
    /// Train an IKNet (paper §3.1.4) on a seeded synthetic dataset; writes a model folder.
    Train {
        #[command(flatten)]
        args: TrainArgs,
        /// Model folder to write (model.safetensors, model.json, training_curve.csv)
        #[arg(long)]
        out: PathBuf,
    },
    /// Accuracy and latency of any solver on a dataset CSV (all rows and rows within the limits).
    Eval {
        /// analytic | dls | upstream | model folder | .safetensors | .pth | TorchScript | .onnx,
        /// optionally followed by +mc<N> (MC-dropout mean of N masks) and/or +refine (DLS polish)
        #[arg(long, alias = "model")]
        solver: String,
        #[arg(long)]
        data: PathBuf,
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// The benchmark: zoo, static + dynamic suites for every solver, leaderboard, correlations, attributions, paper2d table, results/.
    Bench(commands::bench::BenchArgs),
    /// Combine shard folders (from `bench --shard i/N`) into exactly what one run produces; the settings come from the shards' summary.json.
    Merge {
        /// Shard result folders (all N shards of one run).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Balance versus safety from a bench `scenes.csv` alone: correlation tables with bootstrap CIs.
    Correlate {
        #[arg(long)]
        scenes: PathBuf,
        #[arg(long, default_value_t = 2000)]
        bootstrap: usize,
        #[arg(long, default_value_t = 999)]
        permutations: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
    },
    /// Inverse kinematics: reads the pose columns of a CSV, writes joints, status and the FK error
    /// of each answer (and the joint error when the input has joint columns).
    Ik {
        /// Any solver spec: reference (the robot's exact solver, any robot) | analytic | dls (with
        /// the DLS flags below) | upstream | model folder | .safetensors | .pth | TorchScript |
        /// .onnx, optionally +mc<N> and/or +refine
        #[arg(long, alias = "method", default_value = "analytic")]
        solver: String,
        #[arg(long)]
        input: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// DLS damping λ.
        #[arg(long, default_value_t = 0.01)]
        damping: f64,
        /// DLS iterations per initial guess.
        #[arg(long, default_value_t = 100)]
        iterations: usize,
        /// DLS position tolerance (m).
        #[arg(long, default_value_t = 1e-6)]
        tolerance: f64,
    },
    /// Run a suite of obstacle scenes in the physics simulator; one CSV row per scene.
    Simulate {
        #[command(flatten)]
        flags: SimFlags,
        /// Number of scenes.
        #[arg(long, default_value_t = 100)]
        scenes: u64,
        #[arg(long)]
        out: PathBuf,
        /// Hide the progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Regenerate and run one scene; print its metrics and optionally render it to SVG.
    Scene {
        #[command(flatten)]
        flags: SimFlags,
        #[arg(long)]
        index: u64,
        #[arg(long)]
        render: Option<PathBuf>,
        /// Write the scene itself (start, target, obstacles with their motion, certificate) as JSON
        #[arg(long)]
        json: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum DatasetAction {
    /// Joints uniform within the limits (ChaCha seeded) → FK → pose. Same seed ⇒ identical file.
    Generate {
        #[arg(long)]
        samples: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
    },
    /// Convert a ROS 2 `topic echo --csv` recording (kinematics_pose + joint_states) to the project format.
    ImportRos2 {
        #[arg(long)]
        kinematics_pose: PathBuf,
        #[arg(long)]
        joint_states: PathBuf,
        /// Largest timestamp gap for pairing rows (ms).
        #[arg(long, default_value_t = iknet_bench::datasets::ros2::DEFAULT_PAIR_TOLERANCE_MS)]
        tolerance_ms: f64,
        #[arg(long)]
        out: PathBuf,
    },
}

fn main() {
    let cli = Cli::parse();
    match run(cli) {
        Ok(msg) => println!("{msg}"),
        Err(e) => {
            // The error's text already names the input and includes its cause.
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

fn run(cli: Cli) -> iknet_bench::Result<String> {
    let source = match &cli.robot {
        Some(spec) => iknet_bench::robot::resolve_robot(spec)?,
        None => iknet_bench::robot::resolve_robot("omx")?,
    };
    let robot = || commands::robot::Robot::load(&source, cli.tool_link.as_deref());
    let urdf = source.urdf.clone();
    let tool = match cli.tool_link.as_deref().or(source.tool_link.as_deref()) {
        Some(name) => iknet_bench::kinematics::ToolFrame::Link(name.into()),
        None => iknet_bench::kinematics::ToolFrame::Default,
    };
    match cli.command {
        Command::Dataset {
            action: DatasetAction::Generate { samples, seed, out },
        } => commands::dataset::generate(&robot()?, samples, seed, &out),
        Command::Dataset {
            action:
                DatasetAction::ImportRos2 {
                    kinematics_pose,
                    joint_states,
                    tolerance_ms,
                    out,
                },
        } => commands::dataset::import_ros2(
            &urdf,
            &kinematics_pose,
            &joint_states,
            tolerance_ms,
            &out,
        ),
        Command::Explain {
            solver,
            method,
            background,
            test,
            seed,
            data,
            background_data,
            out,
        } => commands::explain::explain(
            &urdf,
            &commands::explain::ExplainArgs {
                solver: &solver,
                methods: &method,
                background,
                test,
                seed,
                data: data.as_deref(),
                background_data: background_data.as_deref(),
                out: &out,
            },
        ),
        Command::Train { args, out } => commands::train::train(&robot()?, &args, &out),
        Command::Eval { solver, data, json } => {
            commands::eval::eval_spec(&robot()?, &solver, &data, json.as_deref())
        }
        Command::Merge { shards, out } => commands::bench::merge(&shards, &out),
        Command::Bench(a) => {
            commands::bench::bench(cli.robot.as_deref(), cli.tool_link.as_deref(), &a)
        }
        Command::Correlate {
            scenes,
            bootstrap,
            permutations,
            seed,
            out,
        } => commands::bench::correlate(&scenes, bootstrap, permutations, seed, &out),
        Command::Fk { input, out } => commands::fk_ik::fk(&robot()?, &input, &out),
        Command::Ik {
            solver, input, out, ..
        } if solver == "reference" => commands::fk_ik::ik_reference(&robot()?, &input, &out),
        Command::Ik {
            solver,
            input,
            out,
            damping,
            iterations,
            tolerance,
        } => {
            let dls = DlsConfig {
                damping,
                max_iterations: iterations,
                position_tolerance: tolerance,
                ..DlsConfig::default()
            };
            // The OpenManipulator-X keeps its dataset-format output; any other arm gets its
            // URDF's joint columns.
            let robot = robot()?;
            if robot.chain.tool_link == iknet_bench::kinematics::chain::TOOL_LINK {
                commands::fk_ik::ik_with_method(&urdf, &solver, dls, &input, &out)
            } else {
                commands::fk_ik::ik_chain(&robot, &solver, dls, &input, &out)
            }
        }
        Command::Simulate {
            flags,
            scenes,
            out,
            quiet,
        } => commands::simulate::simulate(&SimulateArgs {
            flags,
            scenes,
            urdf,
            tool,
            out,
            progress: !quiet,
        }),
        Command::Scene {
            flags,
            index,
            render,
            json,
        } => commands::scene::scene(
            &SimulateArgs {
                flags,
                scenes: 1,
                urdf,
                tool,
                out: PathBuf::new(),
                progress: false,
            },
            index,
            render.as_deref(),
            json.as_deref(),
        ),
    }
}
