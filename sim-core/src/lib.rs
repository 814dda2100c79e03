//! evoswim's simulation core: the paper's creatures, their water and their fitness.
//!
//! Pure Rust with no web dependency; it builds and tests natively and for wasm32.
//! The modules read as the model:
//! - [`creature`]: the genotype (section 3), its development (Figure 3), the
//!   controllers (equation 1), the brain (section 7.1), Table 1's ranges and
//!   random creatures within them;
//! - [`physics`]: the world of one creature (section 5), water drag (equations
//!   2 to 9), mass and muscles, and the articulated-body engines;
//! - [`tasks`]: swimming straight (equation 10's fitness) and following a path
//!   (equation 11);
//! - [`ga`]: the genetic algorithms of both stages, ask/tell;
//! - [`outputs`]: the MuJoCo model of a body and the page's overlays;
//! - [`error`] (one-line errors about untrusted input) and [`rng`] (seeded,
//!   platform-independent random numbers).
pub mod creature;
pub mod error;
pub mod ga;
pub mod outputs;
pub mod physics;
pub mod rng;
pub mod tasks;
