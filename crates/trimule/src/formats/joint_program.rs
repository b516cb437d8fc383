//! Joint programs (G01 blocks of U V W C A) and joint trajectories as CSV, written and read
//! back.

use std::fmt::Write as _;

use crate::formats::ParseError;
use crate::robot::Joints;

/// How a joint program is written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProgramSettings {
    /// The address letters of `q1, q2, q3, theta4, theta5`; `U V W C A` by default (the legs
    /// are linear axes but not Cartesian ones, so not X Y Z).
    pub words: [String; 5],
    /// Block numbers `N<start>`, `N<start + step>`, ..., or none.
    pub block_numbers: Option<(u64, u64)>,
    /// Decimals of leg lengths (mm); 4 by default, 0.1 um.
    pub leg_decimals: usize,
    /// Decimals of wrist angles (degrees); 5 by default, about 0.2 urad.
    pub angle_decimals: usize,
    /// Comment lines for the header: the tool's version, the robot configuration, the sample
    /// period. Parentheses in them are replaced so they cannot end the comment.
    pub header: Vec<String>,
}

impl Default for ProgramSettings {
    fn default() -> Self {
        Self {
            words: ["U", "V", "W", "C", "A"].map(String::from),
            block_numbers: Some((10, 10)),
            leg_decimals: 4,
            angle_decimals: 5,
            header: Vec::new(),
        }
    }
}

/// A joint NC program: `%`, the header as comments, `G90 G21` (absolute, mm), one `G01`
/// block per sample with the legs in mm and the wrist in degrees, `M30`, `%`. Each block is
/// one controller period; the period belongs in the header.
///
/// ```
/// use trimule::formats::{ProgramSettings, write_joint_program};
/// use trimule::robot::Joints;
/// let joints = [Joints { q1: 700.0, q2: 690.5, q3: 690.5, theta4: std::f64::consts::FRAC_PI_2, theta5: -0.1 }];
/// let program = write_joint_program(&joints, &ProgramSettings::default());
/// assert!(program.contains("N10 G01 U700.0000 V690.5000 W690.5000 C90.00000 A-5.72958\n"));
/// ```
#[must_use]
pub fn write_joint_program(joints: &[Joints], settings: &ProgramSettings) -> String {
    let mut out = String::with_capacity(64 * (joints.len() + settings.header.len() + 4));
    out.push_str("%\n");
    for line in &settings.header {
        let clean: String = line
            .chars()
            .map(|c| match c {
                '(' => '[',
                ')' => ']',
                c if c.is_control() => ' ',
                c => c,
            })
            .collect();
        let _ = writeln!(out, "({clean})");
    }
    out.push_str("G90 G21\n");
    let w = &settings.words;
    let (ld, ad) = (settings.leg_decimals, settings.angle_decimals);
    let mut number = settings.block_numbers;
    for j in joints {
        if let Some((n, step)) = number.as_mut() {
            let _ = write!(out, "N{n} ");
            *n += *step;
        }
        let _ = writeln!(
            out,
            "G01 {}{:.ld$} {}{:.ld$} {}{:.ld$} {}{:.ad$} {}{:.ad$}",
            w[0],
            j.q1,
            w[1],
            j.q2,
            w[2],
            j.q3,
            w[3],
            j.theta4.to_degrees(),
            w[4],
            j.theta5.to_degrees(),
        );
    }
    out.push_str("M30\n%\n");
    out
}

/// Reads back a joint program written by [`write_joint_program`] with the same address
/// words: every `G01` block's five values, wrist angles back in radians.
///
/// # Errors
/// [`ParseError`] naming the line of a block with a missing, repeated or unreadable word.
///
/// ```
/// use trimule::formats::{ProgramSettings, parse_joint_program, write_joint_program};
/// use trimule::robot::Joints;
/// let joints = [Joints { q1: 700.0, q2: 690.5, q3: 690.5, theta4: 1.0, theta5: -0.1 }];
/// let settings = ProgramSettings::default();
/// let back = parse_joint_program(&write_joint_program(&joints, &settings), &settings.words)?;
/// assert!((back[0].theta4 - 1.0).abs() < 1e-6);
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
pub fn parse_joint_program(text: &str, words: &[String; 5]) -> Result<Vec<Joints>, ParseError> {
    let mut joints = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index as u64 + 1;
        let code = raw.split('(').next().unwrap_or_default().trim();
        let mut fields = code.split_whitespace().peekable();
        if fields.peek().is_some_and(|f| f.starts_with('N')) {
            fields.next();
        }
        if fields.next() != Some("G01") {
            continue;
        }
        let mut values = [None; 5];
        for field in fields {
            let Some(k) = words.iter().position(|w| field.starts_with(w.as_str())) else {
                return Err(ParseError::at(line, field, "unknown address word"));
            };
            let number = &field[words[k].len()..];
            let value: f64 =
                number.parse().ok().filter(|v: &f64| v.is_finite()).ok_or_else(|| {
                    ParseError::at(
                        line,
                        words[k].clone(),
                        format!("expected a number, found \"{number}\""),
                    )
                })?;
            if values[k].replace(value).is_some() {
                return Err(ParseError::at(line, words[k].clone(), "word given twice"));
            }
        }
        let mut q = [0.0; 5];
        for k in 0..5 {
            q[k] = values[k].ok_or_else(|| {
                ParseError::at(line, words[k].clone(), "word missing from the block")
            })?;
        }
        joints.push(Joints {
            q1: q[0],
            q2: q[1],
            q3: q[2],
            theta4: q[3].to_radians(),
            theta5: q[4].to_radians(),
        });
    }
    Ok(joints)
}

/// A sampled joint trajectory as CSV: `t,q1,q2,q3,theta4,theta5` (s, mm, rad), full precision.
///
/// ```
/// use trimule::formats::write_trajectory_csv;
/// use trimule::robot::Joints;
/// let csv = write_trajectory_csv(&[(0.0, Joints::default())]);
/// assert_eq!(csv, "t,q1,q2,q3,theta4,theta5\n0,0,0,0,0,0\n");
/// ```
#[must_use]
pub fn write_trajectory_csv(samples: &[(f64, Joints)]) -> String {
    let mut out = String::from("t,q1,q2,q3,theta4,theta5\n");
    for (t, j) in samples {
        let _ = writeln!(out, "{t},{},{},{},{},{}", j.q1, j.q2, j.q3, j.theta4, j.theta5);
    }
    out
}
