//! Memory hints for the spectrum sea's two passes over its 16 × 4 bytes a node of spectra
//! (64 MiB at 1024²), which are bound by moving that through the caches rather than by
//! arithmetic: a prefetch of the rows a column gather reads next (the hardware's stream
//! prefetcher does not follow a thousand strided runs), and stores that bypass the cache for
//! rows written once and read only by the next pass (no read for ownership of the line).
//! Neither changes a value. On x86-64 these are SSE2 instructions, present on every CPU of
//! the architecture; elsewhere the functions are plain loops.
#![allow(unsafe_code)]

use rustfft::num_complex::Complex64;

/// Asks the cache for the lines of `s[from..to]` (clamped to `s`).
#[inline(always)]
pub fn prefetch(s: &[Complex64], from: usize, to: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let to = to.min(s.len());
        let mut q = from;
        while q < to {
            // SAFETY: q < s.len(), so the address is inside `s`; a prefetch reads nothing
            // into the program and never faults.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(s.as_ptr().add(q).cast::<i8>()) };
            q += 4; // 64-byte lines
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (s, from, to);
}

/// `row[iz * used + f] = local[f * nz + iz]` for every iz < nz and f < used: the fields of a
/// row, field-major, stored interleaved, bypassing the cache where `row` is 16-byte aligned.
///
/// # Panics
/// If `local` is shorter than `used * nz` or `row` is not `used * nz` long.
#[inline(always)]
pub fn interleave(local: &[Complex64], row: &mut [Complex64], nz: usize, used: usize) {
    assert!(local.len() >= used * nz && row.len() == used * nz);
    #[cfg(target_arch = "x86_64")]
    if (row.as_ptr() as usize).is_multiple_of(16) {
        use std::arch::x86_64::{_mm_loadu_pd, _mm_stream_pd};
        let out = row.as_mut_ptr().cast::<f64>();
        for iz in 0..nz {
            for f in 0..used {
                let v = &local[f * nz + iz];
                // SAFETY: `v` is a valid Complex64 (two f64, re then im: num-complex is
                // repr(C)); the destination index iz * used + f < used * nz = row.len(), and
                // `row` is 16-byte aligned with 16-byte elements, so every destination is
                // aligned as `_mm_stream_pd` requires.
                unsafe {
                    let x = _mm_loadu_pd((v as *const Complex64).cast::<f64>());
                    _mm_stream_pd(out.add(2 * (iz * used + f)), x);
                }
            }
        }
        // Streaming stores are weakly ordered: fence them before the row is handed to
        // another thread (rayon's join then orders the rest).
        fence();
        return;
    }
    interleave_plain(local, row, nz, used);
}

/// [`interleave`] with plain stores (an unaligned row, or another architecture).
#[inline(always)]
fn interleave_plain(local: &[Complex64], row: &mut [Complex64], nz: usize, used: usize) {
    for (iz, node) in row.chunks_exact_mut(used).enumerate() {
        for (f, v) in node.iter_mut().enumerate() {
            *v = local[f * nz + iz];
        }
    }
}

/// Orders this thread's streaming stores before whatever it does next (an `sfence`).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn fence() {
    // SAFETY: a fence has no operands.
    unsafe { std::arch::x86_64::_mm_sfence() };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleave_puts_every_field_of_every_node_in_place() {
        for (nz, used) in [(5, 2), (8, 4), (1, 4)] {
            let local: Vec<Complex64> = (0..used * nz)
                .map(|i| Complex64::new(i as f64, -(i as f64) - 0.5))
                .collect();
            // (A Vec's buffer from the system allocator is 16-byte aligned on x86-64: the
            // streaming path.) And the plain stores directly, which it never takes here.
            for plain in [false, true] {
                let mut row = vec![Complex64::new(f64::NAN, f64::NAN); used * nz];
                if plain {
                    interleave_plain(&local, &mut row, nz, used);
                } else {
                    interleave(&local, &mut row, nz, used);
                }
                for iz in 0..nz {
                    for f in 0..used {
                        let (got, want) = (row[iz * used + f], local[f * nz + iz]);
                        assert_eq!(got, want, "plain {plain} nz {nz} f {f} iz {iz}");
                    }
                }
            }
        }
    }
}
