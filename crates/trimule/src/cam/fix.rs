//! `fix`: every singular domain of a program corrected, as new CAM tool axes at the points
//! whose axes changed.

use crate::cam::{CamError, CamJob, CamSettings};
use crate::formats::{AxisChange, ClProgram};
use crate::path::surface_error;
use crate::robot::{Robot, WorkpieceFrame, cone_angle};

use super::segments::{PathSegment, map_segments, path_segments};

/// What `fix` changed in one stretch of a move.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveFix {
    /// Index of the operation.
    pub operation: usize,
    /// Index of the move in its operation.
    pub move_index: usize,
    /// First line of the stretch.
    pub first_line: u64,
    /// Last line of the stretch.
    pub last_line: u64,
    /// Singular domains found in it.
    pub domains: usize,
    /// The largest rotation of any axis control point, rad.
    pub rotation_used: f64,
    /// Lines whose tool axis changed.
    pub changed_lines: Vec<u64>,
    /// The largest change of a CAM tool axis, rad.
    pub max_axis_change: f64,
    /// The surface error of Eq. 36 for the operation's end mill, mm, when `TLDATA` gives it.
    pub surface_error_mm: Option<f64>,
    /// Points on `CIRCLE` arcs inside the domain, which have no record to change.
    pub generated_points_skipped: usize,
}

/// The corrections of a whole program.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProgramFix {
    /// New CAM axes, in increasing record order, for [`crate::formats::ClsfFile::write`].
    pub changes: Vec<AxisChange>,
    /// Per corrected stretch.
    pub moves: Vec<MoveFix>,
}

pub(super) fn fix_program<R: Robot + Sync>(job: &CamJob<'_, R>) -> Result<ProgramFix, CamError> {
    let CamJob { robot, program, frame, settings, progress } = *job;
    let segments = path_segments(program, frame)?;
    let fixes = map_segments(&segments, progress, |segment| {
        fix_segment(robot, program, frame, settings, segment)
    });
    let mut fix = ProgramFix::default();
    for result in fixes {
        if let Some((record, changes)) = result? {
            fix.moves.push(record);
            fix.changes.extend(changes);
        }
    }
    fix.changes.sort_by_key(|c| c.record);
    Ok(fix)
}

/// The correction of one stretch and its new CAM axes; `None` when it has no singular
/// domain.
fn fix_segment<R: Robot>(
    robot: &R,
    program: &ClProgram,
    frame: &WorkpieceFrame,
    settings: &CamSettings,
    segment: &PathSegment,
) -> Result<Option<(MoveFix, Vec<AxisChange>)>, CamError> {
    let Some(path) = segment.tool_path()? else { return Ok(None) };
    let correction = segment.correct(robot, &path, settings)?;
    if correction.rotations.is_empty() {
        return Ok(None);
    }
    let corrected = &correction.path;
    let knots = corrected.axis_spline().knots();
    let degree = corrected.axis_spline().degree();
    let last = corrected.axis_spline().control_points().len() - 1;
    let supports: Vec<(f64, f64, bool)> = correction
        .rotations
        .iter()
        .map(|r| {
            let (lo, hi) = (*r.span.control_points.start(), *r.span.control_points.end());
            (knots[lo], knots[hi + degree + 1], hi == last)
        })
        .collect();
    let mut record = MoveFix {
        operation: segment.operation,
        move_index: segment.move_index,
        first_line: segment.first_line,
        last_line: segment.last_line,
        domains: correction.domains.len(),
        rotation_used: correction.rotation_used(),
        changed_lines: Vec::new(),
        max_axis_change: 0.0,
        surface_error_mm: program.operations[segment.operation]
            .tool_radius()
            .map(|r| surface_error(r, correction.rotation_used())),
        generated_points_skipped: 0,
    };
    let mut changes = Vec::new();
    for (k, &u) in corrected.params().iter().enumerate() {
        // The support is [start, end), and the last control point also reaches u = 1.
        let inside = supports
            .iter()
            .any(|&(start, end, at_end)| u >= start && (u < end || (at_end && u <= end)));
        if !inside {
            continue;
        }
        let point = &program.points[segment.points[k]];
        if point.generated {
            record.generated_points_skipped += 1;
            continue;
        }
        let pose = corrected.pose_at(u).map_err(|e| segment.path_error(e))?;
        let axis = frame.cam_axis(&pose.axis().into_inner());
        let old = nalgebra::Unit::new_normalize(point.axis);
        record.max_axis_change =
            record.max_axis_change.max(cone_angle(&nalgebra::Unit::new_normalize(axis), &old));
        record.changed_lines.push(point.line);
        changes.push(AxisChange { record: point.record, axis });
    }
    Ok(Some((record, changes)))
}
