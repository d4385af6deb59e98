//! The three-link rigid grasp at one instant: θ, θ̇, θ̈ from the door's
//! state by inverse kinematics, then the generated minimum-norm torque
//! (`generated::nlink3`) and its partials with respect to (φ, φ̇, φ̈).
//!
//! The rigid grasp fixes the last link to the leaf: it points at
//! α3 = φ + π + γ, so the wrist (joint 3) rides on the leaf at
//! w(φ) = R(φ) c with c = (−l3 + L3 cos γ, L3 sin γ), a circle of radius
//! ρ = |c| about the hinge. Links 1–2 are the paper's two-link arm reaching
//! w, so θ̇12 = J⁻¹ẇ and θ̈12 = J⁻¹(ẅ − J̇θ̇12) exactly as there, and
//! θ3 = α3 − θ1 − θ2. The chain is singular where links 1–2 are, so the
//! paper's reachability with l3 → ρ, rotated by δ = arg(−c), says where a
//! base can hold the knob ([`RigidThree::virtual_arm`]).
//!
//! The partials of θ, θ̇, θ̈ come from forward-mode dual numbers over
//! (φ, φ̇, φ̈); the generated `min_norm_torque_grad` supplies ∂τ/∂(θ, θ̇,
//! θ̈, φ, K_φ), and the chain rule joins them.

use std::f64::consts::PI;

use door_params::{Arm, Grasp, Mechanism, Task};
use generated::nlink3;
use nalgebra::{Matrix3, RealField, SVector, Vector3};
use num_dual::{Derivative, DualNum, DualSVec64, DualVec};

use super::arm::{ArmModel, RateGrad, Sample, TorqueBaseGrad, TorqueGradLanes};
use super::handwritten::door_load;
use super::reach::Reachability;
use super::wide::{wide, Wide};
use super::{Base, DoorState, Lanes, LANES};
use crate::numerics::wrap;

type D3 = DualSVec64<3>;

/// θ, θ̇ and θ̈ of the three joints [rad, rad/s, rad/s²].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joints3 {
    pub theta: [f64; 3],
    pub theta_d: [f64; 3],
    pub theta_dd: [f64; 3],
}

/// Everything one instant gives, for reports and histories.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample3 {
    pub joints: Joints3,
    /// The minimum-norm joint torque [N m].
    pub tau: [f64; 3],
    /// The hand's force on the leaf at the knob [N].
    pub force: [f64; 2],
    /// The hand's moment on the leaf [N m]: what a rigid grasp transmits
    /// beyond the force.
    pub moment: f64,
}

/// The three-link arm holding the knob rigidly, for one door.
#[derive(Clone, Debug)]
pub struct RigidThree {
    p: nlink3::Params,
    door: Mechanism,
    elbow: f64,
    /// The wrist in the leaf's frame (c above) [m].
    c: [f64; 2],
}

impl RigidThree {
    /// The arm of `arm` (three links, rigid grasp) on `door`'s door (its
    /// knob distance, inertia, closer and friction), on the elbow branch
    /// `elbow` (+1: θ2 ≥ 0).
    ///
    /// # Panics
    /// If `arm` is not three links with a rigid grasp (the params loader
    /// checks that first).
    pub fn new(arm: &Arm, door: &Mechanism, elbow: f64) -> Self {
        let Grasp::Rigid { angle } = arm.grasp else {
            panic!("RigidThree needs a rigid grasp");
        };
        assert_eq!(arm.n(), 3, "RigidThree needs three links");
        let link = |k: usize| arm.links[k];
        let p = nlink3::Params {
            link1_length: link(0).length,
            link1_mass: link(0).mass,
            link1_com: link(0).com,
            link1_inertia: link(0).inertia,
            link2_length: link(1).length,
            link2_mass: link(1).mass,
            link2_com: link(1).com,
            link2_inertia: link(1).inertia,
            link3_length: link(2).length,
            link3_mass: link(2).mass,
            link3_com: link(2).com,
            link3_inertia: link(2).inertia,
            door_l3: door.l3,
            arm_grasp_angle: angle,
        };
        let l3 = p.link3_length;
        RigidThree {
            c: [-door.l3 + l3 * angle.cos(), l3 * angle.sin()],
            p,
            door: *door,
            elbow,
        }
    }

    /// The generated functions' parameters.
    pub fn params(&self) -> &nlink3::Params {
        &self.p
    }

    /// The elbow branch sign.
    pub fn elbow(&self) -> f64 {
        self.elbow
    }

    /// The door's model (its arm fields are not used).
    pub fn door(&self) -> &Mechanism {
        &self.door
    }

    /// The two-link arm of links 1–2 on a virtual door of length ρ, and the
    /// rotation δ: a base b of this arm is the virtual arm's base R(−δ) b.
    pub fn virtual_arm(&self) -> (Mechanism, f64) {
        let rho = self.c[0].hypot(self.c[1]);
        let delta = (-self.c[1]).atan2(-self.c[0]);
        let m = Mechanism {
            l1: self.p.link1_length,
            l2: self.p.link2_length,
            c1: self.p.link1_com,
            c2: self.p.link2_com,
            m1: self.p.link1_mass,
            m2: self.p.link2_mass,
            i1: self.p.link1_inertia,
            i2: self.p.link2_inertia,
            l3: rho,
            door_com: self.door.door_com.min(rho),
            ..self.door
        };
        (m, delta)
    }

    /// θ holding the knob at φ: links 1–2 reach the wrist on the elbow
    /// branch, θ3 wrapped to (−π, π]. NaN out of reach.
    pub fn pose(&self, phi: f64, base: &Base) -> [f64; 3] {
        let w = self.wrist(phi);
        let (l1, l2) = (self.p.link1_length, self.p.link2_length);
        let (dx, dy) = (w[0] - base[0], w[1] - base[1]);
        let cos2 = (dx * dx + dy * dy - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        let t2 = self.elbow * cos2.acos();
        let t1 = dy.atan2(dx) - (l2 * t2.sin()).atan2(l1 + l2 * t2.cos());
        let t3 = phi + PI + self.p.arm_grasp_angle - t1 - t2;
        [t1, t2, wrap(t3)]
    }

    /// w(φ) = R(φ) c.
    fn wrist<T: RealField + Copy>(&self, phi: T) -> [T; 2] {
        let (s, c) = phi.sin_cos();
        let (cx, cy): (T, T) = (nalgebra::convert(self.c[0]), nalgebra::convert(self.c[1]));
        [c * cx - s * cy, s * cx + c * cy]
    }

    /// θ, θ̇, θ̈ as dual numbers over (φ, φ̇, φ̈).
    fn joints_dual(&self, s: &DoorState, base: &Base) -> [[D3; 3]; 3] {
        let th = self.pose(s[0], base);
        let (l1, l2) = (self.p.link1_length, self.p.link2_length);
        let jac = |t: [D3; 2]| {
            let (s1, c1) = t[0].sin_cos();
            let (s12, c12) = (t[0] + t[1]).sin_cos();
            [
                [-s1 * l1 - s12 * l2, -s12 * l2],
                [c1 * l1 + c12 * l2, c12 * l2],
            ]
        };
        let solve = |j: [[D3; 2]; 2], r: [D3; 2]| {
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            [
                (j[1][1] * r[0] - j[0][1] * r[1]) / det,
                (j[0][0] * r[1] - j[1][0] * r[0]) / det,
            ]
        };
        // θ12 with ∂θ12/∂φ = J⁻¹ perp(w) (it does not depend on φ̇, φ̈).
        let w0 = self.wrist(s[0]);
        let j0 = jac([D3::from_re(th[0]), D3::from_re(th[1])]).map(|r| r.map(|v| v.re));
        let det0 = j0[0][0] * j0[1][1] - j0[0][1] * j0[1][0];
        let perp0 = [-w0[1], w0[0]];
        let d1 = (j0[1][1] * perp0[0] - j0[0][1] * perp0[1]) / det0;
        let d2 = (j0[0][0] * perp0[1] - j0[1][0] * perp0[0]) / det0;
        let t12 = [with_phi(th[0], d1), with_phi(th[1], d2)];
        let (phi, phid, phidd) = (seed(s[0], 0), seed(s[1], 1), seed(s[2], 2));
        let w = self.wrist(phi);
        let perp = [-w[1], w[0]];
        let j = jac(t12);
        let td = solve(j, [perp[0] * phid, perp[1] * phid]);
        // J̇θ̇ of links 1–2.
        let (s1, c1) = t12[0].sin_cos();
        let (s12, c12) = (t12[0] + t12[1]).sin_cos();
        let (w1, w12) = (td[0] * td[0], (td[0] + td[1]) * (td[0] + td[1]));
        let jdtd = [
            -c1 * w1 * l1 - c12 * w12 * l2,
            -s1 * w1 * l1 - s12 * w12 * l2,
        ];
        let acc = [
            perp[0] * phidd - w[0] * phid * phid - jdtd[0],
            perp[1] * phidd - w[1] * phid * phid - jdtd[1],
        ];
        let tdd = solve(j, acc);
        let t3 = with_phi(th[2], 1.0 - d1 - d2);
        [
            [t12[0], t12[1], t3],
            [td[0], td[1], phid - td[0] - td[1]],
            [tdd[0], tdd[1], phidd - tdd[0] - tdd[1]],
        ]
    }

    /// θ, θ̇, θ̈ at one state.
    pub fn joints(&self, s: &DoorState, base: &Base) -> Joints3 {
        let d = self.joints_dual(s, base);
        let re = |r: &[D3; 3]| r.map(|v| v.re);
        Joints3 {
            theta: re(&d[0]),
            theta_d: re(&d[1]),
            theta_dd: re(&d[2]),
        }
    }

    /// The door's row K_φ (inertia, closer, friction) [N m].
    fn k_phi<T: RealField + Copy>(&self, s: [T; 3]) -> T {
        door_load(&self.door, s[0], s[1], s[2])
    }

    /// τ and ∂τ_i/∂(φ, φ̇, φ̈): what the cost's hot loop evaluates, from
    /// the generated `rigid_kernel` (inverse kinematics, rates and the
    /// minimum-norm torque in one straight-line function) and the door's
    /// row K_φ with its partials.
    pub fn torque_grad(&self, s: &DoorState, base: &Base) -> ([f64; 3], [[f64; 3]; 3]) {
        let (k, dk) = self.door_row(s);
        let x = [s[0], s[1], s[2], k, base[0], base[1], self.elbow];
        let r = nlink3::rigid_kernel(&self.p, &x);
        (
            r.map(|row| row[0]),
            r.map(|row| [0, 1, 2].map(|c| row[1 + c] + row[4] * dk[c])),
        )
    }

    /// [`RigidThree::torque_grad`] at [`LANES`] states at once (lane l of
    /// each is state l), bit-identical to it lane by lane.
    pub fn torque_grad_lanes(&self, s: &[Lanes; 3], base: &Base) -> ([Lanes; 3], [[Lanes; 3]; 3]) {
        let mut k = Lanes::splat(0.0);
        let mut dk = [Lanes::splat(0.0); 3];
        for l in 0..LANES {
            let (v, d) = self.door_row(&[s[0].0[l], s[1].0[l], s[2].0[l]]);
            k.0[l] = v;
            for c in 0..3 {
                dk[c].0[l] = d[c];
            }
        }
        let x = [
            s[0],
            s[1],
            s[2],
            k,
            Lanes::splat(base[0]),
            Lanes::splat(base[1]),
            Lanes::splat(self.elbow),
        ];
        let r = rigid_lanes(&self.p, &x);
        let mut d = [[Lanes::splat(0.0); 3]; 3];
        for (i, row) in r.iter().enumerate() {
            for c in 0..3 {
                for l in 0..LANES {
                    d[i][c].0[l] = row[1 + c].0[l] + row[4].0[l] * dk[c].0[l];
                }
            }
        }
        (r.map(|row| row[0]), d)
    }

    /// K_φ and ∂K_φ/∂(φ, φ̇, φ̈): `door_load` and its partials written out
    /// (the spring's rate, the damping plus the dry friction's slope, the
    /// inertia); [`RigidThree::torque_grad_chained`] takes them by dual
    /// numbers, and the tests compare the two.
    fn door_row(&self, s: &DoorState) -> (f64, [f64; 3]) {
        let m = &self.door;
        let th = (s[1] / m.friction_smoothing).tanh();
        let k = door_load(m, s[0], s[1], s[2]);
        let slope = m.closer_damping
            + m.friction_viscous
            + m.friction_coulomb * (1.0 - th * th) / m.friction_smoothing;
        (k, [m.closer_stiffness, slope, m.hinge_inertia()])
    }

    /// The reference path of [`RigidThree::torque_grad`]: θ, θ̇, θ̈ by dual
    /// numbers, then the generated `min_norm_torque_grad` by the chain
    /// rule (the tests compare the two).
    pub fn torque_grad_chained(&self, s: &DoorState, base: &Base) -> ([f64; 3], [[f64; 3]; 3]) {
        let q = self.joints_dual(s, base);
        let k = self.k_phi([seed(s[0], 0), seed(s[1], 1), seed(s[2], 2)]);
        let re = |r: &[D3; 3]| r.map(|v| v.re);
        let (th, thd, thdd) = (re(&q[0]), re(&q[1]), re(&q[2]));
        let tau = nlink3::min_norm_torque(&self.p, &th, &thd, &thdd, s[0], k.re);
        let g = nlink3::min_norm_torque_grad(&self.p, &th, &thd, &thdd, s[0], k.re);
        // x = (θ, θ̇, θ̈, φ, K_φ): their partials with respect to the state.
        let mut dx = [[0.0; 3]; 11];
        for (r, row) in q.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                dx[3 * r + i] = eps(v);
            }
        }
        dx[9] = [1.0, 0.0, 0.0];
        dx[10] = eps(&k);
        let mut d_tau = [[0.0; 3]; 3];
        for (i, row) in d_tau.iter_mut().enumerate() {
            for (c, out) in row.iter_mut().enumerate() {
                *out = (0..11).map(|k| g[i][k] * dx[k][c]).sum();
            }
        }
        (tau, d_tau)
    }

    /// The whole sample: joints, τ, and the hand's force and moment on the
    /// leaf from the constraint forces λ, A_θᵀλ = K_θ − τ (None where A_θ
    /// is singular).
    pub fn sample(&self, s: &DoorState, base: &Base) -> Sample3 {
        let j = self.joints(s, base);
        let k = self.k_phi(*s);
        let tau = nlink3::min_norm_torque(&self.p, &j.theta, &j.theta_d, &j.theta_dd, s[0], k);
        let k_theta = nlink3::inverse_dynamics(&self.p, &j.theta, &j.theta_d, &j.theta_dd);
        let a = nlink3::jacobian(&self.p, &j.theta);
        let a_t = Matrix3::from_fn(|r, c| a[c][r]);
        let rhs = Vector3::from_fn(|r, _| k_theta[r] - tau[r]);
        let lambda = a_t.lu().solve(&rhs).unwrap_or(Vector3::repeat(f64::NAN));
        // The door pushes the hand with λ: the hand pushes the door with −λ.
        Sample3 {
            joints: j,
            tau,
            force: [-lambda[0], -lambda[1]],
            moment: -lambda[2],
        }
    }
}

fn seed(x: f64, i: usize) -> D3 {
    let mut v = SVector::<f64, 3>::zeros();
    v[i] = 1.0;
    DualVec::new(x, Derivative::some(v))
}

/// x with ∂x/∂φ = d.
fn with_phi(x: f64, d: f64) -> D3 {
    DualVec::new(x, Derivative::some(SVector::<f64, 3>::new(d, 0.0, 0.0)))
}

fn eps(x: &D3) -> [f64; 3] {
    x.eps.0.as_ref().map_or([0.0; 3], |v| [v[0], v[1], v[2]])
}

/// `rigid_kernel_lanes` with the widest instructions the CPU has (plain
/// IEEE operations either way, so the same bits).
fn rigid_lanes(p: &nlink3::Params, x: &[Lanes; 7]) -> [[Lanes; 5]; 3] {
    match wide() {
        // SAFETY: `wide` checked that the CPU has the extension.
        #[cfg(target_arch = "x86_64")]
        Wide::Avx512 => unsafe { rigid_avx512(p, x) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Wide::Avx2 => unsafe { rigid_avx2(p, x) },
        _ => nlink3::rigid_kernel_lanes(p, x),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn rigid_avx2(p: &nlink3::Params, x: &[Lanes; 7]) -> [[Lanes; 5]; 3] {
    nlink3::rigid_kernel_lanes(p, x)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn rigid_avx512(p: &nlink3::Params, x: &[Lanes; 7]) -> [[Lanes; 5]; 3] {
    nlink3::rigid_kernel_lanes(p, x)
}

/// x of the generated rigid-grasp functions at one state.
fn rigid_input(r: &RigidThree, s: &DoorState, base: &Base) -> ([f64; 7], [f64; 3]) {
    let (k, dk) = r.door_row(s);
    ([s[0], s[1], s[2], k, base[0], base[1], r.elbow], dk)
}

impl ArmModel<3> for RigidThree {
    fn name(&self) -> String {
        "generated::nlink3 (rigid grasp)".to_owned()
    }
    fn elbow(&self) -> f64 {
        self.elbow
    }
    fn on_branch(&self, elbow: f64) -> Self {
        RigidThree {
            elbow,
            ..self.clone()
        }
    }
    fn hinge_inertia(&self) -> f64 {
        self.door.hinge_inertia()
    }
    fn knob_distance(&self) -> f64 {
        self.door.l3
    }
    fn link_lengths(&self) -> [f64; 3] {
        [
            self.p.link1_length,
            self.p.link2_length,
            self.p.link3_length,
        ]
    }
    fn reach(&self, task: &Task) -> Reachability {
        let (m, delta) = self.virtual_arm();
        Reachability::new(&m, task).turned(delta)
    }

    fn sample(&self, s: &DoorState, base: &Base) -> Sample<3> {
        let k = RigidThree::sample(self, s, base);
        Sample {
            theta: k.joints.theta,
            theta_d: k.joints.theta_d,
            theta_dd: k.joints.theta_dd,
            tau: k.tau,
            force: k.force,
            moment: Some(k.moment),
        }
    }
    fn torque_states(&self, s: &[DoorState; LANES], base: &Base) -> [[f64; 3]; LANES] {
        let x = [0, 1, 2].map(|c| Lanes(std::array::from_fn(|l| s[l][c])));
        let g = ArmModel::torque_grad_lanes(self, &x, base);
        std::array::from_fn(|l| g.tau.map(|v| v.0[l]))
    }
    #[inline]
    fn torque_grad_lanes(&self, s: &[Lanes; 3], base: &Base) -> TorqueGradLanes<3> {
        let (tau, d_tau) = RigidThree::torque_grad_lanes(self, s, base);
        TorqueGradLanes { tau, d_tau }
    }
    fn torque_base_grad(&self, s: &DoorState, base: &Base) -> TorqueBaseGrad<3> {
        let (tau, d) = self.torque_grad(s, base);
        let (x, _) = rigid_input(self, s, base);
        let b = nlink3::rigid_base_grad(&self.p, &x);
        TorqueBaseGrad {
            tau,
            d_tau: std::array::from_fn(|i| [d[i][0], d[i][1], d[i][2], b[i][1], b[i][2]]),
        }
    }
    fn rate_grad(&self, s: &DoorState, base: &Base) -> RateGrad<3> {
        let q = self.joints_dual(s, base);
        RateGrad {
            rate: q[1].map(|v| v.re),
            d_rate: q[1].map(|v| eps(&v)),
        }
    }
    fn force_grad(&self, s: &DoorState, base: &Base) -> ([f64; 2], [[f64; 3]; 2]) {
        let (x, dk) = rigid_input(self, s, base);
        let w = nlink3::rigid_wrench(&self.p, &x);
        let row = |i: usize| [0, 1, 2].map(|c| w[i][1 + c] + w[i][4] * dk[c]);
        ([w[0][0], w[1][0]], [row(0), row(1)])
    }

    fn pose(&self, phi: f64, base: &Base) -> [f64; 3] {
        RigidThree::pose(self, phi, base)
    }
    fn joint_points(&self, phi: f64, base: &Base) -> [[f64; 2]; 3] {
        let th = RigidThree::pose(self, phi, base);
        let (a1, a12) = (th[0], th[0] + th[1]);
        let elbow = [
            base[0] + self.p.link1_length * a1.cos(),
            base[1] + self.p.link1_length * a1.sin(),
        ];
        let wrist = [
            elbow[0] + self.p.link2_length * a12.cos(),
            elbow[1] + self.p.link2_length * a12.sin(),
        ];
        [*base, elbow, wrist]
    }
}
