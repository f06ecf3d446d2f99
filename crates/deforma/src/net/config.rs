//! `[net]`: the goal net's configuration: layouts, damping modes, pins, and its checks.

use serde::{Deserialize, Serialize};

use crate::check::{non_negative, positive};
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
    /// Whether non-neighbouring particles are kept `thickness` apart ([`crate::collide`]).
    /// Default false.
    pub self_collision: bool,
    /// The distance self-collision keeps between non-neighbouring particles, units; below the
    /// smallest rest distance of two of them. Default 5.
    pub thickness: f64,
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
            self_collision: false,
            thickness: 5.0,
        }
    }
}

impl NetConfig {
    /// Checks every `[net]` value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        let n = self;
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
        check_break_force(n.break_force)?;
        positive("net.thickness", n.thickness)?;
        let closest = crate::collide::closest_non_neighbours(n.spacing);
        if n.self_collision && n.thickness >= closest {
            return Err(SceneError::invalid(
                "net.thickness",
                crate::check::num(n.thickness),
                &format!(
                    "with net.self_collision it must be below {}, the smallest rest distance \
                     between two particles not joined by a spring (at net.spacing {:?}), or \
                     the net at rest would already touch itself",
                    (closest * 1e4).floor() / 1e4,
                    n.spacing
                ),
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
        Ok(())
    }
}

/// Checks a break force: > 0, or `inf` for unbreakable.
pub fn check_break_force(limit: f64) -> Result<(), SceneError> {
    if limit.is_nan() || limit <= 0.0 {
        return Err(SceneError::invalid(
            "net.break_force",
            limit,
            "must be > 0, or inf for unbreakable",
        ));
    }
    Ok(())
}

/// The keys of `[net]` (dotted name, what it is and its unit; the default comes from `Default`, see
/// [`crate::scene::keys`]).
pub const KEYS: &[(&str, &str)] = &[
    ("net.nodes", "particles [nx, ny], each >= 2"),
    ("net.spacing", "rest spacing [x, y], units"),
    ("net.stiffness", "spring stiffness k"),
    ("net.damping", "spring damping kd"),
    ("net.damping_mode", "relative | axial"),
    ("net.node_mass", "mass of each particle"),
    ("net.break_force", "elastic tension that breaks a spring; inf = never"),
    ("net.layout", "structural | shear | bend | structural-shear | structural-bend | shear-bend | structural-shear-bend"),
    ("net.pinned", "none | corners | border | top | goal | [[i, j], ...]"),
    ("net.self_collision", "keep particles not joined by a spring net.thickness apart: true | false"),
    ("net.thickness", "distance self-collision keeps between particles, units, > 0"),
];
