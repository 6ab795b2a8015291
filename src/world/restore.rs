//! Worlds rebuilt from their state: a [`WorldState`] read back becomes a world that runs on
//! exactly as the one it was taken from would have.

use super::components::*;
use super::robot::insert_robot;
use super::snapshot::WorldState;
use super::spawn::{furnish_object, new_world, seat_tutors};
use crate::physics::Physics;
use crate::scenario::Setup;
use bevy_ecs::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;
use thiserror::Error;

/// Why a state cannot be made a world again.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum RestoreError {
    /// The condition index is not one of the scenario's.
    #[error("the scenario has no condition {0}")]
    NoCondition(usize),
    /// Two entities of the state have one index.
    #[error("the state holds entity index {0} twice: it was edited")]
    Twice(u32),
    /// A link names an entity the state does not hold, or one of the wrong kind.
    #[error("{what} names entity {entity}, which the state does not hold as one")]
    Dangling {
        /// Which link.
        what: &'static str,
        /// The entity named.
        entity: Entity,
    },
    /// A caregiver's wards are not the robots that name it as theirs, each once.
    #[error("caregiver {0}'s wards are not the robots that name it as their caregiver")]
    Wards(Entity),
    /// A robot's state does not fit the scenario it is restored into.
    #[error("robot {robot} does not fit the scenario: {what}")]
    Misfit {
        /// The robot's entity.
        robot: Entity,
        /// What does not fit.
        what: String,
    },
    /// An object is not one of the scenario's: its index, or the need it affords, differs
    /// (what an object affords is read from the scenario, not from the state).
    #[error("object {object} is not the scenario's object {index}")]
    ObjectMisfit {
        /// The object's entity.
        object: Entity,
        /// Its index on its table, as the state has it.
        index: u8,
    },
}

/// One entity of the state, by kind and position in its list.
#[derive(Clone, Copy)]
enum Saved {
    Robot(usize),
    Need(usize),
    Object(usize),
    Caregiver(usize),
}

/// The world of condition `condition` of `setup` in state `state`: every entity, in the
/// order of the ids it had (a world that never lost one numbers them alike; one whose robots
/// moved to another process, see [`super::Link`], numbers them anew), every component as it
/// was (rapier scenes included, in dynamic physics), its links to other entities followed,
/// the clock too. The test phase's commands and trials are not part of the state (they
/// are made after the last iteration); the `Threading` resource is the default, for the
/// caller to set.
pub fn restore(
    setup: Arc<Setup>,
    condition: usize,
    state: &WorldState,
) -> Result<World, RestoreError> {
    if condition >= setup.conditions.len() {
        return Err(RestoreError::NoCondition(condition));
    }
    let mut world = new_world(setup.clone(), condition);
    *world.resource_mut::<Clock>() = state.clock;
    let mut order: Vec<(Entity, Saved)> = (state.robots.iter().enumerate())
        .map(|(i, r)| (r.entity, Saved::Robot(i)))
        .chain((state.needs.iter().enumerate()).map(|(i, n)| (n.entity, Saved::Need(i))))
        .chain((state.objects.iter().enumerate()).map(|(i, o)| (o.entity, Saved::Object(i))))
        .chain((state.caregivers.iter().enumerate()).map(|(i, c)| (c.entity, Saved::Caregiver(i))))
        .collect();
    order.sort_by_key(|(e, _)| e.index());
    let is = |entity: Entity, kind: fn(Saved) -> bool| {
        order
            .binary_search_by_key(&entity.index(), |(e, _)| e.index())
            .is_ok_and(|at| order[at].0 == entity && kind(order[at].1))
    };
    if let Some(w) = order.windows(2).find(|w| w[0].0.index() == w[1].0.index()) {
        return Err(RestoreError::Twice(w[0].0.index_u32()));
    }
    check_links(state, &is)?;
    check_fit(&setup, state)?;
    // Every entity first, in the order of the ids it had, then its components, with its links
    // to the entities that stand for those it named: objects and caregivers, then robots,
    // then needs, each kind in that order, so that a robot has its `Needs` before they link.
    let spawned: Vec<Entity> = order.iter().map(|_| world.spawn_empty().id()).collect();
    let new = |saved: Entity| {
        let at = order.binary_search_by_key(&saved.index(), |(e, _)| e.index());
        spawned[at.expect("links are checked")]
    };
    let pass = |kind: Saved| match kind {
        Saved::Object(_) | Saved::Caregiver(_) => 0,
        Saved::Robot(_) => 1,
        Saved::Need(_) => 2,
    };
    let passes = (0..3)
        .flat_map(|p| (order.iter().zip(&spawned)).filter(move |((_, kind), _)| pass(*kind) == p));
    for (&(_, kind), &entity) in passes {
        match kind {
            Saved::Robot(i) => {
                let mut robot = state.robots[i].clone();
                robot.cared_by = CaredBy(new(robot.cared_by.0));
                let table = robot.surroundings.0.iter().map(|&o| new(o));
                robot.surroundings = Surroundings(table.collect());
                insert_robot(&mut world, entity, robot, setup.needs.len());
            }
            Saved::Need(i) => {
                let need = &state.needs[i];
                world
                    .entity_mut(entity)
                    .insert((NeedOf(new(need.need_of.0)), need.need));
            }
            Saved::Object(i) => {
                let o = &state.objects[i];
                let mut object = world.entity_mut(entity);
                furnish_object(&mut object, &setup, o.id, o.whereabouts, o.in_use);
            }
            Saved::Caregiver(i) => {
                let c = &state.caregivers[i];
                let components = (c.id, c.stream.clone(), c.mind.clone(), c.attention);
                (world.entity_mut(entity)).insert((components, c.presence.clone()));
            }
        }
    }
    // A caregiver serves its wards in the order they came to it, which re-pairing changes:
    // linking them again in the saved order rebuilds it.
    for caregiver in &state.caregivers {
        for &ward in &caregiver.wards {
            world
                .entity_mut(new(ward))
                .insert(CaredBy(new(caregiver.entity)));
        }
    }
    let caregivers: Vec<_> = (state.caregivers.iter())
        .map(|c| (new(c.entity), c.id))
        .collect();
    seat_tutors(&mut world, &setup, &caregivers);
    Ok(world)
}

/// Every link of `state` names an entity of the right kind (`is`), and every caregiver's
/// wards are the robots that name it.
fn check_links(
    state: &WorldState,
    is: &impl Fn(Entity, fn(Saved) -> bool) -> bool,
) -> Result<(), RestoreError> {
    let dangling = |what, entity| Err(RestoreError::Dangling { what, entity });
    let robot = |k| matches!(k, Saved::Robot(_));
    let object = |k| matches!(k, Saved::Object(_));
    let caregiver = |k| matches!(k, Saved::Caregiver(_));
    for r in &state.robots {
        if !is(r.cared_by.0, caregiver) {
            return dangling("a robot's caregiver", r.cared_by.0);
        }
        if let Some(&e) = r.surroundings.0.iter().find(|&&e| !is(e, object)) {
            return dangling("a robot's table", e);
        }
    }
    for n in &state.needs {
        if !is(n.need_of.0, robot) {
            return dangling("a need's robot", n.need_of.0);
        }
    }
    // Each caregiver's wards are the robots that name it, each once.
    let mut named: Vec<(u32, u32)> = (state.robots.iter())
        .map(|r| (r.cared_by.0.index_u32(), r.entity.index_u32()))
        .collect();
    named.sort_unstable();
    for c in &state.caregivers {
        let mut wards: Vec<u32> = c.wards.iter().map(|w| w.index_u32()).collect();
        wards.sort_unstable();
        let by_c = named.partition_point(|&(k, _)| k < c.entity.index_u32());
        let theirs = named[by_c..]
            .iter()
            .take_while(|&&(k, _)| k == c.entity.index_u32());
        if !wards.iter().copied().eq(theirs.map(|&(_, r)| r)) {
            return Err(RestoreError::Wards(c.entity));
        }
    }
    Ok(())
}

/// Every robot of `state` has the scenario's objects, needs, verb model and physics, and a
/// Q-table with a column per arm: what the systems rely on.
fn check_fit(setup: &Setup, state: &WorldState) -> Result<(), RestoreError> {
    let mut needs_of: HashMap<Entity, Vec<u8>> = HashMap::new();
    for n in &state.needs {
        needs_of.entry(n.need_of.0).or_default().push(n.need.index);
    }
    needs_of
        .values_mut()
        .for_each(|needs| needs.sort_unstable());
    for o in &state.objects {
        let index = o.id.index;
        let fits = setup.objects.get(usize::from(index)).is_some_and(|s| {
            s.affords == o.affords.0
                && s.name == o.name.0
                && o.features.0[..] == *setup.sight.of(index)
        });
        if !fits {
            return Err(RestoreError::ObjectMisfit {
                object: o.entity,
                index,
            });
        }
    }
    for r in &state.robots {
        let misfit = |what: String| {
            Err(RestoreError::Misfit {
                robot: r.entity,
                what,
            })
        };
        let objects = setup.objects.len();
        if r.surroundings.0.len() != objects {
            return misfit(format!(
                "{} objects on its table, not {objects}",
                r.surroundings.0.len()
            ));
        }
        let needs = needs_of.get(&r.entity).map_or(&[][..], Vec::as_slice);
        if !needs.iter().copied().eq(0..setup.needs.len() as u8) {
            return misfit(format!(
                "needs {needs:?}, not one of each of the {}",
                setup.needs.len()
            ));
        }
        if r.verbs.is_some() != setup.verb_model_of(r.id.index).is_some() {
            return misfit(
                "a verb model where the scenario has none, or none where it has one".into(),
            );
        }
        if r.workspace.is_some() != (setup.robot.physics == Physics::Dynamic) {
            return misfit(format!(
                "a rapier scene in {:?} physics, or none in dynamic physics",
                setup.robot.physics
            ));
        }
        let (arms, columns) = (r.repertoire.0.len(), r.memory.0.table().arms());
        if arms != columns {
            return misfit(format!("{arms} arms but {columns} Q-table columns"));
        }
    }
    Ok(())
}
