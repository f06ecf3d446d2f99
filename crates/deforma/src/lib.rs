//! # deforma
//!
//! Mass–spring nets and ocean waves, fast: the simulation library behind the `deforma` command
//! line and viewer. It never draws, prints or reads files.
//!
//! - Part 1, the goal net: [`net::Net`] (a grid of particles, seven spring layouts, tearing),
//!   [`contact::Contact`] (the ball's contact springs) and [`goal::GoalSim`], which steps both.
//! - Part 2, the waves: [`waves::Wave`] (directional, radial and Gerstner waves, docs/SPEC.md's
//!   formulas), [`waves::HeightMap`] (a grid displaced in place each step, with analytic
//!   normals), [`waves::preset`] (the report's calm and rough seas, seeded),
//!   [`waves::FloatingBall`] (the beach ball, kinematic or buoyant) and [`sea::SeaSim`], which
//!   steps them; [`waves::find_rest_point`] is the height query under a Gerstner sea.
//! - Scenes: [`scene::Scene`] reads, overrides and validates the TOML that describes a run.
//!
//! ```
//! use deforma::scene::Scene;
//! use deforma::goal::GoalSim;
//!
//! let scene = Scene::builtin("goal").unwrap();
//! let mut sim = GoalSim::new(&scene).unwrap();
//! let summary = sim.run(500).unwrap();
//! assert_eq!(summary.net.particles, 400);
//! ```
#![warn(missing_docs)]

pub mod body;
mod check;
pub mod collide;
pub mod contact;
pub mod error;
pub mod events;
pub mod forces;
pub mod goal;
pub mod implicit;
pub mod integrate;
pub mod net;
pub mod par;
pub mod progress;
pub mod scene;
pub mod sea;
pub mod sim;
pub mod study;
pub mod term;
pub mod view;
pub mod waves;
pub mod wind;

pub use error::{SceneError, SimError};
pub use goal::GoalSim;
pub use scene::Scene;
pub use sea::SeaSim;
pub use sim::{Frame, Simulation};

/// Per-particle 3-vectors (positions, velocities, forces) in one buffer, axis-major: all x,
/// then all y, then all z (`x₀ … xₙ₋₁, y₀ … yₙ₋₁, z₀ … zₙ₋₁`). `v[axis]` is that axis's slice
/// and `v[axis][i]` particle i's component, as with three arrays; one buffer lets a front end
/// show the whole set without a copy (an (n, 3) view with strides (1, n) elements).
///
/// The buffer is allocated once, by [`Vec3s::zeros`] or [`Vec3s::from_axes`], and never
/// reallocated: its length is fixed for its life.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Vec3s<R = f64> {
    /// `3 * n` values, axis-major.
    data: Vec<R>,
    /// Entries per axis.
    n: usize,
}

impl Vec3s {
    /// `n` zero vectors.
    #[must_use]
    pub fn zeros(n: usize) -> Vec3s {
        Vec3s {
            data: vec![0.0; 3 * n],
            n,
        }
    }

    /// The vectors whose x, y and z components are the three arrays (of one length).
    ///
    /// # Panics
    /// If the three arrays differ in length.
    #[must_use]
    pub fn from_axes(axes: [Vec<f64>; 3]) -> Vec3s {
        let n = axes[0].len();
        assert!(
            axes[1].len() == n && axes[2].len() == n,
            "Vec3s::from_axes: axes of lengths {}, {}, {}",
            n,
            axes[1].len(),
            axes[2].len()
        );
        let mut data = Vec::with_capacity(3 * n);
        for a in axes {
            data.extend_from_slice(&a);
        }
        Vec3s { data, n }
    }
}

impl<R: Copy + Default> Vec3s<R> {
    /// `n` zero vectors of any element type (`Vec3s::<f32>::zeroed(n)`; [`Vec3s::zeros`] is
    /// the f64 one).
    #[must_use]
    pub fn zeroed(n: usize) -> Vec3s<R> {
        Vec3s {
            data: vec![R::default(); 3 * n],
            n,
        }
    }

    /// Entries per axis (the number of vectors).
    #[must_use]
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no vectors.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The three axes' slices, borrowed together.
    #[must_use]
    pub fn split(&self) -> [&[R]; 3] {
        let (x, rest) = self.data.split_at(self.n);
        let (y, z) = rest.split_at(self.n);
        [x, y, z]
    }

    /// The three axes' slices, mutably and together (`let [x, y, z] = v.split_mut();`).
    pub fn split_mut(&mut self) -> [&mut [R]; 3] {
        let (x, rest) = self.data.split_at_mut(self.n);
        let (y, z) = rest.split_at_mut(self.n);
        [x, y, z]
    }

    /// The three axes in order, as slices.
    pub fn iter(&self) -> std::array::IntoIter<&[R], 3> {
        self.split().into_iter()
    }

    /// The three axes in order, as mutable slices.
    pub fn iter_mut(&mut self) -> std::array::IntoIter<&mut [R], 3> {
        self.split_mut().into_iter()
    }

    /// The whole buffer, axis-major (`3 * len()` values).
    #[must_use]
    pub fn as_slice(&self) -> &[R] {
        &self.data
    }

    /// The whole buffer, axis-major, mutably.
    pub fn as_mut_slice(&mut self) -> &mut [R] {
        &mut self.data
    }

    /// Vector `i`, `[x, y, z]`.
    #[must_use]
    pub fn get(&self, i: usize) -> [R; 3] {
        [self[0][i], self[1][i], self[2][i]]
    }
}

impl<R> std::ops::Index<usize> for Vec3s<R> {
    type Output = [R];

    /// Axis `axis` (0, 1 or 2) as a slice of [`Vec3s::len`] entries.
    #[inline]
    fn index(&self, axis: usize) -> &[R] {
        assert!(axis < 3, "Vec3s axis {axis} (allowed: 0, 1, 2)");
        &self.data[axis * self.n..(axis + 1) * self.n]
    }
}

impl<R> std::ops::IndexMut<usize> for Vec3s<R> {
    #[inline]
    fn index_mut(&mut self, axis: usize) -> &mut [R] {
        assert!(axis < 3, "Vec3s axis {axis} (allowed: 0, 1, 2)");
        &mut self.data[axis * self.n..(axis + 1) * self.n]
    }
}

impl<'a, R: Copy + Default> IntoIterator for &'a Vec3s<R> {
    type Item = &'a [R];
    type IntoIter = std::array::IntoIter<&'a [R], 3>;

    /// The three axes in order (`for axis in &v`).
    fn into_iter(self) -> Self::IntoIter {
        self.split().into_iter()
    }
}

impl<'a, R: Copy + Default> IntoIterator for &'a mut Vec3s<R> {
    type Item = &'a mut [R];
    type IntoIter = std::array::IntoIter<&'a mut [R], 3>;

    /// The three axes in order, mutably.
    fn into_iter(self) -> Self::IntoIter {
        self.split_mut().into_iter()
    }
}
