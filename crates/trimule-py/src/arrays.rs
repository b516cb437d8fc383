//! NumPy arrays in and out: a table of `float64` rows checked for its type, dtype and shape
//! (a clear `TypeError` or `ValueError`, never a crash), read in any layout (C or Fortran
//! order, strided views); results as a `dict` of one-dimensional arrays, either NumPy's own
//! that the library writes in place or ones that take over the library's columns without a
//! copy.

use std::borrow::Cow;

use numpy::ndarray::ArrayView2;
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods as _, PyArrayMethods as _, PyReadonlyArray2,
    PyReadwriteArray2, PyUntypedArray, PyUntypedArrayMethods as _,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// `array` as a read-only `(n, width)` table of `float64`; `name` names it in the errors.
pub(crate) fn table<'py>(
    array: &Bound<'py, PyAny>,
    name: &str,
    width: usize,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let wanted = || format!("{name} must be a NumPy array of float64 with shape (n, {width})");
    let Ok(untyped) = array.cast::<PyUntypedArray>() else {
        let found = array.get_type().name()?;
        return Err(PyTypeError::new_err(format!(
            "{}, not {found} (numpy.asarray({name}, dtype=numpy.float64) makes one)",
            wanted()
        )));
    };
    let shape = untyped.shape();
    if shape.len() != 2 || shape[1] != width {
        let shape: Vec<String> = shape.iter().map(usize::to_string).collect();
        let shape = if shape.len() == 1 {
            format!("({},)", shape[0])
        } else {
            format!("({})", shape.join(", "))
        };
        return Err(PyValueError::new_err(format!("{}, not shape {shape}", wanted())));
    }
    let Ok(typed) = array.cast::<PyArray2<f64>>() else {
        let dtype = untyped.dtype();
        // A float64 of the other byte order is float64 too, but not one the batch reads.
        let swapped = dtype.kind() == b'f' && dtype.itemsize() == 8;
        let order = if swapped { " in the machine's byte order" } else { "" };
        return Err(PyTypeError::new_err(format!(
            "{}{order}, not dtype {} (.astype(numpy.float64) converts it)",
            wanted(),
            dtype.str()?
        )));
    };
    typed.try_readonly().map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
}

/// The columns of a table, each its own vector: rows of a C-ordered array are split in
/// chunks of rows side by side on every thread (into zeroed memory from the allocator, so
/// that each new page is first touched by the thread that fills it: one thread splitting a
/// million poses took as long as the batch that solves them), any other layout is read
/// column by column.
pub(crate) fn columns(view: ArrayView2<'_, f64>) -> Vec<Vec<f64>> {
    const CHUNK: usize = 1 << 14;
    let (rows, width) = view.dim();
    match view.as_slice() {
        Some(flat) if width > 0 => {
            let mut columns = vec![vec![0.0; rows]; width];
            let mut chunks: Vec<Vec<&mut [f64]>> =
                (0..rows.div_ceil(CHUNK)).map(|_| Vec::with_capacity(width)).collect();
            for column in &mut columns {
                for (chunk, piece) in chunks.iter_mut().zip(column.chunks_mut(CHUNK)) {
                    chunk.push(piece);
                }
            }
            chunks.into_par_iter().zip(flat.par_chunks(CHUNK * width)).for_each(
                |(mut pieces, flat)| {
                    for (i, row) in flat.chunks_exact(width).enumerate() {
                        for (piece, &v) in pieces.iter_mut().zip(row) {
                            piece[i] = v;
                        }
                    }
                },
            );
            columns
        }
        _ => (0..width).map(|c| view.column(c).to_vec()).collect(),
    }
}

/// The rows of a table one after the other: a C-ordered array's memory as it lies, any other
/// layout copied into that order.
pub(crate) fn rows<'a>(view: ArrayView2<'a, f64>) -> Cow<'a, [f64]> {
    match view.to_slice() {
        Some(flat) => Cow::Borrowed(flat),
        None => Cow::Owned(view.iter().copied().collect()),
    }
}

/// A new zeroed `(count, n)` block of `float64` from NumPy's allocator, whose rows
/// [`block_columns`] hands to the library and [`dict_of_block`] returns. One allocation
/// rather than `count`: NumPy asks the kernel for huge pages for it, which the batch then
/// faults in 2 MiB at a time over nearly all of it (ten `(n,)` arrays leave more of their
/// ends to 4 KiB pages, and a `Vec`'s are all 4 KiB ones; faulting in a million poses'
/// columns that way took as long as solving the poses), and one free when it goes.
pub(crate) fn block(py: Python<'_>, count: usize, n: usize) -> Bound<'_, PyArray2<f64>> {
    PyArray2::zeros(py, [count, n], false)
}

/// The rows of a [`block`], as slices to write.
pub(crate) fn block_columns<'a>(writer: &'a mut PyReadwriteArray2<'_, f64>) -> Vec<&'a mut [f64]> {
    let (count, n) = writer.as_array().dim();
    let mut rest = writer.as_slice_mut().expect("a new array is contiguous");
    (0..count)
        .map(|_| {
            let (row, tail) = std::mem::take(&mut rest).split_at_mut(n);
            rest = tail;
            row
        })
        .collect()
}

/// The rows of a [`block`] as a `dict` of one-dimensional views of it, keyed by `names` in
/// order.
pub(crate) fn dict_of_block<'py>(
    py: Python<'py>,
    names: &[&str],
    block: &Bound<'py, PyArray2<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (row, name) in names.iter().enumerate() {
        dict.set_item(name, block.get_item(row)?)?;
    }
    Ok(dict)
}

/// The columns as a `dict` of one-dimensional `float64` arrays that take them over, keyed by
/// `names` in order.
pub(crate) fn dict_of<'py>(
    py: Python<'py>,
    names: &[&str],
    columns: Vec<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, column) in names.iter().zip(columns) {
        dict.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(dict)
}
