//! What the two fused sweeps (`fused.rs` in bands of rows, `flat.rs` for a small net) share:
//! the spring families pointing upward, and the report of a step.

/// A family with its springs pointing upward (dj ≥ 0; dj = 0 ⇒ di > 0).
#[derive(Debug, Clone, Copy)]
pub(super) struct Up {
    pub(super) fam: usize,
    pub(super) di: isize,
    pub(super) dj: usize,
    pub(super) rest: f64,
    /// The alive bit sits at the upper end (the family was stored pointing downward).
    pub(super) bit_at_target: bool,
}

/// What a fused step found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FusedReport {
    /// Total contact force on the ball.
    pub ball_force: [f64; 3],
    /// Contact springs that existed.
    pub contacts: usize,
    /// Springs whose elastic tension exceeded the break force: (family index, source particle).
    pub over_limit: Vec<(usize, usize)>,
    /// Whether every new position and velocity is finite.
    pub finite: bool,
    /// Σ |v|² of the new velocities of the net's particles (for the divergence watch).
    pub v2: f64,
    /// Σ x of the new positions per axis.
    pub sx: [f64; 3],
}

impl FusedReport {
    /// The report of a sweep's row sums (Σ|v|², Σx, the contact force on the ball), summed in
    /// row order; no contacts, no springs over the limit, finite.
    pub(super) fn from_rows(rows: &[[f64; 7]]) -> FusedReport {
        let mut rep = FusedReport {
            finite: true,
            ..FusedReport::default()
        };
        for s in rows {
            rep.v2 += s[0];
            for a in 0..3 {
                rep.sx[a] += s[1 + a];
                rep.ball_force[a] += s[4 + a];
            }
        }
        rep
    }
}
