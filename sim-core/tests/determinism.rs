//! Guards for what would make the same seed give different results on
//! different machines, threads or targets (docs/model.md, "Determinism").
//! The end-to-end matrix (native with 1 and 2 threads, wasm under Node, the
//! page with 1 and 2 workers) is tests/browser/determinism.test.mjs.
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("readable source dir") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Platform math: the standard library's transcendental float methods call the
/// system's libm natively and another implementation in wasm, which may round
/// differently; `powi` leaves the order of its products to the compiler. The
/// core uses the `libm` crate (the same code everywhere) and explicit products.
/// Test modules (after `#[cfg(test)]`) may use them.
#[test]
fn the_core_uses_no_platform_math() {
    let forbidden = [
        "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
        "exp2", "exp_m1", "ln", "log", "log2", "log10", "ln_1p", "powf", "powi", "cbrt", "hypot",
        "sin_cos", "mul_add",
    ];
    let mut files = Vec::new();
    sources(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut files,
    );
    assert!(files.len() > 20, "found the sources");
    let mut found = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).expect("readable");
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        for (n, line) in code.lines().enumerate() {
            let line = line.split("//").next().unwrap_or("");
            for f in forbidden {
                let call = format!(".{f}(");
                if line.contains(&call) {
                    found.push(format!("{}:{}: {}", file.display(), n + 1, line.trim()));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "platform math in the core:\n{}",
        found.join("\n")
    );
}

/// Floats through JSON: every result crosses JSON text (worker to coordinator,
/// page to file); serde_json's `float_roundtrip` reads back the very bits.
#[test]
fn floats_survive_json_bit_for_bit() {
    let mut rng = sim_core::rng::Rng::new(7);
    let mut n = 0;
    while n < 20_000 {
        let bits = rng.next_u64();
        let x = f64::from_bits(bits);
        let y = f32::from_bits(bits as u32);
        if !x.is_finite() || !y.is_finite() {
            continue;
        }
        let back: f64 = serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap();
        assert_eq!(back.to_bits(), x.to_bits(), "{x:e}");
        let back: f32 = serde_json::from_str(&serde_json::to_string(&y).unwrap()).unwrap();
        assert_eq!(back.to_bits(), y.to_bits(), "{y:e}");
        n += 1;
    }
}

/// The same creature, twice in one process and in two worlds at once,
/// steps to the same bits: no hidden state shared between worlds.
#[test]
fn worlds_share_no_state() {
    use sim_core::tasks::swim::{swim, SwimSettings};
    let settings = SwimSettings::new(200, 0.05).unwrap();
    let a = sim_core::creature::random::random_genotype(11);
    let b = sim_core::creature::random::random_genotype(12);
    let first = swim(&a, &settings).to_json();
    let _ = swim(&b, &settings);
    let threads: Vec<_> = (0..2)
        .map(|_| {
            let a = a.clone();
            std::thread::spawn(move || swim(&a, &SwimSettings::new(200, 0.05).unwrap()).to_json())
        })
        .collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), first);
    }
    assert_eq!(swim(&a, &settings).to_json(), first);
}
