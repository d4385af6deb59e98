//! Named outputs: the `#[repr(C)]` structs the generated functions return,
//! so no caller decodes "index 10 + 5i + j" by hand. A layout lists its
//! fields in the order the function's flat outputs fill them. Structs are
//! generic over the element type `T` (`f64`, or `math::Lanes` in the
//! batched functions) and, where they hold partials, over their number `N`
//! (3 for [φ, φ̇, φ̈], 5 with the base [x_b, y_b] too).

/// One array dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    Fixed(usize),
    /// The struct's `N`, the number of partials.
    Partials,
}

/// One field of an output struct.
pub struct Field {
    pub name: &'static str,
    pub kind: Kind,
    pub doc: &'static str,
}

/// What a field holds.
pub enum Kind {
    /// An array of these dimensions, outermost first (empty for a scalar).
    Array(&'static [Dim]),
    /// Another output struct, nested.
    Struct(&'static Layout),
}

/// An output struct.
pub struct Layout {
    pub name: &'static str,
    pub doc: &'static str,
    pub fields: &'static [Field],
}

impl Layout {
    /// Whether the struct is generic over `N`.
    pub fn has_partials(&self) -> bool {
        self.fields.iter().any(|f| match &f.kind {
            Kind::Array(d) => d.contains(&Dim::Partials),
            Kind::Struct(l) => l.has_partials(),
        })
    }

    /// Number of flat outputs it holds with `n` partials.
    pub fn len(&self, n: usize) -> usize {
        self.fields.iter().map(|f| f.kind.len(n)).sum()
    }
}

impl Kind {
    pub fn len(&self, n: usize) -> usize {
        match self {
            Kind::Array(d) => d.iter().map(|x| x.size(n)).product(),
            Kind::Struct(l) => l.len(n),
        }
    }
}

impl Dim {
    pub fn size(self, n: usize) -> usize {
        match self {
            Dim::Fixed(k) => k,
            Dim::Partials => n,
        }
    }
}

const fn array(name: &'static str, dims: &'static [Dim], doc: &'static str) -> Field {
    Field {
        name,
        kind: Kind::Array(dims),
        doc,
    }
}

const PAIR: &[Dim] = &[Dim::Fixed(2)];
const SCALAR: &[Dim] = &[];
const PAIR_PARTIALS: &[Dim] = &[Dim::Fixed(2), Dim::Partials];
const PARTIALS: &[Dim] = &[Dim::Partials];

/// θ, θ̇, θ̈, τ and F at one door state.
pub const KERNEL: Layout = Layout {
    name: "Kernel",
    doc: "θ, θ̇, θ̈, the minimum-norm τ and the hand force F at one door state.",
    fields: &[
        array(
            "theta",
            PAIR,
            "θ [rad], θ1 from +x, θ2 on the elbow branch of `arm.elbow` (+1: θ2 ≥ 0, −1: θ2 ≤ 0).",
        ),
        array("theta_d", PAIR, "θ̇ = J⁻¹ṗ_e [rad/s]."),
        array("theta_dd", PAIR, "θ̈ = J⁻¹(p̈_e − J̇θ̇) [rad/s²]."),
        array("tau", PAIR, "Minimum-norm joint torque τ [N m]."),
        array("force", PAIR, "Force F on the door at the knob [N]."),
    ],
};

/// τ and F only.
pub const TORQUE_FORCE: Layout = Layout {
    name: "TorqueForce",
    doc: "The minimum-norm τ and the hand force F: the kernel without θ.",
    fields: &[
        array("tau", PAIR, "Minimum-norm joint torque τ [N m]."),
        array("force", PAIR, "Force F on the door at the knob [N]."),
    ],
};

/// τ and its partials: what the cost gradient needs.
pub const TORQUE_GRAD: Layout = Layout {
    name: "TorqueGrad",
    doc: "τ and its `N` partials.",
    fields: &[
        array("tau", PAIR, "Minimum-norm joint torque τ [N m]."),
        array("d_tau", PAIR_PARTIALS, "`d_tau[i][j]` = ∂τ_i/∂x_j."),
    ],
};

/// The kernel with the partials of τ and F.
pub const KERNEL_GRAD: Layout = Layout {
    name: "KernelGrad",
    doc: "The kernel with the `N` partials of τ and F.",
    fields: &[
        Field {
            name: "value",
            kind: Kind::Struct(&KERNEL),
            doc: "The kernel's values.",
        },
        array("d_tau", PAIR_PARTIALS, "`d_tau[i][j]` = ∂τ_i/∂x_j."),
        array("d_force", PAIR_PARTIALS, "`d_force[i][j]` = ∂F_i/∂x_j."),
    ],
};

/// What the per-node limits need: the line of consistent torques.
pub const LIMIT_TERMS: Layout = Layout {
    name: "LimitTerms",
    doc: "The line of torques that drive the door as given, τ = τ* + (σ − σ*)u: \
          σ = F·n is the hand force along the door (n = (cos φ, sin φ)), σ* its \
          value at the minimum-norm τ*, and u = Jᵀn. Also the door's generalised \
          force K₃, which the force across the door must supply (|F·n⊥| l3 = |K₃|). \
          Each with its `N` partials.",
    fields: &[
        array("tau", PAIR, "Minimum-norm joint torque τ* [N m]."),
        array("d_tau", PAIR_PARTIALS, "∂τ*_i/∂x_j."),
        array(
            "along",
            SCALAR,
            "σ* = F·n, the minimum-norm force along the door [N].",
        ),
        array("d_along", PARTIALS, "∂σ*/∂x_j."),
        array(
            "lever",
            PAIR,
            "u = Jᵀn [m]: the torque per newton along the door.",
        ),
        array("d_lever", PAIR_PARTIALS, "∂u_i/∂x_j."),
        array(
            "door",
            SCALAR,
            "K₃, the door's generalised force (I_hinge φ̈ for a free door) [N m].",
        ),
        array("d_door", PARTIALS, "∂K₃/∂x_j."),
    ],
};

/// The three terms of (21).
pub const FOURTH_DERIVATIVE_TERMS: Layout = Layout {
    name: "FourthDerivativeTerms",
    doc: "The three terms of p_e⁽⁴⁾ in (21).",
    fields: &[
        array("j_theta4", PAIR, "Jθ⁽⁴⁾."),
        array("jacobian_rate", PAIR, "3(∂J/∂θ1 θ̈1 + ∂J/∂θ2 θ̈2)θ̈."),
        array("r_theta_d", PAIR, "Rθ̇: every term carries a θ̇."),
    ],
};

/// Every output struct, in the order `lib.rs` defines them.
pub const ALL: [&Layout; 6] = [
    &KERNEL,
    &TORQUE_FORCE,
    &TORQUE_GRAD,
    &KERNEL_GRAD,
    &LIMIT_TERMS,
    &FOURTH_DERIVATIVE_TERMS,
];
