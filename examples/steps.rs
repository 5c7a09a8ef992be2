use bowlcore::*;
use bowlcore::dynamics::*;
use bowlcore::integrate::*;
struct S<'a>(&'a Rigid, f64);
impl System<11> for S<'_> { fn rhs(&self, _t: f64, y: &[f64;11], dy: &mut [f64;11]) { self.0.sliding_rhs(self.1, [0.0,1.0], y, dy) } }
fn main() {
    let ball = Ball::paper();
    let m = Rigid::new(&ball);
    let rel = Release::paper(11.5, 1.8).lane_initial(&Lane::paper()).unwrap();
    let y0 = m.initial_state(&rel);
    for wq in [0.0, 0.064, 1.0] {
        let mut ctl = m.control(1e-6, 0.25);
        for w in ctl.weight.iter_mut().skip(7) { *w = wq; }
        let sys = S(&m, 0.04);
        let mut st = Dopri::new(&sys, 0.0, y0, 0.0, &ctl);
        let mut n = 0;
        while st.t < 1.0 { st.step(&sys, &ctl).unwrap(); n += 1; if n % 50 == 0 { let u = m.slip(&st.y); println!("  t {:.3} h {:.2e} slip {:.3}", st.t, st.dense.h, u[0].hypot(u[1])); } }
        println!("wq {wq}: {} steps {} rejected to t=1", st.n_accepted, st.n_rejected);
    }
}
