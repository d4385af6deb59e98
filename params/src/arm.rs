//! The arm as a chain of N planar revolute links (issue 22): the
//! `[[arm.link]]` form of a params file, the paper's `[arm] l1 … i2` form
//! read as two links, the grasp, and which arms the runtime solves.
//!
//! Two forms, one meaning:
//!
//! ```toml
//! [arm]                       # the paper's: two links
//! l1 = 0.5
//! # … l2, m1, m2, c1, c2, i1, i2, torque_max = [a, b], …
//!
//! [[arm.link]]                # any N ≥ 2, one table per link from the base
//! length = 0.425
//! mass = 8.058
//! com = 0.2125
//! inertia = 0.12
//! joint_min = -3.0            # optional (all links or none)
//! joint_max = 3.0             # optional (all links or none)
//! torque_max = 150.0          # optional (all links or none)
//! ```
//!
//! A file giving both is refused, naming the keys. `[arm] grasp` is
//! `"hinge"` (the paper's free joint at the knob, 2 constraints) or
//! `"rigid"` (the hand held at `grasp_angle` from the leaf, 3 constraints),
//! so the closed chain keeps N − 1 or N − 2 degrees of freedom.

use std::collections::BTreeMap;

use crate::error::Fault;
use crate::ranges::{num, range_of};
use crate::schema::{self, JointList};

/// One link's body: joint k to joint k+1 (the last: to the hand). Its
/// joint's limits are the file's per-joint lists (`crate::ArmLimits`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Joint to the next joint (or the hand) [m].
    pub length: f64,
    /// [kg].
    pub mass: f64,
    /// Centre of mass, from the link's joint along the link [m].
    pub com: f64,
    /// Inertia about the centre of mass [kg m²].
    pub inertia: f64,
}

/// How the hand holds the knob.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Grasp {
    /// The paper's: a free revolute joint at the knob (2 constraints).
    #[default]
    Hinge,
    /// The hand's direction held at `angle` [rad] from the leaf's
    /// direction (hinge → knob) to the last link's (its joint → the hand),
    /// counter-clockwise positive (3 constraints).
    Rigid { angle: f64 },
}

impl Grasp {
    /// The number of constraints at the knob.
    pub fn constraints(&self) -> usize {
        match self {
            Grasp::Hinge => 2,
            Grasp::Rigid { .. } => 3,
        }
    }

    /// "hinge" or "rigid", as the file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Grasp::Hinge => "hinge",
            Grasp::Rigid { .. } => "rigid",
        }
    }
}

/// The arm of a params file, in either form.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// From the base out; at least two.
    pub links: Vec<Link>,
    pub grasp: Grasp,
    /// Whether the file used `[[arm.link]]` (for messages).
    pub link_form: bool,
}

impl Arm {
    /// N, the number of links (= joints).
    pub fn n(&self) -> usize {
        self.links.len()
    }

    /// Degrees of freedom of the closed chain arm + door: N joints and the
    /// door's φ, less the grasp's constraints (N − 1 hinge, N − 2 rigid).
    pub fn dof(&self) -> isize {
        self.n() as isize + 1 - self.grasp.constraints() as isize
    }

    /// Three links holding the knob rigidly: the other one-degree-of-freedom
    /// chain.
    pub fn is_three_rigid(&self) -> bool {
        self.n() == 3 && matches!(self.grasp, Grasp::Rigid { .. })
    }

    /// Why the runtime cannot solve this arm (it solves the one-degree-of-
    /// freedom chains: two links with a hinge grasp, three with a rigid
    /// one), or `None`. The message says what the arm would need.
    pub fn unsupported(&self) -> Option<String> {
        let (n, g, dof) = (self.n(), self.grasp.name(), self.dof());
        match (n, self.grasp) {
            (2, Grasp::Hinge) | (3, Grasp::Rigid { .. }) => None,
            _ if dof < 1 => Some(format!(
                "{n} links with a {g} grasp leave the door no motion ({dof} degrees of \
                 freedom); the runtime solves 2 links with a hinge grasp and 3 with a rigid one"
            )),
            _ => Some(format!(
                "{n} links with a {g} grasp leave the closed chain {dof} degrees of freedom \
                 (self-motion): the runtime would also have to plan {} joint coordinate{} \
                 beside the door's motion, which is the step after issue 22; the runtime \
                 solves 2 links with a hinge grasp and 3 with a rigid one",
                dof - 1,
                if dof == 2 { "" } else { "s" }
            )),
        }
    }
}

/// The paper's two-link keys, in the order their absence is reported.
const PAPER_KEYS: [&str; 8] = ["l1", "l2", "m1", "m2", "c1", "c2", "i1", "i2"];

/// Reads the arm from `[arm]`, in whichever form it is given, with every
/// link value checked and named. Refuses a mix of the forms, a bad grasp
/// and a rigid grasp of two links (the door could not move).
pub(crate) fn read(a: &schema::Arm) -> Result<Arm, Fault> {
    let paper = [a.l1, a.l2, a.m1, a.m2, a.c1, a.c2, a.i1, a.i2];
    let (links, link_form) = match &a.link {
        Some(list) => {
            let mixed: Vec<String> = PAPER_KEYS
                .iter()
                .zip(paper)
                .filter(|(_, v)| v.is_some())
                .map(|(k, _)| format!("arm.{k}"))
                .collect();
            if !mixed.is_empty() {
                return Err(Fault::value(
                    "arm.link",
                    format!("{} link table(s)", list.len()),
                    format!(
                        "the file mixes the two forms of the arm: `[[arm.link]]` tables and the \
                         paper's keys {}; give the arm one way (the paper's keys mean two links)",
                        mixed
                            .iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            (links_of(list)?, true)
        }
        None => {
            let mut v = [0.0; 8];
            for ((slot, key), given) in v.iter_mut().zip(PAPER_KEYS).zip(paper) {
                *slot = given.ok_or_else(|| Fault::Missing(format!("arm.{key}")))?;
            }
            let links = (0..2)
                .map(|k| Link {
                    length: v[k],
                    mass: v[2 + k],
                    com: v[4 + k],
                    inertia: v[6 + k],
                })
                .collect();
            (links, false)
        }
    };
    let grasp = match (a.grasp.as_deref(), a.grasp_angle) {
        (None | Some("hinge"), None) => Grasp::Hinge,
        (None | Some("hinge"), Some(angle)) => {
            return Err(Fault::value(
                "arm.grasp_angle",
                num(angle),
                "is the angle of a rigid grasp; this file's `arm.grasp` is \"hinge\" (the \
                 default), whose hand pivots freely: set `arm.grasp = \"rigid\"` or drop \
                 `arm.grasp_angle`",
            ))
        }
        (Some("rigid"), Some(angle)) => Grasp::Rigid {
            angle: in_range_as("arm.grasp_angle", "arm.joint_max", angle)?,
        },
        (Some("rigid"), None) => return Err(Fault::Missing("arm.grasp_angle".to_owned())),
        (Some(other), _) => {
            return Err(Fault::value(
                "arm.grasp",
                format!("{other:?}"),
                "must be \"hinge\" (a free joint at the knob, the paper's) or \"rigid\" (the \
                 hand held at `arm.grasp_angle` from the leaf)",
            ))
        }
    };
    let arm = Arm {
        links,
        grasp,
        link_form,
    };
    if arm.n() == 2 && arm.grasp != Grasp::Hinge {
        return Err(Fault::value(
            "arm.grasp",
            "\"rigid\"",
            "a rigid grasp of a 2-link arm leaves the door no motion: 2 joints and the door's \
             angle less 3 constraints is 0 degrees of freedom; use \"hinge\", or give 3 links \
             as `[[arm.link]]`",
        ));
    }
    Ok(arm)
}

/// The `[[arm.link]]` tables, checked: at least two, every value in its
/// range, each centre of mass on its link.
fn links_of(list: &[schema::Link]) -> Result<Vec<Link>, Fault> {
    if list.len() < 2 {
        return Err(Fault::value(
            "arm.link",
            format!("{} link table(s)", list.len()),
            "an arm needs at least 2 `[[arm.link]]` tables (the hand cannot reach a \
             moving knob with fewer)",
        ));
    }
    let mut out = Vec::with_capacity(list.len());
    for (k, l) in list.iter().enumerate() {
        // Links count from 1, as `--set arm.link.K.key` does.
        let f = |key: &str| format!("arm.link.{}.{key}", k + 1);
        let length = in_range_as(&f("length"), "arm.l1", l.length)?;
        let mass = in_range_as(&f("mass"), "arm.m1", l.mass)?;
        let com = in_range_as(&f("com"), "arm.c1", l.com)?;
        let inertia = in_range_as(&f("inertia"), "arm.i1", l.inertia)?;
        if com > length {
            return Err(Fault::value(
                &f("com"),
                num(com),
                format!(
                    "the centre of mass lies outside its link (length {})",
                    num(length)
                ),
            ));
        }
        out.push(Link {
            length,
            mass,
            com,
            inertia,
        });
    }
    Ok(out)
}

/// The per-joint list `key` for an arm of `n` joints: the `[arm]` list
/// (of exactly `n` values), else the links' values (given for every link
/// or for none), each in the key's range; None where the file gives none.
pub(crate) fn joint_list(
    lists: &BTreeMap<&'static str, JointList>,
    key: &str,
    n: usize,
) -> Result<Option<Vec<f64>>, Fault> {
    let Some(l) = lists.get(key) else {
        return Ok(None);
    };
    let short = key.strip_prefix("arm.").unwrap_or(key);
    let values = match &l.arm {
        Some(v) if v.len() != n => {
            return Err(Fault::value(
                key,
                format!("{} value{}", v.len(), if v.len() == 1 { "" } else { "s" }),
                format!("takes {n} values, one per joint"),
            ))
        }
        Some(v) => v.clone(),
        None => {
            let given = l.links.iter().filter(|v| v.is_some()).count();
            if given == 0 {
                return Ok(None);
            }
            if let Some(missing) = l.links.iter().position(Option::is_none) {
                return Err(Fault::value(
                    &format!("arm.link.{}.{short}", missing + 1),
                    "absent",
                    format!(
                        "{given} of the {} links give `{short}`: give it for every link or for \
                         none",
                        l.links.len()
                    ),
                ));
            }
            l.links.iter().flatten().copied().collect()
        }
    };
    for (k, v) in values.iter().enumerate() {
        let field = match &l.arm {
            Some(_) => format!("{key}[{k}]"),
            None => format!("arm.link.{}.{short}", k + 1),
        };
        in_range_as(&field, key, *v)?;
    }
    Ok(Some(values))
}

/// Writes an arm given as `[[arm.link]]` into the paper's keys (links 1
/// and 2), so that a two-link hinge arm's validation (and every result)
/// sees exactly the file it would have seen in the paper's form; for more
/// links those keys hold links 1 and 2, as `Mechanism` does.
pub(crate) fn as_paper_form(a: &mut schema::Arm, arm: &Arm) {
    if !arm.link_form {
        return;
    }
    let [p, q] = [arm.links[0], arm.links[1]];
    a.l1 = Some(p.length);
    a.l2 = Some(q.length);
    a.m1 = Some(p.mass);
    a.m2 = Some(q.mass);
    a.c1 = Some(p.com);
    a.c2 = Some(q.com);
    a.i1 = Some(p.inertia);
    a.i2 = Some(q.inertia);
    a.link = None;
}

/// `v` if it lies in `range`'s plausible range, else a fault naming `field`.
fn in_range_as(field: &str, range: &str, v: f64) -> Result<f64, Fault> {
    let r = range_of(range).expect("a known range");
    match r.problem(v) {
        None => Ok(v),
        Some(p) => Err(Fault::value(field, num(v), p)),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::{parse, parse_arm, Grasp};

    const PAPER: &str = include_str!("../paper.toml");

    /// The paper's arm as `[[arm.link]]` tables.
    const PAPER_LINKS: &str = "[[arm.link]]\nlength = 0.5\nmass = 6.19\ncom = 0.25\ninertia = 0.129\n\n\
                               [[arm.link]]\nlength = 0.5\nmass = 1.55\ncom = 0.25\ninertia = 0.0323\n";

    /// The paper's file with its `[arm]` table replaced by `arm`.
    fn with_arm(arm: &str) -> String {
        let start = PAPER.find("[arm]").unwrap();
        let end = PAPER.find("[door]").unwrap();
        format!("{}[arm]\n{arm}\n{}", &PAPER[..start], &PAPER[end..])
    }

    fn link(length: f64, extra: &str) -> String {
        format!(
            "[[arm.link]]\nlength = {length}\nmass = 2.0\ncom = {}\ninertia = 0.05\n{extra}\n",
            length / 2.0
        )
    }

    fn err(text: &str) -> String {
        parse(text, Path::new("x.toml")).unwrap_err().to_string()
    }

    #[test]
    fn two_links_as_tables_are_the_paper_file_exactly() {
        let a = parse(PAPER, Path::new("x.toml")).unwrap();
        let b = parse(&with_arm(PAPER_LINKS), Path::new("x.toml")).unwrap();
        assert_eq!(a, b);
        let limits = "joint_min = -3.0\njoint_max = 3.0\ntorque_max = 40.0";
        let text = with_arm(&format!("{}{}", link(0.5, limits), link(0.4, limits)));
        let f = parse(&text, Path::new("x.toml")).unwrap();
        assert_eq!(f.limits.torque_max, Some(vec![40.0, 40.0]));
        assert_eq!(f.limits.joint_min, [-3.0, -3.0]);
        assert_eq!((f.mechanism.l2, f.mechanism.c2), (0.4, 0.2));
        // And its table reads back as the same file.
        let t = crate::parse_table(f.to_table(), Path::new("x")).unwrap();
        assert_eq!(t, f);
    }

    #[test]
    fn mixing_the_forms_is_refused_naming_the_keys() {
        let text = with_arm(&format!("l1 = 0.5\nm2 = 1.0\n{PAPER_LINKS}"));
        let e = err(&text);
        assert!(e.contains("`arm.link`"), "{e}");
        assert!(e.contains("`arm.l1`") && e.contains("`arm.m2`"), "{e}");
        // A per-joint list in `[arm]` is one value per link, whatever the
        // form: the links' own values are overridden by it.
        let text = with_arm(&format!("torque_max = [1.0, 2.0]\n{PAPER_LINKS}"));
        let f = parse(&text, Path::new("x.toml")).unwrap();
        assert_eq!(f.limits.torque_max, Some(vec![1.0, 2.0]));
        let text = with_arm(&format!("torque_max = [1.0, 2.0, 3.0]\n{PAPER_LINKS}"));
        assert!(
            err(&text).contains("takes 2 values, one per joint"),
            "{}",
            err(&text)
        );
    }

    #[test]
    fn arms_the_runtime_does_not_solve_are_refused_saying_what_they_need() {
        let three = format!("{}{}{}", link(0.4, ""), link(0.4, ""), link(0.1, ""));
        let hinge3 = with_arm(&three);
        let e = err(&hinge3);
        assert!(
            e.contains("`arm.link` = 3 links") && e.contains("2 degrees of freedom"),
            "{e}"
        );
        assert!(e.contains("self-motion"), "{e}");
        let rigid3 = with_arm(&format!("grasp = \"rigid\"\ngrasp_angle = 1.0\n{three}"));
        // The runtime solves it.
        let three = parse(&rigid3, Path::new("x.toml")).unwrap();
        assert!(three.arm.is_three_rigid());
        assert_eq!(three.limits.joints(), 3);
        // parse_arm reads both for the generator.
        let a = parse_arm(&rigid3, Path::new("x.toml")).unwrap();
        assert_eq!(
            (a.n(), a.dof(), a.grasp),
            (3, 1, Grasp::Rigid { angle: 1.0 })
        );
        let a = parse_arm(&hinge3, Path::new("x.toml")).unwrap();
        assert_eq!(a.dof(), 2);
        // A rigid two-link arm: the door could not move.
        let rigid2 = PAPER.replacen(
            "[door]",
            "grasp = \"rigid\"\ngrasp_angle = 0.5\n\n[door]",
            1,
        );
        let e = err(&rigid2);
        assert!(e.contains("`arm.grasp`") && e.contains("no motion"), "{e}");
        assert!(parse_arm(&rigid2, Path::new("x.toml")).is_err());
    }

    #[test]
    fn set_reaches_one_link() {
        use crate::{parse_with, Set};
        let text = with_arm(PAPER_LINKS);
        let f = parse_with(
            &text,
            Path::new("x.toml"),
            &[Set::number("arm.link.2.mass", 2.5)],
        )
        .unwrap();
        assert_eq!((f.mechanism.m1, f.mechanism.m2), (6.19, 2.5));
        for bad in ["arm.link.3.mass", "arm.link.0.mass", "arm.link.x.mass"] {
            let e = parse_with(&text, Path::new("x.toml"), &[Set::number(bad, 1.0)]).unwrap_err();
            assert!(e.to_string().contains(bad), "{e}");
        }
        // The paper's keys over a file of tables mix the forms.
        let e = parse_with(&text, Path::new("x.toml"), &[Set::number("arm.l1", 0.4)]).unwrap_err();
        assert!(e.to_string().contains("mixes the two forms"), "{e}");
    }

    #[test]
    fn grasp_and_link_values_are_checked_by_name() {
        let cases: &[(String, &str)] = &[
            (
                PAPER.replacen("[door]", "grasp = \"glued\"\n\n[door]", 1),
                "`arm.grasp` = \"glued\"",
            ),
            (
                PAPER.replacen("[door]", "grasp_angle = 0.3\n\n[door]", 1),
                "`arm.grasp_angle` = 0.3",
            ),
            (
                PAPER.replacen("[door]", "grasp = \"rigid\"\n\n[door]", 1),
                "missing key `arm.grasp_angle`",
            ),
            (with_arm(&link(0.5, "")), "at least 2"),
            (
                with_arm(&format!("{}{}", link(0.5, ""), link(-0.5, ""))),
                "`arm.link.2.length` = -0.5",
            ),
            (
                with_arm(&format!(
                    "{}{}",
                    link(0.5, "torque_max = 3.0"),
                    link(0.5, "")
                )),
                "`arm.link.2.torque_max`",
            ),
            (
                with_arm(&format!(
                    "{}{}",
                    link(0.5, "joint_min = 1.0\njoint_max = 0.5"),
                    link(0.5, "joint_min = 1.0\njoint_max = 2.0")
                )),
                "`arm.link.1.joint_max` = 0.5",
            ),
            (
                with_arm(&format!("{}{}", link(0.5, "colour = 1.0"), link(0.5, ""))),
                "unknown key `arm.link",
            ),
            (with_arm(""), "missing key `arm.l1`"),
        ];
        for (text, want) in cases {
            let e = err(text);
            assert!(e.contains(want), "{want}: {e}");
        }
    }
}
