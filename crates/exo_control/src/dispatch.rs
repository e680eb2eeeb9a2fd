//! Run-time choice of the instruction set for the lane code of [`crate::lanes`]: a shipped FMU must
//! load on any x86-64, so the build stays on the baseline (SSE2, whose f64x2 needs no check) and
//! a kernel runs a second copy compiled for AVX2 (f64x4, without FMA: the bits stay the same)
//! where the processor has it. On other architectures the baseline build is the only copy (NEON
//! f64x2 on aarch64, scalar code elsewhere).
//!
//! The only `unsafe` of the crate: calling a `#[target_feature]` function asserts that the
//! processor has the feature, which `is_x86_feature_detected!` checked.
#![allow(unsafe_code)]

use crate::lanes::NARROW_LANES;

/// A computation to run with the best instruction set found, on blocks of L lanes
/// ([`WIDE_LANES`] with AVX2, [`NARROW_LANES`] otherwise). `run` must be `#[inline(always)]` so
/// that its body is compiled into each copy.
pub(crate) trait LaneKernel {
    /// The result.
    type Output;
    /// The computation, L lanes at a time.
    fn run<const L: usize>(self) -> Self::Output;
}

/// Runs `kernel` with AVX2 where the processor has it (and `EXO_SIMD` is not `baseline`), with the
/// baseline instruction set otherwise.
#[inline(always)]
pub(crate) fn run<K: LaneKernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if x86::has_avx2() {
        // SAFETY: `has_avx2` returned true only if `is_x86_feature_detected!("avx2")` did, so
        // the processor executes the AVX2 instructions of `run_avx2`.
        return unsafe { x86::run_avx2(kernel) };
    }
    kernel.run::<NARROW_LANES>()
}

/// A computation without lanes that gains from the AVX2 copy all the same: VEX's three-operand
/// form needs none of SSE2's register-to-register copies (`movapd`), and the scalar arithmetic is
/// the same IEEE operations (no FMA), so the same bits. The plant's model evaluation
/// (`exo_sim`'s RK4 stage) is one. `run` must be `#[inline(always)]` so that its body is compiled
/// into each copy.
pub trait Kernel {
    /// The result.
    type Output;
    /// The computation.
    fn run(self) -> Self::Output;
}

/// A [`Kernel`] as a [`LaneKernel`] that ignores the lane count, so that both take the one
/// `unsafe` call of [`run`].
struct WithoutLanes<K>(K);

impl<K: Kernel> LaneKernel for WithoutLanes<K> {
    type Output = K::Output;

    #[inline(always)]
    fn run<const L: usize>(self) -> K::Output {
        self.0.run()
    }
}

/// Runs `kernel` compiled for AVX2 where the processor has it (and `EXO_SIMD` is not `baseline`),
/// for the baseline instruction set otherwise: the same bits either way.
#[inline(always)]
pub fn run_kernel<K: Kernel>(kernel: K) -> K::Output {
    run(WithoutLanes(kernel))
}

/// Which copy `run` takes: "avx2" or "baseline" (for the tests and the benchmarks' notes).
pub fn instruction_set() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    if x86::has_avx2() {
        return "avx2";
    }
    "baseline"
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::sync::OnceLock;

    use super::LaneKernel;
    use crate::lanes::WIDE_LANES;

    /// Whether the processor has AVX2, unless the environment variable `EXO_SIMD=baseline`
    /// forces the baseline copy (read once; to measure both copies on one machine).
    #[inline(always)]
    pub(super) fn has_avx2() -> bool {
        static AVX2: OnceLock<bool> = OnceLock::new();
        *AVX2.get_or_init(|| {
            std::arch::is_x86_feature_detected!("avx2")
                && std::env::var_os("EXO_SIMD").is_none_or(|v| v != "baseline")
        })
    }

    /// `kernel` compiled for AVX2 (`run` is inlined here, so its vector code is AVX2's).
    #[target_feature(enable = "avx2")]
    pub(super) fn run_avx2<K: LaneKernel>(kernel: K) -> K::Output {
        kernel.run::<WIDE_LANES>()
    }
}
