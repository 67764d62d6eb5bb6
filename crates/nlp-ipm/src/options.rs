//! Solver options: IPOPT's names and defaults where they exist.

use serde::{Deserialize, Serialize};

/// Barrier-parameter update strategy (IPOPT `mu_strategy`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum MuStrategy {
    /// Fiacco–McCormick monotone decrease (IPOPT default).
    #[default]
    Monotone,
    /// Adaptive update (Nocedal, Wächter & Waltz 2009).
    Adaptive,
}

/// Oracle for the adaptive barrier update (IPOPT `mu_oracle`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum MuOracle {
    /// Minimise a linear model of the KKT error over sigma (IPOPT default).
    #[default]
    QualityFunction,
    /// Mehrotra's probing heuristic.
    Probing,
}

/// Options of the interior-point solver. Field names follow IPOPT's option
/// names; defaults are IPOPT 3.14's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Options {
    /// Desired convergence tolerance on the scaled NLP error (IPOPT `tol`).
    pub tol: f64,
    /// Maximum number of iterations (`max_iter`).
    pub max_iter: usize,
    /// Absolute tolerance on the dual infeasibility (`dual_inf_tol`).
    pub dual_inf_tol: f64,
    /// Absolute tolerance on the constraint violation (`constr_viol_tol`).
    pub constr_viol_tol: f64,
    /// Absolute tolerance on the complementarity (`compl_inf_tol`).
    pub compl_inf_tol: f64,
    /// "Acceptable" tolerance on the scaled NLP error (`acceptable_tol`).
    pub acceptable_tol: f64,
    /// Consecutive acceptable iterations before stopping (`acceptable_iter`).
    pub acceptable_iter: usize,
    /// Acceptable dual infeasibility (`acceptable_dual_inf_tol`).
    pub acceptable_dual_inf_tol: f64,
    /// Acceptable constraint violation (`acceptable_constr_viol_tol`).
    pub acceptable_constr_viol_tol: f64,
    /// Acceptable complementarity (`acceptable_compl_inf_tol`).
    pub acceptable_compl_inf_tol: f64,
    /// Acceptable relative objective change (`acceptable_obj_change_tol`).
    pub acceptable_obj_change_tol: f64,
    /// ‖x‖∞ above which the iterates are declared diverging (`diverging_iterates_tol`).
    pub diverging_iterates_tol: f64,
    /// Maximum wall time in seconds (`max_wall_time`).
    pub max_wall_time: f64,
    /// Initial barrier parameter (`mu_init`).
    pub mu_init: f64,
    /// Barrier update strategy (`mu_strategy`).
    pub mu_strategy: MuStrategy,
    /// Oracle of the adaptive strategy (`mu_oracle`).
    pub mu_oracle: MuOracle,
    /// Lower bound on the barrier parameter for the adaptive strategy (`mu_min`).
    pub mu_min: f64,
    /// Upper bound on the barrier parameter for the adaptive strategy (`mu_max`).
    pub mu_max: f64,
    /// Barrier subproblem tolerance factor κ_ε (`barrier_tol_factor`).
    pub barrier_tol_factor: f64,
    /// Linear decrease factor κ_μ (`mu_linear_decrease_factor`).
    pub mu_linear_decrease_factor: f64,
    /// Superlinear decrease power θ_μ (`mu_superlinear_decrease_power`).
    pub mu_superlinear_decrease_power: f64,
    /// Lower bound τ_min of the fraction-to-the-boundary parameter (`tau_min`).
    pub tau_min: f64,
    /// Relative distance of the start point from its bounds (`bound_push`).
    pub bound_push: f64,
    /// Relative distance as a fraction of the bound interval (`bound_frac`).
    pub bound_frac: f64,
    /// Same as `bound_push`, for the slacks (`slack_bound_push`).
    pub slack_bound_push: f64,
    /// Same as `bound_frac`, for the slacks (`slack_bound_frac`).
    pub slack_bound_frac: f64,
    /// Relative relaxation of the bounds (`bound_relax_factor`).
    pub bound_relax_factor: f64,
    /// Initial value of the bound multipliers (`bound_mult_init_val`).
    pub bound_mult_init_val: f64,
    /// Largest accepted least-squares initial multiplier (`constr_mult_init_max`).
    pub constr_mult_init_max: f64,
    /// Use the user's starting multipliers (`warm_start_init_point`).
    pub warm_start_init_point: bool,
    /// Warm-start push of x from its bounds (`warm_start_bound_push`).
    pub warm_start_bound_push: f64,
    /// Warm-start push as a fraction of the interval (`warm_start_bound_frac`).
    pub warm_start_bound_frac: f64,
    /// Warm-start push of the slacks (`warm_start_slack_bound_push`).
    pub warm_start_slack_bound_push: f64,
    /// Warm-start push of the slacks (`warm_start_slack_bound_frac`).
    pub warm_start_slack_bound_frac: f64,
    /// Smallest value of warm-start bound multipliers (`warm_start_mult_bound_push`).
    pub warm_start_mult_bound_push: f64,
    /// Largest gradient after NLP scaling (`nlp_scaling_max_gradient`).
    pub nlp_scaling_max_gradient: f64,
    /// Smallest scaling factor (`nlp_scaling_min_value`).
    pub nlp_scaling_min_value: f64,
    /// Apply gradient-based NLP scaling (`nlp_scaling_method = gradient-based`
    /// when true, `none` when false).
    pub nlp_scaling_gradient_based: bool,
    /// Objective scaling factor on top of the NLP scaling (`obj_scaling_factor`).
    pub obj_scaling_factor: f64,
    /// Maximum number of second-order corrections (`max_soc`).
    pub max_soc: usize,
    /// Penalty parameter ρ of the restoration phase (`resto_penalty_parameter`).
    pub resto_penalty_parameter: f64,
    /// Required reduction of infeasibility in restoration (`required_infeasibility_reduction`).
    pub required_infeasibility_reduction: f64,
    /// Print level: 0 silent, >= 1 summary, >= 5 iteration table (`print_level`).
    pub print_level: u8,
    /// Maximum number of iterative-refinement steps (`max_refinement_steps`).
    pub max_refinement_steps: usize,
    /// Minimum number of iterative-refinement steps (`min_refinement_steps`).
    pub min_refinement_steps: usize,
    /// Always perturb the constraint block by δ_c (`perturb_always_cd`).
    pub perturb_always_cd: bool,
    /// Skip the first inertia-correction trial (δ_w = δ_c = 0) when it was
    /// singular in the two previous steps, starting at IC-2's δ_c instead
    /// (re-tested every 8th step). The trial sequence and the steps are the
    /// same as without it; only the factorization that would report the
    /// singularity is saved. No IPOPT equivalent.
    pub predict_singular_first_trial: bool,
    /// Threshold u of the pivot tests of the sparse LDLᵀ (IPOPT
    /// `mumps_pivtol`): a 1×1 pivot must satisfy |a_jj| ≥ u · max_i |a_ij|.
    /// Smaller keeps more of the fill-reducing order, larger is more stable.
    pub pivot_tolerance: f64,
    /// Largest u reached when a step's iterative refinement fails and the
    /// factorization is repeated with u ← min(u^0.75, this) (`mumps_pivtolmax`).
    pub pivot_tolerance_max: f64,
    /// Keep the per-iteration history in the result.
    pub record_history: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            tol: 1e-8,
            max_iter: 3000,
            dual_inf_tol: 1.0,
            constr_viol_tol: 1e-4,
            compl_inf_tol: 1e-4,
            acceptable_tol: 1e-6,
            acceptable_iter: 15,
            acceptable_dual_inf_tol: 1e10,
            acceptable_constr_viol_tol: 1e-2,
            acceptable_compl_inf_tol: 1e-2,
            acceptable_obj_change_tol: 1e20,
            diverging_iterates_tol: 1e20,
            max_wall_time: 1e20,
            mu_init: 0.1,
            mu_strategy: MuStrategy::Monotone,
            mu_oracle: MuOracle::QualityFunction,
            mu_min: 1e-11,
            mu_max: 1e5,
            barrier_tol_factor: 10.0,
            mu_linear_decrease_factor: 0.2,
            mu_superlinear_decrease_power: 1.5,
            tau_min: 0.99,
            bound_push: 1e-2,
            bound_frac: 1e-2,
            slack_bound_push: 1e-2,
            slack_bound_frac: 1e-2,
            bound_relax_factor: 1e-8,
            bound_mult_init_val: 1.0,
            constr_mult_init_max: 1e3,
            warm_start_init_point: false,
            warm_start_bound_push: 1e-3,
            warm_start_bound_frac: 1e-3,
            warm_start_slack_bound_push: 1e-3,
            warm_start_slack_bound_frac: 1e-3,
            warm_start_mult_bound_push: 1e-3,
            nlp_scaling_max_gradient: 100.0,
            nlp_scaling_min_value: 1e-8,
            nlp_scaling_gradient_based: true,
            obj_scaling_factor: 1.0,
            max_soc: 4,
            resto_penalty_parameter: 1000.0,
            required_infeasibility_reduction: 0.9,
            print_level: 0,
            max_refinement_steps: 10,
            min_refinement_steps: 1,
            perturb_always_cd: false,
            predict_singular_first_trial: true,
            pivot_tolerance: 1e-6,
            pivot_tolerance_max: 0.1,
            record_history: false,
        }
    }
}
