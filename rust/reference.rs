//! Reference problems with closed-form answers (DESIGN §9), shared by tests and benches.
//!
//! An isotropic ball (I = m·k² about every axis) sliding on friction μ: the slip direction û is
//! constant, the centre decelerates at μ·g along û, and |u| falls at μ·g·(1 + r²/k²). So on
//! piecewise-constant friction the path is piecewise parabolic with one slip direction, and the ball
//! rolls straight once |u| reaches zero.

use crate::units::G;

/// Closed-form motion of an isotropic ball on piecewise-constant friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsotropicShot {
    /// Radius, m.
    pub r: f64,
    /// Radius of gyration k, m.
    pub k: f64,
}

/// State of the closed-form shot: position, velocity, slip speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeState {
    /// Time, s.
    pub t: f64,
    /// Position (x, y), m.
    pub p: [f64; 2],
    /// Velocity, m/s.
    pub v: [f64; 2],
    /// Slip speed, m/s.
    pub slip: f64,
    /// Slip direction (unit).
    pub dir: [f64; 2],
}

impl IsotropicShot {
    /// `1 + r²/k²`: how much faster the slip falls than the velocity.
    pub fn slip_factor(&self) -> f64 {
        1.0 + self.r * self.r / (self.k * self.k)
    }

    /// Roll time on uniform μ from slip speed `u0`: `|u0| / (μ g (1 + r²/k²))`.
    pub fn t_roll_uniform(&self, u0: f64, mu: f64) -> f64 {
        u0 / (mu * G * self.slip_factor())
    }

    /// Advance `s` by `dt` on friction `mu` (sliding while slip remains, then rolling straight).
    pub fn advance(&self, s: FreeState, mu: f64, dt: f64) -> FreeState {
        let rate = mu * G * self.slip_factor();
        let ts = if s.slip > 0.0 { (s.slip / rate).min(dt) } else { 0.0 };
        let a = [-mu * G * s.dir[0], -mu * G * s.dir[1]];
        let p = [s.p[0] + s.v[0] * ts + 0.5 * a[0] * ts * ts, s.p[1] + s.v[1] * ts + 0.5 * a[1] * ts * ts];
        let v = [s.v[0] + a[0] * ts, s.v[1] + a[1] * ts];
        let tr = dt - ts;
        FreeState { t: s.t + dt, p: [p[0] + v[0] * tr, p[1] + v[1] * tr], v, slip: (s.slip - rate * ts).max(0.0), dir: s.dir }
    }

    /// Time to travel from `s` until `y` reaches `y_target` on uniform `mu` (solving the parabola,
    /// then the straight line). `None` if it never gets there.
    pub fn time_to_y(&self, s: FreeState, mu: f64, y_target: f64) -> Option<f64> {
        let rate = mu * G * self.slip_factor();
        let ts = if s.slip > 0.0 { s.slip / rate } else { 0.0 };
        let ay = -mu * G * s.dir[1];
        let dy = y_target - s.p[1];
        // Sliding part: p_y(τ) = p_y + v_y τ + ½ a_y τ².
        let reach = s.v[1] * ts + 0.5 * ay * ts * ts;
        if dy <= reach {
            let tau = if ay.abs() < 1e-300 {
                dy / s.v[1]
            } else {
                let disc = s.v[1] * s.v[1] + 2.0 * ay * dy;
                if disc < 0.0 {
                    return None;
                }
                // Smallest positive root, in the cancellation-free form.
                2.0 * dy / (s.v[1] + disc.sqrt())
            };
            return Some(tau);
        }
        let vy = s.v[1] + ay * ts;
        if vy <= 0.0 {
            return None;
        }
        Some(ts + (dy - reach) / vy)
    }
}
