use nalgebra::Vector4;
use uaav::control::observer::measure;
use uaav::control::{Controller, ControllerParams, NominalDynamics, ReferenceSample};
use uaav::physics::{Plant, PlantParams};

#[test]
fn scratch_dmeas() {
    for synth in [true, false] {
        let mut pp = PlantParams::default();
        pp.synthetic.enabled = synth;
        let plant = Plant::new(pp).unwrap();
        let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
        let ext = ReferenceSample::default();
        let mut x = plant.initial_state();
        let h = 1e-3;
        println!("synthetic {synth}");
        for k in 0..40 {
            let t = k as f64 * h;
            let prev = ctrl.committed().copied();
            let out = ctrl.commit(t, &x, &ext).unwrap();
            if let Some(c) = prev {
                let x1 = Vector4::new(x[0], x[1], x[2], x[4]);
                let x2 = Vector4::new(x[6], x[7], x[8], x[10]);
                let nom = ctrl.model().terms(t, &x1, &x2);
                let u = Vector4::new(c.output.tau[0], c.output.tau[1], c.output.tau[2], c.output.tau[4]);
                let dm = measure(h, &c.x2, &x2, &c.a_start, &(nom.f2 + nom.b * u));
                let dm = (c.m4 + nom.m4) * dm * 0.5;
                let ev = plant.evaluate(t - 0.5 * h, &x, &out.tau);
                println!(
                    "t {:.4} Dmeas {:9.4} {:9.4} {:9.5} {:9.4} | d(t-h/2) {:9.4} {:9.4} {:9.5} {:9.4} | phi {:.2e} p {:.2e} tauK {:.3e} tauY {:.3e}",
                    t, dm[0], dm[1], dm[2], dm[3], ev.disturbance[0], ev.disturbance[1], ev.disturbance[2], ev.disturbance[4], x[3], x[9], out.tau[3], out.tau[1]
                );
            }
            plant.integrate(t, h, &mut x, &out.tau).unwrap();
        }
    }
}
