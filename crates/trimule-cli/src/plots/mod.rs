//! The paper's figures as SVG, drawn with plotters from the library's results; the math is
//! the library's, these files only choose what to draw and how.

mod chart;
mod fig10;
mod fig4;
mod fig7;
mod fig8;
mod fig9;

pub(crate) use fig4::fig4;
pub(crate) use fig7::{ConeAngles, fig7};
pub(crate) use fig8::fig8;
pub(crate) use fig9::fig9;
pub(crate) use fig10::fig10;

use trimule::{Joints, MotionRun, PassiveLimb};

use chart::{PALETTE, Panel, Series};

/// A joint as Figs. 4 and 8 draw it: its panel's name, the axis label with the unit, and
/// the value drawn (angles in degrees, which people read more easily than radians).
struct DrawnJoint {
    name: &'static str,
    label: &'static str,
    value: fn(&Joints) -> f64,
}

/// The joints of Figs. 4 and 8: the three legs and the C axis.
const DRAWN_JOINTS: [DrawnJoint; 4] = [
    DrawnJoint { name: "leg 1", label: "q1, mm", value: |j| j.q1 },
    DrawnJoint { name: "leg 2", label: "q2, mm", value: |j| j.q2 },
    DrawnJoint { name: "leg 3", label: "q3, mm", value: |j| j.q3 },
    DrawnJoint { name: "C axis", label: "θ4, deg", value: |j| j.theta4.to_degrees() },
];

/// A motion run to draw, and its name in the legend.
pub(crate) struct Run<'a> {
    pub(crate) label: String,
    pub(crate) motion: &'a MotionRun<PassiveLimb>,
}

/// A singular pass that Figs. 8 and 9 zoom in on: the most singular `u_d*` and the span of
/// path parameters the correction changed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pass {
    pub(crate) u_d: f64,
    pub(crate) span: (f64, f64),
}

impl Pass {
    /// Each run's time at `u_d` and the half-width of the zoom, s: the longest any run takes
    /// between `u_d` and an end of the span, and as much again, for the slowing down and
    /// speeding up around it.
    fn zoom(&self, runs: &[Run<'_>]) -> (Vec<Option<f64>>, f64) {
        let mut half = 0.0f64;
        let centres = runs
            .iter()
            .map(|run| {
                let trajectory = &run.motion.trajectory;
                let t_d = trajectory.time_at(self.u_d)?;
                for u in [self.span.0, self.span.1] {
                    if let Some(t) = trajectory.time_at(u) {
                        half = half.max((t - t_d).abs());
                    }
                }
                Some(t_d)
            })
            .collect();
        (centres, if half > 0.0 { 2.0 * half } else { 1.0 })
    }
}

/// The panels of one quantity against time: the whole of every run, and, when there is a
/// pass, the time around it, each run shifted to its own `t_d` so that passes at different
/// feeds line up.
fn over_time(
    name: &str,
    y_label: &str,
    runs: &[Run<'_>],
    pass: Option<&Pass>,
    curve: impl Fn(&MotionRun<PassiveLimb>) -> Vec<(f64, f64)>,
) -> Vec<Panel> {
    let curves: Vec<Vec<(f64, f64)>> = runs.iter().map(|run| curve(run.motion)).collect();
    let whole = runs
        .iter()
        .zip(&curves)
        .zip(PALETTE)
        .map(|((run, points), colour)| Series::line(run.label.clone(), colour, points.clone()))
        .collect();
    let mut panels = vec![Panel::new(format!("{name}, whole run"), "time t, s", y_label, whole)];
    if let Some(pass) = pass {
        let (centres, half) = pass.zoom(runs);
        let shifted = runs
            .iter()
            .zip(&curves)
            .zip(PALETTE)
            .zip(centres)
            .filter_map(|(((run, points), colour), t_d)| {
                let t_d = t_d?;
                let points = points.iter().map(|&(t, v)| (t - t_d, v)).collect();
                Some(Series::line(run.label.clone(), colour, points))
            })
            .collect();
        panels.push(
            Panel::new(
                format!("{name}, around the singular pass"),
                "time from the pass at u_d*, t − t_d, s",
                y_label,
                shifted,
            )
            .x_window(-half, half),
        );
    }
    panels
}
