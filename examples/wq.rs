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
    let balls = [Ball::paper(), Ball::from_bowler(15.0, 2.48, 0.054, 0.016, 8.55).unwrap()];
    let rels = [
        Release::paper(11.5, 1.8),
        Release::paper(10.0, 3.2),
        Release::from_bowler(10.0, 2.0, 17.0, 400.0, 50.0, 15.0, Hand::Right, 0.0).unwrap(),
        Release::from_bowler(15.0, 1.0, 15.0, 300.0, 30.0, 10.0, Hand::Right, 0.0).unwrap(),
    ];
    let rtol: f64 = std::env::var("RTOL").ok().and_then(|v| v.parse().ok()).unwrap_or(1e-6);
    let mut worst: f64 = 0.0;
    let mut steps = 0;
    let mut evals = 0;
    for b in &balls {
        for r in &rels {
            let refs =
                simulate(b, &pat, r, &lane, &ShotOptions { rtol: 1e-11, max_steps: 200000, ..Default::default() })
                    .unwrap();
            let s = simulate(b, &pat, r, &lane, &ShotOptions { rtol, ..Default::default() }).unwrap();
            let e = (s.end_position[0] - refs.end_position[0]).abs();
            worst = worst.max(e);
            steps += s.n_steps;
            evals += s.n_eval;
            if std::env::var_os("V").is_some() {
                println!(
                    "  {:?} {:?} err {e:.2e} ref steps {} ev {} | {} rej {} ev {} | troll {} {}",
                    s.outcome,
                    refs.outcome,
                    refs.n_steps,
                    refs.n_events,
                    s.n_steps,
                    s.n_rejected,
                    s.n_events,
                    s.t_roll,
                    refs.t_roll
                );
            }
        }
    }
    println!(
        "WQ {:?} rtol {rtol:e}: worst entry error {worst:.3e} m, steps/shot {}, evals/shot {}",
        std::env::var("WQ").ok(),
        steps / 8,
        evals / 8
    );
}
