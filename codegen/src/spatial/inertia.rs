//! Rigid-body spatial inertia in first-moment form `(m, h = m·c, I_o)`.
//!
//! Storing the first moment `h` and the rotational inertia about the frame's **origin** makes
//! composite inertias a plain sum (no division by the total mass), and a change of frame a
//! handful of products. The same type also holds the *time derivative* of a world-frame
//! inertia (`m = 0`), which [`crate::algorithms::centroidal_derivative`] accumulates.

use super::{Force, Matrix3, Motion, Symmetric3, Transform, Vector3};
use crate::scalar::Scalar;
use core::ops::{Add, AddAssign};

/// Spatial inertia of a rigid body (or a sum of them) in some frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<S> {
    /// Mass `m` [kg].
    pub mass: S,
    /// First moment of mass `h = m·c` about the origin [kg·m], `c` the centre of mass.
    pub first_moment: Vector3<S>,
    /// Rotational inertia about the frame's origin [kg·m²].
    pub rotational: Symmetric3<S>,
}

impl<S: Scalar> Inertia<S> {
    /// The zero inertia.
    pub fn zero() -> Self {
        Inertia { mass: S::zero(), first_moment: Vector3::zero(), rotational: Symmetric3::zero() }
    }
    /// From mass, centre of mass `c` and rotational inertia `I_c` about the centre of mass
    /// (both in this frame): `I_o = I_c + m (|c|² I − c cᵀ)`.
    pub fn from_mass_com_inertia(mass: S, com: Vector3<S>, inertia_at_com: Symmetric3<S>) -> Self {
        Inertia {
            mass,
            first_moment: com.scale(mass),
            rotational: inertia_at_com + Symmetric3::minus_skew_squared(&com).scale(mass),
        }
    }
    /// The momentum `I · m` of the body moving with twist `m = (v, ω)`:
    /// `(m v − h × ω, I_o ω + h × v)`.
    pub fn mul_motion(&self, m: &Motion<S>) -> Force<S> {
        Force::new(
            m.linear.scale(self.mass) - self.first_moment.cross(&m.angular),
            self.rotational.mul_vec(&m.angular) + self.first_moment.cross(&m.linear),
        )
    }
    /// The same inertia seen from frame `a`, given `aXb` (this inertia is in `b`):
    /// `h' = R h + m p`, `I' = R I Rᵀ − m [p]×² − ([p]×[Rh]× + [Rh]×[p]×)`.
    pub fn transformed(&self, x: &Transform<S>) -> Self {
        let rh = x.rotation.mul_vec(&self.first_moment);
        let p = &x.translation;
        Inertia {
            mass: self.mass,
            first_moment: rh + p.scale(self.mass),
            rotational: self.rotational.rotate(&x.rotation) + Symmetric3::minus_skew_squared(p).scale(self.mass)
                - Symmetric3::skew_product_sum(p, &rh),
        }
    }
    /// Time derivative of this inertia when it is expressed in a fixed frame and the body moves
    /// with spatial velocity `m = (v, ω)` (in that frame):
    /// `ṁ = 0`, `ḣ = m v + ω × h`, `İ = [ω]× I − I [ω]× − ([v]×[h]× + [h]×[v]×)`.
    pub fn time_derivative(&self, m: &Motion<S>) -> Self {
        Inertia {
            mass: S::zero(),
            first_moment: m.linear.scale(self.mass) + m.angular.cross(&self.first_moment),
            rotational: self.rotational.commutator_with_skew(&m.angular)
                - Symmetric3::skew_product_sum(&m.linear, &self.first_moment),
        }
    }
    /// As the 6×6 matrix blocks: `[[m·1, −[h]×], [[h]×, I_o]]`.
    pub fn to_matrix(&self) -> [[S; 6]; 6] {
        let mut out = [[S::zero(); 6]; 6];
        let hx = Matrix3::skew(&self.first_moment);
        for i in 0..3 {
            out[i][i] = self.mass;
            for j in 0..3 {
                out[i][3 + j] = -hx.0[i][j];
                out[3 + i][j] = hx.0[i][j];
                out[3 + i][3 + j] = self.rotational.get(i, j);
            }
        }
        out
    }
}

impl Inertia<f64> {
    /// The same inertia in centre-of-mass form `(c, I_c)`: `c = h / m` and the rotational inertia
    /// about the CoM, `I_c = I_o − m·(−[c]×²)`; `None` when massless.
    ///
    /// An off-diagonal entry of `I_c` is set to exactly 0 when it is at the level of the rounding of
    /// that subtraction (≤ 8 ε of the magnitudes that produced it): a URDF tensor written diagonal
    /// about its CoM stays diagonal, so that products with it cost 3 multiplications, not 15.
    pub fn at_com(&self) -> Option<(Vector3<f64>, Symmetric3<f64>)> {
        if self.mass <= 0.0 {
            return None;
        }
        let c = self.first_moment.scale(1.0 / self.mass);
        let shift = Symmetric3::minus_skew_squared(&c).scale(self.mass);
        let mut ic = self.rotational - shift;
        for k in [1, 2, 4] {
            let size = self.rotational.0[k].abs() + shift.0[k].abs();
            if ic.0[k].abs() <= 8.0 * f64::EPSILON * size {
                ic.0[k] = 0.0;
            }
        }
        Some((c, ic))
    }

    /// `Y · m` for this constant inertia, in centre-of-mass form (Pinocchio's):
    /// `f_lin = m (v − c × ω)`, `f_ang = I_c ω + c × f_lin`. Equal to `self.cast().mul_motion(m)`
    /// in real arithmetic; fewer operations whenever `I_c` has zero entries, never more.
    pub fn mul_motion_const<S: Scalar>(&self, m: &Motion<S>) -> Force<S> {
        match self.at_com() {
            Some((c, ic)) => {
                let c: Vector3<S> = c.cast();
                let linear = (m.linear - c.cross(&m.angular)).scale(S::constant(self.mass));
                let angular = ic.cast::<S>().mul_vec(&m.angular) + c.cross(&linear);
                Force::new(linear, angular)
            }
            None => self.cast::<S>().mul_motion(m),
        }
    }

    /// Converts constants into any scalar.
    /// This constant inertia moved by `x` (as [`Inertia::transformed`]), computed in
    /// centre-of-mass form: `c' = R c + p`, `I_o' = R I_c Rᵀ + m·(−[c']×²)`. Equal in real
    /// arithmetic; fewer operations whenever `I_c` has zero entries (a diagonal `I_c` makes
    /// `R I_c Rᵀ` 39 operations instead of 75).
    pub fn transformed_const<S: Scalar>(&self, x: &Transform<S>) -> Inertia<S> {
        match self.at_com() {
            Some((c, ic)) => {
                let m = S::constant(self.mass);
                let moved = x.act_point(&c.cast());
                Inertia {
                    mass: m,
                    first_moment: moved.scale(m),
                    rotational: ic.cast::<S>().rotate(&x.rotation) + Symmetric3::minus_skew_squared(&moved).scale(m),
                }
            }
            None => self.cast::<S>().transformed(x),
        }
    }

    pub fn cast<T: Scalar>(&self) -> Inertia<T> {
        Inertia {
            mass: T::constant(self.mass),
            first_moment: self.first_moment.cast(),
            rotational: self.rotational.cast(),
        }
    }
}

impl<S: Scalar> Add for Inertia<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Inertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rotational: self.rotational + o.rotational,
        }
    }
}
impl<S: Scalar> AddAssign for Inertia<S> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
