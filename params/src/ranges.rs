//! The plausible range of every physical key: wide enough for any real arm
//! or door and for the paper's own cases (the 3.87 g door of Remark 5,
//! Sec. VI-B's masses up to 10 t, a massless, zero-length link), narrow
//! enough that a typo (1e300, degrees for radians) is refused naming the
//! field instead of reaching the solver as an overflow. docs/params.md
//! lists them (a test keeps it in step).

/// A closed or half-open interval of one key's values, in its unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// "section.key" (arrays: every element).
    pub key: &'static str,
    pub lo: f64,
    pub hi: f64,
    /// Whether `lo` itself is refused (a length or mass that must be > 0).
    pub lo_open: bool,
    /// Whether `hi` itself is refused (the final angle, below π).
    pub hi_open: bool,
    pub unit: &'static str,
}

const fn closed(key: &'static str, lo: f64, hi: f64, unit: &'static str) -> Range {
    Range {
        key,
        lo,
        hi,
        lo_open: false,
        hi_open: false,
        unit,
    }
}

const fn positive(key: &'static str, hi: f64, unit: &'static str) -> Range {
    Range {
        key,
        lo: 0.0,
        hi,
        lo_open: true,
        hi_open: false,
        unit,
    }
}

/// 4π: a joint's range may span two turns either way, no more.
const TWO_TURNS: f64 = 4.0 * std::f64::consts::PI;

/// Every physical key's range. Arm links may be massless and of zero
/// length (N-link arms); a door is a body: a knob away from its hinge, a
/// mass, a centre of mass off the hinge and an inertia.
pub const RANGES: &[Range] = &[
    closed("arm.l1", 0.0, 10.0, "m"),
    closed("arm.l2", 0.0, 10.0, "m"),
    closed("arm.m1", 0.0, 1e5, "kg"),
    closed("arm.m2", 0.0, 1e5, "kg"),
    closed("arm.c1", 0.0, 10.0, "m"),
    closed("arm.c2", 0.0, 10.0, "m"),
    closed("arm.i1", 0.0, 1e5, "kg m^2"),
    closed("arm.i2", 0.0, 1e5, "kg m^2"),
    closed("arm.torque_max", 1e-3, 1e5, "N m"),
    closed("arm.joint_min", -TWO_TURNS, TWO_TURNS, "rad"),
    closed("arm.joint_max", -TWO_TURNS, TWO_TURNS, "rad"),
    closed("arm.joint_speed_max", 1e-3, 1e3, "rad/s"),
    closed("arm.link_radius", 0.0, 1.0, "m"),
    closed("arm.hand_length", 0.0, 10.0, "m"),
    closed("robot.base_radius", 0.0, 5.0, "m"),
    closed("door.l3", 1e-2, 10.0, "m"),
    closed("door.mass", 1e-6, 1e5, "kg"),
    positive("door.com", 10.0, "m"),
    closed("door.inertia", 1e-9, 1e5, "kg m^2"),
    closed("door.width", 0.0, 10.0, "m"),
    closed("door.thickness", 0.0, 1.0, "m"),
    closed("door.closer.preload", 0.0, 500.0, "N m"),
    closed("door.closer.stiffness", -500.0, 500.0, "N m/rad"),
    closed("door.closer.damping", 0.0, 1000.0, "N m s/rad"),
    closed("door.friction_viscous", 0.0, 1000.0, "N m s/rad"),
    closed("door.friction_coulomb", 0.0, 500.0, "N m"),
    closed("door.friction_smoothing", 1e-4, 100.0, "rad/s"),
    closed("task.duration", 1e-2, 1e4, "s"),
    // Below π: the door cannot swing through the wall.
    Range {
        key: "task.final_angle",
        lo: 0.0,
        hi: std::f64::consts::PI,
        lo_open: true,
        hi_open: true,
        unit: "rad",
    },
    closed("task.base_heading", -1000.0, 1000.0, "rad"),
];

/// The per-joint lists of a params file, by key: `[arm] key = [v1, …, vN]`
/// for an arm of N joints (what `--set key=v1,…,vN` puts), or per link,
/// `key = v` in every `[[arm.link]]` (the `[arm]` list wins where both
/// are given). Each value is in the key's range. Beside the torque limits
/// and the joint ranges, each key is a limit on the motion that
/// `door::limits` registers.
pub const JOINT_LISTS: &[&str] = &[
    "arm.torque_max",
    "arm.joint_min",
    "arm.joint_max",
    "arm.joint_speed_max",
];

/// The range of `key` ("section.key", or an array element "arm.joint_min[1]").
pub fn range_of(key: &str) -> Option<&'static Range> {
    let base = key.split('[').next().unwrap_or(key);
    RANGES.iter().find(|r| r.key == base)
}

impl Range {
    /// Whether `v` is inside.
    pub fn contains(&self, v: f64) -> bool {
        let lo = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let hi = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        v.is_finite() && lo && hi
    }

    /// "(0, 1e5] kg".
    pub fn text(&self) -> String {
        format!(
            "{}{}, {}{} {}",
            if self.lo_open { '(' } else { '[' },
            short(self.lo),
            short(self.hi),
            if self.hi_open { ')' } else { ']' },
            self.unit
        )
    }

    /// Why `v` is refused, or `None` when it is inside.
    pub fn problem(&self, v: f64) -> Option<String> {
        if self.contains(v) {
            return None;
        }
        let range = self.text();
        Some(if !v.is_finite() {
            "must be a finite number".to_owned()
        } else if v <= 0.0 && (self.lo > 0.0 || self.lo == 0.0 && self.lo_open) {
            format!("must be positive, in {range}")
        } else if v < 0.0 && self.lo == 0.0 {
            format!("must be positive or zero, in {range}")
        } else {
            format!("outside the plausible range {range}")
        })
    }
}

/// A range's end in at most six significant digits (4π as 12.5664).
fn short(v: f64) -> String {
    let s = num(v);
    if s.len() <= 8 {
        return s;
    }
    let t = format!("{v:.4}");
    t.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// `v` for a message: as typed where that is short, else in six
/// significant digits (2π as 6.28319) or e-notation, so that an absurd
/// input never prints as 300 digits.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        return format!("{v:e}");
    }
    let typed = format!("{v}");
    if typed.len() <= 10 || !a.is_finite() {
        return typed;
    }
    let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
    let t = format!("{v:.decimals$}");
    t.trim_end_matches('0').trim_end_matches('.').to_owned()
}
