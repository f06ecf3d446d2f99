//! Scene descriptions: the TOML a user writes, its validation, `--set` overrides and the
//! built-in scenes (the same TOML files as `scenes/`, embedded).
//!
//! A scene is data. It is parsed once, overridden key by key, validated once, and then built
//! into a simulator ([`crate::goal::GoalSim::new`] for a goal net,
//! [`crate::waves::SeaSim::new`] for a sea). Every key carries its unit and its default in its
//! doc comment; [`KEYS`] lists them all for help texts and user interfaces.

use serde::{Deserialize, Serialize};

use crate::error::SceneError;

/// One of the seven spring layouts of the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// (i+1, j) and (i, j+1).
    Structural,
    /// (i+1, j+1) and (i+1, j−1).
    Shear,
    /// (i+2, j) and (i, j+2).
    Bend,
    /// Structural ∪ shear.
    StructuralShear,
    /// Structural ∪ bend.
    StructuralBend,
    /// Shear ∪ bend.
    ShearBend,
    /// All three.
    StructuralShearBend,
}

impl Layout {
    /// All seven layouts, basic ones first, in the report's order.
    pub const ALL: [Layout; 7] = [
        Layout::Structural,
        Layout::Shear,
        Layout::Bend,
        Layout::StructuralShear,
        Layout::StructuralBend,
        Layout::ShearBend,
        Layout::StructuralShearBend,
    ];

    /// The kebab-case name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Structural => "structural",
            Layout::Shear => "shear",
            Layout::Bend => "bend",
            Layout::StructuralShear => "structural-shear",
            Layout::StructuralBend => "structural-bend",
            Layout::ShearBend => "shear-bend",
            Layout::StructuralShearBend => "structural-shear-bend",
        }
    }

    /// Parses a kebab-case name.
    pub fn from_name(s: &str) -> Option<Layout> {
        Layout::ALL.into_iter().find(|l| l.name() == s)
    }

    /// Whether the layout has structural springs.
    pub fn has_structural(self) -> bool {
        matches!(
            self,
            Layout::Structural
                | Layout::StructuralShear
                | Layout::StructuralBend
                | Layout::StructuralShearBend
        )
    }

    /// Whether the layout has shear springs.
    pub fn has_shear(self) -> bool {
        matches!(
            self,
            Layout::Shear
                | Layout::StructuralShear
                | Layout::ShearBend
                | Layout::StructuralShearBend
        )
    }

    /// Whether the layout has bend springs.
    pub fn has_bend(self) -> bool {
        matches!(
            self,
            Layout::Bend | Layout::StructuralBend | Layout::ShearBend | Layout::StructuralShearBend
        )
    }
}

/// How the damping of a spring acts (`net.damping_mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DampingMode {
    /// `kd (v_b − v_a)`: opposes all relative motion of the ends (the default; brings the net
    /// to rest as the report describes).
    #[default]
    Relative,
    /// `kd ((v_b − v_a)·u) u`: only along the spring (spares rigid rotation, barely damps the
    /// sideways swing of a net without pre-tension).
    Axial,
}

/// The time integrator (`sim.integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Forward Euler: x += dt v(t), v += dt a(t). First order, gains energy.
    ExplicitEuler,
    /// Semi-implicit (symplectic) Euler: v += dt a(t), x += dt v(t+dt). First order,
    /// keeps energy bounded for conservative forces. The default.
    #[default]
    SymplecticEuler,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// Linearised backward Euler (Baraff & Witkin 1998), solved by conjugate gradients.
    ImplicitEuler,
}

impl Integrator {
    /// All integrators.
    pub const ALL: [Integrator; 4] = [
        Integrator::ExplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
        Integrator::ImplicitEuler,
    ];

    /// The kebab-case name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::Rk4 => "rk4",
            Integrator::ImplicitEuler => "implicit-euler",
        }
    }
}

/// How the ball meets the net (`contact.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ContactMode {
    /// The report's contact springs, evaluated at the step's positions (the default; a fast
    /// ball can tunnel through).
    #[default]
    Springs,
    /// Contact springs plus a swept ball-versus-particle test over the whole step, so that no
    /// speed tunnels through a net whose holes are smaller than the ball.
    Swept,
}

/// Which particles of the net are held still (`net.pinned`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Value", into = "toml::Value")]
pub enum Pinned {
    /// Nothing is pinned.
    None,
    /// The four corners.
    Corners,
    /// The whole border (the seed scene).
    Border,
    /// The top row (largest j).
    Top,
    /// Both posts (i = 0 and i = nx−1) and the crossbar (top row); bottom edge free.
    Goal,
    /// An explicit list of `[i, j]` grid indices.
    List(Vec<[usize; 2]>),
}

impl Pinned {
    /// The names a string `net.pinned` may take.
    pub const NAMES: &'static str =
        "\"none\", \"corners\", \"border\", \"top\", \"goal\" or a list of [i, j]";

    /// Whether grid node (i, j) of an nx × ny grid is pinned.
    pub fn contains(&self, i: usize, j: usize, nx: usize, ny: usize) -> bool {
        let (ei, ej) = (i == 0 || i + 1 == nx, j == 0 || j + 1 == ny);
        match self {
            Pinned::None => false,
            Pinned::Corners => ei && ej,
            Pinned::Border => ei || ej,
            Pinned::Top => j + 1 == ny,
            Pinned::Goal => i == 0 || i + 1 == nx || j + 1 == ny,
            Pinned::List(l) => l.iter().any(|&[a, b]| a == i && b == j),
        }
    }
}

impl TryFrom<toml::Value> for Pinned {
    type Error = String;
    fn try_from(v: toml::Value) -> Result<Self, String> {
        match v {
            toml::Value::String(s) => match s.as_str() {
                "none" => Ok(Pinned::None),
                "corners" => Ok(Pinned::Corners),
                "border" => Ok(Pinned::Border),
                "top" => Ok(Pinned::Top),
                "goal" => Ok(Pinned::Goal),
                other => Err(format!(
                    "\"{other}\" is not a pin set: must be {}",
                    Pinned::NAMES
                )),
            },
            toml::Value::Array(a) => {
                let mut out = Vec::with_capacity(a.len());
                for item in &a {
                    let pair = item.as_array().and_then(|p| {
                        if p.len() != 2 {
                            return None;
                        }
                        let i = p[0].as_integer()?;
                        let j = p[1].as_integer()?;
                        (i >= 0 && j >= 0).then_some([i as usize, j as usize])
                    });
                    match pair {
                        Some(p) => out.push(p),
                        None => {
                            return Err(format!(
                                "entry {item} must be [i, j] with integers i, j >= 0"
                            ))
                        }
                    }
                }
                Ok(Pinned::List(out))
            }
            other => Err(format!(
                "{other} is not a pin set: must be {}",
                Pinned::NAMES
            )),
        }
    }
}

impl From<Pinned> for toml::Value {
    fn from(p: Pinned) -> toml::Value {
        let s = match p {
            Pinned::None => "none",
            Pinned::Corners => "corners",
            Pinned::Border => "border",
            Pinned::Top => "top",
            Pinned::Goal => "goal",
            Pinned::List(l) => {
                return toml::Value::Array(
                    l.into_iter()
                        .map(|[i, j]| {
                            toml::Value::Array(vec![
                                toml::Value::Integer(i as i64),
                                toml::Value::Integer(j as i64),
                            ])
                        })
                        .collect(),
                )
            }
        };
        toml::Value::String(s.to_string())
    }
}

/// Number of sub-steps per `sim.dt` step (`sim.substeps`): a count, or `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Value", into = "toml::Value")]
pub enum Substeps {
    /// A fixed count ≥ 1.
    Fixed(u32),
    /// Chosen per step from the stiffest spring, the contact stiffness and the damping so that
    /// an explicit integrator stays below its stability limit.
    Auto,
}

impl Default for Substeps {
    fn default() -> Self {
        Substeps::Fixed(1)
    }
}

impl TryFrom<toml::Value> for Substeps {
    type Error = String;
    fn try_from(v: toml::Value) -> Result<Self, String> {
        match v {
            toml::Value::String(s) if s == "auto" => Ok(Substeps::Auto),
            toml::Value::Integer(n) if (1..=1_000_000).contains(&n) => {
                Ok(Substeps::Fixed(n as u32))
            }
            other => Err(format!(
                "{other} is not a sub-step count: must be an integer in 1..=1000000 or \"auto\""
            )),
        }
    }
}

impl From<Substeps> for toml::Value {
    fn from(s: Substeps) -> toml::Value {
        match s {
            Substeps::Fixed(n) => toml::Value::Integer(n as i64),
            Substeps::Auto => toml::Value::String("auto".into()),
        }
    }
}

/// `[sim]`: time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Time step, seconds. Default 0.001.
    pub dt: f64,
    /// Integrator. Default `"symplectic-euler"`.
    pub integrator: Integrator,
    /// Simulated time of a run, seconds. Default 3.
    pub duration: f64,
    /// Sub-steps per step: an integer ≥ 1 or `"auto"`. Default 1.
    pub substeps: Substeps,
    /// Relative residual at which the implicit integrator's conjugate gradients stop.
    /// Default 1e-6.
    pub cg_tolerance: f64,
    /// Iteration cap of the implicit integrator's conjugate gradients. Default 200.
    pub cg_max_iterations: u32,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 0.001,
            integrator: Integrator::SymplecticEuler,
            duration: 3.0,
            substeps: Substeps::Fixed(1),
            cg_tolerance: 1e-6,
            cg_max_iterations: 200,
        }
    }
}

/// `[net]`: the goal net. Defaults are the seed report's base configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetConfig {
    /// Particles along x and y, `[nx, ny]`, each ≥ 2. Default `[20, 20]`.
    pub nodes: [u32; 2],
    /// Rest distance between neighbours along x and y, units. Default `[40, 20]`.
    pub spacing: [f64; 2],
    /// Spring stiffness k, force per unit of stretch. Default 100.
    pub stiffness: f64,
    /// Spring damping kd, force per unit of relative speed. Default 5.
    pub damping: f64,
    /// `"relative"` (default) or `"axial"`.
    pub damping_mode: DampingMode,
    /// Mass of each particle. Default 0.1.
    pub node_mass: f64,
    /// Elastic tension k (l − L) past which a spring breaks; `inf` for unbreakable.
    /// Default 200.
    pub break_force: f64,
    /// Spring layout. Default `"structural"`.
    pub layout: Layout,
    /// Pinned particles. Default `"border"`.
    pub pinned: Pinned,
}

impl Default for NetConfig {
    fn default() -> Self {
        NetConfig {
            nodes: [20, 20],
            spacing: [40.0, 20.0],
            stiffness: 100.0,
            damping: 5.0,
            damping_mode: DampingMode::Relative,
            node_mass: 0.1,
            break_force: 200.0,
            layout: Layout::Structural,
            pinned: Pinned::Border,
        }
    }
}

/// `[ball]`: the ball. In a goal scene it is shot at the net (`radius`, `mass`, `velocity`,
/// `distance`); in a sea scene it is the beach ball (`radius`, `mass` or `density`, `position`,
/// `mode`, `water_density`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BallConfig {
    /// Radius, units. Default 50.
    pub radius: f64,
    /// Mass. Default 3 (goal scene). In a sea scene, either `mass` or `density` is given.
    pub mass: Option<f64>,
    /// Goal scene: initial velocity, units/s. Default `[0, 0, -500]`, straight at the net.
    pub velocity: [f64; 3],
    /// Goal scene: distance from the ball's centre to the net's rest plane, units. Default 200.
    pub distance: f64,
    /// Sea scene: `"kinematic"` (the report's) or `"buoyant"`. Default `"kinematic"`.
    pub mode: BallMode,
    /// Sea scene: density, mass per cubic unit (instead of `mass`).
    pub density: Option<f64>,
    /// Sea scene: initial centre `[x, y, z]`, units. Default `[0, 0, 0]`.
    pub position: [f64; 3],
    /// Sea scene: density of the water, mass per cubic unit. Default 0.001 (1000 kg/m³ in
    /// kilograms per cubic centimetre).
    pub water_density: f64,
    /// Sea scene, buoyant ball: water drag rate, 1/s (force −drag · mass of water displaced ·
    /// velocity relative to the water; at rest afloat, the damping rate). Default 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<f64>,
}

impl Default for BallConfig {
    fn default() -> Self {
        BallConfig {
            radius: 50.0,
            mass: None,
            velocity: [0.0, 0.0, -500.0],
            distance: 200.0,
            mode: BallMode::Kinematic,
            density: None,
            position: [0.0, 0.0, 0.0],
            water_density: 0.001,
            drag: None,
        }
    }
}

impl BallConfig {
    /// The goal ball's mass: `mass`, or 3 when not given.
    pub fn goal_mass(&self) -> f64 {
        self.mass.unwrap_or(3.0)
    }
}

/// How the beach ball moves on the sea (`ball.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BallMode {
    /// The report's: sits on the surface point under it and spins as it travels.
    #[default]
    Kinematic,
    /// Gravity, Archimedes' force from the submerged cap, and water drag.
    Buoyant,
}

/// `[contact]`: the ball–net contact springs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactConfig {
    /// Stiffness of a contact spring. Default 500.
    pub stiffness: f64,
    /// Ball-centre-to-particle distance below which a contact spring exists, units.
    /// Default 51.
    pub activation_distance: f64,
    /// Rest length of a contact spring, units; it only pushes. Default 51.
    pub rest_length: f64,
    /// `"springs"` (the report's, default) or `"swept"` (no tunnelling).
    pub mode: ContactMode,
}

impl Default for ContactConfig {
    fn default() -> Self {
        ContactConfig {
            stiffness: 500.0,
            activation_distance: 51.0,
            rest_length: 51.0,
            mode: ContactMode::Springs,
        }
    }
}

/// A whole scene: either a goal net (`[net]`, the default) or a sea (`[sea]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name, shown in outputs. Default `"scene"`.
    #[serde(default = "default_name")]
    pub name: String,
    /// Uniform gravity, units/s². Default `[0, 0, 0]` (the report names none).
    #[serde(default)]
    pub gravity: [f64; 3],
    /// Time stepping.
    #[serde(default)]
    pub sim: SimConfig,
    /// The net (goal scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub net: Option<NetConfig>,
    /// The ball.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball: Option<BallConfig>,
    /// Ball–net contact (goal scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactConfig>,
    /// The sea (sea scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sea: Option<crate::waves::SeaConfig>,
}

fn default_name() -> String {
    "scene".to_string()
}

/// The most steps one run may take (a guard against a typo such as `sim.dt = 1e-30`).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// What a scene simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneKind {
    /// Part 1: a net hit by a ball.
    Goal,
    /// Part 2: waves on a height map with a beach ball.
    Sea,
}

/// The built-in scenes: name and TOML text (the files of `scenes/`).
pub const BUILTINS: &[(&str, &str)] = &[
    ("goal", include_str!("../../../scenes/goal.toml")),
    ("calm-sea", include_str!("../../../scenes/calm-sea.toml")),
    ("rough-sea", include_str!("../../../scenes/rough-sea.toml")),
    (
        "directional-wave",
        include_str!("../../../scenes/directional-wave.toml"),
    ),
    (
        "radial-wave",
        include_str!("../../../scenes/radial-wave.toml"),
    ),
    (
        "gerstner-wave",
        include_str!("../../../scenes/gerstner-wave.toml"),
    ),
];

/// Every scene key: dotted name and a one-line description with unit and default.
/// `sea.waves` is a list of tables; its entries are addressed as `sea.waves.0.amplitude`.
pub const KEYS: &[(&str, &str)] = &[
    ("name", "scene name shown in outputs (default \"scene\")"),
    ("gravity", "uniform gravity [x, y, z], units/s² (default [0, 0, 0])"),
    ("sim.dt", "time step, s (default 0.001)"),
    (
        "sim.integrator",
        "explicit-euler | symplectic-euler | rk4 | implicit-euler (default symplectic-euler)",
    ),
    ("sim.duration", "simulated time of a run, s (default 3)"),
    ("sim.substeps", "sub-steps per step: integer >= 1 or \"auto\" (default 1)"),
    ("sim.cg_tolerance", "implicit-euler CG relative residual (default 1e-6)"),
    ("sim.cg_max_iterations", "implicit-euler CG iteration cap (default 200)"),
    ("net.nodes", "particles [nx, ny], each >= 2 (default [20, 20])"),
    ("net.spacing", "rest spacing [x, y], units (default [40, 20])"),
    ("net.stiffness", "spring stiffness k (default 100)"),
    ("net.damping", "spring damping kd (default 5)"),
    ("net.damping_mode", "relative | axial (default relative)"),
    ("net.node_mass", "mass of each particle (default 0.1)"),
    ("net.break_force", "elastic tension that breaks a spring; inf = never (default 200)"),
    (
        "net.layout",
        "structural | shear | bend | structural-shear | structural-bend | shear-bend | structural-shear-bend",
    ),
    (
        "net.pinned",
        "none | corners | border | top | goal | [[i, j], ...] (default border)",
    ),
    ("ball.radius", "ball radius, units (default 50)"),
    ("ball.mass", "ball mass (goal default 3); sea: or give ball.density (sea default: a tenth of the water's density)"),
    ("ball.velocity", "goal: initial velocity [x, y, z], units/s (default [0, 0, -500])"),
    ("ball.distance", "goal: ball centre to net plane, units (default 200)"),
    ("ball.mode", "sea: kinematic (rides the surface) | buoyant (gravity, Archimedes, drag) (default kinematic)"),
    ("ball.density", "sea: ball density, mass per cubic unit, instead of mass (default a tenth of the water's)"),
    ("ball.position", "sea: initial centre [x, y, z], units; kinematic uses x, z only (default [0, 0, 0])"),
    ("ball.water_density", "sea: water density, mass per cubic unit (default 0.001 = 1000 kg/m³ in kg/cm³)"),
    ("ball.drag", "sea, buoyant: water drag rate, 1/s: force -drag * displaced water mass * relative velocity (default 8)"),
    ("contact.stiffness", "contact spring stiffness (default 500)"),
    ("contact.activation_distance", "contact spring exists below this distance (default 51)"),
    ("contact.rest_length", "contact spring rest length; it only pushes (default 51)"),
    ("contact.mode", "springs | swept (default springs)"),
    ("sea.size", "size of the height map [x, z], units, centred on the origin (default [4000, 4000])"),
    ("sea.resolution", "grid points [nx, nz], each >= 2, at most 4096 x 4096 in all (default [128, 128])"),
    ("sea.preset", "calm | rough: draw sea.count waves from the report's table (default none)"),
    ("sea.count", "preset: number of waves drawn, 1..=1024 (default 8)"),
    ("sea.seed", "preset: seed of the draws (default 1)"),
    ("sea.kind", "preset: kind of the waves drawn: directional | radial | gerstner (default gerstner)"),
    ("sea.steepness", "preset: total Gerstner steepness S in [0, 1], Q_i = min(1, S / (N A_i W_i)); gerstner only (default 0.5)"),
    ("sea.direction", "preset: mean wave direction D [x, z]; crests travel towards -D (default [1, 0])"),
    ("sea.spread", "preset: half-angle of the cone of directions, degrees in [0, 180] (default 30)"),
    ("sea.waves", "list of waves: kind, amplitude, wavelength, speed, direction | epicentre, steepness"),
];

impl Scene {
    /// The names of the built-in scenes.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTINS.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of a built-in scene.
    pub fn builtin_text(name: &str) -> Result<&'static str, SceneError> {
        BUILTINS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| SceneError::UnknownScene {
                name: name.to_string(),
                known: Scene::builtin_names().join(", "),
            })
    }

    /// A built-in scene, parsed and validated.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        Scene::from_toml_with(Scene::builtin_text(name)?, &[])
    }

    /// Parses and validates scene TOML text.
    pub fn from_toml(text: &str) -> Result<Scene, SceneError> {
        Scene::from_toml_with(text, &[])
    }

    /// Parses scene TOML text, applies `KEY=VALUE` overrides in order, and validates.
    pub fn from_toml_with(text: &str, overrides: &[String]) -> Result<Scene, SceneError> {
        let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            SceneError::Parse(format!("scene TOML does not parse: {e}"))
        })?;
        for o in overrides {
            apply_override(&mut table, o)?;
        }
        let scene = Scene::from_table(table)?;
        scene.validate()?;
        Ok(scene)
    }

    /// Deserialises an already-parsed table (no validation).
    pub fn from_table(table: toml::Table) -> Result<Scene, SceneError> {
        check_keys(&table)?;
        serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            SceneError::Parse(format!("{path}: {}", inner.message()))
        })
    }

    /// The scene as TOML text that [`Scene::from_toml`] reads back to an equal scene.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scene always serialises to TOML")
    }

    /// What this scene simulates.
    pub fn kind(&self) -> SceneKind {
        if self.sea.is_some() {
            SceneKind::Sea
        } else {
            SceneKind::Goal
        }
    }

    /// The net section, with defaults when absent.
    pub fn net_or_default(&self) -> NetConfig {
        self.net.clone().unwrap_or_default()
    }

    /// The ball section, with defaults when absent.
    pub fn ball_or_default(&self) -> BallConfig {
        self.ball.clone().unwrap_or_default()
    }

    /// The contact section, with defaults when absent.
    pub fn contact_or_default(&self) -> ContactConfig {
        self.contact.clone().unwrap_or_default()
    }

    /// Number of steps of `sim.duration` at `sim.dt`, rounded to nearest (at most
    /// [`MAX_STEPS`] for a validated scene).
    pub fn steps(&self) -> u64 {
        (self.sim.duration / self.sim.dt).round() as u64
    }

    /// Checks every value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        let s = &self.sim;
        positive("sim.dt", s.dt)?;
        if !(s.duration.is_finite() && s.duration >= 0.0) {
            return Err(SceneError::invalid(
                "sim.duration",
                s.duration,
                "must be a finite number >= 0",
            ));
        }
        let steps = (s.duration / s.dt).round();
        if steps > MAX_STEPS as f64 {
            return Err(SceneError::invalid(
                "sim.duration",
                num(s.duration),
                &format!(
                    "at sim.dt = {} that is {steps:.3e} steps; a run has at most {MAX_STEPS} steps",
                    num(s.dt)
                ),
            ));
        }
        positive("sim.cg_tolerance", s.cg_tolerance)?;
        if s.cg_max_iterations == 0 {
            return Err(SceneError::invalid(
                "sim.cg_max_iterations",
                0,
                "must be >= 1",
            ));
        }
        finite_vec("gravity", &self.gravity)?;
        if self.sea.is_some() && (self.net.is_some() || self.contact.is_some()) {
            return Err(SceneError::invalid(
                "sea",
                "[sea] together with [net] or [contact]",
                "a scene is either a goal net ([net], [contact]) or a sea ([sea]), not both",
            ));
        }
        match self.kind() {
            SceneKind::Goal => self.validate_goal(),
            SceneKind::Sea => {
                self.sea.as_ref().expect("sea scene").validate()?;
                crate::waves::validate_sea_ball(
                    &self.ball_or_default(),
                    self.ball.is_some(),
                    self.gravity,
                )
            }
        }
    }

    fn validate_goal(&self) -> Result<(), SceneError> {
        let n = self.net_or_default();
        for (axis, &c) in ["x", "y"].iter().zip(&n.nodes) {
            if c < 2 {
                return Err(SceneError::invalid(
                    "net.nodes",
                    format!("{:?}", n.nodes),
                    &format!("each count must be >= 2 (the {axis} count is {c})"),
                ));
            }
        }
        let total = n.nodes[0] as u64 * n.nodes[1] as u64;
        if total > 50_000_000 {
            return Err(SceneError::invalid(
                "net.nodes",
                format!("{:?}", n.nodes),
                "at most 50 000 000 particles in all",
            ));
        }
        for &sp in &n.spacing {
            if !(sp.is_finite() && sp > 0.0) {
                return Err(SceneError::invalid(
                    "net.spacing",
                    format!("{:?}", n.spacing),
                    "each spacing must be a finite number > 0",
                ));
            }
        }
        non_negative("net.stiffness", n.stiffness)?;
        non_negative("net.damping", n.damping)?;
        positive("net.node_mass", n.node_mass)?;
        if n.break_force.is_nan() || n.break_force <= 0.0 {
            return Err(SceneError::invalid(
                "net.break_force",
                n.break_force,
                "must be > 0, or inf for unbreakable",
            ));
        }
        if let Pinned::List(l) = &n.pinned {
            for &[i, j] in l {
                if i >= n.nodes[0] as usize || j >= n.nodes[1] as usize {
                    return Err(SceneError::invalid(
                        "net.pinned",
                        format!("[{i}, {j}]"),
                        &format!(
                            "grid index out of range: i must be < {} and j < {}",
                            n.nodes[0], n.nodes[1]
                        ),
                    ));
                }
            }
        }
        let b = self.ball_or_default();
        positive("ball.radius", b.radius)?;
        if b.density.is_some() {
            return Err(SceneError::invalid(
                "ball.density",
                b.density.unwrap_or_default(),
                "only a sea scene's ball has a density; give ball.mass",
            ));
        }
        if let Some(d) = b.drag {
            return Err(SceneError::invalid(
                "ball.drag",
                d,
                "only a sea scene's ball has a water drag",
            ));
        }
        positive("ball.mass", b.goal_mass())?;
        finite_vec("ball.velocity", &b.velocity)?;
        positive("ball.distance", b.distance)?;
        let c = self.contact_or_default();
        non_negative("contact.stiffness", c.stiffness)?;
        non_negative("contact.activation_distance", c.activation_distance)?;
        non_negative("contact.rest_length", c.rest_length)?;
        Ok(())
    }
}

/// A number as a person would write it: `-1`, `0.001`, `1e-300` (never 300 digits).
pub fn num(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() <= 12 {
        plain
    } else {
        format!("{v:e}")
    }
}

fn positive(key: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            key,
            num(v),
            "must be a finite number > 0",
        ))
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            key,
            num(v),
            "must be a finite number >= 0",
        ))
    }
}

fn finite_vec(key: &str, v: &[f64]) -> Result<(), SceneError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SceneError::invalid(
            key,
            format!("{v:?}"),
            "every component must be finite",
        ))
    }
}

/// Reads a `--set` value as TOML (numbers, booleans, arrays, inline tables, `inf`), or as a
/// bare string when it is not TOML.
pub fn parse_value(text: &str) -> toml::Value {
    let wrapped = format!("v = {text}");
    match wrapped.parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

/// Applies one `KEY=VALUE` override to a scene table.
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), SceneError> {
    let (key, value) = assignment
        .split_once('=')
        .ok_or_else(|| SceneError::BadOverride(assignment.to_string()))?;
    let key = key.trim();
    if key.is_empty() {
        return Err(SceneError::BadOverride(assignment.to_string()));
    }
    set_key(table, key, parse_value(value.trim()))
}

/// Sets a dotted key (`net.stiffness`, `sea.waves.0.amplitude`) in a scene table.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), SceneError> {
    check_key_name(key)?;
    let parts: Vec<&str> = key.split('.').collect();
    set_in_table(table, &parts, value, key, 0)
}

fn set_in_table(
    t: &mut toml::Table,
    parts: &[&str],
    value: toml::Value,
    key: &str,
    depth: usize,
) -> Result<(), SceneError> {
    if parts.len() == 1 {
        t.insert(parts[0].to_string(), value);
        return Ok(());
    }
    // A part followed by a number is a list (`sea.waves.0.amplitude`).
    let is_list = parts[1].parse::<usize>().is_ok();
    let entry = t.entry(parts[0].to_string()).or_insert_with(|| {
        if is_list {
            toml::Value::Array(Vec::new())
        } else {
            toml::Value::Table(toml::Table::new())
        }
    });
    set_in_value(entry, &parts[1..], value, key, depth + 1)
}

fn set_in_value(
    v: &mut toml::Value,
    parts: &[&str],
    value: toml::Value,
    key: &str,
    depth: usize,
) -> Result<(), SceneError> {
    let parent = || key.split('.').take(depth).collect::<Vec<_>>().join(".");
    match v {
        toml::Value::Table(t) => set_in_table(t, parts, value, key, depth),
        toml::Value::Array(a) => {
            let idx: usize = parts[0].parse().map_err(|_| SceneError::UnknownKey {
                key: key.to_string(),
                hint: format!("`{}` is a list; address its entries by number", parent()),
            })?;
            let len = a.len();
            if idx > len {
                return Err(SceneError::invalid(
                    key,
                    idx,
                    &format!(
                        "list index out of range: the list has {len} entries (use {len} to append)"
                    ),
                ));
            }
            if idx == len {
                a.push(toml::Value::Table(toml::Table::new()));
            }
            if parts.len() == 1 {
                a[idx] = value;
                Ok(())
            } else {
                set_in_value(&mut a[idx], &parts[1..], value, key, depth + 1)
            }
        }
        _ => Err(SceneError::UnknownKey {
            key: key.to_string(),
            hint: format!("`{}` is a value, not a table", parent()),
        }),
    }
}

/// Whether a dotted key names a scene key (or lies inside `sea.waves`).
fn check_key_name(key: &str) -> Result<(), SceneError> {
    if KEYS.iter().any(|(k, _)| *k == key) {
        return Ok(());
    }
    if let Some(rest) = key.strip_prefix("sea.waves.") {
        let mut it = rest.splitn(2, '.');
        let idx = it.next().unwrap_or("");
        if idx.parse::<usize>().is_ok() {
            match it.next() {
                None => return Ok(()),
                Some(field) if crate::waves::WAVE_KEYS.contains(&field) => return Ok(()),
                Some(field) => {
                    return Err(SceneError::UnknownKey {
                        key: key.to_string(),
                        hint: format!(
                            "a wave has no `{field}`; its keys are {}",
                            crate::waves::WAVE_KEYS.join(", ")
                        ),
                    })
                }
            }
        }
    }
    let section = key.split('.').next().unwrap_or("");
    if ["sim", "net", "ball", "contact", "sea"].contains(&key) {
        return Err(SceneError::UnknownKey {
            key: key.to_string(),
            hint: format!(
                "[{key}] is a table: set one of its keys, e.g. `deforma keys | grep '^{key}\\.'`"
            ),
        });
    }
    let siblings: Vec<&str> = KEYS
        .iter()
        .map(|(k, _)| *k)
        .filter(|k| k.starts_with(&format!("{section}.")))
        .collect();
    let hint = if siblings.is_empty() {
        "the sections are sim, net, ball, contact, sea (and the top-level keys name, gravity); \
         run `deforma keys` for the full list"
            .to_string()
    } else {
        format!("the keys of [{section}] are {}", siblings.join(", "))
    };
    Err(SceneError::UnknownKey {
        key: key.to_string(),
        hint,
    })
}

/// Checks every key of a parsed table against [`KEYS`], for a message that names the key.
fn check_keys(table: &toml::Table) -> Result<(), SceneError> {
    fn walk(prefix: &str, t: &toml::Table) -> Result<(), SceneError> {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            if key == "sea.waves" {
                if let toml::Value::Array(a) = v {
                    for (i, w) in a.iter().enumerate() {
                        if let toml::Value::Table(wt) = w {
                            for wk in wt.keys() {
                                check_key_name(&format!("sea.waves.{i}.{wk}"))?;
                            }
                        }
                    }
                }
                continue;
            }
            match v {
                toml::Value::Table(sub)
                    if prefix.is_empty() && !KEYS.iter().any(|(k2, _)| *k2 == key) =>
                {
                    walk(&key, sub)?
                }
                _ => check_key_name(&key)?,
            }
        }
        Ok(())
    }
    walk("", table)
}
