//! Populations: several robots per caregiver, caregiver capacity and memory scope.

use motorlex::caregiver::CaregiverMemory;
use motorlex::experiment;
use motorlex::report::summarize;
use motorlex::robot::Arm;
use motorlex::scenario::{self, Setup};
use motorlex::systems::schedule;
use motorlex::world::{new_world, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

/// The control scenario with another population line.
fn control_with(population: &str, reps: u32) -> Arc<Setup> {
    let src = std::fs::read_to_string("scenarios/paper_control.ron")
        .unwrap()
        .replace(
            "population: Population(robots: 1, caregivers: 1),",
            population,
        );
    let mut setup =
        scenario::parse(Path::new("scenarios/population.ron"), &src).expect("valid scenario");
    setup.reps = reps;
    Arc::new(setup)
}

#[test]
fn a_busy_caregiver_makes_robots_wait_and_every_robot_still_lives_its_iterations() {
    let busy = control_with(
        "population: Population(robots: 5, caregivers: 1, capacity: 1),",
        4,
    );
    let results = experiment::run(&busy, busy.reps, 1, &|_| ()).unwrap();
    let robots = &results[0].robots;
    assert_eq!(robots.len(), 20);
    assert!(
        robots.iter().all(|r| r.steps.len() == 300),
        "every robot has all its iterations"
    );
    // One answer per step for five robots: each robot waits about four steps in five.
    let mean_waits = robots.iter().map(|r| f64::from(r.waits)).sum::<f64>() / 20.0;
    assert!(
        (1100.0..=1300.0).contains(&mean_waits),
        "mean waits {mean_waits}"
    );
    let report = summarize(&busy, busy.reps, &results);
    let load = &report.summary.conditions[0].population.caregiver_load;
    assert_eq!((load.caregivers, load.peak), (4, 1));
    assert!((load.requests_per_step - 1.0).abs() < 1e-9, "{load:?}");

    let free = control_with(
        "population: Population(robots: 5, caregivers: 1, capacity: 0),",
        4,
    );
    let results = experiment::run(&free, free.reps, 1, &|_| ()).unwrap();
    assert!(results[0].robots.iter().all(|r| r.waits == 0));
    let report = summarize(&free, free.reps, &results);
    assert_eq!(
        report.summary.conditions[0].population.caregiver_load.peak,
        5
    );
}

#[test]
fn waiting_turns_go_round_every_robot() {
    // Capacity 2 for 3 robots: the caregiver starts after the last robot it answered, so no
    // robot waits much longer than the others.
    let setup = control_with(
        "population: Population(robots: 3, caregivers: 1, capacity: 2),",
        1,
    );
    let results = experiment::run(&setup, 1, 1, &|_| ()).unwrap();
    let waits: Vec<u32> = results[0].robots.iter().map(|r| r.waits).collect();
    let (lo, hi) = (waits.iter().min().unwrap(), waits.iter().max().unwrap());
    assert!(*lo > 0 && hi - lo <= 2, "waits {waits:?}");
}

#[test]
fn memory_scope_decides_how_many_minds_a_caregiver_keeps() {
    for (scope, minds) in [("Shared", None), ("PerRobot", Some(3))] {
        let line = format!("population: Population(robots: 3, caregivers: 1, memory: {scope}),");
        let setup = control_with(&line, 1);
        let mut world = new_world(setup, 0);
        spawn_rep(&mut world, 0);
        let mut tick = schedule();
        for _ in 0..20 {
            tick.run(&mut world);
        }
        let state = snapshot(&mut world);
        match (&state.caregivers[0].mind.0, minds) {
            (CaregiverMemory::Shared(_), None) => {}
            (CaregiverMemory::PerRobot(per_robot), Some(n)) => assert_eq!(per_robot.len(), n),
            (memory, _) => panic!("{scope}: unexpected memory {memory:?}"),
        }
    }
}

#[test]
fn population_summary_counts_every_robot() {
    let setup = control_with("population: Population(robots: 4, caregivers: 2),", 5);
    let results = experiment::run(&setup, setup.reps, 2, &|_| ()).unwrap();
    let report = summarize(&setup, setup.reps, &results);
    let population = &report.summary.conditions[0].population;
    assert_eq!(population.robots, 20);
    assert_eq!(
        population
            .vocabulary_histogram
            .0
            .iter()
            .map(|(_, n)| n)
            .sum::<f64>(),
        20.0
    );
    let curve = &report.summary.conditions[0].reward_curve;
    let q = &population.reward_quantiles;
    for i in [10, 100, 299] {
        assert!(
            q.p10[i] <= q.p50[i] && q.p50[i] <= q.p90[i],
            "iteration {i}"
        );
        assert!(
            q.p10[i] - 0.01 <= curve[i] && curve[i] <= q.p90[i] + 0.01,
            "mean within the spread"
        );
    }
    let share: f64 = population
        .word_share
        .0
        .iter()
        .filter(|(w, _)| ["cup", "milk"].contains(&w.as_str()))
        .map(|(_, s)| s)
        .sum();
    assert!(share >= 1.0, "every robot names a drink: {share}");
    assert_eq!(report.robots[0].1.len(), 20);
}

#[test]
fn reshuffling_deals_the_robots_out_again_in_even_blocks() {
    use motorlex::world::{CaredBy, RobotId};
    let line = "population: Population(robots: 12, caregivers: 3, pairing: Reshuffle(every: 10)),";
    let setup = control_with(line, 1);
    let mut world = new_world(setup, 0);
    spawn_rep(&mut world, 0);
    let pairs = |world: &mut bevy_ecs::world::World| {
        let mut pairs: Vec<(u32, bevy_ecs::entity::Entity)> = world
            .query::<(&RobotId, &CaredBy)>()
            .iter(world)
            .map(|(id, c)| (id.index, c.0))
            .collect();
        pairs.sort();
        pairs
    };
    let initial = pairs(&mut world);
    let mut previous = initial.clone();
    let mut tick = schedule();
    let mut changed = false;
    for step in 1..=30 {
        tick.run(&mut world);
        let now = pairs(&mut world);
        if step % 10 != 0 {
            assert_eq!(
                now, previous,
                "step {step}: pairs change only at a reshuffle"
            );
        }
        previous = now.clone();
        let mut per_caregiver = std::collections::BTreeMap::new();
        for (_, c) in &now {
            *per_caregiver.entry(*c).or_insert(0) += 1;
        }
        assert!(
            per_caregiver.values().all(|&n| n == 4),
            "step {step}: {per_caregiver:?}"
        );
        if step % 10 != 0 {
            continue;
        }
        changed |= now != initial;
    }
    assert!(changed, "three reshuffles kept the first blocks");
}

/// Words and actions with the caregiver away from the start: the robots must take.
fn alone_with(population: &str) -> Arc<Setup> {
    let src = std::fs::read_to_string("scenarios/paper_motor.ron")
        .unwrap()
        .replace(
            "population: Population(robots: 1, caregivers: 1),",
            population,
        )
        .replace(
            "initially_present: true,\n            presence: [Leave(at: 71)],",
            "initially_present: false,\n            presence: [],",
        );
    Arc::new(scenario::parse(Path::new("scenarios/alone.ron"), &src).expect("valid scenario"))
}

#[test]
fn a_taken_object_is_gone_for_the_others_on_a_shared_table() {
    // Objects never come back within the run: on one shared table, the two robots can
    // satisfy their needs six times between them at most, and each object is taken once.
    let shared = alone_with(
        "population: Population(robots: 2, caregivers: 1, table: Shared, in_use_steps: 10000),",
    );
    let mut world = new_world(shared, 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    let mut seen_gone = false;
    for _ in 0..300 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        for object in state.objects.iter().filter(|o| o.in_use.by.is_some()) {
            let bit = 1u64 << object.id.index;
            // The next step's perception of every robot no longer sees it.
            seen_gone |= state.robots.iter().any(|r| r.percept.on_table & bit == 0);
        }
    }
    let state = snapshot(&mut world);
    let satisfied: usize = state
        .robots
        .iter()
        .map(|r| r.history.0.iter().filter(|s| s.satisfied()).count())
        .sum();
    assert!(satisfied <= 6, "{satisfied} successes from six objects");
    assert!(
        state.objects.iter().all(|o| o.in_use.by.is_some()),
        "every object was taken in 300 steps"
    );
    assert!(seen_gone);

    // Each robot its own table: both can use every object.
    let own = alone_with(
        "population: Population(robots: 2, caregivers: 1, table: PerRobot, in_use_steps: 10000),",
    );
    let mut world = new_world(own, 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    for _ in 0..300 {
        tick.run(&mut world);
    }
    let state = snapshot(&mut world);
    assert_eq!(state.objects.len(), 12);
    for object in &state.objects {
        assert_eq!(
            object.in_use.by.map(|r| r.index),
            object.id.owner,
            "only its owner takes an object"
        );
    }
}

#[test]
fn an_object_beyond_the_arm_cannot_be_taken() {
    let far = alone_with("population: Population(robots: 1, caregivers: 1),");
    let src = std::fs::read_to_string("scenarios/paper_motor.ron")
        .unwrap()
        .replace(
            "position: (0.40, -0.45, 0.90)",
            "position: (0.95, -0.45, 0.90)",
        )
        .replace(
            "initially_present: true,\n            presence: [Leave(at: 71)],",
            "initially_present: false,\n            presence: [],",
        );
    let setup =
        Arc::new(scenario::parse(Path::new("scenarios/far.ron"), &src).expect("valid scenario"));
    let homes = |s: &Setup| -> Vec<bool> { s.bodies[0].reachable[..s.objects.len()].to_vec() };
    assert_eq!(homes(&setup), [false, true, true, true, true, true]);
    assert!(homes(&far).iter().all(|&r| r));
    let mut world = new_world(setup, 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    for _ in 0..300 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        let robot = &state.robots[0];
        assert_eq!(robot.reach.reachable, 0b111110);
        assert_eq!(
            robot.percept.within_reach & 1,
            0,
            "the cup is never within reach"
        );
        assert_ne!(robot.attempt.taken, Some(0), "nor ever taken");
    }
}

/// Two robots per caregiver who babble and are never told names, with the caregiver's memory
/// shared or per robot; the mean curve's convergence iteration over `reps` reps. The robots
/// babble the first `pool` of the control scenario's proto-words, each born with `babbles`
/// of them (0: all), and their bandit's h is `h`.
fn babble_convergence(memory: &str, pool: usize, babbles: u32, h: f32, reps: u32) -> f64 {
    let line = format!(
        "population: Population(robots: 2, caregivers: 1, memory: {memory}, table: PerRobot),"
    );
    let all = r#"["wada", "naba", "maba", "daba", "paba", "bada", "bama", "babe", "waba", "wama"]"#;
    let words: Vec<&str> = all[1..all.len() - 1].split(", ").take(pool).collect();
    let src = std::fs::read_to_string("scenarios/paper_control.ron")
        .unwrap()
        .replace("population: Population(robots: 1, caregivers: 1),", &line)
        .replace(all, &format!("[{}]", words.join(", ")))
        .replace(
            "babbles: 0,\n        h: 4.0,",
            &format!("babbles: {babbles},\n        h: {h:?},"),
        )
        .replace("names_objects: true,", "names_objects: false,");
    let mut setup =
        scenario::parse(Path::new("scenarios/babble.ron"), &src).expect("valid scenario");
    setup.reps = reps;
    assert_eq!(
        (setup.proto_words.len(), setup.robot.babbles, setup.robot.h),
        (pool, babbles, h)
    );
    let setup = Arc::new(setup);
    let results = experiment::run(&setup, setup.reps, 2, &|_| ()).unwrap();
    let report = summarize(&setup, setup.reps, &results);
    let condition = &report.summary.conditions[0];
    assert_eq!(condition.vocabulary.total.mean, 0.0, "no names were heard");
    condition.convergence[0].iteration.expect("converges")
}

#[test]
fn a_shared_caregiver_memory_is_a_convention_that_speeds_two_babbling_robots() {
    // Both robots babble the same three proto-words, and their words for different needs
    // collide in one shared memory (three words, three needs), so each robot's successes
    // teach the caregiver meanings that fail the other. Yet the robots' bandits follow the
    // caregiver's meanings faster than two separate memories each settle with one robot:
    // with the same words, the shared caregiver works as a convention.
    let shared = babble_convergence("Shared", 3, 0, 4.0, 150);
    let separate = babble_convergence("PerRobot", 3, 0, 4.0, 150);
    assert!(
        shared + 10.0 < separate,
        "shared memory converges at {shared}, separate ones at {separate}"
    );
}

#[test]
fn a_shared_caregiver_memory_slows_two_robots_born_with_their_own_words() {
    // Each robot is born with three of six proto-words, so the two share one or two words
    // and mean by them what each happened to settle on. With a shared memory a common word
    // can serve only one meaning, and robots committed to theirs (h = 20: a word that worked
    // is worth 20, and a few failures do not displace it) pull the caregiver back and forth.
    // 500 reps (1,000 robots a side); seeds 1 to 4 gave 118 to 123 shared, 111 to 112
    // separate.
    let shared = babble_convergence("Shared", 6, 3, 20.0, 500);
    let separate = babble_convergence("PerRobot", 6, 3, 20.0, 500);
    assert!(
        shared > separate + 4.0,
        "shared memory converges at {shared}, separate ones at {separate}"
    );
}

#[test]
fn each_robot_can_be_born_with_its_own_proto_words() {
    let words = |babbles: u32, rep: u32| -> Vec<Vec<motorlex::lexicon::WordId>> {
        let setup = control_with("population: Population(robots: 12, caregivers: 3),", 1);
        let mut setup = (*setup).clone();
        setup.robot.babbles = babbles;
        let mut world = new_world(Arc::new(setup), 0);
        spawn_rep(&mut world, rep);
        snapshot(&mut world)
            .robots
            .iter()
            .map(|r| {
                assert_eq!(
                    r.memory.0.table().arms(),
                    r.repertoire.0.len(),
                    "a column per arm"
                );
                r.repertoire
                    .0
                    .iter()
                    .map(|arm| match arm {
                        Arm::Word(w) => *w,
                        Arm::Gesture(g) => panic!("no gestures in words_only, got {g:?}"),
                    })
                    .collect()
            })
            .collect()
    };
    let pool = control_with("", 1).proto_words.clone();
    assert_eq!(pool.len(), 10);
    // Every robot has all ten when none draws its own.
    assert!(words(0, 0).iter().all(|w| *w == pool));
    let drawn = words(3, 0);
    for w in &drawn {
        assert_eq!(w.len(), 3, "{w:?}");
        assert!(w.windows(2).all(|p| p[0] < p[1]), "in pool order: {w:?}");
        assert!(w.iter().all(|x| pool.contains(x)), "{w:?}");
    }
    assert!(
        drawn.iter().any(|w| *w != drawn[0]),
        "robots draw their own: {drawn:?}"
    );
    // The draw is each robot's own stream: the same again, and another in another rep.
    assert_eq!(words(3, 0), drawn);
    assert_ne!(words(3, 1), drawn);
}

#[test]
fn the_memory_sweep_shows_interference_that_a_shared_convention_outweighs() {
    use motorlex::scenario::AxisValue;
    let points = scenario::load_plan(Path::new("scenarios/population_memory.ron")).unwrap();
    assert_eq!(points.len(), 2 * 2 * 4);
    let value = |p: &scenario::Point, field: &str| -> AxisValue {
        p.parameters
            .iter()
            .find(|(f, _)| f == field)
            .map(|(_, v)| v.clone())
            .unwrap()
    };
    let run = |names: bool, memory: &str, k: f64, reps: u32| -> experiment::WorldResults {
        let point = points
            .iter()
            .find(|p| {
                value(p, "caregiver.names_objects") == AxisValue::Flag(names)
                    && value(p, "population.memory") == AxisValue::Name(memory.into())
                    && value(p, "population.robots_per_caregiver") == AxisValue::Number(k)
            })
            .unwrap();
        let setup = Arc::new(point.setup.clone());
        let mut batches = experiment::run(&setup, reps, 2, &|_| ()).unwrap();
        batches.remove(0)
    };
    // One robot per caregiver: a shared memory is that robot's own, robot for robot.
    for names in [true, false] {
        assert_eq!(run(names, "Shared", 1.0, 5), run(names, "PerRobot", 1.0, 5));
    }
    // Twenty robots per caregiver, 100 reps (2,000 robots a side).
    let misled = |batch: &experiment::WorldResults| {
        let sum = |f: fn(&experiment::CaregiverResult) -> u64| -> f64 {
            batch.caregivers.iter().map(f).sum::<u64>() as f64
        };
        sum(|c| c.misled) / sum(|c| c.from_memory)
    };
    let mean_convergence = |batch: &experiment::WorldResults| {
        let window = points[0].setup.window as usize;
        let times: Vec<f64> = batch
            .robots
            .iter()
            .filter_map(|r| {
                let robot = &points[0].setup.robot;
                let rewards: Vec<f32> = r.steps.iter().map(|s| s.reward(robot)).collect();
                let mut ma = Vec::new();
                motorlex::stats::moving_average(&rewards, window, &mut ma);
                motorlex::stats::convergence(&ma, 1, rewards.len())
            })
            .map(|t| t as f64)
            .collect();
        times.iter().sum::<f64>() / times.len() as f64
    };
    for names in [true, false] {
        let (shared, separate) = (
            run(names, "Shared", 20.0, 100),
            run(names, "PerRobot", 20.0, 100),
        );
        // The interference is real: one robot's meaning of a word misleads the caregiver
        // with another, so a shared memory's meanings fail the robots more often.
        assert!(
            misled(&shared) > 1.2 * misled(&separate),
            "names {names}: misled {} shared, {} separate",
            misled(&shared),
            misled(&separate)
        );
        // Babbling only, the shared memory is also a convention the robots find together,
        // which outweighs the interference: their own convergence comes sooner on average
        // (by about 2.7 iterations, some nine standard errors).
        if !names {
            let (a, b) = (mean_convergence(&shared), mean_convergence(&separate));
            assert!(a + 1.5 < b, "convergence: shared {a}, separate {b}");
        }
    }
}

#[test]
fn robots_see_their_caregiver_come_and_go() {
    // Perception reads a caregiver's presence only when the presence revision moves; every
    // robot, reshuffled among three caregivers, must still see each coming and going.
    let src = std::fs::read_to_string("scenarios/paper_motor.ron")
        .unwrap()
        .replace(
            "population: Population(robots: 1, caregivers: 1),",
            "population: Population(robots: 12, caregivers: 3, pairing: Reshuffle(every: 7)),",
        )
        .replace(
            "presence: [Leave(at: 71)],",
            "presence: [Leave(at: 5), Return(at: 9), Leave(at: 20)],",
        );
    let setup = scenario::parse(Path::new("scenarios/coming.ron"), &src).expect("valid scenario");
    let mut world = new_world(Arc::new(setup), 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    let mut seen = Vec::new();
    for step in 1..=25 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        for robot in &state.robots {
            let caregiver = state
                .caregivers
                .iter()
                .find(|c| c.entity == robot.cared_by.0)
                .expect("every robot has a caregiver");
            assert_eq!(
                robot.percept.caregiver_present, caregiver.presence.present,
                "step {step}: robot {} sees its caregiver",
                robot.id.index
            );
        }
        seen.push(state.robots[0].percept.caregiver_present);
    }
    let flips = seen.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(flips, 3, "left, came back, left again: {seen:?}");
}

/// Both vocabulary conditions with another population line and `reps` repetitions.
fn vocabulary_with(population: &str, reps: u32) -> Arc<Setup> {
    let src = std::fs::read_to_string("scenarios/paper_vocabulary.ron").unwrap();
    let one = "population: Population(robots: 1, caregivers: 1),";
    assert!(
        src.contains(one),
        "paper_vocabulary has one robot per repetition"
    );
    let src = src.replace(one, population);
    let mut setup =
        scenario::parse(Path::new("scenarios/vocabulary.ron"), &src).expect("valid scenario");
    setup.reps = reps;
    Arc::new(setup)
}

/// Each condition's total vocabulary, averaged over the robots grouped by `key`.
fn group_means(
    results: &[experiment::WorldResults],
    key: impl Fn(&motorlex::experiment::RobotResult) -> u32,
) -> Vec<Vec<f64>> {
    results
        .iter()
        .map(|batch| {
            let mut groups = std::collections::BTreeMap::<u32, (f64, f64)>::new();
            for r in &batch.robots {
                let g = groups.entry(key(r)).or_default();
                g.0 += f64::from(r.nouns + r.verbs);
                g.1 += 1.0;
            }
            groups.values().map(|&(sum, n)| sum / n).collect()
        })
        .collect()
}

#[test]
fn conditions_are_tested_on_repetitions_not_on_robots_that_share_a_world() {
    use motorlex::report::TestUnit;
    let setup = vocabulary_with("population: Population(robots: 6, caregivers: 2),", 5);
    let results = experiment::run(&setup, setup.reps, 1, &|_| ()).unwrap();
    let summary = summarize(&setup, setup.reps, &results).summary;
    let total = &summary.tests[0];
    assert_eq!(total.metric, "vocabulary.total");
    assert_eq!(
        (total.unit, total.n_a, total.n_b),
        (TestUnit::Repetition, 5, 5)
    );
    let means = group_means(&results, |r| r.id.rep);
    let welch = motorlex::stats::welch(&means[0], &means[1]).unwrap();
    assert_eq!(total.p, welch.p, "the test runs on the repetitions' means");
    let per_robot = |c: usize| -> Vec<f64> {
        let total = &summary.conditions[c].vocabulary.total;
        total.per_robot.iter().map(|&v| f64::from(v)).collect()
    };
    let robots = motorlex::stats::welch(&per_robot(0), &per_robot(1)).unwrap();
    // With this seed, counting the 30 robots as samples looks surer than the 5 repetitions.
    assert!(
        robots.p < total.p,
        "30 robots per condition would look surer than 5 repetitions: {} vs {}",
        robots.p,
        total.p
    );
    let [lo, hi] = total.difference_ci95.unwrap();
    assert!(lo < total.difference && total.difference < hi, "{total:?}");
    assert!(
        total.difference < 0.0 && total.hedges_g.unwrap() < 0.0,
        "{total:?}"
    );
}

#[test]
fn one_repetition_is_tested_on_its_caregiver_groups_where_they_are_independent() {
    use motorlex::report::TestUnit;
    let line = "population: Population(robots: 12, caregivers: 4, table: PerRobot),";
    let setup = vocabulary_with(line, 1);
    let results = experiment::run(&setup, 1, 1, &|_| ()).unwrap();
    let summary = summarize(&setup, 1, &results).summary;
    assert_eq!(summary.untested, None);
    let total = &summary.tests[0];
    assert_eq!(
        (total.unit, total.n_a, total.n_b),
        (TestUnit::CaregiverGroup, 4, 4)
    );
    // Robots are dealt to caregivers in blocks of three.
    let means = group_means(&results, |r| r.id.index / 3);
    let welch = motorlex::stats::welch(&means[0], &means[1]).unwrap();
    assert_eq!(total.p, welch.p);

    // Where caregiver groups are not independent, or there is one, nothing is tested.
    for (line, why) in [
        (
            "population: Population(robots: 12, caregivers: 1),",
            "one caregiver",
        ),
        (
            "population: Population(robots: 12, caregivers: 4, pairing: Reshuffle(every: 10)),",
            "change caregivers",
        ),
        (
            "population: Population(robots: 12, caregivers: 4, in_use_steps: 5),",
            "share one table",
        ),
    ] {
        let setup = vocabulary_with(line, 1);
        let results = experiment::run(&setup, 1, 1, &|_| ()).unwrap();
        let summary = summarize(&setup, 1, &results).summary;
        assert!(summary.tests.is_empty(), "{line}: {:?}", summary.tests);
        assert!(
            summary.untested.as_deref().is_some_and(|w| w.contains(why)),
            "{line}: {:?}",
            summary.untested
        );
    }
}

#[test]
fn a_robots_acquisitions_are_its_lexicon_and_the_growth_ends_at_the_vocabulary() {
    let src = std::fs::read_to_string("scenarios/paper_vocabulary.ron").unwrap();
    let mut setup = scenario::parse(Path::new("scenarios/paper_vocabulary.ron"), &src).unwrap();
    setup.reps = 6;
    let setup = Arc::new(setup);
    let results = experiment::run(&setup, setup.reps, 1, &|_| ()).unwrap();
    for r in results.iter().flat_map(|b| &b.robots) {
        let mut words: Vec<_> = r.acquired.iter().map(|&(_, w)| w).collect();
        words.sort();
        assert_eq!(words, r.words, "each word once, when it was acquired");
        assert!(
            r.acquired.windows(2).all(|p| p[0].0 <= p[1].0),
            "in the order acquired"
        );
        assert!(r.acquired.iter().all(|&(t, _)| (1..=300).contains(&t)));
    }
    let summary = summarize(&setup, setup.reps, &results).summary;
    for c in &summary.conditions {
        let g = &c.vocabulary_growth;
        assert_eq!((g.nouns.len(), g.verbs.len()), (300, 300));
        assert!(
            g.nouns.windows(2).all(|p| p[0] <= p[1]),
            "known words only grow"
        );
        assert!(
            (g.nouns[299] - c.vocabulary.nouns.mean).abs() < 1e-6,
            "{c:?}"
        );
        assert!((g.verbs[299] - c.vocabulary.verbs.mean).abs() < 1e-6);
    }
    let (words_only, motor) = (&summary.conditions[0], &summary.conditions[1]);
    assert_eq!(words_only.vocabulary_growth.first_verb, None);
    let first_verb = motor.vocabulary_growth.first_verb.unwrap();
    assert!(first_verb >= motor.vocabulary_growth.first_noun.unwrap() && first_verb < 50.0);
}
