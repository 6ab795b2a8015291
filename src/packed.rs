//! Long runs of small values in serde: packed into one byte string for binary formats, so that
//! postcard copies a robot's Q-values, weights and history in one go rather than value by
//! value (checkpoints are most of their cost in these), and a plain list for text formats
//! (RON, JSON), so that what users read is unchanged.
//!
//! Use it on a field with `#[serde(with = "crate::packed")]`.

use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use smallvec::SmallVec;
use std::fmt;
use std::marker::PhantomData;
use std::ops::Deref;

/// A value that packs into [`Pack::SIZE`] bytes, the same on every machine.
pub trait Pack: Sized {
    /// Bytes of one value.
    const SIZE: usize;
    /// Writes the value into `out`, [`Pack::SIZE`] bytes.
    fn pack(&self, out: &mut [u8]);
    /// The value in `bytes` ([`Pack::SIZE`] of them); `None` if they hold none.
    fn unpack(bytes: &[u8]) -> Option<Self>;
}

impl Pack for f32 {
    const SIZE: usize = 4;

    fn pack(&self, out: &mut [u8]) {
        out.copy_from_slice(&self.to_le_bytes());
    }

    fn unpack(bytes: &[u8]) -> Option<Self> {
        Some(f32::from_le_bytes(bytes.try_into().ok()?))
    }
}

/// Serializes `values` as a byte string, or as a list where the format is read by people.
pub fn serialize<T, C, S>(values: &C, serializer: S) -> Result<S::Ok, S::Error>
where
    T: Pack + Serialize,
    C: Deref<Target = [T]>,
    S: Serializer,
{
    if serializer.is_human_readable() {
        return serializer.collect_seq(values.iter());
    }
    // A robot's usual runs (its Q-table, its perceptrons' weights, a history of up to 512
    // steps) pack within this without allocating.
    let mut bytes: SmallVec<[u8; 1024]> = SmallVec::new();
    bytes.resize(values.len() * T::SIZE, 0);
    for (value, out) in values.iter().zip(bytes.chunks_exact_mut(T::SIZE)) {
        value.pack(out);
    }
    serializer.serialize_bytes(&bytes)
}

/// Reads values written by [`serialize`].
pub fn deserialize<'de, T, C, D>(deserializer: D) -> Result<C, D::Error>
where
    T: Pack + Deserialize<'de>,
    C: Default + Extend<T> + Deref<Target = [T]>,
    D: Deserializer<'de>,
{
    let visitor = Values(PhantomData);
    if deserializer.is_human_readable() {
        deserializer.deserialize_seq(visitor)
    } else {
        deserializer.deserialize_bytes(visitor)
    }
}

/// Reads a list or a byte string of values into a `C`.
struct Values<T, C>(PhantomData<(T, C)>);

impl<'de, T, C> Visitor<'de> for Values<T, C>
where
    T: Pack + Deserialize<'de>,
    C: Default + Extend<T>,
{
    type Value = C;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a list of values, or bytes packing {} each", T::SIZE)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<C, A::Error> {
        let mut values = C::default();
        while let Some(value) = seq.next_element()? {
            values.extend(Some(value));
        }
        Ok(values)
    }

    fn visit_bytes<E: de::Error>(self, bytes: &[u8]) -> Result<C, E> {
        if !bytes.len().is_multiple_of(T::SIZE) {
            return Err(E::invalid_length(bytes.len(), &self));
        }
        let mut values = C::default();
        for chunk in bytes.chunks_exact(T::SIZE) {
            let value = T::unpack(chunk)
                .ok_or_else(|| E::invalid_value(de::Unexpected::Bytes(chunk), &self))?;
            values.extend(Some(value));
        }
        Ok(values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Run(#[serde(with = "super")] SmallVec<[f32; 4]>);

    proptest! {
        #[test]
        fn values_read_back_in_both_kinds_of_format(values in prop::collection::vec(any::<f32>(), 0..40)) {
            let run = Run(values.iter().copied().collect());
            let bin: Run = postcard::from_bytes(&postcard::to_allocvec(&run).unwrap()).unwrap();
            let bits = |r: &Run| r.0.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(bits(&bin), bits(&run));
            let finite = Run(values.iter().copied().filter(|v| v.is_finite()).collect());
            let text: Run = ron::from_str(&ron::to_string(&finite).unwrap()).unwrap();
            prop_assert_eq!(text, finite);
        }
    }

    #[test]
    fn text_formats_show_a_list_and_binary_ones_pack_the_bytes() {
        let run = Run([1.5, -2.0].into_iter().collect());
        assert_eq!(ron::to_string(&run).unwrap(), "([1.5,-2.0])");
        let bytes = postcard::to_allocvec(&run).unwrap();
        assert_eq!(bytes[0], 8, "one length, then the bytes");
        assert_eq!(&bytes[1..5], &1.5f32.to_le_bytes());
    }

    #[test]
    fn bytes_that_do_not_pack_whole_values_are_refused() {
        let bytes = [3u8, 0, 0, 0];
        let read: Result<Run, _> = postcard::from_bytes(&bytes);
        assert!(read.is_err());
    }
}
