mod correction;
mod domain;
mod paper_case;
mod toolpath;
mod workpiece;

pub use correction::{
    AxisRotation, Correction, CorrectionMethod, CorrectionSettings, RotationAxisRule, correct_path,
    find_singular_domains, surface_error,
};
pub use domain::{KnotSpan, SingularDomain, covering_knot_span, singular_domains};
pub use paper_case::{PAPER_FIGURES, PaperCase, PaperFigures};
pub use toolpath::{PATH_DEGREE, PathSample, ToolPath};
pub use workpiece::WorkpieceFrame;
