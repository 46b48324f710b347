//! Four f64 lanes, as one source for both CPU paths of a kernel.
//!
//! A kernel is written once, generic over an [`Isa`]: [`Portable`] gives `wide::f64x4` (two
//! SSE2 registers in the baseline build), [`Avx`] gives [`Avx4`] (one AVX register). The AVX
//! lanes can only be made through an [`Avx`] token, which only [`Avx::detect`] makes, so an
//! `Avx4` value is itself the proof that the CPU has AVX and its operations are safe
//! functions. Every operation is the lane-wise IEEE operation (no fused multiply-add), so both
//! paths give the scalar code's bits lane by lane.
//!
//! `wide` cannot give the AVX path itself: it picks its implementation by the build's
//! `target_feature` configuration, not by the enclosing function's `#[target_feature]`, so a
//! baseline build gets the SSE2 pair even inside an AVX function.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};

/// Proof that this CPU has AVX: only [`Avx::detect`] makes one.
#[derive(Debug, Clone, Copy)]
pub struct Avx(());

impl Avx {
    /// The token, where this CPU has AVX.
    #[inline]
    pub fn detect() -> Option<Self> {
        super::avx_available().then_some(Avx(()))
    }
}

/// The portable path: lanes of `wide::f64x4`.
#[derive(Debug, Clone, Copy)]
pub struct Portable;

/// An instruction set a kernel is compiled for, as a type, with its four-lane vector.
pub trait Isa: Copy {
    type F64x4: F64x4;
    /// Whether this is the AVX path (kernels size their batches by it).
    const AVX: bool;
    fn splat(self, x: f64) -> Self::F64x4;
    fn load(self, a: [f64; 4]) -> Self::F64x4;
    /// Four rows of four, transposed: column `c` holds `rows[l][c]` in lane `l` (a table's
    /// entries looked up per lane).
    fn columns(self, rows: [&[f64; 4]; 4]) -> [Self::F64x4; 4];
}

/// The operations the kernels use, lane-wise. Comparisons give masks (all bits set where
/// true); the bitwise operators combine masks.
pub trait F64x4:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
{
    fn to_array(self) -> [f64; 4];
    fn abs(self) -> Self;
    /// Rounded towards zero (`f64::trunc`).
    fn trunc(self) -> Self;
    fn gt(self, o: Self) -> Self;
    fn le(self, o: Self) -> Self;
    /// `!self & o` of two masks.
    fn and_not(self, o: Self) -> Self;
    /// Per lane: `t` where the mask `self` is set, else `f`.
    fn select(self, t: Self, f: Self) -> Self;
    /// Bit `l` set where lane `l`'s mask is set.
    fn bitmask(self) -> u32;
}

impl Isa for Portable {
    type F64x4 = wide::f64x4;
    const AVX: bool = false;
    #[inline(always)]
    fn splat(self, x: f64) -> wide::f64x4 {
        wide::f64x4::splat(x)
    }
    #[inline(always)]
    fn load(self, a: [f64; 4]) -> wide::f64x4 {
        wide::f64x4::from(a)
    }
    #[inline(always)]
    fn columns(self, rows: [&[f64; 4]; 4]) -> [wide::f64x4; 4] {
        std::array::from_fn(|c| wide::f64x4::from(rows.map(|r| r[c])))
    }
}

impl F64x4 for wide::f64x4 {
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        wide::f64x4::to_array(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        wide::f64x4::abs(self)
    }
    #[inline(always)]
    fn trunc(self) -> Self {
        wide::f64x4::from(wide::f64x4::to_array(self).map(f64::trunc))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self {
        self.simd_le(o)
    }
    #[inline(always)]
    fn and_not(self, o: Self) -> Self {
        !self & o
    }
    #[inline(always)]
    fn select(self, t: Self, f: Self) -> Self {
        wide::f64x4::select(self, t, f)
    }
    #[inline(always)]
    fn bitmask(self) -> u32 {
        wide::f64x4::to_bitmask(self)
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::Avx4;

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{Avx, F64x4, Isa};
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Sub};

    /// Four f64 lanes in one AVX register. Made only through an [`Avx`] token, so holding one
    /// proves the CPU has AVX.
    #[derive(Debug, Clone, Copy)]
    pub struct Avx4(__m256d);

    // SAFETY (every `unsafe` block below): an `Avx4` exists only where an `Avx` token was
    // made, that is on a CPU with AVX; the loads and stores are of whole `[f64; 4]`s.
    impl Isa for Avx {
        type F64x4 = Avx4;
        const AVX: bool = true;
        #[inline(always)]
        fn splat(self, x: f64) -> Avx4 {
            Avx4(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn load(self, a: [f64; 4]) -> Avx4 {
            Avx4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn columns(self, rows: [&[f64; 4]; 4]) -> [Avx4; 4] {
            unsafe {
                let [r0, r1, r2, r3] = rows.map(|r| _mm256_loadu_pd(r.as_ptr()));
                // (r0₀ r1₀ r0₂ r1₂), (r0₁ r1₁ r0₃ r1₃), and the same of rows 2 and 3.
                let (lo01, hi01) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
                let (lo23, hi23) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
                [
                    Avx4(_mm256_permute2f128_pd::<0x20>(lo01, lo23)),
                    Avx4(_mm256_permute2f128_pd::<0x20>(hi01, hi23)),
                    Avx4(_mm256_permute2f128_pd::<0x31>(lo01, lo23)),
                    Avx4(_mm256_permute2f128_pd::<0x31>(hi01, hi23)),
                ]
            }
        }
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for Avx4 {
                type Output = Avx4;
                #[inline(always)]
                fn $f(self, o: Avx4) -> Avx4 {
                    Avx4(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);
    binary!(BitAnd, bitand, _mm256_and_pd);
    binary!(BitOr, bitor, _mm256_or_pd);

    impl Neg for Avx4 {
        type Output = Avx4;
        /// Flips the sign bit (as `wide` does).
        #[inline(always)]
        fn neg(self) -> Avx4 {
            Avx4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl F64x4 for Avx4 {
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut o = [0.0; 4];
            unsafe { _mm256_storeu_pd(o.as_mut_ptr(), self.0) };
            o
        }
        #[inline(always)]
        fn abs(self) -> Avx4 {
            Avx4(unsafe {
                _mm256_and_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX)))
            })
        }
        #[inline(always)]
        fn trunc(self) -> Avx4 {
            Avx4(unsafe { _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(self.0) })
        }
        #[inline(always)]
        fn gt(self, o: Avx4) -> Avx4 {
            Avx4(unsafe { _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn le(self, o: Avx4) -> Avx4 {
            Avx4(unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0) })
        }
        #[inline(always)]
        fn and_not(self, o: Avx4) -> Avx4 {
            Avx4(unsafe { _mm256_andnot_pd(self.0, o.0) })
        }
        #[inline(always)]
        fn select(self, t: Avx4, f: Avx4) -> Avx4 {
            Avx4(unsafe { _mm256_blendv_pd(f.0, t.0, self.0) })
        }
        #[inline(always)]
        fn bitmask(self) -> u32 {
            (unsafe { _mm256_movemask_pd(self.0) }) as u32
        }
    }
}

/// Without x86-64 there is no AVX token to make, so this path is never taken; it exists so that
/// kernels compile unchanged.
#[cfg(not(target_arch = "x86_64"))]
impl Isa for Avx {
    type F64x4 = wide::f64x4;
    const AVX: bool = true;
    #[inline(always)]
    fn splat(self, x: f64) -> wide::f64x4 {
        Portable.splat(x)
    }
    #[inline(always)]
    fn load(self, a: [f64; 4]) -> wide::f64x4 {
        Portable.load(a)
    }
    #[inline(always)]
    fn columns(self, rows: [&[f64; 4]; 4]) -> [wide::f64x4; 4] {
        Portable.columns(rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every operation of the two lane types against the scalar operation, to the bit, over
    /// values with zeros of both signs, subnormals, infinities and NaN.
    fn check<I: Isa>(isa: I) {
        let vals = [
            0.0,
            -0.0,
            1.5,
            -2.25,
            1e-310,
            -1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        for a in vals.windows(4) {
            for b in vals.windows(4).rev() {
                let (a, b): ([f64; 4], [f64; 4]) = (a.try_into().unwrap(), b.try_into().unwrap());
                let (va, vb) = (isa.load(a), isa.load(b));
                let bits = |v: [f64; 4]| v.map(f64::to_bits);
                let lane =
                    |f: &dyn Fn(f64, f64) -> f64| bits(std::array::from_fn(|l| f(a[l], b[l])));
                assert_eq!(bits((va + vb).to_array()), lane(&|x, y| x + y));
                assert_eq!(bits((va - vb).to_array()), lane(&|x, y| x - y));
                assert_eq!(bits((va * vb).to_array()), lane(&|x, y| x * y));
                assert_eq!(bits((va / vb).to_array()), lane(&|x, y| x / y));
                assert_eq!(bits((-va).to_array()), lane(&|x, _| -x));
                assert_eq!(bits(va.abs().to_array()), lane(&|x, _| x.abs()));
                assert_eq!(bits(va.trunc().to_array()), lane(&|x, _| x.trunc()));
                let gt = va.gt(vb).bitmask();
                let le = va.le(vb).bitmask();
                for l in 0..4 {
                    assert_eq!(gt & (1 << l) != 0, a[l] > b[l]);
                    assert_eq!(le & (1 << l) != 0, a[l] <= b[l]);
                }
                let m = va.gt(vb);
                assert_eq!(
                    bits(m.select(va, vb).to_array()),
                    lane(&|x, y| if x > y { x } else { y })
                );
                assert_eq!((m & va.le(vb)).bitmask(), 0);
                assert_eq!((m | va.le(vb)).bitmask(), gt | le);
                assert_eq!(m.and_not(va.le(vb)).bitmask(), le & !gt);
            }
        }
        let rows: [[f64; 4]; 4] = std::array::from_fn(|r| std::array::from_fn(|c| vals[r + c]));
        let cols = isa.columns([&rows[0], &rows[1], &rows[2], &rows[3]]);
        for (c, col) in cols.iter().enumerate() {
            let want: [f64; 4] = std::array::from_fn(|l| rows[l][c]);
            assert_eq!(col.to_array().map(f64::to_bits), want.map(f64::to_bits));
        }
    }

    #[test]
    fn portable_lanes_are_the_scalar_operations() {
        check(Portable);
    }

    #[test]
    #[cfg_attr(not(host_has_avx), ignore = "the build host has no AVX")]
    fn avx_lanes_are_the_scalar_operations() {
        check(Avx::detect().expect("built on a host with AVX, run without"));
    }
}
