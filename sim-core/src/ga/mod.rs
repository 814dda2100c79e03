//! The genetic algorithm of stage 1 (paper sections 6 and 8), ask/tell.
//!
//! [`stage1::Stage1`] proposes a population (`ask`), evaluation happens elsewhere
//! (a rayon pool in the `evoswim` command line, Web Workers in the browser) through
//! [`evaluation::evaluate`], and fitness comes back (`tell`). The genome is
//! `crate::genotype`; each operator lives in its own module and takes the RNG it
//! uses; every child's RNG is seeded from (run seed, generation, index), so the
//! number of threads or workers never changes a result.
pub mod crossover;
pub mod evaluation;
pub mod grafting;
pub mod graph;
pub mod mutation;
pub mod selection;
pub mod stage1;
pub mod stage2;
pub mod vector;

use crate::error::InputError;

/// The bounds every GA run shares: population 2 to 10,000, 1 to 100,000
/// generations, and a valid run length and time step.
pub fn check_run(
    population: usize,
    generations: u32,
    steps: u32,
    dt: f32,
) -> Result<(), InputError> {
    if !(2..=10_000).contains(&population) {
        return Err(InputError::new(
            "population",
            format!("{population} is out of range [2, 10000]"),
        ));
    }
    if !(1..=100_000).contains(&generations) {
        return Err(InputError::new(
            "generations",
            format!("{generations} is out of range [1, 100000]"),
        ));
    }
    crate::swim::check_steps(steps)?;
    crate::world::check_dt(dt)
}

/// Puts told results into a generation's slots (any order, any batches), counting
/// each individual's first evaluation; `check` may refuse a result. Returns true
/// when every slot is filled.
pub fn record<T>(
    slots: &mut [Option<T>],
    total: &mut u64,
    results: Vec<(usize, T)>,
    check: impl Fn(&T) -> Result<(), InputError>,
) -> Result<bool, InputError> {
    for (i, r) in results {
        if i >= slots.len() {
            return Err(InputError::new(
                "index",
                format!("{i} is not in the population"),
            ));
        }
        check(&r)?;
        if slots[i].is_none() {
            *total += 1;
        }
        slots[i] = Some(r);
    }
    Ok(slots.iter().all(|e| e.is_some()))
}
