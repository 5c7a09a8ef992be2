use bowlcore::*;
fn main() {
    let lane = Lane::default();
    let pat = OilPattern::from_zones(
        "short",
        &[
            Zone { first_board: 8, last_board: 32, start_ft: 0.0, end_ft: 35.0, mu: 0.04 },
            Zone { first_board: 3, last_board: 7, start_ft: 0.0, end_ft: 35.0, mu: 0.1 },
            Zone { first_board: 33, last_board: 37, start_ft: 0.0, end_ft: 35.0, mu: 0.1 },
        ],
        0.2,
        &lane,
    )
    .unwrap();
    let b = Ball::new(6.8, 0.1085, 0.0635, 0.0, 0.0).unwrap();
    let s = simulate(
        &b,
        &pat,
        &Release::paper(11.5, 1.8),
        &lane,
        &ShotOptions { rtol: 1e-9, sample_dt: Some(0.005), ..Default::default() },
    )
    .unwrap();
    let sm = s.samples.unwrap();
    let u0 = sm.slip[0];
    let n0 = (u0[0] * u0[0] + u0[1] * u0[1]).sqrt();
    for k in 0..sm.t.len() {
        let u = sm.slip[k];
        let n = (u[0] * u[0] + u[1] * u[1]).sqrt();
        let a = (u[0] * u0[1] - u[1] * u0[0]) / n0;
        if a.abs() > 1e-12 || k % 40 == 0 {
            println!("t {:.4} phase {} |u| {:.3e} across {:.3e} mu {}", sm.t[k], sm.phase[k], n, a, sm.mu[k]);
        }
    }
    println!("troll {} steps {} events {}", s.t_roll, s.n_steps, s.n_events);
}
