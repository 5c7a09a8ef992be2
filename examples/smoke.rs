use bowlcore::*;
fn main() {
    let lane = Lane::default();
    let ball = Ball::paper();
    let flat = OilPattern::from_zones("flat", &[Zone { first_board: 1, last_board: 39, start_ft: 0.0, end_ft: 40.0, mu: 0.04 }], 0.2, &lane).unwrap();
    for model in [ModelKind::Paper, ModelKind::Rigid] {
        for rtol in [1e-6, 1e-9] {
            let rel = Release::paper(11.5, 1.8);
            let opts = ShotOptions { model, rtol, sample_dt: None, ..Default::default() };
            let t = std::time::Instant::now();
            let s = simulate(&ball, &flat, &rel, &Lane::paper(), &opts).unwrap();
            println!("{model:?} rtol {rtol:e}: {:?} {} off {:.4} ang {:.3} troll {:.4} steps {} rej {} ev {} events {} bp {:.2} {:.2} arrows {:.2} {:?}", s.outcome, s.reason, s.entry_offset*100.0, s.entry_angle_deg, s.t_roll, s.n_steps, s.n_rejected, s.n_eval, s.n_events, s.breakpoint_board, s.breakpoint_distance/0.3048, s.arrows_board, t.elapsed());
        }
    }
    let iso = Ball::new(6.8, 0.1085, 0.0635, 0.0, 0.0).unwrap();
    for model in [ModelKind::Paper, ModelKind::Rigid] {
        let rel = Release::paper(11.5, 1.8);
        let opts = ShotOptions { model, rtol: 1e-9, ..Default::default() };
        let s = simulate(&iso, &flat, &rel, &Lane::paper(), &opts).unwrap();
        println!("iso {model:?}: {:?} off {:.6} cm ang {:.4} troll {:.6} steps {} ev {} events {}", s.outcome, s.entry_offset*100.0, s.entry_angle_deg, s.t_roll, s.n_steps, s.n_eval, s.n_events);
    }
}
