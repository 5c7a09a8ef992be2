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
    let b = Ball::from_bowler(15.0, 2.48, 0.054, 0.016, 8.55).unwrap();
    let r = Release::paper(11.5, 1.8);
    for rtol in [1e-6, 1e-9] {
        let s =
            simulate(&b, &pat, &r, &lane, &ShotOptions { rtol, sample_dt: Some(0.001), ..Default::default() }).unwrap();
        println!(
            "{:?} {} steps {} rej {} events {} t_end {}",
            s.outcome, s.reason, s.n_steps, s.n_rejected, s.n_events, s.t_end
        );
        let sm = s.samples.unwrap();
        let n = sm.t.len();
        for k in (n.saturating_sub(8))..n {
            println!(
                "  t {:.5} y {:.3} phase {} slip {:.3e} mu {}",
                sm.t[k],
                sm.y[k],
                sm.phase[k],
                (sm.slip[k][0].powi(2) + sm.slip[k][1].powi(2)).sqrt(),
                sm.mu[k]
            );
        }
    }
}
