//! Progress along the shapes people draw when asked for a path (the paths in
//! `tests/fixtures/paths/`, written by `node scripts/make-shapes.mjs`): figure
//! eights with and without their crossing at the start, a circle, a square, a
//! zigzag, a there-and-back, a curl that crosses itself, a spiral over its own
//! start. On each, with a creature actually swimming it:
//! - the reached arc (`progress` times the path's length) never decreases and never
//!   exceeds the length of the track the centre of mass swam;
//! - each time it moves, the point it moves to is within a body length of the
//!   centre of mass (the creature got there), so it never jumps ahead of it;
//! - the target never runs back behind the reached arc, nor onto another branch;
//! - progress starts at 0, and a follow ends at the end only with the creature
//!   within a body length of the path's last point;
//! - in stage 2, a brain that does not move scores worse (equation 11, lower is
//!   better) than one that swims the first half of the path.
use glam::Vec3;
use sim_core::creature::brain::BrainGene;
use sim_core::creature::genotype::Genotype;
use sim_core::tasks::follow::{follow, report_settings, FollowSettings, Follower, Group, K};
use sim_core::tasks::path::Path;

const SHAPES: [&str; 8] = [
    "eight-at-start",
    "eight-off-start",
    "circle",
    "square",
    "zigzag",
    "there-and-back",
    "curl",
    "spiral-over-start",
];

fn root(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel)
}

fn shape(name: &str) -> Path {
    let text = std::fs::read_to_string(root(&format!("tests/fixtures/paths/{name}.json"))).unwrap();
    Path::from_json(&text).unwrap()
}

fn follower_genome() -> Genotype {
    let text = std::fs::read_to_string(root("public/creatures/s-curve-follower.json")).unwrap();
    Genotype::from_json(&text).unwrap()
}

/// What a run did, step by step.
struct Trace {
    reached: Vec<f32>,
    swum: Vec<f32>,
    target: Vec<f32>,
    com: Vec<Vec3>,
    ended_at_end: bool,
    body_length: f32,
}

/// Runs `g` on `path` as `evoswim follow` does (its step count and end), watching it.
fn run(g: &Genotype, path: &Path) -> Trace {
    run_in(g, path, &Default::default())
}

/// `run` with the given physics.
fn run_in(g: &Genotype, path: &Path, physics: &sim_core::physics::world::PhysicsSettings) -> Trace {
    let (settings, place) = report_settings(g, path, None, physics).unwrap();
    let mut f = Follower::with(g, g.brain.as_ref(), path.clone(), &place, &settings);
    let mut t = Trace {
        reached: vec![f.reached_arc()],
        swum: vec![0.0],
        target: vec![],
        com: vec![f.swimmer().com()],
        ended_at_end: false,
        body_length: f.report().body_length,
    };
    for _ in 0..settings.steps {
        assert!(f.step(), "blew up");
        t.reached.push(f.reached_arc());
        t.swum.push(f.swum());
        t.target.push(f.target_arc());
        t.com.push(f.swimmer().com());
        if f.at_end() {
            t.ended_at_end = true;
            break;
        }
    }
    t
}

fn check(name: &str, path: &Path, t: &Trace) {
    let l = t.body_length;
    assert_eq!(t.reached[0], 0.0, "{name}: progress starts at 0");
    for k in 1..t.reached.len() {
        let (r0, r1) = (t.reached[k - 1], t.reached[k]);
        assert!(r1 >= r0, "{name}: step {k}: the reached arc went back {r0} -> {r1}");
        assert!(
            r1 <= t.swum[k] + 1e-3,
            "{name}: step {k}: reached {r1} m of path after swimming {} m",
            t.swum[k]
        );
        if r1 > r0 {
            let d = path.point_at(r1).distance(t.com[k]);
            assert!(d <= l * 1.001, "{name}: step {k}: reached a point {d} m away");
        }
        // The target is on the branch ahead of the reached arc: never behind it.
        assert!(
            t.target[k - 1] + 1e-3 >= r0,
            "{name}: step {k}: target at arc {} behind the reached arc {r0}",
            t.target[k - 1]
        );
        if k >= 2 {
            // Nor does it jump back to another branch. Within a step it may fall
            // back by what the look-ahead loses (the velocity times 1 s shrinks as
            // the creature slows within a stroke, and the branch's nearest point
            // moves back round a bend: at most 1.3 m on these shapes), but never by
            // half a body length. (A target held from running back at all was
            // tried: it ran ahead of the creature round the zigzag's and the curl's
            // turns, and the follower lost both.)
            let drop = t.target[k - 2] - t.target[k - 1];
            assert!(drop < 0.5 * l, "{name}: step {k}: the target ran back {drop} m");
        }
    }
    if t.ended_at_end {
        let d = t.com.last().unwrap().distance(*path.points.last().unwrap());
        assert!(d <= l * 1.001, "{name}: ended at the end {d} m from it");
    }
}

#[test]
fn progress_on_the_shapes_people_draw_is_the_path_swum() {
    let g = follower_genome();
    for name in SHAPES {
        let path = shape(name);
        let t = run(&g, &path);
        check(name, &path, &t);
        let last = *t.reached.last().unwrap();
        let back = t.target.windows(2).map(|w| w[0] - w[1]).fold(0.0f32, f32::max);
        eprintln!(
            "{name}: {:.1} m long, {} steps, reached {last:.2} m ({:.3}), swum {:.2} m, ended at end: {}, target's largest step back {back:.3} m",
            path.length(),
            t.reached.len() - 1,
            last / path.length(),
            t.swum.last().unwrap(),
            t.ended_at_end
        );
    }
}

#[test]
fn at_the_reference_physics_too() {
    // The figure eight from its crossing (done after 5 steps before) and the
    // zigzag (progress jumped 10 m a step), with 50 physics steps a step.
    use sim_core::physics::world::{PhysicsSettings, REFERENCE_SUBSTEPS};
    let g = follower_genome();
    let reference = PhysicsSettings::default().with_substeps(REFERENCE_SUBSTEPS);
    for name in ["eight-at-start", "zigzag"] {
        let path = shape(name);
        let t = run_in(&g, &path, &reference);
        check(name, &path, &t);
        let d = run(&g, &path);
        let (a, b) = (*t.reached.last().unwrap(), *d.reached.last().unwrap());
        eprintln!("{name}: reference {a:.2} m, default {b:.2} m");
        // The default physics and the reference agree within a body length on
        // the eight. Not on the zigzag: how far a brain gets round its sharp
        // corners is a knife edge of the closed loop, not of the integrator;
        // even the reference's own family disagrees there (progress 1.00, 0.46,
        // 0.92, 0.93 and 0.92 at 10, 20, 30, 50 and 100 equal steps a step), so
        // the zigzag is held to the checks above at both physics, not to one
        // figure.
        if name != "zigzag" {
            assert!((a - b).abs() <= t.body_length, "{name}: {a} vs {b}");
        }
    }
}

#[test]
fn a_creature_that_does_not_swim_reaches_nothing() {
    // The creature as evolved with every scale output at -1 (a scale of 0): it
    // holds still wherever it is set, even where the path's end or crossing is
    // under it.
    let g = follower_genome();
    let brain = still_brain(&g);
    for name in SHAPES {
        let path = shape(name);
        let still = Genotype { brain: Some(brain.clone()), ..g.clone() };
        let (settings, place) = report_settings(&still, &path, Some(200), &Default::default()).unwrap();
        let mut f = Follower::with(&still, Some(&brain), path.clone(), &place, &settings);
        for _ in 0..200 {
            assert!(f.step());
        }
        let r = f.report();
        assert!(r.progress < 0.02, "{name}: a still creature made progress {}", r.progress);
        assert!(!f.at_end(), "{name}: ended without swimming");
    }
}

/// A brain whose scale outputs are all -1: the controllers' signals are multiplied
/// by 0, so the body does not swim.
fn still_brain(g: &Genotype) -> BrainGene {
    let ph = sim_core::creature::development::develop(g);
    let n = ph.dofs();
    let hidden = sim_core::creature::brain::inputs(n);
    let len = sim_core::creature::brain::chromosome_length(n, hidden);
    let mut weights = vec![0.0; len];
    // Output rows (hidden then bias) after the hidden rows (inputs then bias).
    let inputs = sim_core::creature::brain::inputs(n);
    let first_output = hidden * (inputs + 1);
    for o in 0..n {
        weights[first_output + o * (hidden + 1) + hidden] = -40.0;
    }
    assert_eq!(first_output + (2 * n + 1) * (hidden + 1), len);
    BrainGene { hidden, weights }
}

#[test]
fn in_stage_2_a_brain_that_does_not_move_scores_worse_than_one_that_swims_half_the_path() {
    let g = follower_genome();
    let swimming = g.brain.clone().unwrap();
    let still = still_brain(&g);
    for name in SHAPES {
        let path = shape(name);
        let (fs, place) = report_settings(&g, &path, None, &Default::default()).unwrap();
        // How long the trained brain takes to swim the first half of this path.
        let mut f = Follower::with(&g, Some(&swimming), path.clone(), &place, &fs);
        let mut steps = 0;
        while f.reached_arc() < 0.5 * path.length() && steps < fs.steps {
            assert!(f.step());
            steps += 1;
        }
        assert!(
            f.reached_arc() >= 0.5 * path.length(),
            "{name}: the trained brain does not swim the first half ({:.3})",
            f.report().progress
        );
        // Stage 2's settings for a run of that length (abort at a heading failure).
        let settings = FollowSettings {
            steps,
            check_until: steps,
            abort: true,
            stop_at_end: false,
            k: K,
            ..fs
        };
        let a = follow(&g, Some(&swimming), &path, &place, &settings, &mut ());
        let b = follow(&g, Some(&still), &path, &place, &settings, &mut ());
        eprintln!("{name}: {steps} steps: swimming {:.2} ({:?}), still {:.2} ({:?})", a.fitness, a.group, b.fitness, b.group);
        assert_eq!(a.group, Group::Survivor, "{name}");
        assert!((a.group, a.fitness) < (b.group, b.fitness), "{name}: swimming {a:?} still {b:?}");
    }
}
