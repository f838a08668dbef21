//! What every planner's loop shares: the tree, the random numbers, the budget and the closest state so far.

use std::time::Instant;

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::PlanError;
use crate::plan::problem::{Budget, Problem};
use crate::plan::propagate::Edge;
use crate::plan::rng::Xoshiro256;
use crate::plan::tree::{FirstSolution, NodeId, Plan, PlanStats, Segment, Tree};

/// The state of one search.
pub(crate) struct Search<'p, 's, S, const NX: usize, const NU: usize> {
    pub(crate) problem: &'p Problem<'s, S, NX, NU>,
    pub(crate) rng: Xoshiro256,
    pub(crate) tree: Tree<NX, NU>,
    pub(crate) iterations: usize,
    budget: Budget,
    started: Instant,
    /// The node closest to the goal's centre and its distance.
    closest: (NodeId, f64),
}

impl<'p, 's, S, const NX: usize, const NU: usize> Search<'p, 's, S, NX, NU>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    /// A search of `problem` from its start, with the random numbers of `seed`.
    pub(crate) fn new(problem: &'p Problem<'s, S, NX, NU>, budget: Budget, seed: u64) -> Self {
        let distance = problem.space.distance(&problem.start, problem.goal.centre());
        Self {
            problem,
            rng: Xoshiro256::seed(seed),
            tree: Tree::new(problem.start),
            iterations: 0,
            budget,
            started: Instant::now(),
            closest: (NodeId(0), distance),
        }
    }

    /// Whether the budget is spent; counts the iteration about to start when it is not.
    pub(crate) fn next_iteration(&mut self) -> bool {
        let spent = self.budget.iterations.is_some_and(|n| self.iterations >= n)
            || self.budget.time.is_some_and(|t| self.started.elapsed() >= t);
        if !spent {
            self.iterations += 1;
        }
        !spent
    }

    /// The state to steer towards: the goal's centre with probability `goal_bias`, else a uniform sample.
    pub(crate) fn target(&mut self, goal_bias: f64) -> SVector<f64, NX> {
        if goal_bias > 0.0 && self.rng.unit() < goal_bias {
            *self.problem.goal.centre()
        } else {
            self.problem.space.sample(&mut self.rng)
        }
    }

    /// A random control and a random number of steps.
    pub(crate) fn random_control(&mut self) -> (SVector<f64, NU>, usize) {
        let u = self.problem.controls.sample(&mut self.rng);
        let p = self.problem.propagation;
        (u, self.rng.integer(p.min_steps, p.max_steps))
    }

    /// Extends `from` by `samples` random controls and keeps the edge that reaches the goal or, failing that, ends
    /// closest to `target`; `None` when none is valid.
    pub(crate) fn best_extension(
        &mut self,
        from: NodeId,
        target: &SVector<f64, NX>,
        samples: usize,
    ) -> Result<Option<(SVector<f64, NU>, Edge<NX>)>, PlanError> {
        let node = &self.tree.nodes[from.index()];
        let (x0, t0) = (node.state, node.cost);
        let mut best: Option<(SVector<f64, NU>, Edge<NX>, f64)> = None;
        for _ in 0..samples {
            let (u, steps) = self.random_control();
            if let Some(edge) = self.problem.propagate(&x0, t0, &u, steps)? {
                let d = if edge.reached_goal { -1.0 } else { self.problem.space.distance(&edge.end, target) };
                if best.as_ref().is_none_or(|b| d < b.2) {
                    best = Some((u, edge, d));
                }
                if edge.reached_goal {
                    break;
                }
            }
        }
        Ok(best.map(|(u, edge, _)| (u, edge)))
    }

    /// Adds the edge `edge` under `u` from `parent` to the tree and notes its distance to the goal.
    pub(crate) fn add(&mut self, parent: NodeId, u: SVector<f64, NU>, edge: &Edge<NX>) -> NodeId {
        let id = self.tree.add(parent, edge.end, u, edge.steps, self.problem.propagation.step);
        let d = self.problem.space.distance(&edge.end, self.problem.goal.centre());
        if d < self.closest.1 {
            self.closest = (id, d);
        }
        id
    }

    /// The first solution, reaching node `id`, found now.
    pub(crate) fn first_solution(&self, id: NodeId) -> FirstSolution {
        FirstSolution {
            iteration: self.iterations,
            elapsed: self.started.elapsed(),
            duration: self.tree.nodes[id.index()].cost,
        }
    }

    /// The plan of `segments`, found first as `first`.
    pub(crate) fn finish(self, segments: Vec<Segment<NX, NU>>, first: FirstSolution) -> Plan<NX, NU> {
        let stats = PlanStats {
            iterations: self.iterations,
            tree_size: self.tree.len(),
            nodes_created: self.tree.created(),
            elapsed: self.started.elapsed(),
            first_solution: first,
        };
        Plan { start: self.problem.start, segments, step: self.problem.propagation.step, stats, tree: self.tree }
    }

    /// The outcome of a spent budget: the closest state, its distance and the tree's size.
    pub(crate) fn exhausted(&self) -> PlanError {
        let (id, distance) = self.closest;
        PlanError::Exhausted {
            closest: self.tree.nodes[id.index()].state.as_slice().to_vec(),
            distance,
            tree_size: self.tree.len(),
            iterations: self.iterations,
        }
    }
}
