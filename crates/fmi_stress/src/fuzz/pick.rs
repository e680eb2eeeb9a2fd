//! The random arguments: counts, value references, Reals, Integers, NULL pointers.

use std::ptr::null;

use fmi_import::DataType;
use rand::Rng;

use super::rules::type_name;
use super::Fuzzer;

impl Fuzzer<'_> {
    pub(super) fn pick_count(&mut self) -> usize {
        match self.rng.random_range(0..10) {
            0 => 0,
            1..=4 => 1,
            5..=8 => self.rng.random_range(2..=8),
            _ => self.rng.random_range(9..=64),
        }
    }

    /// Value references for `t`: mostly valid, some of another type, some unknown.
    pub(super) fn pick_vrs(&mut self, t: DataType, n: usize) -> (Vec<u32>, bool) {
        let own = self.vrs.get(type_name(t)).cloned().unwrap_or_default();
        let all: Vec<u32> = self.vrs.values().flatten().copied().collect();
        let mut all_valid = true;
        let vrs = (0..n)
            .map(|_| {
                let v = match self.rng.random_range(0..10) {
                    0..=6 if !own.is_empty() => own[self.rng.random_range(0..own.len())],
                    7 if !all.is_empty() => all[self.rng.random_range(0..all.len())],
                    8 => self.rng.random_range(0..(2 * all.len() as u32 + 2)),
                    _ => *[u32::MAX, u32::MAX - 1, 1 << 31, self.rng.random()]
                        .get(self.rng.random_range(0..4))
                        .unwrap_or(&u32::MAX),
                };
                all_valid &= own.contains(&v);
                v
            })
            .collect();
        (vrs, all_valid)
    }

    pub(super) fn pick_real(&mut self) -> f64 {
        match self.rng.random_range(0..20) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e308,
            4 => -1e308,
            5 => f64::MIN_POSITIVE / 4.0,
            6 => -0.0,
            7 => f64::from_bits(self.rng.random()),
            8 => self.rng.random_range(-1e6..1e6),
            _ => self.rng.random_range(-2.0..2.0),
        }
    }

    pub(super) fn pick_integer(&mut self) -> i32 {
        match self.rng.random_range(0..10) {
            0 => i32::MIN,
            1 => i32::MAX,
            2 => self.rng.random(),
            3 => 0,
            4 => -1,
            _ => *[1, 2, 3, 5, 7, 9]
                .get(self.rng.random_range(0..6))
                .unwrap_or(&1),
        }
    }

    /// A pointer for n elements: usually `ptr`, sometimes NULL (then an error for n > 0).
    pub(super) fn maybe_null<T>(&mut self, ptr: *const T) -> (*const T, bool) {
        if self.chance(0.08) {
            (null(), true)
        } else {
            (ptr, false)
        }
    }
}
