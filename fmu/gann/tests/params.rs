//! Parameter validation: each error names the FMI variable and its value.

use gann::{Controller, Mode, Params};
use nalgebra::Vector3;

fn err(f: impl FnOnce(&mut Params)) -> String {
    let mut p = Params::default();
    f(&mut p);
    let e = p.validate().expect_err("should be invalid");
    assert!(Controller::new(p).is_err());
    e.to_string()
}

#[test]
fn defaults_are_valid_and_are_the_papers() {
    let p = Params::default();
    p.validate().unwrap();
    assert_eq!(p.k1, Vector3::new(10.0, 9.0, 9.0));
    assert_eq!(p.arms[1].k2, Vector3::new(9.0, 4.5, 1.2));
    assert_eq!(p.arms[1].fd, Vector3::new(0.0, -3.0, 0.0));
    assert_eq!(p.tau_max, Vector3::new(50.0, 50.0, 15.0));
    assert_eq!(p.arms[0].kinematics, kinematics::baxter_left());
    assert_eq!(p.arms[1].kinematics, kinematics::baxter_right());
}

#[test]
fn each_violation_is_named_with_its_value() {
    let cases: Vec<(String, &str)> = vec![
        (err(|p| p.funnel.rho_inf[1] = 0.3), "rho_inf[2] = 0.3"),
        (err(|p| p.funnel.rho_inf[0] = 0.2), "rho_inf[1] = 0.2"),
        (err(|p| p.funnel.rho0[2] = -1.0), "rho0[3] = -1"),
        (err(|p| p.funnel.rho_inf[2] = 0.0), "rho_inf[3] = 0"),
        (err(|p| p.k1[0] = 0.0), "K1[1] = 0"),
        (err(|p| p.arms[1].k2[2] = -2.0), "right.K2[3] = -2"),
        (err(|p| p.funnel.a[1] = f64::NAN), "a[2] = NaN"),
        (err(|p| p.funnel.beta1[0] = 0.0), "beta1[1] = 0"),
        (err(|p| p.funnel.beta2[2] = -1.0), "beta2[3] = -1"),
        (err(|p| p.k_a = 0.0), "k_a = 0"),
        (err(|p| p.arms[0].theta = 0.0), "left.Theta = 0"),
        (err(|p| p.arms[1].gamma = -0.01), "right.gamma = -0.01"),
        (err(|p| p.varpi = 0.0), "varpi = 0"),
        (err(|p| p.arms[0].fd[1] = f64::INFINITY), "left.fd[2] = inf"),
        (err(|p| p.nn.centres = 5), "nn.centres = 5"),
        (err(|p| p.nn.centres = 1), "nn.centres = 1"),
        (err(|p| p.nn.q_min[1] = 3.0), "nn.q_min[2] = 3"),
        (err(|p| p.nn.v_max = 0.0), "nn.v_max = 0"),
        (err(|p| p.nn.width_scale = -1.0), "nn.width_scale = -1"),
        (err(|p| p.switch.d1_scale = 2.0), "switch.d1_scale = 2"),
        (err(|p| p.switch.d2_scale = 0.0), "switch.d2_scale = 0"),
        (err(|p| p.switch.omega = 0.5), "switch.omega = 0.5"),
        (err(|p| p.robust.c0[0] = 0.0), "fU.c0[1] = 0"),
        (err(|p| p.robust.c1[1] = -1.0), "fU.c1[2] = -1"),
        (err(|p| p.robust.c2[2] = f64::NAN), "fU.c2[3] = NaN"),
        (err(|p| p.tau_max[2] = 0.0), "tau_max[3] = 0"),
        (err(|p| p.xi_max = 1.0), "xi_max = 1"),
        (err(|p| p.xi_max = 0.0), "xi_max = 0"),
        (err(|p| p.arms[1].kinematics.base.y = f64::NAN), "kin.right.base[2] = NaN"),
        (err(|p| p.arms[0].kinematics.links[1].vector.x = f64::INFINITY), "kin.left.link2[1] = inf"),
        (err(|p| p.arms[0].kinematics.grip_heading = f64::NAN), "kin.left.grip_heading = NaN"),
    ];
    for (msg, expect) in cases {
        assert!(msg.contains(expect), "{msg:?} should contain {expect:?}");
    }
}

#[test]
fn ordering_constraints_name_the_other_parameter() {
    let m = err(|p| p.funnel.rho_inf[1] = 0.3);
    assert!(m.contains("rho0[2] = 0.2"), "{m}");
    let m = err(|p| p.switch.d1_scale = 2.0);
    assert!(m.contains("switch.d2_scale = 1.5"), "{m}");
}

#[test]
fn mode_index() {
    assert_eq!(Mode::from_index(0).unwrap(), Mode::Gann);
    assert_eq!(Mode::from_index(2).unwrap(), Mode::U2);
    let e = Mode::from_index(3).unwrap_err().to_string();
    assert!(e.contains("mode = 3"), "{e}");
    assert!(Mode::from_index(-1).is_err());
}
