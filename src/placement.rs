//! Where objects stand: the table in front of the robot, the places objects rest at, and where
//! an object that is let go comes to rest.
//!
//! Pure geometry, shared by both physics modes. Root frame, metres, z up; the floor is z = 0.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// How far the table reaches beyond the objects' homes and the points it reaches under, metres.
const MARGIN: f64 = 0.1;

/// A horizontal slab under the objects' homes, reaching toward the robot's body and under the
/// caregiver's hand, so that what a take brings to the body or a give lets go of with no hand
/// held out lands on it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Table {
    /// The slab's corner with the lowest x and y.
    pub lo: DVec2,
    /// The slab's corner with the highest x and y.
    pub hi: DVec2,
    /// The top face's height: where the lowest home's cube (half size `half`) has its bottom.
    pub top: f64,
}

impl Table {
    /// The table under `homes` (object centres) and `reach_to` (only their x and y), `MARGIN`
    /// plus an object's half size `half` beyond them all around; `None` without homes.
    pub fn new(homes: &[DVec3], reach_to: &[DVec3], half: f64) -> Option<Self> {
        let first = *homes.first()?;
        let (lo, hi) = homes
            .iter()
            .chain(reach_to)
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let margin = DVec2::splat(MARGIN + half);
        let bottom = homes.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        Some(Self {
            lo: lo.truncate() - margin,
            hi: hi.truncate() + margin,
            top: bottom - half,
        })
    }

    /// Whether the point `(x, y)` is over the table.
    pub fn covers(&self, at: DVec3) -> bool {
        let at = at.truncate();
        at.cmpge(self.lo).all() && at.cmple(self.hi).all()
    }
}

/// Where an object of half size `half` let go at `at` comes to rest, falling straight down:
/// on `table` if it is over it and above its top, otherwise on the floor.
pub fn rest(table: Option<&Table>, at: DVec3, half: f64) -> DVec3 {
    let support = table
        .filter(|t| t.covers(at) && at.z - half >= t.top - 1e-9)
        .map_or(0.0, |t| t.top);
    DVec3::new(at.x, at.y, support + half)
}

/// Where one object of a robot's table stands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Place {
    /// One of the scenario's places, by index: the objects' homes first, then where kinematic
    /// gestures leave objects.
    Known(u8),
    /// Where dynamic physics left it (root frame, metres).
    Free([f32; 3]),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        let homes = [DVec3::new(0.4, -0.3, 0.9), DVec3::new(0.45, -0.1, 0.92)];
        Table::new(&homes, &[DVec3::new(0.3, -0.15, 0.95)], 0.025).unwrap()
    }

    #[test]
    fn the_table_lies_under_every_home_and_the_body_point() {
        let t = table();
        assert!((t.top - 0.875).abs() < 1e-12, "under the lowest cube");
        assert!(t.covers(DVec3::new(0.3, -0.15, 2.0)));
        assert!(t.covers(DVec3::new(0.45 + 0.124, -0.3 - 0.124, 0.0)));
        assert!(!t.covers(DVec3::new(0.3 - 0.126, -0.15, 0.9)));
        assert_eq!(Table::new(&[], &[DVec3::ZERO], 0.025), None);
    }

    #[test]
    fn an_object_let_go_falls_onto_the_table_or_the_floor() {
        let t = table();
        let on_table = rest(Some(&t), DVec3::new(0.3, -0.15, 0.95), 0.025);
        assert_eq!(on_table, DVec3::new(0.3, -0.15, 0.9));
        let beside = rest(Some(&t), DVec3::new(0.0, -0.15, 0.95), 0.025);
        assert_eq!(beside, DVec3::new(0.0, -0.15, 0.025));
        let below = rest(Some(&t), DVec3::new(0.3, -0.15, 0.5), 0.025);
        assert_eq!(below.z, 0.025, "under the table top it lands on the floor");
        assert_eq!(rest(None, DVec3::new(1.0, 2.0, 3.0), 0.1).z, 0.1);
    }
}
