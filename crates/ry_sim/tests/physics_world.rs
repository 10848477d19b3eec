//! The physics world on robotic's scenes: a box dropped on the table comes to rest on its
//! surface, the robot holds its pose under its drives, and runs repeat bit for bit.

#![allow(clippy::unwrap_used)]

use ry_kin::Config;
use ry_sim::physics::{PhysicsParams, PhysicsWorld};

fn panda_with_box(z: f64) -> Config {
    let mut c = Config::new();
    let path = ry_testutil::model("scenarios/pandaSingle.g");
    c.add_file(&path, "").unwrap();
    c.add_str(
        &format!("box: {{ X: \"t(.3 .2 {z})\", shape: ssBox, size: [.06 .06 .06 .005], mass: .1 }}"),
        None,
        "",
    )
    .unwrap();
    c
}

fn run(c: &mut Config, steps: usize) -> (Vec<f64>, Vec<[f64; 7]>) {
    let mut w = PhysicsWorld::new(c, &PhysicsParams::default()).unwrap();
    let mut heights = Vec::with_capacity(steps);
    for _ in 0..steps {
        w.drive(c, None).unwrap();
        w.step(1e-3);
        w.pull(c).unwrap();
        heights.push(w.free_state().0[0][2]);
    }
    (heights, w.free_state().0)
}

#[test]
fn a_dropped_box_rests_on_the_table_and_the_robot_holds_still() {
    // the table top is at 0.65; the box (6 cm) falls from 0.3 m above its resting height
    let mut c = panda_with_box(0.98);
    let q0 = c.joint_state();
    let (z, _) = run(&mut c, 1000);
    let rest = 0.68;
    assert!((z[999] - rest).abs() < 2e-4, "final height {}", z[999]);
    // free fall: 0.3 m take sqrt(0.6 / 9.81) = 0.247 s; before that it has not touched
    assert!(z[240] > rest + 1e-3 && z[200] > rest + 0.09);
    // it never goes through the table
    assert!(z.iter().all(|&h| h > rest - 2e-3));
    let q = c.joint_state();
    for (a, b) in q.iter().zip(&q0) {
        assert!((a - b).abs() < 1e-9, "the robot drifted: {q:?}");
    }
}

#[test]
fn the_same_inputs_give_the_same_trajectory_bit_for_bit() {
    let (a, pa) = run(&mut panda_with_box(0.98), 400);
    let (b, pb) = run(&mut panda_with_box(0.98), 400);
    assert_eq!(
        a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(pa, pb);
}
