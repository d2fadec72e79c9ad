//! Scene JSON (`splice_kinematics::Scene::from_json_str`).
//!
//! Invariants: `Ok` or an error with a message; an `Ok` scene validates, its collision
//! obstacles build (one per obstacle, plus the table), every 3-D object has a finite pose; it
//! writes and reads back equal, and writing that again gives the same text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use splice_fuzz::check_message;
use splice_kinematics::Scene;

fuzz_target!(|text: &str| {
    let scene = match Scene::from_json_str(text) {
        Ok(scene) => scene,
        Err(e) => return check_message(&e),
    };
    assert_eq!(scene.validate(), Ok(()));
    let obstacles = scene
        .collision_obstacles()
        .expect("a read scene has obstacles");
    assert_eq!(
        obstacles.len(),
        scene.obstacles.len() + usize::from(scene.table_height.is_some())
    );
    for o in &scene.objects {
        if o.position.len() == 3 {
            let pose = scene.object_pose(&o.name).expect("a 3-D object has a pose");
            assert!(pose.translation.vector.iter().all(|x| x.is_finite()));
            assert!(pose.rotation.coords.iter().all(|x| x.is_finite()));
        }
    }
    let written = scene.to_json_string();
    let back = Scene::from_json_str(&written)
        .unwrap_or_else(|e| panic!("a written scene does not read back: {e}\n{written}"));
    assert_eq!(back, scene, "round trip");
    assert_eq!(back.to_json_string(), written, "second write");
});
