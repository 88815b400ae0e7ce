//! Reading URDF: the features robot files use (rpy origins, signed axes, full inertia
//! tensors with rpy, links without inertia, fixed joints, transmissions, mimic joints
//! of a locked gripper), checked against the same robot built by hand, and bad files
//! refused at their line and column.

use kinodyn::spatial::{
    Body, Joint, KinematicTree, Pose, RigidInertia, forward_kinematics, inverse_dynamics,
    mass_matrix,
};
use kinodyn::urdf::{UrdfOptions, read_urdf};
use nalgebra::{DVector, Vector3};

/// A three-joint arm written for this test: an empty root link, a joint with an rpy
/// origin and a signed axis, a prismatic joint, a fixed flange, a two-finger gripper
/// with a mimic joint, and a transmission block whose `<joint>` is not a joint.
const ARM: &str = r#"<?xml version="1.0"?>
<robot name="test_arm">
  <link name="world_base"/>
  <link name="shoulder">
    <inertial>
      <origin xyz="0.01 -0.02 0.1" rpy="0.1 0.2 -0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.02"/>
    </inertial>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0.2 0 0.01"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <link name="slide">
    <inertial>
      <mass value="0.7"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.003" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.02"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <link name="finger_left">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="finger_right">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="yaw" type="continuous">
    <parent link="world_base"/><child link="shoulder"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.2" friction="0.01"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="shoulder"/><child link="upper"/>
    <origin xyz="0 0.05 0.12" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="3"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="upper"/><child link="slide"/>
    <origin xyz="0.4 0 0" rpy="0 -0.3 0"/>
    <axis xyz="2 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <joint name="flange_weld" type="fixed">
    <parent link="slide"/><child link="flange"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="flange"/><child link="finger_left"/>
    <origin xyz="0 0.01 0.05"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="flange"/><child link="finger_right"/>
    <origin xyz="0 -0.01 0.05"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0"/>
  </joint>
  <transmission name="yaw_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="yaw"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="yaw_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
"#;

/// The same arm, built by hand from the numbers above, with the fingers welded at an
/// opening of 0.02 m.
fn arm_by_hand() -> KinematicTree {
    let body = |name: &str, parent, joint, origin, inertia| {
        Body::new(name, parent, joint, origin, inertia)
    };
    let half_pi = std::f64::consts::FRAC_PI_2;
    let finger =
        RigidInertia::from_urdf(0.05, [0.0; 3], [0.0; 3], [1e-5, 0.0, 0.0, 1e-5, 0.0, 1e-5]);
    let bodies = vec![
        body(
            "world_base",
            None,
            Joint::fixed(),
            Pose::identity(),
            RigidInertia::zero(),
        ),
        body(
            "shoulder",
            Some(0),
            Joint::revolute(Vector3::z()),
            Pose::from_xyz_rpy([0.0, 0.0, 0.3], [0.0, 0.0, 0.5]),
            RigidInertia::from_urdf(
                2.5,
                [0.01, -0.02, 0.1],
                [0.1, 0.2, -0.3],
                [0.03, 0.001, -0.002, 0.04, 0.003, 0.02],
            ),
        ),
        body(
            "upper",
            Some(1),
            Joint::revolute(-Vector3::y()),
            Pose::from_xyz_rpy([0.0, 0.05, 0.12], [half_pi, 0.0, 0.0]),
            RigidInertia::from_urdf(
                1.5,
                [0.2, 0.0, 0.01],
                [0.0; 3],
                [0.01, 0.0, 0.0, 0.05, 0.0, 0.05],
            ),
        ),
        body(
            "slide",
            Some(2),
            Joint::prismatic(Vector3::x()),
            Pose::from_xyz_rpy([0.4, 0.0, 0.0], [0.0, -0.3, 0.0]),
            RigidInertia::from_urdf(
                0.7,
                [0.0; 3],
                [0.0; 3],
                [0.002, 0.0001, 0.0, 0.003, 0.0, 0.001],
            ),
        ),
        body(
            "flange",
            Some(3),
            Joint::fixed(),
            Pose::from_xyz_rpy([0.05, 0.0, 0.0], [0.0, half_pi, 0.0]),
            RigidInertia::from_urdf(
                0.3,
                [0.0, 0.0, 0.02],
                [0.0; 3],
                [0.0005, 0.0, 0.0, 0.0005, 0.0, 0.0002],
            ),
        ),
        body(
            "finger_left",
            Some(4),
            Joint::fixed(),
            Pose::from_xyz_rpy([0.0, 0.03, 0.05], [0.0; 3]),
            finger,
        ),
        body(
            "finger_right",
            Some(4),
            Joint::fixed(),
            Pose::from_xyz_rpy([0.0, -0.03, 0.05], [0.0; 3]),
            finger,
        ),
    ];
    KinematicTree::new(bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap()
}

fn options() -> UrdfOptions {
    UrdfOptions {
        locked: vec![("finger_left_joint".into(), 0.02)],
        ..UrdfOptions::default()
    }
}

#[test]
fn the_arm_reads_as_the_arm_built_by_hand() {
    let robot = read_urdf(ARM, &options()).unwrap();
    assert_eq!(robot.name, "test_arm");
    let names: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        ["yaw", "pitch", "extend"],
        "the transmission's <joint> is no joint"
    );
    assert_eq!(robot.joints[0].position_limits, None, "continuous");
    assert_eq!(robot.joints[0].damping, 0.2);
    assert_eq!(robot.joints[1].position_limits, Some((-2.0, 2.0)));
    assert_eq!(robot.joints[1].effort_limit, Some(40.0));
    let by_hand = arm_by_hand();
    let q = DVector::from_vec(vec![0.7, -0.4, 0.12]);
    let qd = DVector::from_vec(vec![0.3, -1.1, 0.2]);
    let qdd = DVector::from_vec(vec![-0.5, 0.8, 1.3]);
    let (a, b) = (&robot.tree, &by_hand);
    assert!((mass_matrix(a, &q) - mass_matrix(b, &q)).norm() < 1e-14);
    assert!(
        (inverse_dynamics(a, &q, &qd, &qdd) - inverse_dynamics(b, &q, &qd, &qdd)).norm() < 1e-13
    );
    let (fa, fb) = (forward_kinematics(a, &q), forward_kinematics(b, &q));
    for (pa, pb) in fa.iter().zip(&fb) {
        assert!((pa.rotation - pb.rotation).norm() < 1e-14);
        assert!((pa.translation - pb.translation).norm() < 1e-14);
    }
}

#[test]
fn the_flange_sits_where_the_origins_put_it() {
    // At q = 0 the flange's origin, by composing the origins by hand: the shoulder at
    // (0, 0, 0.3) turned 0.5 about z; the pitch frame 0.05 along the shoulder's y and
    // 0.12 up; then 0.4 along the pitch frame's x (its x is the shoulder's x), the slide
    // frame pitched by −0.3, and 0.05 along the slide's x.
    let robot = read_urdf(ARM, &options()).unwrap();
    let world = forward_kinematics(&robot.tree, &DVector::zeros(3));
    let (c, s) = (0.5f64.cos(), 0.5f64.sin());
    // The pitch frame is rolled by π/2 about x, so the slide's pitch of −0.3 about its
    // y turns its x within the shoulder's x-y plane: (cos 0.3, −sin 0.3, 0).
    let in_shoulder = Vector3::new(0.4 + 0.05 * 0.3f64.cos(), 0.05 - 0.05 * 0.3f64.sin(), 0.12);
    let expected = Vector3::new(
        c * in_shoulder.x - s * in_shoulder.y,
        s * in_shoulder.x + c * in_shoulder.y,
        0.3 + in_shoulder.z,
    );
    assert!(
        (world[4].translation - expected).norm() < 1e-14,
        "{} vs {expected}",
        world[4].translation
    );
}

/// "line:" of the first line of `text` holding `needle` (1-based).
fn line_of(text: &str, needle: &str) -> String {
    let line = text.lines().position(|l| l.contains(needle)).unwrap() + 1;
    format!("{line}:")
}

fn error_of(text: &str, options: &UrdfOptions) -> String {
    read_urdf(text, options).unwrap_err().to_string()
}

#[test]
fn bad_files_are_refused_at_their_line_and_column() {
    assert!(error_of("<robot><link name='a'></robot>", &UrdfOptions::default()).starts_with("1:"));
    let unlocked_mimic = error_of(ARM, &UrdfOptions::default());
    assert!(
        unlocked_mimic.starts_with(&line_of(ARM, "<mimic")),
        "{unlocked_mimic}"
    );
    assert!(
        unlocked_mimic.contains("mimics `finger_left_joint`"),
        "{unlocked_mimic}"
    );
    let floating = ARM.replace(
        r#"name="yaw" type="continuous""#,
        r#"name="yaw" type="floating""#,
    );
    let e = error_of(&floating, &options());
    assert!(e.starts_with(&line_of(ARM, r#"name="yaw" type"#)), "{e}");
    assert!(e.contains("`floating` is not supported"), "{e}");
    let bad_number = ARM.replace(r#"<mass value="1.5"/>"#, r#"<mass value="heavy"/>"#);
    let e = error_of(&bad_number, &options());
    assert!(
        e.starts_with(&line_of(ARM, r#"<mass value="1.5"/>"#)),
        "{e}"
    );
    assert!(e.contains("`heavy`"), "{e}");
    let two_roots = ARM.replace(
        "<link name=\"world_base\"/>",
        "<link name=\"world_base\"/><link name=\"stray\"/>",
    );
    let e = error_of(&two_roots, &options());
    assert!(e.contains("one tree") && e.contains("stray"), "{e}");
    let cycle = ARM.replace(
        "<parent link=\"world_base\"/><child link=\"shoulder\"/>",
        "<parent link=\"upper\"/><child link=\"shoulder\"/>",
    );
    let e = error_of(&cycle, &options());
    assert!(e.contains("a cycle of joints"), "{e}");
    let missing = ARM.replace(r#"<child link="slide"/>"#, r#"<child link="nowhere"/>"#);
    let e = error_of(&missing, &options());
    assert!(e.contains("no link named `nowhere`"), "{e}");
    let zero_axis = ARM.replace(r#"<axis xyz="0 -1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    assert!(error_of(&zero_axis, &options()).contains("nonzero"));
    let lock_unknown = UrdfOptions {
        locked: vec![("elbow".into(), 0.0)],
        ..UrdfOptions::default()
    };
    assert!(error_of(ARM, &lock_unknown).contains("no joint named `elbow`"));
}

#[test]
fn a_chain_of_ten_thousand_links_reads_without_recursion() {
    let mut text = String::from("<robot name='long'><link name='l0'/>");
    for i in 1..10_000 {
        text.push_str(&format!(
            "<link name='l{i}'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>\
             <joint name='j{i}' type='revolute'><parent link='l{}'/><child link='l{i}'/><origin xyz='0 0 0.1'/><axis xyz='0 1 0'/></joint>",
            i - 1
        ));
    }
    text.push_str("</robot>");
    let robot = read_urdf(&text, &UrdfOptions::default()).unwrap();
    assert_eq!(robot.tree.dof(), 9_999);
}
