//! A joint motion written piece by piece as it is planned: the trajectory's rows, the joint
//! program's blocks and a LinuxCNC playback's stream go to their bodies as they come, and the
//! program's header, which says what the whole motion turned out to be, is written before its
//! body at the end.

use std::io::{self, Read, Write};

use crate::formats::joint_program::{
    JointProgram, PROGRAM_END, push_trajectory_rows, trajectory_header,
};
use crate::formats::push_stream_rows;
use crate::robot::Joints;

/// Which body a write failed on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    /// The trajectory's CSV.
    Trajectory,
    /// The joint program's blocks.
    Program,
    /// A LinuxCNC playback's stream ([`crate::formats::STREAM_FILE`]).
    Stream,
}

/// A failed write of one body.
#[derive(Debug, thiserror::Error)]
#[error("{source}")]
pub struct BodyError {
    /// The body written.
    pub body: Body,
    /// Why it failed.
    pub source: io::Error,
}

/// A joint motion written as it comes to the bodies of its files: the trajectory as CSV
/// (its header first) and the joint program's blocks, numbered on across the pieces. Each
/// piece after the first starts at the sample the piece before ended on ([`Self::write`]'s
/// `carried`); where its blocks are not given, they are merged here, piece by piece.
///
/// ```
/// use trimule::Robot;
/// use trimule::formats::{JointProgram, MotionBodies, ProgramSettings, write_trajectory_csv};
/// use trimule::robot::Joints;
/// let (machine, settings) = (trimule::TriMule::default(), ProgramSettings::default());
/// let program = JointProgram::new(machine.machine(), &settings);
/// let samples: Vec<_> = (0..20).map(|k| (0.01 * f64::from(k), Joints([700.0 + f64::from(k * k), 690.0, 690.0, 0.0, 0.1]))).collect();
/// let mut bodies = MotionBodies::new(program, Some(Vec::new()), Some(Vec::new()))?;
/// bodies.write(&samples[..8], 0, None)?;
/// bodies.write(&samples[7..], 1, None)?;
/// let (trajectory, blocks) = bodies.finish();
/// assert_eq!(trajectory.unwrap(), write_trajectory_csv(machine.machine(), &samples).into_bytes());
/// let mut file = Vec::new();
/// program.write_file(&mut file, &[], &mut &blocks.unwrap()[..])?;
/// assert_eq!(String::from_utf8(file).unwrap(), program.write(&samples, &[]));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct MotionBodies<'a, W> {
    program: JointProgram<'a>,
    trajectory: Option<W>,
    blocks: Option<W>,
    stream: Option<W>,
    numbers: Option<(u64, u64)>,
    start: Option<Joints>,
    /// The text of a piece, reused.
    text: String,
}

impl<'a, W: Write> MotionBodies<'a, W> {
    /// Bodies for the trajectory and the program's blocks, either of them left out; the
    /// trajectory's header is written now.
    ///
    /// # Errors
    /// [`BodyError`] when the header cannot be written.
    pub fn new(
        program: JointProgram<'a>,
        mut trajectory: Option<W>,
        blocks: Option<W>,
    ) -> Result<Self, BodyError> {
        if let Some(out) = &mut trajectory {
            let header = trajectory_header(program.machine());
            out.write_all(header.as_bytes())
                .map_err(|source| BodyError { body: Body::Trajectory, source })?;
        }
        let numbers = program.settings().block_numbers;
        Ok(Self {
            program,
            trajectory,
            blocks,
            stream: None,
            numbers,
            start: None,
            text: String::new(),
        })
    }

    /// The same with a LinuxCNC playback's stream too: every sample's joints, one line each
    /// ([`push_stream_rows`]).
    ///
    /// ```
    /// use trimule::Robot;
    /// use trimule::formats::{JointProgram, MotionBodies, ProgramSettings, push_stream_rows};
    /// use trimule::robot::Joints;
    /// let (machine, settings) = (trimule::TriMule::default(), ProgramSettings::default());
    /// let samples: Vec<_> = (0..5).map(|k| (0.001 * f64::from(k), Joints([700.0 + f64::from(k), 690.0, 690.0, 0.0, 0.1]))).collect();
    /// let mut bodies = MotionBodies::new(JointProgram::new(machine.machine(), &settings), None, None)?.with_stream(Vec::new());
    /// bodies.write(&samples[..3], 0, None)?;
    /// bodies.write(&samples[2..], 1, None)?;
    /// assert_eq!(bodies.start(), Some(samples[0].1));
    /// let mut expected = String::new();
    /// push_stream_rows(&mut expected, &samples);
    /// assert_eq!(bodies.take_stream().unwrap(), expected.into_bytes());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_stream(self, stream: W) -> Self {
        Self { stream: Some(stream), ..self }
    }

    /// Writes the samples of a piece of the motion after its first `carried` (written with
    /// the piece before, where the piece starts), and the program's `blocks` of them
    /// ((first, last) indices into `samples`; merged here when not given).
    ///
    /// # Errors
    /// [`BodyError`] naming the body whose write failed.
    pub fn write(
        &mut self,
        samples: &[(f64, Joints)],
        carried: usize,
        blocks: Option<&[(usize, usize)]>,
    ) -> Result<(), BodyError> {
        if self.start.is_none() {
            self.start = samples.first().map(|(_, j)| *j);
        }
        if let Some(out) = &mut self.stream {
            self.text.clear();
            push_stream_rows(&mut self.text, &samples[carried..]);
            out.write_all(self.text.as_bytes())
                .map_err(|source| BodyError { body: Body::Stream, source })?;
        }
        if let Some(out) = &mut self.trajectory {
            self.text.clear();
            push_trajectory_rows(&mut self.text, &samples[carried..]);
            out.write_all(self.text.as_bytes())
                .map_err(|source| BodyError { body: Body::Trajectory, source })?;
        }
        if let Some(out) = &mut self.blocks {
            let merged;
            let blocks = match blocks {
                Some(blocks) => blocks,
                None => {
                    merged = self.program.blocks(samples);
                    &merged
                }
            };
            self.text.clear();
            self.program.push_blocks(&mut self.text, samples, blocks, &mut self.numbers);
            out.write_all(self.text.as_bytes())
                .map_err(|source| BodyError { body: Body::Program, source })?;
        }
        Ok(())
    }

    /// Where the motion starts: its first sample, once one is written.
    #[must_use]
    pub fn start(&self) -> Option<Joints> {
        self.start
    }

    /// The playback's stream as written, taken out ([`Self::with_stream`]).
    pub fn take_stream(&mut self) -> Option<W> {
        self.stream.take()
    }

    /// The bodies as written: the trajectory, the program's blocks.
    pub fn finish(self) -> (Option<W>, Option<W>) {
        (self.trajectory, self.blocks)
    }
}

impl JointProgram<'_> {
    /// The whole program file: [`JointProgram::start`] with `header`, the blocks of `body`
    /// (as [`MotionBodies`] wrote them), [`PROGRAM_END`].
    ///
    /// # Errors
    /// Those of reading `body` and writing `out`.
    pub fn write_file(
        &self,
        out: &mut impl Write,
        header: &[String],
        body: &mut impl Read,
    ) -> io::Result<()> {
        out.write_all(self.start(header).as_bytes())?;
        io::copy(body, out)?;
        out.write_all(PROGRAM_END.as_bytes())?;
        out.flush()
    }

    /// The header of a program written by trimule: [`written_by`] of `about`, how to read the words (each joint's letter and
    /// name, their units), the blocks' timing and the merge tolerance they keep
    /// (`merged_within`, mm or degrees; the merge tolerance of its settings when `None`), then
    /// the machine's configuration (`configuration`, its TOML), indented.
    ///
    /// ```
    /// use trimule::Robot;
    /// use trimule::formats::{JointProgram, ProgramSettings};
    /// let (machine, settings) = (trimule::Machine::default(), ProgramSettings::default());
    /// let program = JointProgram::new(machine.machine(), &settings);
    /// let header = program.header(&["a part".into()], None, &machine.config().to_toml_string());
    /// assert!(header[0].starts_with("trimule ") && header[0].ends_with(": a part"));
    /// assert_eq!(header[1], "U: q1, V: q2, W: q3 in mm; C: theta4, A: theta5 in degrees");
    /// assert_eq!(header[3], "robot configuration:");
    /// assert_eq!(header[4], "  kind = \"trimule\"");
    /// let asked = settings.merge_tolerance.to_string();
    /// assert!(header[2].contains(&format!("within {asked} mm")));
    /// ```
    #[must_use]
    pub fn header(
        &self,
        about: &[String],
        merged_within: Option<&str>,
        configuration: &str,
    ) -> Vec<String> {
        let asked = self.settings().merge_tolerance.to_string();
        let merged_within = merged_within.unwrap_or(&asked);
        let mut header = written_by(about);
        let words = |range: std::ops::Range<usize>| {
            let joints = &self.machine().joints[range];
            joints
                .iter()
                .map(|j| format!("{}: {}", j.letter, j.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        header.push(format!("{} in mm; {} in degrees", words(0..3), words(3..5)));
        header.push(format!(
            "G93: F = 60 / the block's seconds; samples merged within {merged_within} mm or degrees"
        ));
        header.push("robot configuration:".to_owned());
        header.extend(configuration.lines().filter(|l| !l.is_empty()).map(|l| format!("  {l}")));
        header
    }
}

/// What a file written by trimule says first: `about`'s first line (its title) after the
/// tool's name and version, then its other lines.
///
/// ```
/// let lines = trimule::formats::written_by(&["a part".into(), "its feed".into()]);
/// assert_eq!(lines, [format!("trimule {}: a part", env!("CARGO_PKG_VERSION")), "its feed".into()]);
/// ```
#[must_use]
pub fn written_by(about: &[String]) -> Vec<String> {
    let title = about.first().map_or("", String::as_str);
    let mut lines = vec![format!("trimule {}: {title}", env!("CARGO_PKG_VERSION"))];
    lines.extend(about.iter().skip(1).cloned());
    lines
}
