//! Which vector instructions this CPU runs, and [`wide_vectors!`], which compiles a function
//! once per instruction set and calls the widest copy the CPU has.
//!
//! The copies do the same operations, two, four or eight lanes per instruction; none
//! enables FMA, so every operation rounds the same way in all of them and the outputs do not
//! depend on the machine.

/// The instruction sets [`wide_vectors!`] compiles a copy for, in increasing order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Isa {
    /// The build's own target (SSE2 on x86-64): two lanes per instruction.
    Portable,
    /// AVX2: four lanes per instruction.
    Avx2,
    /// AVX-512F: eight lanes per instruction, and 32 vector registers instead of 16.
    Avx512,
}

/// The widest [`Isa`] this CPU runs (the standard library caches the answer). Under
/// `cfg(test)`, `forcing` can lower it.
#[inline(always)]
pub(crate) fn isa() -> Isa {
    let best = detected();
    #[cfg(test)]
    if let Some(forced) = FORCED.with(|f| f.get()) {
        return forced.min(best);
    }
    best
}

#[inline(always)]
fn detected() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Isa::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
    }
    Isa::Portable
}

#[cfg(test)]
thread_local! {
    static FORCED: std::cell::Cell<Option<Isa>> = const { std::cell::Cell::new(None) };
}

/// Run `f` with [`isa`] at most `level` on this thread, so that a test reaches every copy
/// the CPU can run.
#[cfg(test)]
pub(crate) fn forcing<R>(level: Isa, f: impl FnOnce() -> R) -> R {
    let before = FORCED.with(|c| c.replace(Some(level)));
    let r = f();
    FORCED.with(|c| c.set(before));
    r
}

/// Every [`Isa`], for tests that run each copy.
#[cfg(test)]
pub(crate) const ISAS: [Isa; 3] = [Isa::Portable, Isa::Avx2, Isa::Avx512];

/// Define `$name`, a function that runs the `#[inline(always)]` expression `$body` compiled
/// for the widest [`Isa`] the CPU has (x86-64) and as built otherwise. The `unsafe` of
/// calling a function compiled for an instruction set is here, behind the detection.
macro_rules! wide_vectors {
    ($(#[$doc:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),*) $(-> $ret:ty)? $body:block) => {
        $(#[$doc])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) $(-> $ret)? $body
                #[target_feature(enable = "avx512f")]
                fn avx512($($arg: $ty),*) $(-> $ret)? $body
                #[allow(unsafe_code)]
                match $crate::kernels::isa() {
                    // SAFETY: the CPU supports AVX-512F (`isa` checked it), the only
                    // requirement of calling a function compiled with it enabled.
                    $crate::kernels::Isa::Avx512 => return unsafe { avx512($($arg),*) },
                    // SAFETY: likewise for AVX2.
                    $crate::kernels::Isa::Avx2 => return unsafe { avx2($($arg),*) },
                    $crate::kernels::Isa::Portable => {}
                }
            }
            $body
        }
    };
}
pub(crate) use wide_vectors;
