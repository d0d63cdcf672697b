//! Explicit ODE integrators for model right-hand sides inside `fmi2DoStep`.
//!
//! A model keeps its continuous state in a fixed-size array `[f64; N]` and
//! supplies the right-hand side `f(t, x, dxdt)` as a closure that writes the
//! derivative into `dxdt`. Everything here is generic over `N` and over the
//! closure type, so each model gets its own monomorphised, allocation-free
//! copy (all temporaries are stack arrays).
//!
//! * [`rk4_step`], [`rk4_integrate`], [`rk4_integrate_checked`]: classic
//!   fourth-order Runge–Kutta with fixed step size (cheap and deterministic,
//!   the right choice for real-time models with a known time scale).
//! * [`Dopri5`]: adaptive Dormand–Prince 5(4) with error control, for models
//!   whose time scales vary; it remembers the last step size (and, on request,
//!   the first-same-as-last derivative) between communication steps.
//! * [`dopri5_fixed_step`]: one Dormand–Prince step with a given step size,
//!   without error control (used for order verification and available to
//!   models that want a fixed-step fifth-order method).
//!
//! Failures are reported as [`IntegrationError`]; the state is then left at
//! the last accepted (finite) point, whose time is
//! [`IntegrationError::t_reached`].

use std::fmt;

// ---------------------------------------------------------------------------
// Small array kernels
// ---------------------------------------------------------------------------

/// `out = x + h · Σ_j a_j k_j` (one Runge–Kutta stage argument or solution).
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn stage<const N: usize, const M: usize>(
    out: &mut [f64; N],
    x: &[f64; N],
    h: f64,
    a: [f64; M],
    k: [&[f64; N]; M],
) {
    for i in 0..N {
        let mut s = 0.0;
        for j in 0..M {
            s += a[j] * k[j][i];
        }
        out[i] = x[i] + h * s;
    }
}

#[inline(always)]
fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|a| a.is_finite())
}

#[inline(always)]
fn same_bits<const N: usize>(a: &[f64; N], b: &[f64; N]) -> bool {
    a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits())
}

// ---------------------------------------------------------------------------
// RK4
// ---------------------------------------------------------------------------

/// One classic RK4 step from `t` to `t_end` (= `t + h` up to rounding; the last
/// stage is evaluated at exactly `t_end`). Returns the new state.
#[inline(always)]
fn rk4_core<const N: usize, F>(f: &mut F, t: f64, t_end: f64, h: f64, x: &[f64; N]) -> [f64; N]
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut y = [0.0; N];
    let t_half = t + 0.5 * h;
    f(t, x, &mut k1);
    stage(&mut y, x, h, [0.5], [&k1]);
    f(t_half, &y, &mut k2);
    stage(&mut y, x, h, [0.5], [&k2]);
    f(t_half, &y, &mut k3);
    stage(&mut y, x, h, [1.0], [&k3]);
    f(t_end, &y, &mut k4);
    const S: f64 = 1.0 / 6.0;
    const D: f64 = 1.0 / 3.0;
    stage(&mut y, x, h, [S, D, D, S], [&k1, &k2, &k3, &k4]);
    y
}

/// One step of the classic fourth-order Runge–Kutta method from `t` to `t + h`.
///
/// `f(t, x, dxdt)` must write dx/dt at `(t, x)` into `dxdt`. Four evaluations
/// of `f`, no heap allocation. `h` may be negative (integration backwards).
#[inline]
pub fn rk4_step<const N: usize, F>(f: &mut F, t: f64, x: &mut [f64; N], h: f64)
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    *x = rk4_core(f, t, t + h, h, x);
}

/// Number of equal substeps needed to cover `[t0, t1]` with steps of at most
/// `max_step`: `ceil(|t1 − t0| / max_step · (1 − 1e-12))`, at least 1 unless
/// `t1 == t0`. The `1 − 1e-12` factor absorbs round-off, so that e.g. an
/// interval `0.04 − 0.03` with `max_step = 0.01` is one step, not two.
#[inline]
fn substep_count(t0: f64, t1: f64, max_step: f64) -> usize {
    let span = (t1 - t0).abs();
    if span == 0.0 {
        return 0;
    }
    // Round-off allowance: relative to the step, and to |t| because
    // `(t + h) - t` carries an error of a few ulps of t (at t = 256 s a
    // 0.01 s step is already off by more than 1e-12 relative).
    let slack = 1e-12 * max_step + 8.0 * f64::EPSILON * t0.abs().max(t1.abs());
    // Fast path (the usual FMU case, communication step <= max_step) without
    // a division; same criterion as below.
    if span <= max_step + slack {
        return 1;
    }
    let r = ((span - slack) / max_step).ceil();
    if r.is_finite() && r >= 1.0 {
        // `as` saturates for absurdly large ratios.
        r as usize
    } else {
        1
    }
}

/// The most substeps one call may take: a master asking for a step that
/// would need more (a huge communication step, a tiny solver step) gets an
/// error instead of a call that does not return for hours.
pub const MAX_SUBSTEPS: usize = 10_000_000;

/// Substeps of a fixed-step method with solver step `dt` over a communication
/// step `h`, as `(n, size)`: exactly `dt` when `h` is a whole multiple of it
/// within 1e-9 relative (so that a master's rounding of `t_{k+1} − t_k`,
/// e.g. `0.03 − 0.02 = 0.009999999999999998`, does not change the result),
/// otherwise the smallest number of equal substeps no longer than `dt`.
/// Refuses non-finite or non-positive sizes and more than [`MAX_SUBSTEPS`].
pub fn fixed_substeps(h: f64, dt: f64) -> Result<(usize, f64), IntegrationError> {
    if !(h.is_finite() && dt.is_finite()) || h <= 0.0 || dt <= 0.0 {
        return Err(IntegrationError::InvalidInput {
            t_reached: 0.0,
            reason: "step sizes must be finite and positive",
        });
    }
    let r = (h / dt).round();
    let (n, size) = if r >= 1.0 && (r * dt - h).abs() <= 1e-9 * h {
        (r, dt)
    } else {
        let n = (h / dt).ceil().max(1.0);
        (n, h / n)
    };
    if n > MAX_SUBSTEPS as f64 {
        return Err(IntegrationError::InvalidInput {
            t_reached: 0.0,
            reason: "the step needs more than MAX_SUBSTEPS (1e7) substeps",
        });
    }
    Ok((n as usize, size))
}

/// Integrates `x` from `t0` to `t1` with classic RK4 using `n` equal substeps,
/// `n = ceil((t1 − t0)/max_step · (1 − 1e-12))`, and returns `n`.
///
/// * `t1 == t0`: nothing is done, returns 0 (no evaluation of `f`).
/// * The round-off guard makes a communication step equal to `max_step` exactly
///   one substep (e.g. `t0 = 0.03, t1 = 0.04, max_step = 0.01` → 1).
/// * Substep start times are `t0 + i·h` with `h = (t1 − t0)/n`, never
///   accumulated, and the last substep ends at exactly `t1`.
/// * `t1 < t0` integrates backwards.
/// * A non-positive or NaN `max_step` means "no limit" (one substep); times
///   must be finite. Non-finite values are not detected: see
///   [`rk4_integrate_checked`].
#[inline]
pub fn rk4_integrate<const N: usize, F>(
    f: &mut F,
    t0: f64,
    t1: f64,
    x: &mut [f64; N],
    max_step: f64,
) -> usize
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let n = substep_count(t0, t1, max_step);
    if n == 0 {
        return 0;
    }
    if n == 1 {
        *x = rk4_core(f, t0, t1, t1 - t0, x);
        return 1;
    }
    let h = (t1 - t0) / n as f64;
    for i in 0..n {
        let t = t0 + i as f64 * h;
        let t_end = if i + 1 == n {
            t1
        } else {
            t0 + (i + 1) as f64 * h
        };
        *x = rk4_core(f, t, t_end, h, x);
    }
    n
}

/// Like [`rk4_integrate`], but validates its arguments and checks every
/// substep for non-finite values.
///
/// Returns the number of substeps on success. If a substep produces a NaN or
/// infinite state (which is what a NaN/∞ derivative leads to), `x` is left at
/// the last finite substep and
/// `Err(IntegrationError::NonFinite { t_reached, .. })` reports its time.
/// Non-finite `t0`/`t1` or a non-positive/NaN `max_step` give
/// [`IntegrationError::InvalidInput`]; a non-finite initial state gives
/// `NonFinite` with `t_reached = t0`.
#[inline]
pub fn rk4_integrate_checked<const N: usize, F>(
    f: &mut F,
    t0: f64,
    t1: f64,
    x: &mut [f64; N],
    max_step: f64,
) -> Result<usize, IntegrationError>
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    if !t0.is_finite() || !t1.is_finite() {
        return Err(IntegrationError::InvalidInput {
            t_reached: t0,
            reason: "start and end time must be finite",
        });
    }
    if max_step.is_nan() || max_step <= 0.0 {
        return Err(IntegrationError::InvalidInput {
            t_reached: t0,
            reason: "max_step must be positive",
        });
    }
    let n = substep_count(t0, t1, max_step);
    if n == 0 {
        return Ok(0);
    }
    if n > MAX_SUBSTEPS {
        return Err(IntegrationError::InvalidInput {
            t_reached: t0,
            reason: "the step needs more than MAX_SUBSTEPS (1e7) substeps",
        });
    }
    if !all_finite(x) {
        return Err(IntegrationError::NonFinite {
            t_reached: t0,
            t_attempted: t0,
            h: 0.0,
        });
    }
    let h = (t1 - t0) / n as f64;
    for i in 0..n {
        let t = t0 + i as f64 * h;
        let t_end = if i + 1 == n {
            t1
        } else {
            t0 + (i + 1) as f64 * h
        };
        let y = rk4_core(f, t, t_end, h, x);
        if !all_finite(&y) {
            return Err(IntegrationError::NonFinite {
                t_reached: t,
                t_attempted: t_end,
                h: h.abs(),
            });
        }
        *x = y;
    }
    Ok(n)
}

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

/// Why an integration stopped early.
///
/// In every case the state passed to the integrator holds the last accepted
/// (finite) state, which belongs to time [`t_reached`](Self::t_reached).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntegrationError {
    /// A NaN or infinity appeared in the state or in a derivative.
    NonFinite {
        /// Time of the last accepted state (the state left in `x`).
        t_reached: f64,
        /// End time of the step in which the non-finite value appeared
        /// (equal to `t_reached` if the initial state or derivative was bad).
        t_attempted: f64,
        /// Magnitude of the step that failed (0 if no step was attempted).
        h: f64,
    },
    /// The step size the error controller asked for fell below the minimum.
    StepSizeTooSmall {
        /// Time of the last accepted state.
        t_reached: f64,
        /// Magnitude of the step size that was requested.
        h: f64,
        /// Effective minimum: `max(options.h_min, 16·ε·|t|)`.
        h_min: f64,
        /// Relative tolerance in force.
        rtol: f64,
        /// Absolute tolerance in force.
        atol: f64,
        /// Scaled error norm of the last rejected step (> 1).
        error_norm: f64,
    },
    /// More than `max_steps` steps (accepted plus rejected) were needed.
    TooManySteps {
        /// Time of the last accepted state.
        t_reached: f64,
        /// Magnitude of the step size when the limit was hit.
        h: f64,
        /// The step limit.
        max_steps: usize,
        /// Relative tolerance in force.
        rtol: f64,
        /// Absolute tolerance in force.
        atol: f64,
    },
    /// Arguments or options are invalid (non-finite times, bad tolerances...).
    InvalidInput {
        /// Start time of the call (the state is unchanged).
        t_reached: f64,
        /// What is wrong.
        reason: &'static str,
    },
}

impl IntegrationError {
    /// Time of the state left in `x` (the last accepted state).
    pub fn t_reached(&self) -> f64 {
        match *self {
            IntegrationError::NonFinite { t_reached, .. }
            | IntegrationError::StepSizeTooSmall { t_reached, .. }
            | IntegrationError::TooManySteps { t_reached, .. }
            | IntegrationError::InvalidInput { t_reached, .. } => t_reached,
        }
    }
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, fmt: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            IntegrationError::NonFinite {
                t_reached,
                t_attempted,
                h,
            } => write!(
                fmt,
                "non-finite value (NaN or infinity) in state or derivative in the step \
                 from t = {t_reached} to t = {t_attempted} (h = {h:e}); state left at t = {t_reached}"
            ),
            IntegrationError::StepSizeTooSmall {
                t_reached,
                h,
                h_min,
                rtol,
                atol,
                error_norm,
            } => write!(
                fmt,
                "step size h = {h:e} fell below the minimum {h_min:e} at t = {t_reached} \
                 (rtol = {rtol:e}, atol = {atol:e}, last error norm {error_norm:e}); \
                 the solution may blow up or be too stiff; state left at t = {t_reached}"
            ),
            IntegrationError::TooManySteps {
                t_reached,
                h,
                max_steps,
                rtol,
                atol,
            } => write!(
                fmt,
                "more than {max_steps} integration steps needed; stopped at t = {t_reached} \
                 with h = {h:e} (rtol = {rtol:e}, atol = {atol:e})"
            ),
            IntegrationError::InvalidInput { t_reached, reason } => {
                write!(fmt, "invalid integrator input at t = {t_reached}: {reason}")
            }
        }
    }
}

impl std::error::Error for IntegrationError {}

// ---------------------------------------------------------------------------
// Dormand–Prince 5(4)
// ---------------------------------------------------------------------------

// Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner, DOPRI5).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Difference between the 5th- and the embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Step-size controller constants (Hairer's DOPRI5 defaults, growth limited to 5).
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;
/// Lund stabilisation (PI control) exponent.
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;

/// One Dormand–Prince step from `(t, x)` with derivative `k1 = f(t, x)` and
/// signed step `h`; stages 6 and 7 are evaluated at exactly `t_end`.
/// Writes the 5th-order solution, its derivative (FSAL) and the embedded
/// error estimate `x5 − x4`. Six evaluations of `f`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn dp5_core<const N: usize, F>(
    f: &mut F,
    t: f64,
    t_end: f64,
    h: f64,
    x: &[f64; N],
    k1: &[f64; N],
    x_new: &mut [f64; N],
    k7: &mut [f64; N],
    err: &mut [f64; N],
) where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut y = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut k5 = [0.0; N];
    let mut k6 = [0.0; N];
    stage(&mut y, x, h, [A21], [k1]);
    f(t + C2 * h, &y, &mut k2);
    stage(&mut y, x, h, [A31, A32], [k1, &k2]);
    f(t + C3 * h, &y, &mut k3);
    stage(&mut y, x, h, [A41, A42, A43], [k1, &k2, &k3]);
    f(t + C4 * h, &y, &mut k4);
    stage(&mut y, x, h, [A51, A52, A53, A54], [k1, &k2, &k3, &k4]);
    f(t + C5 * h, &y, &mut k5);
    stage(
        &mut y,
        x,
        h,
        [A61, A62, A63, A64, A65],
        [k1, &k2, &k3, &k4, &k5],
    );
    f(t_end, &y, &mut k6);
    stage(
        x_new,
        x,
        h,
        [A71, A73, A74, A75, A76],
        [k1, &k3, &k4, &k5, &k6],
    );
    f(t_end, x_new, k7);
    stage(
        err,
        &[0.0; N],
        h,
        [E1, E3, E4, E5, E6, E7],
        [k1, &k3, &k4, &k5, &k6, k7],
    );
}

/// One Dormand–Prince 5(4) step of fixed size `h` from `(t, x)`, without error
/// control: `x` becomes the 5th-order solution at `t + h`, and the embedded
/// error estimate (5th- minus 4th-order solution, a local error estimate of
/// order h⁵) is returned. Seven evaluations of `f`.
#[inline]
pub fn dopri5_fixed_step<const N: usize, F>(f: &mut F, t: f64, x: &mut [f64; N], h: f64) -> [f64; N]
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let mut k1 = [0.0; N];
    let mut k7 = [0.0; N];
    let mut x_new = [0.0; N];
    let mut err = [0.0; N];
    f(t, x, &mut k1);
    dp5_core(f, t, t + h, h, x, &k1, &mut x_new, &mut k7, &mut err);
    *x = x_new;
    err
}

/// Options of the adaptive [`Dopri5`] integrator.
///
/// A step is accepted when the RMS norm of the embedded error estimate, each
/// component scaled by `atol + rtol·max(|x_i|, |x_new_i|)`, is at most 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance (≥ 0). Default `1e-8`.
    pub rtol: f64,
    /// Absolute tolerance (≥ 0; `rtol` and `atol` must not both be 0).
    /// Default `1e-10`.
    pub atol: f64,
    /// Step size for the very first step; `None` (default) uses Hairer's
    /// starting-step heuristic (one extra evaluation of `f`). Ignored when a
    /// step size from a previous call is known.
    pub h_initial: Option<f64>,
    /// Minimum step size; the controller giving a smaller one is an error
    /// ([`IntegrationError::StepSizeTooSmall`]). A floor of `16·ε·|t|` (below
    /// which `t + h` no longer moves reliably) always applies. Default `0`.
    /// The final step clipped to land on `t1` may be smaller.
    pub h_min: f64,
    /// Maximum step size. Default `+∞`.
    pub h_max: f64,
    /// Maximum number of steps (accepted + rejected) per `integrate` call.
    /// Default `100_000`.
    pub max_steps: usize,
    /// Safety factor of the step-size controller, in (0, 1]. Default `0.9`.
    pub safety: f64,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Dopri5Options {
            rtol: 1e-8,
            atol: 1e-10,
            h_initial: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            safety: 0.9,
        }
    }
}

impl Dopri5Options {
    fn validate(&self) -> Result<(), &'static str> {
        if !(self.rtol >= 0.0 && self.rtol.is_finite()) {
            return Err("rtol must be finite and non-negative");
        }
        if !(self.atol >= 0.0 && self.atol.is_finite()) {
            return Err("atol must be finite and non-negative");
        }
        if self.rtol == 0.0 && self.atol == 0.0 {
            return Err("rtol and atol must not both be zero");
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return Err("safety factor must be in (0, 1]");
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return Err("h_max must be positive");
        }
        if !(self.h_min >= 0.0 && self.h_min.is_finite()) {
            return Err("h_min must be finite and non-negative");
        }
        if self.h_min > self.h_max {
            return Err("h_min must not exceed h_max");
        }
        if let Some(h) = self.h_initial {
            if !(h > 0.0 && h.is_finite()) {
                return Err("h_initial must be finite and positive");
            }
        }
        Ok(())
    }
}

/// Counters of one [`Dopri5::integrate`] call.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dopri5Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (error too large, retried with a smaller step).
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
}

/// Adaptive Dormand–Prince 5(4) integrator (the method of MATLAB's `ode45`
/// and Hairer's DOPRI5) with PI step-size control, for `N` states.
///
/// Keep one instance per model: it remembers the last accepted step size, so
/// successive communication steps continue with the step size the controller
/// had found instead of starting over. Call [`reset`](Self::reset) when the
/// state is set from outside (e.g. `fmi2SetReal` on a state, `fmi2SetFMUstate`,
/// `fmi2Reset`).
///
/// The derivative at the end of a call (first-same-as-last) is also stored,
/// but reused by the next call only if enabled with
/// [`set_reuse_derivative`](Self::set_reuse_derivative) *and* the next call
/// starts at bitwise the same `t0` and `x`. It is off by default, because in
/// co-simulation the right-hand side usually depends on inputs that the master
/// changes between steps, which makes the stored derivative stale.
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    options: Dopri5Options,
    h_last: Option<f64>,
    reuse_derivative: bool,
    fsal_valid: bool,
    fsal_t: f64,
    fsal_x: [f64; N],
    fsal_k: [f64; N],
}

impl<const N: usize> Default for Dopri5<N> {
    fn default() -> Self {
        Self::new(Dopri5Options::default())
    }
}

impl<const N: usize> Dopri5<N> {
    /// Creates an integrator with the given options and no step-size history.
    pub fn new(options: Dopri5Options) -> Self {
        Dopri5 {
            options,
            h_last: None,
            reuse_derivative: false,
            fsal_valid: false,
            fsal_t: 0.0,
            fsal_x: [0.0; N],
            fsal_k: [0.0; N],
        }
    }

    /// The options in force.
    pub fn options(&self) -> &Dopri5Options {
        &self.options
    }

    /// Replaces the options (the step-size history is kept).
    pub fn set_options(&mut self, options: Dopri5Options) {
        self.options = options;
    }

    /// Step size the next call will start with, if one is known.
    pub fn last_step_size(&self) -> Option<f64> {
        self.h_last
    }

    /// Enables or disables reusing the end derivative of one call as the start
    /// derivative of the next (saves one evaluation per call). Only enable it
    /// if the right-hand side does not change between calls (no inputs or
    /// parameters changed), or call
    /// [`invalidate_derivative`](Self::invalidate_derivative) whenever it does.
    pub fn set_reuse_derivative(&mut self, on: bool) {
        self.reuse_derivative = on;
    }

    /// Forgets the stored derivative but keeps the step size (use when inputs
    /// or parameters of the right-hand side changed).
    pub fn invalidate_derivative(&mut self) {
        self.fsal_valid = false;
    }

    /// Forgets the step size and the stored derivative; the next call starts
    /// like the first one.
    pub fn reset(&mut self) {
        self.h_last = None;
        self.fsal_valid = false;
    }

    /// Integrates `x` from `t0` to `t1` (either direction), landing exactly on
    /// `t1` (the last step is clipped, or stretched by at most 1 %).
    ///
    /// On error, `x` holds the last accepted state and the error's
    /// [`t_reached`](IntegrationError::t_reached) its time. After
    /// [`IntegrationError::TooManySteps`] the integrator can continue from
    /// there with another call.
    #[inline]
    pub fn integrate<F>(
        &mut self,
        f: &mut F,
        t0: f64,
        t1: f64,
        x: &mut [f64; N],
    ) -> Result<Dopri5Stats, IntegrationError>
    where
        F: FnMut(f64, &[f64; N], &mut [f64; N]),
    {
        let o = self.options;
        let mut stats = Dopri5Stats::default();
        if let Err(reason) = o.validate() {
            return Err(IntegrationError::InvalidInput {
                t_reached: t0,
                reason,
            });
        }
        if !t0.is_finite() || !t1.is_finite() {
            return Err(IntegrationError::InvalidInput {
                t_reached: t0,
                reason: "start and end time must be finite",
            });
        }
        if t1 == t0 || N == 0 {
            return Ok(stats);
        }
        let non_finite_at_start = IntegrationError::NonFinite {
            t_reached: t0,
            t_attempted: t0,
            h: 0.0,
        };
        if !all_finite(x) {
            self.reset();
            return Err(non_finite_at_start);
        }
        let dir = if t1 > t0 { 1.0 } else { -1.0 };

        // Derivative at the start.
        let mut k1 = [0.0; N];
        if self.reuse_derivative
            && self.fsal_valid
            && self.fsal_t.to_bits() == t0.to_bits()
            && same_bits(&self.fsal_x, x)
        {
            k1 = self.fsal_k;
        } else {
            f(t0, x, &mut k1);
            stats.evaluations += 1;
        }
        self.fsal_valid = false;
        if !all_finite(&k1) {
            self.reset();
            return Err(non_finite_at_start);
        }

        let mut h = match self.h_last.or(o.h_initial) {
            Some(h) => h,
            None => {
                stats.evaluations += 1;
                initial_step(f, t0, x, &k1, dir, (t1 - t0).abs(), &o)
            }
        }
        .min(o.h_max);

        let mut t = t0;
        let mut x_new = [0.0; N];
        let mut k7 = [0.0; N];
        let mut e = [0.0; N];
        let mut fac_old = 1e-4_f64;
        let mut last_rejected = false;
        let mut err_norm = 0.0;
        let mut attempts = 0usize;
        loop {
            if attempts >= o.max_steps {
                // State and derivative at t are consistent: allow continuing.
                self.h_last = Some(h);
                self.fsal_valid = true;
                self.fsal_t = t;
                self.fsal_x = *x;
                self.fsal_k = k1;
                return Err(IntegrationError::TooManySteps {
                    t_reached: t,
                    h,
                    max_steps: o.max_steps,
                    rtol: o.rtol,
                    atol: o.atol,
                });
            }
            let remaining = (t1 - t).abs();
            let clipped = h * 1.01 >= remaining;
            let h_min_eff = o
                .h_min
                .max(16.0 * f64::EPSILON * t.abs())
                .max(f64::MIN_POSITIVE);
            if !clipped && h < h_min_eff {
                self.reset();
                return Err(IntegrationError::StepSizeTooSmall {
                    t_reached: t,
                    h,
                    h_min: h_min_eff,
                    rtol: o.rtol,
                    atol: o.atol,
                    error_norm: err_norm,
                });
            }
            let (h_step, t_end) = if clipped {
                (remaining, t1)
            } else {
                (h, t + dir * h)
            };
            attempts += 1;
            dp5_core(
                f,
                t,
                t_end,
                dir * h_step,
                x,
                &k1,
                &mut x_new,
                &mut k7,
                &mut e,
            );
            stats.evaluations += 6;
            if !(all_finite(&x_new) && all_finite(&k7) && all_finite(&e)) {
                self.reset();
                return Err(IntegrationError::NonFinite {
                    t_reached: t,
                    t_attempted: t_end,
                    h: h_step,
                });
            }
            err_norm = error_norm(&e, x, &x_new, o.rtol, o.atol);
            let fac11 = err_norm.powf(EXPO1);
            if err_norm <= 1.0 {
                // Accepted: PI controller, growth limited to [FAC_MIN, FAC_MAX].
                let fac =
                    (fac11 / fac_old.powf(BETA) / o.safety).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = h_step / fac;
                if last_rejected {
                    h_new = h_new.min(h_step);
                }
                fac_old = err_norm.max(1e-4);
                last_rejected = false;
                stats.accepted += 1;
                *x = x_new;
                k1 = k7;
                t = t_end;
                if clipped {
                    // A clipped final step says little about the step size the
                    // solution allows: unless it asks to shrink, keep the
                    // (larger) step that was planned before clipping.
                    let h_keep = if h_new >= h_step { h_new.max(h) } else { h_new };
                    self.h_last = Some(h_keep.min(o.h_max));
                    self.fsal_valid = true;
                    self.fsal_t = t1;
                    self.fsal_x = *x;
                    self.fsal_k = k1;
                    return Ok(stats);
                }
                h = h_new.min(o.h_max);
            } else {
                // Rejected: shrink (never grow) and retry.
                h = h_step / (fac11 / o.safety).min(1.0 / FAC_MIN);
                last_rejected = true;
                stats.rejected += 1;
            }
        }
    }
}

/// RMS norm of `e`, component `i` scaled by `atol + rtol·max(|x_i|, |x_new_i|)`.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn error_norm<const N: usize>(
    e: &[f64; N],
    x: &[f64; N],
    x_new: &[f64; N],
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sc = (atol + rtol * x[i].abs().max(x_new[i].abs())).max(f64::MIN_POSITIVE);
        let r = e[i] / sc;
        s += r * r;
    }
    (s / N as f64).sqrt()
}

/// Starting step size (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.4, and
/// `HINIT` in DOPRI5): with the scaled norms d0 = ‖x0‖, d1 = ‖f0‖,
/// h0 = 0.01·d0/d1 (1e-6 if either is tiny); one explicit Euler step of h0
/// gives d2 = ‖f(t0+h0, x0+h0·f0) − f0‖/h0; then
/// h = min(100·h0, (0.01/max(d1, d2))^(1/5), h_max). One evaluation of `f`.
fn initial_step<const N: usize, F>(
    f: &mut F,
    t0: f64,
    x0: &[f64; N],
    f0: &[f64; N],
    dir: f64,
    span: f64,
    o: &Dopri5Options,
) -> f64
where
    F: FnMut(f64, &[f64; N], &mut [f64; N]),
{
    let rms = |v: &dyn Fn(usize) -> f64| -> f64 {
        let mut s = 0.0;
        for (i, xi) in x0.iter().enumerate() {
            let sc = (o.atol + o.rtol * xi.abs()).max(f64::MIN_POSITIVE);
            let r = v(i) / sc;
            s += r * r;
        }
        (s / N as f64).sqrt()
    };
    let d0 = rms(&|i| x0[i]);
    let d1 = rms(&|i| f0[i]);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(o.h_max).min(span);
    let mut y = [0.0; N];
    stage(&mut y, x0, dir * h0, [1.0], [f0]);
    let mut f1 = [0.0; N];
    f(t0 + dir * h0, &y, &mut f1);
    let d2 = rms(&|i| f1[i] - f0[i]) / h0;
    // `max` ignores a NaN d2; a non-finite f1 is caught by the first step.
    let der = d1.max(d2);
    let h1 = if der <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / der).powf(0.2)
    };
    let h = (100.0 * h0).min(h1).min(o.h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        h0
    }
}

// ---------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------

#[cfg(test)]
mod tests {

    #[test]
    fn fixed_substeps_use_the_solver_step_for_multiples_and_refuse_absurd_ones() {
        assert_eq!(fixed_substeps(0.01, 0.01).unwrap(), (1, 0.01));
        assert_eq!(fixed_substeps(0.1, 0.01).unwrap(), (10, 0.01));
        assert_eq!(fixed_substeps(0.03 - 0.02, 0.01).unwrap(), (1, 0.01));
        assert_eq!(fixed_substeps(0.005, 0.01).unwrap(), (1, 0.005));
        assert_eq!(fixed_substeps(0.015, 0.01).unwrap(), (2, 0.0075));
        assert!(fixed_substeps(1e10, 0.01).is_err());
        assert!(fixed_substeps(0.01, 1e-300).is_err());
        assert!(fixed_substeps(0.0, 0.01).is_err() && fixed_substeps(f64::NAN, 0.01).is_err());
        let mut f = |_t: f64, _x: &[f64; 1], dx: &mut [f64; 1]| dx[0] = 0.0;
        assert!(rk4_integrate_checked(&mut f, 0.0, 0.01, &mut [1.0], 1e-300).is_err());
    }

    #[test]
    fn one_substep_per_step_late_in_a_long_run() {
        // Communication points t0 + n·h as a master computes them: the span
        // (t1 − t0) carries round-off of a few ulps of t, which must not split
        // the step in two (seen at t ≥ 256 s with h = max_step = 0.01).
        for n in [0u64, 1, 25_600, 25_601, 100_000, 999_999, 10_000_000] {
            let t0 = n as f64 * 0.01;
            let t1 = (n + 1) as f64 * 0.01;
            assert_eq!(
                substep_count(t0, t1, 0.01),
                1,
                "n = {n}, span = {:e}",
                t1 - t0
            );
            assert_eq!(substep_count(t0, t0 + 0.02, 0.01), 2, "n = {n}");
            assert_eq!(substep_count(t0, t0 + 0.0101, 0.01), 2, "n = {n}");
        }
    }
    use super::*;

    // ----- test problems with exact solutions -------------------------------

    /// A test problem `x' = rhs(t, x)`, `x(t0) = exact(t0)`, on `[t0, t1]`.
    struct Problem<const N: usize> {
        name: &'static str,
        t0: f64,
        t1: f64,
        rhs: fn(f64, &[f64; N], &mut [f64; N]),
        exact: fn(f64) -> [f64; N],
        /// Conserved quantity, if any (checked like the solution).
        invariant: Option<fn(&[f64; N]) -> f64>,
        /// Step size for the fixed-step methods.
        h: f64,
        /// Error tolerance for RK4 with step `h`.
        tol_rk4: f64,
        /// Error tolerance for fixed-step DP5 with step `h`.
        tol_dp5_fixed: f64,
        /// Error tolerance for adaptive DP5 with `ADAPTIVE_RTOL`.
        tol_dp5: f64,
    }

    const LAMBDA: f64 = 1.3;
    const OMEGA: f64 = 2.0;
    const STIFF: f64 = -50.0;
    const LOG_R: f64 = 1.5;
    const LOG_K: f64 = 10.0;
    const LOG_Y0: f64 = 0.5;

    fn decay() -> Problem<1> {
        Problem {
            name: "exponential decay y' = -1.3 y",
            t0: 0.0,
            t1: 3.0,
            rhs: |_, x, d| d[0] = -LAMBDA * x[0],
            exact: |t| [(-LAMBDA * t).exp()],
            invariant: None,
            h: 0.05,
            tol_rk4: 1e-7,
            tol_dp5_fixed: 1e-9,
            tol_dp5: 1e-9,
        }
    }

    fn oscillator() -> Problem<2> {
        Problem {
            name: "harmonic oscillator x'' = -4 x",
            t0: 0.0,
            t1: 10.0,
            rhs: |_, x, d| {
                d[0] = x[1];
                d[1] = -OMEGA * OMEGA * x[0];
            },
            exact: |t| [(OMEGA * t).cos(), -OMEGA * (OMEGA * t).sin()],
            invariant: Some(|x| 0.5 * x[1] * x[1] + 0.5 * OMEGA * OMEGA * x[0] * x[0]),
            h: 0.02,
            tol_rk4: 1e-6,
            tol_dp5_fixed: 1e-8,
            tol_dp5: 2e-8,
        }
    }

    fn gaussian() -> Problem<1> {
        Problem {
            name: "Gaussian y' = -2 t y",
            t0: -2.0,
            t1: 2.5,
            rhs: |t, x, d| d[0] = -2.0 * t * x[0],
            exact: |t| [(-t * t).exp()],
            invariant: None,
            h: 0.02,
            tol_rk4: 1e-6,
            tol_dp5_fixed: 2e-9,
            tol_dp5: 1e-9,
        }
    }

    /// x' = A x with A = -I + J (3×3 Jordan block, eigenvalue -1):
    /// exp(At) = e^{-t} [[1, t, t²/2], [0, 1, t], [0, 0, 1]].
    fn jordan() -> Problem<3> {
        Problem {
            name: "3x3 Jordan block x' = (J - I) x",
            t0: 0.0,
            t1: 5.0,
            rhs: |_, x, d| {
                d[0] = -x[0] + x[1];
                d[1] = -x[1] + x[2];
                d[2] = -x[2];
            },
            exact: |t| {
                let (a, b, c) = (1.0, 2.0, 3.0);
                let e = (-t).exp();
                [e * (a + b * t + c * t * t / 2.0), e * (b + c * t), e * c]
            },
            invariant: None,
            h: 0.05,
            tol_rk4: 1e-6,
            tol_dp5_fixed: 1e-8,
            tol_dp5: 1e-8,
        }
    }

    fn logistic() -> Problem<1> {
        Problem {
            name: "logistic y' = 1.5 y (1 - y/10)",
            t0: 0.0,
            t1: 8.0,
            rhs: |_, x, d| d[0] = LOG_R * x[0] * (1.0 - x[0] / LOG_K),
            exact: |t| [LOG_K / (1.0 + (LOG_K / LOG_Y0 - 1.0) * (-LOG_R * t).exp())],
            invariant: None,
            h: 0.05,
            tol_rk4: 1e-6,
            tol_dp5_fixed: 1e-8,
            tol_dp5: 1e-8,
        }
    }

    /// Prothero–Robinson: y' = -50 (y - cos t) - sin t, y = cos t + e^{-50 t}.
    /// Fast transient, explicit methods need h·50 inside the stability region.
    fn prothero_robinson() -> Problem<1> {
        Problem {
            name: "Prothero-Robinson y' = -50 (y - cos t) - sin t",
            t0: 0.0,
            t1: 2.0,
            rhs: |t, x, d| d[0] = STIFF * (x[0] - t.cos()) - t.sin(),
            exact: |t| [t.cos() + (STIFF * t).exp()],
            invariant: None,
            h: 0.005,
            tol_rk4: 5e-6,
            tol_dp5_fixed: 5e-8,
            tol_dp5: 1e-9,
        }
    }

    // ----- integrators under test -----------------------------------------------

    #[derive(Clone, Copy, Debug)]
    enum Method {
        Rk4,
        Rk4Checked,
        Dp5Fixed,
        Dp5Adaptive,
    }
    const METHODS: [Method; 4] = [
        Method::Rk4,
        Method::Rk4Checked,
        Method::Dp5Fixed,
        Method::Dp5Adaptive,
    ];
    const ADAPTIVE_RTOL: f64 = 1e-10;
    const ADAPTIVE_ATOL: f64 = 1e-12;
    /// The interval is covered in this many communication steps, reusing the
    /// integrator state like an FMU does.
    const COMM_STEPS: usize = 20;

    /// Relative-or-absolute error: max_i |x_i - y_i| / max(1, |y_i|).
    fn err<const N: usize>(x: &[f64; N], y: &[f64; N]) -> f64 {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
            .fold(0.0, f64::max)
    }

    /// Fixed-step DP5 over [t0, t1] with n = ceil(span/max_step) equal steps.
    fn dp5_fixed_integrate<const N: usize>(
        f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
        t0: f64,
        t1: f64,
        x: &mut [f64; N],
        max_step: f64,
    ) {
        let n = substep_count(t0, t1, max_step);
        let h = (t1 - t0) / n as f64;
        for i in 0..n {
            dopri5_fixed_step(f, t0 + i as f64 * h, x, h);
        }
    }

    struct RunResult {
        max_err: f64,
        t_worst: f64,
        max_invariant_err: f64,
        evaluations: usize,
    }

    /// Runs `method` on `p` with `COMM_STEPS` communication steps (or
    /// `comm_steps`), fixed step `h` / adaptive tolerances, returning the
    /// largest error at the communication points.
    fn run<const N: usize>(
        p: &Problem<N>,
        method: Method,
        h: f64,
        rtol: f64,
        comm_steps: usize,
    ) -> RunResult {
        let mut x = (p.exact)(p.t0);
        let e0 = p.invariant.map(|inv| inv(&x));
        let mut evaluations = 0usize;
        let mut f = |t: f64, x: &[f64; N], d: &mut [f64; N]| {
            evaluations += 1;
            (p.rhs)(t, x, d)
        };
        let mut dp = Dopri5::<N>::new(Dopri5Options {
            rtol,
            atol: rtol * 1e-2,
            ..Dopri5Options::default()
        });
        let mut res = RunResult {
            max_err: 0.0,
            t_worst: p.t0,
            max_invariant_err: 0.0,
            evaluations: 0,
        };
        let dt = (p.t1 - p.t0) / comm_steps as f64;
        for i in 0..comm_steps {
            let ta = p.t0 + i as f64 * dt;
            let tb = if i + 1 == comm_steps {
                p.t1
            } else {
                p.t0 + (i + 1) as f64 * dt
            };
            match method {
                Method::Rk4 => {
                    rk4_integrate(&mut f, ta, tb, &mut x, h);
                }
                Method::Rk4Checked => {
                    rk4_integrate_checked(&mut f, ta, tb, &mut x, h).unwrap();
                }
                Method::Dp5Fixed => dp5_fixed_integrate(&mut f, ta, tb, &mut x, h),
                Method::Dp5Adaptive => {
                    dp.integrate(&mut f, ta, tb, &mut x)
                        .unwrap_or_else(|e| panic!("{}: {e}", p.name));
                }
            }
            let e = err(&x, &(p.exact)(tb));
            if e > res.max_err || e.is_nan() {
                res.max_err = e;
                res.t_worst = tb;
            }
            if let (Some(inv), Some(e0)) = (p.invariant, e0) {
                res.max_invariant_err = res
                    .max_invariant_err
                    .max((inv(&x) - e0).abs() / e0.abs().max(1.0));
            }
        }
        res.evaluations = evaluations;
        res
    }

    /// Runs every method on `p`, appending failures to `failures`.
    fn check_problem<const N: usize>(p: &Problem<N>, failures: &mut Vec<String>) {
        for m in METHODS {
            let (tol, h_desc) = match m {
                Method::Rk4 | Method::Rk4Checked => (p.tol_rk4, format!("h = {}", p.h)),
                Method::Dp5Fixed => (p.tol_dp5_fixed, format!("h = {}", p.h)),
                Method::Dp5Adaptive => (
                    p.tol_dp5,
                    format!("adaptive, rtol = {ADAPTIVE_RTOL:e}, atol = {ADAPTIVE_ATOL:e}"),
                ),
            };
            let r = run(p, m, p.h, ADAPTIVE_RTOL, COMM_STEPS);
            println!(
                "{:<48} {:<12} err {:9.2e} (tol {:7.1e}) invariant drift {:9.2e}, {} evaluations",
                p.name,
                format!("{m:?}"),
                r.max_err,
                tol,
                r.max_invariant_err,
                r.evaluations
            );
            if r.max_err > tol || r.max_err.is_nan() {
                failures.push(format!(
                    "{} / {m:?}: error {:e} > tol {tol:e} at t = {} ({h_desc})",
                    p.name, r.max_err, r.t_worst
                ));
            }
            if r.max_invariant_err > tol || r.max_invariant_err.is_nan() {
                failures.push(format!(
                    "{} / {m:?}: invariant drift {:e} > tol {tol:e} ({h_desc})",
                    p.name, r.max_invariant_err
                ));
            }
        }
    }

    #[test]
    fn every_integrator_on_every_problem() {
        let mut failures = Vec::new();
        check_problem(&decay(), &mut failures);
        check_problem(&oscillator(), &mut failures);
        check_problem(&gaussian(), &mut failures);
        check_problem(&jordan(), &mut failures);
        check_problem(&logistic(), &mut failures);
        check_problem(&prothero_robinson(), &mut failures);
        assert!(
            failures.is_empty(),
            "accuracy failures:\n{}",
            failures.join("\n")
        );
    }

    // ----- convergence order ------------------------------------------------

    /// Observed orders log2(e(h)/e(h/2)), log2(e(h/2)/e(h/4)) for a fixed-step method.
    fn observed_orders<const N: usize>(p: &Problem<N>, m: Method, h: f64) -> [f64; 2] {
        let e: Vec<f64> = [h, h / 2.0, h / 4.0]
            .iter()
            .map(|&hh| run(p, m, hh, 0.0, 1).max_err)
            .collect();
        [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()]
    }

    fn check_orders<const N: usize>(
        p: &Problem<N>,
        m: Method,
        h: f64,
        expected: f64,
        slack: f64,
        failures: &mut Vec<String>,
    ) {
        let orders = observed_orders(p, m, h);
        println!(
            "{:<48} {m:?} h = {h}: observed orders {:.3}, {:.3}",
            p.name, orders[0], orders[1]
        );
        for (i, o) in orders.iter().enumerate() {
            if (o - expected).abs() > slack || o.is_nan() {
                failures.push(format!(
                    "{} / {m:?}: observed order {o:.3} between h = {} and h = {}, expected {expected} ± {slack}",
                    p.name,
                    h / f64::from(1 << i),
                    h / f64::from(2 << i)
                ));
            }
        }
    }

    #[test]
    fn rk4_observed_order_is_4() {
        let mut failures = Vec::new();
        let m = Method::Rk4;
        check_orders(&decay(), m, 0.25, 4.0, 0.3, &mut failures);
        check_orders(&oscillator(), m, 0.1, 4.0, 0.3, &mut failures);
        check_orders(&gaussian(), m, 0.05, 4.0, 0.3, &mut failures);
        check_orders(&jordan(), m, 0.25, 4.0, 0.3, &mut failures);
        check_orders(&logistic(), m, 0.25, 4.0, 0.3, &mut failures);
        check_orders(&prothero_robinson(), m, 0.01, 4.0, 0.3, &mut failures);
        assert!(
            failures.is_empty(),
            "order failures:\n{}",
            failures.join("\n")
        );
    }

    #[test]
    fn dopri5_fixed_step_observed_order_is_5() {
        let mut failures = Vec::new();
        let m = Method::Dp5Fixed;
        check_orders(&decay(), m, 0.25, 5.0, 0.4, &mut failures);
        check_orders(&oscillator(), m, 0.1, 5.0, 0.4, &mut failures);
        check_orders(&gaussian(), m, 0.05, 5.0, 0.4, &mut failures);
        check_orders(&jordan(), m, 0.25, 5.0, 0.4, &mut failures);
        check_orders(&logistic(), m, 0.25, 5.0, 0.4, &mut failures);
        check_orders(&prothero_robinson(), m, 0.01, 5.0, 0.4, &mut failures);
        assert!(
            failures.is_empty(),
            "order failures:\n{}",
            failures.join("\n")
        );
    }

    #[test]
    fn dopri5_embedded_error_estimate_has_order_5() {
        // Local error estimate of a single step from t = 0 scales like h^5.
        let p = oscillator();
        let est = |h: f64| {
            let mut x = (p.exact)(0.0);
            let e = dopri5_fixed_step(
                &mut |t, x: &[f64; 2], d: &mut [f64; 2]| (p.rhs)(t, x, d),
                0.0,
                &mut x,
                h,
            );
            e.iter().map(|v| v.abs()).fold(0.0, f64::max)
        };
        let (e1, e2, e3) = (est(0.2), est(0.1), est(0.05));
        let o1 = (e1 / e2).log2();
        let o2 = (e2 / e3).log2();
        println!("embedded estimate orders {o1:.3}, {o2:.3}");
        assert!(
            (o1 - 5.0).abs() < 0.4 && (o2 - 5.0).abs() < 0.4,
            "orders {o1}, {o2}"
        );
    }

    // ----- tolerance proportionality ---------------------------------------------

    /// Global error of adaptive DP5 (atol = rtol/100) for rtol = 1e-4 ... 1e-10:
    /// never above 20·rtol, error/rtol varies by at most a factor of 10 over
    /// the six decades, and the log-log slope of error against rtol is 1 ± 0.2.
    fn tolerance_proportionality<const N: usize>(p: &Problem<N>, failures: &mut Vec<String>) {
        let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
        let mut errs = Vec::new();
        let mut ratios = Vec::new();
        for &tol in &tols {
            let r = run(p, Method::Dp5Adaptive, 0.0, tol, 1);
            let ratio = r.max_err / tol;
            println!(
                "{:<48} rtol {tol:7.1e}: global error {:9.2e}, error/rtol {ratio:7.4}, {} evaluations",
                p.name, r.max_err, r.evaluations
            );
            if ratio > 20.0 || ratio.is_nan() {
                failures.push(format!(
                    "{}: global error {:e} > 20 rtol for rtol = {tol:e}",
                    p.name, r.max_err
                ));
            }
            errs.push(r.max_err);
            ratios.push(ratio);
        }
        let spread = ratios.iter().cloned().fold(0.0, f64::max)
            / ratios.iter().cloned().fold(f64::INFINITY, f64::min);
        println!("{:<48} spread of error/rtol: factor {spread:.2}", p.name);
        if spread > 10.0 || spread.is_nan() {
            failures.push(format!(
                "{}: error/rtol varies by a factor {spread:.2} > 10",
                p.name
            ));
        }
        // Least-squares slope of log(err) against log(tol).
        let n = tols.len() as f64;
        let lx: Vec<f64> = tols.iter().map(|v| v.log10()).collect();
        let ly: Vec<f64> = errs.iter().map(|v| v.log10()).collect();
        let mx = lx.iter().sum::<f64>() / n;
        let my = ly.iter().sum::<f64>() / n;
        let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
        let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
        let slope = sxy / sxx;
        println!("{:<48} log-log slope error vs rtol: {slope:.3}", p.name);
        if !((0.8..=1.2).contains(&slope)) {
            failures.push(format!(
                "{}: error/tolerance slope {slope:.3} not in [0.8, 1.2]",
                p.name
            ));
        }
    }

    #[test]
    fn dopri5_tolerance_proportionality() {
        let mut failures = Vec::new();
        tolerance_proportionality(&decay(), &mut failures);
        tolerance_proportionality(&oscillator(), &mut failures);
        tolerance_proportionality(&gaussian(), &mut failures);
        tolerance_proportionality(&jordan(), &mut failures);
        tolerance_proportionality(&logistic(), &mut failures);
        tolerance_proportionality(&prothero_robinson(), &mut failures);
        assert!(
            failures.is_empty(),
            "proportionality failures:\n{}",
            failures.join("\n")
        );
    }

    // ----- RK4 step counting and time handling -----------------------------------

    #[test]
    fn rk4_communication_step_equal_to_max_step_is_one_substep() {
        let calls = std::cell::Cell::new(0);
        let mut f = |_t: f64, x: &[f64; 1], d: &mut [f64; 1]| {
            calls.set(calls.get() + 1);
            d[0] = -x[0];
        };
        let mut x = [1.0];
        assert_eq!(rk4_integrate(&mut f, 0.0, 0.01, &mut x, 0.01), 1);
        // 0.04 - 0.03 = 0.010000000000000002 > 0.01: still one step.
        assert!(std::hint::black_box(0.04) - 0.03 > 0.01);
        assert_eq!(rk4_integrate(&mut f, 0.03, 0.04, &mut x, 0.01), 1);
        assert_eq!(rk4_integrate(&mut f, 0.0, 0.02, &mut x, 0.01), 2);
        assert_eq!(rk4_integrate(&mut f, 0.0, 0.0101, &mut x, 0.01), 2);
        assert_eq!(calls.get(), 4 * (1 + 1 + 2 + 2));
        assert_eq!(
            rk4_integrate_checked(&mut f, 0.03, 0.04, &mut x, 0.01),
            Ok(1)
        );
        // One RK4 step of the exact single step equals rk4_step.
        let mut a = [1.0];
        let mut b = [1.0];
        rk4_integrate(&mut f, 0.0, 0.01, &mut a, 0.01);
        rk4_step(&mut f, 0.0, &mut b, 0.01);
        assert_eq!(a, b);
    }

    #[test]
    fn rk4_zero_length_interval_does_nothing() {
        let mut calls = 0;
        let mut f = |_t: f64, _x: &[f64; 2], d: &mut [f64; 2]| {
            calls += 1;
            *d = [1.0, 1.0];
        };
        let mut x = [1.0, 2.0];
        assert_eq!(rk4_integrate(&mut f, 0.3, 0.3, &mut x, 0.01), 0);
        assert_eq!(rk4_integrate_checked(&mut f, 0.3, 0.3, &mut x, 0.01), Ok(0));
        assert_eq!(x, [1.0, 2.0]);
        assert_eq!(calls, 0);
    }

    #[test]
    fn rk4_times_are_not_accumulated() {
        // Accumulating 0.1 ten times gives 0.9999999999999999, not 1.
        let mut acc = 0.0;
        for _ in 0..10 {
            acc += 0.1;
        }
        assert_ne!(acc, 1.0);
        // Here even t0 + n·h != t1 (70 · 0.01 steps): the end must still be t1.
        let h = (0.9 - 0.2) / 70.0;
        assert_ne!(0.2 + 70.0 * h, 0.9);

        for &(t0, t1, max_step) in &[
            (0.0, 1.0, 0.1),
            (0.0, 1.0, 1e-3),
            (0.3, 7.1, 0.0123),
            (5.0, 2.0, 0.07),
            (0.2, 0.9, 0.01),
        ] {
            let mut times = Vec::new();
            let mut f = |t: f64, _x: &[f64; 1], d: &mut [f64; 1]| {
                times.push(t);
                d[0] = 1.0;
            };
            let mut x = [0.0];
            let n = rk4_integrate(&mut f, t0, t1, &mut x, max_step);
            assert_eq!(times.len(), 4 * n);
            let h = (t1 - t0) / n as f64;
            for i in 0..n {
                assert_eq!(times[4 * i], t0 + i as f64 * h, "start of substep {i}");
                assert_eq!(times[4 * i + 1], t0 + i as f64 * h + 0.5 * h);
                if i + 1 < n {
                    assert_eq!(times[4 * i + 3], times[4 * (i + 1)], "substeps must join");
                }
            }
            assert_eq!(
                *times.last().unwrap(),
                t1,
                "last substep must end exactly at t1"
            );
            // x' = 1 integrates exactly (up to rounding of the sum).
            assert!(
                (x[0] - (t1 - t0)).abs() < 1e-12 * n as f64,
                "x = {}, expected {}",
                x[0],
                t1 - t0
            );
        }
    }

    #[test]
    fn rk4_backwards_integration() {
        let p = decay();
        let mut x = (p.exact)(3.0);
        let n = rk4_integrate(
            &mut |t, x: &[f64; 1], d: &mut [f64; 1]| (p.rhs)(t, x, d),
            3.0,
            0.0,
            &mut x,
            0.01,
        );
        assert_eq!(n, 300);
        assert!((x[0] - 1.0).abs() < 1e-8, "x = {}", x[0]);
    }

    #[test]
    fn rk4_non_positive_max_step_means_one_step() {
        let mut f = |_t: f64, x: &[f64; 1], d: &mut [f64; 1]| d[0] = -x[0];
        let mut x = [1.0];
        assert_eq!(rk4_integrate(&mut f, 0.0, 0.5, &mut x, 0.0), 1);
        assert_eq!(rk4_integrate(&mut f, 0.0, 0.5, &mut x, f64::NAN), 1);
        assert_eq!(rk4_integrate(&mut f, 0.0, 0.5, &mut x, f64::INFINITY), 1);
        let r = rk4_integrate_checked(&mut f, 0.0, 0.5, &mut x, -1.0);
        assert!(
            matches!(r, Err(IntegrationError::InvalidInput { .. })),
            "{r:?}"
        );
        let r = rk4_integrate_checked(&mut f, 0.0, f64::NAN, &mut x, 0.1);
        assert!(
            matches!(r, Err(IntegrationError::InvalidInput { .. })),
            "{r:?}"
        );
    }

    // ----- failure handling -----------------------------------------------------

    /// y' = -y for t <= 0.5, NaN afterwards.
    fn nan_after_half(t: f64, x: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = if t > 0.5 { f64::NAN } else { -x[0] };
    }

    #[test]
    fn rk4_checked_stops_at_last_finite_substep() {
        let mut x = [1.0];
        let r = rk4_integrate_checked(&mut nan_after_half, 0.0, 1.0, &mut x, 0.01);
        let e = r.unwrap_err();
        let t = e.t_reached();
        assert!(matches!(e, IntegrationError::NonFinite { .. }), "{e}");
        assert!((0.49..=0.5).contains(&t), "t_reached = {t}");
        assert!(x[0].is_finite());
        assert!((x[0] - (-t).exp()).abs() < 1e-9, "x = {} at t = {t}", x[0]);
        let msg = e.to_string();
        assert!(msg.contains("non-finite") && msg.contains("0.5"), "{msg}");

        // A non-finite initial state is reported at t0 and left alone.
        let mut x = [f64::INFINITY];
        let e = rk4_integrate_checked(&mut nan_after_half, 0.0, 1.0, &mut x, 0.01).unwrap_err();
        assert_eq!(e.t_reached(), 0.0);
    }

    #[test]
    fn dopri5_non_finite_derivative_is_an_error_with_last_accepted_state() {
        for comm in [1usize, 7] {
            let mut dp = Dopri5::<1>::default();
            let mut x = [1.0];
            let mut result = Ok(Dopri5Stats::default());
            let mut t_start = 0.0;
            for i in 0..comm {
                let tb = (i + 1) as f64 / comm as f64;
                result = dp.integrate(&mut nan_after_half, t_start, tb, &mut x);
                if result.is_err() {
                    break;
                }
                t_start = tb;
            }
            let e = result.unwrap_err();
            assert!(matches!(e, IntegrationError::NonFinite { .. }), "{e}");
            let t = e.t_reached();
            assert!(t <= 0.5 && t > 0.0, "t_reached = {t}");
            assert!(x[0].is_finite());
            assert!((x[0] - (-t).exp()).abs() < 1e-7, "x = {} at t = {t}", x[0]);
            if let IntegrationError::NonFinite { t_attempted, h, .. } = e {
                assert!(t_attempted > 0.5 && h > 0.0);
                assert!((t_attempted - t - h).abs() < 1e-12);
            }
            // The step-size history is forgotten after a failure.
            assert_eq!(dp.last_step_size(), None);
        }
    }

    #[test]
    fn dopri5_blow_up_gives_step_size_error_not_a_hang() {
        // y' = y², y(0) = 1: y = 1/(1 - t) blows up at t = 1.
        let mut f = |_t: f64, x: &[f64; 1], d: &mut [f64; 1]| d[0] = x[0] * x[0];
        for opts in [
            Dopri5Options::default(),
            Dopri5Options {
                h_min: 1e-6,
                ..Dopri5Options::default()
            },
        ] {
            let mut dp = Dopri5::<1>::new(opts);
            let mut x = [1.0];
            let e = dp.integrate(&mut f, 0.0, 2.0, &mut x).unwrap_err();
            println!("blow-up with h_min = {:e}: {e}", opts.h_min);
            // The numerical blow-up time differs from 1 by about the tolerance.
            let t = e.t_reached();
            assert!(
                (t - 1.0).abs() < 1e-6_f64.max(100.0 * opts.h_min),
                "t_reached = {t}"
            );
            assert!(x[0].is_finite() && x[0] > 1e3, "x = {}", x[0]);
            if t < 1.0 - 1e-7 {
                let exact = 1.0 / (1.0 - t);
                assert!(
                    ((x[0] - exact) / exact).abs() < 1e-3,
                    "x = {} vs {exact} at t = {t}",
                    x[0]
                );
            }
            match e {
                IntegrationError::StepSizeTooSmall { h, h_min, .. } => {
                    assert!(h < h_min);
                    assert!(h_min >= opts.h_min);
                }
                other => panic!("expected StepSizeTooSmall, got {other}"),
            }
        }
    }

    #[test]
    fn dopri5_too_many_steps_can_be_continued() {
        let p = oscillator();
        let mut f = |t, x: &[f64; 2], d: &mut [f64; 2]| (p.rhs)(t, x, d);
        let mut dp = Dopri5::<2>::new(Dopri5Options {
            max_steps: 10,
            ..Dopri5Options::default()
        });
        let mut x = (p.exact)(0.0);
        let e = dp.integrate(&mut f, 0.0, 10.0, &mut x).unwrap_err();
        let t = e.t_reached();
        assert!(
            matches!(e, IntegrationError::TooManySteps { max_steps: 10, .. }),
            "{e}"
        );
        assert!(t > 0.0 && t < 10.0);
        assert!(
            err(&x, &(p.exact)(t)) < 1e-7,
            "state does not match t_reached"
        );
        assert!(e.to_string().contains("more than 10"));
        // Continue with a generous limit.
        dp.set_options(Dopri5Options::default());
        dp.integrate(&mut f, t, 10.0, &mut x).unwrap();
        assert!(err(&x, &(p.exact)(10.0)) < 1e-6);
    }

    #[test]
    fn dopri5_invalid_input() {
        let mut f = |_t: f64, x: &[f64; 1], d: &mut [f64; 1]| d[0] = -x[0];
        let bad = [
            Dopri5Options {
                rtol: 0.0,
                atol: 0.0,
                ..Default::default()
            },
            Dopri5Options {
                rtol: -1.0,
                ..Default::default()
            },
            Dopri5Options {
                safety: 1.5,
                ..Default::default()
            },
            Dopri5Options {
                h_initial: Some(0.0),
                ..Default::default()
            },
            Dopri5Options {
                h_max: f64::NAN,
                ..Default::default()
            },
        ];
        for o in bad {
            let mut x = [1.0];
            let r = Dopri5::<1>::new(o).integrate(&mut f, 0.0, 1.0, &mut x);
            assert!(
                matches!(r, Err(IntegrationError::InvalidInput { .. })),
                "{o:?}: {r:?}"
            );
            assert_eq!(x, [1.0]);
        }
        let mut x = [1.0];
        let r = Dopri5::<1>::default().integrate(&mut f, 0.0, f64::INFINITY, &mut x);
        assert!(matches!(r, Err(IntegrationError::InvalidInput { .. })));
        let mut x = [f64::NAN];
        let r = Dopri5::<1>::default().integrate(&mut f, 0.0, 1.0, &mut x);
        assert!(matches!(
            r,
            Err(IntegrationError::NonFinite { t_reached: 0.0, .. })
        ));
    }

    // ----- Dopri5 behaviour -----------------------------------------------------

    #[test]
    fn dopri5_lands_exactly_on_t1_and_handles_empty_interval() {
        let last_t = std::cell::Cell::new(f64::NAN);
        let mut f = |t: f64, x: &[f64; 1], d: &mut [f64; 1]| {
            last_t.set(t);
            d[0] = -x[0];
        };
        let mut dp = Dopri5::<1>::default();
        let mut x = [1.0];
        let s = dp.integrate(&mut f, 0.0, 0.0, &mut x).unwrap();
        assert_eq!(s, Dopri5Stats::default());
        assert_eq!(x, [1.0]);
        for &(a, b) in &[
            (0.0, 0.1),
            (0.1, 0.30000000000000004),
            (0.30000000000000004, 1.7),
        ] {
            dp.integrate(&mut f, a, b, &mut x).unwrap();
            assert_eq!(last_t.get(), b);
        }
        assert!((x[0] - (-1.7_f64).exp()).abs() < 1e-9);
    }

    #[test]
    fn dopri5_backwards_integration() {
        let p = gaussian();
        let mut f = |t, x: &[f64; 1], d: &mut [f64; 1]| (p.rhs)(t, x, d);
        let mut dp = Dopri5::<1>::default();
        let mut x = (p.exact)(2.0);
        dp.integrate(&mut f, 2.0, -1.0, &mut x).unwrap();
        assert!(err(&x, &(p.exact)(-1.0)) < 1e-7, "x = {:?}", x);
    }

    #[test]
    fn dopri5_reuses_step_size_and_reset_forgets_it() {
        let p = oscillator();
        let mut f = |t, x: &[f64; 2], d: &mut [f64; 2]| (p.rhs)(t, x, d);
        let mut dp = Dopri5::<2>::default();
        let mut x = (p.exact)(0.0);
        assert_eq!(dp.last_step_size(), None);
        let first = dp.integrate(&mut f, 0.0, 1.0, &mut x).unwrap();
        let h1 = dp.last_step_size().expect("step size remembered");
        let second = dp.integrate(&mut f, 1.0, 2.0, &mut x).unwrap();
        // Second call: no starting-step heuristic, no step-size search.
        assert!(
            second.evaluations < first.evaluations,
            "{first:?} vs {second:?}"
        );
        assert_eq!(
            second.evaluations,
            1 + 6 * (second.accepted + second.rejected)
        );
        assert_eq!(first.evaluations, 2 + 6 * (first.accepted + first.rejected));
        assert!(h1 > 0.0);

        // Many short communication steps (shorter than the natural step):
        // the controller's step size is not ground down by the clipping.
        let h_before = dp.last_step_size().unwrap();
        let mut t = 2.0;
        for _ in 0..100 {
            let s = dp.integrate(&mut f, t, t + 0.001, &mut x).unwrap();
            assert_eq!((s.accepted, s.rejected), (1, 0));
            t += 0.001;
        }
        let h_after = dp.last_step_size().unwrap();
        assert!(h_after >= 0.5 * h_before, "{h_after} vs {h_before}");
        assert!(err(&x, &(p.exact)(t)) < 1e-7);

        dp.reset();
        assert_eq!(dp.last_step_size(), None);
        let after_reset = dp.integrate(&mut f, t, t + 1.0, &mut x).unwrap();
        assert_eq!(
            after_reset.evaluations,
            2 + 6 * (after_reset.accepted + after_reset.rejected)
        );
    }

    #[test]
    fn dopri5_derivative_reuse_is_opt_in_and_checked() {
        let p = decay();
        let mut f = |t, x: &[f64; 1], d: &mut [f64; 1]| (p.rhs)(t, x, d);
        let mut dp = Dopri5::<1>::default();
        let mut x = [1.0];
        dp.integrate(&mut f, 0.0, 0.1, &mut x).unwrap();
        let s = dp.integrate(&mut f, 0.1, 0.2, &mut x).unwrap();
        assert_eq!(
            s.evaluations,
            1 + 6 * (s.accepted + s.rejected),
            "off by default"
        );

        dp.set_reuse_derivative(true);
        let s = dp.integrate(&mut f, 0.2, 0.3, &mut x).unwrap();
        assert_eq!(s.evaluations, 6 * (s.accepted + s.rejected), "FSAL reused");
        // A state changed from outside is detected (bitwise comparison).
        x[0] *= 1.0 + 1e-15;
        let s = dp.integrate(&mut f, 0.3, 0.4, &mut x).unwrap();
        assert_eq!(s.evaluations, 1 + 6 * (s.accepted + s.rejected));
        // ... and so is a different start time.
        let s = dp.integrate(&mut f, 0.5, 0.6, &mut x).unwrap();
        assert_eq!(s.evaluations, 1 + 6 * (s.accepted + s.rejected));
        dp.invalidate_derivative();
        let s = dp.integrate(&mut f, 0.6, 0.7, &mut x).unwrap();
        assert_eq!(s.evaluations, 1 + 6 * (s.accepted + s.rejected));
        assert!(dp.last_step_size().is_some());
    }

    #[test]
    fn dopri5_accepts_exactly_the_steps_with_error_norm_at_most_one() {
        // For a single step of size H (h_initial = H over [0, H]) the step is
        // accepted iff the documented RMS norm of the embedded estimate,
        // scaled by atol + rtol·max(|x|, |x_new|), is <= 1.
        let p = oscillator();
        let mut f = |t, x: &[f64; 2], d: &mut [f64; 2]| (p.rhs)(t, x, d);
        // x0[1] = 0 makes the scale of that component depend on x_new only.
        let x0 = [1.0, 0.0];
        for (rtol, atol) in [(1e-8, 1e-10), (1e-3, 1e-6)] {
            let (mut n_acc, mut n_rej) = (0, 0);
            // Fine sampling (norm grows ~ H^5, i.e. by ~9 % per sample) so
            // that the accept/reject boundary is resolved closely.
            for k in 0..520 {
                let big_h = 1e-3 * 10f64.powf(k as f64 / 130.0);
                let mut x1 = x0;
                let e = dopri5_fixed_step(&mut f, 0.0, &mut x1, big_h);
                let norm = ((0..2)
                    .map(|i| (e[i] / (atol + rtol * x0[i].abs().max(x1[i].abs()))).powi(2))
                    .sum::<f64>()
                    / 2.0)
                    .sqrt();
                if (norm - 1.0).abs() < 1e-6 {
                    continue;
                }
                let mut dp = Dopri5::<2>::new(Dopri5Options {
                    rtol,
                    atol,
                    h_initial: Some(big_h),
                    ..Default::default()
                });
                let mut x = x0;
                let s = dp.integrate(&mut f, 0.0, big_h, &mut x).unwrap();
                if norm <= 1.0 {
                    assert_eq!((s.accepted, s.rejected), (1, 0), "H = {big_h}, norm {norm}");
                    assert_eq!(x, x1);
                    n_acc += 1;
                } else {
                    assert!(s.rejected >= 1, "H = {big_h}, norm {norm}: {s:?}");
                    n_rej += 1;
                }
            }
            println!("rtol {rtol:e}: {n_acc} single steps accepted, {n_rej} rejected");
            assert!(
                n_acc > 50 && n_rej > 50,
                "{n_acc} accepted, {n_rej} rejected"
            );
        }
    }

    #[test]
    fn dopri5_respects_h_max_and_h_initial() {
        let p = decay();
        let mut times = Vec::new();
        let mut f = |t: f64, x: &[f64; 1], d: &mut [f64; 1]| {
            times.push(t);
            (p.rhs)(t, x, d)
        };
        let mut dp = Dopri5::<1>::new(Dopri5Options {
            h_max: 0.1,
            h_initial: Some(0.01),
            ..Default::default()
        });
        let mut x = [1.0];
        let s = dp.integrate(&mut f, 0.0, 3.0, &mut x).unwrap();
        assert!(s.accepted >= 30, "{s:?}");
        // No starting heuristic: 1 + 6 per step; first stage 2 is at 0.2·h_initial.
        assert_eq!(s.evaluations, 1 + 6 * (s.accepted + s.rejected));
        assert_eq!(times[1], 0.2 * 0.01);
        assert!(dp.last_step_size().unwrap() <= 0.1);
    }

    #[test]
    fn dopri5_rejects_steps_on_sudden_fast_dynamics() {
        // Rate jumps from 1 to 1000 (smoothly but quickly) at t = 1: the
        // controller must reject and shrink, and stay accurate.
        let rate = |t: f64| 1.0 + 999.0 / (1.0 + (-(t - 1.0) * 200.0).exp());
        let mut f =
            |t: f64, x: &[f64; 1], d: &mut [f64; 1]| d[0] = -rate(t) * (x[0] - t.sin()) + t.cos();
        let mut dp = Dopri5::<1>::default();
        let mut x = [0.0];
        let s = dp.integrate(&mut f, 0.0, 2.0, &mut x).unwrap();
        assert!(s.rejected > 0, "{s:?}");
        // y = sin t is the exact solution for y(0) = 0 whatever the rate.
        assert!((x[0] - 2.0_f64.sin()).abs() < 1e-7, "x = {}", x[0]);
    }

    #[test]
    fn error_display_contains_diagnostics() {
        let e = IntegrationError::StepSizeTooSmall {
            t_reached: 0.75,
            h: 1e-15,
            h_min: 2e-15,
            rtol: 1e-8,
            atol: 1e-10,
            error_norm: 3.5,
        };
        let s = e.to_string();
        for part in ["0.75", "1e-15", "2e-15", "1e-8", "1e-10", "3.5e0"] {
            assert!(s.contains(part), "{part} missing in {s}");
        }
        let boxed: Box<dyn std::error::Error> = Box::new(e);
        assert!(!boxed.to_string().is_empty());
        let e = IntegrationError::InvalidInput {
            t_reached: 2.0,
            reason: "x",
        };
        assert_eq!(e.t_reached(), 2.0);
        assert!(e.to_string().contains("invalid"));
    }

    #[test]
    fn nine_state_model_one_communication_step() {
        // A 9-state point-mass-like model: position, velocity and a first-order
        // lag (time constant 0.05 s) of the acceleration on three axes, from
        // rest; one 10 ms step compared with the exact solution.
        let mut f = |_t: f64, x: &[f64; 9], d: &mut [f64; 9]| {
            for a in 0..3 {
                d[a] = x[3 + a];
                d[3 + a] = x[6 + a] - 0.1 * x[3 + a];
                d[6 + a] = (1.0 - x[6 + a]) / 0.05;
            }
        };
        // Exact: a = 1 - e^{-t/τ}, v = (1 - e^{-0.1t})/0.1 - (e^{-t/τ} - e^{-0.1t})/(0.1 - 1/τ);
        // the positions are compared between the two methods.
        let t: f64 = 0.01;
        let lag = 1.0 - (-t / 0.05).exp();
        let vel = (1.0 - (-0.1 * t).exp()) / 0.1
            - ((-t / 0.05).exp() - (-0.1 * t).exp()) / (0.1 - 1.0 / 0.05);
        let mut a = [0.0; 9];
        let mut b = [0.0; 9];
        assert_eq!(rk4_integrate(&mut f, 0.0, t, &mut a, 0.01), 1);
        Dopri5::<9>::default()
            .integrate(&mut f, 0.0, t, &mut b)
            .unwrap();
        for axis in 0..3 {
            // RK4 local error for e^{-0.2}: ≈ 0.2^5/120 = 2.7e-6.
            assert!((a[6 + axis] - lag).abs() < 5e-6, "{a:?}");
            assert!((b[6 + axis] - lag).abs() < 1e-9, "{b:?}");
            // Measured: RK4 1.3e-7, DP5 5e-13 (velocity); positions differ by 6.5e-9.
            assert!((a[3 + axis] - vel).abs() < 3e-7, "{a:?}");
            assert!((b[3 + axis] - vel).abs() < 2e-12, "{b:?}");
            assert!((a[axis] - b[axis]).abs() < 2e-8, "{a:?} vs {b:?}");
        }
    }
}
