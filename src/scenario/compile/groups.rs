//! Mixed populations: robot groups and caregiver groups, and how their counts and pairings
//! add up to the population.

use super::caregiver::{habits, schedule};
use super::robot::learning;
use super::verbs;
use super::{Problems, check, listed_once};
use crate::scenario::locate::PathStep::{self, Field, Index};
use crate::scenario::setup::CaregiverParams;
use crate::scenario::{CaregiverGroup, CaregiverGroupSetup, Groups, RobotGroupSetup, Scenario};

/// Checks `population.robot_groups` and `population.caregiver_groups`.
pub(super) fn validate(s: &Scenario, p: &mut Problems) {
    let pop = &s.population;
    let (robots, carers) = (&pop.robot_groups, &pop.caregiver_groups);
    if robots.is_empty() {
        check(p, carers.is_empty(), at_list("caregiver_groups"), || {
            "caregiver groups attend robot groups: list robot_groups too".into()
        });
        return;
    }
    let before = p.len();
    listed_once(
        p,
        robots.iter().map(|g| g.name.as_str()),
        "robot group",
        |i| at_group("robot_groups", i, "name"),
    );
    // Pairings name robot groups: with a name listed twice, they cannot be checked.
    let named_once = p.len() == before;
    for (i, g) in robots.iter().enumerate() {
        let at = |f| at_group("robot_groups", i, f);
        check(p, !g.name.is_empty(), at("name"), || {
            "a robot group needs a name".into()
        });
        check(p, g.count >= 1, at("count"), || {
            "a robot group has at least one robot".into()
        });
        if let Some(gestures) = &g.gestures {
            listed_once(p, gestures.iter().map(|g| g.verb()), "gesture", |k| {
                [at("gestures"), vec![Index(k)]].concat()
            });
        }
        if let Some(model) = &g.verb_model {
            check(p, s.verb_model.is_some(), at("verb_model"), || {
                "a robot group's verb_model replaces the scenario's: give verb_model too".into()
            });
            for (field, problem) in verbs::problems(model) {
                p.push(([at("verb_model"), vec![Field(field)]].concat(), problem));
            }
        }
        let sets: Vec<&str> = g.fields_set().into_iter().map(|(field, _)| field).collect();
        for (field, problem) in learning(&g.robot(&s.robot), s.proto_words.len()) {
            if sets.contains(&field) {
                p.push((at(field), problem));
            }
        }
    }
    let total: u64 = robots.iter().map(|g| u64::from(g.count)).sum();
    check(
        p,
        total == u64::from(pop.robots),
        at_list("robot_groups"),
        || {
            format!(
                "the robot groups have {total} robots; population.robots is {}",
                pop.robots
            )
        },
    );
    if carers.is_empty() || !named_once {
        return;
    }
    listed_once(
        p,
        carers.iter().map(|g| g.name.as_str()),
        "caregiver group",
        |i| at_group("caregiver_groups", i, "name"),
    );
    let mut attended: Vec<Option<&str>> = vec![None; robots.len()];
    for (i, g) in carers.iter().enumerate() {
        let at = |f| at_group("caregiver_groups", i, f);
        check(p, !g.name.is_empty(), at("name"), || {
            "a caregiver group needs a name".into()
        });
        check(p, !g.attends.is_empty(), at("attends"), || {
            "a caregiver group attends at least one robot group".into()
        });
        listed_once(
            p,
            g.attends.iter().map(String::as_str),
            "robot group",
            |k| [at("attends"), vec![Index(k)]].concat(),
        );
        let mut wards = 0u64;
        for (k, name) in g.attends.iter().enumerate() {
            if g.attends[..k].contains(name) {
                continue;
            }
            let here = [at("attends"), vec![Index(k)]].concat();
            let Some(r) = robots.iter().position(|r| &r.name == name) else {
                let names: Vec<&str> = robots.iter().map(|r| r.name.as_str()).collect();
                p.push((
                    here,
                    format!(
                        "\"{name}\" is not a robot group (robot groups: {})",
                        names.join(", ")
                    ),
                ));
                continue;
            };
            match attended[r] {
                Some(other) => p.push((
                    here,
                    format!("robot group \"{name}\" is already attended by \"{other}\""),
                )),
                None => attended[r] = Some(&g.name),
            }
            wards += u64::from(robots[r].count);
        }
        check(
            p,
            g.count >= 1 && u64::from(g.count) <= wards.max(1),
            at("count"),
            || format!("caregivers must be between 1 and the {wards} robots they attend"),
        );
        let (h, prior) = (g.h, g.gesture_prior);
        let habits = habits(
            h.unwrap_or(s.caregiver.h),
            prior.unwrap_or(s.caregiver.gesture_prior),
        );
        for (field, problem) in habits {
            let set = if field == "h" { h } else { prior };
            if set.is_some() {
                p.push((at(field), problem));
            }
        }
        if g.presence.is_some() || g.initially_present.is_some() {
            let presence = g.presence.as_deref().unwrap_or_default();
            schedule(present(g), presence, s.iterations, at("presence"), p);
        }
    }
    for (r, by) in attended.iter().enumerate() {
        check(p, by.is_some(), at_group("robot_groups", r, "name"), || {
            format!(
                "robot group \"{}\" is attended by no caregiver group",
                robots[r].name
            )
        });
    }
    let total: u64 = carers.iter().map(|g| u64::from(g.count)).sum();
    check(
        p,
        total == u64::from(pop.caregivers),
        at_list("caregiver_groups"),
        || {
            format!(
                "the caregiver groups have {total} caregivers; population.caregivers is {}",
                pop.caregivers
            )
        },
    );
}

/// The groups of a validated scenario, none without robot groups, each robot group with its
/// body `bodies[group]`; caregivers without groups of their own form one group, with the
/// scenario's habits, that attends every robot group.
pub(super) fn build(s: &Scenario, caregiver: &CaregiverParams, bodies: &[usize]) -> Option<Groups> {
    let pop = &s.population;
    if pop.robot_groups.is_empty() {
        return None;
    }
    let everyone = [CaregiverGroup {
        name: "caregivers".into(),
        count: pop.caregivers,
        attends: pop.robot_groups.iter().map(|g| g.name.clone()).collect(),
        ..CaregiverGroup::default()
    }];
    let carers = match pop.caregiver_groups.as_slice() {
        [] => &everyone[..],
        listed => listed,
    };
    let firsts = |counts: Vec<u32>| -> Vec<u32> {
        counts
            .iter()
            .scan(0, |first, &n| {
                let at = *first;
                *first += n;
                Some(at)
            })
            .collect()
    };
    let robot_firsts = firsts(pop.robot_groups.iter().map(|g| g.count).collect());
    let robots = (pop.robot_groups.iter().zip(robot_firsts).enumerate())
        .map(|(i, (g, first))| RobotGroupSetup {
            name: g.name.clone(),
            first,
            count: g.count,
            robot: g.robot(&s.robot),
            gestures: g.gestures.clone(),
            body: bodies[i],
            verb_model: g.verb_model.clone().or_else(|| s.verb_model.clone()),
            caregiver_group: carers
                .iter()
                .position(|c| c.attends.contains(&g.name))
                .unwrap_or_default(),
        })
        .collect();
    let carer_firsts = firsts(carers.iter().map(|g| g.count).collect());
    let caregivers = (carers.iter().zip(carer_firsts))
        .map(|(g, first)| CaregiverGroupSetup {
            name: g.name.clone(),
            first,
            count: g.count,
            attends: (g.attends.iter())
                .filter_map(|name| pop.robot_groups.iter().position(|r| &r.name == name))
                .collect(),
            caregiver: CaregiverParams {
                h: g.h.unwrap_or(caregiver.h),
                gesture_prior: g.gesture_prior.unwrap_or(caregiver.gesture_prior),
                understands_names: g.understands_names.unwrap_or(caregiver.understands_names),
                names_objects: g.names_objects.unwrap_or(caregiver.names_objects),
                phrases: caregiver.phrases.clone(),
            },
            capacity: g.capacity.unwrap_or(pop.capacity),
            memory: g.memory.unwrap_or(pop.memory),
            presence: (g.presence.is_some() || g.initially_present.is_some()).then(|| {
                let presence = g.presence.as_deref().unwrap_or_default();
                schedule(
                    present(g),
                    presence,
                    s.iterations,
                    Vec::new(),
                    &mut Vec::new(),
                )
            }),
        })
        .collect();
    Some(Groups { robots, caregivers })
}

/// Whether a caregiver group with a schedule of its own is there at iteration 1.
fn present(g: &CaregiverGroup) -> bool {
    g.initially_present.unwrap_or(true)
}

fn at_list(list: &'static str) -> Vec<PathStep<'static>> {
    vec![Field("population"), Field(list)]
}

fn at_group(list: &'static str, index: usize, field: &'static str) -> Vec<PathStep<'static>> {
    vec![Field("population"), Field(list), Index(index), Field(field)]
}
