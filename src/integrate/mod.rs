//! Dormand-Prince 5(4) with dense output and event location (physics.md section 10).
//!
//! Dormand & Prince (1980), "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math.
//! 6:19-26; the step-size control and the 4th-order continuous extension are those of
//! Hairer, Nørsett & Wanner, "Solving ODEs I" (2nd ed.), section II.4-II.6 (DOPRI5).
//! Fixed-size arrays throughout: no heap allocation per step.

/// Butcher tableau of DOPRI5.
mod tableau {
    pub const C2: f64 = 1.0 / 5.0;
    pub const C3: f64 = 3.0 / 10.0;
    pub const C4: f64 = 4.0 / 5.0;
    pub const C5: f64 = 8.0 / 9.0;
    pub const A21: f64 = 1.0 / 5.0;
    pub const A31: f64 = 3.0 / 40.0;
    pub const A32: f64 = 9.0 / 40.0;
    pub const A41: f64 = 44.0 / 45.0;
    pub const A42: f64 = -56.0 / 15.0;
    pub const A43: f64 = 32.0 / 9.0;
    pub const A51: f64 = 19372.0 / 6561.0;
    pub const A52: f64 = -25360.0 / 2187.0;
    pub const A53: f64 = 64448.0 / 6561.0;
    pub const A54: f64 = -212.0 / 729.0;
    pub const A61: f64 = 9017.0 / 3168.0;
    pub const A62: f64 = -355.0 / 33.0;
    pub const A63: f64 = 46732.0 / 5247.0;
    pub const A64: f64 = 49.0 / 176.0;
    pub const A65: f64 = -5103.0 / 18656.0;
    pub const A71: f64 = 35.0 / 384.0;
    pub const A73: f64 = 500.0 / 1113.0;
    pub const A74: f64 = 125.0 / 192.0;
    pub const A75: f64 = -2187.0 / 6784.0;
    pub const A76: f64 = 11.0 / 84.0;
    /// Error estimate coefficients (5th minus 4th order).
    pub const E1: f64 = 71.0 / 57600.0;
    pub const E3: f64 = -71.0 / 16695.0;
    pub const E4: f64 = 71.0 / 1920.0;
    pub const E5: f64 = -17253.0 / 339200.0;
    pub const E6: f64 = 22.0 / 525.0;
    pub const E7: f64 = -1.0 / 40.0;
    /// Dense output coefficients (Hairer's DOPRI5 `contd5`).
    pub const D1: f64 = -12715105075.0 / 11282082432.0;
    pub const D3: f64 = 87487479700.0 / 32700410799.0;
    pub const D4: f64 = -10690763975.0 / 1880347072.0;
    pub const D5: f64 = 701980252875.0 / 199316789632.0;
    pub const D6: f64 = -1453857185.0 / 822651844.0;
    pub const D7: f64 = 69997945.0 / 29380423.0;
}
use tableau::*;

/// One accepted step, from which its continuous extension can be built: what `on_step`
/// sees. Nothing is computed for it until [`DenseStep::interpolant`] or [`DenseStep::at`] is
/// called, so a step nobody samples costs no dense-output work.
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<'a, const N: usize> {
    pub t0: f64,
    pub h: f64,
    y0: &'a [f64; N],
    y1: &'a [f64; N],
    /// k1, k3, k4, k5, k6, k7 (k2 has no weight in the extension).
    k: [&'a [f64; N]; 6],
}

impl<const N: usize> DenseStep<'_, N> {
    /// The continuous extension of the step (Hairer's DOPRI5 `contd5` coefficients).
    pub fn interpolant(&self) -> Interpolant<N> {
        let (h, y0, y1) = (self.h, self.y0, self.y1);
        let [k1, k3, k4, k5, k6, k7] = self.k;
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let ydiff = y1[i] - y0[i];
            let bspl = h * k1[i] - ydiff;
            r[0][i] = y0[i];
            r[1][i] = ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - h * k7[i] - bspl;
            r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        Interpolant { t0: self.t0, h, inv_h: 1.0 / h, r }
    }

    /// The state at time t (t0 ≤ t ≤ t0 + h), 4th-order accurate (builds the interpolant:
    /// for several times, build it once with [`DenseStep::interpolant`]).
    pub fn at(&self, t: f64) -> [f64; N] {
        self.interpolant().at(t)
    }

    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }
}

/// The continuous extension of one accepted step, valid on [t0, t0 + h].
#[derive(Debug, Clone, Copy)]
pub struct Interpolant<const N: usize> {
    pub t0: f64,
    pub h: f64,
    /// 1/h: θ = (t − t0)/h by a multiplication (a root search calls `at` a dozen times).
    inv_h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> Interpolant<N> {
    /// The state at time t (t0 ≤ t ≤ t0 + h), 4th-order accurate.
    #[inline]
    pub fn at(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) * self.inv_h;
        let th1 = 1.0 - th;
        let mut y = [0.0; N];
        for i in 0..N {
            y[i] = self.r[0][i] + th * (self.r[1][i] + th1 * (self.r[2][i] + th * (self.r[3][i] + th1 * self.r[4][i])));
        }
        y
    }
}

/// Why `advance` returned.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Outcome {
    /// The end time was reached exactly.
    Reached,
    /// Event function `index` changed sign; the state is just past the root.
    Event { index: usize },
    /// A passive event (`index`), already handled by [`Events::passive`], ended the run; the
    /// state is just past its root.
    Finished { index: usize },
}

/// The event functions of a run, and what a located crossing does.
///
/// An *active* event changes the problem (a rudder order): `advance` returns at its root and
/// the next step starts there. A *passive* event only records something (a heading milestone,
/// a yaw extremum): it is located on the step's dense output in the same way, handled there,
/// and the step goes on unchanged, so marking it costs no right-hand-side evaluation and does
/// not restart the trajectory from the interpolated state.
pub trait Events<const N: usize, const M: usize> {
    /// The event functions at (t, y); a sign change of any is an event.
    fn values(&self, t: f64, y: &[f64; N]) -> [f64; M];
    /// Event `index` crossed; (t, y) is just past its root. `None`: an active event
    /// (`advance_with` returns [`Outcome::Event`] there, the caller handles it).
    /// `Some(stop)`: passive, handled here; `stop` ends the run there ([`Outcome::Finished`]),
    /// otherwise the step goes on and the event functions are read again (they may have
    /// changed).
    fn passive(&mut self, _index: usize, _t: f64, _y: &[f64; N]) -> Option<bool> {
        None
    }
}

/// Event functions given as a closure: every event is active.
struct Active<'a, G>(&'a G);

impl<const N: usize, const M: usize, G: Fn(f64, &[f64; N]) -> [f64; M]> Events<N, M> for Active<'_, G> {
    #[inline]
    fn values(&self, t: f64, y: &[f64; N]) -> [f64; M] {
        (self.0)(t, y)
    }
}

/// Why the integration could not continue.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FailureKind<E> {
    #[error("step size underflow (h = {h:.3e} s)")]
    StepUnderflow { h: f64 },
    #[error("the state became non-finite")]
    NonFinite,
    /// The work budget ([`Dopri5::max_evals`]) ran out.
    #[error("the run used its budget of {limit} right-hand-side evaluations")]
    EvalBudget { limit: u64 },
    /// The observer (`on_step`) stopped the run.
    #[error(transparent)]
    Stopped(E),
}

/// The integration could not continue at time `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure<E> {
    pub t: f64,
    pub kind: FailureKind<E>,
}

/// Adaptive DOPRI5 stepper. Keeps the step-size suggestion and the count of RHS evaluations
/// across calls so a manoeuvre can be integrated segment by segment (between events).
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: [f64; N],
    /// Largest step allowed.
    pub h_max: f64,
    /// Next step to try.
    pub h: f64,
    /// Number of right-hand side evaluations so far.
    pub evals: u64,
    /// Number of accepted steps so far.
    pub steps: u64,
    /// The most right-hand-side evaluations allowed (across calls): the work budget.
    pub max_evals: u64,
}

impl<const N: usize> Dopri5<N> {
    pub fn new(rtol: f64, atol: [f64; N], h_max: f64, h0: f64) -> Self {
        Dopri5 { rtol, atol, h_max, h: h0.min(h_max), evals: 0, steps: 0, max_evals: u64::MAX }
    }

    /// Integrate from (t, y) to `t_end`, or to the first sign change of any event function
    /// `events(t, y)[k]`, whichever comes first. `on_step(dense, t_stop, y_stop)` is called for
    /// every accepted (part of a) step; returning Err(e) stops the run with
    /// [`FailureKind::Stopped`]`(e)`.
    /// On return (t, y) hold the end (or just-past-event) point.
    pub fn advance<F, G, O, E, const M: usize>(
        &mut self,
        f: &mut F,
        t: &mut f64,
        y: &mut [f64; N],
        t_end: f64,
        events: &G,
        on_step: &mut O,
    ) -> Result<Outcome, Failure<E>>
    where
        F: FnMut(f64, &[f64; N], &mut [f64; N]),
        G: Fn(f64, &[f64; N]) -> [f64; M],
        O: FnMut(&DenseStep<N>, f64, &[f64; N]) -> Result<(), E>,
    {
        self.advance_with(f, t, y, t_end, &mut Active(events), on_step)
    }

    /// [`Dopri5::advance`] with event functions that may be passive ([`Events`]).
    pub fn advance_with<F, V, O, E, const M: usize>(
        &mut self,
        f: &mut F,
        t: &mut f64,
        y: &mut [f64; N],
        t_end: f64,
        events: &mut V,
        on_step: &mut O,
    ) -> Result<Outcome, Failure<E>>
    where
        F: FnMut(f64, &[f64; N], &mut [f64; N]),
        V: Events<N, M>,
        O: FnMut(&DenseStep<N>, f64, &[f64; N]) -> Result<(), E>,
    {
        if *t >= t_end {
            return Ok(Outcome::Reached);
        }
        let mut k1 = [0.0; N];
        f(*t, y, &mut k1);
        self.evals += 1;
        let mut g_prev = events.values(*t, y);
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) =
            ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut yt = [0.0; N];
        let mut y_new = [0.0; N];
        let mut rejected_last = false;
        loop {
            let remaining = t_end - *t;
            let mut h = self.h.min(self.h_max);
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            if !(h > 1e-14 * t.abs().max(1.0)) {
                return Err(Failure { t: *t, kind: FailureKind::StepUnderflow { h } });
            }
            if self.evals >= self.max_evals {
                return Err(Failure { t: *t, kind: FailureKind::EvalBudget { limit: self.max_evals } });
            }
            let t0 = *t;
            for i in 0..N {
                yt[i] = y[i] + h * A21 * k1[i];
            }
            f(t0 + C2 * h, &yt, &mut k2);
            // each stage adds its newest slope last, as (h a_ij) k_j: the next evaluation then
            // waits on one multiplication and one addition, not a whole sum
            for i in 0..N {
                yt[i] = (y[i] + h * (A31 * k1[i])) + (h * A32) * k2[i];
            }
            f(t0 + C3 * h, &yt, &mut k3);
            for i in 0..N {
                yt[i] = (y[i] + h * (A41 * k1[i] + A42 * k2[i])) + (h * A43) * k3[i];
            }
            f(t0 + C4 * h, &yt, &mut k4);
            for i in 0..N {
                yt[i] = (y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i])) + (h * A54) * k4[i];
            }
            f(t0 + C5 * h, &yt, &mut k5);
            for i in 0..N {
                yt[i] = (y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i])) + (h * A65) * k5[i];
            }
            f(t0 + h, &yt, &mut k6);
            for i in 0..N {
                y_new[i] = (y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i])) + (h * A76) * k6[i];
            }
            f(t0 + h, &y_new, &mut k7);
            self.evals += 6;

            // scaled errors first (a loop without a carried sum, which vectorises), then the sum
            let mut scaled = [0.0; N];
            for i in 0..N {
                let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
                let sc = self.atol[i] + self.rtol * y[i].abs().max(y_new[i].abs());
                scaled[i] = e / sc;
            }
            // the mean square err² in a short chain of additions (the next step waits on it);
            // err^−1/5 taken as (err²)^−1/10, and err > 1 as err² > 1: no square root at all
            let err2 = sum_sq(&scaled) * (1.0 / N as f64);
            if !err2.is_finite() {
                // a non-finite trial state: retry smaller, give up if it persists
                self.h = h * 0.1;
                rejected_last = true;
                continue;
            }
            // (err²)^−1/10 as exp(−ln(err²)/10): the C library's pow takes longer than its log
            // and exp together, and the next step waits on it
            let fac = (0.9 * (-0.1 * err2.ln()).exp()).clamp(0.2, if rejected_last { 1.0 } else { 10.0 });
            if err2 > 1.0 {
                self.h = h * fac.min(1.0);
                rejected_last = true;
                continue;
            }
            rejected_last = false;
            self.steps += 1;
            if !last {
                self.h = h * fac;
            }
            let t1 = if last { t_end } else { t0 + h };
            let mut g_new = events.values(t1, &y_new);
            let dense = DenseStep { t0, h, y0: &*y, y1: &y_new, k: [&k1, &k3, &k4, &k5, &k6, &k7] };
            // the events in the step, earliest first: passive ones are handled and the search
            // goes on after them; an active one (or a passive one that ends the run) ends it
            let mut t_lo = t0;
            while let Some((k, tb, yb)) =
                first_event(&dense, (t_lo, t1), &|tt, s| events.values(tt, s), &g_prev, &g_new)
            {
                let outcome = match events.passive(k, tb, &yb) {
                    Some(false) => {
                        t_lo = tb;
                        g_prev = events.values(tb, &yb);
                        g_new = events.values(t1, &y_new);
                        continue;
                    }
                    Some(true) => Outcome::Finished { index: k },
                    None => Outcome::Event { index: k },
                };
                on_step(&dense, tb, &yb).map_err(|e| Failure { t: tb, kind: FailureKind::Stopped(e) })?;
                *t = tb;
                *y = yb;
                return Ok(outcome);
            }
            on_step(&dense, t1, &y_new).map_err(|e| Failure { t: t1, kind: FailureKind::Stopped(e) })?;
            *t = t1;
            *y = y_new;
            if y.iter().any(|v| !v.is_finite()) {
                return Err(Failure { t: *t, kind: FailureKind::NonFinite });
            }
            if last {
                return Ok(Outcome::Reached);
            }
            k1 = k7;
            g_prev = g_new;
        }
    }
}

/// Σ q² in four interleaved partial sums, added pairwise at the end: the same sum as a plain
/// loop to rounding, with a dependency chain of ⌈N/4⌉ + 2 additions instead of N.
#[inline]
fn sum_sq<const N: usize>(q: &[f64; N]) -> f64 {
    let mut acc = [0.0; 4];
    for (i, x) in q.iter().enumerate() {
        acc[i % 4] += x * x;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// A sign change from `a` to `b` (a root strictly after the start).
#[inline]
fn crossed(a: f64, b: f64) -> bool {
    (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)
}

/// The earliest event function that changed sign in [t_lo, t1] within the step (the dense
/// output is built only when one did): its index, and the far end of the bracket around its
/// root with the state there.
fn first_event<const N: usize, const M: usize, G>(
    dense: &DenseStep<'_, N>,
    (t_lo, t1): (f64, f64),
    events: &G,
    g_prev: &[f64; M],
    g_new: &[f64; M],
) -> Option<(usize, f64, [f64; N])>
where
    G: Fn(f64, &[f64; N]) -> [f64; M],
{
    if !(0..M).any(|k| crossed(g_prev[k], g_new[k])) {
        return None;
    }
    let ip = dense.interpolant();
    let mut first: Option<(usize, f64, f64)> = None;
    for k in 0..M {
        if crossed(g_prev[k], g_new[k]) {
            let (ta, tb) = locate((t_lo, g_prev[k]), (t1, g_new[k]), |tt| events(tt, &ip.at(tt))[k]);
            if first.is_none_or(|(_, a, _)| ta < a) {
                first = Some((k, ta, tb));
            }
        }
    }
    // at the step's end the state is the step's own (the crossing was seen there: the dense
    // output at t1 may differ by rounding and lie on the near side, where the event would fire
    // again from the same instant)
    first.map(|(k, _, tb)| (k, tb, if tb == t1 { *dense.y1 } else { ip.at(tb) }))
}

/// Bracket the root of g between (ta, g(ta)) and (tb, g(tb)) of opposite signs by the Illinois
/// method on the dense output; returns the final bracket (the root lies in it, g(tb) is on the
/// far side of the crossing: the value given, if tb never moved).
fn locate((mut ta, mut ga): (f64, f64), (mut tb, mut gb): (f64, f64), g: impl Fn(f64) -> f64) -> (f64, f64) {
    if gb == 0.0 {
        // the far end is the root itself (a function exactly 0 at the step's end)
        return (tb, tb);
    }
    let tol = 1e-13 * tb.abs().max(1.0);
    let mut side = 0;
    for _ in 0..100 {
        if tb - ta <= tol {
            break;
        }
        let mut tm = (ta * gb - tb * ga) / (gb - ga);
        if !(tm > ta && tm < tb) {
            tm = 0.5 * (ta + tb);
        }
        let gm = g(tm);
        if gm == 0.0 {
            // the root itself, on the far side by `crossed`'s count (from 0 nothing has crossed):
            // the secant from there would only return to it, and bisection crawl up to it
            return (tm, tm);
        }
        if crossed(ga, gm) {
            tb = tm;
            gb = gm;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            ta = tm;
            ga = gm;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    (ta, tb)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator y'' = −y: 5th-order solution, dense output and event at y = 0.
    #[test]
    fn oscillator_accuracy_dense_output_and_events() {
        let mut s = Dopri5::<2>::new(1e-10, [1e-12; 2], 1.0, 0.01);
        let mut f = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = -y[0];
        };
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let mut max_dense_err: f64 = 0.0;
        let mut on_step = |d: &DenseStep<2>, t1: f64, _y: &[f64; 2]| {
            let ip = d.interpolant();
            for k in 1..4 {
                let tt = d.t0 + (t1 - d.t0) * k as f64 / 4.0;
                max_dense_err = max_dense_err.max((ip.at(tt)[0] - tt.cos()).abs());
            }
            Ok::<(), ()>(())
        };
        // event: y crosses 0 (first at π/2)
        let out = s.advance(&mut f, &mut t, &mut y, 10.0, &|_t, y: &[f64; 2]| [y[0]], &mut on_step).unwrap();
        assert_eq!(out, Outcome::Event { index: 0 });
        assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{t}");
        let out = s.advance(&mut f, &mut t, &mut y, 10.0, &|_t, _y: &[f64; 2]| [1.0], &mut on_step).unwrap();
        assert_eq!(out, Outcome::Reached);
        assert_eq!(t, 10.0);
        assert!((y[0] - 10f64.cos()).abs() < 1e-8 && (y[1] + 10f64.sin()).abs() < 1e-8);
        assert!(max_dense_err < 1e-7, "{max_dense_err}");
    }

    /// Passive events: y = cos t passing the levels 0.99, 0.98, …, 0.01 in turn (each mark moves
    /// the event function to the next level, so one step holds several) is marked at every
    /// level, at no evaluation and with the same trajectory as a run without events; a mark
    /// that asks to stop ends the run there.
    #[test]
    fn passive_events_mark_without_restarting() {
        struct Levels {
            marks: Vec<f64>,
            stop_at: usize,
        }
        fn level(k: usize) -> f64 {
            0.99 - 0.01 * k as f64
        }
        impl Events<2, 1> for Levels {
            fn values(&self, _t: f64, y: &[f64; 2]) -> [f64; 1] {
                [if self.marks.len() < 99 { y[0] - level(self.marks.len()) } else { 1.0 }]
            }
            fn passive(&mut self, _k: usize, t: f64, _y: &[f64; 2]) -> Option<bool> {
                self.marks.push(t);
                Some(self.marks.len() == self.stop_at)
            }
        }
        fn f(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
        let stepper = || Dopri5::<2>::new(1e-9, [1e-11; 2], 10.0, 0.01);
        let run = |events: &mut Levels| {
            let mut s = stepper();
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let mut ends = vec![];
            let mut on_step = |_: &DenseStep<2>, t1: f64, _: &[f64; 2]| {
                ends.push(t1);
                Ok::<(), ()>(())
            };
            let out = s.advance_with(&mut f, &mut t, &mut y, 10.0, events, &mut on_step).unwrap();
            (out, t, y, s.evals, ends)
        };
        let mut all = Levels { marks: vec![], stop_at: usize::MAX };
        let (out, t, y_marked, evals_marked, ends) = run(&mut all);
        assert_eq!((out, t), (Outcome::Reached, 10.0));
        // the same run with event functions that never change sign
        let mut s = stepper();
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        s.advance(&mut f, &mut t, &mut y, 10.0, &|_, _: &[f64; 2]| [1.0], &mut |_, _, _| Ok::<(), ()>(())).unwrap();
        assert_eq!((s.evals, y), (evals_marked, y_marked), "marking costs nothing and changes nothing");
        assert_eq!(all.marks.len(), 99);
        let most = ends.windows(2).map(|w| all.marks.iter().filter(|&&m| m > w[0] && m <= w[1]).count()).max();
        assert!(most >= Some(3), "{most:?} marks at most in a step");
        for (k, m) in all.marks.iter().enumerate() {
            let exact = level(k).acos();
            assert!((m - exact).abs() < 1e-7, "level {}: {m} vs {exact}", level(k));
        }
        let mut some = Levels { marks: vec![], stop_at: 40 };
        let (out, t, y, _, _) = run(&mut some);
        assert_eq!(out, Outcome::Finished { index: 0 });
        assert!((t - level(39).acos()).abs() < 1e-7 && (y[0] - level(39)).abs() < 1e-7, "{t} {y:?}");
    }

    /// An event whose root is the step's end, with a passive handler that leaves its function
    /// as it is: marked once (the state there is the step's own, on the far side), not again
    /// from the same instant.
    #[test]
    fn a_root_at_the_step_end_fires_once() {
        fn grow(_t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = y[0];
        }
        let stepper = || Dopri5::<1>::new(1e-6, [1e-9; 1], 10.0, 0.01);
        // a step whose end value the dense output misses by rounding, on the near side
        let mut s = stepper();
        let (mut t, mut y) = (0.0, [1.0]);
        let mut near = None;
        s.advance(
            &mut grow,
            &mut t,
            &mut y,
            3.0,
            &|_, _: &[f64; 1]| [1.0],
            &mut |d: &DenseStep<1>, t1, y1: &[f64; 1]| {
                if near.is_none() && d.at(t1)[0] < y1[0] {
                    near = Some((t1, y1[0]));
                }
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        let (t1, c) = near.expect("a step end the dense output misses");
        struct Level {
            c: f64,
            marks: Vec<f64>,
        }
        impl Events<1, 1> for Level {
            fn values(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
                [y[0] - self.c]
            }
            fn passive(&mut self, _k: usize, t: f64, _y: &[f64; 1]) -> Option<bool> {
                self.marks.push(t);
                assert!(self.marks.len() < 10, "the same crossing again and again: {:?}", self.marks);
                Some(false)
            }
        }
        let mut level = Level { c, marks: vec![] };
        let mut s = stepper();
        let (mut t, mut y) = (0.0, [1.0]);
        let out = s.advance_with(&mut grow, &mut t, &mut y, 3.0, &mut level, &mut |_, _, _| Ok::<(), ()>(())).unwrap();
        assert_eq!((out, t), (Outcome::Reached, 3.0));
        assert_eq!(level.marks, vec![t1]);
    }

    /// An active and a passive event in one step, either first: the earlier is handled first;
    /// an active one ends `advance_with` at its root, a passive one before it is marked on the
    /// way, one after it is found by the next call.
    #[test]
    fn active_and_passive_events_in_one_step() {
        fn osc(_t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
        // cos t passes 0.5 at π/3 and 0.45 at acos 0.45: a step of h_max 1 holds both
        struct Two {
            passive_level: f64,
            active_level: f64,
            marks: Vec<f64>,
        }
        impl Events<2, 2> for Two {
            fn values(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
                let p = if self.marks.is_empty() { y[0] - self.passive_level } else { 1.0 };
                [p, y[0] - self.active_level]
            }
            fn passive(&mut self, k: usize, t: f64, _y: &[f64; 2]) -> Option<bool> {
                (k == 0).then(|| {
                    self.marks.push(t);
                    false
                })
            }
        }
        for (passive_level, active_level) in [(0.5, 0.45), (0.45, 0.5)] {
            let mut ev = Two { passive_level, active_level, marks: vec![] };
            let mut s = Dopri5::<2>::new(1e-3, [1e-3; 2], 1.0, 1.0);
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let mut starts = vec![];
            let mut step = |d: &DenseStep<2>, _: f64, _: &[f64; 2]| {
                starts.push(d.t0);
                Ok::<(), ()>(())
            };
            let out = s.advance_with(&mut osc, &mut t, &mut y, 3.0, &mut ev, &mut step).unwrap();
            assert_eq!(out, Outcome::Event { index: 1 });
            let (a, b) = (0.5f64.acos(), 0.45f64.acos());
            assert!(starts.last().is_some_and(|&t0| t0 < a) && !starts.iter().any(|&t0| t0 > a && t0 < b), "one step");
            assert!((t - active_level.acos()).abs() < 1e-3, "{t}");
            if passive_level > active_level {
                assert_eq!(ev.marks.len(), 1, "marked on the way");
            } else {
                assert!(ev.marks.is_empty(), "not yet: after the active root");
                let out =
                    s.advance_with(&mut osc, &mut t, &mut y, 3.0, &mut ev, &mut |_, _, _| Ok::<(), ()>(())).unwrap();
                assert_eq!((out, ev.marks.len()), (Outcome::Reached, 1));
            }
            assert!((ev.marks[0] - passive_level.acos()).abs() < 1e-3, "{:?}", ev.marks);
        }
    }

    /// Global error falls at 5th order when the tolerance is tightened.
    #[test]
    fn error_scales_with_tolerance() {
        let mut errs = vec![];
        for rtol in [1e-6, 1e-8] {
            let mut s = Dopri5::<1>::new(rtol, [rtol; 1], 10.0, 0.1);
            let (mut t, mut y) = (0.0, [1.0]);
            s.advance(
                &mut |_t, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -2.0 * y[0],
                &mut t,
                &mut y,
                3.0,
                &|_, _: &[f64; 1]| [1.0],
                &mut |_, _, _| Ok::<(), ()>(()),
            )
            .unwrap();
            errs.push((y[0] - (-6f64).exp()).abs());
        }
        assert!(errs[1] < errs[0] / 20.0, "{errs:?}");
    }

    #[test]
    fn blow_up_is_an_error_not_a_panic() {
        let mut s = Dopri5::<1>::new(1e-8, [1e-8; 1], 1.0, 0.1);
        let (mut t, mut y) = (0.0, [1.0]);
        let r = s.advance(
            &mut |_t, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = y[0] * y[0],
            &mut t,
            &mut y,
            2.0,
            &|_, _: &[f64; 1]| [1.0],
            &mut |_, _, _| Ok::<(), ()>(()),
        );
        assert!(r.is_err());
        assert!(t < 1.0 + 1e-6);
    }

    /// A root the secant lands on exactly ends the search there: g = t − 1.5 is linear, so the
    /// first secant point is the root with g = 0. Before, the bracket's far end moved to it and
    /// bisection crawled up from the near side for some 40 more evaluations (a 200 s turn spent
    /// 126 in its eight milestones).
    #[test]
    fn an_exact_root_ends_the_search() {
        let calls = std::cell::Cell::new(0);
        let (ta, tb) = locate((0.0, -1.5), (4.0, 2.5), |t| {
            calls.set(calls.get() + 1);
            t - 1.5
        });
        assert_eq!((ta, tb), (1.5, 1.5));
        assert_eq!(calls.get(), 1);
        // and a root at the bracket's far end, given: no evaluation at all
        assert_eq!(
            locate((0.0, -1.5), (1.5, 0.0), |t| {
                calls.set(calls.get() + 1);
                t - 1.5
            }),
            (1.5, 1.5)
        );
        assert_eq!(calls.get(), 1);
    }

    /// The error norm's interleaved sum is the plain sum to rounding.
    #[test]
    fn sum_of_squares_by_hand() {
        let q: [f64; 7] = [1.0, -2.0, 3.0, 0.5, -0.25, 4.0, 1e-3];
        let plain: f64 = q.iter().map(|x| x * x).sum();
        assert!((sum_sq(&q) - plain).abs() <= 1e-15 * plain);
        assert_eq!(sum_sq(&[0.0; 0]), 0.0);
        assert_eq!(sum_sq(&[3.0]), 9.0);
    }
}
