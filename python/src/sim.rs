//! `deforma.Simulation`: the library's `Simulation` (goal or sea), stepped with the GIL
//! released, its state as zero-copy NumPy views, its summary as `deforma run --json` writes it.

use std::time::{Duration, Instant};

use deforma::goal::{GoalRecorder, GoalSim};
use deforma::Simulation as Sim;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::{PyAttributeError, PyValueError};
use pyo3::prelude::*;

use crate::errors::{scene_err, scene_msg, SimulationError};
use crate::scene::{kind_name, Scene};
use crate::views;

/// How long one stretch of steps runs without the GIL before the interpreter is asked
/// whether a signal (Ctrl-C) came.
const SLICE: Duration = Duration::from_millis(50);

/// A running simulation of a scene: a goal net and its ball, or a sea and its beach ball.
///
/// ``step(n)`` and ``run()`` advance it with the GIL released (other Python threads run
/// meanwhile; two simulations in two threads step in parallel). ``positions``,
/// ``velocities`` and ``heights`` are read-only NumPy views of the live state: no copy is
/// made, a view shows the state as it is now (it changes as the simulation steps) and stays
/// valid as long as the array lives (reading one while another thread steps the same
/// simulation sees a step in progress; copy it, ``np.array(view)``, to keep a state).
/// ``summary()`` is the dict ``deforma run NAME --json`` prints, field for field and bit for
/// bit. While one thread steps a simulation, other threads' calls on it raise
/// ``RuntimeError`` (already borrowed) rather than see it half-stepped.
///
/// Changes go through methods that keep the simulation's invariants: ``set_state`` (write
/// positions or velocities), ``pin``/``unpin``, ``grab``/``move_grab``/``release``, ``cut``
/// and ``cut_spring`` (the scene events of ``[[events]]``).
#[pyclass(module = "deforma", name = "Simulation")]
pub struct Simulation {
    sim: Sim,
    /// The goal run's figures (the summary's), one observation per step.
    rec: Option<GoalRecorder>,
    scene: deforma::Scene,
    /// The message of the error that stopped the run, if one did.
    failed: Option<String>,
    /// The springs' particle pairs, built once (the topology never changes; cuts and tears
    /// only clear `spring_alive`).
    springs: Option<Py<PyArray2<i64>>>,
}

impl Simulation {
    fn goal(&self, what: &str) -> PyResult<&GoalSim> {
        self.sim.goal().ok_or_else(|| no_net(what))
    }

    fn goal_mut(&mut self, what: &str) -> PyResult<&mut GoalSim> {
        match &mut self.sim {
            Sim::Goal(g) => Ok(g),
            Sim::Sea(_) => Err(no_net(what)),
        }
    }

    /// Steps `n` times with the GIL released, in stretches, checking for signals between.
    fn advance(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        self.advance_with(py, n, None).map(|_| ())
    }

    /// Steps `n` times as [`Simulation::advance`], calling `progress(info)` between slices (at
    /// most every `SLICE`, and once at the end) with the GIL held; `progress` returning `False`
    /// stops early. Returns whether every step was taken.
    fn advance_with(
        &mut self,
        py: Python<'_>,
        n: u64,
        progress: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<bool> {
        if let Some(msg) = &self.failed {
            return Err(SimulationError::new_err(format!(
                "this simulation stopped: {msg}; build a new Simulation"
            )));
        }
        let (start, end) = (self.sim.steps(), self.sim.steps() + n);
        let dt = self.sim.dt();
        let report = |this: &Self, py: Python<'_>, cb: &Bound<'_, PyAny>| -> PyResult<bool> {
            let d = pyo3::types::PyDict::new(py);
            let step = this.sim.steps();
            d.set_item("step", step)?;
            d.set_item("steps", end)?;
            d.set_item("done", step - start)?;
            d.set_item("total", n)?;
            d.set_item("time", this.sim.time())?;
            d.set_item("end_time", end as f64 * dt)?;
            d.set_item(
                "fraction",
                if n == 0 {
                    1.0
                } else {
                    (step - start) as f64 / n as f64
                },
            )?;
            // Only an explicit False stops (None, what most callbacks return, goes on).
            let r = cb.call1((d,))?;
            Ok(!matches!(r.extract::<bool>(), Ok(false)))
        };
        let mut left = n;
        while left > 0 {
            let r = py.detach(|| self.stretch(left));
            match r {
                Ok(done) => left -= done,
                Err(msg) => {
                    self.failed = Some(msg.clone());
                    return Err(SimulationError::new_err(msg));
                }
            }
            py.check_signals()?;
            if let Some(cb) = progress {
                if !report(self, py, cb)? {
                    return Ok(false);
                }
            }
        }
        if n == 0 {
            if let Some(cb) = progress {
                report(self, py, cb)?;
            }
        }
        Ok(true)
    }

    /// Steps `n` times (at most `SLICE` of wall time), recording each step; how many it took.
    fn stretch(&mut self, n: u64) -> Result<u64, String> {
        let t0 = Instant::now();
        let mut done = 0;
        while done < n {
            self.sim.step().map_err(|e| e.to_string())?;
            if let (Some(rec), Some(g)) = (&mut self.rec, self.sim.goal()) {
                rec.observe(g);
            }
            done += 1;
            if t0.elapsed() >= SLICE {
                break;
            }
        }
        Ok(done)
    }

    /// The node (i, j) of the net, or a `SceneError` naming the net's size.
    fn node(&self, what: &str, node: (usize, usize)) -> PyResult<usize> {
        let g = self.goal(what)?;
        let (nx, ny) = (g.net().nx, g.net().ny);
        let (i, j) = node;
        if i < nx && j < ny {
            Ok(j * nx + i)
        } else {
            Err(scene_msg(format!(
                "{what} = [{i}, {j}]: a node of the net: i < {nx} and j < {ny}"
            )))
        }
    }

    fn summary_json(&self) -> String {
        match (&self.sim, &self.rec) {
            (Sim::Goal(g), Some(rec)) => {
                serde_json::to_string(&rec.summary(g, &self.scene.name)).expect("serialises")
            }
            (Sim::Sea(s), _) => {
                serde_json::to_string(&s.summary(&self.scene.name)).expect("serialises")
            }
            (Sim::Goal(_), None) => unreachable!("a goal simulation records"),
        }
    }
}

fn no_net(what: &str) -> PyErr {
    PyAttributeError::new_err(format!(
        "{what}: a sea scene has no net (its surface is Simulation.heights)"
    ))
}

/// Checks an (n, 3) array of finite values; `what` names it in the message.
fn check_rows(a: &PyReadonlyArray2<'_, f64>, n: usize, what: &str) -> PyResult<Array2<f64>> {
    let v = a.as_array();
    if v.dim() != (n, 3) {
        return Err(scene_msg(format!(
            "{what}: an array of shape {:?}; allowed: shape ({n}, 3), one row per particle of the net",
            v.dim()
        )));
    }
    if let Some(((i, a), x)) = v.indexed_iter().find(|(_, x)| !x.is_finite()) {
        return Err(scene_msg(format!(
            "{what}[{i}, {a}] = {x}: values must be finite"
        )));
    }
    Ok(v.to_owned())
}

#[pymethods]
impl Simulation {
    /// A simulation of ``scene`` at its start (time 0, step 0).
    #[new]
    fn new(scene: PyRef<'_, Scene>) -> PyResult<Simulation> {
        let scene = scene.scene.clone();
        let mut sim = Sim::new(&scene).map_err(scene_err)?;
        let rec = match &mut sim {
            Sim::Goal(g) => {
                // As `deforma run` does: the divergence watch's horizon is the whole run.
                g.set_horizon(scene.steps() as f64 * g.dt());
                Some(GoalRecorder::new(g))
            }
            Sim::Sea(_) => None,
        };
        Ok(Simulation {
            sim,
            rec,
            scene,
            failed: None,
            springs: None,
        })
    }

    /// Advances ``n`` steps of ``dt`` with the GIL released. A run that goes non-finite or
    /// diverges raises ``SimulationError`` naming the step (the CLI's message); the
    /// simulation then refuses further steps. Ctrl-C interrupts it between steps.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: i64) -> PyResult<()> {
        let Ok(n) = u64::try_from(n) else {
            return Err(PyValueError::new_err(format!(
                "step(n = {n}): n is a number of steps >= 0"
            )));
        };
        self.advance(py, n)
    }

    /// Steps to the end of the scene's run (``scene.steps`` steps in all) and returns
    /// ``summary()``. ``progress``, if given, is called with a dict (``step``, ``steps``,
    /// ``done``, ``total``, ``time``, ``end_time``, ``fraction``) about every 50 ms and at the
    /// end, between stretches of steps taken without the GIL; returning ``False`` stops the run
    /// there (the summary is then the run so far). A tqdm bar:
    /// ``bar = tqdm(total=1.0); sim.run(lambda p: bar.update(p["fraction"] - bar.n))``.
    #[pyo3(signature = (progress = None))]
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let left = self.scene.steps().saturating_sub(self.sim.steps());
        self.advance_with(py, left, progress.as_ref())?;
        self.summary(py)
    }

    /// The run so far, as ``deforma run NAME --json`` prints it after as many steps: the
    /// same fields, the same numbers bit for bit.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.summary_json(),))
    }

    /// The summary as the JSON text ``deforma run NAME --json`` prints.
    fn summary_json_text(&self) -> String {
        self.summary_json()
    }

    /// The scene this simulates.
    #[getter]
    fn scene(&self) -> Scene {
        Scene {
            scene: self.scene.clone(),
        }
    }

    /// ``"goal"`` or ``"sea"``.
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.sim.kind())
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.sim.steps()
    }

    /// The time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt()
    }

    /// Positions of the net's particles: a read-only (nx·ny, 3) float64 view of the live
    /// state (no copy; row ``j * nx + i`` is node (i, j)). Goal scenes only.
    #[getter]
    fn positions(slf: Bound<'_, Self>) -> PyResult<Bound<'_, PyArray2<f64>>> {
        let me = slf.borrow();
        let g = me.goal("positions")?;
        let (x, n) = (&g.state().x, g.net().len());
        // SAFETY: the state's buffer belongs to this Simulation object (the view's base) and
        // is never reallocated (Vec3s is allocated once; stepping writes in place).
        Ok(unsafe { views::rows3(x, n, slf.clone().into_any()) })
    }

    /// Velocities of the net's particles: a read-only (nx·ny, 3) view, as ``positions``.
    #[getter]
    fn velocities(slf: Bound<'_, Self>) -> PyResult<Bound<'_, PyArray2<f64>>> {
        let me = slf.borrow();
        let g = me.goal("velocities")?;
        let (v, n) = (&g.state().v, g.net().len());
        // SAFETY: as for `positions`.
        Ok(unsafe { views::rows3(v, n, slf.clone().into_any()) })
    }

    /// Rest positions of the net's particles: a read-only (nx·ny, 3) view.
    #[getter]
    fn rest_positions(slf: Bound<'_, Self>) -> PyResult<Bound<'_, PyArray2<f64>>> {
        let me = slf.borrow();
        let g = me.goal("rest_positions")?;
        let (r, n) = (g.rest(), g.net().len());
        // SAFETY: the rest positions belong to this object and are never reallocated.
        Ok(unsafe { views::rows3(r, n, slf.clone().into_any()) })
    }

    /// The sea's height map: a read-only (nz, nx) float64 view of the surface heights (y) of
    /// the live state, row k along z, column i along x. Sea scenes only.
    #[getter]
    fn heights(slf: Bound<'_, Self>) -> PyResult<Bound<'_, PyArray2<f64>>> {
        let me = slf.borrow();
        let s = me.sim.sea().ok_or_else(|| {
            PyAttributeError::new_err(
                "heights: a goal scene has no sea (its net is Simulation.positions)",
            )
        })?;
        let map = &s.map;
        // SAFETY: the map's arrays belong to this object; `HeightMap::update` writes in place.
        Ok(unsafe { views::grid(&map.pos[1], map.nz, map.nx, slf.clone().into_any()) })
    }

    /// The ball's centre, a (3,) array (a copy); ``None`` for a sea without a beach ball.
    #[getter]
    fn ball_position<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.sim.frame().ball.map(|b| views::small(py, &b.centre))
    }

    /// The ball's velocity, a (3,) array (a copy); ``None`` for a sea without a beach ball.
    #[getter]
    fn ball_velocity<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.sim.frame().ball.map(|b| views::small(py, &b.velocity))
    }

    /// The net's springs: a read-only (springs, 2) int64 array of particle index pairs, every
    /// spring of the layout (torn and cut ones too: ``spring_alive`` tells which are whole),
    /// family by family, then row by row.
    #[getter]
    fn springs<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        if let Some(s) = &self.springs {
            return Ok(s.bind(py).clone());
        }
        let net = self.goal("springs")?.net();
        let mut pairs = Vec::new();
        for_each_slot(net, |a, b, _| {
            pairs.push(a as i64);
            pairs.push(b as i64);
        });
        let m = pairs.len() / 2;
        let arr = Array2::from_shape_vec((m, 2), pairs).expect("pairs");
        let arr = views::read_only(PyArray2::from_owned_array(py, arr));
        self.springs = Some(arr.clone().unbind());
        Ok(arr)
    }

    /// Which of ``springs`` are whole: a (springs,) bool array, a snapshot of now.
    #[getter]
    fn spring_alive<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let net = self.goal("spring_alive")?.net();
        let mut alive = Vec::new();
        for_each_slot(net, |_, _, whole| alive.push(whole));
        Ok(views::bools(py, alive))
    }

    /// Which particles of the net are pinned: a (nx·ny,) bool array, a snapshot of now.
    #[getter]
    fn pinned<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let g = self.goal("pinned")?;
        Ok(views::bools(py, g.net().pinned.clone()))
    }

    /// The net's nodes ``(nx, ny)``; particle ``j * nx + i`` is node (i, j).
    #[getter]
    fn nodes(&self) -> PyResult<(usize, usize)> {
        let net = self.goal("nodes")?.net();
        Ok((net.nx, net.ny))
    }

    /// The mass of one particle of the net (``net.node_mass``).
    #[getter]
    fn node_mass(&self) -> PyResult<f64> {
        Ok(self.goal("node_mass")?.net().node_mass)
    }

    /// Writes the net's positions and/or velocities (each an (nx·ny, 3) array of finite
    /// values; the ball is left as it is). The simulation's invariants hold: a pinned
    /// particle's velocity must stay 0 (``unpin`` it first), and the divergence watch
    /// re-measures its reference from the new state, as the viewer's edits do. A bad array
    /// raises ``SceneError`` and changes nothing.
    #[pyo3(signature = (*, positions = None, velocities = None))]
    fn set_state(
        &mut self,
        positions: Option<PyReadonlyArray2<'_, f64>>,
        velocities: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<()> {
        let g = self.goal("set_state")?;
        let n = g.net().len();
        let x = positions
            .as_ref()
            .map(|p| check_rows(p, n, "positions"))
            .transpose()?;
        let v = velocities
            .as_ref()
            .map(|p| check_rows(p, n, "velocities"))
            .transpose()?;
        if let Some(v) = &v {
            let pinned = &g.net().pinned;
            if let Some(p) = (0..n).find(|&p| pinned[p] && v.row(p).iter().any(|&c| c != 0.0)) {
                let nx = g.net().nx;
                return Err(scene_msg(format!(
                    "velocities[{p}] = {:?}: particle {p} (node [{}, {}]) is pinned, its velocity \
                     stays 0; unpin it first",
                    v.row(p).to_vec(),
                    p % nx,
                    p / nx
                )));
            }
        }
        self.goal_mut("set_state")?.edit_state(|s| {
            for a in 0..3 {
                if let Some(x) = &x {
                    for p in 0..n {
                        s.x[a][p] = x[[p, a]];
                    }
                }
                if let Some(v) = &v {
                    for p in 0..n {
                        s.v[a][p] = v[[p, a]];
                    }
                }
            }
        });
        Ok(())
    }

    /// Puts the ball's centre at ``position`` moving with ``velocity`` (shoot again).
    fn set_ball(&mut self, position: [f64; 3], velocity: [f64; 3]) -> PyResult<()> {
        self.goal_mut("set_ball")?
            .set_ball_state(position, velocity)
            .map_err(scene_err)
    }

    /// Pins node (i, j) where it is (its velocity set to 0). Returns whether it was free.
    fn pin(&mut self, i: usize, j: usize) -> PyResult<bool> {
        self.goal_mut("pin")?.pin([i, j]).map_err(scene_err)
    }

    /// Frees node (i, j). Returns whether it was pinned.
    fn unpin(&mut self, i: usize, j: usize) -> PyResult<bool> {
        self.goal_mut("unpin")?.unpin([i, j]).map_err(scene_err)
    }

    /// Grabs node (i, j) and pulls it towards ``target`` (x, y, z) with a hand sized to its
    /// mass, as a scene's ``grab`` event does. A node already grabbed is let go of first.
    fn grab(&mut self, i: usize, j: usize, target: [f64; 3]) -> PyResult<()> {
        let p = self.node("grab", (i, j))?;
        self.goal_mut("grab")?
            .grab(vec![(p, 1.0)], target)
            .map_err(scene_err)
    }

    /// Moves the hand that holds node (i, j) to ``target`` (a drag). Returns whether one
    /// holds it.
    fn move_grab(&mut self, i: usize, j: usize, target: [f64; 3]) -> PyResult<bool> {
        let p = self.node("move_grab", (i, j))?;
        self.goal_mut("move_grab")?
            .move_grab(p, target)
            .map_err(scene_err)
    }

    /// Lets go of node (i, j). Returns whether a hand held it.
    fn release(&mut self, i: usize, j: usize) -> PyResult<bool> {
        let p = self.node("release", (i, j))?;
        Ok(self.goal_mut("release")?.release(p))
    }

    /// Cuts every whole spring whose present segment crosses the stroke ``start``–``end``
    /// (points (x, y, z), seen along the net's normal z), as a scene's ``cut`` event does.
    /// Returns how many it cut (they count as ``springs_cut`` in the summary).
    fn cut(&mut self, start: [f64; 3], end: [f64; 3]) -> PyResult<usize> {
        self.goal_mut("cut")?
            .cut_along(start, end)
            .map_err(scene_err)
    }

    /// Cuts one spring: family ``family`` (0.. in ``springs`` order) from node (i, j).
    /// Returns whether it was whole.
    fn cut_spring(&mut self, family: usize, i: usize, j: usize) -> PyResult<bool> {
        self.goal_mut("cut_spring")?
            .cut(family, i, j)
            .map_err(scene_err)
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation({:?}, kind={:?}, steps={}, time={})",
            self.scene.name,
            self.kind(),
            self.sim.steps(),
            self.sim.time()
        )
    }
}

/// Calls `f(a, b, whole)` for every spring slot of the layout (family by family, row by
/// row): each spring that exists at the start, torn or not.
fn for_each_slot(net: &deforma::net::Net, mut f: impl FnMut(usize, usize, bool)) {
    for fam in &net.families {
        for j in 0..net.ny {
            for i in 0..net.nx {
                let (ti, tj) = (i as isize + fam.di, j as isize + fam.dj);
                if ti < 0 || tj < 0 || ti as usize >= net.nx || tj as usize >= net.ny {
                    continue;
                }
                f(
                    j * net.nx + i,
                    tj as usize * net.nx + ti as usize,
                    fam.is_alive(i, j),
                );
            }
        }
    }
}
