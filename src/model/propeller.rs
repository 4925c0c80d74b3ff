//! Propeller thrust: MMG standard (Yasukawa & Yoshimura 2015 eq. 12-16; physics.md section 4).
//!
//! ```text
//! X_P = (1 − t_P) ρ n² D⁴ K_T(J_P),   J_P = u (1 − w_P) / (n D)
//! ```
//!
//! K_T is the quadratic k0 + k1 J + k2 J², evaluated as ρ D⁴ (k0 n² + k1 n u_P/D + k2 u_P²/D²)
//! so that n = 0 never divides by zero. Wake in manoeuvring uses β_P = β − x'_P r'.

use super::four_quadrant::FourQuadrant;
use crate::ship::WakeModel;

/// Wake model with its constants resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wake {
    /// (1 − w_P) = (1 − w_P0)[1 + (1 − exp(−C_1|β_P|))(C_2 − 1)], C_2 by sign of β_P
    /// (Yasukawa & Yoshimura 2015 eq. 16).
    Mmg2015 { c1: f64, c2_plus: f64, c2_minus: f64 },
    /// w_P = w_P0 exp(−4 β_P²) (Inoue et al. 1981, Inoue et al. 1981 eq. 5).
    Inoue1981,
    /// (1 − w_P) = min(1, (1 − w_P0) + τ v′_P²), v′_P = v′ + x′_P r′ = −(sin β − x′_P r′), the
    /// lateral velocity at the propeller over U (Son & Nomoto 1981: u_P = u[(1 − w_P0) +
    /// τ(v′ + x′_P r′)²], their c_Pv = c_Pr = 0). A small-drift fit: held at w_P = 0 where it
    /// would make the wake negative (a tight turn's stern, the end of a stop where r′ = rL/U
    /// grows without bound as U falls).
    SonNomoto1981 { tau: f64 },
}

impl Wake {
    pub fn kind(&self) -> WakeModel {
        match self {
            Wake::Mmg2015 { .. } => WakeModel::Mmg2015,
            Wake::Inoue1981 => WakeModel::Inoue1981,
            Wake::SonNomoto1981 { .. } => WakeModel::SonNomoto1981,
        }
    }
}

/// One propeller, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Propeller {
    /// Diameter D_P, m.
    pub diameter: f64,
    /// Pitch P, m (P/D × D), when known.
    pub pitch: Option<f64>,
    /// Position x_P, y_P from midship, m.
    pub x: f64,
    pub y: f64,
    /// +1 right-handed, −1 left-handed.
    pub hand: f64,
    pub kt: [f64; 3],
    /// Open-water torque coefficient K_Q = q0 + q1 J + q2 J² (needed by diesel/turbine engines).
    pub kq: Option<[f64; 3]>,
    pub w_p0: f64,
    pub t_p: f64,
    pub wake: Wake,
    /// Thrust and torque outside the first quadrant (astern, windmilling, crash stop).
    pub four_quadrant: FourQuadrant,
    /// Transverse force of the propeller turning astern as a fraction of its thrust
    /// ([`ASTERN_SIDE_FORCE`]).
    pub astern_side_force: f64,
}

/// The transverse ("paddle-wheel") force of a propeller turning astern, as a fraction of its
/// thrust: 4 % (Van Berlekom & Goddard 1972, App. A, the Esso Osaka tanker's
/// Y_P = 0.04 T at the stern). A right-handed propeller turning astern walks the stern to port
/// and swings the bow to starboard; twin screws turning in opposite senses cancel. Ahead, the
/// measured MMG coefficients already hold the propeller's small side force, so none is added.
pub const ASTERN_SIDE_FORCE: f64 = 0.04;

/// What the rudder behind a propeller needs to know of it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropellerFlow {
    /// Effective wake 1 − w_P at this instant.
    pub one_minus_wp: f64,
    /// Axial inflow u_P = u (1 − w_P), m/s.
    pub u_p: f64,
    /// n²D²K_T, the combination the rudder inflow needs without dividing by J.
    pub kt_n2d2: f64,
    /// Surge force X_P, N.
    pub thrust: f64,
    /// Propeller torque Q_P = ρ n² D⁵ K_Q(J_P), N·m (0 without a K_Q curve).
    pub torque: f64,
    /// Transverse force Y_P, N (+ starboard): only when the propeller turns astern.
    pub side: f64,
}

impl PropellerFlow {
    /// K_T at the J of this instant (n²D²K_T / (nD)²); 0 when nD is 0. The right-hand side
    /// never needs it (the rudder uses n²D²K_T), so it is computed only on request.
    #[inline]
    pub fn kt(&self, n: f64, diameter: f64) -> f64 {
        let nd = n * diameter;
        if nd.abs() > 1e-12 { self.kt_n2d2 / (nd * nd) } else { 0.0 }
    }

    /// Far-slipstream speed of momentum theory, √(u_P² + 8K_T n²D²/π) = √(u_P² + 8T/(ρπD²)),
    /// with no thrust counted when K_T < 0 (the rudder inflows of Yasukawa & Yoshimura 2015
    /// eq. 40 and Hooft & Nienhuis (1994) eq. 9.12, written without J).
    #[inline]
    pub fn jet_speed(&self) -> f64 {
        self.jet_speed_sq().sqrt()
    }

    /// The square of [`PropellerFlow::jet_speed`], u_P² + 8K_T n²D²/π (8/π one constant).
    #[inline]
    pub fn jet_speed_sq(&self) -> f64 {
        self.u_p * self.u_p + self.kt_n2d2.max(0.0) * (8.0 / std::f64::consts::PI)
    }
}

impl Propeller {
    /// 1 − w_P at the propeller drift angle β_P = β − x′_P r′ (radians) and the lateral velocity
    /// at the propeller over U, v′_P = −(sin β − x′_P r′) (which only `sonnomoto1981` uses).
    #[inline]
    pub fn one_minus_wake(&self, beta_p: f64, v_p: f64) -> f64 {
        match self.wake {
            Wake::Mmg2015 { c1, c2_plus, c2_minus } => {
                let c2 = if beta_p > 0.0 { c2_plus } else { c2_minus };
                // (1 − w_P0) C_2 − (1 − w_P0)(C_2 − 1) e^{−C_1|β_P|}: two operations after the exp
                let omw0 = 1.0 - self.w_p0;
                omw0 * c2 - omw0 * (c2 - 1.0) * (-c1 * beta_p.abs()).exp()
            }
            Wake::Inoue1981 => 1.0 - self.w_p0 * (-4.0 * beta_p * beta_p).exp(),
            Wake::SonNomoto1981 { tau } => (1.0 - self.w_p0 + tau * v_p * v_p).min(1.0),
        }
    }

    /// Propeller flow and thrust. `beta` = atan2(−v_m, u), `r_dash` = rL/U, `l` = L_pp.
    #[inline]
    pub fn flow(&self, rho: f64, l: f64, u: f64, beta: f64, r_dash: f64, n: f64) -> PropellerFlow {
        self.flow_with(rho, l, u, (beta, beta.sin()), r_dash, n, true)
    }

    /// [`Propeller::flow`], computing the torque only when `torque` (a constant-rps ship's
    /// right-hand side does not need it).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn flow_with(
        &self,
        rho: f64,
        l: f64,
        u: f64,
        (beta, sin_beta): (f64, f64),
        r_dash: f64,
        n: f64,
        torque: bool,
    ) -> PropellerFlow {
        let xr = (self.x / l) * r_dash; // x′_P r′
        let omw = self.one_minus_wake(beta - xr, xr - sin_beta);
        let u_p = u * omw;
        let d = self.diameter;
        let nd = n * d;
        // n²D²K_T = k0 n²D² + k1 n D u_P + k2 u_P²  (no division by J)
        let mut kt_n2d2 = self.kt[0] * nd * nd + self.kt[1] * nd * u_p + self.kt[2] * u_p * u_p;
        // Q_P/(ρD³) = q0 n²D² + q1 n D u_P + q2 u_P²  (Inoue et al. 1981 eq. 3, no division by J)
        let mut kq_n2d2 = self.kq.filter(|_| torque).map(|q| q[0] * nd * nd + q[1] * nd * u_p + q[2] * u_p * u_p);
        // outside the quadratic's first-quadrant range, the four-quadrant series (blended)
        let fq = &self.four_quadrant;
        let first_quadrant = n > 0.0 && u_p >= 0.0 && u_p <= fq.j_switch * nd;
        if !first_quadrant {
            // β* = atan2(u_P, 0.7πnD): its sine and cosine are u_P/V_r and 0.7πnD/V_r; the angle
            // itself is needed only for the blend, inside [0, π/2] (ahead, J past the switch):
            // astern the weight is 1 and no atan2 or sin_cos waits in the chain
            let tip = 0.7 * std::f64::consts::PI * nd;
            let w = if u_p >= 0.0 && tip >= 0.0 { fq.weight(u_p.atan2(tip)) } else { 1.0 };
            if w > 0.0 {
                let vr2 = u_p * u_p + tip * tip;
                let vr = vr2.sqrt();
                let sin_cos = if vr > 0.0 { (u_p / vr, tip / vr) } else { (0.0, 1.0) };
                kt_n2d2 = (1.0 - w) * kt_n2d2 + w * fq.thrust_per_rho_d2(sin_cos, vr2);
                if torque {
                    let q_series = fq.torque_per_rho_d3(sin_cos, vr2);
                    kq_n2d2 = Some(kq_n2d2.map_or(q_series, |q| (1.0 - w) * q + w * q_series));
                }
            }
        }
        let thrust = (1.0 - self.t_p) * rho * d * d * kt_n2d2;
        let torque = kq_n2d2.map_or(0.0, |q| rho * d * d * d * q);
        // astern: Y_P = −hand · c · |T| (right-handed: stern to port); n = −0 is the start of
        // a shaft ramp astern (the runner's segment from the crossing)
        let side = if n.is_sign_negative() { -self.hand * self.astern_side_force * thrust.abs() } else { 0.0 };
        PropellerFlow { one_minus_wp: omw, u_p, kt_n2d2, thrust, torque, side }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::four_quadrant::MARPOWSIM;

    fn l7(wake: Wake) -> Propeller {
        Propeller {
            diameter: 0.216,
            pitch: None,
            x: -0.48 * 7.0,
            y: 0.0,
            hand: 1.0,
            kt: [0.2931, -0.2753, -0.1385],
            kq: Some([0.0364, -0.0285, -0.0120]),
            w_p0: 0.40,
            t_p: 0.220,
            wake,
            four_quadrant: FourQuadrant::new(MARPOWSIM, [0.2931, -0.2753, -0.1385], Some([0.0364, -0.0285, -0.0120])),
            astern_side_force: ASTERN_SIDE_FORCE,
        }
    }

    /// Hand calculation: straight run, u = 1.1725 m/s, n = 11.786 rps.
    /// u_P = 0.7035, J = 0.7035/(11.786·0.216) = 0.27634, K_T = 0.2931 − 0.2753J − 0.1385J²
    /// = 0.20645, X_P = 0.78 · 1025 · 11.786² · 0.216⁴ · K_T.
    #[test]
    fn thrust_straight_run_by_hand() {
        let p = l7(Wake::Inoue1981);
        let f = p.flow(1025.0, 7.0, 1.1725, 0.0, 0.0, 11.786);
        let j: f64 = 0.7035 / (11.786 * 0.216);
        let kt = 0.2931 - 0.2753 * j - 0.1385 * j * j;
        let xp = 0.78 * 1025.0 * 11.786f64.powi(2) * 0.216f64.powi(4) * kt;
        assert!((f.u_p - 0.7035).abs() < 1e-12);
        assert!((f.kt(11.786, 0.216) - kt).abs() < 1e-12);
        assert!((f.thrust - xp).abs() < 1e-9, "{} vs {}", f.thrust, xp);
        // R = R'_0 ½ρLdU² = 49.91 N and X_P = R at the equilibrium rps 11.786 (verification.md)
        assert!((f.thrust - 0.022 * 0.5 * 1025.0 * 7.0 * 0.46 * 1.1725f64.powi(2)).abs() < 0.01);
        // Q_P = ρ n² D⁵ K_Q(J)
        let kq = 0.0364 - 0.0285 * j - 0.0120 * j * j;
        assert!((f.torque - 1025.0 * 11.786f64.powi(2) * 0.216f64.powi(5) * kq).abs() < 1e-9);
    }

    /// Wake models at β_P = 0.2 rad: inoue1981 1 − 0.4 e^{−0.16}; mmg2015 with C_2 = 1.6.
    #[test]
    fn wake_models_by_hand() {
        let p = l7(Wake::Inoue1981);
        assert!((p.one_minus_wake(0.2, -0.2) - (1.0 - 0.4 * (-0.16f64).exp())).abs() < 1e-15);
        let p = l7(Wake::Mmg2015 { c1: 2.0, c2_plus: 1.6, c2_minus: 1.1 });
        let e = 1.0 - (-0.4f64).exp();
        assert!((p.one_minus_wake(0.2, -0.2) - 0.6 * (1.0 + e * 0.6)).abs() < 1e-15);
        assert!((p.one_minus_wake(-0.2, 0.2) - 0.6 * (1.0 + e * 0.1)).abs() < 1e-15);
        assert!((p.one_minus_wake(0.0, 0.0) - 0.6).abs() < 1e-15);
        // sonnomoto1981, the S-175's τ = 1.09: 0.6 + 1.09 × 0.04 = 0.6436 at v′_P = ∓0.2, either
        // side; held at 1 (w_P = 0) from v′_P = √(0.4/1.09) = 0.606 on
        let p = l7(Wake::SonNomoto1981 { tau: 1.09 });
        assert!((p.one_minus_wake(0.2, -0.2) - 0.6436).abs() < 1e-15);
        assert!((p.one_minus_wake(-0.2, 0.2) - 0.6436).abs() < 1e-15);
        assert!((p.one_minus_wake(0.0, 0.0) - 0.6).abs() < 1e-15);
        assert!((p.one_minus_wake(0.6, -0.6) - (0.6 + 1.09 * 0.36)).abs() < 1e-15);
        assert_eq!(p.one_minus_wake(0.7, -0.7), 1.0);
        assert_eq!(p.one_minus_wake(3.0, -11.0), 1.0);
    }

    /// Crash stop states: astern rps with ahead speed (2nd quadrant), and n = 0 with way on,
    /// are finite and pull astern; the four quadrants join continuously.
    #[test]
    fn four_quadrant_states_are_finite_and_continuous() {
        let p = l7(Wake::Inoue1981);
        let f = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, -8.0);
        assert!(f.thrust < 0.0 && f.thrust.is_finite());
        let f0 = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, 0.0);
        assert!(f0.thrust < 0.0 && f0.torque.is_finite());
        // continuity across n = 0 and across the blend
        let a = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, 1e-9).thrust;
        let b = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, -1e-9).thrust;
        assert!((a - b).abs() < 1e-6 * a.abs().max(1.0));
        let mut prev = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, 12.0).thrust;
        // steps of 0.01 rps: the smooth part changes thrust by ≈ 0.1 N per step
        for k in 1..=2400 {
            let n = 12.0 - 0.01 * k as f64;
            let t = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, n).thrust;
            assert!((t - prev).abs() < 0.5, "jump at n = {n}: {prev} → {t}");
            prev = t;
        }
    }

    #[test]
    fn zero_rps_and_zero_speed_are_finite() {
        let p = l7(Wake::Inoue1981);
        let f = p.flow(1025.0, 7.0, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(f.thrust, 0.0);
        assert!(f.kt(0.0, 0.216).is_finite());
        let f = p.flow(1025.0, 7.0, 1.0, 0.0, 0.0, 0.0);
        assert!(f.thrust < 0.0 && f.thrust.is_finite());
    }
}
