//! scratch
use takeoff_model::integrate::{integrate, Limits, Method, OdeSystem};
use takeoff_model::{Dynamics, Model};
struct NoEvent<'a>(&'a Dynamics);
impl OdeSystem for NoEvent<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> f64 {
        self.0.eval(t, y, dy);
        1.0
    }
}
fn main() {
    for preset in ["spring-mass", "spring-mass-lengthening", "two-mass"] {
        let model = Model::preset(preset).unwrap();
        let mut p = model.defaults();
        model.set(&mut p, "k", 15000.0).unwrap();
        let (d, y0) = Dynamics::new(model, p, false);
        let sys = NoEvent(&d);
        let r = integrate(&sys, 0.0, &y0, 0.08, Method::PRECISE, &Limits::DEFAULT);
        for (name, mk) in [
            ("rk4", (|dt| Method::Rk4 { dt }) as fn(f64) -> Method),
            ("dp5", |dt| Method::FixedDormandPrince { dt }),
        ] {
            let mut out = String::new();
            for dt in [1.6e-2, 8e-3, 4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4] {
                let s = integrate(&sys, 0.0, &y0, 0.08, mk(dt), &Limits::DEFAULT);
                let e = s
                    .y_end()
                    .iter()
                    .zip(r.y_end())
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                out += &format!(" {dt:e}:{e:.2e}");
            }
            println!("{preset} {name}{out}");
        }
    }
}
