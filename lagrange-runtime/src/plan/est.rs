//! EST: extend a node drawn from the sparse parts of a density grid, to the first solution.

use std::collections::HashMap;

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::PlanError;
use crate::plan::problem::Est;
use crate::plan::search::Search;
use crate::plan::space::StateSpace;
use crate::plan::tree::{NodeId, Plan};

/// A Fenwick tree of non-negative weights, for drawing an index with probability proportional to its weight in
/// O(log n) while the weights change.
struct Fenwick {
    sums: Vec<f64>,
    weights: Vec<f64>,
}

impl Fenwick {
    fn new() -> Self {
        Self { sums: vec![0.0], weights: Vec::new() }
    }

    /// Appends an index of weight `w`.
    fn push(&mut self, w: f64) {
        self.weights.push(0.0);
        // The new slot i (1-based) covers the slots (i − lowbit(i), i]; sum the ones already there.
        let i = self.weights.len();
        let low = i & i.wrapping_neg();
        let mut covered = 0.0;
        let mut j = i - 1;
        while j > i - low {
            covered += self.sums[j];
            j -= j & j.wrapping_neg();
        }
        self.sums.push(covered);
        self.set(i - 1, w);
    }

    /// Sets the weight of index `k`.
    fn set(&mut self, k: usize, w: f64) {
        let delta = w - self.weights[k];
        self.weights[k] = w;
        let mut i = k + 1;
        while i < self.sums.len() {
            self.sums[i] += delta;
            i += i & i.wrapping_neg();
        }
    }

    /// The total weight.
    fn total(&self) -> f64 {
        self.weights.iter().sum()
    }

    /// The index where the running sum of weights passes `r` (0 ≤ r < total).
    fn find(&self, mut r: f64) -> usize {
        let n = self.sums.len() - 1;
        let mut pos = 0;
        let mut step = n.next_power_of_two();
        while step > 0 {
            let next = pos + step;
            if next <= n && self.sums[next] <= r {
                pos = next;
                r -= self.sums[next];
            }
            step >>= 1;
        }
        pos.min(n - 1)
    }
}

/// The cell of `x` in a grid of `cells` cells along each component's bounds.
fn cell<const NX: usize>(space: &StateSpace<NX>, cells: usize, x: &SVector<f64, NX>) -> [u32; NX] {
    core::array::from_fn(|i| {
        let (lo, hi) = (space.lower[i], space.upper[i]);
        if hi > lo {
            (((x[i] - lo) / (hi - lo) * cells as f64).floor().clamp(0.0, cells as f64 - 1.0)) as u32
        } else {
            0
        }
    })
}

/// Runs EST until an edge reaches the goal or the budget is spent.
pub(crate) fn run<S, const NX: usize, const NU: usize>(
    mut search: Search<'_, '_, S, NX, NU>,
    options: &Est,
) -> Result<Plan<NX, NU>, PlanError>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    // A copy of the reference, so that the grid's closure does not borrow the search.
    let problem = search.problem;
    let space = &problem.space;
    let mut lookup: HashMap<[u32; NX], usize> = HashMap::new();
    let mut members: Vec<Vec<NodeId>> = Vec::new();
    let mut density = Fenwick::new();
    let mut place = |id: NodeId, x: &SVector<f64, NX>, members: &mut Vec<Vec<NodeId>>, density: &mut Fenwick| {
        let key = cell(space, options.cells, x);
        let k = *lookup.entry(key).or_insert_with(|| {
            members.push(Vec::new());
            density.push(0.0);
            members.len() - 1
        });
        members[k].push(id);
        density.set(k, 1.0 / members[k].len() as f64);
    };
    place(NodeId(0), &search.problem.start, &mut members, &mut density);
    while search.next_iteration() {
        let r = search.rng.unit() * density.total();
        let cell = &members[density.find(r)];
        let from = cell[search.rng.integer(0, cell.len() - 1)];
        let towards_goal = options.goal_bias > 0.0 && search.rng.unit() < options.goal_bias;
        let (target, samples) = if towards_goal {
            (*search.problem.goal.centre(), options.control_samples)
        } else {
            (search.tree.nodes[from.index()].state, 1)
        };
        if let Some((u, edge)) = search.best_extension(from, &target, samples)? {
            let id = search.add(from, u, &edge);
            place(id, &edge.end, &mut members, &mut density);
            if edge.reached_goal {
                let first = search.first_solution(id);
                let segments = search.tree.segments_to(id);
                return Ok(search.finish(segments, first));
            }
        }
    }
    Err(search.exhausted())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fenwick_tree_draws_in_proportion_to_the_weights() {
        let mut f = Fenwick::new();
        let weights = [1.0, 0.5, 2.0, 0.25, 1.25, 3.0, 0.0, 2.0];
        for w in weights {
            f.push(w);
        }
        f.set(1, 1.5);
        let expected = [1.0, 1.5, 2.0, 0.25, 1.25, 3.0, 0.0, 2.0];
        let total: f64 = expected.iter().sum();
        assert!((f.total() - total).abs() < 1e-12);
        // The index at each running sum, against a linear scan of the cumulative weights.
        for k in 0..1000 {
            let r = total * f64::from(k) / 1000.0;
            let mut acc = 0.0;
            let scan = expected.iter().position(|w| {
                acc += w;
                acc > r
            });
            assert_eq!(Some(f.find(r)), scan, "at {r}");
        }
    }
}
