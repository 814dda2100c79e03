//! The genetic algorithms of both stages (paper sections 6 to 8), ask/tell.
//!
//! Each stage is a [`strategy::Strategy`]: [`stage1::Stage1`] (bodies and
//! controllers) and [`stage2::Stage2`] (brains) propose a population (`ask`),
//! evaluation happens elsewhere (a rayon pool in the `evoswim` command line, Web
//! Workers in the browser), and fitness comes back (`tell`). The genome is
//! `crate::creature::genotype`; each operator lives in its own module and takes the RNG it
//! uses; every child's RNG is seeded from (run seed, generation, index), so the
//! number of threads or workers never changes a result.
pub mod crossover;
pub mod evaluation;
pub mod grafting;
pub mod graph;
pub mod mutation;
pub mod provenance;
pub mod selection;
pub mod stage1;
pub mod stage2;
pub mod strategy;
pub mod vector;

use crate::error::InputError;
use std::cmp::Ordering;

/// The population a GA run may have: 2 to 10,000 (the command line's bound too).
pub const POPULATION_RANGE: [u32; 2] = [2, 10_000];
/// The generations a GA run may have: 1 to 100,000 (the command line's bound too).
pub const GENERATIONS_RANGE: [u32; 2] = [1, 100_000];

/// The bounds every GA run shares: `POPULATION_RANGE`, `GENERATIONS_RANGE`, and a
/// valid run length and time step.
pub fn check_run(
    population: usize,
    generations: u32,
    steps: u32,
    dt: f32,
) -> Result<(), InputError> {
    let [lo, hi] = POPULATION_RANGE;
    if !(lo as usize..=hi as usize).contains(&population) {
        return Err(InputError::new(
            "population",
            format!("{population} is out of range [{lo}, {hi}]"),
        ));
    }
    let [lo, hi] = GENERATIONS_RANGE;
    if !(lo..=hi).contains(&generations) {
        return Err(InputError::new(
            "generations",
            format!("{generations} is out of range [{lo}, {hi}]"),
        ));
    }
    crate::tasks::swim::check_steps(steps)?;
    crate::physics::world::check_dt(dt)
}

/// What `tell` checks of a told run: its fitness and its length.
pub struct Run {
    pub fitness: f64,
    /// The steps it took.
    pub steps: u64,
    /// It went to its end (was not cut short by a cull or a failure).
    pub to_the_end: bool,
}

/// Any stage's told outcome (stage 1's evaluation, stage 2's follow report), as a run.
pub trait RunOutcome {
    fn run(&self) -> Run;
}

/// Both stages' `tell`: puts told outcomes into a generation's slots (any order,
/// any batches), counting each individual's first evaluation. An outcome is
/// refused, its error naming the individual, if its index is outside the
/// population, its fitness is not finite, or its run's length cannot be one of a
/// run `length` steps long; a batch with one refused outcome is refused whole.
/// Returns true when the generation is complete and is to end (never once the
/// run is `done`).
pub fn take_outcomes<T: RunOutcome>(
    slots: &mut [Option<T>],
    total: &mut u64,
    results: Vec<(usize, T)>,
    length: u64,
    done: bool,
) -> Result<bool, InputError> {
    for (i, r) in &results {
        if *i >= slots.len() {
            return Err(InputError::new(
                "index",
                format!("{i} is not in the population"),
            ));
        }
        let run = r.run();
        check_fitness(run.fitness)
            .and_then(|()| check_length(run.steps, run.to_the_end, length))
            .map_err(|e| InputError::new(format!("individual {i} {}", e.field), e.message))?;
    }
    for (i, r) in results {
        if slots[i].is_none() {
            *total += 1;
        }
        slots[i] = Some(r);
    }
    Ok(!done && slots.iter().all(|e| e.is_some()))
}

/// Refuses a told fitness that is not a finite number. Ranking, roulette and the
/// history order and add fitnesses, and a NaN has no place in an order; no
/// evaluation of ours reports one (each stage's evaluation reports a run that went
/// non-finite as a blow-up with the worst fitness), so one told is a fault.
pub fn check_fitness(fitness: f64) -> Result<(), InputError> {
    if fitness.is_finite() {
        Ok(())
    } else {
        Err(InputError::new(
            "fitness",
            format!("{fitness} is not a finite number"),
        ))
    }
}

/// Refuses a told run whose length (`steps`) cannot be one of this run's: one that
/// `ran_to_the_end` must have run exactly `length` steps, one cut short at most
/// that many. Catches a result of another run, e.g. one with other settings.
pub fn check_length(steps: u64, ran_to_the_end: bool, length: u64) -> Result<(), InputError> {
    let fits = if ran_to_the_end {
        steps == length
    } else {
        steps <= length
    };
    if fits {
        return Ok(());
    }
    let what = if ran_to_the_end {
        "a run to the end"
    } else {
        "a run cut short"
    };
    Err(InputError::new(
        "steps",
        format!("{steps} steps for {what}, but this run's evaluations are {length} steps long"),
    ))
}

/// Orders two fitnesses that `check_fitness` let through: as `partial_cmp` would
/// (-0 and 0 tie, so the caller's tie-break decides), but as a total order, so a
/// sort can never panic or come out inconsistent.
pub fn cmp_fitness(a: f64, b: f64) -> Ordering {
    // Adding 0 turns -0 into +0 (IEEE 754, rounding to nearest) and leaves every
    // other value as it is.
    (a + 0.0).total_cmp(&(b + 0.0))
}
