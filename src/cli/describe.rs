//! What `check` and `robot` print: a scenario's plan and a body's chains.

use crate::kinematics::Body;
use crate::scenario::Setup;

/// The chains of `body`: each with its movable joints (axis, limits); for arm tips (leaf links
/// named `*tip*`) the zero-pose position and the reach, the distance from the chain's first
/// movable joint (the shoulder) to the tip with every joint at zero.
pub(super) fn describe_body(body: &Body) -> String {
    let mut out = format!(
        "{}: {} links, {} joints\n",
        body.name,
        body.links.len(),
        body.joints.len()
    );
    for chain in body.chains() {
        let moving: Vec<usize> = chain
            .joints
            .iter()
            .copied()
            .filter(|&j| body.joints[j].kind.moves())
            .collect();
        out += &format!(
            "chain to {} ({} movable joints)\n",
            body.links[chain.tip],
            moving.len()
        );
        for &j in &moving {
            let joint = &body.joints[j];
            let a = joint.axis;
            out += &format!(
                "  {:24} {:?} axis ({:.3}, {:.3}, {:.3}) limits {:.3} .. {:.3}\n",
                joint.name, joint.kind, a.x, a.y, a.z, joint.lower, joint.upper
            );
        }
        if body.links[chain.tip].contains("tip") {
            let tip = body.forward(&chain, &[]).translation;
            out += &format!(
                "  tip at zero pose: ({:.4}, {:.4}, {:.4}) m\n",
                tip.x, tip.y, tip.z
            );
            if let Some((shoulder, reach)) = body.reach(&chain) {
                out += &format!(
                    "  reach from {}: {reach:.4} m\n",
                    body.joints[shoulder].name
                );
            }
        }
    }
    out
}

/// Robot-iterations of a whole run of `setup` (at most `u64::MAX`).
pub(super) fn robot_iterations(setup: &Setup) -> u64 {
    [
        u64::from(setup.iterations),
        u64::from(setup.population.robots),
        setup.conditions.len() as u64,
    ]
    .into_iter()
    .fold(u64::from(setup.reps), u64::saturating_mul)
}

pub(super) fn describe(setup: &Setup) -> String {
    let mut out = format!("{}: {}\n", setup.name, setup.description.trim());
    out += &format!(
        "  {} reps x {} iterations, seed {}, window {}\n  {} robot(s) and {} caregiver(s) per rep; needs: {}; {}; objects: {}\n",
        setup.reps,
        setup.iterations,
        setup.seed,
        setup.window,
        setup.population.robots,
        setup.population.caregivers,
        setup.needs.join(", "),
        match setup.robot.babbles as usize {
            0 => format!("{} proto-words", setup.proto_words.len()),
            n => format!(
                "each robot born with {n} of {} proto-words",
                setup.proto_words.len()
            ),
        },
        (setup.objects.iter().enumerate())
            .map(|(i, o)| {
                let name = setup.dictionary.text(o.name);
                if setup.bodies[0].reachable[i] {
                    name.to_owned()
                } else {
                    format!("{name} (out of reach)")
                }
            })
            .collect::<Vec<_>>()
            .join(", "),
    );
    if let Some(tutors) = &setup.tutors {
        out += &format!(
            "  caregivers: robots of an earlier run ({}, point {}, condition {}), {}\n",
            tutors.checkpoint.display(),
            tutors.point,
            tutors.condition,
            match tutors.rep {
                Some(rep) => format!("robot i of its repetition {rep} for every repetition"),
                None => "robot i of each repetition for the same repetition".to_owned(),
            }
        );
    }
    if let Some(groups) = &setup.groups {
        // The groups as the scenario lists them, for the fields each sets.
        let listed = &setup.population;
        for (i, g) in groups.robots.iter().enumerate() {
            let gestures =
                (g.gestures.as_ref()).map_or("the condition's gestures".to_owned(), |l| {
                    let verbs: Vec<&str> = l.iter().map(|g| g.verb()).collect();
                    format!("gestures [{}]", verbs.join(", "))
                });
            out += &format!(
                "  robot group {}: {} robot(s), robots {}..{}, {gestures}, attended by {}{}\n",
                g.name,
                g.count,
                g.first,
                g.first + g.count - 1,
                groups.caregivers[g.caregiver_group].name,
                own(&listed.robot_groups[i].fields_set()),
            );
            if g.body != 0 {
                let body = &setup.bodies[g.body];
                let beyond: Vec<&str> = (setup.objects.iter().enumerate())
                    .filter(|&(o, _)| !body.reachable[o])
                    .map(|(_, o)| setup.dictionary.text(o.name))
                    .collect();
                out += &format!(
                    "    its body {}: {}\n",
                    body.name,
                    match beyond.as_slice() {
                        [] => "every object within reach".to_owned(),
                        beyond => format!("out of reach: {}", beyond.join(", ")),
                    }
                );
            }
        }
        for (i, c) in groups.caregivers.iter().enumerate() {
            out += &format!(
                "  caregiver group {}: {} caregiver(s), capacity {}, memory {:?}{}{}\n",
                c.name,
                c.count,
                match c.capacity {
                    0 => "unlimited".to_owned(),
                    n => n.to_string(),
                },
                c.memory,
                c.presence.as_ref().map_or(String::new(), |p| {
                    let phases: Vec<String> = (p.phases(setup.iterations).iter())
                        .map(|(a, b)| format!("{a}..{b}"))
                        .collect();
                    format!(", its own phases {}", phases.join(", "))
                }),
                own(&(listed.caregiver_groups.get(i)).map_or(Vec::new(), |c| c.habits_set())),
            );
        }
    }
    for c in &setup.conditions {
        let gestures: Vec<&str> = c.gestures.iter().map(|g| g.verb()).collect();
        let phases: Vec<String> = c
            .presence
            .phases(setup.iterations)
            .iter()
            .map(|(a, b)| format!("{a}..{b}"))
            .collect();
        out += &format!(
            "  condition {}: gestures [{}], phases {}\n",
            c.name,
            gestures.join(", "),
            phases.join(", ")
        );
    }
    out
}

/// `; own FIELD VALUE, ...` for the fields a group sets, or nothing.
fn own(fields: &[(&str, String)]) -> String {
    let fields: Vec<String> = (fields.iter())
        .map(|(field, value)| format!("{field} {value}"))
        .collect();
    match fields.as_slice() {
        [] => String::new(),
        fields => format!("; own {}", fields.join(", ")),
    }
}

/// A number of bytes in the unit that fits: `512 B`, `4.7 KB`, `3.3 GB`.
pub(super) fn size(bytes: u64) -> String {
    let units = ["B", "KB", "MB", "GB", "TB", "PB", "EB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 999.95 && unit + 1 < units.len() {
        value /= 1000.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.1} {}", units[unit])
    }
}

#[cfg(test)]
mod tests {
    use super::size;

    #[test]
    fn sizes_read_in_the_unit_that_fits() {
        assert_eq!(size(512), "512 B");
        assert_eq!(size(4_700), "4.7 KB");
        assert_eq!(size(999_960), "1.0 MB");
        assert_eq!(size(3_310_000_000), "3.3 GB");
        assert_eq!(size(u64::MAX), "18.4 EB");
    }
}
