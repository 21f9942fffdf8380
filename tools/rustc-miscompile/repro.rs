//! rustc 1.95.0 miscompile: a closure's by-value `Copy` argument, passed to two closure calls,
//! is changed by the first call. Found through rotorpath's jet operators (`crates/core/src/jet.rs`
//! before commit fe7a942 used `fn mul(mut self, rhs: f64)`); reduced here to one file with no
//! dependencies and no `unsafe`. This file documents the bug; it is not built by cargo or CI.
//!
//! Compiler (`rustc --version --verbose`):
//!
//!     rustc 1.95.0 (59807616e 2026-04-14)
//!     binary: rustc
//!     commit-hash: 59807616e1fa2540724bfbac14d7976d7e4a3860
//!     commit-date: 2026-04-14
//!     host: x86_64-unknown-linux-gnu
//!     release: 1.95.0
//!     LLVM version: 22.1.2
//!
//! Command (run from this directory; `run.sh` does it at each opt level):
//!
//!     rustc --edition 2024 -C opt-level=1 repro.rs -o /tmp/repro && /tmp/repro
//!
//! It should print (and does at `-C opt-level=0`):
//!
//!     f(t) twice: (2.8499999999999996, 2.8499999999999996), want (2.8499999999999996, 2.8499999999999996): PASS
//!
//! It prints at `-C opt-level=1`, `2` and `3`:
//!
//!     f(t) twice: (2.8499999999999996, 1.4249999999999998), want (2.8499999999999996, 2.8499999999999996): FAIL
//!
//! The second call sees `t` already halved by the first call's `t * 0.5`.
//!
//! Still fails with: `-C codegen-units=1`; `-C lto=thin`; `-C lto=fat -C codegen-units=1`;
//! `-C panic=abort`; `-g`; `-C debug-assertions=on -C overflow-checks=on` at opt-level 1; and
//! (with `RUSTC_BOOTSTRAP=1`, diagnosis only) `-Z inline-mir=no`,
//! `-Z mir-enable-passes=-CopyProp`, and `-C opt-level=0 -Z mir-opt-level=2` (so LLVM's
//! optimisations are not needed). `rustc +1.95.0` is the same compiler and fails the same way.
//!
//! Goes away with: `-C opt-level=0`; `-Z mir-opt-level=0` or `1`; `-Z mir-enable-passes=-GVN`
//! (at every opt level); `--cfg workaround` (the operator builds a new value instead of
//! changing `mut self`, as rotorpath's jets do since fe7a942); plain `fn`s instead of closures;
//! rustc 1.97.0-nightly (e50aa6fba 2026-05-19). Incidentally `-C debug-assertions=on` hides it
//! at opt-level 2 and 3 (not at 1): its checks keep `mul` from being inlined into `f`, and `f`,
//! now small, is inlined into `twice`, so no closure call is left to share the tuple.
//!
//! Cause: the MIR GVN pass sees that both calls in `twice` build the same argument tuple
//! `(copy t,)` and keeps one, so `-C opt-level=3 --emit=mir` shows
//!
//!     _4 = (copy _2,);
//!     _3 = <{closure f} as Fn<(Jet,)>>::call(copy _6, copy _4) -> ...
//!     _5 = <{closure f} as Fn<(Jet,)>>::call(move _6, move _4) -> ...
//!
//! (with `-Z mir-enable-passes=-GVN` each call gets its own tuple). A 24-byte `Jet` is passed by
//! pointer, and the closure call ABI passes the tuple's field without making the caller-side
//! copy that an ordinary call makes for a `copy` operand. The callee owns its argument's memory
//! and may write to it: `mul(mut self)` inlined into `f` scales `t` where it lies, in `_4`,
//! which the second call then reads. Any closure that writes to a by-value argument passed
//! indirectly (`|mut t: Jet| { t.c[0] *= 0.5; … }` too) can trigger it; rotorpath's operators
//! no longer write to `self`, which removes the write that this needs, but the compiler bug
//! stays until a fixed rustc. It matches the upstream report rust-lang/rust#155241
//! ("calling two different closures with the same argument", GVN, since 1.77).
//!
//! In rotorpath (commit fe7a942^, rustc 1.95.0, the workspace's dev profile with the core at
//! opt-level 3): `jet::tests::vector_ops_match_finite_differences` failed with
//! `cross: value DVec3(1.7020532422018877, -0.2610055208435853, -1.2458806646398046) vs
//! DVec3(2.2764259376151017, 0.14419567521511922, -2.1100453171184355)`: in
//! `jcurve(t).cross(jother(t))`, `jcurve`'s `(t * 0.5)` halved the `t` that `jother` then got
//! (0.45 for 0.9). Same failure with the core at opt-level 1 and 2; it passes at 0.

use std::ops::Mul;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Jet {
    c: [f64; 3],
}

impl Mul<f64> for Jet {
    type Output = Jet;

    /// The operator as rotorpath had it before fe7a942.
    #[cfg(not(workaround))]
    fn mul(mut self, rhs: f64) -> Jet {
        for k in 0..3 {
            self.c[k] *= rhs;
        }
        self
    }

    /// The workaround: build a new value.
    #[cfg(workaround)]
    fn mul(self, rhs: f64) -> Jet {
        let mut c = self.c;
        for k in 0..3 {
            c[k] *= rhs;
        }
        Jet { c }
    }
}

/// Takes its argument by pointer: keeps `f`'s write to `t` from being optimised away.
#[inline(never)]
fn sum(j: Jet) -> f64 {
    j.c[0] + j.c[1] + j.c[2]
}

fn main() {
    // f(t) = sum(t) + sum(t / 2); `t * 0.5` is the last use of `t` in `f`.
    let f = |t: Jet| sum(t) + sum(t * 0.5);
    // The same argument to two closure calls: both must give the same number.
    let twice = |t: Jet| (f(t), f(t));
    let got = twice(Jet { c: [0.9, 1.0, 0.0] });
    let want = (1.9 + 0.95, 1.9 + 0.95);
    let verdict = if got == want { "PASS" } else { "FAIL" };
    println!("f(t) twice: {got:?}, want {want:?}: {verdict}");
}
