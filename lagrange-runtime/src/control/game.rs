//! Differential games: systems ẋ = f(x, u₁, …, u_N) whose inputs are shared out among players, each playing a
//! feedback strategy uᵢ = kᵢ(t, x).
//!
//! # Declaring a game
//!
//! `control_system!` declares a game when its inputs are grouped by player, `player: [inputs]`:
//!
//! ```text
//! control_system! {
//!     /// Simple motion in the plane: the evader's position relative to the pursuer.
//!     pub struct SimpleMotion {
//!         states: [x, y],
//!         inputs: [pursuer: [phi], evader: [psi]],     // one group per player, in order
//!         parameters: [vp = 1.0, ve = 0.5],
//!         dynamics: [ve * cos(psi) - vp * cos(phi), ve * sin(psi) - vp * sin(phi)],
//!     }
//! }
//! ```
//!
//! The inputs are the groups' inputs in order (here u = (φ, ψ)), so everything a control system has is generated
//! as before; in addition the system implements [`Game`], whose [`PLAYERS`](Game::PLAYERS) name each player and
//! the range of inputs it sets, and has a method `play` taking one [`Strategy`] per player, named and ordered as
//! the players, which returns the joint feedback u = (k₁(t, x), …, k_N(t, x)) as a
//! [`Controller`](crate::controller::Controller) for any integrator, [`EventIntegrator`](crate::integrate::EventIntegrator)
//! included:
//!
//! ```text
//! let game = SimpleMotion::new();
//! let pursue = strategy(|_t, x: &Vector2<f64>| Vector1::new(x[1].atan2(x[0])));
//! let flee = strategy(|_t, x: &Vector2<f64>| Vector1::new(x[1].atan2(x[0])));
//! let run = DormandPrince::new().integrate_with_events(&game, (0.0, 50.0), x0, game.play(pursue, flee), &[capture])?;
//! ```
//!
//! Every player needs at least one input, every input belongs to exactly one player (a list either groups every
//! input or none), and the players' names are distinct; these are compile errors otherwise. A strategy sees the
//! time and the whole state, never the other players' controls: this is the feedback information structure of
//! Isaacs' differential games.

use core::ops::Range;

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::Real;

/// One player of a [`Game`]: its name and the inputs it sets.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Player {
    /// The player's name, as declared.
    pub name: &'static str,
    /// The indices of the player's inputs in u: consecutive, in declaration order.
    pub inputs: Range<usize>,
}

/// A first-order system whose `NU` inputs are partitioned among `NP` players.
///
/// `control_system!` implements it for a declaration whose inputs are grouped by player (see the
/// [module documentation](self)).
pub trait Game<const NX: usize, const NU: usize, const NP: usize>: FirstOrderSystem<NX, NU> {
    /// The players in declaration order; their input ranges are consecutive and cover `0..NU`.
    const PLAYERS: [Player; NP];

    /// The index of the player called `name`.
    #[must_use]
    fn player(name: &str) -> Option<usize> {
        Self::PLAYERS.iter().position(|p| p.name == name)
    }
}

/// A player's feedback strategy: its `M` inputs as a function of the time and the state, k(t, x).
///
/// Closures `FnMut(T, &SVector<T, NX>) -> SVector<T, M>` are strategies; [`strategy`] infers their argument
/// types.
pub trait Strategy<T: Real, const NX: usize, const M: usize> {
    /// The player's inputs at time `t` and state `x`.
    fn control(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, M>;
}

impl<T: Real, const NX: usize, const M: usize, F> Strategy<T, NX, M> for F
where
    F: FnMut(T, &SVector<T, NX>) -> SVector<T, M>,
{
    #[inline]
    fn control(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, M> {
        self(t, x)
    }
}

/// Passes a strategy through unchanged, so that a closure's argument types are inferred (as
/// [`feedback`](crate::controller::feedback) does for controllers).
///
/// ```
/// use lagrange_runtime::game::{Strategy, strategy};
/// use nalgebra::{Vector1, Vector2};
///
/// // Head at the origin from (x, y).
/// let mut home = strategy(|_t, x: &Vector2<f64>| Vector1::new((-x[1]).atan2(-x[0])));
/// assert_eq!(home.control(0.0, &Vector2::new(-1.0, 0.0)), Vector1::new(0.0));
/// ```
pub fn strategy<T: Real, F, const NX: usize, const M: usize>(law: F) -> F
where
    F: FnMut(T, &SVector<T, NX>) -> SVector<T, M>,
{
    law
}

/// The capture times of a game over a grid of initial states in a plane, and the region captured within a time
/// limit.
///
/// Each node (x, y) of the grid is one chase from the initial state that the caller builds from (x, y); the
/// caller's function returns the capture time, `None` when there is no capture within [`limit`](Self::limit).
/// With the `plot` feature, `chart` draws the region.
///
/// ```
/// use lagrange_runtime::game::CaptureRegion;
///
/// // A pursuer at unit closing speed captures within 2 the states nearer than 2.5 (capture radius 0.5).
/// let region = CaptureRegion::compute((-3.0, 3.0), (-3.0, 3.0), (7, 7), 2.0, |[x, y]| {
///     let time = (x.hypot(y) - 0.5).max(0.0);
///     Ok::<_, std::convert::Infallible>((time <= 2.0).then_some(time))
/// })?;
/// assert_eq!(region.time(3, 3), Some(0.0));
/// assert_eq!(region.time(0, 0), None);
/// assert_eq!(region.captured(), 21);
/// # Ok::<(), std::convert::Infallible>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CaptureRegion {
    /// The horizontal range of the grid, `(min, max)`, both ends included.
    pub x_range: (f64, f64),
    /// The vertical range of the grid, `(min, max)`, both ends included.
    pub y_range: (f64, f64),
    /// The number of nodes along x and along y, each at least 2.
    pub points: (usize, usize),
    /// The time limit.
    pub limit: f64,
    /// The capture time at each node, row by row from the bottom: node (i, j) is `times[j * points.0 + i]`.
    pub times: Vec<Option<f64>>,
}

impl CaptureRegion {
    /// Runs `capture_time` at every node [x, y] of a grid of `points` = (nx, ny) nodes over the ranges, with the
    /// time limit `limit` (times beyond it are dropped).
    ///
    /// # Errors
    /// The first error of `capture_time`.
    ///
    /// # Panics
    /// When a side of the grid has fewer than 2 nodes.
    pub fn compute<E>(
        x_range: (f64, f64),
        y_range: (f64, f64),
        points: (usize, usize),
        limit: f64,
        mut capture_time: impl FnMut([f64; 2]) -> Result<Option<f64>, E>,
    ) -> Result<Self, E> {
        assert!(points.0 >= 2 && points.1 >= 2, "a capture grid needs at least 2 nodes on each side");
        let mut region = Self { x_range, y_range, points, limit, times: Vec::with_capacity(points.0 * points.1) };
        for j in 0..points.1 {
            for i in 0..points.0 {
                let time = capture_time(region.node(i, j))?;
                region.times.push(time.filter(|&t| t <= limit));
            }
        }
        Ok(region)
    }

    /// The node (i, j): column i from the left, row j from the bottom.
    #[must_use]
    pub fn node(&self, i: usize, j: usize) -> [f64; 2] {
        let along = |(lo, hi): (f64, f64), k: usize, n: usize| lo + (hi - lo) * k as f64 / (n - 1) as f64;
        [along(self.x_range, i, self.points.0), along(self.y_range, j, self.points.1)]
    }

    /// The capture time from node (i, j), `None` when not captured within the limit.
    ///
    /// # Panics
    /// When the node is outside the grid.
    #[must_use]
    pub fn time(&self, i: usize, j: usize) -> Option<f64> {
        assert!(i < self.points.0 && j < self.points.1, "node ({i}, {j}) is outside the grid");
        self.times[j * self.points.0 + i]
    }

    /// The number of nodes captured within the limit.
    #[must_use]
    pub fn captured(&self) -> usize {
        self.times.iter().filter(|t| t.is_some()).count()
    }

    /// The nodes with their capture times, row by row from the bottom.
    pub fn iter(&self) -> impl Iterator<Item = ([f64; 2], Option<f64>)> + '_ {
        (0..self.points.1).flat_map(move |j| (0..self.points.0).map(move |i| (self.node(i, j), self.time(i, j))))
    }
}
