//! Training the verb model: samples (phrase and trajectory) per second for one robot, and for
//! 1,000 robots each training its own model in parallel, against the matrix-product peak of
//! this CPU (a 256 x 256 x 256 product): `cargo bench --bench verbs`.
//!
//! Each robot holds the 12 demonstrations of `paper_verbs` (hidden 32, 50 steps of 8 joints,
//! two-word phrases); a training step is one Adam step on all 12 as one batch, and each
//! measured call loads the batch once and takes [`EPOCHS`] steps, as training at the end of
//! the phase loads once and takes thousands.

use divan::Bencher;
use divan::counter::ItemsCount;
use motorlex::lexicon::Gesture;
use motorlex::lstm::{Adam, Pass, Shape};
use motorlex::rng::AgentRng;
use motorlex::scenario::{self, Setup};
use motorlex::verbs::{VerbLearner, content_words};
use rand::SeedableRng;
use rayon::prelude::*;
use std::cell::RefCell;
use std::path::Path;

fn main() {
    let setup = setup();
    let shape = shape(&setup);
    println!(
        "one training sample: {:.2} MFLOP (hidden {}, {} steps x {} joints, 2 words)",
        shape.training_flops(2) as f64 / 1e6,
        shape.hidden,
        shape.steps,
        shape.joints
    );
    divan::main();
}

fn setup() -> Setup {
    scenario::load(Path::new("scenarios/paper_verbs.ron")).expect("bundled scenario")
}

fn shape(setup: &Setup) -> Shape {
    Shape {
        hidden: 32,
        joints: 8,
        steps: setup.robot.trajectory_steps as usize,
    }
}

/// A learner that heard 12 labels: every planned gesture at the first objects.
fn learner(setup: &Setup, seed: u64) -> VerbLearner {
    let mut l = VerbLearner::new(shape(setup), Adam::default(), AgentRng::seed_from_u64(seed));
    let n = setup.objects.len();
    let pairs = Gesture::ALL
        .iter()
        .flat_map(|&g| (0..n as u8).map(move |o| (g, o)))
        .filter(|&(g, o)| setup.bodies[0].gestures[g as usize * n + usize::from(o)].is_some())
        .take(12);
    for (g, o) in pairs {
        let words = content_words(&setup.dictionary, setup.caregiver.phrases.label(g, o));
        l.hear(&words, g, o, (g as usize * n + usize::from(o)) as u16);
    }
    assert_eq!(l.demonstrations().len(), 12);
    l
}

/// Adam steps per loaded batch.
const EPOCHS: u32 = 10;

/// Samples processed per call for `robots` robots.
const fn samples(robots: usize) -> usize {
    robots * 12 * EPOCHS as usize
}

thread_local! {
    static PASS: RefCell<Pass> = RefCell::new(Pass::new());
}

#[divan::bench]
fn train_one_robot(bencher: Bencher) {
    let setup = setup();
    let mut l = learner(&setup, 1);
    let target = |t: u16| setup.bodies[0].target(t).unwrap();
    let mut pass = Pass::new();
    bencher
        .counter(ItemsCount::new(samples(1)))
        .bench_local(|| l.train(0..12, EPOCHS, target, &mut pass));
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn train_1000_robots(bencher: Bencher) {
    let setup = setup();
    let mut robots: Vec<VerbLearner> = (0..1000).map(|i| learner(&setup, i)).collect();
    let target = |t: u16| setup.bodies[0].target(t).unwrap();
    bencher
        .counter(ItemsCount::new(samples(1000)))
        .bench_local(|| {
            robots.par_iter_mut().for_each(|l| {
                PASS.with_borrow_mut(|pass| l.train(0..12, EPOCHS, target, pass));
            })
        });
}

/// Side of the reference matrix products.
const N: usize = 256;

/// One N x N x N single-precision product into `c`.
fn product(a: &[f32], b: &[f32], c: &mut [f32]) {
    assert!(a.len() >= N * N && b.len() >= N * N && c.len() >= N * N);
    // SAFETY: the three buffers hold N x N row-major matrices (asserted), and `c`, borrowed
    // mutably, aliases neither operand.
    unsafe {
        matrixmultiply::sgemm(
            N,
            N,
            N,
            1.0,
            a.as_ptr(),
            N as isize,
            1,
            b.as_ptr(),
            N as isize,
            1,
            0.0,
            c.as_mut_ptr(),
            N as isize,
            1,
        );
    }
}

/// The reference for one core: one 256 x 256 x 256 single-precision product; items are
/// FLOPs.
#[divan::bench]
fn peak_matrix_product(bencher: Bencher) {
    let (a, b) = (vec![0.5f32; N * N], vec![0.25f32; N * N]);
    let mut c = vec![0.0f32; N * N];
    bencher
        .counter(ItemsCount::new(2 * N * N * N))
        .bench_local(|| {
            product(&a, &b, &mut c);
            divan::black_box(&c);
        });
}

/// The reference for every core: 64 such products spread over rayon's threads, as the
/// 1,000 robots are; items are FLOPs.
#[divan::bench(sample_count = 30)]
fn peak_matrix_product_all_cores(bencher: Bencher) {
    const PRODUCTS: usize = 64;
    let (a, b) = (vec![0.5f32; N * N], vec![0.25f32; N * N]);
    let mut out = vec![vec![0.0f32; N * N]; PRODUCTS];
    bencher
        .counter(ItemsCount::new(PRODUCTS * 2 * N * N * N))
        .bench_local(|| {
            out.par_iter_mut().for_each(|c| product(&a, &b, c));
            divan::black_box(&out);
        });
}
