//! FMU states: picking own, foreign, stale and garbage state pointers, tracking the states an
//! instance holds, and serializing and deserializing them (damaged blobs included).

#![allow(unsafe_code)]

use std::ffi::c_void;
use std::ptr::{null, null_mut};

use fmi_ffi::fmi2::*;
use rand::Rng;

use super::rules::{Expect, Func, Phase};
use super::{succeeded, Blob, Fuzzer, Outcome, Saved, SlotArg};

impl Fuzzer<'_> {
    /// After a successful call that wrote state `slot` from the argument `arg`: a reused own
    /// state now holds `phase`; a new one is tracked (and must not alias a live state).
    pub(super) fn track_new_state(
        &mut self,
        i: usize,
        arg: &SlotArg,
        slot: fmi2FMUstate,
        phase: Phase,
    ) {
        match arg.own {
            Some(k) => {
                if slot != arg.init {
                    self.violation("a call moved a reused FMU state to another address".into());
                }
                self.live[i].saved[k].phase = phase;
            }
            None if arg.init.is_null() && !slot.is_null() => {
                if self
                    .live
                    .iter()
                    .any(|l| l.saved.iter().any(|x| x.ptr == slot))
                {
                    self.violation("a new FMU state has the address of a live one".into());
                }
                self.live[i].freed.retain(|p| *p != slot);
                self.live[i].saved.push(Saved { ptr: slot, phase });
            }
            _ => {}
        }
    }

    /// A state slot for the functions that write one (`*slot` NULL with probability `p_null`,
    /// else any state pointer), and sometimes a NULL slot pointer.
    pub(super) fn pick_slot(&mut self, i: usize, p_null: f64) -> SlotArg {
        let (init, own, kind) = if self.chance(p_null) {
            (null_mut(), None, "NULL")
        } else {
            self.pick_state(i)
        };
        SlotArg {
            init,
            own,
            kind,
            null_slot: self.chance(0.05),
        }
    }

    /// A state pointer to pass: (pointer, index into `saved` when it is the instance's own).
    pub(super) fn pick_state(&mut self, i: usize) -> (fmi2FMUstate, Option<usize>, &'static str) {
        let own = self.live[i].saved.len();
        let foreign: Vec<fmi2FMUstate> = self
            .live
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .flat_map(|(_, l)| l.saved.iter().map(|s| s.ptr))
            .collect();
        let garbage = self.garbage_state.as_mut_ptr().cast::<c_void>();
        let choice = self.rng.random_range(0..10);
        let (ptr, kind) = match choice {
            0..=5 if own > 0 => {
                let k = self.rng.random_range(0..own);
                return (self.live[i].saved[k].ptr, Some(k), "own");
            }
            6 if !foreign.is_empty() => {
                (foreign[self.rng.random_range(0..foreign.len())], "foreign")
            }
            7 if !self.live[i].freed.is_empty() => {
                let freed = &self.live[i].freed;
                (freed[self.rng.random_range(0..freed.len())], "stale")
            }
            8 => (garbage, "garbage"),
            9 => (0x10 as fmi2FMUstate, "small integer"),
            _ => (null_mut(), "NULL"),
        };
        // A freed address may have been reused for a live state of this instance.
        match self.live[i].saved.iter().position(|s| s.ptr == ptr) {
            Some(k) if !ptr.is_null() => (ptr, Some(k), "own (reused address)"),
            _ => (ptr, None, kind),
        }
    }

    pub(super) fn serialize(&mut self, i: usize, legal: bool) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let (ptr, own, kind) = self.pick_state(i);
        // The size the FMU needs, if it will say (a counted call of its own).
        let mut needed = 0usize;
        if own.is_some() && legal {
            // SAFETY: live instance, own live state, writable size.
            let s = self.call("fmi2SerializedFMUstateSize", || unsafe {
                (f.serialized_fmu_state_size)(c, ptr, &mut needed)
            });
            self.judge(
                "fmi2SerializedFMUstateSize",
                s,
                Expect::Success,
                "own state, before serializing",
            );
            if s != fmi2Status::OK {
                self.transition(i, Func::SerializedSize, s, None);
                return (
                    "fmi2SerializeFMUstate",
                    fmi2Status::Error,
                    Expect::Any,
                    "size failed".into(),
                    None,
                );
            }
        }
        let len = match self.rng.random_range(0..10) {
            0 => needed.saturating_sub(1),
            1 => needed / 2,
            2 => needed + 13,
            3 => 0,
            _ => needed,
        };
        let mut buffer = vec![0 as fmi2Byte; len];
        let null_buffer = self.chance(0.05);
        let p = if null_buffer {
            null_mut()
        } else {
            buffer.as_mut_ptr()
        };
        // SAFETY: live instance; state checked by the FMU; `p` is NULL or `len` writable bytes.
        let s = self.call("fmi2SerializeFMUstate", || unsafe {
            (f.serialize_fmu_state)(c, ptr, p, len)
        });
        let must = if own.is_some() && !null_buffer && len >= needed && needed > 0 {
            Expect::Success
        } else {
            Expect::Error
        };
        if legal && s == fmi2Status::OK && own.is_some() && !null_buffer {
            let phase = own.map_or(Phase::Unknown, |k| self.live[i].saved[k].phase);
            let bytes: Vec<u8> = buffer[..needed].iter().map(|b| *b as u8).collect();
            if self.blobs.len() >= 32 {
                self.blobs.remove(0);
            }
            self.blobs.push(Blob { bytes, phase });
            self.report.blobs += 1;
        }
        (
            "fmi2SerializeFMUstate",
            s,
            must,
            format!("state {kind}, buffer {len} of {needed}, NULL {null_buffer}"),
            None,
        )
    }

    pub(super) fn deserialize(&mut self, i: usize, legal: bool) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let (mut bytes, mut valid, mut phase, mut kind) =
            (Vec::new(), false, Phase::Unknown, "empty");
        if !self.blobs.is_empty() {
            let b = &self.blobs[self.rng.random_range(0..self.blobs.len())];
            (bytes, valid, phase, kind) = (b.bytes.clone(), true, b.phase, "valid");
        }
        match self.rng.random_range(0..10) {
            0 if !bytes.is_empty() => {
                let cut = self.rng.random_range(0..bytes.len());
                bytes.truncate(cut);
                (valid, kind) = (false, "truncated");
            }
            1 if !bytes.is_empty() => {
                let bit = self.rng.random_range(0..bytes.len() * 8);
                bytes[bit / 8] ^= 1 << (bit % 8);
                (valid, kind) = (false, "bit-flipped");
            }
            2 if !bytes.is_empty() => {
                bytes.push(self.rng.random());
                (valid, kind) = (false, "extended");
            }
            3 | 4 => {
                let n = self.rng.random_range(0..600);
                bytes = (0..n).map(|_| self.rng.random()).collect();
                if n > 8 && self.chance(0.5) {
                    bytes[..8].copy_from_slice(b"EXOFMI2S");
                }
                (valid, kind) = (false, "garbage");
            }
            _ => {}
        }
        let arg = self.pick_slot(i, 0.7);
        let mut slot = arg.init;
        let slot_ptr: *mut fmi2FMUstate = if arg.null_slot { null_mut() } else { &mut slot };
        let null_bytes = self.chance(0.05);
        let data = if null_bytes {
            null()
        } else {
            bytes.as_ptr().cast::<fmi2Byte>()
        };
        let n = bytes.len();
        // SAFETY: live instance; `data` is NULL or `n` readable bytes; `slot_ptr` NULL or a
        // writable local (its content is checked by the FMU before use).
        let s = self.call("fmi2DeSerializeFMUstate", || unsafe {
            (f.deserialize_fmu_state)(c, data, n, slot_ptr)
        });
        let must = if valid && !null_bytes && n > 0 {
            arg.must()
        } else {
            Expect::Error
        };
        if legal && succeeded(s) && !arg.null_slot {
            let restored_phase = if valid { phase } else { Phase::Unknown };
            self.track_new_state(i, &arg, slot, restored_phase);
        }
        (
            "fmi2DeSerializeFMUstate",
            s,
            must,
            format!(
                "{kind} blob of {n} bytes, NULL bytes {null_bytes}, {}",
                arg.context()
            ),
            None,
        )
    }

    /// `fmi2GetFMUstate` into a new, reused or bad slot.
    pub(super) fn get_fmu_state(&mut self, i: usize, legal: bool) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let arg = self.pick_slot(i, 0.6);
        let mut slot = arg.init;
        let slot_ptr: *mut fmi2FMUstate = if arg.null_slot { null_mut() } else { &mut slot };
        // SAFETY: live instance; `slot_ptr` is NULL or a writable local.
        let s = self.call("fmi2GetFMUstate", || unsafe {
            (f.get_fmu_state)(c, slot_ptr)
        });
        if legal && succeeded(s) && !arg.null_slot {
            let phase = self.live[i].phase;
            self.track_new_state(i, &arg, slot, phase);
        } else if slot != arg.init && !arg.null_slot {
            self.violation(format!(
                "fmi2GetFMUstate failed but changed the slot ({})",
                arg.kind
            ));
        }
        ("fmi2GetFMUstate", s, arg.must(), arg.context(), None)
    }

    /// `fmi2SetFMUstate` with any state pointer.
    pub(super) fn set_fmu_state(&mut self, i: usize) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let (ptr, own, kind) = self.pick_state(i);
        // SAFETY: live instance; the FMU checks `ptr` against its own list before use.
        let s = self.call("fmi2SetFMUstate", || unsafe { (f.set_fmu_state)(c, ptr) });
        let restored = own.map(|k| self.live[i].saved[k].phase);
        let must = if own.is_some() {
            Expect::Success
        } else {
            Expect::Error
        };
        (
            "fmi2SetFMUstate",
            s,
            must,
            format!("state {kind}"),
            restored,
        )
    }

    /// `fmi2FreeFMUstate` of an own, foreign or bad state.
    pub(super) fn free_fmu_state(&mut self, i: usize) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let arg = self.pick_slot(i, 0.1);
        let mut slot = arg.init;
        let slot_ptr: *mut fmi2FMUstate = if arg.null_slot { null_mut() } else { &mut slot };
        // SAFETY: live instance; `slot_ptr` is NULL or a writable local.
        let s = self.call("fmi2FreeFMUstate", || unsafe {
            (f.free_fmu_state)(c, slot_ptr)
        });
        if succeeded(s) && !arg.null_slot {
            if let Some(k) = arg.own {
                let gone = self.live[i].saved.swap_remove(k);
                self.live[i].freed.push(gone.ptr);
                if self.live[i].freed.len() > 16 {
                    self.live[i].freed.remove(0);
                }
            }
            if !slot.is_null() {
                self.violation("fmi2FreeFMUstate returned OK and left the pointer set".into());
            }
        }
        ("fmi2FreeFMUstate", s, arg.must(), arg.context(), None)
    }

    /// `fmi2SerializedFMUstateSize` of any state, sometimes into a NULL size.
    pub(super) fn serialized_size(&mut self, i: usize) -> Outcome {
        let f = self.fmu.f;
        let c = self.live[i].c;
        let (ptr, own, kind) = self.pick_state(i);
        let mut size = usize::MAX;
        let null_size = self.chance(0.05);
        let size_ptr: *mut usize = if null_size { null_mut() } else { &mut size };
        // SAFETY: live instance; state checked by the FMU; `size_ptr` NULL or writable.
        let s = self.call("fmi2SerializedFMUstateSize", || unsafe {
            (f.serialized_fmu_state_size)(c, ptr, size_ptr)
        });
        let must = if own.is_some() && !null_size {
            Expect::Success
        } else {
            Expect::Error
        };
        if s == fmi2Status::OK && !null_size && (size == 0 || size > 1 << 20) {
            self.violation(format!("fmi2SerializedFMUstateSize gave {size} bytes"));
        }
        (
            "fmi2SerializedFMUstateSize",
            s,
            must,
            format!("state {kind}"),
            None,
        )
    }
}
