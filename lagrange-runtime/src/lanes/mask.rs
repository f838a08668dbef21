//! The lanes' count and their masks: the outcome of a test made on every lane.

use core::ops::{BitAnd, BitOr, Not};

/// The number of lanes of [`F64x4`](crate::lanes::F64x4) and of every [`Lanes`](crate::lanes::Lanes).
pub const LANES: usize = 4;

/// One flag per lane of four `f64` lanes: the outcome of a test made on every lane, joined with `&` and `|`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Mask4(pub [bool; LANES]);

impl Mask4 {
    /// Every lane set.
    pub const ALL: Mask4 = Mask4([true; LANES]);

    /// Whether every lane is set.
    #[inline(always)]
    #[must_use]
    pub fn all(self) -> bool {
        let [a, b, c, d] = self.0;
        a & b & c & d
    }

    /// Whether lane `l` is set.
    #[inline(always)]
    #[must_use]
    pub const fn lane(self, l: usize) -> bool {
        self.0[l]
    }
}

impl BitAnd for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitand(self, other: Mask4) -> Mask4 {
        let ([a, b, c, d], [e, g, h, i]) = (self.0, other.0);
        Mask4([a & e, b & g, c & h, d & i])
    }
}

impl BitOr for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitor(self, other: Mask4) -> Mask4 {
        let ([a, b, c, d], [e, g, h, i]) = (self.0, other.0);
        Mask4([a | e, b | g, c | h, d | i])
    }
}

impl Not for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn not(self) -> Mask4 {
        let [a, b, c, d] = self.0;
        Mask4([!a, !b, !c, !d])
    }
}
