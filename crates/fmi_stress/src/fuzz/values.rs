//! `fmi2Get*` and `fmi2Set*` with random references, values and NULL buffers.

#![allow(unsafe_code)]

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_ffi::fmi2::*;
use fmi_import::DataType;
use rand::Rng;

use super::rules::Expect;
use super::{succeeded, Fuzzer, Outcome};

/// An `fmi2Get*` function with elements of type `T`.
type GetFn<T> =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut T) -> fmi2Status;
/// An `fmi2Set*` function with elements of type `T`.
type SetFn<T> =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const T) -> fmi2Status;

impl Fuzzer<'_> {
    /// One `fmi2Get*` call with `n` elements; the buffer's content after the call.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn get_values<T: Copy>(
        &mut self,
        name: &'static str,
        ffi: GetFn<T>,
        c: fmi2Component,
        vr_ptr: *const fmi2ValueReference,
        n: usize,
        fill: T,
        null_out: bool,
    ) -> (fmi2Status, Vec<T>) {
        let mut out = vec![fill; n];
        let p = if null_out {
            null_mut()
        } else {
            out.as_mut_ptr()
        };
        // SAFETY: live instance; `vr_ptr` and `p` are NULL or hold `n` elements.
        let s = self.call(name, || unsafe { ffi(c, vr_ptr, n, p) });
        (s, out)
    }

    pub(super) fn get(&mut self, i: usize, t: DataType, legal: bool) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let n = self.pick_count();
        let (vrs, valid) = self.pick_vrs(t, n);
        let (vr_ptr, null_vr) = self.maybe_null(vrs.as_ptr());
        let null_out = self.chance(0.08);
        let bad = n > 0 && (null_vr || !valid || null_out);
        let context =
            format!("{n} refs, all valid {valid}, NULL vr {null_vr}, NULL values {null_out}");
        let checked = |s: fmi2Status| legal && succeeded(s) && !null_out;
        let (name, s, must) = match t {
            DataType::Real => {
                let (s, out) =
                    self.get_values("fmi2GetReal", f.get_real, c, vr_ptr, n, 0.25, null_out);
                if checked(s) {
                    if let Some(k) = out.iter().position(|x| !x.is_finite()) {
                        self.violation(format!(
                            "fmi2GetReal returned OK with the non-finite value {} for vr {}",
                            out[k], vrs[k]
                        ));
                    }
                }
                // Outputs need a valid parameter set (the controller is built on first use).
                (
                    "fmi2GetReal",
                    s,
                    if bad { Expect::Error } else { Expect::Any },
                )
            }
            DataType::Integer | DataType::Enumeration => {
                let (s, _) =
                    self.get_values("fmi2GetInteger", f.get_integer, c, vr_ptr, n, 0, null_out);
                (
                    "fmi2GetInteger",
                    s,
                    if bad { Expect::Error } else { Expect::Success },
                )
            }
            DataType::Boolean => {
                let (s, out) =
                    self.get_values("fmi2GetBoolean", f.get_boolean, c, vr_ptr, n, 7, null_out);
                if checked(s) && out.iter().any(|b| *b != 0 && *b != 1) {
                    self.violation(format!("fmi2GetBoolean returned OK with {out:?}"));
                }
                (
                    "fmi2GetBoolean",
                    s,
                    if bad { Expect::Error } else { Expect::Success },
                )
            }
            DataType::String => {
                let (s, _) = self.get_values(
                    "fmi2GetString",
                    f.get_string,
                    c,
                    vr_ptr,
                    n,
                    null(),
                    null_out,
                );
                // No String variables: any reference is unknown.
                (
                    "fmi2GetString",
                    s,
                    if n > 0 {
                        Expect::Error
                    } else {
                        Expect::Success
                    },
                )
            }
        };
        (name, s, must, context, None)
    }

    /// One `fmi2Set*` call with `values` (sometimes passed as NULL).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn set_values<T: std::fmt::Debug>(
        &mut self,
        name: &'static str,
        ffi: SetFn<T>,
        c: fmi2Component,
        vr_ptr: *const fmi2ValueReference,
        values: &[T],
        bad: bool,
        fine: Expect,
        context: String,
    ) -> Outcome {
        let n = values.len();
        let (p, null_values) = self.maybe_null(values.as_ptr());
        let bad = bad || (n > 0 && null_values);
        // SAFETY: live instance; `vr_ptr` and `p` are NULL or hold `n` elements (strings NULL
        // or live).
        let s = self.call(name, || unsafe { ffi(c, vr_ptr, n, p) });
        let must = if bad { Expect::Error } else { fine };
        (
            name,
            s,
            must,
            format!("{context}, NULL values {null_values}, values {values:?}"),
            None,
        )
    }

    pub(super) fn set(&mut self, i: usize, t: DataType) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let n = self.pick_count();
        let (vrs, valid) = self.pick_vrs(t, n);
        let (vr_ptr, null_vr) = self.maybe_null(vrs.as_ptr());
        let bad = n > 0 && (null_vr || !valid);
        let context = format!("{n} refs, all valid {valid}, NULL vr {null_vr}");
        match t {
            DataType::Real => {
                let values: Vec<f64> = (0..n).map(|_| self.pick_real()).collect();
                let bad = bad || values.iter().any(|v| !v.is_finite());
                self.set_values(
                    "fmi2SetReal",
                    f.set_real,
                    c,
                    vr_ptr,
                    &values,
                    bad,
                    Expect::Any,
                    context,
                )
            }
            DataType::Integer | DataType::Enumeration => {
                let values: Vec<i32> = (0..n).map(|_| self.pick_integer()).collect();
                self.set_values(
                    "fmi2SetInteger",
                    f.set_integer,
                    c,
                    vr_ptr,
                    &values,
                    bad,
                    Expect::Any,
                    context,
                )
            }
            DataType::Boolean => {
                let values: Vec<fmi2Boolean> = (0..n)
                    .map(|_| [0, 1, 1, 0, -1, 7][self.rng.random_range(0..6)])
                    .collect();
                self.set_values(
                    "fmi2SetBoolean",
                    f.set_boolean,
                    c,
                    vr_ptr,
                    &values,
                    bad,
                    Expect::Any,
                    context,
                )
            }
            DataType::String => {
                let text = CString::new("text").unwrap_or_default();
                let values: Vec<fmi2String> = (0..n)
                    .map(|k| if k % 3 == 2 { null() } else { text.as_ptr() })
                    .collect();
                // No String variables: any reference is unknown.
                self.set_values(
                    "fmi2SetString",
                    f.set_string,
                    c,
                    vr_ptr,
                    &values,
                    n > 0,
                    Expect::Success,
                    context,
                )
            }
        }
    }
}
