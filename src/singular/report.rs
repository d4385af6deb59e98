//! Sec. VI in one report: the singular location S (Fig. 6), the VI-A check
//! at the stretched arm and the VI-B energy table.

use door_params::{Mechanism, Task};
use serde::Serialize;

use crate::dynamics::reach::Reachability;
use crate::dynamics::Mechanics;

use super::degenerate::{degenerate_check, DegenerateCheck};
use super::energy::{energy_table, EnergyRow, EnergySetting};

/// Hand masses of the VI-B table [kg].
pub const HAND_MASSES: [f64; 7] = [0.1, 1.0, 10.0, 32.1, 100.0, 1e3, 1e4];

#[derive(Clone, Debug, Serialize)]
pub struct SingularReport {
    /// S, where the arm is stretched at t = 0 and at t = T; None when the
    /// arm cannot reach both ends of the knob's arc stretched.
    pub location: Option<[f64; 2]>,
    /// θ at S at t = 0 and t = T.
    pub theta_start: Option<[f64; 2]>,
    pub theta_end: Option<[f64; 2]>,
    pub vi_a: DegenerateCheck,
    pub energy_setting: EnergySetting,
    pub energy: Vec<EnergyRow>,
}

pub fn singular_report<D: Mechanics>(d: &D, m: &Mechanism, task: &Task) -> SingularReport {
    let reach = Reachability::new(m, task);
    let location = reach.singular_location();
    // Stretched: θ2 = 0 and θ1 points from the base to the knob.
    let theta_at = |phi: f64| {
        location.map(|s| {
            let k = reach.knob(phi);
            [(k[1] - s[1]).atan2(k[0] - s[0]), 0.0]
        })
    };
    let theta_start = theta_at(0.0);
    let vi_a = degenerate_check(d, theta_start.map_or(0.0, |t| t[0]), [0.5, -1.0]);
    let set = EnergySetting::default();
    SingularReport {
        location,
        theta_start,
        theta_end: theta_at(task.final_angle),
        vi_a,
        energy_setting: set,
        energy: energy_table(d, &HAND_MASSES, &set),
    }
}

/// The report as text tables.
pub fn to_text(r: &SingularReport) -> String {
    let mut s = String::new();
    match (r.location, r.theta_start, r.theta_end) {
        (Some(l), Some(a), Some(b)) => {
            s += &format!("singular location S = ({}, {}) m\n", l[0], l[1]);
            s += &format!(
                "  arm stretched at t = 0 (theta1 = {:.4} rad) and at t = T (theta1 = {:.4} rad)\n",
                a[0], b[0]
            );
        }
        _ => s += "singular location S: none (the arm cannot be stretched at both ends)\n",
    }
    let v = &r.vi_a;
    s += &format!(
        "\nVI-A at theta = ({:.4}, 0), theta_dot = 0, tau = ({}, {}) N m:\n",
        v.theta1, v.tau[0], v.tau[1]
    );
    s += &format!("  e_theta1 . p_e'    = {:.3e}\n", v.along_velocity);
    s += &format!("  e_theta1 . p_e''   = {:.3e}\n", v.along_acceleration);
    s += &format!(
        "  e_theta1 . p_e'''' = {:.6} m/s^4 (through the terms of (21))\n",
        v.along_fourth
    );
    let e = &r.energy_setting;
    s += &format!(
        "\nVI-B work in dt = {} s, |tau| = {} N m along c (35); regular arm at theta = ({:.4}, {:.4}):\n",
        e.dt, e.torque_norm, e.regular_theta[0], e.regular_theta[1]
    );
    s += "| m3 [kg] | W_J regular (32) | W_J1 (33) | W_J stretched (32) | (34) | W_J2 (36) | W_J2/W_J1 |\n";
    s += "|---|---|---|---|---|---|---|\n";
    for row in &r.energy {
        s += &format!(
            "| {} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4} |\n",
            row.hand_mass,
            row.regular_exact,
            row.regular_w_j1,
            row.stretched_exact,
            row.stretched_approx,
            row.stretched_w_j2,
            row.ratio
        );
    }
    s
}
