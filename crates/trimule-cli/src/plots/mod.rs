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

use trimule::motion::MotionRun;
use trimule::robot::Joints;
use trimule::robot::trimule::PassiveLimb;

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

#[cfg(test)]
mod tests {
    //! Each figure parsed as XML: its title, axis labels with units, legend entries, and the
    //! lines or points of its series.

    use super::*;
    use crate::test_fixture::fixture;

    /// Every text of the SVG, in document order.
    fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        doc.descendants()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").trim().to_owned())
            .collect()
    }

    fn count(svg: &str, tag: &str) -> usize {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants().filter(|n| n.has_tag_name(tag)).count()
    }

    fn occurrences(texts: &[String], text: &str) -> usize {
        texts.iter().filter(|t| *t == text).count()
    }

    /// The title, the legend (each label once) and each axis label the given number of times.
    fn assert_labelled(svg: &str, title: &str, legend: &[&str], axes: &[(&str, usize)]) {
        let texts = texts(svg);
        assert!(texts.iter().any(|t| t.starts_with(title)), "title {title:?} in {texts:?}");
        for label in legend {
            assert_eq!(occurrences(&texts, label), 1, "legend {label:?} in {texts:?}");
        }
        for (label, times) in axes {
            assert_eq!(occurrences(&texts, label), *times, "axis {label:?} in {texts:?}");
        }
        // Tick labels are numbers.
        assert!(texts.iter().filter(|t| t.parse::<f64>().is_ok()).count() >= 8);
    }

    fn runs() -> Vec<Run<'static>> {
        let f = fixture();
        vec![
            Run { label: "before".into(), motion: &f.before },
            Run { label: "after".into(), motion: &f.after },
        ]
    }

    fn pass() -> Pass {
        let f = fixture();
        let r = &f.with_mu.rotations[0];
        Pass { u_d: r.domain.u_d, span: (r.span.u_a, r.span.u_b) }
    }

    #[test]
    fn fig4_has_a_panel_per_joint_and_a_broken_curve_per_precession() {
        let svg = fig4(&fixture().robot).unwrap();
        let psi = ["ψ = 0 deg", "ψ = 45 deg", "ψ = 90 deg", "ψ = 135 deg", "ψ = 180 deg"];
        let axes = [
            ("nutation ε, deg", 4),
            ("q1, mm", 1),
            ("q2, mm", 1),
            ("q3, mm", 1),
            ("θ4, deg", 1),
            ("leg 1", 1),
            ("C axis", 1),
        ];
        assert_labelled(&svg, "Fig. 4", &psi, &axes);
        // Four panels of five curves in two pieces each, and the five legend samples.
        assert!(count(&svg, "polyline") >= 4 * 5 * 2 + 5, "{}", count(&svg, "polyline"));
    }

    #[test]
    fn fig7_compares_the_cone_angles_with_the_threshold() {
        let f = fixture();
        let angles = ConeAngles {
            before: &f.with_mu.samples_before,
            with_mu: &f.with_mu.samples_after,
            without_mu: &f.without_mu.samples_after,
            threshold: f.settings.eps_threshold,
        };
        let d = &f.with_mu.domains[0];
        let svg = fig7(&angles, (d.u_f - 0.01, d.u_g + 0.01)).unwrap();
        let legend = [
            "ε, original path",
            "ε_new, with μ (Eq. 26)",
            "ε_new, μ = 0 (ref. [8])",
            "threshold [ε] = 1 mrad",
        ];
        let axes = [("path parameter u* (dimensionless)", 1), ("ε, mrad", 1)];
        assert_labelled(&svg, "Fig. 7", &legend, &axes);
        assert!(count(&svg, "polyline") >= 3 + 4);
    }

    #[test]
    fn fig8_shows_each_joint_over_the_whole_run_and_around_the_pass() {
        let runs = runs();
        let svg = fig8(&runs, Some(&pass())).unwrap();
        let axes = [
            ("time t, s", 4),
            ("time from the pass at u_d*, t − t_d, s", 4),
            ("q1, mm", 2),
            ("θ4, deg", 2),
            ("leg 2, whole run", 1),
            ("C axis, around the singular pass", 1),
        ];
        assert_labelled(&svg, "Fig. 8", &["before", "after"], &axes);
        assert!(count(&svg, "polyline") >= 8 * 2 + 2);
        // Without a singular pass, only the whole runs.
        let svg = fig8(&runs, None).unwrap();
        assert_labelled(&svg, "Fig. 8", &["before", "after"], &[("time t, s", 4)]);
        assert_eq!(occurrences(&texts(&svg), "time from the pass at u_d*, t − t_d, s"), 0);
    }

    #[test]
    fn fig9_draws_the_deviations_on_a_log_axis() {
        let svg = fig9(&runs(), Some(&pass())).unwrap();
        let axes = [("largest tip deviation per period, mm", 2), ("time t, s", 1)];
        assert_labelled(&svg, "Fig. 9", &["before", "after"], &axes);
        let texts = texts(&svg);
        assert!(texts.iter().any(|t| t == "1e-4"), "decades on the y axis: {texts:?}");
        assert!(count(&svg, "polyline") >= 2 * 2 + 2);
    }

    #[test]
    fn fig10_marks_the_papers_extreme_points() {
        let svg = fig10(&fixture().robot).unwrap();
        let legend = [
            "z0 = 1000 mm",
            "z0 = 1300 mm",
            "z0 = 1400 mm, beyond the workspace",
            "paper's case 1: r_P = (0, 0, 1000), μ_max = 0.3525",
            "paper's case 2: r_P = (0, -790, 1400), μ_min = 0.2183",
        ];
        let axes = [("wrist centre y0, mm", 1), ("μ, dimensionless", 1)];
        assert_labelled(&svg, "Fig. 10", &legend, &axes);
        // Three marked points, each also in the legend.
        assert_eq!(count(&svg, "circle"), 6);
    }

    #[test]
    fn the_svg_is_drawn_large_and_shown_at_its_nominal_size() {
        let svg = fig10(&fixture().robot).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let root = doc.root_element();
        let width: f64 = root.attribute("width").unwrap().parse().unwrap();
        let view_box: Vec<f64> =
            root.attribute("viewBox").unwrap().split(' ').map(|v| v.parse().unwrap()).collect();
        assert_eq!(view_box[2], 2.0 * width);
    }
}
