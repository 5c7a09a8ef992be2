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
    let model = if std::env::args().nth(1).as_deref() == Some("paper") { ModelKind::Paper } else { ModelKind::Rigid };
    let opts = ShotOptions { model, rtol: 1e-6, ..Default::default() };
    let t = std::time::Instant::now();
    let n: u32 = std::env::var("N").ok().and_then(|v| v.parse().ok()).unwrap_or(3000);
    let mut acc = 0.0;
    for i in 0..n {
        let s = simulate(&Ball::paper(), &pat, &Release::paper(11.5, 1.8 + 1e-9 * i as f64), &lane, &opts).unwrap();
        acc += s.entry_board;
        if i == 0 {
            println!("steps {} rej {} evals {} events {}", s.n_steps, s.n_rejected, s.n_eval, s.n_events);
        }
    }
    println!("{:?} per shot {:?} {acc}", model, t.elapsed() / n);
}
