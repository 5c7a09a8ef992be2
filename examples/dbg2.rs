use bowlcore::*;
use bowlcore::dynamics::*;
use bowlcore::integrate::*;
struct S<'a>(&'a Rigid, f64, [f64;2]);
impl System<11> for S<'_> { fn rhs(&self, t: f64, y: &[f64;11], dy: &mut [f64;11]) { self.0.sliding_rhs(self.1, self.2, y, dy); if std::env::var_os("STAGES").is_some() { let u = self.0.slip(y); eprintln!("   stage t {t:.6} u {:?} dy5 {} q {:?}", u, dy[5], &y[7..]); } } }
fn main() {
    let ball = Ball::new(6.8, 0.1085, 0.0635, 0.0, 0.0).unwrap();
    let m = Rigid::new(&ball);
    let rel = Release::paper(11.5, 1.8).lane_initial(&Lane::default()).unwrap();
    let y0 = m.initial_state(&rel);
    let u = m.slip(&y0); let n = u[0].hypot(u[1]);
    let sys = S(&m, 0.2, [u[0]/n, u[1]/n]);
    let mut k1 = [0.0;11]; sys.rhs(0.0, &y0, &mut k1);
    let mut z = y0; for i in 0..11 { z[i] += 1e-4*k1[i]; }
    let u2 = m.slip(&z);
    let rate = ((u2[0]-u[0])*u[0] + (u2[1]-u[1])*u[1])/(n*1e-4);
    let tz = n / -rate;
    let beta = 1.0 + (0.1085f64/0.0635).powi(2);
    println!("n {n} rate {rate} exact {} tz {tz}", 0.2*9.80665*beta);
    // exact end
    let h = tz*(1.0-1e-6);
    let mut y1 = y0; for i in 0..7 { y1[i] += h*k1[i]; }
    for i in 0..2 { y1[i] = y0[i] + h*y0[i+2] + 0.5*h*h*k1[i+2]; }
    let ue = m.slip(&y1); println!("u end {:?} |u| {}", ue, ue[0].hypot(ue[1]));
    let mut k7 = [0.0;11]; sys.rhs(0.0, &y1, &mut k7);
    println!("k1[5] {} k7[5] {}", k1[5], k7[5]);
    let mut ctl = m.control(1e-9, h);
    ctl.h_max = h;
    let mut st = Dopri::new(&sys, 0.0, y0, h, &ctl);
    unsafe { std::env::set_var("STAGES", "1"); }
    let r = st.step(&sys, &ctl);
    let ue = m.slip(&st.y);
    let mut yq = st.y; yq[7]=1.0; yq[8]=0.0; yq[9]=0.0; yq[10]=0.0;
    println!("q end {:?} slip with identity q {:?} omega {:?} L/I {:?}", &st.y[7..], m.slip(&yq), m.omega(Phase::Sliding, &st.y), [st.y[4]/ball.principal_inertia().x, st.y[5]/ball.principal_inertia().x, st.y[6]/ball.principal_inertia().x]);
    println!("step {:?} rejected {} |u end| {:e} u {:?}", r, st.n_rejected, ue[0].hypot(ue[1]), ue);
}
#[allow(dead_code)]
fn unused() {}
