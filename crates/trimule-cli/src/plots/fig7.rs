//! Fig. 7: the cone angle `eps` along the path near a singular domain, before and after the
//! correction, with `mu` (Eq. 26) and with `mu = 0` (reference [8]).

use trimule::path::PathSample;

use super::chart::{Figure, PALETTE, Panel, Series};

/// The sampled paths Fig. 7 compares.
pub(crate) struct ConeAngles<'a> {
    pub(crate) before: &'a [PathSample],
    pub(crate) with_mu: &'a [PathSample],
    pub(crate) without_mu: &'a [PathSample],
    /// `[eps]`, rad.
    pub(crate) threshold: f64,
}

/// Fig. 7 as SVG, over the path parameters `u_window`.
pub(crate) fn fig7(angles: &ConeAngles<'_>, u_window: (f64, f64)) -> miette::Result<String> {
    let mrad = |samples: &[PathSample]| -> Vec<(f64, f64)> {
        samples.iter().map(|s| (s.u, 1e3 * s.eps)).collect()
    };
    let threshold = 1e3 * angles.threshold;
    let series = vec![
        Series::line("ε, original path", PALETTE[1], mrad(angles.before)),
        Series::line("ε_new, with μ (Eq. 26)", PALETTE[0], mrad(angles.with_mu)),
        Series::line("ε_new, μ = 0 (ref. [8])", PALETTE[2], mrad(angles.without_mu)),
        Series::dashed(
            format!("threshold [ε] = {threshold} mrad"),
            PALETTE[6],
            vec![(u_window.0, threshold), (u_window.1, threshold)],
        ),
    ];
    Figure {
        title: "Fig. 7: ε and ε_new against u* near the singular domain".into(),
        panels: vec![
            Panel::new(
                "angle between the tool axis and the singular axis",
                "path parameter u* (dimensionless)",
                "ε, mrad",
                series,
            )
            .x_window(u_window.0, u_window.1),
        ],
        columns: 1,
        panel_size: (900, 460),
    }
    .render()
}
