//! RRT with control sampling: extend the node nearest a random state by a random control, to the first solution.

use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::PlanError;
use crate::plan::nearest::NearestIndex;
use crate::plan::problem::Rrt;
use crate::plan::search::Search;
use crate::plan::tree::{NodeId, Plan};

/// Runs RRT until an edge reaches the goal or the budget is spent.
pub(crate) fn run<S, const NX: usize, const NU: usize>(
    mut search: Search<'_, '_, S, NX, NU>,
    options: &Rrt,
) -> Result<Plan<NX, NU>, PlanError>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    let mut index = NearestIndex::new(&search.problem.space);
    index.insert(0, &search.problem.start);
    while search.next_iteration() {
        let target = search.target(options.goal_bias);
        let Some((near, _)) = index.nearest(&target) else { break };
        let near = NodeId(near);
        if let Some((u, edge)) = search.best_extension(near, &target, options.control_samples)? {
            let id = search.add(near, u, &edge);
            index.insert(id.0, &edge.end);
            if edge.reached_goal {
                let first = search.first_solution(id);
                let segments = search.tree.segments_to(id);
                return Ok(search.finish(segments, first));
            }
        }
    }
    Err(search.exhausted())
}
