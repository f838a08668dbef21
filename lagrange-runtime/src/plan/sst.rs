//! SST, the stable sparse RRT: best-near selection, witnesses, and pruning of dominated nodes, for the whole budget.

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::PlanError;
use crate::plan::nearest::NearestIndex;
use crate::plan::problem::Sst;
use crate::plan::search::Search;
use crate::plan::tree::{FirstSolution, NodeId, Plan, Segment};

/// A witness: a state that stands for its neighbourhood, and the cheapest node found there.
struct Witness {
    representative: Option<NodeId>,
}

/// The cheapest solution so far.
struct Best<const NX: usize, const NU: usize> {
    node: NodeId,
    cost: f64,
    /// Its segments, copied when found, so that pruning cannot take it away.
    segments: Vec<Segment<NX, NU>>,
}

/// Runs SST until the budget is spent; the cheapest solution found is the plan.
pub(crate) fn run<S, const NX: usize, const NU: usize>(
    mut search: Search<'_, '_, S, NX, NU>,
    options: &Sst,
) -> Result<Plan<NX, NU>, PlanError>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    let problem = search.problem;
    let start = problem.start;
    let mut active = NearestIndex::new(&problem.space);
    active.insert(0, &start);
    let mut witness_index = NearestIndex::new(&problem.space);
    witness_index.insert(0, &start);
    let mut witnesses = vec![Witness { representative: Some(NodeId(0)) }];
    let mut best: Option<Best<NX, NU>> = None;
    let mut first: Option<FirstSolution> = None;

    while search.next_iteration() {
        let target = search.target(options.goal_bias);
        let Some(selected) = best_near(&search, &active, &target, options.selection_radius) else { break };
        let (u, steps) = search.random_control();
        let node = &search.tree.nodes[selected.index()];
        let (x0, t0) = (node.state, node.cost);
        let Some(edge) = problem.propagate(&x0, t0, &u, steps)? else { continue };
        let cost = t0 + edge.steps as f64 * problem.propagation.step;
        // A node no cheaper than the best solution cannot lead to a better one: durations only grow.
        if best.as_ref().is_some_and(|b| cost >= b.cost) {
            continue;
        }
        let w = match witness_index.nearest(&edge.end) {
            Some((w, d)) if d <= options.pruning_radius => w as usize,
            _ => {
                witnesses.push(Witness { representative: None });
                witness_index.insert(witnesses.len() as u32 - 1, &edge.end);
                witnesses.len() - 1
            }
        };
        let peer = witnesses[w].representative;
        if peer.is_some_and(|p| cost >= search.tree.nodes[p.index()].cost) {
            continue;
        }
        let id = search.add(selected, u, &edge);
        witnesses[w].representative = Some(id);
        if edge.reached_goal {
            // A goal node is never extended: whatever follows it costs more.
            search.tree.nodes[id.index()].active = false;
            first.get_or_insert_with(|| search.first_solution(id));
            best = Some(Best { node: id, cost, segments: search.tree.segments_to(id) });
        } else {
            active.insert(id.0, &edge.end);
        }
        if let Some(peer) = peer {
            prune(&mut search, &mut active, peer, best.as_ref().map(|b| b.node));
        }
    }
    match (best, first) {
        (Some(best), Some(first)) => Ok(search.finish(best.segments, first)),
        _ => Err(search.exhausted()),
    }
}

/// The active node of least cost within `radius` of `target` (the smallest id on a tie), or the nearest active
/// node when none is that close.
fn best_near<S, const NX: usize, const NU: usize>(
    search: &Search<'_, '_, S, NX, NU>,
    active: &NearestIndex<NX>,
    target: &SVector<f64, NX>,
    radius: f64,
) -> Option<NodeId> {
    let cost = |id: u32| search.tree.nodes[id as usize].cost;
    active
        .within(target, radius)
        .into_iter()
        .map(|(id, _)| id)
        .min_by(|&a, &b| cost(a).total_cmp(&cost(b)).then(a.cmp(&b)))
        .or_else(|| active.nearest(target).map(|(id, _)| id))
        .map(NodeId)
}

/// Makes the dominated node `peer` inactive and removes it if it is a leaf, then its ancestors while they are
/// inactive leaves; the root and the best solution's node stay.
fn prune<S, const NX: usize, const NU: usize>(
    search: &mut Search<'_, '_, S, NX, NU>,
    active: &mut NearestIndex<NX>,
    peer: NodeId,
    keep: Option<NodeId>,
) {
    let tree = &mut search.tree;
    let node = &mut tree.nodes[peer.index()];
    if node.active {
        node.active = false;
        active.remove(peer.0, &node.state);
    }
    let mut at = peer;
    loop {
        let n = &tree.nodes[at.index()];
        if n.active || n.children > 0 || n.parent.is_none() || Some(at) == keep || n.removed {
            break;
        }
        match tree.remove_leaf(at) {
            Some(parent) => at = parent,
            None => break,
        }
    }
}
