//! Pictures of a search (features `plan` and `plot`): the tree, the obstacles, the goal and the path.

use core::f64::consts::TAU;

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::phase::Polyline;
use crate::plan::error::PlanError;
use crate::plan::goal::Goal;
use crate::plan::problem::Problem;
use crate::plan::tree::Plan;
use crate::plot::{Chart, LegendPosition, LineStyle, Marker, MarkerStyle, Rgb};

/// Every propagation step's state along `plan`, the start first, integrated again as the planner did (angles
/// wrapped): what to draw, or to follow with a controller.
///
/// # Errors
/// The dynamics' failure, which the planner would have met first.
pub fn path_states<S, const NX: usize, const NU: usize>(
    problem: &Problem<'_, S, NX, NU>,
    plan: &Plan<NX, NU>,
) -> Result<Vec<SVector<f64, NX>>, PlanError>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    let mut states = vec![plan.start];
    let mut t = 0.0;
    for segment in &plan.segments {
        let x0 = states.last().copied().unwrap_or(plan.start);
        let edge = problem.integrate_edge(&x0, t, &segment.control, segment.steps)?;
        states.extend(edge.into_iter().skip(1));
        t += segment.steps as f64 * plan.step;
    }
    Ok(states)
}

/// The states projected on `components`, cut into pieces where a wrapped angle jumps across its seam.
fn project<const NX: usize>(
    problem_angles: &[bool; NX],
    states: &[SVector<f64, NX>],
    components: [usize; 2],
) -> Vec<Polyline> {
    let mut lines = vec![Polyline { points: Vec::new(), closed: false }];
    let mut previous: Option<&SVector<f64, NX>> = None;
    for x in states {
        let jumps = previous.is_some_and(|p| {
            components.iter().any(|&i| problem_angles[i] && (x[i] - p[i]).abs() > core::f64::consts::PI)
        });
        if jumps {
            lines.push(Polyline { points: Vec::new(), closed: false });
        }
        if let Some(line) = lines.last_mut() {
            line.points.push([x[components[0]], x[components[1]]]);
        }
        previous = Some(x);
    }
    lines.retain(|l| l.points.len() > 1);
    lines
}

/// The chart of `plan`'s search in the plane of the state components `components` = (horizontal, vertical): the
/// tree's edges integrated again at the propagation step in light grey, the obstacles in black (when they lie in
/// that plane), the goal region in vermilion (its centre alone for a predicate), the legend in the lower right, the path in blue, the start as a green dot.
///
/// # Errors
/// [`PlanError::InvalidComponent`] for a component past the state, and the dynamics' failure.
pub fn tree_chart<S, const NX: usize, const NU: usize>(
    problem: &Problem<'_, S, NX, NU>,
    plan: &Plan<NX, NU>,
    components: [usize; 2],
    title: &str,
) -> Result<Chart, PlanError>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    if let Some(&index) = components.iter().find(|&&i| i >= NX) {
        return Err(PlanError::InvalidComponent { index, dimension: NX });
    }
    let [a, b] = components;
    let space = &problem.space;
    let mut chart = Chart::new(title, S::STATES[a], S::STATES[b])
        .with_x_range((space.lower[a], space.upper[a]))
        .with_y_range((space.lower[b], space.upper[b]))
        .with_legend(LegendPosition::LowerRight);

    let mut edges = Vec::new();
    for (_, node) in plan.tree.nodes() {
        let Some(parent) = node.parent.and_then(|p| plan.tree.node(p)) else { continue };
        let states = problem.integrate_edge(&parent.state, parent.cost, &node.control, node.steps)?;
        edges.extend(project(&space.angles, &states, components));
    }
    chart.lines(format!("tree ({} nodes)", plan.tree.len()), edges, LineStyle::solid(Rgb(175, 175, 175), 0.8));

    if let Some(workspace) = problem.validity.workspace.as_ref().filter(|w| w.components == components) {
        let outlines = workspace.obstacles.iter().map(|o| Polyline { points: o.outline(), closed: true });
        chart.lines("obstacles", outlines, LineStyle::solid(Rgb::BLACK, 1.8));
        chart = chart.with_equal_aspect();
    }

    let centre = problem.goal.centre();
    if let Goal::Region { radius, .. } = problem.goal {
        let (wa, wb) = (space.weights[a], space.weights[b]);
        if wa > 0.0 && wb > 0.0 {
            // Across the seam of a wrapped angle the region shows on both sides: draw its images at ±2π too, which
            // the plotting area clips.
            let shifts = |i: usize| if space.angles[i] { vec![0.0, TAU, -TAU] } else { vec![0.0] };
            let mut ellipses = Vec::new();
            for sa in shifts(a) {
                for sb in shifts(b) {
                    let points = (0..64)
                        .map(|k| {
                            let t = f64::from(k) * TAU / 64.0;
                            [centre[a] + sa + radius / wa * t.cos(), centre[b] + sb + radius / wb * t.sin()]
                        })
                        .collect();
                    ellipses.push(Polyline { points, closed: true });
                }
            }
            chart.lines("goal", ellipses, LineStyle::solid(Rgb::VERMILION, 1.8));
        }
    }
    chart.points("", vec![[centre[a], centre[b]]], MarkerStyle::new(Marker::Cross, Rgb::VERMILION, 5.0));

    let path = path_states(problem, plan)?;
    let label = format!("plan ({:.2} s)", plan.duration());
    chart.lines(label, project(&space.angles, &path, components), LineStyle::solid(Rgb::BLUE, 2.5));
    chart.points("start", vec![[plan.start[a], plan.start[b]]], MarkerStyle::new(Marker::Dot, Rgb::GREEN, 5.0));
    Ok(chart)
}
