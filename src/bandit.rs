//! Tabular and contextual bandits with the paper's update rule (Eq. 2) and greedy choice (Eq. 3).
//!
//! Pure learning code: no ECS, no allocation on the per-iteration path.

use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

/// The paper's update, Q <- (h-1)/h Q + R; under a constant reward R it converges to h R.
#[inline]
pub fn discounted_update(q: f32, reward: f32, h: f32) -> f32 {
    (h - 1.0) / h * q + reward
}

/// Index of the largest value, ties broken uniformly at random (Eq. 3's greedy choice);
/// `None` for an empty slice. The values are finite (Q-values: sums of finite rewards).
///
/// Draws from `rng` only when there is a tie, once: the pick among the tied values, in index
/// order. A tie-free choice consumes no randomness.
pub fn argmax_random_tie<R: Rng + ?Sized>(values: &[f32], rng: &mut R) -> Option<usize> {
    if values.is_empty() {
        return None;
    }
    if values.len() > 64 {
        return argmax_long(values, rng);
    }
    debug_assert!(values.iter().all(|v| v.is_finite()), "Q-values are finite");
    let mut mask = maxima_of(values);
    if mask & (mask - 1) != 0 {
        let pick = rng.random_range(0..mask.count_ones());
        for _ in 0..pick {
            mask &= mask - 1;
        }
    }
    Some(mask.trailing_zeros() as usize)
}

/// [`argmax_random_tie`] for rows longer than a mask holds: the same result and draws.
fn argmax_long<R: Rng + ?Sized>(values: &[f32], rng: &mut R) -> Option<usize> {
    let top = values.iter().copied().reduce(larger)?;
    let ties = values.iter().filter(|&&v| v == top).count() as u32;
    let pick = if ties > 1 {
        rng.random_range(0..ties)
    } else {
        0
    };
    (values.iter().enumerate())
        .filter(|&(_, &v)| v == top)
        .nth(pick as usize)
        .map(|(i, _)| i)
}

/// The larger of `m` and `v` by `>`: `m` when they compare equal (as the scans keep the first
/// of equal values).
#[inline]
fn larger(m: f32, v: f32) -> f32 {
    if v > m { v } else { m }
}

/// The maxima of 1 to 64 finite values, as bits (bit i: `values[i]` is a largest value).
fn maxima_of(values: &[f32]) -> u64 {
    debug_assert!((1..=64).contains(&values.len()), "1 to 64 values");
    #[cfg(all(target_arch = "x86_64", target_feature = "sse"))]
    // SAFETY: this build targets CPUs with SSE (`target_feature = "sse"`, on by default on
    // x86_64), so the CPU running it has the instructions.
    return unsafe { maxima(values) };
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse")))]
    return maxima_plain(values);
}

/// The maxima of 1 to 64 finite values, as bits: [`maxima_plain`] four values at a time, with
/// SSE (when adopted, 228 -> 178 instructions per choice in `paper_motor` and 8 % of its wall
/// time; the scalar scan's branches mispredict on random Q-values). The last values, fewer
/// than four, are padded with the first, which cannot raise the maximum, and their padding
/// bits dropped.
#[cfg(all(target_arch = "x86_64", target_feature = "sse"))]
#[target_feature(enable = "sse")]
fn maxima(values: &[f32]) -> u64 {
    use std::arch::x86_64::*;
    let (chunks, rest) = values.as_chunks::<4>();
    let mut tail = [values[0]; 4];
    // Value by value: at most three, where a slice copy would call `memcpy`.
    for (t, &v) in tail.iter_mut().zip(rest) {
        *t = v;
    }
    let load = |c: &[f32; 4]| _mm_setr_ps(c[0], c[1], c[2], c[3]);
    let mut top = load(&tail);
    for c in chunks {
        top = _mm_max_ps(top, load(c));
    }
    let top = _mm_max_ps(top, _mm_movehl_ps(top, top));
    let top = _mm_max_ss(top, _mm_shuffle_ps::<1>(top, top));
    let top = _mm_shuffle_ps::<0>(top, top);
    let bits = |c: &[f32; 4]| _mm_movemask_ps(_mm_cmpeq_ps(load(c), top)) as u64;
    let mut maxima = 0u64;
    for (j, c) in chunks.iter().enumerate() {
        maxima |= bits(c) << (4 * j);
    }
    if !rest.is_empty() {
        maxima |= (bits(&tail) & ((1 << rest.len()) - 1)) << (4 * chunks.len());
    }
    maxima
}

/// The maxima of 1 to 64 finite values, as bits, one value at a time: the other targets' path,
/// and the reference of [`maxima`]'s property test.
#[cfg(any(test, not(all(target_arch = "x86_64", target_feature = "sse"))))]
fn maxima_plain(values: &[f32]) -> u64 {
    let top = values.iter().copied().fold(values[0], larger);
    (values.iter().enumerate()).fold(0, |bits, (i, &v)| bits | u64::from(v == top) << i)
}

/// Action values: one row per key, one column per arm, row-major with a fixed column capacity
/// so that adding an arm never moves memory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QTable {
    arms: usize,
    capacity: usize,
    /// Row-major values; a robot's usual table (a few contexts of ~20 arms) is stored inline,
    /// so walking many robots' tables streams through memory.
    #[serde(with = "crate::packed")]
    values: SmallVec<[f32; 128]>,
}

impl QTable {
    /// An empty table with `arms` arms and room for `capacity >= arms` arms per row.
    pub fn new(arms: usize, capacity: usize) -> Self {
        assert!(
            arms <= capacity,
            "a Q-table holds at most its capacity of arms"
        );
        Self {
            arms,
            capacity,
            values: SmallVec::new(),
        }
    }

    /// A table of `rows` rows of zeros, `arms` arms, and room for `capacity >= arms` arms per
    /// row.
    pub fn with_rows(arms: usize, capacity: usize, rows: usize) -> Self {
        let mut table = Self::new(arms, capacity);
        table.values = smallvec::smallvec![0.0; rows * capacity];
        table
    }

    /// Number of rows (keys or contexts).
    pub fn rows(&self) -> usize {
        self.values.len().checked_div(self.capacity).unwrap_or(0)
    }

    /// Number of arms in every row.
    pub fn arms(&self) -> usize {
        self.arms
    }

    /// The values of row `row`, one per arm.
    pub fn row(&self, row: usize) -> &[f32] {
        let start = row * self.capacity;
        &self.values[start..start + self.arms]
    }

    /// Mutable values of row `row`, one per arm.
    pub fn row_mut(&mut self, row: usize) -> &mut [f32] {
        let start = row * self.capacity;
        &mut self.values[start..start + self.arms]
    }

    /// Makes room for `rows` more rows without reallocating.
    pub fn reserve_rows(&mut self, rows: usize) {
        self.values.reserve_exact(rows * self.capacity);
    }

    /// Appends a row whose values all start at zero; returns its index.
    pub fn push_row(&mut self) -> usize {
        self.values.resize(self.values.len() + self.capacity, 0.0);
        self.rows() - 1
    }

    /// Adds an arm to every row, starting at `value`; returns its index, or `None` when full.
    pub fn push_arm(&mut self, value: f32) -> Option<usize> {
        if self.arms == self.capacity {
            return None;
        }
        for row in self.values.chunks_exact_mut(self.capacity) {
            row[self.arms] = value;
        }
        self.arms += 1;
        Some(self.arms - 1)
    }

    /// Applies the paper's update to one entry with reward `reward` and horizon `h`.
    pub fn update(&mut self, row: usize, arm: usize, reward: f32, h: f32) {
        let q = &mut self.values[row * self.capacity + arm];
        *q = discounted_update(*q, reward, h);
    }

    /// Greedy choice in `row` with random ties; with probability `epsilon` a uniform arm instead.
    ///
    /// # Panics
    /// If the table has no arm.
    #[inline]
    pub fn choose<R: Rng + ?Sized>(&self, row: usize, epsilon: f32, rng: &mut R) -> usize {
        if epsilon > 0.0 && rng.random::<f32>() < epsilon {
            return rng.random_range(0..self.arms);
        }
        argmax_random_tie(self.row(row), rng).expect("a Q-table row has at least one arm")
    }
}

/// A context: the set of perceptual features present, as bits of a word (`width` bits used).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Context {
    /// Feature bits; bit i set means feature i is present.
    pub bits: u64,
    /// How many bits are meaningful (at most 64).
    pub width: u8,
}

impl Context {
    /// Similarity between two contexts: the number of features on which they agree
    /// (present in both or absent in both), from 0 to `width`.
    pub fn similarity(self, other: Context) -> u32 {
        let mask = if self.width >= 64 {
            u64::MAX
        } else {
            (1u64 << self.width) - 1
        };
        u32::from(self.width) - ((self.bits ^ other.bits) & mask).count_ones()
    }
}

/// A Q-row per context; a new context starts as a copy of the most similar known one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContextualBandit {
    contexts: SmallVec<[Context; 8]>,
    table: QTable,
}

impl ContextualBandit {
    /// A bandit with no context yet, `arms` arms and room for `capacity` arms.
    pub fn new(arms: usize, capacity: usize) -> Self {
        Self {
            contexts: SmallVec::new(),
            table: QTable::new(arms, capacity),
        }
    }

    /// Makes room for `contexts` more contexts without reallocating.
    pub fn reserve(&mut self, contexts: usize) {
        self.contexts.reserve_exact(contexts);
        self.table.reserve_rows(contexts);
    }

    /// The known contexts, in the order they were met.
    pub fn contexts(&self) -> &[Context] {
        &self.contexts
    }

    /// The action values, one row per known context.
    pub fn table(&self) -> &QTable {
        &self.table
    }

    /// The row of `context`, creating it when new: as a copy of the most similar known context
    /// (ties go to the one met first) or, for the very first context, filled by `first`.
    #[inline]
    pub fn row_for(&mut self, context: Context, first: impl FnOnce(&mut [f32])) -> usize {
        match self.contexts.iter().position(|&c| c == context) {
            Some(row) => row,
            None => self.new_row(context, first),
        }
    }

    /// The row of `context`, met for the first time (see [`ContextualBandit::row_for`]): a
    /// few times a run, so kept out of line from the search that finds known contexts.
    #[cold]
    #[inline(never)]
    fn new_row(&mut self, context: Context, first: impl FnOnce(&mut [f32])) -> usize {
        let source = self
            .contexts
            .iter()
            .enumerate()
            .max_by_key(|&(i, c)| (c.similarity(context), std::cmp::Reverse(i)))
            .map(|(i, _)| i);
        let row = self.table.push_row();
        self.contexts.push(context);
        match source {
            Some(source) => {
                let (arms, capacity) = (self.table.arms, self.table.capacity);
                self.table
                    .values
                    .copy_within(source * capacity..source * capacity + arms, row * capacity);
            }
            None => first(self.table.row_mut(row)),
        }
        row
    }

    /// Adds an arm (a newly acquired word) to every context, starting at `value`.
    pub fn push_arm(&mut self, value: f32) -> Option<usize> {
        self.table.push_arm(value)
    }

    /// Applies the paper's update to (row, arm).
    pub fn update(&mut self, row: usize, arm: usize, reward: f32, h: f32) {
        self.table.update(row, arm, reward, h);
    }

    /// The value of (row, arm).
    pub fn value(&self, row: usize, arm: usize) -> f32 {
        self.table.row(row)[arm]
    }

    /// Sets the value of (row, arm).
    pub fn set_value(&mut self, row: usize, arm: usize, value: f32) {
        self.table.row_mut(row)[arm] = value;
    }

    /// Greedy choice in `row` (see [`QTable::choose`]).
    pub fn choose<R: Rng + ?Sized>(&self, row: usize, epsilon: f32, rng: &mut R) -> usize {
        self.table.choose(row, epsilon, rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Role, stream};
    use proptest::prelude::*;

    #[test]
    fn constant_reward_converges_to_h_times_reward() {
        for h in [2.0f32, 4.0, 10.0] {
            let mut q = 0.0;
            for _ in 0..400 {
                q = discounted_update(q, 1.0, h);
            }
            assert!((q - h).abs() < 1e-3, "h = {h}: q = {q}");
            assert_eq!(discounted_update(h, 1.0, h), h, "h R is the fixed point");
        }
    }

    #[test]
    fn ties_are_broken_uniformly() {
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        let values = [0.5, 1.0, 0.2, 1.0, 1.0];
        let mut counts = [0u32; 5];
        for _ in 0..30_000 {
            counts[argmax_random_tie(&values, &mut rng).unwrap()] += 1;
        }
        assert_eq!([counts[0], counts[2]], [0, 0]);
        for c in [counts[1], counts[3], counts[4]] {
            assert!((9_000..11_000).contains(&c), "{counts:?}");
        }
    }

    #[test]
    fn ties_in_a_long_row_are_chosen_too() {
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        let row = [1.0f32; 70];
        let picks: Vec<usize> = (0..3_000)
            .map(|_| argmax_random_tie(&row, &mut rng).unwrap())
            .collect();
        assert!(picks.iter().any(|&i| i >= 64) && picks.iter().all(|&i| i < 70));
    }

    #[test]
    fn a_unique_maximum_is_chosen_without_randomness() {
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        let before = rng.clone();
        assert_eq!(argmax_random_tie(&[0.1, 0.9, 0.3], &mut rng), Some(1));
        assert_eq!(rng, before);
        assert_eq!(argmax_random_tie(&[], &mut rng), None);
    }

    #[test]
    fn new_context_copies_the_most_similar() {
        let mut bandit = ContextualBandit::new(3, 5);
        let a = Context {
            bits: 0b1001,
            width: 4,
        };
        let b = Context {
            bits: 0b1010,
            width: 4,
        };
        let near_a = Context {
            bits: 0b0001,
            width: 4,
        };
        let row_a = bandit.row_for(a, |row| row.copy_from_slice(&[1.0, 2.0, 3.0]));
        bandit.update(row_a, 0, 1.0, 4.0);
        let row_b = bandit.row_for(b, |_| unreachable!("only the first context is filled"));
        assert_eq!(bandit.table().row(row_b), &[1.75, 2.0, 3.0]);
        bandit.set_value(row_b, 2, -5.0);
        let row_c = bandit.row_for(near_a, |_| unreachable!());
        assert_eq!(
            bandit.table().row(row_c),
            &[1.75, 2.0, 3.0],
            "copied from a, not b"
        );
        assert_eq!(
            bandit.row_for(b, |_| unreachable!()),
            row_b,
            "known contexts are found"
        );
        assert_eq!(bandit.contexts().len(), 3);
    }

    #[test]
    fn similarity_ties_go_to_the_first_context() {
        let mut bandit = ContextualBandit::new(1, 1);
        bandit.row_for(
            Context {
                bits: 0b01,
                width: 2,
            },
            |row| row[0] = 7.0,
        );
        bandit.row_for(
            Context {
                bits: 0b10,
                width: 2,
            },
            |_| (),
        );
        bandit.set_value(1, 0, 9.0);
        let row = bandit.row_for(
            Context {
                bits: 0b11,
                width: 2,
            },
            |_| (),
        );
        assert_eq!(bandit.value(row, 0), 7.0);
    }

    #[test]
    fn pushed_arms_reach_every_row_and_stop_at_capacity() {
        let mut table = QTable::new(1, 2);
        table.push_row();
        table.push_row();
        assert_eq!(table.push_arm(0.5), Some(1));
        assert_eq!(table.row(0), &[0.0, 0.5]);
        assert_eq!(table.row(1), &[0.0, 0.5]);
        assert_eq!(table.push_arm(0.5), None);
    }

    #[test]
    fn epsilon_one_explores_every_arm() {
        let mut table = QTable::new(4, 4);
        table.push_row();
        table.row_mut(0)[2] = 10.0;
        let mut rng = stream(3, 0, 0, Role::Robot, 0);
        let mut seen = [false; 4];
        for _ in 0..200 {
            seen[table.choose(0, 1.0, &mut rng)] = true;
        }
        assert_eq!(seen, [true; 4]);
        assert_eq!(table.choose(0, 0.0, &mut rng), 2);
    }

    proptest! {
        #[test]
        fn update_stays_within_the_reward_bounds(q0 in -10.0f32..10.0, h in 1.5f32..20.0, n in 1usize..200) {
            // With rewards in [-1, 1] the value stays within [-h, h] once it starts there.
            let q0 = q0.clamp(-h, h);
            let mut q = q0;
            for i in 0..n {
                q = discounted_update(q, if i % 3 == 0 { -1.0 } else { 1.0 }, h);
                prop_assert!(q.abs() <= h + 1e-4);
            }
        }

        #[test]
        fn greedy_choice_is_a_maximum(values in proptest::collection::vec(-3i8..3, 1..20), seed in 0u64..1000) {
            let values: Vec<f32> = values.into_iter().map(f32::from).collect();
            let mut rng = stream(seed, 0, 0, Role::Robot, 0);
            let i = argmax_random_tie(&values, &mut rng).unwrap();
            prop_assert!(values.iter().all(|&v| v <= values[i]));
        }

        #[test]
        fn maxima_match_the_plain_scan(
            values in proptest::collection::vec(-3i8..3, 1..65),
            zeros in proptest::collection::vec(proptest::bool::ANY, 64),
        ) {
            let values: Vec<f32> = (values.iter().zip(&zeros))
                .map(|(&v, &negative)| if v == 0 && negative { -0.0 } else { f32::from(v) / 4.0 })
                .collect();
            prop_assert_eq!(maxima_of(&values), maxima_plain(&values));
        }

        #[test]
        fn greedy_choice_picks_each_maximum_alike(
            values in proptest::collection::vec(-3i8..3, 1..80),
            zeros in proptest::collection::vec(proptest::bool::ANY, 80),
            seed in 0u64..100,
        ) {
            // Eq. 3: an arm of the largest value, uniform among ties. Small integers make
            // ties common; both signs of zero compare equal.
            let values: Vec<f32> = (values.iter().zip(&zeros))
                .map(|(&v, &negative)| if v == 0 && negative { -0.0 } else { f32::from(v) })
                .collect();
            let top = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let maxima: Vec<usize> = (0..values.len()).filter(|&i| values[i] == top).collect();
            let mut rng = stream(seed, 0, 0, Role::Robot, 0);
            let mut counts = vec![0u32; values.len()];
            let draws = 200 * maxima.len() as u32;
            for _ in 0..draws {
                counts[argmax_random_tie(&values, &mut rng).unwrap()] += 1;
            }
            for (i, &c) in counts.iter().enumerate() {
                if maxima.contains(&i) {
                    // Each maximum is picked 200 times on average; far fewer means it is
                    // neglected (the bound fails with probability below 1e-9 per value).
                    prop_assert!(c > 100, "maximum {} picked {} of {} times", i, c, draws);
                } else {
                    prop_assert_eq!(c, 0, "value {} is not a maximum", i);
                }
            }
        }
    }
}
