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
    for (r, name) in [
        (Release::paper(11.5, 1.8), "paper"),
        (Release::from_bowler(10.0, 2.0, 17.0, 400.0, 50.0, 15.0, Hand::Right, 0.0).unwrap(), "b"),
    ] {
        for eps in [0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125] {
            let s = simulate(
                &b,
                &pat,
                &r,
                &lane,
                &ShotOptions { rtol: 1e-9, stick_slip_band: eps, max_steps: 200000, ..Default::default() },
            )
            .unwrap();
            println!(
                "{name} eps {eps}: {:?} x {:.7} angle {:.5} steps {} rej {} events {}",
                s.outcome, s.end_position[0], s.entry_angle_deg, s.n_steps, s.n_rejected, s.n_events
            );
        }
    }
}
