//! The evaluators over numpy arrays: the inputs broadcast to one shape
//! (numpy's rules), evaluated in [`LANES`]-sized batches without the GIL,
//! block by block in parallel above [`PARALLEL_MIN`] samples. Contiguous
//! inputs of the full shape are read in place; outputs are handed to
//! numpy without a copy.

use std::borrow::Cow;

use numpy::ndarray::{ArrayD, ArrayViewD, Dimension, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rayon::prelude::*;

use door::dynamics::{Base, DoorState, Kernel, LANES};

use crate::guard::value_error;

/// An input: anything numpy can turn into a float array.
pub type ArrayIn<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;
/// An input's name, its array and its per-sample size (0: one number per
/// sample; k: the last axis holds k numbers).
pub type Input<'a> = (&'a str, ArrayViewD<'a, f64>, usize);
/// Outputs: a shape and its numbers, row-major.
pub type Out = Vec<(Vec<usize>, Vec<f64>)>;

/// Samples per parallel block (a multiple of [`LANES`]).
const BLOCK: usize = 4096;
/// Fewer samples than this run on the calling thread alone.
pub const PARALLEL_MIN: usize = 4 * BLOCK;

/// Inputs broadcast to one sample shape, each flattened row-major.
struct Broadcast<'a> {
    shape: Vec<usize>,
    n: usize,
    data: Vec<Cow<'a, [f64]>>,
}

fn shape_text(s: &[usize]) -> String {
    match s {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Broadcasts the inputs' sample shapes (numpy's rules) and flattens each.
fn broadcast<'a>(what: &str, inputs: &[Input<'a>]) -> PyResult<Broadcast<'a>> {
    let mut leads = Vec::with_capacity(inputs.len());
    for (name, a, k) in inputs {
        let s = a.shape();
        if *k > 0 && s.last() != Some(k) {
            return Err(value_error(format!(
                "{what}: {name} has shape {}; need (..., {k})",
                shape_text(s)
            )));
        }
        leads.push(&s[..s.len() - usize::from(*k > 0)]);
    }
    let ndim = leads.iter().map(|l| l.len()).max().unwrap_or(0);
    let mut shape = vec![1usize; ndim];
    for lead in &leads {
        for (axis, &d) in lead.iter().rev().enumerate() {
            let slot = &mut shape[ndim - 1 - axis];
            if *slot == 1 {
                *slot = d;
            } else if d != 1 && d != *slot {
                let listed: Vec<String> = inputs
                    .iter()
                    .map(|(name, a, _)| format!("{name} {}", shape_text(a.shape())))
                    .collect();
                return Err(value_error(format!(
                    "{what}: the shapes of {} do not broadcast to one shape (numpy's rules: \
                     equal sizes or 1, axis by axis from the last)",
                    listed.join(", ")
                )));
            }
        }
    }
    // A NaN or an infinity in gives no number out: refuse it, naming where.
    for (name, a, _) in inputs {
        if let Some((at, v)) = a.indexed_iter().find(|(_, v)| !v.is_finite()) {
            return Err(value_error(format!(
                "{what}: {name} is {v} at index {}; need finite numbers",
                shape_text(at.slice())
            )));
        }
    }
    let n = shape.iter().product();
    let data = inputs
        .iter()
        .map(|(_, a, k)| {
            let mut full = shape.clone();
            if *k > 0 {
                full.push(*k);
            }
            if a.shape() == full.as_slice() {
                if let Some(s) = a.to_slice() {
                    return Cow::Borrowed(s);
                }
            }
            // Checked above, so this broadcast exists.
            let b = a.broadcast(IxDyn(&full)).expect("broadcastable");
            Cow::Owned(b.iter().copied().collect())
        })
        .collect();
    Ok(Broadcast { shape, n, data })
}

/// Output buffers of `widths[k]` numbers per sample, filled by
/// `fill(start, buffers)` for each block of samples from `start`, in
/// parallel when there are many.
fn fill_blocks(
    n: usize,
    widths: &[usize],
    fill: impl Fn(usize, &mut [&mut [f64]]) + Sync,
) -> Vec<Vec<f64>> {
    let mut outs: Vec<Vec<f64>> = widths.iter().map(|w| vec![0.0; w * n]).collect();
    let mut blocks: Vec<(usize, Vec<&mut [f64]>)> = (0..n.div_ceil(BLOCK))
        .map(|b| (b * BLOCK, Vec::new()))
        .collect();
    for (o, w) in outs.iter_mut().zip(widths) {
        if *w == 0 {
            continue;
        }
        for (b, chunk) in o.chunks_mut(w * BLOCK).enumerate() {
            blocks[b].1.push(chunk);
        }
    }
    if n >= PARALLEL_MIN {
        blocks
            .into_par_iter()
            .for_each(|(start, mut bufs)| fill(start, &mut bufs));
    } else {
        for (start, mut bufs) in blocks {
            fill(start, &mut bufs);
        }
    }
    outs
}

/// `sample shape + trailing` for each output.
fn shaped(shape: &[usize], trailing: &[&[usize]], data: Vec<Vec<f64>>) -> Out {
    trailing
        .iter()
        .zip(data)
        .map(|(t, v)| {
            let mut s = shape.to_vec();
            s.extend_from_slice(t);
            (s, v)
        })
        .collect()
}

/// τ and F at every broadcast state, [`LANES`] at a time.
pub fn torque_force<K: Kernel>(k: &K, base: Base, inputs: &[Input<'_>]) -> PyResult<Out> {
    let b = broadcast("torque_force", inputs)?;
    let (phi, phi_d, phi_dd) = (&b.data[0], &b.data[1], &b.data[2]);
    let outs = fill_blocks(b.n, &[2, 2], |start, bufs| {
        let len = bufs[0].len() / 2;
        for group in (0..len).step_by(LANES) {
            let m = LANES.min(len - group);
            // The tail's unused lanes repeat its last state.
            let states: [DoorState; LANES] = std::array::from_fn(|l| {
                let i = start + group + l.min(m - 1);
                [phi[i], phi_d[i], phi_dd[i]]
            });
            let r = k.torque_force_states(&states, &base);
            for (l, s) in r.iter().take(m).enumerate() {
                let o = 2 * (group + l);
                bufs[0][o..o + 2].copy_from_slice(&s.tau);
                bufs[1][o..o + 2].copy_from_slice(&s.force);
            }
        }
    });
    Ok(shaped(&b.shape, &[&[2], &[2]], outs))
}

/// τ, ∂τ, F and ∂F with respect to [φ, φ̇, φ̈, x_b, y_b] at every state.
pub fn torque_grad<K: Kernel>(k: &K, base: Base, inputs: &[Input<'_>]) -> PyResult<Out> {
    let b = broadcast("torque_grad", inputs)?;
    let (phi, phi_d, phi_dd) = (&b.data[0], &b.data[1], &b.data[2]);
    let outs = fill_blocks(b.n, &[2, 10, 2, 10], |start, bufs| {
        for l in 0..bufs[0].len() / 2 {
            let i = start + l;
            let g = k.sample_grad(&[phi[i], phi_d[i], phi_dd[i]], &base);
            bufs[0][2 * l..2 * l + 2].copy_from_slice(&g.value.tau);
            bufs[1][10 * l..10 * l + 10].copy_from_slice(g.d_tau.as_flattened());
            bufs[2][2 * l..2 * l + 2].copy_from_slice(&g.value.force);
            bufs[3][10 * l..10 * l + 10].copy_from_slice(g.d_force.as_flattened());
        }
    });
    Ok(shaped(&b.shape, &[&[2], &[2, 5], &[2], &[2, 5]], outs))
}

/// One output of shape `sample shape + trailing` from `f(inputs, out)`,
/// where `inputs` are every input's numbers of one sample, in order.
pub fn mechanics(
    what: &str,
    inputs: &[Input<'_>],
    trailing: &[usize],
    f: impl Fn(&[f64], &mut [f64]) + Sync,
) -> PyResult<Out> {
    let b = broadcast(what, inputs)?;
    let width: usize = trailing.iter().product();
    let sizes: Vec<usize> = inputs.iter().map(|(_, _, k)| (*k).max(1)).collect();
    let outs = fill_blocks(b.n, &[width], |start, bufs| {
        let mut x = Vec::with_capacity(sizes.iter().sum());
        for l in 0..bufs[0].len() / width.max(1) {
            let i = start + l;
            x.clear();
            for (d, k) in b.data.iter().zip(&sizes) {
                x.extend_from_slice(&d[k * i..k * (i + 1)]);
            }
            f(&x, &mut bufs[0][width * l..width * (l + 1)]);
        }
    });
    Ok(shaped(&b.shape, &[trailing], outs))
}

fn to_numpy<'py>(py: Python<'py>, (shape, v): (Vec<usize>, Vec<f64>)) -> Bound<'py, PyAny> {
    ArrayD::from_shape_vec(IxDyn(&shape), v)
        .expect("the shape holds the numbers")
        .into_pyarray(py)
        .into_any()
}

/// The first output as a numpy array.
pub fn single(py: Python<'_>, out: Out) -> PyResult<Bound<'_, PyAny>> {
    let first = out.into_iter().next().expect("one output");
    Ok(to_numpy(py, first))
}

/// Two outputs as numpy arrays.
pub fn pair(py: Python<'_>, out: Out) -> PyResult<(Bound<'_, PyAny>, Bound<'_, PyAny>)> {
    let mut it = out.into_iter().map(|o| to_numpy(py, o));
    match (it.next(), it.next()) {
        (Some(a), Some(b)) => Ok((a, b)),
        _ => unreachable!("two outputs"),
    }
}

/// Every output as a tuple of numpy arrays.
pub fn tuple(py: Python<'_>, out: Out) -> PyResult<Bound<'_, PyTuple>> {
    PyTuple::new(py, out.into_iter().map(|o| to_numpy(py, o)))
}
