//! Thin wasm-bindgen bindings over `sim-core`, for the page's workers and for Node.
//!
//! Every function here converts arguments, calls one `sim-core` function and converts
//! the result back; no simulation logic lives in this crate. `web/src/wasm.ts` is the
//! only TypeScript module that imports the generated package.
use sim_core::genotype::Genotype;
use sim_core::swim::{swim, SwimSettings};
use sim_core::world::{Swimmer as CoreSwimmer, WorldSettings};
use wasm_bindgen::prelude::*;

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// The crate version, to check that page and package match.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Straight swimming with the brain off: the same JSON as `evoswim swim`, bit for bit.
#[wasm_bindgen]
pub fn swim_json(genome_json: &str, steps: u32, dt: f32) -> Result<String, JsError> {
    let genotype = Genotype::from_json(genome_json).map_err(err)?;
    let settings = SwimSettings::new(steps, dt).map_err(err)?;
    Ok(swim(&genotype, &settings).to_json())
}

/// A random valid creature within Table 1, as genome JSON (the same as `evoswim random`).
#[wasm_bindgen]
pub fn random_genome_json(seed: u64) -> String {
    sim_core::random::random_genotype(seed).to_json()
}

/// Validates genome JSON; returns the normalised JSON or throws a one-line error.
#[wasm_bindgen]
pub fn validate_genome_json(genome_json: &str) -> Result<String, JsError> {
    Genotype::from_json(genome_json)
        .map(|g| g.to_json())
        .map_err(err)
}

/// A creature stepping in its own world, for drawing. Call `free()` when done.
#[wasm_bindgen]
pub struct Swimmer(CoreSwimmer);

#[wasm_bindgen]
impl Swimmer {
    #[wasm_bindgen(constructor)]
    pub fn new(genome_json: &str, dt: f32) -> Result<Swimmer, JsError> {
        let genotype = Genotype::from_json(genome_json).map_err(err)?;
        let settings = WorldSettings::with_dt(dt).map_err(err)?;
        Ok(Swimmer(CoreSwimmer::new(&genotype, &settings)))
    }

    /// Number of body parts (capsules).
    pub fn body_parts(&self) -> u32 {
        self.0.body_parts() as u32
    }

    /// Index of the central body (the part nearest the initial centre of mass).
    pub fn central_body(&self) -> u32 {
        self.0.central_body() as u32
    }

    /// `[radius, length]` per body part; length is the cylinder without its caps.
    pub fn shapes(&self) -> Vec<f32> {
        self.0.shapes()
    }

    /// Advances `n` fixed steps; returns false once the run has blown up.
    pub fn step(&mut self, n: u32) -> bool {
        for _ in 0..n {
            if self.0.step().is_err() {
                return false;
            }
        }
        true
    }

    /// 7 floats per body part: centre x, y, z and rotation quaternion x, y, z, w
    /// (the capsule's axis is its local z).
    pub fn poses(&self) -> Vec<f32> {
        self.0.poses()
    }

    /// Centre of mass of the whole creature, `[x, y, z]`.
    pub fn com(&self) -> Vec<f32> {
        self.0.com().to_array().to_vec()
    }

    pub fn steps(&self) -> u32 {
        self.0.steps_done()
    }

    pub fn time(&self) -> f64 {
        self.0.time() as f64
    }

    pub fn blew_up(&self) -> bool {
        self.0.blew_up()
    }

    /// Equation 10 fitness so far.
    pub fn fitness(&self) -> f32 {
        self.0.fitness()
    }
}
