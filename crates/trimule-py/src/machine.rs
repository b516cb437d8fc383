//! `trimule.Machine`: a machine of any kind, from its configuration; its batch inverse and
//! forward kinematics on NumPy arrays, with the GIL released while they run.

use numpy::PyArrayMethods as _;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use trimule::Robot as _;
use trimule::robot::{BatchError, PoseRows, forward_columns, forward_table, inverse_rows};

use crate::arrays;
use crate::errors::{Place, input_error};
use crate::files::{Source, read_text, source_of};
use crate::json::to_python;

/// A machine trimule knows: the paper's TriMule (``kind = "trimule"``) or a five-axis mill
/// with a tilting rotary table (``table-ac``, ``table-bc``), built from its TOML
/// configuration.
///
/// ``Machine.default()`` is the paper's TriMule; ``Machine.from_toml(path_or_text)`` reads a
/// configuration of any kind (``trimule config init --kind KIND`` writes an annotated one).
#[pyclass(name = "Machine", module = "trimule", frozen)]
pub(crate) struct Machine {
    pub(crate) inner: trimule::Machine,
}

#[pymethods]
impl Machine {
    /// The paper's TriMule, as ``trimule`` uses it without ``--robot``.
    #[staticmethod]
    fn default() -> Self {
        Self { inner: trimule::Machine::default() }
    }

    /// The machine a TOML configuration names by its ``kind`` (``trimule`` when absent).
    ///
    /// ``path_or_text`` is a path (``str`` or ``os.PathLike``) of the file, or the TOML text
    /// itself: a ``str`` that holds a line break or an ``=`` is read as TOML. A configuration
    /// that does not read raises ``trimule.InputError`` naming the file; a file that cannot be
    /// read, ``OSError``.
    #[staticmethod]
    fn from_toml(path_or_text: &Bound<'_, PyAny>) -> PyResult<Self> {
        let py = path_or_text.py();
        let (path, text) = match source_of(path_or_text)? {
            Source::Text(text) => (None, text),
            Source::Path(path) => {
                let text = read_text(&path)?;
                (Some(path.display().to_string()), text)
            }
        };
        trimule::Machine::from_toml_str(&text).map(|inner| Self { inner }).map_err(|e| {
            let message = match &path {
                Some(p) => format!("{p}: {e}"),
                None => format!("the robot configuration: {e}"),
            };
            input_error(py, message, Place { path, ..Place::default() })
        })
    }

    /// The configuration as a ``dict``, keyed as its TOML file is.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.config().to_json())
    }

    /// The configuration's ``kind``: ``"trimule"``, ``"table-ac"`` or ``"table-bc"``.
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.machine().kind
    }

    /// The machine's name for people: ``"TriMule"``.
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.machine().name
    }

    /// The five joints' names, in order: the columns ``fk`` takes (``q1, q2, q3, theta4,
    /// theta5`` for the TriMule).
    #[getter]
    fn joints(&self) -> Vec<&'static str> {
        self.inner.machine().names().to_vec()
    }

    /// The configuration as TOML text, as ``trimule config show`` prints it.
    fn to_toml(&self) -> String {
        self.inner.config().to_toml_string()
    }

    /// Inverse kinematics of every pose: ``poses`` is a ``float64`` array of shape ``(n, 6)``,
    /// ``x, y, z`` (tool tip, mm) and ``wx, wy, wz`` (tool axis from spindle to tip, any
    /// non-zero length) in the robot frame. Returns a ``dict`` of ``(n,)`` arrays named as
    /// ``trimule ik``'s columns (the TriMule's ``q1, q2, q3, q4, theta1, theta2, theta4,
    /// theta5, eps, mu``), bit for bit what ``trimule ik --format npy`` writes.
    ///
    /// A pose without inverse kinematics within the stroke raises ``trimule.InputError`` with
    /// its ``row`` (the first such). The GIL is released while the batch runs on every core,
    /// reading a C-ordered array's rows as they lie (any other layout is copied into one
    /// first) and writing the arrays it returns in place. The arrays are the rows of one
    /// ``(10, n)`` block (their ``base``): a column kept alone keeps the block alive, so
    /// ``.copy()`` it to let the rest go.
    fn ik<'py>(&self, poses: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let py = poses.py();
        let machine = &self.inner;
        let table = arrays::table(poses, "poses", 6)?;
        let rows = arrays::rows(table.as_array());
        let rows = PoseRows::new(&rows).expect("six values a row");
        let names = machine.inverse_columns();
        let block = arrays::block(py, names.len(), rows.len());
        let solved = {
            let mut writer = block.readwrite();
            let mut columns = arrays::block_columns(&mut writer);
            py.detach(|| inverse_rows(machine, rows, &mut columns))
        };
        match solved {
            Ok(()) => arrays::dict_of_block(py, &names, &block),
            Err(e) => Err(row_error(py, &e)),
        }
    }

    /// Forward kinematics of every row: ``joints`` is a ``float64`` array of shape ``(n, 5)``
    /// in the order of ``Machine.joints`` (mm and rad). Each row is solved by Newton's method
    /// from the passive joints of the row before, the first from the home configuration, as
    /// ``trimule fk`` does. Returns a ``dict`` of ``(n,)`` arrays: ``x, y, z, wx, wy, wz``,
    /// the passive joints (the TriMule's ``theta1, theta2, q4``) and ``iterations``.
    ///
    /// A row with a leg outside its stroke, or that does not converge, raises
    /// ``trimule.InputError`` with its ``row``. The GIL is released while it runs.
    fn fk<'py>(&self, joints: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let machine = &self.inner;
        batch(joints, "joints", 5, &forward_columns(machine), |columns, out| {
            let mut seed = machine.home();
            forward_table(machine, std::array::from_fn(|c| columns[c].as_slice()), &mut seed, out)
        })
    }

    fn __repr__(&self) -> String {
        let spec = self.inner.machine();
        format!("<trimule.Machine {} (kind = {:?})>", spec.name, spec.kind)
    }
}

/// A batch on the `(n, width)` array `array` (named `name` in its errors), with the GIL
/// released: `solve` fills one column per name of `names` from the array's columns; a row it
/// fails on is an `InputError` with its `row`.
fn batch<'py>(
    array: &Bound<'py, PyAny>,
    name: &str,
    width: usize,
    names: &[&str],
    solve: impl FnOnce(&[Vec<f64>], &mut Vec<Vec<f64>>) -> Result<(), BatchError> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let py = array.py();
    let table = arrays::table(array, name, width)?;
    let view = table.as_array();
    let solved = py.detach(|| {
        let mut out = Vec::new();
        solve(&arrays::columns(view), &mut out).map(|()| out)
    });
    match solved {
        Ok(out) => arrays::dict_of(py, names, out),
        Err(e) => Err(row_error(py, &e)),
    }
}

/// A batch's failing row as an `InputError` with its `row`.
fn row_error(py: Python<'_>, e: &BatchError) -> PyErr {
    input_error(py, e.to_string(), Place::row(e.index))
}

/// The machine an argument names (`robot=`): a `Machine`, a configuration's path or text,
/// or the paper's TriMule for `None`.
pub(crate) fn machine_of(robot: Option<&Bound<'_, PyAny>>) -> PyResult<trimule::Machine> {
    match robot {
        None => Ok(trimule::Machine::default()),
        Some(robot) if robot.is_none() => Ok(trimule::Machine::default()),
        Some(robot) => match robot.cast::<Machine>() {
            Ok(machine) => Ok(machine.get().inner.clone()),
            Err(_) if robot.is_instance_of::<PyString>() || robot.hasattr("__fspath__")? => {
                Machine::from_toml(robot).map(|m| m.inner)
            }
            Err(_) => Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "robot must be a trimule.Machine, a configuration's path or its TOML text, not {}",
                robot.get_type().name()?
            ))),
        },
    }
}
