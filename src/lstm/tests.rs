use super::*;
use rand::SeedableRng;
use rand_pcg::Pcg32;

fn model(shape: Shape, words: usize) -> Seq2Seq {
    let mut rng = Pcg32::seed_from_u64(7);
    let mut m = Seq2Seq::new(shape, Adam::default(), &mut rng);
    for _ in 0..words {
        m.add_word(&mut rng);
    }
    m
}

/// A smooth target: joint k follows a k-dependent arc over the steps.
fn arc(shape: Shape, phase: f32) -> Vec<f32> {
    let (t, j) = (shape.steps, shape.joints);
    (0..t * j)
        .map(|i| {
            let (step, k) = ((i / j) as f32 / (t - 1) as f32, (i % j) as f32);
            0.6 * (std::f32::consts::PI * step).sin() * (0.3 + 0.1 * k + phase) - 0.2 * step * k
        })
        .collect()
}

#[test]
fn gradients_match_finite_differences() {
    let shape = Shape {
        hidden: 3,
        joints: 2,
        steps: 4,
    };
    let mut m = model(shape, 3);
    // A phrase that starts late, one with a silent step, and a full one.
    let phrases: [&[u16]; 3] = [&[0, 2], &[1, SILENCE], &[2, 1, 0]];
    let targets = [arc(shape, 0.0), arc(shape, 0.5), arc(shape, -0.4)];
    let mut pass = Pass::new();
    pass.load(shape, 3, |b| (phrases[b], Some(&targets[b][..])));
    pass.forward(&m);
    pass.backward(&m);
    let analytic = pass.gradients().to_vec();
    let eps = 1e-2;
    let mut worst = 0.0f32;
    for (i, &exact) in analytic.iter().enumerate() {
        let w = m.weights[i];
        m.weights[i] = w + eps;
        let up = pass.forward(&m);
        m.weights[i] = w - eps;
        let down = pass.forward(&m);
        m.weights[i] = w;
        let numeric = (up - down) / (2.0 * eps);
        let err = (numeric - exact).abs() / exact.abs().max(1e-2);
        worst = worst.max(err);
    }
    assert!(worst < 2e-2, "worst relative gradient error {worst}");
    assert!(analytic.iter().all(|g| g.is_finite()) && analytic.iter().any(|&g| g != 0.0));
}

#[test]
fn a_silent_step_runs_the_cell_on_where_a_late_start_does_not() {
    let shape = Shape {
        hidden: 4,
        joints: 2,
        steps: 3,
    };
    let m = model(shape, 2);
    let run = |phrase: &[u16]| {
        let mut pass = Pass::new();
        pass.load(shape, 2, |b| {
            if b == 0 {
                (phrase, None)
            } else {
                (&[0, 1][..], None)
            }
        });
        pass.forward(&m);
        let mut out = vec![0.0; shape.steps * shape.joints];
        pass.generated(0, &mut out);
        out
    };
    let (late, silent, alone) = (run(&[1]), run(&[SILENCE, 1]), run(&[1]));
    assert_eq!(late, alone, "deterministic");
    assert_ne!(late, silent);
}

#[test]
fn a_batch_gradient_is_the_mean_of_its_phrases() {
    let shape = Shape {
        hidden: 4,
        joints: 3,
        steps: 5,
    };
    let m = model(shape, 3);
    let phrases: [&[u16]; 2] = [&[0, 2], &[1]];
    let targets = [arc(shape, 0.1), arc(shape, 0.7)];
    let mut pass = Pass::new();
    let mut alone = vec![0.0f32; m.weights.len()];
    for b in 0..2 {
        pass.load(shape, 1, |_| (phrases[b], Some(&targets[b][..])));
        pass.forward(&m);
        pass.backward(&m);
        for (a, g) in alone.iter_mut().zip(pass.gradients()) {
            *a += g / 2.0;
        }
    }
    pass.load(shape, 2, |b| (phrases[b], Some(&targets[b][..])));
    pass.forward(&m);
    pass.backward(&m);
    for (a, g) in alone.iter().zip(pass.gradients()) {
        assert!((a - g).abs() < 1e-6, "{a} vs {g}");
    }
}

#[test]
fn one_phrase_is_learned_to_a_low_error() {
    let shape = Shape {
        hidden: 32,
        joints: 8,
        steps: 50,
    };
    let mut m = model(shape, 4);
    let target = arc(shape, 0.2);
    let mut pass = Pass::new();
    pass.load(shape, 1, |_| (&[3, 1][..], Some(&target[..])));
    let first = m.loss(&mut pass);
    for _ in 0..400 {
        m.train(&mut pass);
    }
    let last = m.loss(&mut pass);
    assert!(last < 1e-4 && last < first / 100.0, "{first} -> {last}");
    assert_eq!(m.updates(), 400);
}

#[test]
fn a_new_word_appends_an_input_row() {
    let shape = Shape {
        hidden: 2,
        joints: 1,
        steps: 2,
    };
    let mut m = model(shape, 0);
    let core = m.parameters();
    let mut rng = Pcg32::seed_from_u64(1);
    assert_eq!((m.add_word(&mut rng), m.add_word(&mut rng)), (0, 1));
    assert_eq!((m.words(), m.parameters()), (2, core + 16));
    assert_eq!(m.first.len(), m.weights.len());
}
