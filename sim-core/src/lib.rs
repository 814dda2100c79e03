//! evoswim's simulation core: the paper's creatures, their water and their fitness.
//!
//! Pure Rust with no web dependency; it builds and tests natively and for wasm32.
//! Modules follow the paper: `genotype` (section 3), `development` (Figure 3),
//! `controller` (equation 1), `drag` (equations 2 to 9), `physics` and `world`
//! (section 5),
//! `fitness` (equation 10), `swim` (a straight-swimming run and its report).
pub mod brain;
pub mod controller;
pub mod development;
pub mod drag;
pub mod error;
pub mod exact;
pub mod fitness;
pub mod follow;
pub mod ga;
pub mod generation;
pub mod genotype;
pub mod inspect;
pub mod mass;
pub mod mjcf;
pub mod path;
pub mod physics;
pub mod random;
pub mod ranges;
pub mod rng;
pub mod swim;
pub mod world;
