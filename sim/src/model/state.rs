//! A stance state `[q; q']` of run-time length 2n in fixed, inline storage.
//!
//! The simulator does not know a model's number of coordinates at compile time, yet the
//! integrator must not touch the heap: a [`State`] holds up to [`MAX_STATE`] values inline and
//! exposes the first `len` of them as a slice.

use crate::integrate::OdeState;

/// Most generalized coordinates a model may have (generated code checks this at compile time).
pub const MAX_DOF: usize = 16;
/// Most state components: coordinates and velocities.
pub const MAX_STATE: usize = 2 * MAX_DOF;

/// A state of `len <= MAX_STATE` components; components beyond `len` are zero and unused.
#[derive(Clone, Copy)]
pub struct State {
    len: usize,
    x: [f64; MAX_STATE],
}

impl State {
    /// The zero state of a model with `dof` coordinates; `None` if `dof` exceeds [`MAX_DOF`].
    pub fn zeros(dof: usize) -> Option<Self> {
        (dof <= MAX_DOF).then_some(Self {
            len: 2 * dof,
            x: [0.0; MAX_STATE],
        })
    }

    /// A copy of `v`; `None` if it has more than [`MAX_STATE`] components.
    pub fn from_slice(v: &[f64]) -> Option<Self> {
        if v.len() > MAX_STATE {
            return None;
        }
        let mut x = [0.0; MAX_STATE];
        x[..v.len()].copy_from_slice(v);
        Some(Self { len: v.len(), x })
    }

    /// Number of generalized coordinates n (half the length).
    pub fn dof(&self) -> usize {
        self.len / 2
    }
}

/// The empty state (length 0).
impl Default for State {
    fn default() -> Self {
        Self {
            len: 0,
            x: [0.0; MAX_STATE],
        }
    }
}

impl std::ops::Deref for State {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.x[..self.len]
    }
}

impl std::ops::DerefMut for State {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.x[..self.len]
    }
}

impl AsRef<[f64]> for State {
    fn as_ref(&self) -> &[f64] {
        self
    }
}

impl AsMut<[f64]> for State {
    fn as_mut(&mut self) -> &mut [f64] {
        self
    }
}

impl<'a> IntoIterator for &'a State {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl PartialEq for State {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

impl std::fmt::Debug for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        (**self).fmt(f)
    }
}

impl OdeState for State {
    fn zeros_like(&self) -> Self {
        Self {
            len: self.len,
            x: [0.0; MAX_STATE],
        }
    }
    /// Zeroes only when the length changes (so components beyond `len` stay zero); a buffer
    /// reused at the same length keeps its old values, 264 bytes not written per buffer.
    fn reshape_like(&mut self, like: &Self) {
        if self.len != like.len {
            *self = like.zeros_like();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_is_its_first_len_components() {
        let mut s = State::from_slice(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        s[3] = 5.0;
        assert_eq!(&*s, &[1.0, 2.0, 3.0, 5.0]);
        assert_eq!(s.dof(), 2);
        assert_eq!(s.zeros_like().len(), 4);
        assert_eq!(
            State::zeros(2).unwrap(),
            State::from_slice(&[0.0; 4]).unwrap()
        );
    }

    #[test]
    fn too_many_coordinates_are_refused() {
        assert!(State::zeros(MAX_DOF + 1).is_none());
        assert!(State::from_slice(&[0.0; MAX_STATE + 1]).is_none());
    }
}
