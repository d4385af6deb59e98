//! One generated module's content: which parameters are folded, and every
//! emitted function as (arguments, output type, output expressions).
//!
//! The derivation is symbolic in all parameters; folding is a final
//! substitution of constants, whose constant folding does the rest.

use std::collections::BTreeMap;

use door_params::{Mechanism, MECHANISM_KEYS};

use crate::derive::{derive, Derived};
use crate::expr::{Arena, Id};
use crate::kernel;
use crate::layout::{self, Layout};

/// One argument of an emitted function.
pub struct Arg {
    pub name: &'static str,
    /// Its Rust type, e.g. `&[f64; 2]`.
    pub ty: &'static str,
    /// Each variable it carries, with the Rust expression that reads it.
    pub vars: Vec<(Id, String)>,
}

/// One emitted function.
pub struct Function {
    pub name: &'static str,
    pub doc: String,
    pub args: Vec<Arg>,
    pub ret: Ret,
    /// Outputs, flattened row-major (in field order for a struct).
    pub outputs: Vec<Id>,
    /// Evaluated on `math::LANES` samples at once: every input and output
    /// is a `math::Lanes` (one value per sample), parameters are shared.
    pub batched: bool,
}

/// What a function returns.
pub enum Ret {
    /// An array of these dimensions, outermost first (empty for a scalar).
    Array(Vec<usize>),
    /// A named output struct with `partials` partials (if generic over N).
    Struct {
        layout: &'static Layout,
        partials: usize,
    },
}

/// A runtime parameter: a field of the generated `Params`.
pub struct RuntimeParam {
    /// "section.key".
    pub key: String,
    /// "section_key".
    pub field: String,
}

/// Everything one module needs.
pub struct Module {
    pub arena: Arena,
    /// Module name.
    pub name: String,
    /// The params file it came from (`None` for `generic`).
    pub source: Option<String>,
    pub runtime: Vec<RuntimeParam>,
    /// Folded parameters as ("section.key", value), in `MECHANISM_KEYS` order.
    pub folded: Vec<(String, f64)>,
    pub functions: Vec<Function>,
}

/// Which parameters are runtime fields; the others are folded from `mech`.
pub enum Folding<'a> {
    /// Folded from a params file, except the listed "section.key" names.
    File {
        mechanism: &'a Mechanism,
        runtime: &'a [String],
    },
    /// Every parameter is a runtime field.
    Generic,
}

/// Parameters that are runtime fields of every module, whatever
/// `[codegen] runtime` says. The elbow branch is a choice made per base
/// (the solver may try both), not a property of the hardware, so one
/// folded module must serve both branches; it costs one multiplication
/// (sin θ2 = elbow·√…), where emitting a second copy of every evaluator
/// per branch would double the generated code and its compile time.
pub const ALWAYS_RUNTIME: [&str; 1] = ["arm.elbow"];

/// Builds the module `name`.
pub fn build(name: &str, source: Option<&str>, folding: Folding) -> Module {
    let mut a = Arena::new();
    let d = derive(&mut a);
    let k = kernel::build(&mut a, &d);

    let mut runtime = Vec::new();
    let mut folded = Vec::new();
    let mut param_map: BTreeMap<u32, Id> = BTreeMap::new();
    let mut p_vars = Vec::new();
    for (i, (sec, key)) in MECHANISM_KEYS.iter().enumerate() {
        let full = format!("{sec}.{key}");
        let field = format!("{sec}_{key}").replace('.', "_");
        let var = d.sym.params[i];
        let keep = match &folding {
            Folding::Generic => true,
            Folding::File { runtime, .. } => {
                runtime.contains(&full) || ALWAYS_RUNTIME.contains(&full.as_str())
            }
        };
        if keep {
            p_vars.push((var, format!("p.{field}")));
            runtime.push(RuntimeParam { key: full, field });
        } else {
            let Folding::File { mechanism, .. } = &folding else {
                unreachable!("generic folds nothing")
            };
            let value = mechanism.values()[i];
            let c = a.constant(value);
            param_map.insert(a.as_var(var).expect("a variable"), c);
            folded.push((full, value));
        }
    }

    let functions = functions(&mut a, &d, &k, &param_map, &p_vars);
    Module {
        arena: a,
        name: name.to_owned(),
        source: source.map(str::to_owned),
        runtime,
        folded,
        functions,
    }
}

fn flat2(m: &[[Id; 2]]) -> Vec<Id> {
    m.iter().flatten().copied().collect()
}

fn functions(
    a: &mut Arena,
    d: &Derived,
    k: &kernel::Kernel,
    param_map: &BTreeMap<u32, Id>,
    p_vars: &[(Id, String)],
) -> Vec<Function> {
    let s = &d.sym;
    let vi = |a: &Arena, id: Id| a.as_var(id).expect("a variable");
    // Atoms as functions of θ and φ for the functions that take angles.
    let mut angle_map = param_map.clone();
    for j in 0..2 {
        let th = s.theta[0][j];
        let sn = a.sin(th);
        let cs = a.cos(th);
        angle_map.insert(vi(a, s.sin[j]), sn);
        angle_map.insert(vi(a, s.cos[j]), cs);
    }
    let sp = a.sin(s.phi[0]);
    let cp = a.cos(s.phi[0]);
    angle_map.insert(vi(a, s.sin_phi), sp);
    angle_map.insert(vi(a, s.cos_phi), cp);

    let p = || Arg {
        name: "p",
        ty: "&Params",
        vars: p_vars.to_vec(),
    };
    let pair = |name: &'static str, ids: [Id; 2]| Arg {
        name,
        ty: "&[f64; 2]",
        vars: vec![
            (ids[0], format!("{name}[0]")),
            (ids[1], format!("{name}[1]")),
        ],
    };
    let theta = || pair("theta", s.theta[0]);
    let theta_d = || pair("theta_d", s.theta[1]);
    let base = || pair("base", s.base);
    let phi = || Arg {
        name: "phi",
        ty: "f64",
        vars: vec![(s.phi[0], "phi".to_owned())],
    };
    let derivs = Arg {
        name: "theta",
        ty: "&[[f64; 2]; 5]",
        vars: (0..5)
            .flat_map(|kk| (0..2).map(move |j| (kk, j)))
            .map(|(kk, j)| (s.theta[kk][j], format!("theta[{kk}][{j}]")))
            .collect(),
    };
    let x = || Arg {
        name: "x",
        ty: "&[f64; 5]",
        vars: k
            .inputs
            .iter()
            .enumerate()
            .map(|(i, &id)| (id, format!("x[{i}]")))
            .collect(),
    };

    let mut out = Vec::new();
    let mut add = |a: &mut Arena, name, doc: &str, args: Vec<Arg>, ret, ids: Vec<Id>| {
        let outputs = a.substitute(&ids, &angle_map);
        // A function of `Lanes` inputs is evaluated lane-wise.
        let batched = args.iter().any(|arg| arg.ty.contains("Lanes"));
        out.push(Function {
            name,
            doc: doc.to_owned(),
            args,
            ret,
            outputs,
            batched,
        });
    };
    let arr = |dims: &[usize]| Ret::Array(dims.to_vec());
    let named = |layout: &'static Layout, partials: usize| Ret::Struct { layout, partials };
    let l = [s.param("arm.l1"), s.param("arm.l2"), s.param("door.l3")];
    add(
        a,
        "lengths",
        "Link lengths [l1, l2, l3] [m].",
        vec![p()],
        arr(&[3]),
        l.to_vec(),
    );
    add(
        a,
        "elbow",
        "The inverse kinematics' elbow branch: +1 for θ2 ≥ 0 (the paper's), −1 for θ2 ≤ 0.",
        vec![p()],
        arr(&[]),
        vec![s.param("arm.elbow")],
    );
    add(
        a,
        "hinge_inertia",
        "Door inertia about the hinge, I_door + m_door·c_door² [kg m²].",
        vec![p()],
        arr(&[]),
        vec![d.hinge_inertia],
    );
    add(
        a,
        "knob",
        "Knob position f1(φ) (5).",
        vec![p(), phi()],
        arr(&[2]),
        d.knob.to_vec(),
    );
    add(
        a,
        "forward_kinematics",
        "Hand position f2(θ) (6).",
        vec![p(), theta(), base()],
        arr(&[2]),
        d.hand.to_vec(),
    );
    add(
        a,
        "constraint",
        "Ψ(θ, φ) = f2(θ) − f1(φ) (7).",
        vec![p(), theta(), phi(), base()],
        arr(&[2]),
        d.constraint.to_vec(),
    );
    add(
        a,
        "jacobian",
        "J = ∂f2/∂θ (10), `[row][column]`.",
        vec![p(), theta()],
        arr(&[2, 2]),
        flat2(&d.jacobian),
    );
    add(
        a,
        "jacobian_partials",
        "`[k][i][j]` = ∂J_ij/∂θ_k (22–23).",
        vec![p(), theta()],
        arr(&[2, 2, 2]),
        d.jacobian_partials.iter().flat_map(|m| flat2(m)).collect(),
    );
    add(
        a,
        "jacobian_dot_theta_dot",
        "J̇θ̇.",
        vec![p(), theta(), theta_d()],
        arr(&[2]),
        d.jacobian_dot_theta_dot.to_vec(),
    );
    add(
        a,
        "mass_matrix",
        "Arm mass matrix M(θ) = ∂²E_a/∂θ̇².",
        vec![p(), theta()],
        arr(&[2, 2]),
        flat2(&d.mass_matrix),
    );
    add(
        a,
        "bias",
        "Arm bias h(θ, θ̇) = Ṁθ̇ − ∂E_a/∂θ.",
        vec![p(), theta(), theta_d()],
        arr(&[2]),
        d.bias.to_vec(),
    );
    add(
        a,
        "constraint_matrix",
        "E (12), 3×2, with Eᵀ = [J, ∂Ψ/∂φ].",
        vec![p(), theta(), phi()],
        arr(&[3, 2]),
        flat2(&d.constraint_matrix),
    );
    add(
        a,
        "null_vector",
        "g = (row 1 of Eᵀ) × (row 2 of Eᵀ): gᵀE = 0 and g3 = det J, valid where det J = 0.",
        vec![p(), theta(), phi()],
        arr(&[3]),
        d.null_vector.to_vec(),
    );
    add(
        a,
        "fourth_derivative_terms",
        "The terms of (21) from `theta[k]` = θ⁽ᵏ⁾, k = 0..=4.",
        vec![p(), derivs],
        named(&layout::FOURTH_DERIVATIVE_TERMS, 0),
        flat2(&d.fourth_derivative_terms),
    );

    let door_state = Arg {
        name: "s",
        ty: "&[f64; 3]",
        vars: (0..3).map(|i| (s.phi[i], format!("s[{i}]"))).collect(),
    };
    add(
        a,
        "door_load",
        "K₃ at s = [φ, φ̇, φ̈]: the door row of K, the generalised force the hand \
         must supply to move the door (I_hinge φ̈ for a free door) [N m].",
        vec![p(), door_state],
        arr(&[]),
        vec![k.door],
    );

    // The kernel and its partials, differentiated after folding.
    let values = a.substitute(&k.values, param_map);
    let extra = a.substitute(&k.limit_terms(), param_map);
    add(
        a,
        "kernel",
        "θ, θ̇, θ̈, τ and F at x = [φ, φ̇, φ̈, x_b, y_b].",
        vec![p(), x()],
        named(&layout::KERNEL, 0),
        values.to_vec(),
    );
    // `partials[j][i]` = ∂(target i)/∂(input j), targets τ1, τ2, F1, F2,
    // then the limit terms σ*, u1, u2, K₃.
    let targets: Vec<Id> = values[6..10].iter().chain(&extra).copied().collect();
    let partials: Vec<Vec<Id>> = k.inputs.iter().map(|&v| a.diff(&targets, v)).collect();
    let rows = |targets: &[usize], n: usize| -> Vec<Id> {
        targets
            .iter()
            .flat_map(|&i| partials.iter().take(n).map(move |by_input| by_input[i]))
            .collect()
    };
    let grad = |n: usize| -> Vec<Id> {
        let mut ids = values.to_vec();
        ids.extend(rows(&[0, 1, 2, 3], n));
        ids
    };
    let limit = |n: usize| -> Vec<Id> {
        let mut ids = values[6..8].to_vec();
        ids.extend(rows(&[0, 1], n));
        ids.push(extra[0]);
        ids.extend(rows(&[4], n));
        ids.extend_from_slice(&extra[1..3]);
        ids.extend(rows(&[5, 6], n));
        ids.push(extra[3]);
        ids.extend(rows(&[7], n));
        ids
    };
    let torque = |n: usize| -> Vec<Id> {
        let mut ids = values[6..8].to_vec();
        ids.extend(rows(&[0, 1], n));
        ids
    };
    // The narrow functions of the hot loops: without θ the kernel needs no
    // atan2 (θ enters only through its sine and cosine), and the cost's
    // gradient needs only ∂τ w.r.t. the door state, so dead-code
    // elimination drops F, θ and the base partials from these.
    add(
        a,
        "torque_force",
        "τ and F at x = [φ, φ̇, φ̈, x_b, y_b] (the kernel without θ, θ̇, θ̈).",
        vec![p(), x()],
        named(&layout::TORQUE_FORCE, 0),
        values[6..10].to_vec(),
    );
    add(
        a,
        "torque_grad_state",
        "τ and ∂τ/∂[φ, φ̇, φ̈] at x = [φ, φ̇, φ̈, x_b, y_b].",
        vec![p(), x()],
        named(&layout::TORQUE_GRAD, 3),
        torque(3),
    );
    // The same for `LANES` samples at once, one sample per lane: the
    // branch-free code becomes vector arithmetic (bit-identical per lane).
    let x_lanes = || Arg {
        name: "x",
        ty: "&[math::Lanes; 5]",
        ..x()
    };
    add(
        a,
        "torque_grad_state_lanes",
        "`torque_grad_state` for `math::LANES` samples at once (lane l of each input and \
         output is sample l), bit-identical to it lane by lane.",
        vec![p(), x_lanes()],
        named(&layout::TORQUE_GRAD, 3),
        torque(3),
    );
    add(
        a,
        "torque_force_lanes",
        "`torque_force` for `math::LANES` samples at once (lane l of each input and output \
         is sample l), bit-identical to it lane by lane: what array front ends (the Python \
         package) evaluate.",
        vec![p(), x_lanes()],
        named(&layout::TORQUE_FORCE, 0),
        values[6..10].to_vec(),
    );
    add(
        a,
        "limit_terms",
        "The line of consistent torques and the door's generalised force, with their \
         partials w.r.t. [φ, φ̇, φ̈, x_b, y_b].",
        vec![p(), x()],
        named(&layout::LIMIT_TERMS, 5),
        limit(5),
    );
    add(
        a,
        "limit_terms_lanes",
        "`limit_terms` with partials w.r.t. [φ, φ̇, φ̈] only, for `math::LANES` samples \
         at once, bit-identical lane by lane to the same terms computed one by one.",
        vec![p(), x_lanes()],
        named(&layout::LIMIT_TERMS, 3),
        limit(3),
    );
    add(
        a,
        "kernel_grad_state",
        "The kernel with ∂τ and ∂F w.r.t. [φ, φ̇, φ̈].",
        vec![p(), x()],
        named(&layout::KERNEL_GRAD, 3),
        grad(3),
    );
    add(
        a,
        "kernel_grad",
        "The kernel with ∂τ and ∂F w.r.t. [φ, φ̇, φ̈, x_b, y_b].",
        vec![p(), x()],
        named(&layout::KERNEL_GRAD, 5),
        grad(5),
    );
    out
}
