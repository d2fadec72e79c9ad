//! The start coupling: a route that depends on the start is recovered by conditioning on the
//! start, the independent per-step product is not; configuration errors are typed.

use splice_kinematics::{Scene, SerialChain};
use splice_lfd::coupling::{Context, CouplingConfig, Shrinkage};
use splice_lfd::demo::{Demonstration, SceneObject};
use splice_lfd::reproduce::Space;
use splice_lfd::skill::{LearnConfig, Skill, SkillError};

/// 1-D demonstrations x_c(s) = c·(1 − s)² + 5·sin(πs): the route scales with the start c.
/// (Heteroscedastic GPs: the `start` frame must be tight at step 0 to pin the start of a
/// robot-free reproduction; one homoscedastic noise level per channel is not.)
fn demo(c: f64) -> Demonstration {
    let t: Vec<f64> = (0..60).map(|k| k as f64 / 59.0).collect();
    let x = t
        .iter()
        .map(|s| c * (1.0 - s).powi(2) + 5.0 * (std::f64::consts::PI * s).sin())
        .collect();
    Demonstration::new(
        format!("c{c}"),
        t,
        vec!["x".into()],
        vec![x],
        vec![
            SceneObject::at("start", &[c]),
            SceneObject::at("goal", &[0.0]),
        ],
    )
    .unwrap()
}

fn path(skill: &Skill, c: f64, coupled: bool) -> Vec<f64> {
    let scene = Scene {
        objects: vec![
            SceneObject::at("start", &[c]),
            SceneObject::at("goal", &[0.0]),
        ],
        ..Scene::default()
    };
    let policy = skill
        .reproducer()
        .with_coupling(coupled)
        .reproduce_free(&scene, Space::Task)
        .unwrap();
    policy.steps.iter().map(|p| p.position[0]).collect()
}

/// How far the change of the reproduction between two starts is from the change of the true
/// route (the GP mean's own smoothing, the same for both starts, cancels).
fn worst_error(skill: &Skill, coupled: bool) -> f64 {
    let (a, b) = (17.0, -10.0);
    let (pa, pb) = (path(skill, a, coupled), path(skill, b, coupled));
    let (ta, tb) = (
        demo(a).resample(skill.steps()).unwrap(),
        demo(b).resample(skill.steps()).unwrap(),
    );
    (0..pa.len())
        .map(|k| ((pa[k] - pb[k]) - (ta.channels[0][k] - tb.channels[0][k])).abs())
        .fold(0.0, f64::max)
}

#[test]
fn conditioning_on_the_start_recovers_a_start_dependent_route() {
    let demos: Vec<Demonstration> = [-20.0, -8.0, 3.0, 11.0, 25.0].map(demo).to_vec();
    let mut results = Vec::new();
    for (context, shrinkage) in [
        (Context::OwnAndJoint, Shrinkage::Auto),
        (Context::All, Shrinkage::Auto),
        (Context::OwnAndJoint, Shrinkage::Fixed(0.0)),
        (Context::All, Shrinkage::Fixed(0.0)),
    ] {
        let config = LearnConfig {
            steps: 40,
            coupling: CouplingConfig {
                enabled: true,
                shrinkage,
                context,
                ..CouplingConfig::default()
            },
            ..LearnConfig::default()
        };
        let (skill, _) = Skill::learn(&demos, None, &config).unwrap();
        let coupling = skill.model().coupling().unwrap();
        // An exactly linear coupling: the data say shrink little (λ = 1 only for the start
        // frame's own context, whose step-0 value is 0 in every demonstration).
        assert!(
            coupling.shrinkage.iter().filter(|&&l| l < 0.5).count() >= 2,
            "{context:?}: {:?}",
            coupling.shrinkage
        );
        // Two starts between the demonstrated ones (range 45).
        let coupled = worst_error(&skill, true);
        let plain = worst_error(&skill, false);
        // The start frame's own step-0 value is 0 in every demonstration, so with its own
        // context only it cannot learn how its route depends on the start: `Own` helps less.
        // Without shrinkage the conditioning is exact; the data-driven λ (≈ 0.2 for 5
        // demonstrations even of an exactly linear coupling) keeps part of the independent
        // model. Measured (GP-mean intercept; see the output for the current figures): 0.81
        // (All), 1.48 (OwnAndJoint) against 5.23 uncoupled, 0.000 with λ = 0; on a change of
        // route of up to 27. (With its own start only, the `start`
        // frame, 0 at step 0 in every demonstration, cannot learn how its route depends on
        // the start: `Own` gives 5.43.)
        let ratio = match (context, shrinkage) {
            (Context::All, Shrinkage::Auto) => 0.25,
            (_, Shrinkage::Auto) => 0.4,
            _ => 0.002,
        };
        println!(
            "{context:?} {shrinkage:?}: worst error coupled {coupled:.3}, uncoupled {plain:.3}"
        );
        results.push((context, shrinkage, coupled, plain, ratio));
    }
    for (context, shrinkage, coupled, plain, ratio) in results {
        assert!(
            coupled < ratio * plain,
            "{context:?} {shrinkage:?}: {coupled} vs {plain}"
        );
    }
}

#[test]
fn no_coupling_is_the_independent_product_and_bad_shrinkage_is_an_error() {
    let demos: Vec<Demonstration> = [-20.0, -8.0, 3.0, 11.0].map(demo).to_vec();
    let base = LearnConfig {
        steps: 20,
        ..LearnConfig::homoscedastic()
    };
    let (off, _) = Skill::learn(
        &demos,
        None,
        &LearnConfig {
            coupling: CouplingConfig::off(),
            ..base.clone()
        },
    )
    .unwrap();
    assert!(off.model().coupling().is_none());
    let (on, _) = Skill::learn(&demos, None, &base).unwrap();
    // The coupling ignored reproduces exactly what a skill without one does.
    let scene = Scene {
        objects: vec![
            SceneObject::at("start", &[5.0]),
            SceneObject::at("goal", &[0.0]),
        ],
        ..Scene::default()
    };
    let a = on
        .reproducer()
        .with_coupling(false)
        .reproduce_free(&scene, Space::Task)
        .unwrap();
    let b = off
        .reproduce(None::<&SerialChain>, &scene, &[], Space::Task)
        .unwrap();
    assert_eq!(a, b);
    for bad in [-0.1, 1.5, f64::NAN] {
        let config = LearnConfig {
            coupling: CouplingConfig {
                shrinkage: Shrinkage::Fixed(bad),
                ..CouplingConfig::default()
            },
            ..base.clone()
        };
        assert!(matches!(
            Skill::learn(&demos, None, &config),
            Err(SkillError::Config {
                name: "coupling.shrinkage",
                ..
            })
        ));
    }
}
