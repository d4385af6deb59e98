//! One base of the three-link rigid arm end to end: reach (the paper's
//! analytic check on links 1–2, see [`super::kernel`]) → joint ranges along
//! the arc → quadrature rule → motion solve from the structured starts →
//! the check that J is its motion's integral → torque limits and the door
//! stop, checked on the solved motion.
//!
//! What the two-link runtime does that this does not (docs/nlink.md): no
//! solve at a singular base (links 1–2 stretched or folded at an end), no
//! torque limit, force limit or door stop *as constraints* (they are
//! checked and reported, and a base that breaks one is not a best base),
//! no body geometry.

use door_params::{Arm, Geometry, SolvedArm, Task};

use crate::base::{candidate, AUTO_STARTS_WITH_CLOSER};
use crate::dynamics::reach::{Reach, Reachability};
use crate::dynamics::Base;
use crate::geometry::{Contact, Scene};
use crate::limits::joints::wrap;
use crate::limits::PathBound;
use crate::motion::kronrod::{self, Target};
use crate::motion::{NodeMaps, QuadOptions, RestEnds, SplineKind, SplineMap, Subspace};
use crate::solve::SolverOptions;

use super::kernel::{RigidThree, Sample3};
use super::solve::{best_of, Motion3};

/// J and the dense integral of the solved motion's τ² may differ by this
/// (relative) before the rule is refined.
pub const CHECK_REL: f64 = 1e-6;
/// Refinements of the rule (GL nodes per piece doubled) before a base is
/// unresolved.
pub const MAX_ROUNDS: usize = 3;
/// φ samples of the joint-range check along the arc.
pub const RANGE_SAMPLES: usize = 2001;

/// Why a base has no cost, or that it has one.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Status3 {
    Ok,
    /// The wrist's circle leaves links 1–2's annulus.
    Unreachable {
        excess: f64,
    },
    /// Links 1–2 stretched or folded at an end of the motion (the paper's
    /// S): the three-link solve does not treat it.
    Singular,
    /// A joint leaves its range somewhere along the arc.
    JointRange {
        joint: usize,
        phi: f64,
        theta: f64,
    },
    /// The robot meets the door or the wall somewhere along the arc,
    /// whatever the motion (the pose is a function of φ).
    Collides {
        contact: Contact,
        phi: f64,
    },
    /// J and the dense integral of the motion's τ² still differ.
    Unresolved {
        quadrature_cost: f64,
        dense_cost: f64,
    },
    /// No start ended with a finite cost, or the rule would need too many
    /// nodes.
    Failed {
        reason: String,
    },
}

/// What the solved motion does beside its cost.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Peaks3 {
    /// max |τ_k| [N m].
    pub tau: [f64; 3],
    /// max ‖F‖, the hand's force on the leaf [N].
    pub force: f64,
    /// max |moment| of the hand on the leaf [N m].
    pub moment: f64,
    /// min and max of φ(t) [rad].
    pub phi_range: [f64; 2],
}

/// The outcome at one base.
#[derive(Clone, Debug, PartialEq)]
pub struct Result3 {
    pub base: Base,
    pub status: Status3,
    pub motion: Option<Motion3>,
    /// The dense integral of the solved motion's τ².
    pub dense_cost: Option<f64>,
    /// Quadrature nodes of the final rule.
    pub nodes: usize,
    pub peaks: Option<Peaks3>,
    /// |τ_k| ≤ torque_max_k along the motion (true without limits).
    pub within_torque_limits: bool,
    /// 0 ≤ φ(t) ≤ φ_T along the motion.
    pub within_door_stop: bool,
    /// With a body: the least clearance over φ ∈ [0, φ_T] and where.
    pub clearance: Option<(Contact, f64)>,
}

impl Result3 {
    /// J where the base is solved and every check holds.
    pub fn usable_cost(&self) -> Option<f64> {
        let ok = self.status == Status3::Ok && self.within_torque_limits && self.within_door_stop;
        // (within_door_stop is true when the options drop the stop.)
        self.motion.as_ref().filter(|_| ok).map(|m| m.cost)
    }
}

/// Choices of a three-link run.
#[derive(Clone, Debug, PartialEq)]
pub struct Options3 {
    pub quad: QuadOptions,
    pub solver: SolverOptions,
    /// Structured starts per solve (1: the single cubic).
    pub starts: usize,
    /// |τ_k| bounds [N m], one per joint, if any.
    pub torque_max: Option<[f64; 3]>,
    /// The base's yaw: θ1 in the base frame is the world θ1 minus it.
    pub heading: f64,
    /// Whether a usable base keeps 0 ≤ φ(t) ≤ φ_T (held by the barrier).
    pub door_stop: bool,
    /// The robot's and the room's solid shapes, if any: every base is
    /// checked along the arc before any solve.
    pub geometry: Option<Geometry>,
}

impl Options3 {
    /// A file's defaults, as `door-opt` runs them: one start for a free
    /// door, [`AUTO_STARTS_WITH_CLOSER`] with a closer or friction; the
    /// links' torque limits; the file's heading; the door stop on.
    pub fn for_file(s: &SolvedArm) -> Options3 {
        let torque_max: Option<Vec<f64>> = s.arm.links.iter().map(|l| l.torque_max).collect();
        Options3 {
            quad: QuadOptions::default(),
            solver: SolverOptions::default(),
            starts: if s.source.file.mechanism.door_is_free() {
                1
            } else {
                AUTO_STARTS_WITH_CLOSER
            },
            torque_max: torque_max.map(|t| [t[0], t[1], t[2]]),
            heading: s.source.file.limits.base_heading,
            door_stop: true,
            geometry: s.source.file.geometry,
        }
    }
}

/// The three-link rigid arm on one door and task.
pub struct Solver3 {
    kernel: RigidThree,
    arm: Arm,
    task: Task,
    map: SplineMap,
    sub: Subspace,
    reach: Reachability,
    /// The door stop's bounds and its strictly feasible start (the single
    /// cubic), and whether the door is free.
    stop: Option<([PathBound; 2], Vec<f64>, bool)>,
    /// The virtual arm's base is R(−δ) b.
    delta: f64,
    opts: Options3,
}

impl Solver3 {
    pub fn new(kernel: RigidThree, arm: &Arm, task: &Task, opts: Options3) -> Self {
        let (virtual_arm, delta) = kernel.virtual_arm();
        let map = SplineMap::new(task);
        let sub = Subspace::new(&map, SplineKind::Quintic, RestEnds::NONE)
            .expect("a rest-free quintic subspace always exists");
        let cubic = sub.project(&map.scale(&map.initial_phi()));
        let free = kernel.door().door_is_free();
        let stop = opts
            .door_stop
            .then(|| (PathBound::door_stop(&map, &sub), cubic, free));
        Solver3 {
            stop,
            reach: Reachability::new(&virtual_arm, task),
            kernel,
            arm: arm.clone(),
            task: *task,
            map,
            sub,
            delta,
            opts,
        }
    }

    pub fn kernel(&self) -> &RigidThree {
        &self.kernel
    }

    pub fn task(&self) -> &Task {
        &self.task
    }

    pub fn spline(&self) -> &SplineMap {
        &self.map
    }

    pub fn options(&self) -> &Options3 {
        &self.opts
    }

    /// b in the virtual two-link arm's frame.
    fn virtual_base(&self, b: &Base) -> Base {
        let (s, c) = (-self.delta).sin_cos();
        [c * b[0] - s * b[1], s * b[0] + c * b[1]]
    }

    /// (φ, θ) at [`RANGE_SAMPLES`] angles over [0, φ_T]: what the base's
    /// checks along the arc read.
    fn arc(&self, base: &Base) -> Vec<(f64, [f64; 3])> {
        let n = RANGE_SAMPLES - 1;
        (0..=n)
            .map(|i| {
                let phi = self.task.final_angle * i as f64 / n as f64;
                (phi, self.kernel.pose(phi, base))
            })
            .collect()
    }

    /// The least clearance of the robot's bodies from the leaf and the
    /// wall over the arc's poses, and where.
    fn clearance(&self, base: &Base, arc: &[(f64, [f64; 3])], g: &Geometry) -> (Contact, f64) {
        let scene = Scene::new(self.kernel.door(), g);
        let p = self.kernel.params();
        let mut best: Option<(Contact, f64)> = None;
        for &(phi, th) in arc {
            let (a1, a12) = (th[0], th[0] + th[1]);
            let elbow = [
                base[0] + p.link1_length * a1.cos(),
                base[1] + p.link1_length * a1.sin(),
            ];
            let wrist = [
                elbow[0] + p.link2_length * a12.cos(),
                elbow[1] + p.link2_length * a12.sin(),
            ];
            let hand = scene.knob(phi);
            let (bodies, n) = scene.bodies_of_chain(&[*base, elbow, wrist], hand, p.link3_length);
            let c = scene.contact_of(&bodies[..n], phi);
            if best.is_none_or(|(b, _)| c.clearance < b.clearance) {
                best = Some((c, phi));
            }
        }
        best.expect("at least one angle")
    }

    /// The first joint outside its range over the arc's poses, if any.
    fn joint_range(&self, arc: &[(f64, [f64; 3])]) -> Option<Status3> {
        for &(phi, th) in arc {
            let mut th = th;
            th[0] = wrap(th[0] - self.opts.heading);
            for (k, (t, l)) in th.iter().zip(&self.arm.links).enumerate() {
                if !(*t >= l.joint_min && *t <= l.joint_max) {
                    return Some(Status3::JointRange {
                        joint: k + 1,
                        phi,
                        theta: *t,
                    });
                }
            }
        }
        None
    }

    /// Solves one base, from the structured starts and `warm` (a
    /// neighbour's y) when given.
    pub fn solve_at(&self, base: Base, warm: Option<&[f64]>) -> Result3 {
        let warm: Vec<&[f64]> = warm.into_iter().collect();
        self.solve_warm(&base, &warm, self.opts.starts)
    }

    /// [`Solver3::solve_at`] from the first `starts` structured starts
    /// and every motion of `warm`.
    pub fn solve_warm(&self, base: &Base, warm: &[&[f64]], starts: usize) -> Result3 {
        let base = *base;
        let mut out = Result3 {
            base,
            status: Status3::Ok,
            motion: None,
            dense_cost: None,
            nodes: 0,
            peaks: None,
            within_torque_limits: true,
            within_door_stop: true,
            clearance: None,
        };
        let vb = self.virtual_base(&base);
        let (margins, interior) = match self.reach.check(&vb) {
            Reach::Unreachable { excess, .. } => {
                out.status = Status3::Unreachable { excess };
                return out;
            }
            Reach::Singular { .. } => {
                out.status = Status3::Singular;
                return out;
            }
            Reach::Usable {
                margins, interior, ..
            } => (margins, interior),
        };
        let arc = self.arc(&base);
        if let Some(s) = self.joint_range(&arc) {
            out.status = s;
            return out;
        }
        if let Some(g) = &self.opts.geometry {
            let (contact, phi) = self.clearance(&base, &arc, g);
            out.clearance = Some((contact, phi));
            if contact.clearance < 0.0 {
                out.status = Status3::Collides { contact, phi };
                return out;
            }
        }
        let window = self.reach.phi_window(&vb);
        let (duration, segments) = (self.task.duration, self.task.segments);
        // Where the knob passes so near the reach limit mid-motion that the
        // rule would pass the node cap, start from the cap: the check on
        // the solved motion (below) says whether that resolves it.
        let q = &self.opts.quad;
        let floor = q.interior_factor / q.max_nodes_per_segment as f64;
        let Some(mut rule) = q.rule(duration, segments, margins, interior.max(floor)) else {
            out.status = Status3::Failed {
                reason: "no quadrature rule within the node cap".into(),
            };
            return out;
        };
        let mut starts: Vec<(String, Vec<f64>)> = (0..starts.max(1))
            .map(|k| candidate(&self.map, &self.sub, k))
            .collect();
        for w in warm.iter().filter(|w| w.len() == self.sub.dim()) {
            starts.push(("neighbour".into(), w.to_vec()));
        }
        for round in 0..=MAX_ROUNDS {
            let maps = NodeMaps::new(&self.map, &self.sub, &rule);
            out.nodes = maps.len();
            let parts = (&self.map, &self.sub, &maps);
            let stop = self.stop.as_ref().map(|(b, c, f)| (b, c.as_slice(), *f));
            let solved = best_of(
                &self.kernel,
                base,
                window,
                parts,
                &self.opts.solver,
                stop,
                &starts,
            );
            let Some(m) = solved else {
                out.status = Status3::Failed {
                    reason: "no start has a finite cost".into(),
                };
                return out;
            };
            let dense = self.dense_cost(&base, &m.phi, &maps);
            out.dense_cost = dense;
            let agrees = dense.is_some_and(|d| (d - m.cost).abs() <= CHECK_REL * d.abs());
            if agrees || round == MAX_ROUNDS {
                if !agrees {
                    out.status = Status3::Unresolved {
                        quadrature_cost: m.cost,
                        dense_cost: dense.unwrap_or(f64::NAN),
                    };
                }
                self.checks(&mut out, &m);
                out.motion = Some(m);
                return out;
            }
            // Refine everywhere, from the solved motion.
            let parts: Vec<(f64, f64, usize)> =
                rule.parts.iter().map(|&(a, b, n)| (a, b, 2 * n)).collect();
            rule = crate::motion::Rule::from_parts(parts);
            starts = vec![(m.start.clone(), m.y.clone())];
        }
        unreachable!("the loop returns by its last round")
    }

    /// ∫ τᵀτ dt of the motion Φ by adaptive Gauss–Kronrod on the rule's
    /// pieces, to 1e−10 relative.
    fn dense_cost(&self, base: &Base, phi: &[f64], maps: &NodeMaps) -> Option<f64> {
        let traj = self.map.trajectory(phi);
        let spans: Vec<(f64, f64)> = maps.parts().iter().map(|p| (p.0, p.1)).collect();
        let target = Target {
            rel: 1e-10,
            max_leaves: 400,
            min_width: 1e-13 * self.task.duration,
        };
        let mut f = |t: &[f64], out: &mut [f64]| {
            for (o, &t) in out.iter_mut().zip(t) {
                let e = traj.eval(t);
                let tau = self.kernel.sample(&[e[0], e[1], e[2]], base).tau;
                *o = tau.iter().map(|v| v * v).sum();
            }
            true
        };
        kronrod::integrate(&spans, &target, &mut f).map(|i| i.value)
    }

    /// Samples of the solved motion at `n` uniform instants (t = 0 and T
    /// included): t, the door state and the sample.
    pub fn samples(&self, base: &Base, phi: &[f64], n: usize) -> Vec<(f64, [f64; 3], Sample3)> {
        let traj = self.map.trajectory(phi);
        let n = n.max(2);
        (0..n)
            .map(|i| {
                let t = self.task.duration * i as f64 / (n - 1) as f64;
                let e = traj.eval(t);
                let s = [e[0], e[1], e[2]];
                (t, s, self.kernel.sample(&s, base))
            })
            .collect()
    }

    /// Peaks on a dense uniform grid, and the torque limits and door stop.
    fn checks(&self, out: &mut Result3, m: &Motion3) {
        let mut p = Peaks3 {
            tau: [0.0; 3],
            force: 0.0,
            moment: 0.0,
            phi_range: [f64::INFINITY, f64::NEG_INFINITY],
        };
        for (_, s, k) in self.samples(&out.base, &m.phi, 4001) {
            for (pk, t) in p.tau.iter_mut().zip(k.tau) {
                *pk = pk.max(t.abs());
            }
            p.force = p.force.max(k.force[0].hypot(k.force[1]));
            p.moment = p.moment.max(k.moment.abs());
            p.phi_range = [p.phi_range[0].min(s[0]), p.phi_range[1].max(s[0])];
        }
        if let Some(lim) = self.opts.torque_max {
            out.within_torque_limits = p.tau.iter().zip(lim).all(|(t, l)| *t <= l);
        }
        let tol = 1e-9;
        out.within_door_stop = !self.opts.door_stop
            || (p.phi_range[0] >= -tol && p.phi_range[1] <= self.task.final_angle + tol);
        out.peaks = Some(p);
    }
}
