//! One generated module's content: which parameters are folded, and every
//! emitted function as (arguments, output shape, output expressions).
//!
//! The derivation is symbolic in all parameters; folding is a final
//! substitution of constants, whose constant folding does the rest.

use std::collections::BTreeMap;

use crate::derive::{derive, Derived};
use crate::expr::{Arena, Id};
use crate::kernel;
use crate::params::{Mechanism, MECHANISM_KEYS};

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
    /// Output array dimensions, outermost first (empty for a scalar).
    pub dims: Vec<usize>,
    /// Outputs, flattened row-major.
    pub outputs: Vec<Id>,
    /// Evaluated on `math::LANES` samples at once: every input and output
    /// is a `math::Lanes` (one value per sample), parameters are shared.
    pub batched: bool,
}

/// A runtime parameter: a field of the generated `Params`.
pub struct RuntimeParam {
    /// "section.key".
    pub key: String,
    /// "section_key".
    pub field: String,
}

/// Everything one module needs.
pub struct Model {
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

/// Builds the model `name`.
pub fn build(name: &str, source: Option<&str>, folding: Folding) -> Model {
    let mut a = Arena::new();
    let d = derive(&mut a);
    let k = kernel::build(&mut a, &d);

    let mut runtime = Vec::new();
    let mut folded = Vec::new();
    let mut param_map: BTreeMap<u32, Id> = BTreeMap::new();
    let mut p_vars = Vec::new();
    for (i, (sec, key)) in MECHANISM_KEYS.iter().enumerate() {
        let full = format!("{sec}.{key}");
        let field = format!("{sec}_{key}");
        let var = d.sym.params[i];
        let keep = match &folding {
            Folding::Generic => true,
            Folding::File { runtime, .. } => runtime.contains(&full),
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
    Model {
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
    let mut add = |a: &mut Arena, name, doc: &str, args: Vec<Arg>, dims, ids: Vec<Id>| {
        let outputs = a.substitute(&ids, &angle_map);
        // A function of `Lanes` inputs is evaluated lane-wise.
        let batched = args.iter().any(|arg| arg.ty.contains("Lanes"));
        out.push(Function {
            name,
            doc: doc.to_owned(),
            args,
            dims,
            outputs,
            batched,
        });
    };
    let l = [s.param("arm.l1"), s.param("arm.l2"), s.param("door.l3")];
    add(
        a,
        "lengths",
        "Link lengths [l1, l2, l3] [m].",
        vec![p()],
        vec![3],
        l.to_vec(),
    );
    add(
        a,
        "hinge_inertia",
        "Door inertia about the hinge, I_door + m_door·c_door² [kg m²].",
        vec![p()],
        vec![],
        vec![d.hinge_inertia],
    );
    add(
        a,
        "knob",
        "Knob position f1(φ) (5).",
        vec![p(), phi()],
        vec![2],
        d.knob.to_vec(),
    );
    add(
        a,
        "forward_kinematics",
        "Hand position f2(θ) (6).",
        vec![p(), theta(), base()],
        vec![2],
        d.hand.to_vec(),
    );
    add(
        a,
        "constraint",
        "Ψ(θ, φ) = f2(θ) − f1(φ) (7).",
        vec![p(), theta(), phi(), base()],
        vec![2],
        d.constraint.to_vec(),
    );
    add(
        a,
        "jacobian",
        "J = ∂f2/∂θ (10), `[row][column]`.",
        vec![p(), theta()],
        vec![2, 2],
        flat2(&d.jacobian),
    );
    add(
        a,
        "jacobian_partials",
        "`[k][i][j]` = ∂J_ij/∂θ_k (22–23).",
        vec![p(), theta()],
        vec![2, 2, 2],
        d.jacobian_partials.iter().flat_map(|m| flat2(m)).collect(),
    );
    add(
        a,
        "jacobian_dot_theta_dot",
        "J̇θ̇.",
        vec![p(), theta(), theta_d()],
        vec![2],
        d.jacobian_dot_theta_dot.to_vec(),
    );
    add(
        a,
        "mass_matrix",
        "Arm mass matrix M(θ) = ∂²E_a/∂θ̇².",
        vec![p(), theta()],
        vec![2, 2],
        flat2(&d.mass_matrix),
    );
    add(
        a,
        "bias",
        "Arm bias h(θ, θ̇) = Ṁθ̇ − ∂E_a/∂θ.",
        vec![p(), theta(), theta_d()],
        vec![2],
        d.bias.to_vec(),
    );
    add(
        a,
        "constraint_matrix",
        "E (12), 3×2, with Eᵀ = [J, ∂Ψ/∂φ].",
        vec![p(), theta(), phi()],
        vec![3, 2],
        flat2(&d.constraint_matrix),
    );
    add(
        a,
        "null_vector",
        "g = (row 1 of Eᵀ) × (row 2 of Eᵀ): gᵀE = 0 and g3 = det J, valid where det J = 0.",
        vec![p(), theta(), phi()],
        vec![3],
        d.null_vector.to_vec(),
    );
    add(
        a,
        "fourth_derivative_terms",
        "The terms of (21) from `theta[k]` = θ⁽ᵏ⁾, k = 0..=4: [Jθ⁽⁴⁾, 3(∂J/∂θ1 θ̈1 + ∂J/∂θ2 θ̈2)θ̈, Rθ̇].",
        vec![p(), derivs],
        vec![3, 2],
        flat2(&d.fourth_derivative_terms),
    );

    // The kernel and its partials, differentiated after folding.
    let values = a.substitute(&k.values, param_map);
    add(
        a,
        "kernel",
        "From x = [φ, φ̇, φ̈, x_b, y_b]: [θ1, θ2, θ̇1, θ̇2, θ̈1, θ̈2, τ1, τ2, F1, F2].",
        vec![p(), x()],
        vec![10],
        values.to_vec(),
    );
    let targets = &values[6..10];
    let partials: Vec<Vec<Id>> = k.inputs.iter().map(|&v| a.diff(targets, v)).collect();
    let grad = |n: usize| -> Vec<Id> {
        let mut ids = values.to_vec();
        for i in 0..4 {
            ids.extend(partials.iter().take(n).map(|by_input| by_input[i]));
        }
        ids
    };
    let state = grad(3);
    let full = grad(5);
    // The narrow functions of the hot loops: without θ the kernel needs no
    // atan2 (θ enters only through its sine and cosine), and the cost's
    // gradient needs only ∂τ w.r.t. the door state, so dead-code
    // elimination drops F, θ and the base partials from these.
    add(
        a,
        "torque_force",
        "From x = [φ, φ̇, φ̈, x_b, y_b]: [τ1, τ2, F1, F2] (the kernel without θ, θ̇, θ̈).",
        vec![p(), x()],
        vec![4],
        values[6..10].to_vec(),
    );
    let mut torque_state = values[6..8].to_vec();
    for i in 0..2 {
        torque_state.extend(partials.iter().take(3).map(|by_input| by_input[i]));
    }
    add(
        a,
        "torque_grad_state",
        "[τ1, τ2], then ∂τ1, ∂τ2, each w.r.t. [φ, φ̇, φ̈]: index 2 + 3i + j.",
        vec![p(), x()],
        vec![8],
        torque_state.clone(),
    );
    // The same for `LANES` samples at once, one sample per lane: the
    // branch-free code becomes vector arithmetic (bit-identical per lane).
    let x_lanes = Arg {
        name: "x",
        ty: "&[math::Lanes; 5]",
        ..x()
    };
    add(
        a,
        "torque_grad_state_lanes",
        "`torque_grad_state` for `math::LANES` samples at once (lane l of each input and \
         output is sample l), bit-identical to it lane by lane.",
        vec![p(), x_lanes],
        vec![8],
        torque_state,
    );
    add(
        a,
        "kernel_grad_state",
        "The 10 kernel values, then ∂τ1, ∂τ2, ∂F1, ∂F2, each w.r.t. [φ, φ̇, φ̈]: \
         index 10 + 3i + j.",
        vec![p(), x()],
        vec![22],
        state,
    );
    add(
        a,
        "kernel_grad",
        "The 10 kernel values, then ∂τ1, ∂τ2, ∂F1, ∂F2, each w.r.t. [φ, φ̇, φ̈, x_b, y_b]: \
         index 10 + 5i + j.",
        vec![p(), x()],
        vec![30],
        full,
    );
    out
}
