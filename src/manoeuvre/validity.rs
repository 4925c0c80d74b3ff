//! Where the manoeuvring model stops being valid: a run that leaves this region ends with
//! the reason ([`Invalid`]).

use super::error::Invalid;
use crate::model::State;
use crate::model::dynamics::{IPHI, IR, IU, IV};

/// The MMG model is valid for ahead motion at finite speed (physics.md section 10). A
/// stopping run (`stopping`) is followed down to zero ahead speed, where it ends.
pub(crate) fn check_validity(y: &State, u0: f64, l: f64, stopping: bool) -> Result<(), Invalid> {
    if y.iter().any(|v| !v.is_finite()) {
        return Err(Invalid::Diverged);
    }
    let speed = (y[IU] * y[IU] + y[IV] * y[IV]).sqrt();
    // a stop ends at sternway, any other run at a standstill
    if stopping {
        if y[IU] < -0.05 * u0 {
            return Err(Invalid::Sternway);
        }
    } else if speed < 0.01 * u0 {
        return Err(Invalid::SpeedLow { speed });
    }
    if speed > 3.0 * u0 {
        return Err(Invalid::SpeedHigh { speed });
    }
    if stopping {
        // r′ = rL/U grows without bound as a stopping ship's U falls, so the stop is held to
        // its yaw rate in the approach's units, rL/U0 (the bundled ships' stops reach
        // |r|L/U0 ≤ 0.052)
        let r_u0 = y[IR] * l / u0;
        if r_u0.abs() > MAX_R_DASH {
            return Err(Invalid::StopSpin { r_l_over_u0: r_u0.abs() });
        }
    } else if y[IU] <= 0.0 {
        return Err(Invalid::Sideways);
    }
    if y[IPHI].abs() > MAX_HEEL_DEG.to_radians() {
        return Err(Invalid::Capsize { heel_deg: y[IPHI].to_degrees() });
    }
    if !stopping {
        let r_dash = y[IR] * l / speed;
        if r_dash.abs() > MAX_R_DASH {
            return Err(Invalid::YawRate { r_dash: r_dash.abs() });
        }
    }
    Ok(())
}

/// Heel beyond which the run stops (the linear GZ = GM sin φ is meaningless there).
pub const MAX_HEEL_DEG: f64 = 45.0;

/// Largest non-dimensional yaw rate the model is taken to be valid for.
pub const MAX_R_DASH: f64 = 4.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manoeuvre::{Manoeuvre, RunOptions, SimErrorKind, simulate};
    use crate::model::dynamics::N_STATE;

    fn state(u: f64, v: f64, r: f64) -> State {
        let mut y = [0.0; N_STATE];
        (y[IU], y[IV], y[IR]) = (u, v, r);
        y
    }

    /// A stop is held to |r| L/U0 and to 3 U0, not to r′ = rL/U, which has no bound as U → 0:
    /// L = 100 m, U0 = 10 m/s.
    #[test]
    fn a_stop_is_held_to_its_yaw_rate_at_the_approach_speed() {
        // the end of a stop: U = 0.05 m/s, r = 0.002 rad/s, r′ = 4 but rL/U0 = 0.02
        assert_eq!(check_validity(&state(0.05, 0.0, 0.002), 10.0, 100.0, true), Ok(()));
        // the same state in a turn is outside: its speed is under 1 % of the approach's
        assert_eq!(
            check_validity(&state(0.05, 0.0, 0.002), 10.0, 100.0, false),
            Err(Invalid::SpeedLow { speed: 0.05 })
        );
        // spinning: rL/U0 = 0.5 · 100 / 10 = 5
        assert_eq!(
            check_validity(&state(5.0, 0.0, 0.5), 10.0, 100.0, true),
            Err(Invalid::StopSpin { r_l_over_u0: 5.0 })
        );
        assert_eq!(check_validity(&state(31.0, 0.0, 0.0), 10.0, 100.0, true), Err(Invalid::SpeedHigh { speed: 31.0 }));
        assert_eq!(check_validity(&state(-0.6, 0.0, 0.0), 10.0, 100.0, true), Err(Invalid::Sternway));
        // heel is checked in a stop as in any run: 50° > 45°
        let mut heeled = state(5.0, 0.0, 0.0);
        heeled[IPHI] = 50f64.to_radians();
        assert!(matches!(check_validity(&heeled, 10.0, 100.0, true), Err(Invalid::Capsize { .. })));
    }

    /// A hull whose yaw damping turns over (N'_rrr = +2 on the KVLCC2 7 m, as a fitted cubic
    /// may beyond its data: N_H ∝ U² r′³ = r³L³/U grows as the stopping ship slows) spins up
    /// in its crash stop. It used to run on to v ≈ 4·10⁶ m/s and end in a step-size underflow at
    /// 71.9 s; it now ends where it leaves the model, with the reason.
    #[test]
    fn a_stop_that_spins_ends_at_the_model_s_edge() {
        let ship = crate::ship::load("kvlcc2-l7", None, &["hull.derivatives.n_rrr=2".to_string()]).unwrap();
        let (model, app) = crate::model::build::build(&ship.file).unwrap();
        let e = simulate(&model, &app, Manoeuvre::Stop, &RunOptions::default()).unwrap_err();
        let SimErrorKind::Invalid(Invalid::StopSpin { r_l_over_u0 }) = e.kind else {
            panic!("ended as {e}");
        };
        assert!(r_l_over_u0 > MAX_R_DASH && r_l_over_u0 < 5.0, "{r_l_over_u0}");
        let y = e.state.unwrap();
        assert!((y[IU] * y[IU] + y[IV] * y[IV]).sqrt() < 1.1725, "{y:?}");
    }
}
