//! A configuration of a serial chain's joints: up to [`MAX_JOINTS`] values, stored inline so a
//! configuration is `Copy` and the simulator's per-step loops allocate nothing.
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::ops::{Deref, DerefMut};

/// The most joints a chain may have (the Panda has 7).
pub const MAX_JOINTS: usize = 8;

/// Joint values (rad for revolute joints, m for prismatic), in chain order. The slots past
/// `len` are always 0, so equality and hashing see only the configuration.
#[derive(Clone, Copy, PartialEq)]
pub struct Joints {
    len: u8,
    values: [f64; MAX_JOINTS],
}

impl Joints {
    /// `n` zeros. Panics if `n > MAX_JOINTS`: chains are checked against that bound when built.
    pub fn zeros(n: usize) -> Self {
        assert!(
            n <= MAX_JOINTS,
            "{n} joints exceed MAX_JOINTS = {MAX_JOINTS}"
        );
        Joints {
            len: n as u8,
            values: [0.0; MAX_JOINTS],
        }
    }

    /// The values of `a` (usable in constants).
    pub const fn from_array<const N: usize>(a: [f64; N]) -> Self {
        const { assert!(N <= MAX_JOINTS) };
        let mut values = [0.0; MAX_JOINTS];
        let mut k = 0;
        while k < N {
            values[k] = a[k];
            k += 1;
        }
        Joints {
            len: N as u8,
            values,
        }
    }

    /// `n` values `f(0), …, f(n − 1)`.
    pub fn from_fn(n: usize, mut f: impl FnMut(usize) -> f64) -> Self {
        let mut q = Joints::zeros(n);
        for (k, v) in q.iter_mut().enumerate() {
            *v = f(k);
        }
        q
    }

    /// The values of `slice`, or `None` when it has more than [`MAX_JOINTS`].
    pub fn try_from_slice(slice: &[f64]) -> Option<Self> {
        (slice.len() <= MAX_JOINTS).then(|| Joints::from_fn(slice.len(), |k| slice[k]))
    }

    /// The values of `slice`; panics past [`MAX_JOINTS`] (for slices sized by a chain).
    pub fn from_slice(slice: &[f64]) -> Self {
        Joints::from_fn(slice.len(), |k| slice[k])
    }

    /// `f` applied to every value.
    pub fn map(&self, mut f: impl FnMut(f64) -> f64) -> Self {
        Joints::from_fn(self.len(), |k| f(self[k]))
    }

    /// `f(self[k], other[k])` for every joint (both have the same length).
    pub fn zip_map(&self, other: &Joints, mut f: impl FnMut(f64, f64) -> f64) -> Self {
        debug_assert_eq!(self.len(), other.len());
        Joints::from_fn(self.len(), |k| f(self[k], other[k]))
    }

    /// `self − other`.
    pub fn sub(&self, other: &Joints) -> Self {
        self.zip_map(other, |a, b| a - b)
    }

    /// The largest change of any joint between `self` and `other` (the max-norm distance).
    pub fn max_change(&self, other: &Joints) -> f64 {
        (0..self.len()).fold(0.0f64, |m, k| m.max((other[k] - self[k]).abs()))
    }

    /// The first four values, for the 4-DoF arm's closed forms and networks.
    pub fn as4(&self) -> [f64; 4] {
        debug_assert_eq!(self.len(), 4);
        [
            self.values[0],
            self.values[1],
            self.values[2],
            self.values[3],
        ]
    }
}

impl Deref for Joints {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.values[..self.len as usize]
    }
}

impl AsRef<[f64]> for Joints {
    fn as_ref(&self) -> &[f64] {
        self
    }
}

impl DerefMut for Joints {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.values[..self.len as usize]
    }
}

impl<'a> IntoIterator for &'a Joints {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<const N: usize> From<[f64; N]> for Joints {
    fn from(a: [f64; N]) -> Self {
        Joints::from_array(a)
    }
}

impl<const N: usize> PartialEq<[f64; N]> for Joints {
    fn eq(&self, other: &[f64; N]) -> bool {
        **self == other[..]
    }
}

impl std::fmt::Debug for Joints {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl Serialize for Joints {
    /// As a sequence, exactly as a `[f64; N]` array serializes.
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        (**self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Joints {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        Joints::try_from_slice(&v).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "{} joint values, more than the {MAX_JOINTS} a chain may have",
                v.len()
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serializes_as_the_array_it_came_from() {
        let a = [0.1, -2.5, 3.0, 1e-9];
        let q = Joints::from(a);
        assert_eq!(
            serde_json::to_string(&q).unwrap(),
            serde_json::to_string(&a).unwrap()
        );
        let back: Joints = serde_json::from_str(&serde_json::to_string(&q).unwrap()).unwrap();
        assert_eq!(back, q);
        assert_eq!(back.len(), 4);
    }

    #[test]
    fn too_many_values_are_an_error_not_a_panic() {
        let nine = serde_json::to_string(&[0.0; 9]).unwrap();
        let err = serde_json::from_str::<Joints>(&nine).unwrap_err();
        assert!(err.to_string().contains("9 joint values"), "{err}");
        assert!(Joints::try_from_slice(&[0.0; 9]).is_none());
    }

    #[test]
    fn equality_sees_only_the_configuration() {
        let mut a = Joints::zeros(3);
        a[1] = 2.0;
        assert_eq!(a, Joints::from([0.0, 2.0, 0.0]));
        assert_ne!(a, Joints::from([0.0, 2.0, 0.0, 0.0]));
        assert_eq!(a.map(|v| v * 2.0)[1], 4.0);
        assert_eq!(a.sub(&a), Joints::zeros(3));
    }
}
