//! The entry points: one query with [`Problem::solve`], many over the cores with `Problem::solve_many`.

use std::time::Duration;

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::PlanError;
use crate::plan::problem::{Budget, Planner, Problem};
use crate::plan::search::Search;
use crate::plan::tree::{FirstSolution, Plan};
use crate::plan::{est, rrt, sst};

/// One of many independent queries of a problem: its seed and, if it differs from the problem's, its start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Query<const NX: usize> {
    /// The seed of its random numbers.
    pub seed: u64,
    /// Its start state; `None` for the problem's.
    pub start: Option<SVector<f64, NX>>,
}

impl<S, const NX: usize, const NU: usize> Problem<'_, S, NX, NU>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    /// Plans with `planner` within `budget`, drawing random numbers from `seed`.
    ///
    /// With a budget of iterations alone the result is the same for the same seed on every run and machine.
    ///
    /// # Errors
    /// A [`PlanError`] naming the bad input (bounds, weights, obstacles, options, a start or goal outside the
    /// bounds or in collision), the failing dynamics, or [`PlanError::Exhausted`] with the closest state reached
    /// when the budget runs out.
    pub fn solve(&self, planner: &Planner, budget: Budget, seed: u64) -> Result<Plan<NX, NU>, PlanError> {
        self.check()?;
        planner.check()?;
        budget.check()?;
        let search = Search::new(self, budget, seed);
        if self.goal.contains(&self.space, &self.start) {
            let first = FirstSolution { iteration: 0, elapsed: Duration::ZERO, duration: 0.0 };
            return Ok(search.finish(Vec::new(), first));
        }
        match planner {
            Planner::Rrt(options) => rrt::run(search, options),
            Planner::Est(options) => est::run(search, options),
            Planner::Sst(options) => sst::run(search, options),
        }
    }

    /// Solves every query independently, spread over the cores by rayon, each as [`solve`](Self::solve) would
    /// with its seed and start; the results are in the order of `queries`, and each is deterministic for an
    /// iteration budget whatever the number of threads.
    #[cfg(feature = "plan-parallel")]
    #[must_use]
    pub fn solve_many(
        &self,
        planner: &Planner,
        budget: Budget,
        queries: &[Query<NX>],
    ) -> Vec<Result<Plan<NX, NU>, PlanError>>
    where
        S: Sync,
    {
        use rayon::prelude::*;
        queries
            .par_iter()
            .map(|q| match q.start {
                Some(start) => self.clone().with_start(start).solve(planner, budget, q.seed),
                None => self.solve(planner, budget, q.seed),
            })
            .collect()
    }
}
