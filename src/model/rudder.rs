//! Rudder forces: MMG standard (Yasukawa & Yoshimura 2015 eq. 17-22 and 38-46; physics.md
//! section 5) with the Inoue et al. 1981 inflow option (Inoue et al. 1981 eq. 14-19).
//!
//! ```text
//! F_N = ½ρ A_R U_R² f_α sin α_R,   α_R = δ − atan2(v_R, u_R)
//! X_R = −(1 − t_R) F_N sin δ,  Y_R = −(1 + a_H) F_N cos δ,  N_R = −(x_R + a_H x_H) F_N cos δ
//! ```
//!
//! x_R and x_H are dimensional (metres), never the prime −0.5.
//!
//! The `hooft` option is the MARIN rudder of Hooft & Nienhuis (Hooft & Nienhuis 1994 eq. 7.12-7.18 and
//! 9.7-9.14): lift and induced drag on the inflow direction θ, lift carried to the hull by 1 + a_H.

use super::nozzle::NozzleTable;
use super::propeller::{Propeller, PropellerFlow};

/// Fujii's normal-force slope f_α = 6.13 Λ/(Λ + 2.25), Λ = H_R²/A_R (Inoue et al. 1981 eq. 14).
pub fn fujii_f_alpha(area: f64, span: f64) -> f64 {
    let lambda = span * span / area;
    6.13 * lambda / (lambda + 2.25)
}

/// How the effective inflow speed at the rudder is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inflow {
    /// u_R = ε √(η (u_P + κ(√(u_P² + 8K_T n²D²/π) − u_P))² + (1 − η) u_P²)
    /// (Yasukawa & Yoshimura 2015 eq. 40, multiplied out so that J never divides).
    Mmg2015 { epsilon: f64, kappa: f64 },
    /// U_R² = U²(1 − w_R)²[1 + C g(s)], g(s) = ηK[2 − (2 − K)s]s/(1 − s)²,
    /// s = 1 − u(1 − w_P)/(nP), K = 0.6(1 − w_P)/(1 − w_R), w_R = w_R0 w_P/w_P0
    /// (Inoue et al. 1981, Inoue et al. 1981 eq. 15-18); α_R = δ − γ_R β_R (eq. 19, with l'_R of the file).
    Inoue1981,
    /// Hooft & Nienhuis (Hooft & Nienhuis 1994 eq. 9.7-9.14): inflow u_R = ε u_P + C_DU Δu_P (eq. 9.11-9.12,
    /// Δu_P = √(u_P² + 8T/(ρπD²)) − u_P, the whole slipstream: no η), inflow angle
    /// θ = C_db β + C_dr r' (eq. 9.10; C_db = γ_R, C_dr = −γ_R l'_R), δ_e = δ − θ (eq. 9.9),
    /// lift L = ½ρA_R Cl_δ u_R² sin δ_e ⟂ the inflow and drag D = ½ρA_R C_Di u_R² sin² δ_e along
    /// it (eq. 9.7-9.8, 9.13); C_DU is `kappa`, Cl_δ is `f_alpha`, C_Di is `c_di`.
    Hooft { epsilon: f64, c_du: f64, c_di: f64 },
    /// u_R = ε u_P √(1 + 8κK_T/(πJ²)), i.e. u_R² = ε²(u_P² + 8κ n²D²K_T/π): the whole rudder in
    /// the slipstream, κ inside the root (Son & Nomoto 1981, the S-175 set); v_R, α_R and the
    /// forces as [`Inflow::Mmg2015`].
    SonNomoto1981 { epsilon: f64, kappa: f64 },
}

/// Lift slope from the aspect ratio (Hooft & Nienhuis 1994 eq. 7.12, after Whicker & Fehlner 1958):
/// Cl_δ = 2πΛ/(2 + √(Λ² + 4)), Λ = span²/area (2.678 at Λ = 2.083, Hooft & Nienhuis 1994 §9).
pub fn whicker_fehlner_cl(area: f64, span: f64) -> f64 {
    let lambda = span * span / area;
    2.0 * std::f64::consts::PI * lambda / (2.0 + (lambda * lambda + 4.0).sqrt())
}

/// Normal-force slope of a steerable nozzle as a ring wing, on its projected area D_N·l_N:
/// a ring lifts twice an elliptic flat wing that spans its diameter with the ring's length as
/// root chord (Ribner 1947), whose area is S_e = π D_N l_N / 4 and aspect ratio A_e = 4Λ/π
/// (Λ = D_N/l_N = span²/area); that wing's slope by Helmbold's formula a_e = 2πA_e/(2 + √(A_e² + 4))
/// (Helmbold 1942), so f_α = 2 a_e S_e/(D_N l_N) = (π/2) a_e. Within 3 % of the annular airfoils
/// measured by Fletcher (1957, NACA TN 4117: 0.069 and 0.102 per degree at Λ = 1.5 and 3); Fujii's
/// planar f_α is 40 % lower at Λ = 2.
pub fn ring_wing_f_alpha(area: f64, span: f64) -> f64 {
    let a_e = 4.0 * (span * span / area) / std::f64::consts::PI;
    std::f64::consts::FRAC_PI_2 * 2.0 * std::f64::consts::PI * a_e / (2.0 + (a_e * a_e + 4.0).sqrt())
}

/// Induced-drag factor C_Di = Cl_δ²/(πΛ) (Hooft & Nienhuis 1994 eq. 7.18 with e = 1; 1.096 in Hooft & Nienhuis 1994 §9).
pub fn induced_drag_factor(cl_delta: f64, area: f64, span: f64) -> f64 {
    cl_delta * cl_delta / (std::f64::consts::PI * span * span / area)
}

/// One rudder, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Rudder {
    pub area: f64,
    pub span: f64,
    /// Position x_R, y_R from midship, m.
    pub x: f64,
    pub y: f64,
    /// Depth of the rudder force below G, m (+ down), for the roll moment K_R = −z_R Y_R.
    pub z: f64,
    /// Propeller it sits behind.
    pub behind: Option<usize>,
    /// Effective rudder wake fraction in straight motion w_R0: the Inoue 1981 inflow, and the
    /// free-stream inflow u_R = u(1 − w_R0) of a rudder behind no propeller (physics.md §5).
    pub w_r0: f64,
    pub inflow: Inflow,
    pub t_r: f64,
    pub a_h: f64,
    /// x_H, m.
    pub x_h: f64,
    pub gamma_minus: f64,
    pub gamma_plus: f64,
    pub l_r_dash: f64,
    /// Son & Nomoto's (1981) cubic terms (c_Rrrr, c_Rrrv) of the lateral inflow (mmg2015
    /// inflow): v_R/U = γ_R β_R − c_Rrrr r′³ − c_Rrrv r′² v′; (0, 0) for the MMG standard.
    pub inflow_cubic: (f64, f64),
    pub f_alpha: f64,
    /// Maximum angle and rate, radians and rad/s.
    pub max_angle: f64,
    pub rate: f64,
    /// Nozzle rudder (Hirano et al. c. 1981 §3.1.4): duct thrust as a fraction τ_N of its propeller's thrust,
    /// turned with the nozzle; 0 for a plain rudder.
    pub nozzle_thrust_fraction: f64,
    /// Measured nozzle coefficients (Hirano et al. c. 1981 eq. 11): when present they replace the
    /// lifting-surface model for this nozzle rudder.
    pub nozzle_table: Option<NozzleTable>,
}

/// Forces of one rudder: X_R, Y_R (N), N_R (N·m) about midship, and the normal force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RudderForces {
    pub x: f64,
    pub y: f64,
    pub n: f64,
    pub f_n: f64,
    /// sin α_R of the effective angle of attack (the angle itself is not needed by the force, so
    /// it is not computed: no atan2 in the hot path).
    pub sin_alpha: f64,
    /// Effective inflow speed U_R, m/s.
    pub u_r: f64,
}

/// The rudder angle δ (rad, + starboard) with its sine and cosine: computed once per
/// right-hand side for every rudder, or once per segment when the helm is not moving (the
/// runner passes it in [`crate::model::Controls::helm`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Helm {
    pub delta: f64,
    pub sin: f64,
    pub cos: f64,
}

impl Helm {
    /// Not inlined: a call the optimiser keeps behind its branch (an inlined sin/cos is one it
    /// may hoist ahead of the test that makes it unnecessary, as it did out of the rudder loop).
    #[inline(never)]
    pub fn new(delta: f64) -> Helm {
        let (sin, cos) = delta.sin_cos();
        Helm { delta, sin, cos }
    }

    /// The helm at angle `delta`: `held` when it is at that angle (a segment's constant helm,
    /// its sine and cosine known), else a new one in `slot`. By reference: a copy of it was
    /// read back as one 16-byte load across two stores, which the processor cannot forward.
    #[inline]
    pub fn at<'a>(held: Option<&'a Helm>, delta: f64, slot: &'a mut Option<Helm>) -> &'a Helm {
        match held {
            Some(h) if h.delta == delta => h,
            _ => slot.insert(Helm::new(delta)),
        }
    }

    /// The helm for a segment's [`crate::model::Controls::helm`]: known only while it does not
    /// move (`delta_rate` 0).
    #[inline]
    pub fn holding(delta_rate: f64, delta: f64) -> Option<Helm> {
        (delta_rate == 0.0).then(|| Helm::new(delta))
    }
}

/// Everything of the ship's motion a rudder needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub rho: f64,
    pub l: f64,
    pub u: f64,
    /// U = √(u² + v_m²)
    pub speed: f64,
    /// β = atan2(−v_m, u)
    pub beta: f64,
    /// sin β = −v_m/U (0 at rest): the identity, so no sine is taken of β
    pub sin_beta: f64,
    /// r' = rL/U
    pub r_dash: f64,
    /// Propeller rps.
    pub n: f64,
}

impl Rudder {
    /// γ_R by the sign of β_R (Yasukawa & Yoshimura 2015 Table 5).
    #[inline]
    fn gamma(&self, beta_r: f64) -> f64 {
        if beta_r < 0.0 { self.gamma_minus } else { self.gamma_plus }
    }

    /// Forces at rudder angle δ (rad, + starboard). `prop` is the propeller this rudder is
    /// behind with its flow at this instant (None in free stream).
    #[inline]
    pub fn forces(&self, m: &Motion, delta: f64, prop: Option<(&Propeller, &PropellerFlow)>) -> RudderForces {
        self.forces_at(m, &Helm::new(delta), prop)
    }

    /// [`Rudder::forces`] with the helm's sine and cosine already known.
    #[inline]
    pub fn forces_at(&self, m: &Motion, helm: &Helm, prop: Option<(&Propeller, &PropellerFlow)>) -> RudderForces {
        let delta = helm.delta;
        if let (Some(tab), Some((p, _))) = (&self.nozzle_table, prop)
            && let Some(pitch) = p.pitch
        {
            // Hirano et al. c. 1981 eq. 12: the geometrical inflow angle at the nozzle
            let beta_r = m.beta - (self.x / m.l) * m.r_dash;
            // the axial inflow at the nozzle's own position, u − r y_R (as for the propeller)
            let u_local = m.u - m.r_dash * m.speed / m.l * self.y;
            let (x, y, n) = tab.forces(m.rho, (self.x, self.y), (u_local, m.n, p.diameter, pitch), beta_r, helm);
            return RudderForces { x, y, n, f_n: y, sin_alpha: (delta - beta_r).sin(), u_r: m.speed };
        }
        let mut f = match self.inflow {
            Inflow::Hooft { epsilon, c_du, c_di } => self.hooft(m, delta, prop.map(|(_, pf)| pf), epsilon, c_du, c_di),
            _ => self.mmg(m, helm, prop),
        };
        // A steerable nozzle also turns the duct's own thrust X_N = τ_N T_P with it (Hirano et al. c. 1981
        // eq. 9: X_R = X_N cos δ + …, Y_R = −X_N sin δ + …, N_R = Y_R x_R − X_R y_R).
        if self.nozzle_thrust_fraction > 0.0
            && let Some((_, pf)) = prop
        {
            let (sd, cd) = (helm.sin, helm.cos);
            let x_n = self.nozzle_thrust_fraction * pf.thrust;
            let (xn, yn) = (x_n * cd, -x_n * sd);
            f.x += xn;
            f.y += yn;
            f.n += self.x * yn - self.y * xn;
        }
        f
    }

    /// The MMG rudder (Yasukawa & Yoshimura 2015 eq. 17-22, 38-46) with the mmg2015 or the
    /// inoue1981 inflow.
    #[inline]
    fn mmg(&self, m: &Motion, helm: &Helm, prop: Option<(&Propeller, &PropellerFlow)>) -> RudderForces {
        let beta_r = m.beta - self.l_r_dash * m.r_dash;
        let gamma = self.gamma(beta_r);
        let (delta, sd, cd) = (helm.delta, helm.sin, helm.cos);
        // U_R² and U_R² sin α_R
        let (u_r2, u_r2_sin_alpha) = match self.inflow {
            Inflow::Mmg2015 { epsilon, kappa } | Inflow::SonNomoto1981 { epsilon, kappa } => {
                // u_R and u_R² (u_R² first: U_R² = u_R² + v_R² then needs no u_R, and the two
                // square roots run side by side instead of one after the other)
                let (u_r, u_r_sq) = match prop {
                    Some((p, pf)) => {
                        let u_p = pf.u_p;
                        let sq = if let Inflow::SonNomoto1981 { .. } = self.inflow {
                            epsilon * epsilon * (u_p * u_p + kappa * pf.kt_n2d2.max(0.0) * (8.0 / std::f64::consts::PI))
                        } else {
                            // ε²[η a² + (1 − η) u_P²], a = u_P + κ(J − u_P), J the jet speed,
                            // expanded in J: its square J² has no root, so the root is the
                            // last step but one (A + B J). Astern (u_P < 0) B J cancels A, and
                            // where a is 0 (η = 1, κ = 1/2, no thrust) the rounding may leave
                            // A + B J a few ulps below 0, where u_R² is 0
                            let eta = (p.diameter / self.span).min(1.0);
                            let (jet2, up2) = (pf.jet_speed_sq(), u_p * u_p);
                            let e2 = epsilon * epsilon;
                            let k1 = 1.0 - kappa;
                            let a0 = e2 * (eta * (k1 * k1 * up2 + kappa * kappa * jet2) + (1.0 - eta) * up2);
                            let b0 = e2 * (2.0 * eta * kappa * k1) * u_p;
                            let sq = a0 + b0 * jet2.sqrt();
                            if sq < 0.0 { 0.0 } else { sq }
                        };
                        (sq.sqrt() * u_p.signum(), sq)
                    }
                    // free stream: the axial inflow at the rudder's own position, u − r y_R
                    None => {
                        let u_r = (m.u - m.r_dash * m.speed / m.l * self.y) * (1.0 - self.w_r0);
                        (u_r, u_r * u_r)
                    }
                };
                let mut v_r = m.speed * gamma * beta_r;
                let (c_rrr, c_rrv) = self.inflow_cubic;
                if c_rrr != 0.0 || c_rrv != 0.0 {
                    // Son & Nomoto 1981: v_R gains c_Rrrr r′³ + c_Rrrv r′² v′ in their signs (their v_R
                    // is this crate's −v_R), v′ = v_m/U = −sin β
                    let (r, v_dash) = (m.r_dash, -m.sin_beta);
                    v_r -= m.speed * r * r * (c_rrr * r + c_rrv * v_dash);
                }
                // α_R = δ − atan2(v_R, u_R): U_R² sin α_R = U_R (u_R sin δ − v_R cos δ)
                let u_r2 = u_r_sq + v_r * v_r;
                (u_r2, u_r2.sqrt() * (u_r * sd - v_r * cd))
            }
            Inflow::Hooft { .. } => unreachable!("handled above"),
            Inflow::Inoue1981 => {
                let w_r0 = self.w_r0;
                let (omw_r, gs) = match prop {
                    Some((p, pf)) if p.pitch.is_some() => {
                        let (d, pitch, w_p0, hand) = (p.diameter, p.pitch.unwrap_or(0.0), p.w_p0, p.hand);
                        let w_p = 1.0 - pf.one_minus_wp;
                        let w_r = if w_p0 > 0.0 { w_r0 * w_p / w_p0 } else { w_r0 };
                        let omw_r = 1.0 - w_r;
                        let np = m.n * pitch;
                        // slip ratio; bounded below 1 (bollard pull) where g(s) is singular
                        let s = if np.abs() > 1e-12 { (1.0 - m.u * pf.one_minus_wp / np).min(0.95) } else { 0.0 };
                        let eta = (d / self.span).min(1.0);
                        let k = 0.6 * pf.one_minus_wp / omw_r;
                        let g = eta * k * (2.0 - (2.0 - k) * s) * s / ((1.0 - s) * (1.0 - s));
                        // C = 1.065 for port helm, 0.935 for starboard helm, right-handed screw
                        let c = if delta * hand > 0.0 { 0.935 } else { 1.065 };
                        (omw_r, (c * g).max(-1.0))
                    }
                    _ => (1.0 - w_r0, 0.0),
                };
                let u_r2 = m.speed * m.speed * omw_r * omw_r * (1.0 + gs);
                (u_r2, u_r2 * (delta - gamma * beta_r).sin())
            }
        };
        // F_N = q U_R² sin α_R, q = ½ρA_R f_α; each force is U_R² sin α_R times its own factor
        // (known before the flow is), one multiplication after the flow
        let q = 0.5 * m.rho * self.area * self.f_alpha;
        let f_n = q * u_r2_sin_alpha;
        let (cx, cy) = (-(1.0 - self.t_r) * q * sd, -(1.0 + self.a_h) * q * cd);
        let cn = -(self.x + self.a_h * self.x_h) * q * cd - self.y * cx;
        let (x, y, n) = (cx * u_r2_sin_alpha, cy * u_r2_sin_alpha, cn * u_r2_sin_alpha);
        let u_r = u_r2.sqrt();
        RudderForces { x, y, n, f_n, sin_alpha: if u_r2 > 0.0 { u_r2_sin_alpha / u_r2 } else { 0.0 }, u_r }
    }

    /// Hooft & Nienhuis 1994 eq. 9.7-9.14 in this crate's signs (δ > 0 turns to starboard, β = atan2(−v, u)):
    /// the flow at the rudder comes at θ = C_db β + C_dr r' to the ship's axis (toward
    /// starboard when the stern moves to port), δ_e = δ − θ, and with L, D as in [`Inflow::Hooft`]
    ///
    /// ```text
    /// X_R = −L sin θ − D cos θ
    /// Y_R = −(1 + a_H) L cos θ + D sin θ
    /// N_R = −(x_R + a_H x_H) L cos θ + x_R D sin θ − y_R X_R
    /// ```
    ///
    /// The rudder's resistance at δ_e = 0 is in the hull's (Hooft & Nienhuis 1994 §9). r' is rL/U (the paper's
    /// nomenclature; its §9 writes rL/u, the same at small drift and finite through u = 0).
    /// The model is one of ahead motion: with sternway (u < 0, β near ±π) its inflow angle has
    /// no meaning; the forces stay finite there (u_R² and θ are bounded), the manoeuvres that
    /// reach sternway (`stop`) end when the ship stops.
    fn hooft(
        &self,
        m: &Motion,
        delta: f64,
        prop: Option<&PropellerFlow>,
        epsilon: f64,
        c_du: f64,
        c_di: f64,
    ) -> RudderForces {
        let u_r = match prop {
            Some(pf) => epsilon * pf.u_p + c_du * (pf.jet_speed() - pf.u_p.abs()),
            None => m.u * (1.0 - self.w_r0),
        };
        let beta_r = m.beta - self.l_r_dash * m.r_dash;
        let theta = self.gamma(beta_r) * beta_r;
        let alpha = delta - theta;
        let q = 0.5 * m.rho * self.area * u_r * u_r;
        let (sa, _) = alpha.sin_cos();
        let lift = q * self.f_alpha * sa;
        let drag = q * c_di * sa * sa;
        let (st, ct) = theta.sin_cos();
        let x = -lift * st - drag * ct;
        let y = -(1.0 + self.a_h) * lift * ct + drag * st;
        let n = -(self.x + self.a_h * self.x_h) * lift * ct + self.x * drag * st - self.y * x;
        RudderForces { x, y, n, f_n: lift, sin_alpha: sa, u_r: u_r.abs() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prop(pitch: Option<f64>) -> Propeller {
        Propeller {
            diameter: 0.216,
            pitch,
            x: -3.36,
            y: 0.0,
            hand: 1.0,
            kt: [0.2931, -0.2753, -0.1385],
            kq: None,
            w_p0: 0.4,
            t_p: 0.22,
            wake: crate::model::propeller::Wake::Inoue1981,
            four_quadrant: crate::model::four_quadrant::FourQuadrant::new(
                crate::model::four_quadrant::MARPOWSIM,
                [0.2931, -0.2753, -0.1385],
                None,
            ),
            astern_side_force: crate::model::propeller::ASTERN_SIDE_FORCE,
        }
    }

    fn l7() -> Rudder {
        Rudder {
            area: 0.0539,
            span: 0.345,
            x: -3.5,
            y: 0.0,
            z: 0.0,
            behind: Some(0),
            w_r0: 0.0,
            inflow: Inflow::Mmg2015 { epsilon: 1.09, kappa: 0.5 },
            t_r: 0.387,
            a_h: 0.312,
            x_h: -0.464 * 7.0,
            gamma_minus: 0.395,
            gamma_plus: 0.640,
            l_r_dash: -0.710,
            inflow_cubic: (0.0, 0.0),
            f_alpha: 2.747,
            max_angle: 35f64.to_radians(),
            rate: 15.68f64.to_radians(),
            nozzle_thrust_fraction: 0.0,
            nozzle_table: None,
        }
    }

    /// The inflow expanded in the jet speed is the direct ε²[η a² + (1 − η) u_P²] (to a few
    /// ulps of its terms), ahead and astern, and never below 0: astern with η = 1, κ = 1/2 and
    /// no thrust, a = u_P + κ(J − u_P) is 0, where the expansion's rounding fell a few ulps
    /// below 0 and made √ of it NaN before it was held at 0.
    #[test]
    fn mmg2015_inflow_expanded_is_the_direct_one() {
        let p = prop(None);
        let m = Motion { rho: 1025.0, l: 7.0, u: -0.4, speed: 0.4, beta: 0.0, sin_beta: 0.0, r_dash: 0.0, n: 0.0 };
        let helm = Helm::new(0.3);
        for span in [0.345, 0.216, 0.2] {
            for kappa in [0.5, 0.3, 1.2] {
                let mut r = l7();
                r.span = span;
                r.inflow = Inflow::Mmg2015 { epsilon: 1.09, kappa };
                // a dense sweep astern (where a = 0 at η = 1, κ = 1/2 and no thrust), a few ahead
                let astern = (1..=400).map(|i| -0.0037 * i as f64);
                for u_p in astern.chain([0.0, 0.2, 0.7035]) {
                    for kt_n2d2 in [-0.05, 0.0, 0.04, 1.3] {
                        let pf = PropellerFlow { one_minus_wp: 0.6, u_p, kt_n2d2, thrust: 0.0, torque: 0.0, side: 0.0 };
                        let f = r.forces_at(&m, &helm, Some((&p, &pf)));
                        let eta = (p.diameter / span).min(1.0);
                        let a = u_p + kappa * (pf.jet_speed() - u_p);
                        let direct = 1.09f64.powi(2) * (eta * a * a + (1.0 - eta) * u_p * u_p);
                        let u_r2 = f.u_r * f.u_r; // U_R² = u_R² + v_R², v_R = 0 here
                        assert!(
                            f.x.is_finite() && f.y.is_finite() && f.n.is_finite(),
                            "{span} {kappa} {u_p} {kt_n2d2}"
                        );
                        let scale = 1.09f64.powi(2) * (u_p * u_p + pf.jet_speed_sq());
                        assert!((u_r2 - direct).abs() <= 1e-14 * scale.max(1e-300), "{u_r2} vs {direct}");
                    }
                }
            }
        }
    }

    /// Ribner's ring wing by hand against Fletcher's (1957) measured slopes, per degree on D·l:
    /// Λ = 1.5 → 0.069, Λ = 3 → 0.102 (within 3 %).
    #[test]
    fn ring_wing_slope_against_fletcher_1957() {
        for (lambda, measured) in [(1.5f64, 0.069), (3.0, 0.102), (1.0, 0.049)] {
            // span D = Λ, chord 1: area Λ
            let f = ring_wing_f_alpha(lambda, lambda);
            let a_e = 4.0 * lambda / std::f64::consts::PI;
            let hand = std::f64::consts::PI * std::f64::consts::PI * a_e / (2.0 + (a_e * a_e + 4.0).sqrt());
            assert!((f - hand).abs() < 1e-12);
            let per_deg = f.to_radians();
            assert!((per_deg / measured - 1.0).abs() < 0.03, "Λ {lambda}: {per_deg} vs {measured}");
        }
    }

    #[test]
    fn fujii_slope() {
        // Λ = 0.345²/0.0539 = 2.2083; f_α = 6.13·2.2083/4.4583 = 3.0363
        assert!((fujii_f_alpha(0.0539, 0.345) - 3.0363).abs() < 1e-3);
    }

    /// The straight run of the hand calculations: KVLCC2 L7 at u = 1.1725 m/s, n = 11.786 rps,
    /// 1 − w_P = 0.6: (u, n, D, J, K_T, the propeller flow).
    fn l7_straight_run() -> (f64, f64, f64, f64, f64, PropellerFlow) {
        let (u, n, d) = (1.1725f64, 11.786f64, 0.216f64);
        let u_p = 0.6 * u;
        let j = u_p / (n * d);
        let kt = 0.2931 - 0.2753 * j - 0.1385 * j * j;
        let pf =
            PropellerFlow { one_minus_wp: 0.6, u_p, kt_n2d2: kt * n * n * d * d, thrust: 0.0, torque: 0.0, side: 0.0 };
        (u, n, d, j, kt, pf)
    }

    /// Hand calculation, straight run of KVLCC2 L7 at u = 1.1725, n = 11.786, δ = 35°:
    /// u_P = 0.7035, n²D²K_T = 11.786²·0.216²·K_T, η = 0.216/0.345,
    /// u_R = ε√(η(u_P + κ(√(u_P² + 8 n²D²K_T/π) − u_P))² + (1 − η)u_P²), α_R = δ.
    #[test]
    fn mmg2015_straight_run_by_hand() {
        let (u, n, d, j, kt, pf) = l7_straight_run();
        let u_p = pf.u_p;
        let eta = d / 0.345;
        // the original form with J, Yasukawa & Yoshimura 2015 eq. 40
        let u_r = 1.09
            * u_p
            * (eta * (1.0 + 0.5 * ((1.0 + 8.0 * kt / (std::f64::consts::PI * j * j)).sqrt() - 1.0)).powi(2) + 1.0
                - eta)
                .sqrt();
        let delta = 35f64.to_radians();
        let f_n = 0.5 * 1025.0 * 0.0539 * u_r * u_r * 2.747 * delta.sin();
        let m = Motion { rho: 1025.0, l: 7.0, u, speed: u, beta: 0.0, sin_beta: 0.0, r_dash: 0.0, n };
        let f = l7().forces(&m, delta, Some((&prop(None), &pf)));
        assert!((f.u_r - u_r).abs() < 1e-12, "{} {}", f.u_r, u_r);
        assert!((f.f_n - f_n).abs() < 1e-9);
        assert!((f.x - (-(1.0 - 0.387) * f_n * delta.sin())).abs() < 1e-9);
        assert!((f.y - (-(1.312) * f_n * delta.cos())).abs() < 1e-9);
        // N_R = −(x_R + a_H x_H) F_N cos δ with x_R = −3.5 m, x_H = −3.248 m (dimensional)
        let n_r = -(-3.5 + 0.312 * -3.248) * f_n * delta.cos();
        assert!((f.n - n_r).abs() < 1e-9);
        assert!(f.n > 0.0, "starboard helm turns the bow to starboard");
    }

    /// Son & Nomoto 1981's inflow, the same straight run in the form with J: u_R = ε u_P
    /// √(1 + 8κK_T/(πJ²)) with ε 0.921, κ 0.631 (their S-175 constants), the whole rudder in the
    /// slipstream (no η); at J = 0.2763, K_T = 0.2064 the slipstream term is
    /// 8·0.631·0.2064/(π·0.07636) = 4.344.
    #[test]
    fn son_nomoto_inflow_straight_run_by_hand() {
        let (u, n, _, j, kt, pf) = l7_straight_run();
        let u_p = pf.u_p;
        let slip = 8.0 * 0.631 * kt / (std::f64::consts::PI * j * j);
        assert!(
            (j - 0.27634).abs() < 1e-4 && (kt - 0.20645).abs() < 1e-4 && (slip - 4.344).abs() < 2e-3,
            "{j} {kt} {slip}"
        );
        let u_r = 0.921 * u_p * (1.0 + slip).sqrt();
        let mut r = l7();
        r.inflow = Inflow::SonNomoto1981 { epsilon: 0.921, kappa: 0.631 };
        let delta = 35f64.to_radians();
        let m = Motion { rho: 1025.0, l: 7.0, u, speed: u, beta: 0.0, sin_beta: 0.0, r_dash: 0.0, n };
        let f = r.forces(&m, delta, Some((&prop(None), &pf)));
        assert!((f.u_r - u_r).abs() < 1e-12, "{} {}", f.u_r, u_r);
        let f_n = 0.5 * 1025.0 * 0.0539 * u_r * u_r * 2.747 * delta.sin();
        assert!((f.f_n - f_n).abs() < 1e-9);
        // the MMG standard's form with the same ε, κ and η = D/H_R gives a slower jet
        r.inflow = Inflow::Mmg2015 { epsilon: 0.921, kappa: 0.631 };
        assert!(r.forces(&m, delta, Some((&prop(None), &pf))).u_r < 0.95 * u_r);
    }

    /// A starboard turn of the L7 model: u = 1, v_m = −0.1 m/s, r′ = 0.3 (motion, U, β).
    fn starboard_turn() -> (Motion, f64, f64) {
        let (u, v_m) = (1.0f64, -0.1f64);
        let speed = (u * u + v_m * v_m).sqrt();
        let beta = (-v_m).atan2(u);
        (Motion { rho: 1025.0, l: 7.0, u, speed, beta, sin_beta: beta.sin(), r_dash: 0.3, n: 10.0 }, speed, beta)
    }

    /// In a starboard turn (β > 0, r' > 0) β_R = β − l'_R r' > 0 uses γ_R = 0.640 and
    /// reduces the angle of attack: α_R = δ − atan2(U γ_R β_R, u_R).
    #[test]
    fn flow_straightening_by_hand() {
        let (m, speed, beta) = starboard_turn();
        let pf = PropellerFlow {
            one_minus_wp: 0.6,
            u_p: 0.6,
            kt_n2d2: 0.2 * 100.0 * 0.216 * 0.216,
            thrust: 0.0,
            torque: 0.0,
            side: 0.0,
        };
        let f = l7().forces(&m, 0.2, Some((&prop(None), &pf)));
        let beta_r = beta + 0.71 * 0.3;
        let v_r = speed * 0.640 * beta_r;
        let jet = (0.36f64 + 8.0 * pf.kt_n2d2 / std::f64::consts::PI).sqrt();
        let eta = 0.216 / 0.345;
        let a = 0.6 + 0.5 * (jet - 0.6);
        let u_r = 1.09 * (eta * a * a + (1.0 - eta) * 0.36).sqrt();
        assert!((f.sin_alpha - (0.2 - v_r.atan2(u_r)).sin()).abs() < 1e-12);
    }

    /// Son & Nomoto's (1981) cubic inflow terms by hand, in their signs: their
    /// v_R/U = γ v′ + c_Rr r′ + c_Rrrr r′³ + c_Rrrv r′² v′ is this crate's −v_R/U; with
    /// c_Rrrr −0.275, c_Rrrv 1.96 (the S-175 set) in a starboard turn they add to the inflow
    /// and the rudder sees less angle.
    #[test]
    fn son_nomoto_cubic_inflow_by_hand() {
        let (m, speed, _) = starboard_turn();
        let (v_m, r_dash) = (-0.1, m.r_dash);
        let pf = PropellerFlow { one_minus_wp: 0.6, u_p: 0.6, kt_n2d2: 0.5, thrust: 0.0, torque: 0.0, side: 0.0 };
        let mut r = l7();
        let plain = r.forces(&m, 0.2, Some((&prop(None), &pf)));
        r.inflow_cubic = (-0.275, 1.96);
        let f = r.forces(&m, 0.2, Some((&prop(None), &pf)));
        let (v_dash, gamma) = (v_m / speed, 0.640);
        // Son & Nomoto's v_R with γ = γ_R and c_Rr = γ_R l'_R (their signs), then α_R = δ + atan(v_R/u_R)
        let sn_v_r =
            speed * (gamma * v_dash + gamma * -0.71 * r_dash - 0.275 * r_dash.powi(3) + 1.96 * r_dash.powi(2) * v_dash);
        let jet = (0.36f64 + 8.0 * 0.5 / std::f64::consts::PI).sqrt();
        let (eta, a) = (0.216 / 0.345, 0.6 + 0.5 * (jet - 0.6));
        let u_r = 1.09 * (eta * a * a + (1.0 - eta) * 0.36).sqrt();
        // β_R = β − l'_R r' is γ_R's argument: β = atan(−v′·U/u) is not −v′ exactly, so compare
        // the cubic increment, which the two forms share
        let increment = speed * (-0.275 * r_dash.powi(3) + 1.96 * r_dash.powi(2) * v_dash);
        let alpha_plain = plain.sin_alpha.asin();
        let v_r_plain = u_r * (0.2 - alpha_plain).tan();
        assert!((f.sin_alpha - (0.2 - (v_r_plain - increment).atan2(u_r)).sin()).abs() < 1e-12);
        assert!(sn_v_r < 0.0 && increment < 0.0 && f.sin_alpha < plain.sin_alpha, "less angle in the turn");
    }

    /// A nozzle rudder adds τ_N T_P along its axis: at δ the extra force is
    /// (τ_N T cos δ, −τ_N T sin δ) and the extra moment x_R (−τ_N T sin δ) − y_R τ_N T cos δ.
    #[test]
    fn nozzle_turns_the_duct_thrust_by_hand() {
        let mut r = l7();
        r.y = 2.0;
        let pf = PropellerFlow { one_minus_wp: 0.6, u_p: 0.6, kt_n2d2: 0.1, thrust: 40.0, torque: 0.0, side: 0.0 };
        let m = Motion { rho: 1025.0, l: 7.0, u: 1.0, speed: 1.0, beta: 0.0, sin_beta: 0.0, r_dash: 0.0, n: 10.0 };
        let plain = r.forces(&m, 0.3, Some((&prop(None), &pf)));
        r.nozzle_thrust_fraction = 0.25;
        let noz = r.forces(&m, 0.3, Some((&prop(None), &pf)));
        let (xn, yn) = (10.0 * 0.3f64.cos(), -10.0 * 0.3f64.sin());
        assert!((noz.x - plain.x - xn).abs() < 1e-12);
        assert!((noz.y - plain.y - yn).abs() < 1e-12);
        assert!((noz.n - plain.n - (-3.5 * yn - 2.0 * xn)).abs() < 1e-12);
    }

    /// Hooft & Nienhuis 1994 §9: Λ = 12.5²/75 = 2.083 gives Cl_δ = 2.678 (eq. 7.12) and C_Di = 1.096.
    #[test]
    fn hooft_lift_slope_and_induced_drag_of_hooft_nienhuis_1994() {
        let cl = whicker_fehlner_cl(75.0, 12.5);
        assert!((cl - 2.678).abs() < 1e-3, "{cl}");
        assert!((induced_drag_factor(cl, 75.0, 12.5) - 1.096).abs() < 1e-3);
    }

    /// Hooft & Nienhuis 1994 eq. 9.7-9.14 by hand, as vectors: in a starboard turn (β = 0.1, r' = 0.3) the
    /// flow meets the rudder at θ = C_db β + C_dr r' toward starboard; lift L ⟂ the flow (to port
    /// for δ_e > 0), drag D along it; only the lift's side component is increased by 1 + a_H.
    #[test]
    fn hooft_rudder_by_hand() {
        let mut r = l7();
        r.inflow = Inflow::Hooft { epsilon: 1.0, c_du: 0.574, c_di: 1.096 };
        r.gamma_minus = 0.26;
        r.gamma_plus = 0.26;
        r.l_r_dash = -1.0;
        r.f_alpha = 2.678;
        r.y = 0.5;
        let (u, beta, r_dash) = (1.0f64, 0.1f64, 0.3f64);
        let m = Motion { rho: 1025.0, l: 7.0, u, speed: u / beta.cos(), beta, sin_beta: beta.sin(), r_dash, n: 10.0 };
        let pf = PropellerFlow { one_minus_wp: 0.7, u_p: 0.7, kt_n2d2: 0.5, thrust: 0.0, torque: 0.0, side: 0.0 };
        let delta = 0.4;
        let f = r.forces(&m, delta, Some((&prop(None), &pf)));
        let du = (0.49f64 + 8.0 * 0.5 / std::f64::consts::PI).sqrt() - 0.7;
        let u_r = 0.7 + 0.574 * du;
        let theta = 0.26 * 0.1 + 0.26 * 0.3;
        let de = delta - theta;
        let q = 0.5 * 1025.0 * 0.0539 * u_r * u_r;
        let (lift, drag) = (q * 2.678 * de.sin(), q * 1.096 * de.sin().powi(2));
        // unit vectors: the flow goes aft and to starboard; lift is the flow turned 90° to port
        let flow = (-theta.cos(), theta.sin());
        let lift_dir = (-theta.sin(), -theta.cos());
        let fx = lift * lift_dir.0 + drag * flow.0;
        let fy_lift = lift * lift_dir.1;
        let fy = (1.0 + 0.312) * fy_lift + drag * flow.1;
        let n = -3.5 * (fy_lift + drag * flow.1) + 0.312 * (-3.248) * fy_lift - 0.5 * fx;
        assert!((f.u_r - u_r).abs() < 1e-12);
        assert!((f.sin_alpha - de.sin()).abs() < 1e-12);
        assert!((f.x - fx).abs() < 1e-9, "{} {fx}", f.x);
        assert!((f.y - fy).abs() < 1e-9, "{} {fy}", f.y);
        assert!((f.n - n).abs() < 1e-9, "{} {n}", f.n);
        assert!(f.y < 0.0 && f.n > 0.0 && f.x < 0.0, "starboard helm: stern to port, bow to starboard, drag");
    }

    /// The hooft model picks C_db by the side of the inflow, like γ_R: in a port turn
    /// (β_R < 0) it uses `gamma_r_minus`; port helm there mirrors starboard helm in a starboard
    /// turn when both values are equal.
    #[test]
    fn hooft_rudder_uses_the_side_of_the_inflow() {
        let mut r = l7();
        r.inflow = Inflow::Hooft { epsilon: 1.0, c_du: 0.574, c_di: 1.096 };
        (r.gamma_minus, r.gamma_plus, r.l_r_dash) = (0.2, 0.3, -1.0);
        let pf = PropellerFlow { one_minus_wp: 0.7, u_p: 0.7, kt_n2d2: 0.5, thrust: 0.0, torque: 0.0, side: 0.0 };
        let at = |beta: f64, r_dash: f64| Motion {
            rho: 1025.0,
            l: 7.0,
            u: 1.0,
            speed: 1.0 / beta.cos(),
            beta,
            sin_beta: beta.sin(),
            r_dash,
            n: 10.0,
        };
        let port = r.forces(&at(-0.1, -0.3), -0.4, Some((&prop(None), &pf)));
        assert!((port.sin_alpha - (-0.4f64 + 0.2 * 0.4).sin()).abs() < 1e-12, "θ = γ⁻ β_R = 0.2 × (−0.4)");
        let stbd = r.forces(&at(0.1, 0.3), 0.4, Some((&prop(None), &pf)));
        assert!((stbd.sin_alpha - (0.4f64 - 0.3 * 0.4).sin()).abs() < 1e-12, "θ = γ⁺ β_R = 0.3 × 0.4");
        r.gamma_minus = 0.3;
        let port = r.forces(&at(-0.1, -0.3), -0.4, Some((&prop(None), &pf)));
        for (a, b) in [(port.x, stbd.x), (port.y, -stbd.y), (port.n, -stbd.n)] {
            assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{a} {b}");
        }
    }

    /// A nozzle rudder on the hooft model still turns the duct thrust with it.
    #[test]
    fn hooft_nozzle_adds_the_duct_thrust() {
        let mut r = l7();
        r.inflow = Inflow::Hooft { epsilon: 1.0, c_du: 0.5, c_di: 1.0 };
        let pf = PropellerFlow { one_minus_wp: 0.6, u_p: 0.6, kt_n2d2: 0.1, thrust: 40.0, torque: 0.0, side: 0.0 };
        let m = Motion { rho: 1025.0, l: 7.0, u: 1.0, speed: 1.0, beta: 0.0, sin_beta: 0.0, r_dash: 0.0, n: 10.0 };
        let plain = r.forces(&m, 0.3, Some((&prop(None), &pf)));
        r.nozzle_thrust_fraction = 0.25;
        let noz = r.forces(&m, 0.3, Some((&prop(None), &pf)));
        assert!((noz.x - plain.x - 10.0 * 0.3f64.cos()).abs() < 1e-12);
        assert!((noz.y - plain.y + 10.0 * 0.3f64.sin()).abs() < 1e-12);
    }

    /// Inoue 1981 eq. 15-17 at s = 0.3: g(s) = ηK(2 − (2 − K)s)s/(1 − s)².
    #[test]
    fn inoue1981_inflow_by_hand() {
        let mut r = l7();
        r.inflow = Inflow::Inoue1981;
        r.w_r0 = 0.3;
        let (u, pitch) = (1.0f64, 0.721 * 0.216);
        let omw_p = 0.6;
        let n = u * omw_p / (0.7 * pitch); // gives s = 0.3
        let pf =
            PropellerFlow { one_minus_wp: omw_p, u_p: u * omw_p, kt_n2d2: 0.0, thrust: 0.0, torque: 0.0, side: 0.0 };
        let m = Motion { rho: 1025.0, l: 7.0, u, speed: u, beta: 0.0, sin_beta: 0.0, r_dash: 0.0, n };
        let delta = 0.3;
        let f = r.forces(&m, delta, Some((&prop(Some(pitch)), &pf)));
        let w_r = 0.3 * 0.4 / 0.4;
        let k = 0.6 * omw_p / (1.0 - w_r);
        let eta = 0.216 / 0.345;
        let s: f64 = 0.3;
        let g = eta * k * (2.0 - (2.0 - k) * s) * s / (1.0 - s).powi(2);
        let u_r2 = (1.0 - w_r) * (1.0 - w_r) * (1.0 + 0.935 * g);
        assert!((f.u_r * f.u_r - u_r2).abs() < 1e-12);
        let f_port = r.forces(&m, -delta, Some((&prop(Some(pitch)), &pf)));
        assert!((f_port.u_r * f_port.u_r - (1.0 - w_r).powi(2) * (1.0 + 1.065 * g)).abs() < 1e-12);
    }
}
