//! Design bench for the sampled-data law: the circle task in pure Rust under a
//! chosen step, coupling, plant variant and controller option, with the
//! metrics of the validation (docs/robustness.md §1, `testkit::metrics`).
//!
//! `cargo run --release -p testkit --example sweep -- h=0.002 jacobi=1 coulomb=3 feedback=0`
//! (`bits=14`: the plant's encoder quantises to 14 bits; `estimate=1`: the controller is told so,
//! `encoder.quantize`; `rf=f`: `force.reference_rate` (f, f, f / 4), default 30, 0: off; `tg=0.05`: `force.gate_time`)
//! (`plant.NAME=value` or `plant.NAME[k]=value` sets a plant parameter by its
//! FMI name, e.g. one Monte-Carlo draw of docs/robustness.md §1.2). `start` is the
//! roughness over the start transient, 0.2–1.2 s (`testkit::metrics::START_TRANSIENT`).

use gann::{Controller, Params};
use nalgebra::Vector3;
use plant::{Plant, PlantParams, PlantSetup};
use testkit::{metrics, ClosedLoop, Coupling};

fn main() {
    let mut h = 1e-3;
    let mut jacobi = false;
    let mut pp = PlantParams::default();
    let mut cp = Params::default();
    let mut x0 = testkit::start_pose();
    let mut v0 = Vector3::zeros();
    let mut tend = 20.0;
    let mut bits = None;
    for a in std::env::args().skip(1) {
        let (k, v) = a.split_once('=').expect("key=value");
        let f: f64 = v.parse().unwrap_or(f64::NAN);
        match k {
            "h" => h = f,
            "jacobi" => jacobi = f != 0.0,
            "coulomb" => pp.coulomb *= f,
            "viscous" => pp.viscous *= f,
            "grasp" => {
                pp.k_lin *= f;
                pp.k_rot *= f;
                pp.d_lin *= f;
                pp.d_rot *= f;
            }
            "mass" => {
                pp.object_inertia *= f / pp.object_mass;
                pp.object_mass = f;
            }
            "klin" => pp.k_lin *= f,
            "dlin" => pp.d_lin *= f,
            "krot" => pp.k_rot *= f,
            "drot" => pp.d_rot *= f,
            "h_internal" => pp.h_internal = f,
            "links" => {
                for l in pp.links.iter_mut().flatten() {
                    l.mass *= f;
                    l.izz *= f;
                }
            }
            "mode" => cp.mode = gann::Mode::from_index(f as i64).unwrap(),
            "varpi" => cp.varpi = f,
            "vmax" => cp.nn.v_max = f,
            "profile" => cp.profile = gann::Profile::from_index(f as i64).unwrap(),
            "pose" => cp.pose_source = gann::PoseSource::from_index(f as i64).unwrap(),
            "tf" => cp.fusion_time = f,
            "g" => cp.sampled.slope_margin = f,
            "as" => cp.sampled.adot_scale = f,
            "hfp" => cp.force.kp_step = f,
            "hfi" => cp.force.ki_step = f,
            "kpf" => cp.force.kp_filter = f,
            "tg" => cp.force.gate_time = f,
            "rf" => cp.force.reference_rate = Vector3::new(f, f, 0.25 * f),
            "hp" => cp.sampled.barrier_step = f,
            "feedback" => cp.force.feedback = f != 0.0,
            "kp" => cp.force.kp = Vector3::repeat(f),
            "ki" => cp.force.ki = Vector3::repeat(f),
            "x0" => x0.x = f,
            "y0" => x0.y = f,
            "th0" => x0.z = f,
            "vx0" => v0.x = f,
            "tend" => tend = f,
            "bits" => {
                bits = Some(f as u32);
                cp.encoder.bits = f as u32;
            }
            "estimate" => cp.encoder.quantize = f != 0.0,
            _ if k.starts_with("plant.") => set_plant(&mut pp, &k["plant.".len()..], f),
            _ => panic!("unknown key {k}"),
        }
    }
    let plant = Plant::new(pp).unwrap();
    let mut circle = ClosedLoop::new(plant, Controller::new(cp).unwrap(), &x0, &v0, h).unwrap();
    if jacobi {
        circle.coupling = Coupling::Jacobi;
    }
    circle.encoder_bits = bits;
    let m = metrics::run(&mut circle, tend);
    let (w, c, r) = (m.worst_true, m.worst_controller, &m.roughness);
    println!(
        "true {:.3}/{:.3}/{:.3} controller {:.3}/{:.3}/{:.3} saturated {:.2}% dips {:.2}% fy_rms {:.4} rough {:.0} (t={:.2}, joint {}) start {:.3e}{}",
        w.x,
        w.y,
        w.z,
        c.x,
        c.y,
        c.z,
        100.0 * m.saturated,
        100.0 * m.switch_dips,
        m.force_rms_y,
        r.max,
        r.at.0,
        r.at.1,
        m.start_roughness.max,
        m.stopped.as_deref().map(|s| format!(" stopped: {s}")).unwrap_or_default()
    );
}

/// Component `k` (`name[k]`, 1-based; a scalar: `name`) of the plant parameter `name` of `plant::PARAMS`.
fn set_plant(pp: &mut PlantParams, name: &str, x: f64) {
    let (base, k) = match name.split_once('[') {
        Some((b, i)) => (b, i.trim_end_matches(']').parse::<usize>().expect("index") - 1),
        None => (name, 0),
    };
    let param = plant::PARAMS.iter().find(|p| p.name == base).expect("a plant parameter");
    param.check(k, x).expect("plant parameter in range");
    let mut setup = PlantSetup { params: *pp, ..PlantSetup::default() };
    (param.set)(&mut setup, k, x);
    *pp = setup.params;
}
