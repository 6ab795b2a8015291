//! Where a world's time goes: runs one repetition of a scenario's first condition with each
//! system of the tick schedule timed on its own, in the schedule's order.
//!
//! `cargo run --release --example stage_times -- SCENARIO [ROBOTS [THREADS]]`: ROBOTS
//! overrides the scenario's robot count (caregivers become a tenth of it), THREADS the compute
//! pool (default 2). Prints seconds, share and nanoseconds per robot-iteration of every
//! system, and the time to spawn and to summarize the world. It allocates as the binary does.

use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ScheduleConfigs, SingleThreadedExecutor};
use bevy_ecs::system::ScheduleSystem;
use motorlex::world::{self, Threading};
use motorlex::{experiment, report, scenario, systems};
use std::any::TypeId;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

/// A schedule of one system, so that it can be timed alone.
fn alone(system: ScheduleConfigs<ScheduleSystem>) -> Schedule {
    let mut schedule = Schedule::default();
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.add_systems(system);
    schedule
}

/// The systems of `systems::schedule`, in its order, each named and alone in a schedule
/// with its gate.
fn stages() -> Vec<(&'static str, Schedule)> {
    use systems::*;
    macro_rules! alone {
        ($($system:ident $(if $gate:ident)?),* $(,)?) => {
            vec![$((stringify!($system), alone($system$(.run_if($gate))?.into_configs()))),*]
        };
    }
    alone![
        advance_clock,
        redeal if redeal_due,
        update_presence,
        draw_needs,
        see_table if objects_leave_table,
        perceive,
        decide,
        act,
        tape_gesture if taping,
        place_objects if objects_move,
        respond,
        tidy if objects_move,
        claim_objects if objects_leave_table,
        settle,
        observe,
        learn,
        hear_labels if has_verb_model,
        record,
        tape_step if taping,
    ]
}

/// Gate: one repetition is recorded for a replay (the binary's `resource_exists::<Tape>`).
fn taping(tape: Option<Res<motorlex::replay::Tape>>) -> bool {
    tape.is_some()
}

/// Whether `stages` hold the systems of `tick`, in its order of execution.
fn same_systems(mut tick: Schedule, stages: &mut [(&str, Schedule)], world: &mut World) -> bool {
    let mut types = |schedule: &mut Schedule| -> Vec<TypeId> {
        match schedule.initialize(world).map(|_| schedule.systems()) {
            Ok(Ok(systems)) => systems.map(|(_, s)| s.system_type()).collect(),
            _ => Vec::new(),
        }
    };
    let expected = types(&mut tick);
    let listed: Vec<TypeId> = stages.iter_mut().flat_map(|(_, s)| types(s)).collect();
    !expected.is_empty() && expected == listed
}

#[global_allocator]
static ALLOCATOR: motorlex::allocator::Allocator = motorlex::allocator::Allocator;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize| args.get(i).map(|a| a.parse::<u32>());
    let (Some(path), robots, threads) = (args.first(), number(1), number(2)) else {
        eprintln!("usage: stage_times SCENARIO [ROBOTS [THREADS]]");
        return ExitCode::from(2);
    };
    let (Ok(robots), Ok(threads)) = (robots.transpose(), threads.transpose()) else {
        eprintln!("stage_times: ROBOTS and THREADS are whole numbers");
        return ExitCode::from(2);
    };
    let mut setup = match scenario::load(Path::new(path)) {
        Ok(setup) => setup,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if let Some(robots) = robots {
        setup.population.robots = robots;
        setup.population.caregivers = (robots / 10).max(1);
    }
    let setup = Arc::new(setup);
    bevy_tasks::ComputeTaskPool::get_or_init(|| {
        bevy_tasks::TaskPoolBuilder::new()
            .num_threads(threads.unwrap_or(2) as usize)
            .build()
    });

    let started = Instant::now();
    let mut w = world::new_world(setup.clone(), 0);
    let robots = world::spawn_rep(&mut w, 0).len() as u64;
    world::reserve_histories(&mut w);
    *w.resource_mut::<Threading>() = Threading {
        parallel: robots >= experiment::PARALLEL_ROBOTS && threads.unwrap_or(2) > 1,
        prefetch: robots >= experiment::PARALLEL_ROBOTS,
    };
    println!("spawn {:.3} s", started.elapsed().as_secs_f64());

    let mut stages = stages();
    if !same_systems(systems::schedule(), &mut stages, &mut w) {
        eprintln!("stage_times: `stages` no longer lists the schedule's systems in its order");
        return ExitCode::FAILURE;
    }
    let mut times = vec![0.0f64; stages.len()];
    let started = Instant::now();
    for _ in 0..setup.iterations {
        for ((_, schedule), time) in stages.iter_mut().zip(&mut times) {
            let t = Instant::now();
            schedule.run(&mut w);
            *time += t.elapsed().as_secs_f64();
        }
    }
    let total = started.elapsed().as_secs_f64();
    let per = 1e9 / (robots * u64::from(setup.iterations)).max(1) as f64;
    for ((name, _), time) in stages.iter().zip(&times) {
        println!(
            "{name:16} {time:7.3} s {:5.1} % {:7.1} ns/robot-iteration",
            100.0 * time / total,
            time * per
        );
    }
    println!("total {total:.3} s, {:.1} ns/robot-iteration", total * per);

    let started = Instant::now();
    let batch = experiment::collect(&setup, &mut w);
    report::summarize(&setup, 1, &[batch]);
    println!("summarize {:.3} s", started.elapsed().as_secs_f64());
    ExitCode::SUCCESS
}
