//! The genetic algorithm of stage 1 (paper sections 6 and 8), ask/tell.
//!
//! [`stage1::Stage1`] proposes a population (`ask`), evaluation happens elsewhere
//! (rayon natively, a pool of Web Workers in the browser) through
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
