use bowlcore::*;
use bowlcore::dynamics::*;
use bowlcore::integrate::*;
struct S<'a>(&'a Paper, f64);
impl System<7> for S<'_> { fn rhs(&self, _t: f64, y: &[f64;7], dy: &mut [f64;7]) { self.0.sliding_rhs(self.1, [0.0,1.0], y, dy) } }
fn main() {
    let ball = Ball::paper();
    let m = Paper::new(&ball, 0.0);
    let rel = Release::paper(11.5, 1.8).lane_initial(&Lane::default()).unwrap();
    let y0 = m.initial_state(&rel);
    let ctl = m.control(1e-6, 0.25);
    let sys = S(&m, 0.04);
    let n = 20000;
    let t = std::time::Instant::now();
    let mut acc = 0.0; let mut steps = 0;
    for _ in 0..n {
        let mut st = Dopri::new(&sys, 0.0, y0, 0.0, &ctl);
        while st.t < 2.0 { st.step(&sys, &ctl).unwrap(); }
        acc += st.y[0]; steps += st.n_accepted + st.n_rejected;
    }
    let el = t.elapsed();
    println!("per run {:?}, steps {} per run, per step {:?} {acc}", el / n, steps / n as u64, el / (steps as u32));
    let t = std::time::Instant::now();
    let mut dy = [0.0;7]; let mut y = y0;
    for i in 0..1_000_000 { y[2] = 0.1 + 1e-9 * i as f64; sys.rhs(0.0, &y, &mut dy); acc += dy[4]; }
    println!("rhs {:?} {acc}", t.elapsed() / 1_000_000);
}
