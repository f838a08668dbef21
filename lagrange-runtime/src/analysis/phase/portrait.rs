//! A phase portrait's contents in one value: the vector field, the rest points, families of orbits, level sets and
//! separatrices, ready for `plot` to draw.

use crate::analysis::phase::contours::LevelSet;
use crate::analysis::phase::field::{RestPoint, VectorField, equilibria, vector_field};
use crate::analysis::phase::grid::{PhaseError, PhaseGrid};
use crate::analysis::phase::trajectories::{Orbit, TrajectoryOptions, orbits};
use crate::controller::Controller;
use crate::mechanics::system::FirstOrderSystem;

/// A family of orbits shown in one colour with one legend entry, for example the oscillations of a pendulum.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OrbitFamily {
    /// The legend entry, for example `oscillations`.
    pub label: String,
    /// The orbits.
    pub orbits: Vec<Orbit<2>>,
}

/// Everything a phase portrait of a one-degree-of-freedom system shows, ready to be drawn by the `plot` feature.
#[derive(Clone, Debug, PartialEq)]
pub struct PhasePortrait {
    /// The window of the picture and the grid of the arrows.
    pub grid: PhaseGrid,
    /// The vector field on the grid.
    pub field: VectorField,
    /// The rest points on the axis q̇ = 0.
    pub equilibria: Vec<RestPoint>,
    /// Trajectories, grouped into families drawn in one colour each.
    pub families: Vec<OrbitFamily>,
    /// Level sets of the energy, drawn thin.
    pub level_sets: Vec<LevelSet>,
    /// Separatrices (level sets through saddles), drawn thick and in a colour of their own.
    pub separatrices: Vec<LevelSet>,
    /// The symbol of the function whose levels are drawn, for the legend; `E` by default.
    pub energy_symbol: String,
}

impl PhasePortrait {
    /// The vector field and the equilibria of `system` on `grid`, with the input of `controller`; no
    /// trajectories or level sets yet (push them onto the public fields).
    ///
    /// # Errors
    /// [`PhaseError::InvalidGrid`] when the grid cannot be sampled.
    pub fn new<S, C, const NU: usize>(system: &S, grid: &PhaseGrid, controller: C) -> Result<Self, PhaseError>
    where
        S: FirstOrderSystem<2, NU, Scalar = f64>,
        C: Controller<f64, 2, NU> + Clone,
    {
        Ok(Self {
            grid: *grid,
            field: vector_field(system, grid, controller.clone())?,
            equilibria: equilibria(system, grid, controller)?,
            families: Vec::new(),
            level_sets: Vec::new(),
            separatrices: Vec::new(),
            energy_symbol: "E".to_owned(),
        })
    }

    /// Adds the orbits from `starts` as a family labelled `label`.
    pub fn add_orbits<S, C, const NU: usize>(
        &mut self,
        label: impl Into<String>,
        system: &S,
        starts: &[[f64; 2]],
        options: &TrajectoryOptions,
        controller: C,
    ) -> &mut OrbitFamily
    where
        S: FirstOrderSystem<2, NU, Scalar = f64>,
        C: Controller<f64, 2, NU> + Clone,
    {
        self.families.push(OrbitFamily { label: label.into(), orbits: orbits(system, starts, options, controller) });
        let last = self.families.len() - 1;
        &mut self.families[last]
    }
}
