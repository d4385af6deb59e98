//! Range checks on a file serde has read: every number in its plausible
//! range (ranges.rs), centres of mass on their links, the task well posed.

use crate::error::Fault;
use crate::ranges::{num, range_of};
use crate::schema::Raw;
use crate::{
    ArmLimits, Elbow, Geometry, Mechanism, ParamsFile, Task, ELBOW_POSITIVE, MAX_SEGMENTS,
    MECHANISM_KEYS, N_PARAMS,
};

/// Checks every field of `raw`; the first problem found is the error.
/// For three links the file's two-link fields (`mechanism.l1` … `i2`)
/// hold links 1 and 2: only the door, the task and the elbow mean anything
/// there, and `arm` is the arm.
pub(crate) fn validate(raw: Raw) -> Result<ParamsFile, Fault> {
    if let Some(name) = &raw.name {
        if !is_identifier(name) {
            return Err(Fault::value(
                "name",
                format!("{name:?}"),
                "must be a lowercase Rust identifier ([a-z_][a-z0-9_]*)",
            ));
        }
    }
    // The arm in either form; the runtime solves the two-link hinge arm,
    // which the `[[arm.link]]` form then gives as the paper's keys.
    let mut raw = raw;
    let mut arm = crate::arm::read(&raw.arm)?;
    if let Some(why) = arm.unsupported() {
        let (field, value) = if arm.link_form {
            ("arm.link", format!("{} links", arm.n()))
        } else {
            ("arm.grasp", format!("{:?}", arm.grasp.name()))
        };
        return Err(Fault::value(field, value, why));
    }
    crate::arm::as_paper_form(&mut raw.arm, &arm);
    // Two links as tables are the paper's keys exactly.
    let arm_form = arm.link_form;
    if arm.n() == 2 {
        arm.link_form = false;
    }
    let (a, d) = (&raw.arm, &raw.door);
    let c = &d.closer;
    let given = |v: Option<f64>| v.expect("crate::arm::read checked the paper's keys");
    let file_values: [f64; N_PARAMS - 1] = [
        given(a.l1),
        given(a.l2),
        given(a.m1),
        given(a.m2),
        given(a.c1),
        given(a.c2),
        given(a.i1),
        given(a.i2),
        d.l3,
        d.mass,
        d.com,
        d.inertia,
        c.preload,
        c.stiffness,
        c.damping,
        d.friction_viscous,
        d.friction_coulomb,
        d.friction_smoothing,
    ];
    // Every key within its plausible range (ranges.rs): the bodies may
    // not be negative, a closer or friction may be absent, and the
    // closer's spring rate may be negative (real closers' moment falls as
    // the door opens), as long as it never pulls the door open (below).
    for ((sec, key), v) in MECHANISM_KEYS.iter().zip(file_values) {
        in_range(&format!("{sec}.{key}"), v)?;
    }
    // The elbow branch, the last key, is the file's string `arm.elbow`
    // (below): the paper's until then.
    let mut values = [ELBOW_POSITIVE; N_PARAMS];
    values[..N_PARAMS - 1].copy_from_slice(&file_values);
    let mut mechanism = Mechanism::from_values(values);
    for (field, com, len) in [
        ("arm.c1", mechanism.c1, mechanism.l1),
        ("arm.c2", mechanism.c2, mechanism.l2),
        ("door.com", mechanism.door_com, mechanism.l3),
    ] {
        if com > len {
            return Err(Fault::value(
                field,
                num(com),
                format!(
                    "the centre of mass lies outside its link (length {})",
                    num(len)
                ),
            ));
        }
    }

    let t = &raw.task;
    let open = c.preload + c.stiffness * t.final_angle;
    if open < 0.0 {
        return Err(Fault::value(
            "door.closer.stiffness",
            num(c.stiffness),
            format!(
                "the closer's moment preload + stiffness·φ would be {} N m at the final \
                 angle: a closer may weaken as the door opens but never pull it open",
                num(open)
            ),
        ));
    }
    in_range("task.duration", t.duration)?;
    if t.final_angle >= std::f64::consts::PI {
        return Err(Fault::value(
            "task.final_angle",
            num(t.final_angle),
            "must be below pi: the door cannot swing through the wall",
        ));
    }
    in_range("task.final_angle", t.final_angle)?;
    if t.segments < 1 || t.segments as u64 > MAX_SEGMENTS as u64 {
        return Err(Fault::value(
            "task.segments",
            t.segments,
            format!("must be between 1 and {MAX_SEGMENTS}"),
        ));
    }

    let limits = arm_limits(&raw.lists, arm.n(), t.base_heading)?;
    // The hand is part of the last link.
    let n = arm.n();
    let last_name = format!("arm.link.{n}.length");
    let last = if arm_form && n != 2 {
        (arm.links[n - 1].length, last_name.as_str())
    } else {
        (mechanism.l2, "arm.l2")
    };
    let geometry = geometry(&raw, &mechanism, last)?;
    let elbow = match raw.arm.elbow.as_deref() {
        None | Some("positive") => Elbow::Positive,
        Some("negative") => Elbow::Negative,
        Some("best") => Elbow::Best,
        Some(other) => {
            return Err(Fault::value(
                "arm.elbow",
                format!("{other:?}"),
                "must be \"positive\" (θ2 ≥ 0, the paper's), \"negative\" or \"best\"",
            ))
        }
    };
    // "best" solves both, starting from the paper's.
    mechanism.elbow = if elbow == Elbow::Negative {
        crate::ELBOW_NEGATIVE
    } else {
        ELBOW_POSITIVE
    };

    let mut runtime: Vec<String> = Vec::new();
    for s in raw.codegen.map(|c| c.runtime).unwrap_or_default() {
        if !MECHANISM_KEYS
            .iter()
            .any(|(sec, key)| format!("{sec}.{key}") == s)
        {
            return Err(Fault::value(
                "codegen.runtime",
                format!("{s:?}"),
                "not a mechanism parameter (expected e.g. \"door.mass\")",
            ));
        }
        if !runtime.contains(&s) {
            runtime.push(s);
        }
    }

    let file = ParamsFile {
        name: raw.name,
        mechanism,
        task: Task {
            duration: t.duration,
            final_angle: t.final_angle,
            segments: t.segments as usize,
        },
        runtime,
        arm,
        limits,
        geometry,
        elbow,
    };
    Ok(file)
}

/// The solid shapes, where the file gives any of their keys; checked so
/// that every base is not a collision by construction.
fn geometry(raw: &Raw, m: &Mechanism, last: (f64, &str)) -> Result<Option<Geometry>, Fault> {
    let (a, d) = (&raw.arm, &raw.door);
    let base_radius = raw.robot.as_ref().and_then(|r| r.base_radius);
    let wall = raw.room.as_ref().and_then(|r| r.wall);
    let given = [
        base_radius,
        a.link_radius,
        a.hand_length,
        d.width,
        d.thickness,
    ];
    if given.iter().all(Option::is_none) && wall.is_none() {
        return Ok(None);
    }
    let length = |field: &str, v: Option<f64>| -> Result<f64, Fault> {
        match v {
            None => Ok(0.0),
            Some(v) => in_range(field, v),
        }
    };
    let g = Geometry {
        base_radius: length("robot.base_radius", base_radius)?,
        link_radius: length("arm.link_radius", a.link_radius)?,
        hand_length: length("arm.hand_length", a.hand_length)?,
        door_width: match d.width {
            None => m.l3,
            w => length("door.width", w)?,
        },
        door_thickness: length("door.thickness", d.thickness)?,
        wall: wall.unwrap_or(false),
    };
    if g.door_width < m.l3 {
        return Err(Fault::value(
            "door.width",
            g.door_width,
            format!(
                "must be at least door.l3 = {}: the knob is on the leaf",
                m.l3
            ),
        ));
    }
    if g.hand_length > last.0 {
        return Err(Fault::value(
            "arm.hand_length",
            g.hand_length,
            format!(
                "must be at most {} = {}: the hand is part of the last link",
                last.1,
                num(last.0)
            ),
        ));
    }
    let touch = g.link_radius + 0.5 * g.door_thickness;
    if touch > 0.0 && g.hand_length <= touch {
        return Err(Fault::value(
            "arm.hand_length",
            g.hand_length,
            format!(
                "must exceed arm.link_radius + door.thickness/2 = {touch} m: the knob is on the \
                 leaf's centre line, so a shorter hand would put link 2 on the leaf whatever \
                 the motion"
            ),
        ));
    }
    Ok(Some(g))
}

/// The optional per-joint lists of an arm of `n` joints and the heading,
/// checked.
fn arm_limits(
    lists: &std::collections::BTreeMap<&'static str, crate::schema::JointList>,
    n: usize,
    heading: Option<f64>,
) -> Result<ArmLimits, Fault> {
    let mut l = ArmLimits::unlimited(n);
    for &key in crate::JOINT_LISTS {
        let Some(values) = crate::arm::joint_list(lists, key, n)? else {
            continue;
        };
        match key {
            "arm.torque_max" => l.torque_max = Some(values),
            "arm.joint_min" => l.joint_min = values,
            "arm.joint_max" => l.joint_max = values,
            _ => {
                l.motion.insert(key.to_owned(), values);
            }
        }
    }
    // Named as the file gives them: per link, or as `[arm]` lists.
    let field = |key: &str, k: usize| match lists.get(key) {
        Some(g) if g.arm.is_none() => format!("arm.link.{}.{}", k + 1, &key[4..]),
        _ => format!("{key}[{k}]"),
    };
    for k in 0..n {
        if l.joint_min[k] >= l.joint_max[k] {
            return Err(Fault::value(
                &field("arm.joint_max", k),
                num(l.joint_max[k]),
                format!(
                    "must be above {} = {}",
                    field("arm.joint_min", k),
                    num(l.joint_min[k])
                ),
            ));
        }
    }
    if let Some(h) = heading {
        l.base_heading = in_range("task.base_heading", h)?;
    }
    Ok(l)
}

/// `v` if it lies in `field`'s plausible range, else the fault naming both.
pub(crate) fn in_range(field: &str, v: f64) -> Result<f64, Fault> {
    let range = range_of(field).expect("every checked key has a range");
    match range.problem(v) {
        None => Ok(v),
        Some(p) => Err(Fault::value(field, num(v), p)),
    }
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some('a'..='z' | '_'))
        && chars.all(|c| matches!(c, 'a'..='z' | '0'..='9' | '_'))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::parse;

    const PAPER: &str = include_str!("../paper.toml");

    fn err(text: &str) -> String {
        parse(text, Path::new("x.toml")).unwrap_err().to_string()
    }

    #[test]
    fn paper_file_loads() {
        let p = parse(PAPER, Path::new("paper.toml")).unwrap();
        assert_eq!(p.name.as_deref(), Some("paper"));
        assert!((p.mechanism.hinge_inertia() - 4.51625).abs() < 1e-12);
        assert_eq!(p.task.segments, 4);
    }

    #[test]
    fn each_bad_field_is_named() {
        let cases: &[(&str, &str, &str)] = &[
            ("l1 = 0.5 ", "", "missing key `arm.l1`"),
            ("m2 = 1.55", "m2 = 1.55\nm3 = 1.0", "unknown key `arm.m3`"),
            ("l3 = 0.5 ", "l3 = 0.0 ", "`door.l3` = 0: must be positive"),
            (
                "l2 = 0.5 ",
                "l2 = -0.5 ",
                "`arm.l2` = -0.5: must be positive or zero",
            ),
            (
                "mass = 32.1",
                "mass = -1.0",
                "`door.mass` = -1: must be positive",
            ),
            (
                "i1 = 0.129",
                "i1 = nan",
                "`arm.i1` = NaN: must be a finite number",
            ),
            ("i2 = 0.0323", "i2 = \"x\"", "`arm.i2` has the wrong type"),
            (
                "c1 = 0.25",
                "c1 = 0.7",
                "`arm.c1` = 0.7: the centre of mass lies outside",
            ),
            ("segments = 4", "segments = 0", "`task.segments` = 0"),
            ("duration = 2.0", "duration = -2.0", "`task.duration` = -2"),
        ];
        for (from, to, want) in cases {
            assert!(PAPER.contains(from), "{from}");
            let got = err(&PAPER.replacen(from, to, 1));
            assert!(got.contains(want), "{from} -> {to}: {got}");
        }
    }

    #[test]
    fn not_toml_is_refused() {
        assert!(err("this is [not toml").contains("not valid TOML"));
    }

    #[test]
    fn types_are_named_in_words() {
        let p = PAPER.replacen("segments = 4", "segments = 4.5", 1);
        assert!(err(&p).contains("`task.segments` has the wrong type: expected an integer"));
        let p = PAPER.replacen("[door]", "door = 3\n[doorx]", 1);
        assert!(err(&p).contains("door"), "{}", err(&p));
        let p = PAPER.replacen("runtime = []", "runtime = [1]", 1);
        assert!(err(&p).contains("`codegen.runtime"), "{}", err(&p));
    }

    #[test]
    fn the_closer_and_friction_are_optional_and_checked() {
        let p = parse(PAPER, Path::new("x.toml")).unwrap();
        assert!(p.mechanism.door_is_free());
        assert_eq!(p.mechanism.friction_smoothing, crate::DEFAULT_SMOOTHING);
        let with = PAPER.replacen(
            "[task]",
            "[door.closer]\npreload = 20.0\nstiffness = 4.0\n\n[task]",
            1,
        );
        let m = parse(&with, Path::new("x.toml")).unwrap().mechanism;
        assert_eq!(
            (m.closer_preload, m.closer_stiffness, m.closer_damping),
            (20.0, 4.0, 0.0)
        );
        assert!(!m.door_is_free());
        let bad = PAPER.replacen("[task]", "[door.closer]\npreload = -1.0\n\n[task]", 1);
        assert!(err(&bad).contains("`door.closer.preload` = -1: must be positive or zero"));
        let bad = PAPER.replacen("[task]", "[door.closer]\nspring = 1.0\n\n[task]", 1);
        assert!(
            err(&bad).contains("unknown key `door.closer.spring`"),
            "{}",
            err(&bad)
        );
        let weakening = PAPER.replacen(
            "[task]",
            "[door.closer]\npreload = 18.0\nstiffness = -7.0\n\n[task]",
            1,
        );
        assert_eq!(
            parse(&weakening, Path::new("x.toml"))
                .unwrap()
                .mechanism
                .closer_stiffness,
            -7.0
        );
        let pulling = PAPER.replacen(
            "[task]",
            "[door.closer]\npreload = 5.0\nstiffness = -7.0\n\n[task]",
            1,
        );
        assert!(
            err(&pulling).contains("never pull it open"),
            "{}",
            err(&pulling)
        );
        let bad = PAPER.replacen(
            "inertia = 2.51",
            "inertia = 2.51\nfriction_smoothing = 0.0",
            1,
        );
        assert!(err(&bad).contains("`door.friction_smoothing` = 0: must be positive"));
    }

    #[test]
    fn name_and_codegen_are_optional_at_run_time() {
        let p = PAPER
            .replacen("name = \"paper\"", "", 1)
            .replacen("[codegen]", "", 1)
            .replacen("runtime = []", "", 1);
        let f = parse(&p, Path::new("x.toml")).unwrap();
        assert_eq!(f.name, None);
        assert!(f.runtime.is_empty());
    }
}
