//! Nearest neighbours in the weighted, wrapped distance: an R*-tree of scaled points queried at wrapped images.
//!
//! A state is stored as the point (w₀x₀, w₁x₁, …), so that the weighted distance is the Euclidean one. An angle
//! component of weight w lives in [−πw, πw) and has period P = 2πw; the wrapped distance to a stored point is the
//! Euclidean distance to the nearest of the query's images q + kP. A query looks at the query itself, then at the
//! images shifted by ±P in any subset of the angle components, only where the shift can beat the best so far: the
//! image shifted by +P in component i is at least qᵢ + πw from every stored point along i, the one shifted by −P
//! at least πw − qᵢ. Embedding an angle as (cos θ, sin θ) would measure chords instead of arcs and change the
//! dimension of the points, which the const-generic points of the index cannot do.

use rstar::RTree;
use rstar::primitives::GeomWithData;

use nalgebra::SVector;

use crate::plan::space::StateSpace;

/// A point of the index and the id of its node.
type Entry<const NX: usize> = GeomWithData<[f64; NX], u32>;

/// Where the points are kept: an R*-tree, which needs at least two dimensions, or for a state of one component a
/// list scanned whole.
enum Points<const NX: usize> {
    Tree(RTree<Entry<NX>>),
    List(Vec<Entry<NX>>),
}

/// The nearest-neighbour index of a set of states.
pub(crate) struct NearestIndex<const NX: usize> {
    points: Points<NX>,
    weights: [f64; NX],
    /// The components that are angles.
    angles: Vec<usize>,
}

impl<const NX: usize> NearestIndex<NX> {
    /// An empty index for states of `space`.
    pub(crate) fn new(space: &StateSpace<NX>) -> Self {
        let angles = (0..NX).filter(|&i| space.angles[i]).collect();
        let points = if NX >= 2 { Points::Tree(RTree::new()) } else { Points::List(Vec::new()) };
        Self { points, weights: space.weights, angles }
    }

    /// The scaled point of `x`.
    fn point(&self, x: &SVector<f64, NX>) -> [f64; NX] {
        core::array::from_fn(|i| self.weights[i] * x[i])
    }

    /// The number of points.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        match &self.points {
            Points::Tree(tree) => tree.size(),
            Points::List(list) => list.len(),
        }
    }

    /// Adds the state `x` of node `id`.
    pub(crate) fn insert(&mut self, id: u32, x: &SVector<f64, NX>) {
        let entry = GeomWithData::new(self.point(x), id);
        match &mut self.points {
            Points::Tree(tree) => tree.insert(entry),
            Points::List(list) => list.push(entry),
        }
    }

    /// Removes the state `x` of node `id`; whether it was there.
    pub(crate) fn remove(&mut self, id: u32, x: &SVector<f64, NX>) -> bool {
        let entry = GeomWithData::new(self.point(x), id);
        match &mut self.points {
            Points::Tree(tree) => tree.remove(&entry).is_some(),
            Points::List(list) => {
                let found = list.iter().position(|e| *e == entry);
                found.map(|k| list.remove(k)).is_some()
            }
        }
    }

    /// The entry nearest the scaled point `q` and its squared distance, ignoring the wrap.
    fn nearest_plain(&self, q: &[f64; NX]) -> Option<(u32, f64)> {
        match &self.points {
            Points::Tree(tree) => tree.nearest_neighbor_iter_with_distance_2(q).next().map(|(e, d2)| (e.data, d2)),
            Points::List(list) => list
                .iter()
                .map(|e| (e.data, squared_distance(e.geom(), q)))
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0))),
        }
    }

    /// The entries within `radius` of the scaled point `q` and their distances, ignoring the wrap.
    fn within_plain(&self, q: &[f64; NX], radius: f64, found: &mut Vec<(u32, f64)>) {
        let r2 = radius * radius;
        let entries: Box<dyn Iterator<Item = &Entry<NX>>> = match &self.points {
            Points::Tree(tree) => Box::new(tree.locate_within_distance(*q, r2)),
            Points::List(list) => Box::new(list.iter().filter(|e| squared_distance(e.geom(), q) <= r2)),
        };
        found.extend(entries.map(|e| (e.data, squared_distance(e.geom(), q).sqrt())));
    }

    /// The images of the scaled query `q` worth searching when `radius` bounds the distance of interest: `q` itself
    /// first, then each combination of shifts of the angle components whose lower bound is below `radius`.
    fn images(&self, q: [f64; NX], radius: f64) -> Vec<[f64; NX]> {
        let mut images = vec![(q, 0.0)];
        for &i in &self.angles {
            let w = self.weights[i];
            let (period, half) = (core::f64::consts::TAU * w, core::f64::consts::PI * w);
            let count = images.len();
            for k in 0..count {
                let (image, bound) = images[k];
                for (shift, gap) in [(period, q[i] + half), (-period, half - q[i])] {
                    let b = bound + gap.max(0.0).powi(2);
                    if w > 0.0 && b <= radius * radius {
                        let mut shifted = image;
                        shifted[i] += shift;
                        images.push((shifted, b));
                    }
                }
            }
        }
        images.into_iter().map(|(p, _)| p).collect()
    }

    /// The node nearest `x` and its distance; `None` when the index is empty.
    pub(crate) fn nearest(&self, x: &SVector<f64, NX>) -> Option<(u32, f64)> {
        let q = self.point(x);
        let mut best = self.nearest_plain(&q)?;
        for image in self.images(q, best.1.sqrt()).into_iter().skip(1) {
            if let Some((id, d2)) = self.nearest_plain(&image)
                && (d2 < best.1 || (d2 == best.1 && id < best.0))
            {
                best = (id, d2);
            }
        }
        Some((best.0, best.1.sqrt()))
    }

    /// Every node within `radius` of `x`, with its distance, in increasing order of id.
    pub(crate) fn within(&self, x: &SVector<f64, NX>, radius: f64) -> Vec<(u32, f64)> {
        let q = self.point(x);
        let mut found: Vec<(u32, f64)> = Vec::new();
        for image in self.images(q, radius) {
            self.within_plain(&image, radius, &mut found);
        }
        // A point seen through two images keeps its smaller distance.
        found.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        found.dedup_by_key(|e| e.0);
        found
    }
}

/// The squared Euclidean distance of two points.
fn squared_distance<const NX: usize>(a: &[f64; NX], b: &[f64; NX]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::rng::Xoshiro256;
    use nalgebra::{SVector, Vector3};

    /// The index against a scan of every point with the space's own distance, across the seam of the angle.
    #[test]
    fn queries_agree_with_a_linear_scan() {
        let space = StateSpace::new([0.0, 0.0, 0.0], [10.0, 10.0, 0.0]).with_angle(2).with_weights([1.0, 0.5, 2.0]);
        let mut rng = Xoshiro256::seed(3);
        let mut index = NearestIndex::new(&space);
        let points: Vec<Vector3<f64>> = (0..400).map(|_| space.sample(&mut rng)).collect();
        for (id, p) in points.iter().enumerate() {
            index.insert(id as u32, p);
        }
        // Remove every fifth point, as SST's pruning does.
        for (id, p) in points.iter().enumerate().step_by(5) {
            assert!(index.remove(id as u32, p));
        }
        let alive: Vec<usize> = (0..points.len()).filter(|id| id % 5 != 0).collect();
        assert_eq!(index.len(), alive.len());
        for _ in 0..300 {
            let mut q = space.sample(&mut rng);
            // Queries near the seam θ = ±π, where the wrapped images matter.
            q[2] = if rng.unit() < 0.5 { 3.1 + 0.04 * rng.unit() } else { -3.13 - 0.01 * rng.unit() };
            let scan = alive.iter().map(|&id| (id as u32, space.distance(&q, &points[id])));
            let best = scan.clone().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            let (id, d) = index.nearest(&q).unwrap();
            assert!((d - best.1).abs() < 1e-12 && id == best.0, "{id} at {d} against {best:?}");
            let r = 1.5;
            let mut expected: Vec<u32> = scan.filter(|e| e.1 <= r).map(|e| e.0).collect();
            expected.sort_unstable();
            let got: Vec<u32> = index.within(&q, r).iter().map(|e| e.0).collect();
            assert_eq!(got, expected);
        }
    }

    #[test]
    fn one_component_states_are_scanned() {
        let space = StateSpace::new([-core::f64::consts::PI], [core::f64::consts::PI]).with_angle(0);
        let mut index = NearestIndex::new(&space);
        for (id, a) in [-3.0, -1.0, 0.5, 3.0].into_iter().enumerate() {
            index.insert(id as u32, &SVector::from([a]));
        }
        // Across the seam, −3.1 is 0.1 from −3 and 2π − 6.1 ≈ 0.18 from 3.
        let (id, d) = index.nearest(&SVector::from([-3.1])).unwrap();
        assert!(id == 0 && (d - 0.1).abs() < 1e-12);
        let near: Vec<u32> = index.within(&SVector::from([3.1]), 0.5).iter().map(|e| e.0).collect();
        assert_eq!(near, [0, 3]);
        assert!(index.remove(3, &SVector::from([3.0])) && index.len() == 3);
    }
}
