//! Sec. VI in one report: the singular location S (Fig. 6), the VI-A check
//! at the stretched arm and the VI-B energy table.

use door_params::{Mechanism, Task};
use serde::Serialize;

use crate::dynamics::reach::Reachability;
use crate::dynamics::Mechanics;

use super::degenerate::{degenerate_check, DegenerateCheck};
use super::energy::{energy_table, EnergyRow, EnergySetting};
use crate::dynamics::one_sided::stretched_limit;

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
    /// A closer's hold at the stretched ends of S (none for a free door).
    pub holds: Vec<Hold>,
}

/// The door held at rest by the stretched arm at one end of the motion.
#[derive(Clone, Debug, Serialize)]
pub struct Hold {
    /// "start" (t = 0) or "end" (t = T).
    pub end: &'static str,
    pub phi: f64,
    /// K₃ at rest: preload + stiffness φ [N m].
    pub door_load: f64,
    /// The force across the door that holds it, |K₃|/l3 [N].
    pub normal_force: f64,
    /// |cos| of the angle between the arm and the door's normal.
    pub arm_on_normal: f64,
    /// The hand force of the minimum-norm static hold [N], and its joint
    /// torques [N m].
    pub force: [f64; 2],
    pub tau: [f64; 2],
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
    let mut holds = Vec::new();
    if let Some(sl) = location.filter(|_| !m.door_is_free()) {
        for (end, phi) in [("start", 0.0), ("end", task.final_angle)] {
            let door_load = d.door_load(&[phi, 0.0, 0.0]);
            // φ⁽⁴⁾ = 0: the static hold (θ̈ = 0).
            if let Some(h) = stretched_limit(d, &sl, phi, 0.0, 1e-9) {
                let th1 = h.theta[0];
                let normal = [phi.sin(), -phi.cos()];
                holds.push(Hold {
                    end,
                    phi,
                    door_load,
                    normal_force: door_load.abs() / m.l3,
                    arm_on_normal: (th1.cos() * normal[0] + th1.sin() * normal[1]).abs(),
                    force: h.force,
                    tau: h.tau,
                });
            }
        }
    }
    SingularReport {
        location,
        theta_start,
        theta_end: theta_at(task.final_angle),
        vi_a,
        energy_setting: set,
        energy: energy_table(d, &HAND_MASSES, &set),
        holds,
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
    if r.energy.is_empty() {
        s += "  not defined for this arm: it needs two links of positive length and a positive \
              definite mass matrix\n";
    } else {
        s += "| m3 [kg] | W_J regular (32) | W_J1 (33) | W_J stretched (32) | (34) | W_J2 (36) | W_J2/W_J1 |\n";
        s += "|---|---|---|---|---|---|---|\n";
    }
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
    if !r.holds.is_empty() {
        s += "\nThe closer at S: the door held at rest by the stretched arm (minimum-norm static hold):\n";
        s += "| end | phi [rad] | K3 at rest [N m] | K3/l3 [N] | cos(arm, door normal) | F [N] | norm of F [N] | tau [N m] |\n";
        s += "|---|---|---|---|---|---|---|---|\n";
        for h in &r.holds {
            s += &format!(
                "| {} | {:.4} | {:.4} | {:.4} | {:.4} | ({:.4}, {:.4}) | {:.4} | ({:.2e}, {:.2e}) |\n",
                h.end,
                h.phi,
                h.door_load,
                h.normal_force,
                h.arm_on_normal,
                h.force[0],
                h.force[1],
                h.force[0].hypot(h.force[1]),
                h.tau[0],
                h.tau[1]
            );
        }
        s += "  A stretched arm carries any force along its links with no joint torque (J has rank 1),\n  \
              and the door's normal is not perpendicular to the arm at S, so the closer's moment is\n  \
              held there for free: norm of F = K3/(l3 cos). Bounded torque still needs\n  \
              phi'' = phi''' = 0 at the stretched ends (VI-A is kinematic: the closer adds a static\n  \
              force, not a motion), so S is where it was; what moves is where J is smallest (run\n  \
              `grid` with this params file).\n";
    }
    s
}
