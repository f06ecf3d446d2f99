//! The named studies (their keys, default values and fixed overrides), and how a value of
//! `--values` becomes scene overrides.

use super::result::Value;
use super::StudyError;
use crate::scene::{Integrator, Layout, Scene};

/// How a named study turns one value into scene overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sweep {
    /// `ball.velocity = [0, 0, -v]`, v >= 0.
    Speed,
    /// One positive number for the key.
    Positive,
    /// One number >= 0 for the key.
    NonNegative,
    /// `ball.radius = r`, with the contact reach following: activation distance and contact rest
    /// length `r + 1` (the seed's 51 for its radius 50).
    Radius,
    /// `net.nodes = [n, n]` over the base scene's extent: the spacing follows.
    Nodes,
    /// A layout name.
    Layout,
    /// An integrator name.
    Integrator,
}

/// A named study.
pub struct StudyDef {
    /// Its name on the command line.
    pub name: &'static str,
    /// The scene key it sweeps.
    pub key: &'static str,
    /// What a value means, with its unit (the plots' x axis).
    pub axis: &'static str,
    /// Default values.
    pub defaults: &'static [&'static str],
    /// Overrides applied to every run, before the user's --set.
    pub fixed: &'static [&'static str],
    /// Why these defaults, in one line.
    pub about: &'static str,
    sweep: Sweep,
}

/// The named studies.
pub const STUDIES: &[StudyDef] = &[
    StudyDef {
        name: "ball-speed",
        key: "ball.velocity",
        axis: "ball speed toward the net (units/s)",
        defaults: &["250", "500", "750", "1000", "1125", "1250", "1500", "2000", "3000"],
        fixed: &["net.break_force=inf"],
        about: "ball.velocity = [0, 0, -v]; an unbreakable net, so that a pass is the contact springs \
                failing to turn the ball back (report item 3), not a tear; with the seed's break force 200 \
                the net tears and the ball passes from about 350",
        sweep: Sweep::Speed,
    },
    StudyDef {
        name: "ball-mass",
        key: "ball.mass",
        axis: "ball mass",
        defaults: &["0.5", "1", "2", "3", "5", "7", "10"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net, so the deflection is the stretch, not a hole (item 4); a ball that \
                passes leaves the trend check; --set net.layout=bend --values 1,3,5,7,10,15 is its bend case",
        sweep: Sweep::Positive,
    },
    StudyDef {
        name: "ball-radius",
        key: "ball.radius",
        axis: "ball radius (units)",
        defaults: &["5", "10", "15", "20", "25", "35", "50", "80"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net; contact.activation_distance and contact.rest_length follow as r + 1 (the seed's 51 \
                for 50), since contact springs act from the ball's centre (item 5)",
        sweep: Sweep::Radius,
    },
    StudyDef {
        name: "node-mass",
        key: "net.node_mass",
        axis: "node mass",
        defaults: &["0.02", "0.05", "0.1", "0.2", "0.3", "0.5"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net, so the deflection is the stretch (item 6); 0.02 is near the explicit \
                damping limit of dt = 1 ms, and past 0.5 the deflection levels off (57.2 at 1 against 56.5 at 0.5)",
        sweep: Sweep::Positive,
    },
    StudyDef {
        name: "nodes",
        key: "net.nodes",
        axis: "nodes per side (n x n over the same net size)",
        defaults: &["4", "6", "8", "10", "14", "20", "30", "40"],
        fixed: &[],
        about: "net.nodes = [n, n] with net.spacing scaled so the net keeps the scene's extent (760 x 380 \
                in the seed) (item 7)",
        sweep: Sweep::Nodes,
    },
    StudyDef {
        name: "stiffness",
        key: "net.stiffness",
        axis: "net spring stiffness k",
        defaults: &["25", "50", "100", "200", "400", "800", "1600"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net, so that stiffer springs are not simply torn sooner (item 8)",
        sweep: Sweep::Positive,
    },
    StudyDef {
        name: "damping",
        key: "net.damping",
        axis: "net damping kd",
        defaults: &["0", "1", "2", "5", "10", "20", "30"],
        fixed: &["net.break_force=inf", "sim.duration=10"],
        about: "unbreakable net, 10 s runs so that light damping has time to rest; 30 is past the \
                explicit stability limit of dt = 1 ms (item 9)",
        sweep: Sweep::NonNegative,
    },
    StudyDef {
        name: "layout",
        key: "net.layout",
        axis: "spring layout",
        defaults: &[
            "structural",
            "shear",
            "bend",
            "structural-shear",
            "structural-bend",
            "shear-bend",
            "structural-shear-bend",
        ],
        fixed: &["net.break_force=inf"],
        about: "all seven layouts on an unbreakable net, so deflection measures stiffness (item 1)",
        sweep: Sweep::Layout,
    },
    StudyDef {
        name: "integrator",
        key: "sim.integrator",
        axis: "integrator",
        defaults: &["explicit-euler", "symplectic-euler", "rk4", "implicit-euler"],
        fixed: &[],
        about: "every integrator on the seed scene as it is; a run that fails is a row with outcome \"error\"",
        sweep: Sweep::Integrator,
    },
];

impl StudyDef {
    /// The scene keys the study sets for each value (which `--set` may not touch).
    pub fn swept_keys(&self) -> Vec<&'static str> {
        match self.sweep {
            Sweep::Radius => vec![
                "ball.radius",
                "contact.activation_distance",
                "contact.rest_length",
            ],
            Sweep::Nodes => vec!["net.nodes", "net.spacing"],
            _ => vec![self.key],
        }
    }
}

/// Splits `--values` at commas outside brackets and braces.
pub fn split_values(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut cur = String::new();
    for c in s.chars() {
        match c {
            '[' | '{' => depth += 1,
            ']' | '}' => depth -= 1,
            _ => {}
        }
        if c == ',' && depth == 0 {
            out.push(cur.trim().to_string());
            cur.clear();
        } else {
            cur.push(c);
        }
    }
    out.push(cur.trim().to_string());
    out
}

fn number(study: &str, v: &str, what: &str) -> Result<f64, StudyError> {
    let x: f64 = v.parse().map_err(|_| {
        StudyError(format!(
            "--values {v}: study {study} takes {what}; `{v}` is not a number"
        ))
    })?;
    if !x.is_finite() {
        return Err(StudyError(format!(
            "--values {v}: study {study} takes {what}, finite"
        )));
    }
    Ok(x)
}

/// The overrides of one value of a named study, and the value as reported.
pub fn assignments(
    def: &StudyDef,
    v: &str,
    base: &Scene,
) -> Result<(Value, Vec<String>), StudyError> {
    let (name, key) = (def.name, def.key);
    match def.sweep {
        Sweep::Speed => {
            let x = number(name, v, "speeds >= 0 in units/s")?;
            if x < 0.0 {
                return Err(StudyError(format!(
                    "--values {v}: study {name} takes speeds >= 0 in units/s (the ball flies straight at the net)"
                )));
            }
            Ok((
                Value::Num(x),
                vec![format!("ball.velocity=[0.0, 0.0, {}]", -x)],
            ))
        }
        Sweep::Positive | Sweep::NonNegative => {
            let x = number(name, v, &format!("numbers for {key}"))?;
            let ok = if def.sweep == Sweep::Positive {
                x > 0.0
            } else {
                x >= 0.0
            };
            if !ok {
                let rule = if def.sweep == Sweep::Positive {
                    "> 0"
                } else {
                    ">= 0"
                };
                return Err(StudyError(format!(
                    "--values {v}: study {name} sweeps {key}, which must be {rule}"
                )));
            }
            Ok((Value::Num(x), vec![format!("{key}={x:?}")]))
        }
        Sweep::Radius => {
            let x = number(name, v, "radii > 0")?;
            if x <= 0.0 {
                return Err(StudyError(format!(
                    "--values {v}: study {name} takes radii > 0"
                )));
            }
            Ok((
                Value::Num(x),
                vec![
                    format!("ball.radius={x:?}"),
                    format!("contact.activation_distance={:?}", x + 1.0),
                    format!("contact.rest_length={:?}", x + 1.0),
                ],
            ))
        }
        Sweep::Nodes => {
            let n: u32 = v.parse().ok().filter(|&n| n >= 2).ok_or_else(|| {
                StudyError(format!(
                    "--values {v}: study {name} takes whole numbers of nodes per side >= 2 (the net is n x n)"
                ))
            })?;
            let net = base.net_or_default();
            let w = (net.nodes[0] - 1) as f64 * net.spacing[0];
            let h = (net.nodes[1] - 1) as f64 * net.spacing[1];
            let m = (n - 1) as f64;
            Ok((
                Value::Num(n as f64),
                vec![
                    format!("net.nodes=[{n}, {n}]"),
                    format!("net.spacing=[{:?}, {:?}]", w / m, h / m),
                ],
            ))
        }
        Sweep::Layout => {
            if Layout::from_name(v).is_none() {
                let all: Vec<&str> = Layout::ALL.iter().map(|l| l.name()).collect();
                return Err(StudyError(format!(
                    "--values {v}: study {name} takes layouts: {}",
                    all.join(", ")
                )));
            }
            Ok((Value::Text(v.to_string()), vec![format!("net.layout={v}")]))
        }
        Sweep::Integrator => {
            if !Integrator::ALL.iter().any(|i| i.name() == v) {
                let all: Vec<&str> = Integrator::ALL.iter().map(|i| i.name()).collect();
                return Err(StudyError(format!(
                    "--values {v}: study {name} takes integrators: {}",
                    all.join(", ")
                )));
            }
            Ok((
                Value::Text(v.to_string()),
                vec![format!("sim.integrator={v}")],
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_at_top_level_commas() {
        assert_eq!(split_values("1, 2,3"), ["1", "2", "3"]);
        assert_eq!(
            split_values("[0,0,-500],[0, 1, 2]"),
            ["[0,0,-500]", "[0, 1, 2]"]
        );
        assert_eq!(split_values("{a = 1, b = 2},x"), ["{a = 1, b = 2}", "x"]);
        assert_eq!(split_values("1,,2"), ["1", "", "2"]);
    }

    #[test]
    fn nodes_keep_the_net_extent() {
        let base = Scene::builtin("goal").unwrap();
        let def = STUDIES.iter().find(|d| d.name == "nodes").unwrap();
        let (v, sets) = assignments(def, "39", &base).ok().unwrap();
        assert_eq!(v, Value::Num(39.0));
        // The seed net is 19 x 40 = 760 wide and 19 x 20 = 380 high: 38 gaps of 20 and 10.
        assert_eq!(sets, ["net.nodes=[39, 39]", "net.spacing=[20.0, 10.0]"]);
    }
}
