//! Verification of the core against the targets in docs/validation.md:
//! KVLCC2 L7 cross-code numbers, mirror symmetry, equilibrium, convergence, divergence.

use steerage::manoeuvre::{Manoeuvre, Run, RunOptions, simulate};
use steerage::metrics::Metric;
use steerage::metrics::{self, Metrics};
use steerage::model::Model;
use steerage::model::build::{Approach, build};
use steerage::ship;

fn l7(sets: &[&str]) -> (Model, Approach) {
    let sets: Vec<String> = sets.iter().map(std::string::ToString::to_string).collect();
    let s = ship::load("kvlcc2-l7", None, &sets).expect("bundled ship loads");
    build(&s.file).expect("bundled ship builds")
}

/// The cross-code condition: u0 = 1.1725 m/s, equilibrium rps, wake of Inoue et al. 1981 eq. 5,
/// rudder rate 15.68 °/s.
fn cross_code(m: &str, rate: f64, rtol: Option<f64>) -> (Run, Metrics) {
    let (model, app) = l7(&["propeller.0.wake_model=inoue1981"]);
    let mut o = RunOptions { speed: Some(1.1725), rudder_rate_deg_s: Some(rate), ..RunOptions::default() };
    if let Some(r) = rtol {
        o.rtol = r;
    }
    let run = simulate(&model, &app, Manoeuvre::parse(m).unwrap(), &o).expect("runs");
    let mt = metrics::compute(&run);
    (run, mt)
}

fn within(name: &str, got: f64, target: f64, tol: f64) {
    assert!((got - target).abs() <= tol, "{name}: got {got:.4}, target {target} ± {tol}");
}

#[test]
fn equilibrium_rps_is_the_published_11_786() {
    let (run, _) = cross_code("turn:35", 15.68, None);
    within("rps", run.conditions.rps, 11.786, 5e-4);
}

#[test]
fn kvlcc2_l7_turn35_starboard_matches_cross_code_targets() {
    let (run, m) = cross_code("turn:35", 15.68, None);
    within("advance/L", m.get(Metric::AdvanceL).unwrap(), 3.114, 0.01);
    within("transfer/L", m.get(Metric::TransferL).unwrap(), 1.326, 0.01);
    within("tactical diameter/L", m.get(Metric::TacticalDiameterL).unwrap(), 3.082, 0.01);
    // U/U0 at t = 200 s, from the recorded series
    let s = &run.series;
    let i = s.t_s.iter().position(|&t| (t - 200.0).abs() < 1e-6).expect("a sample at t = 200 s");
    let u = (s.u_m_s[i].powi(2) + s.v_m_s[i].powi(2)).sqrt() / 1.1725;
    within("U/U0 at 200 s", u, 0.372, 0.005);
}

#[test]
fn kvlcc2_l7_turn35_step_rudder_matches_cross_code_targets() {
    let (_, m) = cross_code("turn:35", f64::INFINITY, None);
    within("advance/L", m.get(Metric::AdvanceL).unwrap(), 2.952, 0.01);
    within("tactical diameter/L", m.get(Metric::TacticalDiameterL).unwrap(), 3.077, 0.01);
}

#[test]
fn kvlcc2_l7_zigzag10_starboard_matches_cross_code_targets() {
    let (_, m) = cross_code("zigzag:10/10", 15.68, None);
    within("first overshoot", m.get(Metric::FirstOvershootDeg).unwrap(), 5.01, 0.1);
    within("second overshoot", m.get(Metric::SecondOvershootDeg).unwrap(), 13.49, 0.2);
}

/// Physical validation: Yasukawa & Yoshimura 2015 Fig. 13, free-running L7 model, 35°
/// starboard turn reaches about 3.3 L forward and 3.45 L across (±0.15 L read off a figure).
/// With the standard's own wake model (mmg2015) at the approach speed of the file.
///
/// The MMG prediction (identical here to the peer code, see the cross-code tests) reaches
/// 3.15 L forward and 3.18 L across: 0.15 L and 0.27 L (5% and 8%) short of the figure.
/// That is the model's error against the experiment, not a numerical one; the tolerance is
/// the figure's ±0.15 L plus 0.15 L for the model, stated here rather than tuned away.
#[test]
fn kvlcc2_l7_turn35_against_free_running_model_test() {
    let (model, app) = l7(&[]);
    let run = simulate(&model, &app, Manoeuvre::Turn { delta_deg: 35.0 }, &RunOptions::default()).unwrap();
    let s = &run.series;
    let max_x = s.x_m.iter().cloned().fold(f64::MIN, f64::max) / 7.0;
    let max_y = s.y_m.iter().cloned().fold(f64::MIN, f64::max) / 7.0;
    eprintln!("free-running comparison: forward {max_x:.3} L (exp. ~3.3), across {max_y:.3} L (exp. ~3.45)");
    within("max forward reach/L", max_x, 3.3, 0.15 + 0.15);
    within("max lateral reach/L", max_y, 3.45, 0.15 + 0.15);
}

/// Halving the tolerance changes the advance by < 1e-4 L and overshoots by < 0.01°
/// (physics.md section 10); the default is also within those bounds of a tight reference.
#[test]
fn converged_at_the_default_tolerance() {
    let d = steerage::manoeuvre::DEFAULT_RTOL;
    for rtol in [d, d / 2.0] {
        let (_, a) = cross_code("turn:35", 15.68, Some(rtol));
        let (_, b) = cross_code("turn:35", 15.68, Some(1e-11));
        for k in ["advance_l", "transfer_l", "tactical_diameter_l"] {
            let (x, y) = (a.get_key(k).unwrap(), b.get_key(k).unwrap());
            assert!((x - y).abs() < 1e-4, "{k} at rtol {rtol}: {x} vs reference {y}");
        }
        let (_, a) = cross_code("zigzag:10/10", 15.68, Some(rtol));
        let (_, b) = cross_code("zigzag:10/10", 15.68, Some(1e-11));
        for k in ["first_overshoot_deg", "second_overshoot_deg", "third_overshoot_deg"] {
            let (x, y) = (a.get_key(k).unwrap(), b.get_key(k).unwrap());
            assert!((x - y).abs() < 0.01, "{k} at rtol {rtol}: {x} vs reference {y}");
        }
    }
    let (_, a) = cross_code("turn:35", 15.68, Some(d));
    let (_, h) = cross_code("turn:35", 15.68, Some(d / 2.0));
    assert!((a.get(Metric::AdvanceL).unwrap() - h.get(Metric::AdvanceL).unwrap()).abs() < 1e-4);
}

/// With γ_R and the wake's C_2 made side-independent, a port manoeuvre is the mirror image of
/// the starboard one to 1e-9.
#[test]
fn mirror_symmetry_when_side_dependence_is_removed() {
    let (model, app) = l7(&["rudder.0.gamma_r_plus=0.395", "propeller.0.c2_plus=1.1"]);
    let o = RunOptions { dt: Some(1.0), ..RunOptions::default() };
    for (s, p) in [("turn:35", "turn:-35"), ("zigzag:10/10", "zigzag:-10/10"), ("zigzag:20/20", "zigzag:-20/20")] {
        let a = simulate(&model, &app, Manoeuvre::parse(s).unwrap(), &o).unwrap();
        let b = simulate(&model, &app, Manoeuvre::parse(p).unwrap(), &o).unwrap();
        let (ma, mb) = (metrics::compute(&a), metrics::compute(&b));
        for ((k, x), (_, y)) in ma.values.iter().zip(&mb.values) {
            assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "{s} vs {p}: {k} {x} vs {y}");
        }
        assert_eq!(a.series.len(), b.series.len());
        for i in 0..a.series.len() {
            let tol = 1e-9 * 7.0;
            assert!((a.series.x_m[i] - b.series.x_m[i]).abs() < tol);
            assert!((a.series.y_m[i] + b.series.y_m[i]).abs() < tol, "y mirrored at {i}");
            assert!((a.series.psi_deg[i] + b.series.psi_deg[i]).abs() < 1e-9);
            assert!((a.series.delta_deg[i] + b.series.delta_deg[i]).abs() < 1e-9);
        }
    }
    // and with the standard's asymmetric γ_R the two sides do differ
    let (model, app) = l7(&[]);
    let a = metrics::compute(&simulate(&model, &app, Manoeuvre::parse("turn:35").unwrap(), &o).unwrap());
    let b = metrics::compute(&simulate(&model, &app, Manoeuvre::parse("turn:-35").unwrap(), &o).unwrap());
    assert!((a.get(Metric::AdvanceL).unwrap() - b.get(Metric::AdvanceL).unwrap()).abs() > 1e-3);
}

/// A straight run at the equilibrium rps keeps U0 within 1e-6 relative for 200 s.
#[test]
fn straight_run_holds_the_approach_speed() {
    for id in ["kvlcc2-l7", "kvlcc2"] {
        let s = ship::load(id, None, &[]).unwrap();
        let (model, app) = build(&s.file).unwrap();
        let o = RunOptions { duration: Some(200.0), dt: Some(1.0), ..RunOptions::default() };
        let run = simulate(&model, &app, Manoeuvre::Straight, &o).unwrap();
        assert!(run.t_end >= 200.0);
        for u in run.series.speed() {
            assert!((u / app.speed - 1.0).abs() < 1e-6, "{id}: U = {u}");
        }
        for y in &run.series.y_m {
            assert!(y.abs() < 1e-9);
        }
    }
}

/// A run that leaves the model's validity stops with an error naming the time and state.
#[test]
fn divergence_is_an_error_with_time_and_state() {
    let (model, app) = l7(&["hull.derivatives.n_r=0.5"]);
    let e = simulate(&model, &app, Manoeuvre::Turn { delta_deg: 35.0 }, &RunOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(e.state.is_some());
    assert!(msg.contains("simulation stopped at t = ") && msg.contains("u = "), "{msg}");
}

#[test]
fn every_manoeuvre_of_the_contract_runs_or_says_why_not() {
    let (model, app) = l7(&[]);
    let o = RunOptions::default();
    for m in [
        "turn:35",
        "turn:-20",
        "turn:10",
        "zigzag:10/10",
        "zigzag:-20/20",
        "zigzag:5/15",
        "spiral",
        "reverse-spiral",
        "course-change:15/7/30",
        "course-change:-15/7/45",
        "pullout:35",
        "straight",
    ] {
        let run = simulate(&model, &app, Manoeuvre::parse(m).unwrap(), &o).unwrap_or_else(|e| panic!("{m}: {e}"));
        let mt = metrics::compute(&run);
        assert!(!mt.values.is_empty(), "{m} has metrics");
        assert!(mt.values.iter().all(|(_, v)| v.is_finite()), "{m}: {:?}", mt.values);
    }
    let stop = metrics::compute(&simulate(&model, &app, Manoeuvre::Stop, &o).unwrap());
    assert!(stop.get(Metric::TrackReachL).unwrap() > 1.0);
    let e = simulate(&model, &app, Manoeuvre::Turn { delta_deg: 40.0 }, &o).unwrap_err();
    assert!(e.to_string().contains("maximum is 35"));
}

/// Initial turning: track distance when the heading has changed 10° after a 10° order.
#[test]
fn initial_turning_is_path_distance_at_10_degrees() {
    let (model, app) = l7(&[]);
    let run = simulate(&model, &app, Manoeuvre::Turn { delta_deg: 10.0 }, &RunOptions::default()).unwrap();
    let m = metrics::compute(&run);
    let it = m.get(Metric::InitialTurningL).unwrap();
    // between the straight-line distance to the 10° point and U0·t
    let mk = run
        .marks
        .iter()
        .find(|k| matches!(k.kind, steerage::manoeuvre::MarkKind::Heading { change_deg } if change_deg == 10.0))
        .unwrap();
    let chord = (mk.state[0].powi(2) + mk.state[1].powi(2)).sqrt() / 7.0;
    assert!(it >= chord && it <= 1.1725 * mk.t / 7.0 + 1e-9, "{it} {chord}");
}

#[test]
fn spiral_of_kvlcc2_shows_the_known_small_instability_loop() {
    let (model, app) = l7(&[]);
    let o = RunOptions { record: false, ..RunOptions::default() };
    let d = metrics::compute(&simulate(&model, &app, Manoeuvre::Spiral, &o).unwrap());
    let r = metrics::compute(&simulate(&model, &app, Manoeuvre::ReverseSpiral, &o).unwrap());
    // KVLCC2 is slightly course unstable: a small loop (< 2°) in both tests
    for m in [&d, &r] {
        let w = m.get(Metric::LoopWidthDeg).unwrap();
        assert!(w > 0.05 && w < 2.0, "loop width {w}");
        assert!(m.get(Metric::LoopHeightRDash).unwrap() > 0.0);
        assert!(m.points.len() > 10);
    }
    // the direct spiral's steady r' at ±25° agrees with the reverse spiral's steady turns
    let p25 = d.points[0];
    let rev = r.points.iter().min_by(|a, b| (a.delta_deg - 25.0).abs().total_cmp(&(b.delta_deg - 25.0).abs())).unwrap();
    assert!((p25.r_dash - rev.r_dash).abs() < 0.03, "{p25:?} vs {rev:?}");
}

/// KVLCC2 full scale crash stop (issue 4): track reach between 8 and 20 L, finite; the
/// propeller passes through n = 0 with way on and the ship through u = 0 without a division
/// by zero; head reach ≤ track reach; time to stop of the order of ten minutes.
#[test]
fn kvlcc2_full_scale_stop() {
    let s = ship::load("kvlcc2", None, &[]).unwrap();
    let (model, app) = build(&s.file).unwrap();
    let run = simulate(&model, &app, Manoeuvre::Stop, &RunOptions::default()).unwrap();
    let m = metrics::compute(&run);
    let tr = m.get(Metric::TrackReachL).unwrap();
    let hr = m.get(Metric::HeadReachL).unwrap();
    assert!(tr > 8.0 && tr < 20.0, "track reach {tr} L");
    // equal on a straight stop up to the integration tolerance (ṡ = |u| is not smooth at u = 0)
    assert!(hr <= tr * (1.0 + 1e-5) && hr > 0.0, "{hr} {tr}");
    let t = m.get(Metric::StoppingTimeS).unwrap();
    assert!(t > 300.0 && t < 1800.0, "{t} s");
    // the shaft reversed: from +n0 through 0 to −0.7 n0, every sample finite
    let n = &run.series.rps;
    assert!(n.first().unwrap() > &0.0 && n.iter().any(|x| *x < 0.0));
    assert!(run.series.u_m_s.iter().chain(&run.series.x_m).all(|v| v.is_finite()));
    assert!(run.final_state[steerage::model::dynamics::IU].abs() < 1e-6 * app.speed, "ends at u = 0");
    // converged: halving the tolerance, and a tight reference, change the track reach and
    // the lateral deviation (the astern side force turns the ship) by < 1e-4 L
    let ld = m.get(Metric::LateralDeviationSignedL).unwrap();
    assert!(ld > 0.05, "a right-handed screw astern swings the bow to starboard: {ld} L");
    for rtol in [steerage::manoeuvre::DEFAULT_RTOL / 2.0, 1e-11] {
        let o = RunOptions { rtol, ..RunOptions::default() };
        let r = metrics::compute(&simulate(&model, &app, Manoeuvre::Stop, &o).unwrap());
        let d = (r.get(Metric::TrackReachL).unwrap() - tr).abs();
        assert!(d < 1e-4, "track reach at rtol {rtol}: off by {d} L");
        let d = (r.get(Metric::LateralDeviationSignedL).unwrap() - ld).abs();
        assert!(d < 1e-4, "lateral deviation at rtol {rtol}: off by {d} L");
    }
}
