//! `[[events]]`: what a hand does to the net during a run — cut, grab, release, pin, unpin —
//! written in a scene so a run in the viewer replays headless (`deforma run`), in studies and
//! in tests. [`GoalSim`](crate::goal::GoalSim) applies each event at the first step that
//! starts at or after its time `at`.
//!
//! ```toml
//! [[events]]
//! at = 0.5                                             # seconds
//! cut = { from = [-500.0, 0.0, 0.0], to = [500.0, 0.0, 0.0] }
//! # or: grab = { node = [i, j], to = [x, y, z] }       held until a release of the node
//! #     grab = { nodes = [[i, j], [i, j], [i, j]], weights = [a, b, c], to = [x, y, z] }
//! #                                                    a point of a triangle of the net
//! #     grab = { ball = true, to = [x, y, z] }         the ball
//! #     release = { node = [i, j] }   /   release = { ball = true }
//! #     pin = [i, j]   /   unpin = [i, j]
//! ```
//!
//! A grab holds what it names — a node, the point of weights `a, b, c` (≥ 0, summing to 1)
//! between three nodes, or the ball — and pulls it towards `to` until a release names the node
//! (any of a point's three) or the ball; a later grab of the same particle moves its target.
//!
//! A cut removes every live spring whose present segment crosses the segment from–to, both
//! seen along the net's rest normal (z) (a stroke that only touches a spring, at a node or
//! along it, does not cut it); springs cut by hand are counted apart from torn ones.

use serde::{Deserialize, Serialize};

use crate::check::num;
use crate::error::SceneError;

/// A cut stroke: a segment, seen along the net's rest normal (z).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cut {
    /// One end, units.
    pub from: [f64; 3],
    /// The other end, units.
    pub to: [f64; 3],
}

/// What a hand holds: a node, a point of a triangle of the net, or the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hold {
    /// The node `[i, j]`.
    Node([usize; 2]),
    /// The point of barycentric `weights` (≥ 0, summing to 1) between three nodes.
    Point {
        /// The triangle's corners `[i, j]`.
        nodes: [[usize; 2]; 3],
        /// Their weights.
        weights: [f64; 3],
    },
    /// The ball.
    Ball,
}

/// A grab: what it holds (exactly one of `node`, `nodes` with `weights`, `ball = true`) is
/// pulled towards `to` until it is released.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrabAt {
    /// The grabbed node `[i, j]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<[usize; 2]>,
    /// The corners `[i, j]` of the triangle a grabbed point lies in …
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<[[usize; 2]; 3]>,
    /// … and the point's barycentric weights in it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<[f64; 3]>,
    /// Whether the ball is grabbed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub ball: bool,
    /// Where it is pulled to, units.
    pub to: [f64; 3],
}

impl GrabAt {
    /// A grab of `hold` towards `to`.
    #[must_use]
    pub fn of(hold: Hold, to: [f64; 3]) -> GrabAt {
        let mut g = GrabAt {
            to,
            ..GrabAt::default()
        };
        match hold {
            Hold::Node(n) => g.node = Some(n),
            Hold::Point { nodes, weights } => {
                g.nodes = Some(nodes);
                g.weights = Some(weights);
            }
            Hold::Ball => g.ball = true,
        }
        g
    }

    /// What it holds, if it names exactly one thing (a node, a point with both its nodes and
    /// its weights, or the ball).
    #[must_use]
    pub fn hold(&self) -> Option<Hold> {
        match (self.node, self.nodes, self.weights, self.ball) {
            (Some(n), None, None, false) => Some(Hold::Node(n)),
            (None, Some(nodes), Some(weights), false) => Some(Hold::Point { nodes, weights }),
            (None, None, None, true) => Some(Hold::Ball),
            _ => None,
        }
    }
}

/// A release: of the grab that holds a node (`node`), or the ball (`ball = true`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Release {
    /// The node `[i, j]` let go (the grab holding it, alone or as a corner of a point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<[usize; 2]>,
    /// Whether the ball is let go.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub ball: bool,
}

impl Release {
    /// What it lets go: a node or the ball, if it names exactly one.
    #[must_use]
    pub fn hold(&self) -> Option<Hold> {
        match (self.node, self.ball) {
            (Some(n), false) => Some(Hold::Node(n)),
            (None, true) => Some(Hold::Ball),
            _ => None,
        }
    }
}

/// One `[[events]]` entry: a time and exactly one action.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Event {
    /// When, s (applied at the first step that starts at or after it).
    pub at: f64,
    /// Cut the springs a stroke crosses.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cut: Option<Cut>,
    /// Grab a node and pull it towards a point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grab: Option<GrabAt>,
    /// Let a grabbed node go.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<Release>,
    /// Pin a node where it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pin: Option<[usize; 2]>,
    /// Free a pinned node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unpin: Option<[usize; 2]>,
}

/// What an event does, once checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// See [`Cut`].
    Cut(Cut),
    /// See [`GrabAt`].
    Grab(GrabAt),
    /// See [`Release`].
    Release(Release),
    /// Pin the node.
    Pin([usize; 2]),
    /// Unpin the node.
    Unpin([usize; 2]),
}

impl Event {
    /// The event's one action (checked by [`validate`]).
    #[must_use]
    pub fn action(&self) -> Option<Action> {
        let all = [
            self.cut.map(Action::Cut),
            self.grab.map(Action::Grab),
            self.release.map(Action::Release),
            self.pin.map(Action::Pin),
            self.unpin.map(Action::Unpin),
        ];
        let mut given = all.into_iter().flatten();
        match (given.next(), given.next()) {
            (Some(a), None) => Some(a),
            _ => None,
        }
    }
}

/// The actions an event may have, for messages.
const ACTIONS: &str =
    "cut = {from, to}, grab = {node, to} (or {nodes, weights, to}, or {ball = true, to}), \
     release = {node} (or {ball = true}), pin = [i, j] or unpin = [i, j]";

/// Checks a scene's events against its net (`nodes`) and its length (`duration`, s): exactly
/// one action each, times in [0, duration], nodes on the net, finite points. A message names
/// the event's index and field.
pub fn validate(events: &[Event], nodes: [u32; 2], duration: f64) -> Result<(), SceneError> {
    for (k, e) in events.iter().enumerate() {
        let key = |field: &str| format!("events.{k}.{field}");
        if !(e.at.is_finite() && e.at >= 0.0 && e.at <= duration) {
            return Err(SceneError::invalid(
                &key("at"),
                num(e.at),
                &format!("must be a time in [0, sim.duration = {}] s", num(duration)),
            ));
        }
        let Some(action) = e.action() else {
            return Err(SceneError::invalid(
                &format!("events.{k}"),
                "(its actions)",
                &format!("an event has exactly one of {ACTIONS}"),
            ));
        };
        let node = |field: &str, [i, j]: [usize; 2]| {
            if i < nodes[0] as usize && j < nodes[1] as usize {
                Ok(())
            } else {
                Err(SceneError::invalid(
                    &key(field),
                    format!("[{i}, {j}]"),
                    &format!("a node of the net: i < {} and j < {}", nodes[0], nodes[1]),
                ))
            }
        };
        let point = |field: &str, p: [f64; 3]| crate::check::finite_vec(&key(field), &p);
        match action {
            Action::Cut(c) => {
                point("cut.from", c.from)?;
                point("cut.to", c.to)?;
            }
            Action::Grab(g) => {
                match g.hold() {
                    Some(Hold::Node(n)) => node("grab.node", n)?,
                    Some(Hold::Point { nodes, weights }) => {
                        for (c, &n) in nodes.iter().enumerate() {
                            node(&format!("grab.nodes.{c}"), n)?;
                        }
                        check_weights(&key("grab.weights"), weights)?;
                    }
                    Some(Hold::Ball) => {}
                    None => {
                        return Err(SceneError::invalid(
                            &key("grab"),
                            "(what it holds)",
                            "exactly one of node = [i, j], nodes = [[i, j], [i, j], [i, j]] \
                             with weights = [a, b, c], or ball = true",
                        ))
                    }
                }
                point("grab.to", g.to)?;
            }
            Action::Release(r) => match r.hold() {
                Some(Hold::Node(n)) => node("release.node", n)?,
                Some(_) => {}
                None => {
                    return Err(SceneError::invalid(
                        &key("release"),
                        "(what it lets go)",
                        "exactly one of node = [i, j] or ball = true",
                    ))
                }
            },
            Action::Pin(n) => node("pin", n)?,
            Action::Unpin(n) => node("unpin", n)?,
        }
    }
    Ok(())
}

/// Checks a grabbed point's barycentric weights: finite, ≥ 0, summing to 1 (within 1e-9).
pub fn check_weights(key: &str, w: [f64; 3]) -> Result<(), SceneError> {
    let sum: f64 = w.iter().sum();
    if w.iter().all(|v| v.is_finite() && *v >= 0.0) && (sum - 1.0).abs() <= 1e-9 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            key,
            format!("[{}, {}, {}]", num(w[0]), num(w[1]), num(w[2])),
            "three finite weights >= 0 that sum to 1",
        ))
    }
}

/// Whether the segments p0–p1 and q0–q1 of the plane cross properly: each one's ends lie
/// strictly on either side of the other's line. Segments that only touch (at an end, or lying
/// along each other) do not cross, so a stroke along a row of the net, or through a node,
/// cuts no spring it merely touches.
#[must_use]
pub fn segments_cross(p0: [f64; 2], p1: [f64; 2], q0: [f64; 2], q1: [f64; 2]) -> bool {
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let (d1, d2) = (orient(q0, q1, p0), orient(q0, q1, p1));
    let (d3, d4) = (orient(p0, p1, q0), orient(p0, p1, q1));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_segments() {
        assert!(segments_cross(
            [0.0, -1.0],
            [0.0, 1.0],
            [-1.0, 0.0],
            [1.0, 0.0]
        ));
        assert!(!segments_cross(
            [0.0, 0.5],
            [0.0, 1.0],
            [-1.0, 0.0],
            [1.0, 0.0]
        ));
        assert!(
            !segments_cross([0.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [1.0, 0.0]),
            "touching"
        );
        assert!(
            !segments_cross([-1.0, 0.0], [1.0, 0.0], [-2.0, 0.0], [2.0, 0.0]),
            "along"
        );
        assert!(!segments_cross(
            [2.0, -1.0],
            [2.0, 1.0],
            [-1.0, 0.0],
            [1.0, 0.0]
        ));
        // Either way round.
        assert!(segments_cross(
            [0.0, 1.0],
            [0.0, -1.0],
            [1.0, 0.0],
            [-1.0, 0.0]
        ));
    }

    #[test]
    fn an_event_has_one_action_and_its_fields_are_checked() {
        let ok = Event {
            at: 0.5,
            pin: Some([1, 2]),
            ..Event::default()
        };
        assert!(validate(std::slice::from_ref(&ok), [20, 20], 3.0).is_ok());
        let two = Event {
            unpin: Some([1, 2]),
            ..ok.clone()
        };
        let e = validate(&[ok.clone(), two], [20, 20], 3.0)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("events.1"), "{e}");
        let late = Event {
            at: 4.0,
            ..ok.clone()
        };
        let e = validate(&[late], [20, 20], 3.0).unwrap_err().to_string();
        assert!(e.starts_with("events.0.at"), "{e}");
        let off = Event {
            pin: Some([20, 0]),
            ..ok.clone()
        };
        let e = validate(&[off], [20, 20], 3.0).unwrap_err().to_string();
        assert!(e.starts_with("events.0.pin = [20, 0]"), "{e}");
        let nan = Event {
            pin: None,
            grab: Some(GrabAt::of(Hold::Node([0, 0]), [f64::NAN, 0.0, 0.0])),
            ..ok.clone()
        };
        let e = validate(&[nan], [20, 20], 3.0).unwrap_err().to_string();
        assert!(e.starts_with("events.0.grab.to"), "{e}");
        // A point of a triangle: its corners on the net, its weights a partition of one.
        let point = |nodes, weights| Event {
            pin: None,
            grab: Some(GrabAt::of(Hold::Point { nodes, weights }, [0.0; 3])),
            ..ok.clone()
        };
        let tri = [[0, 0], [1, 0], [1, 1]];
        assert!(validate(&[point(tri, [0.2, 0.3, 0.5])], [20, 20], 3.0).is_ok());
        for (w, why) in [
            ([0.2, 0.3, 0.6], "sum 1.1"),
            ([-0.1, 0.6, 0.5], "negative"),
            ([f64::NAN, 0.5, 0.5], "NaN"),
        ] {
            let e = validate(&[point(tri, w)], [20, 20], 3.0)
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("events.0.grab.weights"), "{why}: {e}");
        }
        let e = validate(
            &[point([[0, 0], [1, 0], [1, 20]], [0.2, 0.3, 0.5])],
            [20, 20],
            3.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("events.0.grab.nodes.2 = [1, 20]"), "{e}");
        // Exactly one thing held.
        let both = Event {
            pin: None,
            grab: Some(GrabAt {
                ball: true,
                ..GrabAt::of(Hold::Node([0, 0]), [0.0; 3])
            }),
            ..ok.clone()
        };
        let e = validate(&[both], [20, 20], 3.0).unwrap_err().to_string();
        assert!(e.starts_with("events.0.grab"), "{e}");
        let half = Event {
            pin: None,
            grab: Some(GrabAt {
                nodes: Some(tri),
                to: [0.0; 3],
                ..GrabAt::default()
            }),
            ..ok.clone()
        };
        assert!(
            validate(&[half], [20, 20], 3.0).is_err(),
            "nodes without weights"
        );
        let nothing = Event {
            pin: None,
            release: Some(Release::default()),
            ..ok
        };
        let e = validate(&[nothing], [20, 20], 3.0).unwrap_err().to_string();
        assert!(e.starts_with("events.0.release"), "{e}");
    }

    /// Against an independent test: p0 + s (p1 − p0) = q0 + t (q1 − q0) solved by Cramer's
    /// rule, a proper crossing where 0 < s < 1 and 0 < t < 1; 2 000 segment pairs with every
    /// coordinate different (none near a touch, a parallel or an end, where the reference
    /// itself rounds), each in all four orders of its ends and with the segments swapped.
    #[test]
    fn crossing_agrees_with_the_parametric_solution() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
        };
        let (mut crossing, mut tested) = (0, 0);
        while tested < 2000 {
            let [p0, p1, q0, q1]: [[f64; 2]; 4] = std::array::from_fn(|_| [next(), next()]);
            let (r, e) = (
                [p1[0] - p0[0], p1[1] - p0[1]],
                [q1[0] - q0[0], q1[1] - q0[1]],
            );
            let den = r[0] * e[1] - r[1] * e[0];
            let w = [q0[0] - p0[0], q0[1] - p0[1]];
            let s = (w[0] * e[1] - w[1] * e[0]) / den;
            let t = (w[0] * r[1] - w[1] * r[0]) / den;
            let near = |v: f64| v.abs() < 1e-6 || (v - 1.0).abs() < 1e-6;
            if den.abs() < 1e-6 || near(s) || near(t) {
                continue;
            }
            tested += 1;
            let want = s > 0.0 && s < 1.0 && t > 0.0 && t < 1.0;
            crossing += want as u32;
            for (a, b, c, d) in [
                (p0, p1, q0, q1),
                (p1, p0, q0, q1),
                (p0, p1, q1, q0),
                (p1, p0, q1, q0),
            ] {
                assert_eq!(
                    segments_cross(a, b, c, d),
                    want,
                    "{a:?} {b:?} / {c:?} {d:?}"
                );
                assert_eq!(
                    segments_cross(c, d, a, b),
                    want,
                    "{c:?} {d:?} / {a:?} {b:?}"
                );
            }
        }
        assert!(
            crossing > 200 && crossing < 1800,
            "{crossing} of 2000 cross"
        );
    }

    /// An end lying exactly on the other segment (a T) is a touch, not a crossing, whichever
    /// end it is and on whichever side the segment's other end lies.
    #[test]
    fn an_end_on_the_other_segment_is_no_crossing() {
        let (a, b) = ([0.0, 0.0], [4.0, 0.0]);
        for side in [3.0, -3.0] {
            let (on, off) = ([2.0, 0.0], [1.0, side]);
            assert!(!segments_cross(on, off, a, b), "p0 on q, {side}");
            assert!(!segments_cross(off, on, a, b), "p1 on q, {side}");
            assert!(!segments_cross(a, b, on, off), "q0 on p, {side}");
            assert!(!segments_cross(a, b, off, on), "q1 on p, {side}");
            // Moved off the line by a little, across it: a crossing.
            let past = [2.0, -side * 1e-9];
            assert!(segments_cross(past, off, a, b), "{side}");
            assert!(segments_cross(a, b, off, past), "{side}");
        }
    }
}
