//! The result of an integration: sampled times and states, the work statistics, and CSV export.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::SVector;

use crate::scalar::{Real, to_f64};

/// How much work an integration did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Stats {
    /// Evaluations of the right-hand side (each with one evaluation of the controller).
    pub rhs_evaluations: usize,
    /// Steps that were accepted and appended to the trajectory.
    pub accepted_steps: usize,
    /// Steps an adaptive method rejected and retried with a smaller step; always zero for fixed-step methods.
    pub rejected_steps: usize,
    /// Evaluations of a Jacobian: ∂f/∂x for Radau IIA, the derivatives of the momenta and of the canonical force
    /// for the implicit symplectic methods; zero for explicit methods.
    pub jacobian_evaluations: usize,
    /// LU factorizations of a Newton matrix (for Radau IIA, one real and one complex factorization count as one).
    pub factorizations: usize,
    /// Newton iterations, summed over all steps.
    pub newton_iterations: usize,
    /// Accepted steps taken by the stiff method of an automatic switch ([`AutoSwitch`](super::AutoSwitch)); the
    /// other accepted steps were taken by Dormand-Prince.
    pub stiff_steps: usize,
    /// Switches between the explicit and the stiff method of an [`AutoSwitch`](super::AutoSwitch), both ways.
    pub method_switches: usize,
}

impl core::ops::Add for Stats {
    type Output = Stats;

    /// The work of two integrations together (the phases of an automatic switch, the arcs of a hybrid system).
    fn add(self, other: Stats) -> Stats {
        Stats {
            rhs_evaluations: self.rhs_evaluations + other.rhs_evaluations,
            accepted_steps: self.accepted_steps + other.accepted_steps,
            rejected_steps: self.rejected_steps + other.rejected_steps,
            jacobian_evaluations: self.jacobian_evaluations + other.jacobian_evaluations,
            factorizations: self.factorizations + other.factorizations,
            newton_iterations: self.newton_iterations + other.newton_iterations,
            stiff_steps: self.stiff_steps + other.stiff_steps,
            method_switches: self.method_switches + other.method_switches,
        }
    }
}

/// A solution sampled at increasing (or, for a reversed span, decreasing) times.
///
/// `times[i]` is the time of `states[i]`; both vectors always have the same length. An integration stores the
/// initial point and then one point per accepted step, the last one exactly at the end of the span; dense output
/// stores the requested times instead.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory<T: Real, const NX: usize> {
    /// The sample times.
    pub times: Vec<T>,
    /// The state at each sample time.
    pub states: Vec<SVector<T, NX>>,
    /// The work done to compute this trajectory.
    pub stats: Stats,
}

impl<T: Real, const NX: usize> Default for Trajectory<T, NX> {
    fn default() -> Self {
        Self { times: Vec::new(), states: Vec::new(), stats: Stats::default() }
    }
}

/// The iterator over the `(t, x)` pairs of a [`Trajectory`].
pub type Iter<'a, T, const NX: usize> =
    std::iter::Zip<std::iter::Copied<std::slice::Iter<'a, T>>, std::slice::Iter<'a, SVector<T, NX>>>;

impl<T: Real, const NX: usize> Trajectory<T, NX> {
    /// An empty trajectory with room for `capacity` points.
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        Self { times: Vec::with_capacity(capacity), states: Vec::with_capacity(capacity), stats: Stats::default() }
    }

    /// Appends the point (t, x).
    pub(crate) fn push(&mut self, t: T, x: SVector<T, NX>) {
        self.times.push(t);
        self.states.push(x);
    }

    /// The number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no points (only possible for the partial trajectory of a failure).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The last point, `None` when the trajectory is empty.
    #[must_use]
    pub fn last(&self) -> Option<(T, &SVector<T, NX>)> {
        Some((*self.times.last()?, self.states.last()?))
    }

    /// The last state, `None` when the trajectory is empty.
    #[must_use]
    pub fn final_state(&self) -> Option<&SVector<T, NX>> {
        self.states.last()
    }

    /// The points as `(t, x)` pairs, in order.
    pub fn iter(&self) -> Iter<'_, T, NX> {
        self.times.iter().copied().zip(self.states.iter())
    }

    /// The trajectory as CSV: a header `t,name1,...` and one line per point, each value at full `f64` precision.
    ///
    /// The names are usually the system's `STATES`. A missing name is written `x{i}`, extra names are ignored, and a
    /// name containing a comma, a quote or a line break is quoted as RFC 4180 requires. Values are printed with
    /// `f64`'s `Display`, which is the shortest text that parses back to the same number.
    #[must_use]
    pub fn to_csv(&self, header_names: &[&str]) -> String {
        // About 20 characters per value is enough for most numbers, so the string rarely reallocates.
        let mut out = String::with_capacity(20 * (NX + 1) * (self.len() + 1));
        out.push('t');
        for i in 0..NX {
            out.push(',');
            match header_names.get(i) {
                Some(name) => push_csv_field(&mut out, name),
                // Writing into a `String` cannot fail.
                None => {
                    let _ = write!(out, "x{i}");
                }
            }
        }
        out.push('\n');
        for (t, x) in self.iter() {
            let _ = write!(out, "{}", to_f64(t));
            for v in x.iter() {
                let _ = write!(out, ",{}", to_f64(*v));
            }
            out.push('\n');
        }
        out
    }

    /// Writes [`to_csv`](Self::to_csv) to the file at `path`, replacing it.
    ///
    /// # Errors
    /// Any I/O error from creating or writing the file.
    pub fn write_csv(&self, path: impl AsRef<Path>, header_names: &[&str]) -> std::io::Result<()> {
        std::fs::write(path, self.to_csv(header_names))
    }
}

impl<'a, T: Real, const NX: usize> IntoIterator for &'a Trajectory<T, NX> {
    type Item = (T, &'a SVector<T, NX>);
    type IntoIter = Iter<'a, T, NX>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// Appends one CSV field, quoting it when it contains a separator, a quote or a line break.
fn push_csv_field(out: &mut String, field: &str) {
    if field.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&field.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(field);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    fn sample() -> Trajectory<f64, 2> {
        let mut traj = Trajectory::default();
        traj.push(0.0, Vector2::new(1.0, -0.5));
        traj.push(0.1, Vector2::new(1.0 / 3.0, 2.0e-300));
        traj
    }

    #[test]
    fn accessors() {
        let traj = sample();
        assert_eq!(traj.len(), 2);
        assert!(!traj.is_empty());
        assert_eq!(traj.last(), Some((0.1, &Vector2::new(1.0 / 3.0, 2.0e-300))));
        assert_eq!(traj.final_state(), Some(&Vector2::new(1.0 / 3.0, 2.0e-300)));
        let times: Vec<f64> = (&traj).into_iter().map(|(t, _)| t).collect();
        assert_eq!(times, [0.0, 0.1]);
        let empty = Trajectory::<f64, 2>::default();
        assert!(empty.is_empty() && empty.last().is_none() && empty.final_state().is_none());
    }

    #[test]
    fn csv_round_trips_at_full_precision() {
        let traj = sample();
        let csv = traj.to_csv(&["q", "qd"]);
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("t,q,qd"));
        for (line, (t, x)) in lines.zip(traj.iter()) {
            let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
            assert_eq!(values, [t, x[0], x[1]]);
        }
        assert_eq!(csv.lines().count(), 3);
    }

    #[test]
    fn csv_header_fills_missing_names_and_quotes() {
        let traj = sample();
        assert!(traj.to_csv(&[]).starts_with("t,x0,x1\n"));
        assert!(traj.to_csv(&["a,b", "say \"hi\"", "extra"]).starts_with("t,\"a,b\",\"say \"\"hi\"\"\"\n"));
    }

    #[test]
    fn write_csv_writes_the_file() {
        let traj = sample();
        let path = std::env::temp_dir().join(format!("lagrange-trajectory-{}.csv", std::process::id()));
        traj.write_csv(&path, &["q", "qd"]).unwrap();
        let read = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(read, traj.to_csv(&["q", "qd"]));
    }
}
