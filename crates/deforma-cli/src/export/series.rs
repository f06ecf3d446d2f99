//! `series.csv`: one row per output frame, with the columns of the scene kind. A goal run's:
//! time, the ball's position and velocity, contact springs, springs broken, the net's kinetic
//! energy, its deflection now and at most so far, CG iterations and sub-steps of the last step.
//! A sea run's: time, the ball's position and velocity, the surface height under the ball and
//! the gap between the ball's waterline and the surface (all empty but the time without a ball).
//! Rows go to the file as the run makes them.

use std::io::Write as _;

use deforma::Simulation;

use crate::error::Failure;
use crate::output::{FrameInput, FrameOutput, OutputSet, Staged, Wrote};

/// Header of a goal run's series.csv.
pub const GOAL_HEADER: &str = "time,ball_x,ball_y,ball_z,ball_vx,ball_vy,ball_vz,contacts,broken,kinetic_energy,deflection,max_deflection,cg_iterations,substeps,springs_cut\n";

/// Header of a sea run's series.csv.
pub const SEA_HEADER: &str =
    "time,ball_x,ball_y,ball_z,ball_vx,ball_vy,ball_vz,surface_height,gap\n";

/// The file, written a row at a time as the run goes.
pub struct Series {
    file: Staged,
}

impl Series {
    /// `series.csv` of `out`, with the header for the kind of `sim`.
    pub fn new(sim: &Simulation, out: &OutputSet) -> Result<Series, Failure> {
        let header = match sim {
            Simulation::Goal(_) => GOAL_HEADER,
            Simulation::Sea(_) => SEA_HEADER,
        };
        let mut file = out.create("series.csv")?;
        file.write_all(header.as_bytes())?;
        Ok(Series { file })
    }
}

/// Decimals of `dt` written out (0.001: 3, 0.0025: 4, 1/60: 2 significant ones past its
/// leading zeros, 3): the digits a time on a step of `dt` needs.
fn step_decimals(dt: f64) -> usize {
    for k in 0..=12 {
        let scaled = dt * 10f64.powi(k);
        if (scaled - scaled.round()).abs() <= 1e-6 {
            return k as usize;
        }
    }
    (-dt.log10()).ceil().max(0.0) as usize + 2
}

/// A frame's time as the file writes it: a goal frame's from its step count (step × dt), a sea
/// frame's (taken between steps, at k / fps) as it is, each rounded to a thousandth of a step
/// and without trailing zeros ("0.567", not "0.5670000000000001"; "0.016667" for 1/60 s at
/// dt = 5 ms).
pub fn time_text(t: f64, dt: f64) -> String {
    let decimals = step_decimals(dt) + 3;
    let s = format!("{t:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

impl FrameOutput for Series {
    fn frame(&mut self, input: &FrameInput<'_>) -> Result<(), Failure> {
        let f = input.frame;
        let dt = input.sim.dt();
        let t = f.time;
        let time = if input.at_step {
            time_text(f.step as f64 * dt, dt)
        } else {
            time_text(t, dt)
        };
        let s = self.file.writer();
        let written = match input.sim {
            Simulation::Goal(g) => {
                let b = f.ball.expect("a goal frame has its ball");
                let (p, v) = (b.centre, b.velocity);
                let net = f.net.expect("a goal frame has its net");
                let max_deflection = input.record.expect("a goal run records").max_deflection;
                writeln!(
                    s,
                    "{time},{},{},{},{},{},{},{},{},{},{},{max_deflection},{},{},{}",
                    p[0],
                    p[1],
                    p[2],
                    v[0],
                    v[1],
                    v[2],
                    net.contacts,
                    net.broken,
                    g.net_kinetic_energy(),
                    g.deflection(),
                    g.cg_iterations(),
                    g.substeps_taken(),
                    g.cuts()
                )
            }
            Simulation::Sea(sea) => match sea.ball_at(t) {
                Some(b) => {
                    let (p, v) = (b.position, b.velocity);
                    let h = sea.surface_height_at(p[0], p[2], t);
                    let gap = sea.surface_gap(&b, t);
                    writeln!(
                        s,
                        "{time},{},{},{},{},{},{},{h},{gap}",
                        p[0], p[1], p[2], v[0], v[1], v[2]
                    )
                }
                None => writeln!(s, "{time},,,,,,,,"),
            },
        };
        written.map_err(|e| self.file.fail(e))
    }

    fn reads_surface(&self) -> bool {
        false
    }

    fn finish(self: Box<Self>, _: &mut OutputSet) -> Result<Option<Wrote>, Failure> {
        self.file.finish()?;
        Ok(Some(Wrote::WithSummary("series.csv".into())))
    }
}

#[cfg(test)]
mod tests {
    use super::{step_decimals, time_text};

    #[test]
    fn times_are_printed_to_what_dt_resolves() {
        assert_eq!(step_decimals(0.001), 3);
        assert_eq!(step_decimals(0.0025), 4);
        assert_eq!(step_decimals(1.0), 0);
        assert_eq!(step_decimals(1.0 / 60.0), 4);
        // 567 steps of 1 ms sum to 0.5670000000000001 in floating point.
        assert_eq!(time_text(567.0 * 0.001, 0.001), "0.567");
        assert_eq!(time_text(283.0 * 0.001, 0.001), "0.283");
        assert_eq!(time_text(0.0, 0.001), "0");
        assert_eq!(time_text(3.0, 0.001), "3");
        assert_eq!(time_text(1.0 / 60.0, 0.005), "0.016667");
        assert_eq!(time_text(0.5000004, 0.001), "0.5");
        assert_eq!(time_text(0.5004, 0.001), "0.5004");
    }
}
