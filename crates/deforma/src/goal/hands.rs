//! Hands on the net: pin and unpin, grab and release, cut along a stroke, and the scene's
//! `[[events]]` that do the same at given times (see [`crate::events`]). Every edit keeps the
//! divergence watch right (it re-measures its reference, [`GoalSim::rebase`]).

use super::GoalSim;
use crate::error::SceneError;
use crate::events::{segments_cross, Action, Event, Hold};
use crate::forces::{Extra, Grab};

impl GoalSim {
    /// The particle of node (i, j), or an error naming what is allowed.
    fn node(&self, what: &str, [i, j]: [usize; 2]) -> Result<usize, SceneError> {
        let (nx, ny) = (self.net.nx, self.net.ny);
        if i < nx && j < ny {
            Ok(j * nx + i)
        } else {
            Err(SceneError::invalid(
                what,
                format!("[{i}, {j}]"),
                &format!("a node of the net: i < {nx} and j < {ny}"),
            ))
        }
    }

    /// The particles (with their weights) of what a hand holds: a node, a point of a triangle
    /// (its three corners), or the ball. `what` names the event's field in messages.
    pub fn held(&self, what: &str, hold: Hold) -> Result<Vec<(usize, f64)>, SceneError> {
        match hold {
            Hold::Node(n) => Ok(vec![(self.node(&format!("{what}.node"), n)?, 1.0)]),
            Hold::Point { nodes, weights } => {
                crate::events::check_weights(&format!("{what}.weights"), weights)?;
                let mut out = Vec::with_capacity(3);
                for (c, (&n, &w)) in nodes.iter().zip(&weights).enumerate() {
                    out.push((self.node(&format!("{what}.nodes.{c}"), n)?, w));
                }
                Ok(out)
            }
            Hold::Ball => Ok(vec![(self.ball_index(), 1.0)]),
        }
    }

    /// Pins node (i, j) where it is (its velocity set to 0). Returns whether it was free.
    pub fn pin(&mut self, node: [usize; 2]) -> Result<bool, SceneError> {
        let p = self.node("pin", node)?;
        let was_free = !self.net.pinned[p];
        self.net.pinned[p] = true;
        self.inv_mass[p] = 0.0;
        for a in 0..3 {
            self.state.v[a][p] = 0.0;
        }
        self.rebase();
        Ok(was_free)
    }

    /// Frees node (i, j). Returns whether it was pinned.
    pub fn unpin(&mut self, node: [usize; 2]) -> Result<bool, SceneError> {
        let p = self.node("unpin", node)?;
        let was_pinned = self.net.pinned[p];
        self.net.pinned[p] = false;
        self.inv_mass[p] = 1.0 / self.net.node_mass;
        self.rebase();
        Ok(was_pinned)
    }

    /// Grabs particles (indices of [`GoalSim::state`] with weights summing to 1: one net
    /// particle, a triangle's corners barycentrically, or the ball, index
    /// [`GoalSim::ball_index`]) and pulls them towards `target` with a [`Grab`] sized to their
    /// mass. A particle already grabbed is let go of first.
    pub fn grab(
        &mut self,
        particles: Vec<(usize, f64)>,
        target: [f64; 3],
    ) -> Result<(), SceneError> {
        let n = self.net.len() + 1;
        let sum: f64 = particles.iter().map(|p| p.1).sum();
        if particles.is_empty()
            || particles
                .iter()
                .any(|&(p, w)| p >= n || !(w.is_finite() && w >= 0.0))
            || (sum - 1.0).abs() > 1e-9
        {
            return Err(SceneError::invalid(
                "grab",
                format!("{particles:?}"),
                &format!(
                    "particles (< {n}: the net's, then the ball) with finite weights >= 0 \
                     summing to 1"
                ),
            ));
        }
        crate::check::finite_vec("grab target", &target)?;
        for &(p, _) in &particles {
            self.drop_grab(p);
        }
        let ball = self.ball_index();
        let mass = particles
            .iter()
            .map(|&(p, w)| {
                w * if p == ball {
                    self.ball.mass
                } else {
                    self.net.node_mass
                }
            })
            .sum();
        self.add_term(Extra::Grab(Grab::new(particles, target, mass)));
        Ok(())
    }

    /// Moves the target of the grab that holds particle `p` (a drag). Returns whether one
    /// does.
    pub fn move_grab(&mut self, p: usize, target: [f64; 3]) -> Result<bool, SceneError> {
        crate::check::finite_vec("grab target", &target)?;
        let found = self.forces.extra.iter_mut().find_map(|t| match t {
            Extra::Grab(g) if g.particles.iter().any(|&(q, _)| q == p) => Some(g),
            _ => None,
        });
        let Some(g) = found else { return Ok(false) };
        g.target = target;
        // The hand did work on the net: the energy it may hold is measured afresh.
        self.rebase();
        Ok(true)
    }

    /// Lets go of the grab that holds particle `p`. Returns whether one did.
    pub fn release(&mut self, p: usize) -> bool {
        let had = self.drop_grab(p);
        if had {
            self.rebase();
        }
        had
    }

    fn drop_grab(&mut self, p: usize) -> bool {
        let before = self.forces.extra.len();
        self.forces
            .extra
            .retain(|t| !matches!(t, Extra::Grab(g) if g.particles.iter().any(|&(q, _)| q == p)));
        before != self.forces.extra.len()
    }

    /// Cuts every live spring whose present segment crosses the segment `from`–`to`, both
    /// seen along the net's rest normal (z), as a tear removes it but counted apart
    /// ([`GoalSim::cuts`]). Returns how many it cut.
    pub fn cut_along(&mut self, from: [f64; 3], to: [f64; 3]) -> Result<usize, SceneError> {
        crate::check::finite_vec("cut from", &from)?;
        crate::check::finite_vec("cut to", &to)?;
        let x = &self.state.x;
        let (q0, q1) = ([from[0], from[1]], [to[0], to[1]]);
        let mut marks = Vec::new();
        for (f, fam) in self.net.families.iter().enumerate() {
            for j in 0..self.net.ny {
                for i in 0..self.net.nx {
                    if !fam.is_alive(i, j) {
                        continue;
                    }
                    let a = j * self.net.nx + i;
                    let b = (j as isize + fam.dj) as usize * self.net.nx
                        + (i as isize + fam.di) as usize;
                    if segments_cross([x[0][a], x[1][a]], [x[0][b], x[1][b]], q0, q1) {
                        marks.push((f, a));
                    }
                }
            }
        }
        let k = self.net.cut_marked(&marks);
        self.cuts += k;
        if k > 0 {
            self.update_degrees();
            self.rebase();
        }
        Ok(k)
    }

    /// Applies one event's action now.
    pub fn apply(&mut self, event: &Event) -> Result<(), SceneError> {
        let Some(action) = event.action() else {
            return Err(SceneError::invalid(
                "event",
                "(its actions)",
                "an event has exactly one action",
            ));
        };
        match action {
            Action::Cut(c) => {
                self.cut_along(c.from, c.to)?;
            }
            Action::Grab(g) => {
                let Some(hold) = g.hold() else {
                    return Err(SceneError::invalid(
                        "grab",
                        "(what it holds)",
                        "exactly one of node, nodes with weights, or ball = true",
                    ));
                };
                let particles = self.held("grab", hold)?;
                self.grab(particles, g.to)?;
            }
            Action::Release(r) => {
                let Some(hold) = r.hold() else {
                    return Err(SceneError::invalid(
                        "release",
                        "(what it lets go)",
                        "exactly one of node or ball = true",
                    ));
                };
                let p = self.held("release", hold)?[0].0;
                self.release(p);
            }
            Action::Pin(node) => {
                self.pin(node)?;
            }
            Action::Unpin(node) => {
                self.unpin(node)?;
            }
        }
        Ok(())
    }

    /// Applies the scene's events due at the start of the present step: those whose `at` is
    /// at or before its start time (each once, in time order).
    pub(super) fn apply_due_events(&mut self) -> Result<(), SceneError> {
        while let Some(e) = self.events.get(self.next_event) {
            // The first step that starts at or after `at` (with a margin for rounding of k dt).
            let due_step = (e.at / self.dt - 1e-9).ceil().max(0.0) as u64;
            if due_step > self.steps {
                break;
            }
            let e = e.clone();
            self.next_event += 1;
            self.apply(&e)?;
        }
        Ok(())
    }
}
