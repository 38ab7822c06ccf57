//! Planar URDF arms (`arm = "robot.urdf"`): the dynamics of the chains armsim reads from a
//! file against Pinocchio's reading of the same file, the shipped URDF scenario, and the
//! one-line errors for what a planar chain cannot be.

use std::path::{Path, PathBuf};

use armsim::scenario::Scenario;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A scenario of the URDF at `file` (below the repository) starting at `theta`, `omega`
/// with constant torques `tau`.
fn scenario_text(file: &Path, theta: &[f64], omega: &[f64], tau: &[f64]) -> String {
    let mut text = format!(
        "model = \"rigid\"\narm = {:?}\nduration = 1\ngravity = 9.81\n",
        file.display().to_string()
    );
    for k in 0..theta.len() {
        text += &format!(
            "[[joints]]\nangle = {:?}\nvelocity = {:?}\ntorque = {:?}\n",
            theta[k], omega[k], tau[k]
        );
    }
    text
}

#[test]
fn dynamics_of_urdf_chains_agree_with_pinocchio_reading_the_same_files() {
    // tests/data/pinocchio_urdf.txt and tests/data/urdf/ from tools/pinocchio_urdf.py:
    // Pinocchio reads each file itself; the states, torques and accelerations are in
    // armsim's view of the plane (absolute angles, counter-clockwise), as that script says.
    let text = std::fs::read_to_string(root().join("tests/data/pinocchio_urdf.txt")).unwrap();
    let mut cases = 0;
    let mut files = std::collections::BTreeSet::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let mut words = line.split_whitespace();
        let file = root().join(words.next().unwrap());
        let n: usize = words.next().unwrap().parse().unwrap();
        let numbers: Vec<f64> = words.map(|x| x.parse().unwrap()).collect();
        assert_eq!(numbers.len(), 7 * n);
        let group = |k: usize| &numbers[k * n..(k + 1) * n];
        let (theta, omega, tau, alpha) = (group(0), group(1), group(2), group(3));
        let (lengths, lower, upper) = (group(4), group(5), group(6));
        let text = scenario_text(&file, theta, omega, tau);
        let scenario = Scenario::parse(&text, &root().join("x.toml"))
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let model = scenario.build_model();
        let state = scenario.initial_state();
        let mut dy = vec![0.0; state.len()];
        model.rhs(0.0, &state, &mut dy);
        for k in 0..n {
            let (got, want) = (dy[2 * k + 1], alpha[k]);
            assert!(
                (got - want).abs() <= 1e-6 * want.abs().max(1.0),
                "{} joint {k}: θ̈ {got} vs Pinocchio's {want}",
                file.display()
            );
            let length = scenario.arm.links[k].length;
            assert!(
                (length - lengths[k]).abs() < 1e-9,
                "{length} vs {}",
                lengths[k]
            );
            match &scenario.joints[k].stop {
                Some(stop) => {
                    assert!((stop.lower - lower[k]).abs() < 1e-9, "{file:?} {k} lower");
                    assert!((stop.upper - upper[k]).abs() < 1e-9, "{file:?} {k} upper");
                }
                None => assert!(lower[k].is_nan(), "{file:?} {k}: no stop"),
            }
        }
        files.insert(file);
        cases += 1;
    }
    assert!(
        files.len() >= 15 && cases >= 60,
        "{} files, {cases} cases",
        files.len()
    );
}

#[test]
fn the_shipped_urdf_scenario_holds_the_files_numbers() {
    // scenarios/planar_three_link.urdf's links, as its comment states them: rods of 0.4,
    // 0.3, 0.2 m and 1.2, 0.8, 0.4 kg, m L²/12 each, and the 0.3 kg gripper at the hand's
    // end (parallel axes: the hand's centre of mass moves to (0.4·0.1 + 0.3·0.2)/0.7).
    let scenario = Scenario::load(&root().join("scenarios/urdf_three_link.toml")).unwrap();
    let links = &scenario.arm.links;
    let hand_com: f64 = (0.4 * 0.1 + 0.3 * 0.2) / 0.7;
    let hand_inertia = 0.4 * 0.2 * 0.2 / 12.0
        + 0.4 * (0.1 - hand_com).powi(2)
        + 0.0001
        + 0.3 * (0.2 - hand_com).powi(2);
    let expected = [
        (0.4, 1.2, 0.2, 0.016),
        (0.3, 0.8, 0.15, 0.006),
        (0.2, 0.7, hand_com, hand_inertia),
    ];
    for (link, (length, mass, com, inertia)) in links.iter().zip(expected) {
        assert!((link.length - length).abs() < 1e-12);
        assert_eq!(link.mass, 0.0);
        assert!((link.link_mass - mass).abs() < 1e-12);
        assert!((link.center_of_mass - com).abs() < 1e-9, "{link:?}");
        assert!((link.inertia - inertia).abs() < 1e-6, "{link:?}");
    }
    let elbow = scenario.joints[1].stop.as_ref().unwrap();
    assert!((elbow.upper - 2.0943951).abs() < 1e-12 && elbow.restitution == 0.3);
    assert!(
        scenario.joints[0].stop.is_none(),
        "the shoulder is continuous"
    );
    // The kept text is the expanded one: it checks alone, without the URDF.
    assert!(!scenario.text.lines().any(|l| l.starts_with("arm")));
    let again = Scenario::parse(&scenario.text, Path::new("kept.toml")).unwrap();
    assert_eq!(again.arm.links, scenario.arm.links);
}

/// The one-line error of a scenario (`x.toml`, model `model`) of the URDF `robot`
/// (written as `robot.urdf` in a temporary folder) with `joints` tables.
fn error_of(robot: &str, model: &str, joints: &str) -> String {
    let folder = tempfile::tempdir().unwrap();
    std::fs::write(folder.path().join("robot.urdf"), robot).unwrap();
    let text = format!("model = \"{model}\"\narm = \"robot.urdf\"\nduration = 1\n{joints}");
    match Scenario::parse(&text, &folder.path().join("x.toml")) {
        Ok(_) => String::new(),
        Err(e) => {
            let message = e.to_string();
            message
                .strip_prefix(&format!("{}: ", folder.path().join("x.toml").display()))
                .unwrap_or(&message)
                .to_string()
        }
    }
}

/// A URDF of one link between `joint` and a tip, with `extra` before `</robot>`.
fn one_link(joint: &str, extra: &str) -> String {
    format!(
        r#"<robot name="r">
  <link name="base"/>
  {joint}
  <link name="rod">
    <inertial><origin xyz="0.25 0 0"/><mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="tip_joint" type="fixed"><parent link="rod"/><child link="tip"/>
    <origin xyz="0.5 0 0"/></joint>
  <link name="tip"/>
  {extra}
</robot>"#
    )
}

const HINGE: &str = r#"<joint name="hinge" type="continuous"><parent link="base"/>
  <child link="rod"/><axis xyz="0 -1 0"/></joint>"#;

#[test]
fn a_one_link_urdf_is_a_rod_pendulum() {
    assert_eq!(error_of(&one_link(HINGE, ""), "rigid", ""), "");
}

#[test]
fn what_a_planar_chain_cannot_be_is_one_line_naming_the_element() {
    let cases = [
        (
            one_link(&HINGE.replace("continuous", "prismatic"), ""),
            "rigid",
            "",
            "arm: robot.urdf joint `hinge` is prismatic: armsim's arms turn at revolute (or \
             continuous) joints, with fixed ones between",
        ),
        (
            one_link(&HINGE.replace("0 -1 0", "0 0 1"), ""),
            "rigid",
            "",
            "arm: robot.urdf joint `hinge`'s axis is not horizontal (0 0 1): armsim's arms \
             move in a vertical plane, gravity along −z",
        ),
        (
            one_link(
                HINGE,
                r#"<joint name="side" type="revolute"><parent link="base"/><child link="arm2"/>
                  <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="arm2"/>"#,
            ),
            "rigid",
            "",
            "arm: robot.urdf link `base` is the parent of 2 joints (`hinge`, `side`): armsim \
             takes one serial chain, without branches",
        ),
        (
            one_link(HINGE, "").replace(
                r#"<inertial><origin xyz="0.25 0 0"/><mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>"#,
                r#"<visual><geometry><mesh filename="rod.stl"/></geometry></visual>"#,
            ),
            "rigid",
            "",
            "arm: robot.urdf link `rod`, turned by joint `hinge`, has no mass (a mesh gives no \
             mass: armsim reads masses from <inertial>)",
        ),
        (
            one_link(HINGE, "").replace(
                r#"<joint name="tip_joint" type="fixed"><parent link="rod"/><child link="tip"/>
    <origin xyz="0.5 0 0"/></joint>
  <link name="tip"/>"#,
                "",
            ),
            "rigid",
            "",
            "arm: robot.urdf the last link `rod` has no fixed joint after it (a tool or tip \
             frame) to give its length",
        ),
        (
            one_link(HINGE, "").replace(
                r#"<origin xyz="0.25 0 0"/>"#,
                r#"<origin xyz="0.25 0 0.1"/>"#,
            ),
            "rigid",
            "",
            "arm: robot.urdf link `rod`'s centre of mass is 0.1 m off the line from joint \
             `hinge` to the next: armsim's links keep it on that line",
        ),
        (
            one_link(HINGE, ""),
            "paper",
            "",
            "arm: a URDF arm's links have mass and inertia, which the paper model's massless \
             rods do not: set model = \"rigid\"",
        ),
        (
            one_link(HINGE, ""),
            "rigid",
            "[[joints]]\nlength = 2\n",
            "joints[0].length: comes from arm = \"robot.urdf\" (joint `hinge`): leave it out here",
        ),
        (
            one_link(HINGE, ""),
            "rigid",
            "[[joints]]\n[[joints]]\n",
            "joints: robot.urdf has 1 joint (`hinge`): give one [[joints]] table for each, or \
             none",
        ),
        (
            "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/></robot>".to_string(),
            "rigid",
            "",
            "arm: robot.urdf has 2 root links (`a`, `b`): armsim takes one serial chain",
        ),
    ];
    for (robot, model, joints, expected) in cases {
        assert_eq!(error_of(&robot, model, joints), expected);
    }
}

#[test]
fn a_missing_urdf_names_the_file() {
    let folder = tempfile::tempdir().unwrap();
    let text = "model = \"rigid\"\narm = \"none.urdf\"\nduration = 1\n";
    let error = Scenario::parse(text, &folder.path().join("x.toml"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        error.ends_with("x.toml: arm: none.urdf: cannot read: No such file or directory"),
        "{error}"
    );
}
