//! The paper's simplified motivation module: each time a need is satisfied, the next need to
//! satisfy is drawn uniformly at random from the motivation space.

use rand::{Rng, RngExt};

/// Draws the index of the next active need among `needs` needs (uniform; `needs > 0`).
pub fn draw_need<R: Rng + ?Sized>(needs: usize, rng: &mut R) -> usize {
    rng.random_range(0..needs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Role, stream};

    #[test]
    fn needs_are_drawn_uniformly() {
        let mut rng = stream(5, 0, 0, Role::Robot, 0);
        let mut counts = [0u32; 3];
        for _ in 0..30_000 {
            counts[draw_need(3, &mut rng)] += 1;
        }
        assert!(
            counts.iter().all(|c| (9_400..10_600).contains(c)),
            "{counts:?}"
        );
    }
}
