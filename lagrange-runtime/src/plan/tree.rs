//! The search tree the planners grow, and the plan read off it: segments of constant control.

use std::time::Duration;

use nalgebra::SVector;

/// The index of a node in its [`Tree`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

impl NodeId {
    /// The index as `usize`.
    #[must_use]
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A node of the tree: a state reached from its parent by a control held for a number of steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Node<const NX: usize, const NU: usize> {
    /// The state, angles wrapped.
    pub state: SVector<f64, NX>,
    /// The parent; `None` for the root, the start.
    pub parent: Option<NodeId>,
    /// The control of the edge from the parent (zero for the root).
    pub control: SVector<f64, NU>,
    /// The propagation steps of that edge (zero for the root).
    pub steps: usize,
    /// The duration of the path from the root.
    pub cost: f64,
    /// The number of children still in the tree.
    pub(crate) children: usize,
    /// Whether SST still extends from it.
    pub(crate) active: bool,
    /// Whether SST's pruning removed it.
    pub(crate) removed: bool,
}

/// The tree of a search: its nodes, the root first. Nodes SST pruned keep their place (ids are stable) but are
/// skipped by [`nodes`](Self::nodes) and not counted by [`len`](Self::len).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tree<const NX: usize, const NU: usize> {
    pub(crate) nodes: Vec<Node<NX, NU>>,
    pub(crate) alive: usize,
}

impl<const NX: usize, const NU: usize> Tree<NX, NU> {
    /// The tree of the root `start` alone.
    pub(crate) fn new(start: SVector<f64, NX>) -> Self {
        let root = Node {
            state: start,
            parent: None,
            control: SVector::zeros(),
            steps: 0,
            cost: 0.0,
            children: 0,
            active: true,
            removed: false,
        };
        Self { nodes: vec![root], alive: 1 }
    }

    /// The number of nodes in the tree.
    #[must_use]
    pub fn len(&self) -> usize {
        self.alive
    }

    /// Whether the tree has no node (never: the root is always there).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.alive == 0
    }

    /// The number of nodes ever added, the pruned ones included.
    #[must_use]
    pub fn created(&self) -> usize {
        self.nodes.len()
    }

    /// The node `id`, pruned or not.
    #[must_use]
    pub fn node(&self, id: NodeId) -> Option<&Node<NX, NU>> {
        self.nodes.get(id.index())
    }

    /// The nodes still in the tree, with their ids, the root first.
    pub fn nodes(&self) -> impl Iterator<Item = (NodeId, &Node<NX, NU>)> {
        self.nodes.iter().enumerate().filter(|(_, n)| !n.removed).map(|(i, n)| (NodeId(i as u32), n))
    }

    /// Adds the child of `parent` reached by `control` held for `steps` steps of `step`, at `state`.
    pub(crate) fn add(
        &mut self,
        parent: NodeId,
        state: SVector<f64, NX>,
        control: SVector<f64, NU>,
        steps: usize,
        step: f64,
    ) -> NodeId {
        let cost = self.nodes[parent.index()].cost + steps as f64 * step;
        self.nodes[parent.index()].children += 1;
        let id = NodeId(self.nodes.len() as u32);
        self.nodes.push(Node {
            state,
            parent: Some(parent),
            control,
            steps,
            cost,
            children: 0,
            active: true,
            removed: false,
        });
        self.alive += 1;
        id
    }

    /// Removes the leaf `id`; returns its parent.
    pub(crate) fn remove_leaf(&mut self, id: NodeId) -> Option<NodeId> {
        let node = &mut self.nodes[id.index()];
        node.removed = true;
        node.active = false;
        let parent = node.parent;
        self.alive -= 1;
        if let Some(p) = parent {
            self.nodes[p.index()].children -= 1;
        }
        parent
    }

    /// The segments from the root to `id`.
    pub(crate) fn segments_to(&self, id: NodeId) -> Vec<Segment<NX, NU>> {
        let mut segments = Vec::new();
        let mut at = id;
        while let Some(parent) = self.nodes[at.index()].parent {
            let n = &self.nodes[at.index()];
            segments.push(Segment { control: n.control, steps: n.steps, end: n.state });
            at = parent;
        }
        segments.reverse();
        segments
    }
}

/// One piece of a plan: `control` held for `steps` propagation steps, ending at `end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment<const NX: usize, const NU: usize> {
    /// The control.
    pub control: SVector<f64, NU>,
    /// The propagation steps it is held for.
    pub steps: usize,
    /// The state at the segment's end, as the planner integrated it, angles wrapped.
    pub end: SVector<f64, NX>,
}

/// The first solution a planner found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstSolution {
    /// The iteration that found it (counting from 1).
    pub iteration: usize,
    /// The wall time it took.
    pub elapsed: Duration,
    /// Its duration.
    pub duration: f64,
}

/// What a search did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanStats {
    /// The iterations done.
    pub iterations: usize,
    /// The nodes in the tree at the end.
    pub tree_size: usize,
    /// The nodes ever added, the pruned ones included.
    pub nodes_created: usize,
    /// The wall time of the whole search; not deterministic.
    pub elapsed: Duration,
    /// When the first solution was found.
    pub first_solution: FirstSolution,
}

/// A plan: controls held for whole numbers of propagation steps that drive the system from the start into the goal
/// through valid states, and the tree that found them.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan<const NX: usize, const NU: usize> {
    /// The start state.
    pub start: SVector<f64, NX>,
    /// The segments, in order.
    pub segments: Vec<Segment<NX, NU>>,
    /// The propagation step.
    pub step: f64,
    /// What the search did.
    pub stats: PlanStats,
    /// The search tree at the end.
    pub tree: Tree<NX, NU>,
}

impl<const NX: usize, const NU: usize> Plan<NX, NU> {
    /// The plan's duration: its propagation steps times the step.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.steps).sum::<usize>() as f64 * self.step
    }

    /// The state at the end of the plan, in the goal.
    #[must_use]
    pub fn end(&self) -> SVector<f64, NX> {
        self.segments.last().map_or(self.start, |s| s.end)
    }

    /// The control at each propagation step, in order: the plan as a piecewise-constant input sampled at the step.
    #[must_use]
    pub fn controls(&self) -> Vec<SVector<f64, NU>> {
        self.segments.iter().flat_map(|s| core::iter::repeat_n(s.control, s.steps)).collect()
    }
}
