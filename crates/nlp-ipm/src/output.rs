//! Console output in IPOPT's format: the iteration table
//! (`"%4d %14.7e %7.2e %7.2e %5.1f %7.2e %5s %7.2e %7.2e%c%3d"`, header every
//! 10 rows, restoration rows marked with `r`) and the final summary.

use crate::info::SolveInfo;
use crate::iterate_data::IterateData;
use crate::problem_data::ProblemData;
use crate::search_direction::SearchDirection;
use crate::{IterationRecord, NlpProblem, Status};

/// The table header (IPOPT's).
pub(crate) const HEADER: &str =
    "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls";

/// C's `%.{prec}e`.
pub(crate) fn fmt_e(v: f64, prec: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.prec$e}");
    match s.split_once('e') {
        Some((mant, exp)) => {
            let e: i32 = exp.parse().unwrap_or(0);
            format!("{mant}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
        }
        None => s,
    }
}

/// One row of the iteration table.
pub(crate) fn format_row(r: &IterationRecord) -> String {
    let rg = if r.regularization > 0.0 {
        format!("{:5.1}", r.regularization.log10())
    } else {
        "   - ".to_string()
    };
    format!(
        "{:4}{}{:>14} {:>7} {:>7} {:5.1} {:>7} {:>5} {:>7} {:>7}{}{:3}",
        r.iter,
        if r.restoration { 'r' } else { ' ' },
        fmt_e(r.objective, 7),
        fmt_e(r.inf_pr, 2),
        fmt_e(r.inf_du, 2),
        r.mu.log10(),
        fmt_e(r.d_norm, 2),
        rg,
        fmt_e(r.alpha_du, 2),
        fmt_e(r.alpha_pr, 2),
        r.tag,
        r.ls_trials
    )
}

/// IPOPT's exit message of a status.
pub(crate) fn status_message(s: Status) -> &'static str {
    match s {
        Status::Success => "EXIT: Optimal Solution Found.",
        Status::Acceptable => "EXIT: Solved To Acceptable Level.",
        Status::Infeasible => {
            "EXIT: Converged to a point of local infeasibility. Problem may be infeasible."
        }
        Status::MaxIterations => "EXIT: Maximum Number of Iterations Exceeded.",
        Status::MaxWallTime => "EXIT: Maximum wallclock time exceeded.",
        Status::RestorationFailed => "EXIT: Restoration Failed!",
        Status::InvalidNumber => "EXIT: Invalid number in NLP function or derivative detected.",
        Status::StepTooSmall => "EXIT: Search Direction is becoming Too Small.",
        Status::Diverging => "EXIT: Iterates diverging; problem might be unbounded.",
        Status::UserStop => "EXIT: Stopping optimization at current point as requested by user.",
        Status::StepComputationFailed => "EXIT: Error in step computation!",
        Status::NotEnoughDegreesOfFreedom => "EXIT: Problem has too few degrees of freedom.",
    }
}

/// The problem statistics printed before the table.
pub(crate) fn print_banner<P: NlpProblem + ?Sized>(pd: &ProblemData<'_, P>, n_free: usize) {
    println!("nlp-ipm: interior-point filter line-search solver (Wächter & Biegler 2006)");
    println!(
        "Number of variables: {} ({} fixed), constraints: {} ({} equality), nonzeros in Jacobian: {}",
        pd.n_full,
        pd.n_full - n_free,
        pd.m,
        pd.n_eq,
        pd.jac_full_struct.len()
    );
    println!();
}

/// The row of the current iterate of `data`: printed (header every 10
/// rows) and recorded as `sh` asks.
pub(crate) fn iteration_row(
    sh: &mut SolveInfo,
    data: &IterateData,
    restoration: bool,
) -> IterationRecord {
    let rec = IterationRecord {
        iter: sh.iter,
        objective: data.report_obj,
        inf_pr: data.report_inf_pr,
        inf_du: data.last_error.1,
        mu: data.mu,
        d_norm: data.step.d_norm,
        regularization: data.step.reg,
        alpha_du: data.step.alpha_du,
        alpha_pr: data.step.alpha_pr,
        ls_trials: data.step.ls,
        restoration,
        tag: data.step.tag,
    };
    if sh.print {
        if sh.rows_printed.is_multiple_of(10) {
            println!("{HEADER}");
        }
        println!("{}", format_row(&rec));
        sh.rows_printed += 1;
    }
    if sh.record {
        sh.history.push(rec.clone());
    }
    rec
}

/// The final summary (IPOPT's): iterations, scaled and unscaled errors,
/// evaluation counts, KKT statistics, timings, exit message.
pub(crate) fn print_summary<P: NlpProblem + ?Sized>(
    data: &IterateData,
    dir: &SearchDirection,
    pd: &ProblemData<'_, P>,
    status: Status,
    sh: &SolveInfo,
) {
    let (e0, dual, primal, compl) = data.last_error;
    let df = pd.obj_scale;
    println!();
    println!("Number of Iterations....: {}", sh.iter);
    println!();
    println!("                                   (scaled)                 (unscaled)");
    println!(
        "Objective...............: {:>24}  {:>24}",
        fmt_e(data.f, 16),
        fmt_e(data.report_obj, 16)
    );
    println!(
        "Dual infeasibility......: {:>24}  {:>24}",
        fmt_e(dual, 16),
        fmt_e(dual / df, 16)
    );
    println!(
        "Constraint violation....: {:>24}  {:>24}",
        fmt_e(primal, 16),
        fmt_e(data.report_inf_pr, 16)
    );
    println!(
        "Complementarity.........: {:>24}  {:>24}",
        fmt_e(compl, 16),
        fmt_e(compl / df, 16)
    );
    println!(
        "Overall NLP error.......: {:>24}  {:>24}",
        fmt_e(e0, 16),
        fmt_e(e0.max(dual / df).max(data.report_inf_pr), 16)
    );
    println!();
    let c = &pd.counts;
    println!(
        "Number of objective function evaluations             = {}",
        c.objective
    );
    println!(
        "Number of objective gradient evaluations             = {}",
        c.gradient
    );
    println!(
        "Number of constraint evaluations                     = {}",
        c.constraints
    );
    println!(
        "Number of constraint Jacobian evaluations            = {}",
        c.jacobian
    );
    println!(
        "Number of Lagrangian Hessian evaluations             = {}",
        c.hessian
    );
    let kkt = dir.kkt();
    println!(
        "KKT: dimension {}, LDL^T factorizations {}, delayed pivots {}, solves {}",
        kkt.dim, kkt.n_factorizations, kkt.n_delayed, kkt.n_solves
    );
    let total = sh.start.elapsed().as_secs_f64();
    let fact = sh.t_factor + dir.t_factor;
    let solve = sh.t_solve + dir.t_solve;
    println!(
        "Total seconds: {:.3} (evaluation {:.3}, symbolic {:.3}, factorization {:.3}, solve {:.3}, other {:.3})",
        total,
        pd.eval_secs,
        sh.t_symbolic,
        fact,
        solve,
        (total - pd.eval_secs - sh.t_symbolic - fact - solve).max(0.0)
    );
    println!();
    println!("{}", status_message(status));
}
