//! Mixed populations: the compiled robot and caregiver groups, and what each robot and
//! caregiver of a world is by its index.

use super::setup::{BodySetup, CaregiverParams, Setup};
use super::{MemoryScope, Robot, VerbModel};
use crate::caregiver::PresenceSchedule;
use crate::lexicon::Gesture;
use crate::rng::{Role, stream};
use rand::seq::SliceRandom;
use serde::Serialize;
use std::ops::Range;

/// A population's groups: every robot index of a repetition is in one robot group, every
/// caregiver index in one caregiver group, and each robot group is attended by one caregiver
/// group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Groups {
    /// Robot groups, in robot-index order.
    pub robots: Vec<RobotGroupSetup>,
    /// Caregiver groups, in caregiver-index order.
    pub caregivers: Vec<CaregiverGroupSetup>,
}

/// One robot group, validated.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotGroupSetup {
    /// Its name in the outputs.
    pub name: String,
    /// Its first robot index in a repetition.
    pub first: u32,
    /// Its robots per repetition (>= 1).
    pub count: u32,
    /// Its robots' parameters.
    pub robot: Robot,
    /// Its robots' gestures in every condition; `None`: the condition's.
    pub gestures: Option<Vec<Gesture>>,
    /// Its robots' body (an index into [`Setup::bodies`]).
    pub body: usize,
    /// Its robots' verb model: its own, or the scenario's.
    pub verb_model: Option<VerbModel>,
    /// The caregiver group that attends it (an index into [`Groups::caregivers`]).
    pub caregiver_group: usize,
}

/// One caregiver group, validated.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaregiverGroupSetup {
    /// Its name in the outputs.
    pub name: String,
    /// Its first caregiver index in a repetition.
    pub first: u32,
    /// Its caregivers per repetition (1..=robots of `attends`).
    pub count: u32,
    /// The robot groups it attends, in the order their robots are dealt (indices into
    /// [`Groups::robots`]).
    pub attends: Vec<usize>,
    /// Its caregivers' habits.
    pub caregiver: CaregiverParams,
    /// Requests a caregiver of the group answers per step (0: no limit).
    pub capacity: u32,
    /// Whose words a caregiver's memory holds.
    pub memory: MemoryScope,
    /// Its presence in every condition; `None`: the condition's.
    pub presence: Option<PresenceSchedule>,
}

impl Groups {
    /// The robot group of robot `robot` (an index of a repetition).
    pub fn robot_group(&self, robot: u32) -> usize {
        self.robots.partition_point(|g| g.first + g.count <= robot)
    }

    /// The caregiver group of caregiver `caregiver` (an index of a repetition).
    pub fn caregiver_group(&self, caregiver: u32) -> usize {
        self.caregivers
            .partition_point(|g| g.first + g.count <= caregiver)
    }

    /// The robots a caregiver group attends, in the order they are dealt to its caregivers.
    pub fn wards(&self, group: usize) -> impl Iterator<Item = u32> + '_ {
        (self.caregivers[group].attends.iter())
            .flat_map(|&g| self.robots[g].first..self.robots[g].first + self.robots[g].count)
    }
}

impl Setup {
    /// The parameters of robot `robot` (an index of a repetition): its group's, or the
    /// scenario's.
    #[inline]
    pub fn robot_of(&self, robot: u32) -> &Robot {
        match &self.groups {
            None => &self.robot,
            Some(g) => &g.robots[g.robot_group(robot)].robot,
        }
    }

    /// The body of robot `robot` (an index of a repetition): its group's, or the scenario's.
    #[inline]
    pub fn body_of(&self, robot: u32) -> &BodySetup {
        let body = (self.groups.as_ref()).map_or(0, |g| g.robots[g.robot_group(robot)].body);
        &self.bodies[body]
    }

    /// The bodies of robots `robots` (indices of a repetition), each once, in `bodies` order.
    pub fn bodies_in_use(&self, robots: std::ops::Range<u32>) -> Vec<&BodySetup> {
        let mut used: Vec<usize> = match &self.groups {
            None => vec![0],
            Some(g) => (g.robots.iter())
                .filter(|r| r.first < robots.end && robots.start < r.first + r.count)
                .map(|r| r.body)
                .collect(),
        };
        used.sort_unstable();
        used.dedup();
        used.into_iter().map(|b| &self.bodies[b]).collect()
    }

    /// The verb model of robot `robot` (an index of a repetition): its group's, or the
    /// scenario's.
    pub fn verb_model_of(&self, robot: u32) -> Option<&VerbModel> {
        match &self.groups {
            None => self.verb_model.as_ref(),
            Some(g) => g.robots[g.robot_group(robot)].verb_model.as_ref(),
        }
    }

    /// Whether the verb model of some robot satisfies `holds`.
    pub fn any_verb_model(&self, holds: impl Fn(&VerbModel) -> bool) -> bool {
        match &self.groups {
            None => self.verb_model.as_ref().is_some_and(holds),
            Some(g) => (g.robots.iter()).any(|r| r.verb_model.as_ref().is_some_and(&holds)),
        }
    }

    /// The gestures robot `robot` can make in condition `condition`.
    pub fn gestures_of(&self, condition: usize, robot: u32) -> &[Gesture] {
        let group =
            (self.groups.as_ref()).and_then(|g| g.robots[g.robot_group(robot)].gestures.as_ref());
        group.unwrap_or(&self.conditions[condition].gestures)
    }

    /// The caregiver group of caregiver `caregiver`, where the population has groups.
    fn caregiver_group_of(&self, caregiver: u32) -> Option<&CaregiverGroupSetup> {
        let g = self.groups.as_ref()?;
        Some(&g.caregivers[g.caregiver_group(caregiver)])
    }

    /// The habits of caregiver `caregiver` (an index of a repetition).
    #[inline]
    pub fn caregiver_of(&self, caregiver: u32) -> &CaregiverParams {
        self.caregiver_group_of(caregiver)
            .map_or(&self.caregiver, |g| &g.caregiver)
    }

    /// Requests caregiver `caregiver` answers per step (0: no limit).
    pub fn capacity_of(&self, caregiver: u32) -> u32 {
        self.caregiver_group_of(caregiver)
            .map_or(self.population.capacity, |g| g.capacity)
    }

    /// Whose words caregiver `caregiver`'s memory holds.
    pub fn memory_of(&self, caregiver: u32) -> MemoryScope {
        self.caregiver_group_of(caregiver)
            .map_or(self.population.memory, |g| g.memory)
    }

    /// When caregiver `caregiver` is there in condition `condition`.
    pub fn presence_of(&self, condition: usize, caregiver: u32) -> &PresenceSchedule {
        (self.caregiver_group_of(caregiver))
            .and_then(|g| g.presence.as_ref())
            .unwrap_or(&self.conditions[condition].presence)
    }

    /// The lowest and highest reward any robot can get.
    pub fn reward_range(&self) -> (f64, f64) {
        let robots: Vec<&Robot> = match &self.groups {
            None => vec![&self.robot],
            Some(g) => g.robots.iter().map(|g| &g.robot).collect(),
        };
        robots
            .into_iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                let (a, b) = (f64::from(r.reward_failure), f64::from(r.reward_success));
                (lo.min(a.min(b)), hi.max(a.max(b)))
            })
    }

    /// Whether some caregiver answers only so many requests a step, so that robots may wait.
    pub fn anyone_waits(&self) -> bool {
        match &self.groups {
            None => self.population.capacity > 0,
            Some(g) => g.caregivers.iter().any(|c| c.capacity > 0),
        }
    }

    /// The robots that caregivers `caregivers` attend before any re-dealing, in index order.
    pub fn wards_of(&self, caregivers: std::ops::Range<u32>) -> impl Iterator<Item = u32> + '_ {
        (0..self.population.robots).filter(move |&r| caregivers.contains(&self.caregiver_for(r)))
    }

    /// The caregiver that attends robot `robot` before any re-dealing: a caregiver group's
    /// robots are dealt to its caregivers in consecutive, even blocks (see [`attended_by`]).
    pub fn caregiver_for(&self, robot: u32) -> u32 {
        let (robots, caregivers) = (self.population.robots, self.population.caregivers);
        let Some(g) = &self.groups else {
            return attended_by(robot, robots, caregivers) as u32;
        };
        let group = &g.robots[g.robot_group(robot)];
        let carers = &g.caregivers[group.caregiver_group];
        let before: u32 = (carers.attends.iter())
            .take_while(|&&r| g.robots[r].first != group.first)
            .map(|&r| g.robots[r].count)
            .sum();
        let total = carers.attends.iter().map(|&r| g.robots[r].count).sum();
        let slot = before + robot - group.first;
        carers.first + attended_by(slot, total, carers.count) as u32
    }
}

impl Setup {
    /// Who attends whom from step `step` of repetition `rep` of the condition of key `key`,
    /// where the scenario re-deals its robots then ([`super::Pairing::Reshuffle`]): each
    /// caregiver group's robots (all of the repetition's without groups), in an order shuffled
    /// by the repetition's pairing stream for this step, dealt to its caregivers in even
    /// blocks, one group after another on the same stream. Pairs of (robot, caregiver)
    /// indexes, in the order dealt.
    pub fn deal(&self, key: u64, rep: u32, step: u32) -> Vec<(u32, u32)> {
        let mut rng = stream(self.seed, key, rep, Role::Pairing, step);
        // The robots dealt among each range of caregivers.
        let deals: Vec<(Vec<usize>, Range<u32>)> = match &self.groups {
            None => vec![(
                (0..self.population.robots as usize).collect(),
                0..self.population.caregivers,
            )],
            Some(groups) => (0..groups.caregivers.len())
                .map(|g| {
                    let carers = &groups.caregivers[g];
                    let wards = groups.wards(g).map(|r| r as usize).collect();
                    (wards, carers.first..carers.first + carers.count)
                })
                .collect(),
        };
        let mut dealt = Vec::with_capacity(self.population.robots as usize);
        for (mut order, carers) in deals {
            order.shuffle(&mut rng);
            let (count, carers_count) = (order.len() as u32, carers.len() as u32);
            dealt.extend(order.iter().enumerate().map(|(slot, &robot)| {
                let carer = carers.start + attended_by(slot as u32, count, carers_count) as u32;
                (robot as u32, carer)
            }));
        }
        dealt
    }
}

/// The caregiver of robot `robot` among `robots` robots and `caregivers` caregivers: robots
/// are dealt out in consecutive blocks, as even as can be (robots 0..k to caregiver 0, ...),
/// so that a caregiver's robots also lie together in memory.
pub fn attended_by(robot: u32, robots: u32, caregivers: u32) -> usize {
    (u64::from(robot) * u64::from(caregivers) / u64::from(robots.max(1))) as usize
}

#[cfg(test)]
mod tests {
    use super::attended_by;

    #[test]
    fn robots_are_dealt_to_caregivers_in_even_blocks() {
        let of = |robots, caregivers| {
            (0..robots)
                .map(|r| attended_by(r, robots, caregivers))
                .collect::<Vec<_>>()
        };
        assert_eq!(of(6, 2), [0, 0, 0, 1, 1, 1]);
        assert_eq!(of(5, 2), [0, 0, 0, 1, 1]);
        assert_eq!(of(3, 3), [0, 1, 2]);
        let counts = of(100, 7).iter().fold([0; 7], |mut c, &k| {
            c[k] += 1;
            c
        });
        assert!(counts.iter().all(|&n| n == 14 || n == 15), "{counts:?}");
    }
}
