use bowlcore::*;
fn main() {
    let lane = Lane::default();
    let ball = Ball::new(6.8, 0.1085, 0.0635, 0.0, 0.0).unwrap();
    let pat = OilPattern::from_zones("flat", &[Zone{first_board:1,last_board:39,start_ft:0.0,end_ft:40.0,mu:0.04}], 0.2, &lane).unwrap();
    let rel = Release::paper(11.5, 1.8);
    for m in [ModelKind::Rigid, ModelKind::Paper] {
        let s = simulate(&ball, &pat, &rel, &lane, &ShotOptions{model:m, rtol:1e-9, ..Default::default()}).unwrap();
        println!("{m:?} x {:.15} y {:.15} t {:.15} troll {:.15} steps {} events {}", s.end_position[0], s.end_position[1], s.t_end, s.t_roll, s.n_steps, s.n_events);
    }
    let u = Ball::new(6.8, 0.1085, 0.0635, 0.0, 0.0).unwrap();
    for (mu, b, a, w) in [(0.2, 15.0, 1.0, [-30.0, -10.0, 0.0]), (0.1, 11.5, 1.8, [-30.0,-30.0,10.0]), (0.2, 10.0, 3.0, [-40.0,-5.0,0.0])] {
        let pat = OilPattern::from_zones("u", &[Zone{first_board:1,last_board:39,start_ft:0.0,end_ft:60.0,mu}], 0.2, &lane).unwrap();
        let rel = Release::new(b, a, 8.0, w, Hand::Right, 0.0).unwrap();
        let s = simulate(&u, &pat, &rel, &lane, &ShotOptions{rtol:1e-9, ..Default::default()}).unwrap();
        println!("{mu} {b} {a} {w:?}: {:?} {} troll {}", s.outcome, s.entry_board, s.t_roll);
    }
}
