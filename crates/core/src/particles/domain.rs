//! The computational box and its periodic axes.

use crate::Vector;

/// An axis-aligned box; along periodic axes positions wrap and distances use the minimum image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<const D: usize> {
    /// Lower corner.
    pub min: Vector<D>,
    /// Upper corner.
    pub max: Vector<D>,
    /// Which axes are periodic.
    pub periodic: [bool; D],
}

impl<const D: usize> Domain<D> {
    /// Minimum-image form of a separation vector `d = x_i − x_j` between positions that lie
    /// within half a box length of the box (true during a step, see `Simulation`).
    #[inline]
    pub fn minimum_image(&self, mut d: Vector<D>) -> Vector<D> {
        for a in 0..D {
            if self.periodic[a] {
                // Branches instead of `round`: this runs for every candidate pair.
                let l = self.max[a] - self.min[a];
                if d[a] > 0.5 * l {
                    d[a] -= l;
                } else if d[a] < -0.5 * l {
                    d[a] += l;
                }
            }
        }
        d
    }

    /// Whether some axis is periodic.
    pub fn has_periodic_axis(&self) -> bool {
        self.periodic.contains(&true)
    }

    /// Brings a position back into [min, max) along periodic axes.
    #[inline]
    pub fn wrap(&self, mut x: Vector<D>) -> Vector<D> {
        for a in 0..D {
            if self.periodic[a] {
                let l = self.max[a] - self.min[a];
                let mut s = x[a] - self.min[a];
                s -= l * (s / l).floor();
                // `floor` can leave s == l after rounding; keep the half-open interval.
                if s >= l {
                    s -= l;
                }
                x[a] = self.min[a] + s;
            }
        }
        x
    }
}
