//! Read-only NumPy views of a simulation's live buffers, and copies of small arrays.
//!
//! A view's base object is the Python `Simulation` that owns the buffer, so the buffer lives
//! as long as any view of it. The buffers a view reads are allocated once, when the simulator
//! is built, and never reallocated ([`deforma::Vec3s`], the height map's arrays): stepping
//! writes them in place, so a view always shows the live state and never dangles.

use numpy::ndarray::{ArrayView2, ShapeBuilder};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// A read-only `(rows, 3)` float64 view of the first `rows` vectors of `v` (axis-major: element
/// `[i, a]` is `v[a][i]`, strides of 1 and `v.len()` elements), owned by `owner`.
///
/// # Safety
/// `v`'s buffer must stay allocated, unmoved, while `owner` lives: `owner` must own it and
/// never reallocate it.
pub unsafe fn rows3<'py>(
    v: &deforma::Vec3s,
    rows: usize,
    owner: Bound<'py, PyAny>,
) -> Bound<'py, PyArray2<f64>> {
    assert!(rows <= v.len(), "a view of {rows} rows of {}", v.len());
    let shape = (rows, 3).strides((1, v.len()));
    // SAFETY: the buffer holds 3 * v.len() values; every index (i < rows, a < 3) of this shape
    // and these strides lands on i + a * v.len() < 3 * v.len().
    let view = unsafe { ArrayView2::from_shape_ptr(shape, v.as_slice().as_ptr()) };
    // SAFETY: the caller guarantees the buffer outlives `owner`, the array's base object.
    let array = unsafe { PyArray2::borrow_from_array(&view, owner) };
    read_only(array)
}

/// A read-only `(rows, cols)` float64 view of `data` (row-major), owned by `owner`.
///
/// # Safety
/// As [`rows3`]: `owner` owns `data` and never reallocates it.
pub unsafe fn grid<'py>(
    data: &[f64],
    rows: usize,
    cols: usize,
    owner: Bound<'py, PyAny>,
) -> Bound<'py, PyArray2<f64>> {
    assert_eq!(data.len(), rows * cols, "a {rows} x {cols} view");
    let view = ArrayView2::from_shape((rows, cols), data).expect("the shape fits the data");
    // SAFETY: the caller guarantees the buffer outlives `owner`, the array's base object.
    let array = unsafe { PyArray2::borrow_from_array(&view, owner) };
    read_only(array)
}

/// A read-only float64 copy of a short vector (a ball's position).
pub fn small<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    read_only(PyArray1::from_slice(py, v))
}

/// A read-only bool array (a snapshot, owned by NumPy).
pub fn bools<'py>(py: Python<'py>, v: Vec<bool>) -> Bound<'py, PyArray1<bool>> {
    read_only(PyArray1::from_vec(py, v))
}

/// A view with NumPy's WRITEABLE flag cleared. NumPy refuses to set it again on a view whose
/// base is not a writeable buffer (a `Simulation` is none).
pub fn read_only<'py, T: numpy::Element, D: numpy::ndarray::Dimension>(
    a: Bound<'py, numpy::PyArray<T, D>>,
) -> Bound<'py, numpy::PyArray<T, D>> {
    let a2 = a.clone();
    if let Ok(rw) = a2.try_readwrite() {
        drop(rw.make_nonwriteable());
    }
    a
}
