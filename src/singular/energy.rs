//! Sec. VI-B as numbers: the work W_J that a bounded torque does in a short
//! time δt on an arm holding a point mass m̂3, exact (32) against the
//! approximations (33), (34) and (36), stretched against regular.

use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

use crate::dynamics::Mechanics;

/// One row of the VI-B table, for one m̂3. Works in joules.
#[derive(Clone, Debug, Serialize)]
pub struct EnergyRow {
    /// Point mass at the hand [kg].
    pub hand_mass: f64,
    /// (32) at the regular configuration.
    pub regular_exact: f64,
    /// (33): W_J1, the large-mass approximation at the regular configuration.
    pub regular_w_j1: f64,
    /// (32) at the stretched configuration θ = 0.
    pub stretched_exact: f64,
    /// (34), second line: (cᵀτ)²/(cᵀMc).
    pub stretched_approx: f64,
    /// (36): W_J2 = ‖c‖²‖τ‖²/(cᵀMc), for τ ∥ c.
    pub stretched_w_j2: f64,
    /// W_J2 / W_J1.
    pub ratio: f64,
}

/// The setting of the table.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct EnergySetting {
    /// δt [s].
    pub dt: f64,
    /// ‖τ‖ [N m]; τ ∥ c, the choice (35), in both configurations.
    pub torque_norm: f64,
    /// θ of the regular configuration.
    pub regular_theta: [f64; 2],
}

impl Default for EnergySetting {
    fn default() -> Self {
        // θ2 = π/2 is the most manipulable elbow angle of a two-link arm.
        EnergySetting {
            dt: 0.01,
            torque_norm: 1.0,
            regular_theta: [0.0, std::f64::consts::FRAC_PI_2],
        }
    }
}

fn jacobian(l: [f64; 3], th: [f64; 2]) -> Matrix2<f64> {
    let (s1, c1) = th[0].sin_cos();
    let (s12, c12) = (th[0] + th[1]).sin_cos();
    Matrix2::new(
        -l[0] * s1 - l[1] * s12,
        -l[1] * s12,
        l[0] * c1 + l[1] * c12,
        l[1] * c12,
    )
}

fn mass(d: &dyn Mechanics, th: [f64; 2]) -> Matrix2<f64> {
    let m = d.mass_matrix(&th);
    Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])
}

/// (32): δt²/2 τᵀ(M + m̂3 JᵀJ)⁻¹τ, or None where the matrix is singular.
fn work_exact(
    m: &Matrix2<f64>,
    j: &Matrix2<f64>,
    mhat: f64,
    tau: &Vector2<f64>,
    dt: f64,
) -> Option<f64> {
    let a = m + j.transpose() * j * mhat;
    a.cholesky()
        .map(|ch| 0.5 * dt * dt * tau.dot(&ch.solve(tau)))
}

/// The VI-B table for the given hand masses; empty for an arm it does not
/// apply to (a zero-length link, or a mass matrix that is not positive
/// definite, as with massless links), whose rows would be 0/0.
pub fn energy_table(d: &dyn Mechanics, masses: &[f64], set: &EnergySetting) -> Vec<EnergyRow> {
    let l = d.arm_lengths();
    let (l1, l2) = (l[0], l[1]);
    let definite = |th| mass(d, th).cholesky().is_some();
    if l1 <= 0.0 || l2 <= 0.0 || !definite([0.0, 0.0]) || !definite(set.regular_theta) {
        return Vec::new();
    }
    let c = Vector2::new(l2, -(l1 + l2));
    let tau = c * (set.torque_norm / c.norm());
    let dt2 = 0.5 * set.dt * set.dt;
    let (m0, j0) = (mass(d, [0.0, 0.0]), jacobian(l, [0.0, 0.0]));
    let (mr, jr) = (mass(d, set.regular_theta), jacobian(l, set.regular_theta));
    let ctmc = c.dot(&(m0 * c));
    masses
        .iter()
        .map(|&mh| {
            let regular_exact = work_exact(&mr, &jr, mh, &tau, set.dt).unwrap_or(f64::NAN);
            let jtj_inv = (jr.transpose() * jr * mh)
                .try_inverse()
                .unwrap_or(Matrix2::zeros());
            let regular_w_j1 = dt2 * tau.dot(&(jtj_inv * tau));
            let stretched_exact = work_exact(&m0, &j0, mh, &tau, set.dt).unwrap_or(f64::NAN);
            let stretched_approx = dt2 * c.dot(&tau).powi(2) / ctmc;
            let stretched_w_j2 = dt2 * c.norm_squared() * tau.norm_squared() / ctmc;
            EnergyRow {
                hand_mass: mh,
                regular_exact,
                regular_w_j1,
                stretched_exact,
                stretched_approx,
                stretched_w_j2,
                ratio: stretched_w_j2 / regular_w_j1,
            }
        })
        .collect()
}

/// (34), first line: the closed form of (32) at θ = 0 through c and τ̂.
pub fn stretched_closed_form(d: &dyn Mechanics, mhat: f64, tau: [f64; 2], dt: f64) -> f64 {
    let l = d.arm_lengths();
    let c = Vector2::new(l[1], -(l[0] + l[1]));
    let m = mass(d, [0.0, 0.0]);
    let t = Vector2::from(tau);
    let that = Vector2::new(tau[1], -tau[0]);
    let num = that.dot(&(m * that)) + mhat * c.dot(&t).powi(2);
    0.5 * dt * dt * num / (m.determinant() + mhat * c.dot(&(m * c)))
}
