//! The two precisions the estimator runs in, and the generated functions of each.

use humanoid_dynamics::{NQ, NV};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// `f32` or `f64`: the arithmetic the estimator needs and the generated functions of that precision
/// (`humanoid_dynamics::f32::*` or `humanoid_dynamics::f64::*`). Sealed: implemented for exactly these two.
pub trait Scalar:
    sealed::Sealed
    + Copy
    + PartialOrd
    + core::fmt::Debug
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Neg<Output = Self>
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Largest accepted `|joint angle|` (rad): the exact range of the generated crate's f32 sine and cosine
    /// (`humanoid_dynamics::trig::MAX_ARGUMENT_F32`), used for both precisions so they accept the same states.
    const MAX_JOINT_ANGLE: Self;
    /// Largest accepted `|‖quaternion‖² − 1|`: the generated functions build the base rotation from the
    /// quaternion as if it were unit, so a norm error ε gives a rotation error of about 2ε.
    const QUATERNION_TOLERANCE: Self;
    /// Neither NaN nor ±∞.
    fn is_finite(self) -> bool;
    /// `|x|`.
    fn abs(self) -> Self;
    /// The value as `f64` (exact), for error reports.
    fn to_f64(self) -> f64;
    /// `A_G(q)` (6×24, rows `[linear; angular]`, world-aligned axes about the CoM).
    fn centroidal_map(q: &[Self; NQ], out: &mut [[Self; NV]; 6]);
    /// `h_G(q, v) = A_G v`, computed directly (`[m·v_com; k_G]`).
    fn centroidal_momentum(q: &[Self; NQ], v: &[Self; NV], out: &mut [Self; 6]);
    /// `A_G(q)` and `Ȧ_G(q, v)` together.
    fn centroidal_map_and_time_variation(
        q: &[Self; NQ],
        v: &[Self; NV],
        map: &mut [[Self; NV]; 6],
        rate: &mut [[Self; NV]; 6],
    );
}

macro_rules! scalar {
    ($t:ident, $tolerance:expr) => {
        impl Scalar for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const MAX_JOINT_ANGLE: Self = humanoid_dynamics::trig::MAX_ARGUMENT_F32 as $t;
            const QUATERNION_TOLERANCE: Self = $tolerance;
            #[inline]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
            #[inline]
            fn abs(self) -> Self {
                $t::abs(self)
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn centroidal_map(q: &[Self; NQ], out: &mut [[Self; NV]; 6]) {
                humanoid_dynamics::$t::centroidal_map(q, out)
            }
            #[inline]
            fn centroidal_momentum(q: &[Self; NQ], v: &[Self; NV], out: &mut [Self; 6]) {
                humanoid_dynamics::$t::centroidal_momentum(q, v, out)
            }
            #[inline]
            fn centroidal_map_and_time_variation(
                q: &[Self; NQ],
                v: &[Self; NV],
                map: &mut [[Self; NV]; 6],
                rate: &mut [[Self; NV]; 6],
            ) {
                humanoid_dynamics::$t::centroidal_map_and_time_variation(q, v, map, rate)
            }
        }
    };
}
scalar!(f32, 1e-4);
scalar!(f64, 1e-4);
