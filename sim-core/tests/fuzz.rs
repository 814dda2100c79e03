//! Untrusted input at scale: mangled genome and path files must end in a clean
//! error or a valid body that swims, never a panic. (Issue 6's fuzzing starts here;
//! more cases: `npm run fuzz:nightly`, or PROPTEST_CASES=100000 cargo test --release --test fuzz.)
use proptest::prelude::*;
use sim_core::creature::genotype::Genotype;
use sim_core::tasks::path::Path;
use sim_core::tasks::swim::{swim, SwimSettings};

/// Cases per property: 10,000 in CI, `PROPTEST_CASES` when set (the nightly
/// script, `npm run fuzz:nightly`, asks for a million).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}

fn valid_genome_text(seed: u64) -> String {
    sim_core::creature::random::random_genotype(seed).to_json()
}

/// One mangling of a JSON text.
#[derive(Debug, Clone)]
enum Mangle {
    Truncate(usize),
    Flip(usize, u8),
    NumberAt(usize, &'static str),
    Insert(usize, &'static str),
}

fn mangle() -> impl Strategy<Value = Mangle> {
    let numbers = prop_oneof![
        Just("1e999"),
        Just("-1e999"),
        Just("NaN"),
        Just("1e-999"),
        Just("-0"),
        Just("1e38"),
        Just("99999999999999999999"),
        Just("-5"),
        Just("0"),
        Just("1000000"),
        Just("\"x\""),
        Just("null"),
        Just("[]"),
        Just("{}"),
        Just("true"),
    ];
    let inserts = prop_oneof![
        Just("["),
        Just("]"),
        Just("{"),
        Just("}"),
        Just(","),
        Just("\""),
        Just(":"),
        Just("\\u0000")
    ];
    prop_oneof![
        (0usize..4000).prop_map(Mangle::Truncate),
        (0usize..4000, any::<u8>()).prop_map(|(i, b)| Mangle::Flip(i, b)),
        (0usize..4000, numbers).prop_map(|(i, n)| Mangle::NumberAt(i, n)),
        (0usize..4000, inserts).prop_map(|(i, s)| Mangle::Insert(i, s)),
    ]
}

fn apply(text: &str, m: &Mangle) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    let at = |i: usize| if b.is_empty() { 0 } else { i % b.len() };
    match m {
        Mangle::Truncate(i) => {
            let i = at(*i);
            b.truncate(i);
        }
        Mangle::Flip(i, x) => {
            let i = at(*i);
            if !b.is_empty() {
                b[i] ^= x;
            }
        }
        Mangle::NumberAt(i, n) => {
            // Replace the number that starts at or after i with n.
            let s = String::from_utf8_lossy(&b).into_owned();
            let mut i = if s.is_empty() { 0 } else { *i % s.len() };
            while !s.is_char_boundary(i) {
                i -= 1;
            }
            if let Some(off) = s[i..].find(|c: char| c.is_ascii_digit() || c == '-') {
                let start = i + off;
                let end = start
                    + s[start..]
                        .find(|c: char| !(c.is_ascii_digit() || "-+.eE".contains(c)))
                        .unwrap_or(s.len() - start);
                return format!("{}{}{}", &s[..start], n, &s[end..]).into_bytes();
            }
        }
        Mangle::Insert(i, s) => {
            let i = at(*i);
            b.splice(i..i, s.bytes());
        }
    }
    b
}

fn check_genome(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    match Genotype::from_json(text) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                !msg.is_empty() && !msg.contains('\n'),
                "error must be one line: {msg:?}"
            );
        }
        Ok(g) => {
            let r = swim(&g, &SwimSettings::new(20, 0.05).unwrap());
            assert!(r.distance.is_finite() && r.fitness.is_finite());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn mangled_genomes_are_refused_or_swim(seed in 0u64..50, m1 in mangle(), m2 in mangle()) {
        let once = apply(&valid_genome_text(seed), &m1);
        check_genome(&once);
        let twice = apply(&String::from_utf8_lossy(&once), &m2);
        check_genome(&twice);
    }

    #[test]
    fn random_bytes_are_refused(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        check_genome(&bytes);
        if let Ok(text) = std::str::from_utf8(&bytes) {
            prop_assert!(Path::from_json(text).is_err());
        }
    }

    #[test]
    fn mangled_paths_are_refused_or_valid(m in mangle()) {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../public/paths/heart.json")).unwrap();
        let b = apply(&text, &m);
        if let Ok(t) = std::str::from_utf8(&b) {
            if let Ok(p) = Path::from_json(t) {
                prop_assert!(p.length().is_finite() && p.length() > 0.0);
                let (target, near) = p.target(glam::Vec3::new(1.0, 2.0, 0.5), glam::Vec3::new(0.3, 0.0, 0.1));
                prop_assert!(target.is_finite() && near.distance.is_finite());
            }
        }
    }
}

#[test]
fn a_path_of_a_million_points_is_refused_without_building_it() {
    let mut text = String::from(r#"{"format":"evoswim-path","version":1,"points":["#);
    for i in 0..1_000_000 {
        if i > 0 {
            text.push(',');
        }
        text.push_str("[0,0,1]");
    }
    text.push_str("]}");
    let e = Path::from_json(&text).unwrap_err();
    assert!(e.to_string().contains("points"), "{e}");
}
