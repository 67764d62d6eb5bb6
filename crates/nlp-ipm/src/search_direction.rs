//! The primal-dual search direction (IPOPT's `PDSearchDirCalculator` with
//! `PDFullSpaceSolver`): the Newton system of the barrier problem, reduced
//! to the augmented system [`Kkt`], factored with inertia correction
//! ([`Perturbation`]) and solved with iterative refinement on the full
//! (unreduced) system.

use std::time::Instant;

use crate::Options;
use crate::iterate::{Iterate, Layout};
use crate::iterate_data::IterateData;
use crate::kkt::{FactorOutcome, Kkt, PivotTolerance};
use crate::perturbation::Perturbation;
use crate::problem_data::InnerNlp;
use crate::residuals::{damping, norm_inf};

/// IPOPT `residual_ratio_max`, `residual_ratio_singular`, `residual_improvement_factor`.
const RESIDUAL_RATIO_MAX: f64 = 1e-10;
const RESIDUAL_RATIO_SINGULAR: f64 = 1e-5;
const RESIDUAL_IMPROVEMENT_FACTOR: f64 = 0.999999999;

/// The KKT system, its inertia correction and the full-system vectors.
pub(crate) struct SearchDirection {
    kkt: Kkt,
    pert: Perturbation,
    /// Σ = Z_L (W−L)⁻¹ + Z_U (U−W)⁻¹ of the current iterate.
    sigma: Vec<f64>,
    /// Right-hand side of the full system and its solution: strategies
    /// that solve with the current factorization (second-order correction,
    /// μ oracle) write `rhs`, call [`SearchDirection::solve_with_refinement`]
    /// and read `sol`.
    pub rhs: Iterate,
    pub sol: Iterate,
    /// Residual and correction of the iterative refinement.
    res: Iterate,
    corr: Iterate,
    /// Augmented-system vectors (length `kkt.dim`).
    kv: Vec<f64>,
    kres: Vec<f64>,
    min_refinement_steps: usize,
    max_refinement_steps: usize,
    /// Time in numeric factorizations and in solves.
    pub t_factor: f64,
    pub t_solve: f64,
}

/// Which full right-hand side [`SearchDirection::reduced_solve`] reads.
#[derive(Clone, Copy)]
enum Which {
    Rhs,
    Res,
}

impl SearchDirection {
    /// The KKT pattern of `nlp` (layout `lay`) and its symbolic analysis.
    pub fn new(nlp: &dyn InnerNlp, lay: &Layout, opts: &Options) -> Result<Self, String> {
        let kkt = Kkt::new(
            lay.n,
            &lay.ineq,
            lay.m,
            nlp.hess_structure(),
            nlp.jac_structure(),
            PivotTolerance {
                initial: opts.pivot_tolerance,
                max: opts.pivot_tolerance_max,
            },
        )?;
        let (nw, m) = (lay.nw, lay.m);
        let dim = kkt.dim;
        let z = || Iterate::zeros(nw, m);
        Ok(Self {
            kkt,
            pert: Perturbation::new(opts.perturb_always_cd, opts.predict_singular_first_trial),
            sigma: vec![0.0; nw],
            rhs: z(),
            sol: z(),
            res: z(),
            corr: z(),
            kv: vec![0.0; dim],
            kres: vec![0.0; dim],
            min_refinement_steps: opts.min_refinement_steps,
            max_refinement_steps: opts.max_refinement_steps,
            t_factor: 0.0,
            t_solve: 0.0,
        })
    }

    /// Σ = Z_L (W−L)⁻¹ + Z_U (U−W)⁻¹.
    fn compute_sigma(&mut self, data: &IterateData) {
        let (lay, it) = (&data.lay, &data.it);
        for i in 0..lay.nw {
            let mut s = 0.0;
            if lay.has_lo[i] {
                s += it.zl[i] / (it.w[i] - lay.lo[i]);
            }
            if lay.has_up[i] {
                s += it.zu[i] / (lay.up[i] - it.w[i]);
            }
            self.sigma[i] = s;
        }
    }

    /// Newton right-hand side of the full system into `self.rhs`.
    pub fn newton_rhs(&mut self, data: &IterateData) {
        let (lay, it, mu) = (&data.lay, &data.it, data.mu);
        for i in 0..lay.nw {
            self.rhs.w[i] = -(data.res.grad_lag[i] + damping(lay, i, mu));
            self.rhs.zl[i] = if lay.has_lo[i] {
                mu - (it.w[i] - lay.lo[i]) * it.zl[i]
            } else {
                0.0
            };
            self.rhs.zu[i] = if lay.has_up[i] {
                mu - (lay.up[i] - it.w[i]) * it.zu[i]
            } else {
                0.0
            };
        }
        for j in 0..lay.m {
            self.rhs.y[j] = -data.res.rc[j];
        }
    }

    /// Solve the reduced system for the full right-hand side (`rhs` or
    /// `res`), writing the full solution into `sol` or `corr`.
    fn reduced_solve(&mut self, which: Which, data: &IterateData) {
        let (lay, it) = (&data.lay, &data.it);
        let nw = lay.nw;
        let (rhs, out) = match which {
            Which::Rhs => (&self.rhs, &mut self.sol),
            Which::Res => (&self.res, &mut self.corr),
        };
        for i in 0..nw {
            let mut v = rhs.w[i];
            if lay.has_lo[i] {
                v += rhs.zl[i] / (it.w[i] - lay.lo[i]);
            }
            if lay.has_up[i] {
                v -= rhs.zu[i] / (lay.up[i] - it.w[i]);
            }
            self.kv[i] = v;
        }
        for j in 0..lay.m {
            self.kv[nw + j] = rhs.y[j];
        }
        self.kkt.solve_in_place(&mut self.kv);
        out.w.copy_from_slice(&self.kv[..nw]);
        out.y.copy_from_slice(&self.kv[nw..]);
        for i in 0..nw {
            out.zl[i] = if lay.has_lo[i] {
                (rhs.zl[i] - it.zl[i] * out.w[i]) / (it.w[i] - lay.lo[i])
            } else {
                0.0
            };
            out.zu[i] = if lay.has_up[i] {
                (rhs.zu[i] + it.zu[i] * out.w[i]) / (lay.up[i] - it.w[i])
            } else {
                0.0
            };
        }
    }

    /// res = rhs − K_full · sol; returns the residual ratio.
    fn full_residual(&mut self, nrhs: f64, data: &IterateData) -> f64 {
        let (lay, it) = (&data.lay, &data.it);
        let nw = lay.nw;
        self.kv[..nw].copy_from_slice(&self.sol.w);
        self.kv[nw..].copy_from_slice(&self.sol.y);
        self.kkt.matvec(&self.kv, &mut self.kres);
        let (sol, rhs, res) = (&self.sol, &self.rhs, &mut self.res);
        let (mut nres, mut nsol) = (0.0f64, 0.0f64);
        for i in 0..nw {
            let (sw, szl, szu) = (sol.w[i], sol.zl[i], sol.zu[i]);
            let rw = rhs.w[i] - (self.kres[i] - self.sigma[i] * sw - szl + szu);
            let rl = if lay.has_lo[i] {
                rhs.zl[i] - (it.zl[i] * sw + (it.w[i] - lay.lo[i]) * szl)
            } else {
                0.0
            };
            let ru = if lay.has_up[i] {
                rhs.zu[i] - (-it.zu[i] * sw + (lay.up[i] - it.w[i]) * szu)
            } else {
                0.0
            };
            res.w[i] = rw;
            res.zl[i] = rl;
            res.zu[i] = ru;
            nres = nres.max(rw.abs()).max(rl.abs()).max(ru.abs());
            nsol = nsol.max(sw.abs()).max(szl.abs()).max(szu.abs());
        }
        for j in 0..lay.m {
            let r = rhs.y[j] - self.kres[nw + j];
            res.y[j] = r;
            nres = nres.max(r.abs());
            nsol = nsol.max(sol.y[j].abs());
        }
        let denom = nsol.min(1e6 * nrhs) + nrhs;
        if !(nres.is_finite() && nsol.is_finite()) {
            f64::INFINITY
        } else if denom == 0.0 {
            if nres == 0.0 { 0.0 } else { f64::INFINITY }
        } else {
            nres / denom
        }
    }

    /// Solve for `rhs` with the current factorization and iterative
    /// refinement on the full system; the solution is in `sol`. Returns the
    /// residual ratio.
    pub fn solve_with_refinement(&mut self, data: &IterateData) -> f64 {
        let t = Instant::now();
        let nrhs = it_norm_inf(&self.rhs);
        self.reduced_solve(Which::Rhs, data);
        let mut ratio = self.full_residual(nrhs, data);
        let mut steps = 0;
        loop {
            if steps >= self.max_refinement_steps {
                break;
            }
            if steps >= self.min_refinement_steps && ratio <= RESIDUAL_RATIO_MAX {
                break;
            }
            self.reduced_solve(Which::Res, data);
            add_into(&mut self.sol, &self.corr);
            steps += 1;
            let old = ratio;
            ratio = self.full_residual(nrhs, data);
            if ratio > RESIDUAL_RATIO_MAX
                && steps > self.min_refinement_steps
                && ratio > RESIDUAL_IMPROVEMENT_FACTOR * old
            {
                break;
            }
        }
        self.t_solve += t.elapsed().as_secs_f64();
        ratio
    }

    /// Factor the augmented system at the current iterate with inertia
    /// correction (Algorithm IC) and solve it for the Newton step of the
    /// barrier problem, into `sol`. Returns false if no acceptable
    /// factorization was found.
    pub fn factor_and_solve(&mut self, data: &IterateData) -> bool {
        self.compute_sigma(data);
        self.newton_rhs(data);
        self.pert.start(data.mu);
        let mut bad_refinement = 0;
        let mut first = !self.pert.predicted && self.pert.dc == 0.0;
        loop {
            self.kkt.fill(
                Some(&data.hess),
                &data.jac,
                &self.sigma,
                self.pert.dw,
                self.pert.dc,
            );
            let t = Instant::now();
            let outcome = self.kkt.factor();
            self.t_factor += t.elapsed().as_secs_f64();
            if first {
                first = false;
                self.pert.observe_first_trial(matches!(
                    outcome,
                    FactorOutcome::Singular | FactorOutcome::TooFewNegative
                ));
            }
            let ok = match outcome {
                FactorOutcome::Ok => {
                    let ratio = self.solve_with_refinement(data);
                    if (ratio.is_nan() || ratio > RESIDUAL_RATIO_SINGULAR) && bad_refinement < 6 {
                        bad_refinement += 1;
                        // As IPOPT: a more stable pivot sequence first, then
                        // treat the matrix as singular.
                        if self.kkt.increase_quality() {
                            continue;
                        }
                        self.pert.singular()
                    } else {
                        break;
                    }
                }
                FactorOutcome::Singular | FactorOutcome::TooFewNegative => self.pert.singular(),
                FactorOutcome::WrongInertia => self.pert.wrong_inertia(),
            };
            if !ok {
                return false;
            }
        }
        self.pert.finalize();
        true
    }

    /// The KKT system (for its statistics).
    pub fn kkt(&self) -> &Kkt {
        &self.kkt
    }

    /// δ_w of the last inertia correction.
    pub fn regularization(&self) -> f64 {
        self.pert.dw
    }

    /// A factorization of the current iterate's matrix is available.
    pub fn has_factorization(&self) -> bool {
        self.kkt.have_factor
    }

    /// Forget the factorization (it belongs to an abandoned iterate).
    pub fn discard_factorization(&mut self) {
        self.kkt.have_factor = false;
    }

    /// Least-squares multipliers y = argmin ‖∇f + Aᵀy − z_L + z_U‖₂ at the
    /// iterate of `data`, from [[I, Aᵀ],[A, 0]] (the KKT pattern with W = 0
    /// and Σ = I). `None` if that matrix is singular: wrong inertia, or a
    /// pivot at round-off level relative to the largest one (IPOPT's
    /// least-squares multipliers fail then). The factorization is discarded
    /// afterwards.
    pub fn least_squares_multipliers(&mut self, data: &IterateData) -> Option<&[f64]> {
        let lay = &data.lay;
        let nw = lay.nw;
        for v in self.sigma.iter_mut() {
            *v = 1.0;
        }
        self.kkt.fill(None, &data.jac, &self.sigma, 0.0, 0.0);
        if self.kkt.factor() != FactorOutcome::Ok {
            return None;
        }
        if self.kkt.min_pivot <= 1e-12 * self.kkt.max_pivot {
            self.kkt.have_factor = false;
            return None;
        }
        for i in 0..nw {
            let gf = if i < lay.n { data.grad_f[i] } else { 0.0 };
            self.kv[i] = -(gf - data.it.zl[i] + data.it.zu[i]);
        }
        for j in 0..lay.m {
            self.kv[nw + j] = 0.0;
        }
        self.kkt.solve_in_place(&mut self.kv);
        self.kkt.have_factor = false;
        Some(&self.kv[nw..])
    }

    /// Take the solution as the search direction `data.d`. False if it is
    /// not finite.
    pub fn store_direction(&self, data: &mut IterateData) -> bool {
        if !it_all_finite(&self.sol) {
            return false;
        }
        data.d.copy_from(&self.sol);
        data.step.reg = self.regularization();
        true
    }
}

/// Max-norm over all four parts of `v`.
fn it_norm_inf(v: &Iterate) -> f64 {
    norm_inf(&v.w)
        .max(norm_inf(&v.y))
        .max(norm_inf(&v.zl))
        .max(norm_inf(&v.zu))
}

/// Every entry of `v` is finite.
fn it_all_finite(v: &Iterate) -> bool {
    v.w.iter()
        .chain(v.y.iter())
        .chain(v.zl.iter())
        .chain(v.zu.iter())
        .all(|a| a.is_finite())
}

/// a += b.
fn add_into(a: &mut Iterate, b: &Iterate) {
    for (x, y) in a.w.iter_mut().zip(&b.w) {
        *x += y;
    }
    for (x, y) in a.y.iter_mut().zip(&b.y) {
        *x += y;
    }
    for (x, y) in a.zl.iter_mut().zip(&b.zl) {
        *x += y;
    }
    for (x, y) in a.zu.iter_mut().zip(&b.zu) {
        *x += y;
    }
}
