//! The shipped models load with RAI's frame order, joint layout and home pose.

use ry_kin::{Config, FrameId};
use ry_testutil::model;

#[test]
fn panda_home_pose_matches_reference() {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    assert_eq!(c.frame_count(), 37);
    assert_eq!(c.joint_dim(), 7);
    assert_eq!(c.joint_state(), vec![0.0, -0.5, 0.0, -2.0, 0.0, 2.0, -0.5]);
    assert_eq!(c.layout().active, vec![3, 5, 7, 9, 11, 13, 15]);
    let g = c.get("gripper").unwrap();
    let x = c.world(g).unwrap();
    let p = x.translation.vector;
    let q = x.rotation.quaternion();
    // behaviour.md §K6: position [0.47625, 0, 0.61678], quaternion [−0.95906, −0.03518, 0.24489, 0.13779].
    for (a, b) in [p.x, p.y, p.z].iter().zip([0.47625, 0.0, 0.61678]) {
        assert!((a - b).abs() < 1e-5, "{p:?}");
    }
    for (a, b) in [q.w, q.i, q.j, q.k]
        .iter()
        .zip([-0.95906, -0.03518, 0.24489, 0.13779])
    {
        assert!((a - b).abs() < 1e-5, "{q:?}");
    }
    let _ = FrameId(0);
}

#[test]
fn scenarios_load() {
    for (file, frames, dofs) in [
        ("scenarios/pandaSingle.g", 42, 7),
        ("scenarios/pandasTable.g", 78, 14),
    ] {
        let mut c = Config::new();
        c.add_file(&model(file), "").unwrap();
        assert_eq!((c.frame_count(), c.joint_dim()), (frames, dofs), "{file}");
    }
}

#[test]
fn restore_state_puts_back_the_exact_state() {
    let mut c = Config::new();
    c.add_file(&model("panda/panda.g"), "").unwrap();
    let q: Vec<f64> = c.joint_state().iter().map(|v| v + 0.123_456_789).collect();
    c.set_joint_state(&q).unwrap();
    let (rel, qs) = (c.state().rel.clone(), c.state().q.clone());
    let before = c.frame_state();
    let mut d = Config::new();
    d.add_str(&c.write(), None, "").unwrap();
    d.restore_state(&rel, &qs).unwrap();
    assert_eq!(d.frame_state(), before);
    assert_eq!(d.joint_state(), q);
    // lengths that do not fit are refused, the state stays
    assert!(d.restore_state(&rel[1..], &qs[1..]).is_err());
    let mut bad = qs.clone();
    bad[c.layout().active[0]].push(0.0);
    assert!(d.restore_state(&rel, &bad).is_err());
    assert_eq!(d.frame_state(), before);
}
