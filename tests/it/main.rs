//! The integration tests of the door crate, in one binary (one link of the
//! optimised stack instead of one per file), by topic, with the helpers in
//! `support`.

mod support;

mod arm_limits;
mod clearance;
mod cli_errors;
mod cli_grid;
mod cli_newcomer;
mod cli_output;
mod cli_output_links;
mod cli_reproduce;
mod cost_check;
mod degenerate_vi_a;
mod door_closer;
mod door_stop;
mod elbow_mirror;

mod elbow_branches;
mod energy_vi_b;
mod figures_draw;
mod figures_map;
mod force_limit_cli;
mod force_limit_closed_form;
mod force_limit_feasible;
mod force_limit_optim;
mod generated_derivatives;
mod generated_lanes;
mod generated_math;
mod generated_model_select;
mod generated_structure;
mod generated_vs_handwritten;
mod golden;
mod golden_docs;
mod handwritten_baseline;
mod kronrod;
mod module_order;
mod multi_start;
mod nlink_dynamics;
mod nlink_params;
mod optim_constraint;
mod optim_gradient;
mod optim_paper;
mod optim_quadrature;
mod optim_spline;
mod params_sets;
mod reach;
mod readme;
mod remarks_physics;
mod robustness_props;
mod search_grid;
mod shards;
mod singular_histories;
mod sweep;
mod three_link_kernel;
mod three_link_solve;
