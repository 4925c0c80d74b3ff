//! The ship as a dynamical system: the modular force sum F = F_hull + F_prop + F_rudder and
//! the MMG equations of motion about midship (physics.md section 2; Yasukawa & Yoshimura
//! 2015 eq. 4-5), with roll (Inoue et al. 1981 eq. 1, 12) and the shaft (Inoue et al. 1981 eq. 1) when the ship
//! has them.
//!
//! ```text
//! (m + m_x) u̇ − (m + m_y) v_m r − x_G m r² = X_H + X_P + X_R
//! (m + m_y) v̇_m + (m + m_x) u r + x_G m ṙ   = Y_H + Y_R
//! (I_zG + x_G² m + J_z) ṙ + x_G m (v̇_m + u r) = N_H + N_R
//! (I_xx + J_xx) ṗ = K_H + K_R                  (with GM)
//! 2π I_shaft ṅ = Q_E − Q_P                      (diesel, turbine)
//! ```
//!
//! The v̇_m, ṙ pair is solved exactly with the inverse of its 2×2 mass matrix, computed once.

use nalgebra::{Matrix2, Vector2};

use super::appendage::Appendage;
use super::crossflow::CrossFlow;
use super::engine::{Engine, Setpoint};
use super::hull::HullPolynomial;
use super::propeller::{Propeller, PropellerFlow};
use super::roll::Roll;
use super::rudder::{Helm, Motion, Rudder, RudderForces};
use super::wind::{TrueWind, Wind};

/// Length of the state vector.
pub const N_STATE: usize = 12;
/// State vector: x0 (north, m), y0 (east, m), u, v_m (m/s), ψ (rad), r (rad/s),
/// δ (rad, + starboard), n (rps), s (distance run along the track, m), p (roll rate, rad/s),
/// φ (heel, rad, + starboard down), ∫Δψ dt (the autopilot's integral, rad·s). u and v_m share
/// an even-indexed pair: the integrator's paired stores of a stage forward straight into the
/// right-hand side's paired read of them (physics.md §1.4).
pub type State = [f64; N_STATE];
pub const IX: usize = 0;
pub const IY: usize = 1;
pub const IU: usize = 2;
pub const IV: usize = 3;
pub const IPSI: usize = 4;
pub const IR: usize = 5;
pub const IDELTA: usize = 6;
pub const IN: usize = 7;
pub const IS: usize = 8;
pub const IP: usize = 9;
pub const IPHI: usize = 10;
pub const IINT: usize = 11;

/// Full-scale time from full ahead to full astern rps, s, as a linear ramp: an ASSUMED typical
/// value for a slow-speed diesel crash stop (fuel off, the shaft runs down to 20–40 % rpm in
/// one to three minutes, is braked with starting air and restarted astern — seamanship
/// practice, e.g. Cockcroft & Lameijer, *A Guide to the Collision Avoidance Rules*; no
/// regulation fixes it: MSC/Circ.1053 leaves the engine's own sequence to the trial). The
/// ship file's `engine.reversal_time_s` overrides it; a turbine ship should give its own.
pub const DEFAULT_REVERSAL_TIME_S: f64 = 90.0;
/// Full astern rps / full ahead rps: an ASSUMED typical value for a diesel (astern power is
/// usually above 80 % of ahead for diesels, about 40 % for geared steam turbines — Cockcroft
/// & Lameijer — and rps goes roughly as the cube root of power at the same advance);
/// `engine.astern_rps_ratio` overrides it.
pub const DEFAULT_ASTERN_RATIO: f64 = 0.7;

/// Maximum number of propellers and rudders a ship may have (fixed-size scratch in the RHS).
pub const MAX_PROPELLERS: usize = 4;

/// Inputs that are constant between events: the rudder rate, the telegraph ramp of a
/// constant-rps engine, and the engine set point of the run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// dδ/dt, rad/s (the actuator is rate limited; the runner schedules the stop).
    pub delta_rate: f64,
    /// dn/dt of a constant-rps engine, rps/s (telegraph changes in free helm).
    pub n_rate: f64,
    /// Engine set point (diesel, turbine); ignored for constant rps.
    pub engine: Setpoint,
    /// The shaft follows the telegraph ramp `n_rate` whatever the engine (crash stop).
    pub telegraph: bool,
    /// Steady true wind (zero: calm).
    pub wind: TrueWind,
    /// The helm and its sine and cosine while it is not moving (a segment's constant δ: the
    /// right-hand side then takes no sin/cos of δ); used only when its δ is the state's.
    pub helm: Option<Helm>,
}

/// Sum of forces on the hull with each component kept (for display and tests).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    pub hull: (f64, f64, f64),
    pub propeller: (f64, f64, f64),
    pub rudder: (f64, f64, f64),
    pub appendages: (f64, f64, f64),
    pub wind: (f64, f64, f64),
    pub total: (f64, f64, f64),
    /// Roll moment about G: hull part (without restoring and damping) and rudder part, N·m.
    pub roll_hull_heel: f64,
    pub roll_rudder: f64,
    /// Wind heeling moment K_W = −z_W Y_W, N·m (physics.md §2).
    pub roll_wind: f64,
    /// Propeller torque per shaft (mean over the propellers), N·m.
    pub shaft_torque: f64,
}

/// Mass properties and principal dimensions, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass m = ρ∇, kg; x_G, m; I_zG, kg m².
    pub mass: f64,
    pub x_g: f64,
    pub i_zg: f64,
    /// Added masses m_x, m_y (kg) and added inertia J_z (kg m²).
    pub m_x: f64,
    pub m_y: f64,
    pub j_z: f64,
}

/// The speed and drift of a state, computed once per right-hand side for every force.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Kinematics {
    /// U² = u² + v_m² and U, m/s.
    u2: f64,
    speed: f64,
    /// Drift angle β = atan2(−v_m, u), rad (0 at rest).
    beta: f64,
    /// sin β = −v_m/U (0 at rest): the identity, so no sine is taken of β.
    sin_beta: f64,
    /// r' = rL/U (0 at rest).
    r_dash: f64,
}

impl Kinematics {
    #[inline]
    fn of(y: &State, l: f64) -> Kinematics {
        let (u, v, r) = (y[IU], y[IV], y[IR]);
        let u2 = u * u + v * v;
        let speed = u2.sqrt();
        if !(speed > 0.0) {
            return Kinematics { u2, speed, beta: 0.0, sin_beta: 0.0, r_dash: 0.0 };
        }
        // ahead, atan2(−v, u) is atan(−v/u) (one rounding apart), and atan is the cheaper call;
        // the libm crate's, which inlines and is ahead of the chain to the propeller's wake
        // (measured: the 200 s turn 2 % faster than with the C library's)
        let beta = if u > 0.0 { libm::atan(-v / u) } else { (-v).atan2(u) };
        Kinematics { u2, speed, beta, sin_beta: -v / speed, r_dash: r * l / speed }
    }
}

/// The hull's sway force and yaw moment beyond the measured range, added to the polynomial
/// held at the range's edge (physics.md §3.2): the growth of the cross-flow drag from the
/// edge state to the true one,
///
/// ```text
/// ΔY, ΔN = CF(v_m, r) − CF(v_e, r_e),   v_e = U·hold(v′, v_max),  r_e = (U/L)·hold(r′, r_max)
/// ```
///
/// with CF the strip integral of section drag (Hooft & Nienhuis 1994 §5) and hold the smooth
/// saturation of [`super::hull::saturate`]. Zero up to 0.9 of the range and smooth across its
/// edge; outside, the nonlinear damping keeps growing as v|v| and
/// r|r| do for every hull in cross flow, where a fitted cubic may turn over (Hirano et al.
/// c. 1981's barge: N′ = N′_r r′ + N′_rrr r′³ with N′_rrr > 0 stops damping at r′ ≈ 0.7).
///
/// `edge` is (v′_e, r′_e), the arguments the polynomial's nonlinear terms are held at
/// ([`HullPolynomial::held`], the same smooth saturation).
fn beyond_range(
    cf: &CrossFlow,
    rho: f64,
    l: f64,
    (v, r): (f64, f64),
    (speed, r_dash): (f64, f64),
    (ve_dash, re_dash): (f64, f64),
) -> (f64, f64) {
    if ve_dash == v / speed && re_dash == r_dash {
        return (0.0, 0.0);
    }
    let (ve, re) = (ve_dash * speed, re_dash * speed / l);
    let (y1, n1) = cf.forces(rho, v, r);
    let (y0, n0) = cf.forces(rho, ve, re);
    (y1 - y0, n1 - n0)
}

/// All coefficients known, SI units: what the integrator runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub rho: f64,
    /// L_pp, B, mean draft d, m.
    pub l: f64,
    pub b: f64,
    pub d: f64,
    /// Geometric scale λ (1 = full scale).
    pub scale: f64,
    pub mass: f64,
    pub x_g: f64,
    pub i_zg: f64,
    pub m_x: f64,
    pub m_y: f64,
    pub j_z: f64,
    pub hull: HullPolynomial,
    pub propellers: Vec<Propeller>,
    pub rudders: Vec<Rudder>,
    /// Fixed lifting appendages (skeg, fins, bilge keels).
    pub appendages: Vec<Appendage>,
    /// Roll (None: 3-DOF).
    pub roll: Option<Roll>,
    /// Wind model (None: no above-water data, wind ignored).
    pub wind: Option<Wind>,
    /// Cross-flow drag for the hull's nonlinear sway force and yaw moment (`model =
    /// "crossflow"`; the polynomial then holds only the linear and surge terms).
    pub crossflow: Option<CrossFlow>,
    /// Beyond the hull polynomial's measured range (`hull.beyond_range = "crossflow"`, with
    /// `hull.nonlinear_range` set): the cross-flow integral that continues the held polynomial.
    pub beyond_range: Option<CrossFlow>,
    pub engine: Engine,
    /// Shaft time constant 2πIn₀/Q₀ at this scale, s (sets the shaft inertia at the approach).
    pub shaft_time_constant: f64,
    /// Time the telegraph takes from full ahead to full astern rps at this scale, s.
    pub reversal_time: f64,
    /// Full astern rps as a fraction of the approach (full ahead) rps.
    pub astern_ratio: f64,
    /// Inverse of the sway-yaw mass matrix [[m + m_y, x_G m], [x_G m, I_zG + x_G² m + J_z]].
    sway_yaw_inv: Matrix2<f64>,
    /// 1/(m + m_x), with the matrix inverse (u̇ then takes a multiplication, not a division).
    surge_inv: f64,
}

/// The parts cannot make a model.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    #[error("at most {MAX_PROPELLERS} propellers are supported")]
    TooManyPropellers,
    #[error("the sway-yaw mass matrix is singular")]
    SingularMass,
    #[error("mass + added mass m_x must be positive")]
    SurgeMass,
}

/// No propeller rps holds the speed (physics.md section 11).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    #[error("the ship has no propeller: no equilibrium rps")]
    NoPropeller,
    #[error("the hull has no resistance at {speed} m/s: no equilibrium rps")]
    NoResistance { speed: f64 },
    #[error("no rps up to {max_rps:.3e} holds {speed} m/s")]
    NoRps { max_rps: f64, speed: f64 },
}

impl Model {
    /// Build from the parts (3-DOF, constant rps; set `roll` and `engine` after); computes
    /// the mass-matrix inverse. Errors if it is singular.
    pub fn new(
        rho: f64,
        (l, b, d): (f64, f64, f64),
        scale: f64,
        mp: MassProperties,
        hull: HullPolynomial,
        propellers: Vec<Propeller>,
        rudders: Vec<Rudder>,
    ) -> Result<Model, ModelError> {
        if propellers.len() > MAX_PROPELLERS {
            return Err(ModelError::TooManyPropellers);
        }
        let MassProperties { mass, x_g, i_zg, m_x, m_y, j_z } = mp;
        let a = Matrix2::new(mass + m_y, x_g * mass, x_g * mass, i_zg + x_g * x_g * mass + j_z);
        let sway_yaw_inv = a.try_inverse().ok_or(ModelError::SingularMass)?;
        if mass + m_x <= 0.0 {
            return Err(ModelError::SurgeMass);
        }
        Ok(Model {
            rho,
            l,
            b,
            d,
            scale,
            mass,
            x_g,
            i_zg,
            m_x,
            m_y,
            j_z,
            hull,
            propellers,
            rudders,
            appendages: Vec::new(),
            roll: None,
            wind: None,
            crossflow: None,
            beyond_range: None,
            engine: Engine::ConstantRps,
            shaft_time_constant: 5.0 / scale.sqrt(),
            reversal_time: DEFAULT_REVERSAL_TIME_S / scale.sqrt(),
            astern_ratio: DEFAULT_ASTERN_RATIO,
            sway_yaw_inv,
            surge_inv: 1.0 / (mass + m_x),
        })
    }

    /// Forces at a state in calm air (component by component), N and N·m about midship.
    #[inline]
    pub fn forces(&self, y: &State) -> Forces {
        self.forces_in(y, &TrueWind::default())
    }

    /// Forces at a state in a steady true wind.
    #[inline]
    pub fn forces_in(&self, y: &State, tw: &TrueWind) -> Forces {
        self.forces_with(y, tw, true, Kinematics::of(y, self.l), None)
    }

    /// [`Model::forces_in`], with the shaft torque only when `torque` (the right-hand side of
    /// a constant-rps ship does not need it, and skips the torque series).
    #[inline]
    fn forces_with(&self, y: &State, tw: &TrueWind, torque: bool, k: Kinematics, helm: Option<&Helm>) -> Forces {
        let (u, v, r, delta, n, phi) = (y[IU], y[IV], y[IR], y[IDELTA], y[IN], y[IPHI]);
        let Kinematics { u2, speed, beta, sin_beta, r_dash } = k;
        let mut hull = if speed > 0.0 {
            // v' = v_m/U = −sin β, bit for bit (a negation is exact): no second division
            self.hull.forces_at(self.rho, self.l, self.d, u2, -sin_beta, r_dash, phi)
        } else {
            (0.0, 0.0, 0.0)
        };
        if let Some(cf) = &self.crossflow {
            let (y, n) = cf.forces(self.rho, v, r);
            hull.1 += y;
            hull.2 += n;
        }
        if let Some(cf) = &self.beyond_range
            && speed > 0.0
        {
            let edge = self.hull.held(-sin_beta, r_dash);
            let (y, n) = beyond_range(cf, self.rho, self.l, (v, r), (speed, r_dash), edge);
            hull.1 += y;
            hull.2 += n;
        }

        let mut flows = [PropellerFlow::default(); MAX_PROPELLERS];
        let mut prop = (0.0, 0.0, 0.0);
        let mut q_sum = 0.0;
        for (i, p) in self.propellers.iter().enumerate() {
            // the axial inflow at the propeller's own position: u − r y_P (a twin screw's inner
            // propeller runs slower in a turn, its outer one faster; Khanfir et al. 2011,
            // Lee & Fujino 2003)
            let f = p.flow_with(self.rho, self.l, u - r * p.y, (beta, sin_beta), r_dash, n, torque);
            flows[i] = f;
            prop.0 += f.thrust;
            prop.1 += f.side;
            prop.2 += p.x * f.side - p.y * f.thrust; // N = x·Y − y·X
            q_sum += f.torque;
        }

        let motion = Motion { rho: self.rho, l: self.l, u, speed, beta, sin_beta, r_dash, n };
        let mut moving = None;
        let helm = Helm::at(helm, delta, &mut moving);
        let mut rud = (0.0, 0.0, 0.0);
        let mut k_r = 0.0;
        for rd in &self.rudders {
            let behind = rd.behind.and_then(|i| self.propellers.get(i).map(|p| (p, &flows[i])));
            let RudderForces { x, y, n, .. } = rd.forces_at(&motion, helm, behind);
            rud.0 += x;
            rud.1 += y;
            rud.2 += n;
            k_r -= rd.z * y; // K_R = −z_R Y_R (Inoue et al. 1981 eq. 13)
        }
        let mut app = (0.0, 0.0, 0.0);
        for a in &self.appendages {
            let (x, y, n) = a.forces(self.rho, u, v, r);
            app.0 += x;
            app.1 += y;
            app.2 += n;
        }
        let (wind, k_w) = match &self.wind {
            Some(w) => {
                let f = w.forces(tw, y[IPSI], u, v);
                (f, -w.z * f.1) // K_W = −z_W Y_W
            }
            None => ((0.0, 0.0, 0.0), 0.0),
        };
        let total = (
            hull.0 + prop.0 + rud.0 + app.0 + wind.0,
            hull.1 + prop.1 + rud.1 + app.1 + wind.1,
            hull.2 + prop.2 + rud.2 + app.2 + wind.2,
        );
        let k_h = self.roll.map(|rl| -hull.1 * rl.z_h).unwrap_or(0.0);
        let shaft_torque =
            if !torque || self.propellers.is_empty() { 0.0 } else { q_sum / self.propellers.len() as f64 };
        Forces {
            hull,
            propeller: prop,
            rudder: rud,
            appendages: app,
            wind,
            total,
            roll_hull_heel: k_h,
            roll_rudder: k_r,
            roll_wind: k_w,
            shaft_torque,
        }
    }

    /// The common configuration, in which [`Model::single_screw_forces`] gives the force sum:
    /// one propeller with one rudder behind it, no appendage, roll or cross-flow term (13 of the
    /// 16 bundled ships; not the two twin screws, nor ship-d, which heels).
    #[inline]
    fn is_single_screw(&self) -> bool {
        self.propellers.len() == 1
            && self.rudders.len() == 1
            && self.rudders[0].behind == Some(0)
            && self.appendages.is_empty()
            && self.roll.is_none()
            && self.crossflow.is_none()
            && self.beyond_range.is_none()
    }

    /// X, Y, N of [`Model::forces_with`] for the configuration of [`Model::is_single_screw`],
    /// with U > 0, and the shaft torque when `TORQUE`: the same terms from the same functions
    /// in the same order (so the same numbers to the bit but for the sign of a zero, which the
    /// general sum's added zeros make +0: `tests::the_single_screw_sum_is_the_general_one`),
    /// without the general sum's loops, empty terms and component record.
    ///
    /// `TORQUE` is a constant, so a shaft at set rps compiles without the torque's terms.
    #[inline]
    fn single_screw_forces<const TORQUE: bool>(
        &self,
        y: &State,
        tw: &TrueWind,
        k: Kinematics,
        helm: Option<&Helm>,
    ) -> ((f64, f64, f64), f64) {
        let (u, v, r, delta, n) = (y[IU], y[IV], y[IR], y[IDELTA], y[IN]);
        let Kinematics { u2, speed, beta, sin_beta, r_dash } = k;
        let hull = self.hull.forces_at(self.rho, self.l, self.d, u2, -sin_beta, r_dash, y[IPHI]);
        let p = &self.propellers[0];
        let f = p.flow_with(self.rho, self.l, u - r * p.y, (beta, sin_beta), r_dash, n, TORQUE);
        let mut moving = None;
        let helm = Helm::at(helm, delta, &mut moving);
        let motion = Motion { rho: self.rho, l: self.l, u, speed, beta, sin_beta, r_dash, n };
        let rud = self.rudders[0].forces_at(&motion, helm, Some((p, &f)));
        let total =
            (hull.0 + f.thrust + rud.x, hull.1 + f.side + rud.y, hull.2 + (p.x * f.side - p.y * f.thrust) + rud.n);
        // the air's forces last, as in the general sum (there after the appendages' zeros)
        let total = match &self.wind {
            Some(w) => {
                let wind = w.forces(tw, y[IPSI], u, v);
                (total.0 + wind.0, total.1 + wind.1, total.2 + wind.2)
            }
            None => total,
        };
        (total, if TORQUE { f.torque } else { 0.0 })
    }

    /// The equations of motion of the horizontal plane (physics.md section 2): ẋ, ẏ, ψ̇, u̇,
    /// v̇_m, ṙ and ṡ from the force sum X, Y, N.
    #[inline]
    fn plane_motion(&self, y: &State, (fx, fy, fn_): (f64, f64, f64), speed: f64, dy: &mut State) {
        let (psi, u, v, r) = (y[IPSI], y[IU], y[IV], y[IR]);
        let m = self.mass;
        // the force last: it is the term the others wait for
        let u_dot = (fx + ((m + self.m_y) * v * r + self.x_g * m * r * r)) * self.surge_inv;
        let rhs2 = Vector2::new(fy - (m + self.m_x) * u * r, fn_ - self.x_g * m * u * r);
        let vr = self.sway_yaw_inv * rhs2;
        // the libm crate's sincos, inlined: 3 % off the 200 s turn against the C library's
        // (whose exp, 2× faster than the crate's, the wake keeps)
        let (s, c_psi) = libm::sincos(psi);
        dy[IX] = u * c_psi - v * s;
        dy[IY] = u * s + v * c_psi;
        dy[IPSI] = r;
        dy[IU] = u_dot;
        dy[IV] = vr[0];
        dy[IR] = vr[1];
        dy[IS] = speed;
    }

    /// The right-hand side ẏ = f(y, controls): a pure function, no allocation
    /// (physics.md section 10).
    #[inline]
    pub fn rhs(&self, y: &State, c: &Controls, dy: &mut State) {
        let k = Kinematics::of(y, self.l);
        // the shaft equation needs the propeller's torque (a free shaft, not a set rps or ramp)
        let torque = !self.engine.is_constant_rps() && !c.telegraph;
        let shaft = |q: f64| if torque { self.engine.n_dot(&c.engine, y[IN], q) } else { c.n_rate };
        if k.speed > 0.0 && self.is_single_screw() {
            let (total, q) = if torque {
                self.single_screw_forces::<true>(y, &c.wind, k, c.helm.as_ref())
            } else {
                self.single_screw_forces::<false>(y, &c.wind, k, c.helm.as_ref())
            };
            self.plane_motion(y, total, k.speed, dy);
            dy[IDELTA] = c.delta_rate;
            dy[IN] = shaft(q);
            (dy[IP], dy[IPHI], dy[IINT]) = (0.0, 0.0, 0.0);
            return;
        }
        let f = self.forces_with(y, &c.wind, torque, k, c.helm.as_ref());
        self.plane_motion(y, f.total, k.speed, dy);
        dy[IDELTA] = c.delta_rate;
        dy[IN] = shaft(f.shaft_torque);
        match &self.roll {
            Some(rl) => {
                let k = rl.hull_moment(y[IP], y[IPHI], f.hull.1) + f.roll_rudder + f.roll_wind;
                dy[IP] = k / rl.inertia;
                dy[IPHI] = y[IP];
            }
            None => {
                dy[IP] = 0.0;
                dy[IPHI] = 0.0;
            }
        }
        dy[IINT] = 0.0; // set by an autopilot, if one steers
    }

    /// Whether rps `n` holds speed `u` in a straight run: |u̇| within 1e-9 U²/L (the
    /// equilibrium solve leaves ~1e-14; a model changed since it was solved is far off).
    pub fn holds_speed(&self, u: f64, n: f64) -> bool {
        self.straight_run_accel(u, n).abs() <= 1e-9 * u * u / self.l
    }

    /// u̇ of a straight run at speed u and rps n (the equilibrium's residual).
    fn straight_run_accel(&self, u: f64, n: f64) -> f64 {
        let mut dy = [0.0; N_STATE];
        self.rhs(&self.straight(u, n), &Controls::default(), &mut dy);
        dy[IU]
    }

    /// Characteristic magnitude of each state component for the integrator's absolute
    /// tolerance: lengths by L, speeds by U0, rates by U0/L, angles by 1 rad, n by n0.
    pub fn state_scale(&self, u0: f64, n0: f64) -> State {
        let l = self.l;
        [l, l, u0, u0, 1.0, u0 / l, 1.0, n0.abs().max(1e-3), l, u0 / l, 1.0, l / u0]
    }

    /// Straight-run state at surge speed `u` and rps `n`.
    pub fn straight(&self, u: f64, n: f64) -> State {
        let mut y = [0.0; N_STATE];
        y[IU] = u;
        y[IN] = n;
        y
    }

    /// The engine set point for a run ordered at `n_order` from the straight approach at `u`:
    /// a diesel's torque limit and a turbine's power are those of the approach unless the ship
    /// file gives them; the shaft inertia follows from the shaft time constant.
    pub fn setpoint(&self, u: f64, n_order: f64) -> Setpoint {
        let q0 = self.forces(&self.straight(u, n_order)).shaft_torque;
        let two_pi = 2.0 * std::f64::consts::PI;
        let inertia = if q0.abs() > 0.0 && n_order.abs() > 0.0 {
            self.shaft_time_constant * q0.abs() / (two_pi * n_order.abs())
        } else {
            1.0
        };
        let (q_max, power) = match self.engine {
            Engine::ConstantRps => (0.0, 0.0),
            Engine::Diesel { max_torque, torque_margin } => (max_torque.unwrap_or(torque_margin * q0), 0.0),
            Engine::Turbine { power } => (0.0, power.unwrap_or(two_pi * n_order * q0)),
        };
        Setpoint { n_order, q_max, power, inertia, governor_gain: 1.0 / self.shaft_time_constant }
    }

    /// The propeller rps that holds speed `u` in a straight run: solves u̇(n) = 0 at
    /// v = r = δ = 0 on the same right-hand side the integrator uses (physics.md section 11).
    pub fn equilibrium_rps(&self, u: f64) -> Result<f64, EquilibriumError> {
        self.equilibrium_rps_counted(u).0
    }

    /// [`Model::equilibrium_rps`] and the right-hand-side evaluations it took.
    pub fn equilibrium_rps_counted(&self, u: f64) -> (Result<f64, EquilibriumError>, u64) {
        let evals = std::cell::Cell::new(0u64);
        let n = self.solve_equilibrium(u, &evals);
        (n, evals.get())
    }

    fn solve_equilibrium(&self, u: f64, evals: &std::cell::Cell<u64>) -> Result<f64, EquilibriumError> {
        if self.propellers.is_empty() {
            return Err(EquilibriumError::NoPropeller);
        }
        let accel = |n: f64| {
            evals.set(evals.get() + 1);
            self.straight_run_accel(u, n)
        };
        // Thrust grows with n for n > 0 beyond the zero-thrust point: bracket then bisect/secant.
        let (mut lo, mut hi) = (0.0, 1.0);
        let a_lo = accel(lo);
        if a_lo >= 0.0 {
            return Err(EquilibriumError::NoResistance { speed: u });
        }
        let mut k = 0;
        let mut a_hi = accel(hi);
        while a_hi <= 0.0 {
            hi *= 2.0;
            k += 1;
            if k > 60 {
                return Err(EquilibriumError::NoRps { max_rps: hi, speed: u });
            }
            a_hi = accel(hi);
        }
        // Bisection, whose answer depends only on the sign of u̇ at its midpoints. The Illinois
        // method brackets the root cheaply first; bisection then evaluates u̇ only at midpoints
        // within a margin (far above round-off) of that bracket, the farther ones lying on the
        // known side of the sign change: bisection's answer to the last bit in about 20
        // evaluations instead of 50 (`equilibrium_is_the_plain_bisection` checks it).
        let (near_lo, near_hi) = illinois(&accel, (lo, a_lo), (hi, a_hi), 1e-13 * hi);
        let margin = 2e-13 * hi;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let above = if mid > near_hi + margin {
                true
            } else if mid < near_lo - margin {
                false
            } else {
                accel(mid) > 0.0
            };
            if above {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo <= 1e-14 * hi {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Full-scale L/V in seconds for a speed at this ship's scale (Froude: × √λ), physics.md §1.
    pub fn l_over_v_full_scale(&self, speed: f64) -> f64 {
        self.scale.sqrt() * self.l / speed
    }

    /// Non-dimensional yaw rate r' = rL/U at a state.
    pub fn r_dash(&self, y: &State) -> f64 {
        let u = (y[IU] * y[IU] + y[IV] * y[IV]).sqrt();
        if u > 0.0 { y[IR] * self.l / u } else { 0.0 }
    }
}

/// The Illinois method (regula falsi that halves the value kept at a stale end) on a bracket
/// (a, g(a) ≤ 0), (b, g(b) > 0): shrinks it to width `tol` (or 100 steps) and returns it.
fn illinois(g: &impl Fn(f64) -> f64, (mut a, mut ga): (f64, f64), (mut b, mut gb): (f64, f64), tol: f64) -> (f64, f64) {
    let mut side = 0;
    for _ in 0..100 {
        if b - a <= tol {
            break;
        }
        let secant = (a * gb - b * ga) / (gb - ga);
        let m = if secant > a && secant < b { secant } else { 0.5 * (a + b) };
        let gm = g(m);
        if gm > 0.0 {
            (b, gb) = (m, gm);
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            (a, ga) = (m, gm);
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The single-screw sum is the general one to the bit (±0 aside): on every bundled ship and loading
    /// condition it applies to, and on every ship cut to its first propeller and rudder (with
    /// its wind model and engine, and again in still air at constant rps), at states ahead,
    /// astern, at large drift and yaw, with the shaft ahead, stopped and astern, the helm
    /// moving and holding, in calm air and in a wind, the right-hand side equals the one built
    /// on the general force sum.
    #[test]
    fn the_single_screw_sum_is_the_general_one() {
        let mut compared = 0;
        for (id, _) in crate::ship::bundled::ALL {
            for s in crate::ship::load_all_conditions(id, &[]).unwrap() {
                let (full, a) = super::super::build::build(&s.file).unwrap();
                let mut cut = full.clone();
                cut.propellers.truncate(1);
                cut.rudders.truncate(1);
                cut.rudders[0].behind = Some(0);
                cut.appendages.clear();
                (cut.roll, cut.crossflow, cut.beyond_range) = (None, None, None);
                let mut calm = cut.clone();
                (calm.wind, calm.engine) = (None, Engine::ConstantRps);
                let n0 = a.equilibrium_rps.unwrap_or(1.0);
                for m in [&full, &cut, &calm] {
                    if !m.is_single_screw() {
                        continue;
                    }
                    let l_u = m.l / a.speed;
                    let engine = m.setpoint(a.speed, n0);
                    let states =
                        [(1.0, 0.0, 0.0), (0.8, -0.3, 0.5), (0.4, 0.35, -0.9), (-0.3, 0.1, 0.2), (0.05, -0.6, 1.5)];
                    for (i, &(u, v, r)) in states.iter().enumerate() {
                        for n in [n0, 0.3 * n0, 0.0, -0.7 * n0] {
                            for delta in [0.0f64, 0.6, -0.35] {
                                let mut y = m.straight(u * a.speed, n);
                                (y[IV], y[IR], y[IDELTA], y[IPSI]) = (v * a.speed, r / l_u, delta, 0.7 * i as f64);
                                for helm in [None, Some(Helm::new(delta)), Some(Helm::new(delta + 0.1))] {
                                    for (wind, telegraph) in [(0.0, false), (2.0 * a.speed, false), (0.0, true)] {
                                        let c = Controls {
                                            delta_rate: 0.05,
                                            n_rate: -0.1,
                                            engine,
                                            telegraph,
                                            wind: TrueWind { speed: wind, from: 0.4 },
                                            helm,
                                        };
                                        let mut fast = [0.0; N_STATE];
                                        m.rhs(&y, &c, &mut fast);
                                        let k = Kinematics::of(&y, m.l);
                                        let torque = !m.engine.is_constant_rps() && !telegraph;
                                        let f = m.forces_with(&y, &c.wind, torque, k, c.helm.as_ref());
                                        let mut general = [0.0; N_STATE];
                                        m.plane_motion(&y, f.total, k.speed, &mut general);
                                        general[IDELTA] = c.delta_rate;
                                        general[IN] =
                                            if torque { m.engine.n_dot(&engine, n, f.shaft_torque) } else { c.n_rate };
                                        assert_eq!(fast, general, "{id} {:?} at {y:?}, {c:?}", s.condition);
                                        compared += 1;
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        eprintln!("{compared} states compared");
        assert!(compared > 30_000, "{compared} states compared");
    }

    /// The equilibrium rps is exactly what plain bisection on the same bracket gives, for
    /// every bundled ship and loading condition at three speeds.
    #[test]
    fn equilibrium_is_the_plain_bisection() {
        for (id, _) in crate::ship::bundled::ALL {
            for s in crate::ship::load_all_conditions(id, &[]).unwrap() {
                let Ok((m, a)) = super::super::build::build(&s.file) else { continue };
                for speed in [0.5 * a.speed, a.speed, 1.3 * a.speed] {
                    let Ok(n) = m.equilibrium_rps(speed) else { continue };
                    let accel = |n: f64| {
                        let mut dy = [0.0; N_STATE];
                        m.rhs(&m.straight(speed, n), &Controls::default(), &mut dy);
                        dy[IU]
                    };
                    let (mut lo, mut hi) = (0.0, 1.0);
                    while accel(hi) <= 0.0 {
                        hi *= 2.0;
                    }
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if accel(mid) > 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                        if hi - lo <= 1e-14 * hi {
                            break;
                        }
                    }
                    assert_eq!(n, 0.5 * (lo + hi), "{id} at {speed} m/s");
                }
            }
        }
    }

    /// The equilibrium solved at build is reused only while it holds the speed: on every
    /// bundled ship and condition it does (so runs do not solve it again), and on a model
    /// changed after its build (R'_0 doubled) it is solved again.
    #[test]
    fn the_built_equilibrium_is_reused_only_while_it_holds() {
        for (id, _) in crate::ship::bundled::ALL {
            for s in crate::ship::load_all_conditions(id, &[]).unwrap() {
                let (m, a) = super::super::build::build(&s.file).unwrap();
                if let Some(n) = a.equilibrium_rps {
                    assert!(m.holds_speed(a.speed, n), "{id} {:?}", s.condition);
                }
            }
        }
        let s = crate::ship::load("kvlcc2-l7", None, &[]).unwrap();
        let (mut m, a) = super::super::build::build(&s.file).unwrap();
        let cached = a.equilibrium_rps.unwrap();
        assert_eq!(a.equilibrium_at(&m, a.speed).unwrap(), cached);
        m.hull.r0 *= 2.0;
        let fresh = a.equilibrium_at(&m, a.speed).unwrap();
        assert_eq!(fresh, m.equilibrium_rps(a.speed).unwrap());
        assert!(fresh > 1.2 * cached, "{fresh} vs {cached}");
    }

    /// The crane barge's hull forces across its measured range's edges are smooth: along
    /// r' from 0.5 to 0.9 (the edge 0.7 inside) at three drifts, no jump in the yaw moment or
    /// in its slope between neighbouring samples beyond what the curvature allows.
    #[test]
    fn hull_forces_are_smooth_across_the_range_edge() {
        let s = crate::ship::load("crane-barge", None, &[]).unwrap();
        let (m, a) = super::super::build::build(&s.file).unwrap();
        assert!(m.beyond_range.is_some() && m.hull.nonlinear_range.is_some());
        let u0 = a.speed;
        for v_dash in [0.0, -0.2, -0.45] {
            let n_at = |r_dash: f64| {
                let mut y = m.straight(u0, 1.0);
                y[IV] = v_dash * u0;
                y[IU] = (1.0 - v_dash * v_dash).sqrt() * u0;
                y[IR] = r_dash * u0 / m.l;
                m.forces(&y).hull.2
            };
            let h = 1e-3;
            let slopes: Vec<f64> = (0..400).map(|k| 0.5 + k as f64 * h).map(|r| (n_at(r + h) - n_at(r)) / h).collect();
            let max_step = slopes.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
            let scale = slopes.iter().map(|s| s.abs()).fold(0.0, f64::max);
            // a kink would jump the slope by a finite amount in one sample; smooth, it moves by O(h)
            assert!(max_step < 0.02 * scale, "v' {v_dash}: slope step {max_step:e} against {scale:e}");
        }
    }

    /// Beyond the measured range, by hand: nothing inside it; in pure yaw past r'_max the
    /// cross-flow growth −½ρ C_D d (r|r| − r_e|r_e|) L⁴/32 (Y = 0 on an even keel); past v'_max
    /// in pure sway −½ρ C_D L d (v|v| − v_e|v_e|), v_e = v'_max U.
    #[test]
    fn beyond_range_by_hand() {
        let cf = CrossFlow { l: 100.0, t_aft: 6.0, t_fore: 6.0, cd_aft: 1.5, cd_fore: 1.5 };
        let (rho, l) = (1025.0, 100.0);
        let mut hull = HullPolynomial::new(0.0);
        hull.nonlinear_range = Some((0.4, 0.7));
        let speed = 2.0;
        let edge = |v: f64, r: f64| hull.held(v / speed, r);
        // inside: r' = 0.5, v' = −0.3
        assert_eq!(beyond_range(&cf, rho, l, (-0.6, 0.01), (speed, 0.5), edge(-0.6, 0.5)), (0.0, 0.0));
        // pure yaw at r' = 1.2: r = 0.024, r_e = 0.7·2/100 = 0.014
        let (r, re) = (1.2 * speed / l, 0.7 * speed / l);
        let (y, n) = beyond_range(&cf, rho, l, (0.0, r), (speed, 1.2), edge(0.0, 1.2));
        let hand = -0.5 * rho * 1.5 * 6.0 * (r * r - re * re) * l.powi(4) / 32.0;
        assert!(y.abs() < 1e-6 && (n - hand).abs() < 1e-9 * hand.abs(), "{y} {n} vs {hand}");
        // pure sway at v' = −0.6 (U = 2): v = −1.2, v_e = −0.8
        let (y, n) = beyond_range(&cf, rho, l, (-1.2, 0.0), (speed, 0.0), edge(-1.2, 0.0));
        let hand = -0.5 * rho * 1.5 * l * 6.0 * (-1.44 + 0.64);
        assert!((y - hand).abs() < 1e-9 * hand.abs() && n.abs() < 1e-6, "{y} vs {hand}");
        assert!(y > 0.0, "the drag opposes a sway to port (v < 0)");
    }

    /// The equations of motion at one state against a hand solution: u̇ from the surge
    /// equation, (v̇_m, ṙ) by Cramer's rule on the 2×2 sway-yaw system (physics.md section 2).
    #[test]
    fn equations_of_motion_by_hand() {
        let s = crate::ship::load("kvlcc2-l7", None, &[]).unwrap();
        let (m, _) = super::super::build::build(&s.file).unwrap();
        let mut y = m.straight(1.0, 11.0);
        y[IV] = -0.08;
        y[IR] = 0.04;
        y[IDELTA] = 0.3;
        y[IPSI] = 0.5;
        let c = Controls { delta_rate: 0.1, ..Controls::default() };
        let mut dy = [0.0; N_STATE];
        m.rhs(&y, &c, &mut dy);
        let (fx, fy, fn_) = m.forces(&y).total;
        let (u, v, r, ms) = (y[IU], y[IV], y[IR], m.mass);
        let u_dot = (fx + (ms + m.m_y) * v * r + m.x_g * ms * r * r) / (ms + m.m_x);
        let (a11, a12, a21, a22) = (ms + m.m_y, m.x_g * ms, m.x_g * ms, m.i_zg + m.x_g * m.x_g * ms + m.j_z);
        let (b1, b2) = (fy - (ms + m.m_x) * u * r, fn_ - m.x_g * ms * u * r);
        let det = a11 * a22 - a12 * a21;
        let v_dot = (b1 * a22 - a12 * b2) / det;
        let r_dot = (a11 * b2 - a21 * b1) / det;
        assert!((dy[IU] - u_dot).abs() < 1e-12);
        assert!((dy[IV] - v_dot).abs() < 1e-12);
        assert!((dy[IR] - r_dot).abs() < 1e-12);
        assert!((dy[IX] - (u * 0.5f64.cos() - v * 0.5f64.sin())).abs() < 1e-12);
        assert!((dy[IY] - (u * 0.5f64.sin() + v * 0.5f64.cos())).abs() < 1e-12);
        assert_eq!(dy[IPSI], r);
        assert_eq!(dy[IDELTA], 0.1);
        assert!((dy[IS] - (u * u + v * v).sqrt()).abs() < 1e-15);
        // the force sum is hull + propeller + rudder, nothing else
        let f = m.forces(&y);
        assert!((f.total.0 - (f.hull.0 + f.propeller.0 + f.rudder.0)).abs() < 1e-12);
        assert!((f.total.2 - (f.hull.2 + f.propeller.2 + f.rudder.2)).abs() < 1e-12);
    }
}
