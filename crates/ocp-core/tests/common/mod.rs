//! Shared helpers for ocp-core tests: finite-difference checks of an
//! assembled NLP, and a problem exercising every feature.
#![allow(dead_code)]

use nlp_ipm::NlpProblem;
use num_dual::DualNum;
use ocp_core::*;

/// Deterministic pseudo-random numbers in [-1, 1].
pub struct Lcg(pub u64);
impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn lagrangian_gradient(nlp: &dyn NlpProblem, x: &[f64], sigma: f64, lam: &[f64]) -> Vec<f64> {
    let n = nlp.num_variables();
    let mut g = vec![0.0; n];
    nlp.gradient(x, &mut g);
    for v in g.iter_mut() {
        *v *= sigma;
    }
    let js = nlp.jacobian_structure();
    let mut jv = vec![0.0; js.len()];
    nlp.jacobian_values(x, &mut jv);
    for (k, &(r, c)) in js.iter().enumerate() {
        g[c] += lam[r] * jv[k];
    }
    g
}

/// Max relative error of the gradient, Jacobian and Hessian against central
/// differences at `x` with multipliers `lam` and objective factor `sigma`.
pub fn fd_errors(nlp: &dyn NlpProblem, x: &[f64], sigma: f64, lam: &[f64]) -> (f64, f64, f64) {
    let n = nlp.num_variables();
    let m = nlp.num_constraints();
    let rel = |a: f64, b: f64| (a - b).abs() / (1.0 + a.abs().max(b.abs()));
    // gradient
    let mut g = vec![0.0; n];
    nlp.gradient(x, &mut g);
    let mut eg: f64 = 0.0;
    let mut xp = x.to_vec();
    for i in 0..n {
        let h = 1e-6 * (1.0 + x[i].abs());
        xp[i] = x[i] + h;
        let fp = nlp.objective(&xp);
        xp[i] = x[i] - h;
        let fm = nlp.objective(&xp);
        xp[i] = x[i];
        eg = eg.max(rel(g[i], (fp - fm) / (2.0 * h)));
    }
    // jacobian (dense)
    let js = nlp.jacobian_structure();
    let mut jv = vec![0.0; js.len()];
    nlp.jacobian_values(x, &mut jv);
    let mut jd = vec![0.0; m * n];
    for (k, &(r, c)) in js.iter().enumerate() {
        jd[r * n + c] += jv[k];
    }
    let mut ej: f64 = 0.0;
    let mut gp = vec![0.0; m];
    let mut gm = vec![0.0; m];
    for i in 0..n {
        let h = 1e-6 * (1.0 + x[i].abs());
        xp[i] = x[i] + h;
        nlp.constraints(&xp, &mut gp);
        xp[i] = x[i] - h;
        nlp.constraints(&xp, &mut gm);
        xp[i] = x[i];
        for r in 0..m {
            ej = ej.max(rel(jd[r * n + i], (gp[r] - gm[r]) / (2.0 * h)));
        }
    }
    // hessian (dense lower)
    let hs = nlp.hessian_structure();
    let mut hv = vec![0.0; hs.len()];
    nlp.hessian_values(x, sigma, lam, &mut hv);
    let mut hd = vec![0.0; n * n];
    for (k, &(r, c)) in hs.iter().enumerate() {
        assert!(r >= c, "hessian entry above diagonal");
        hd[r * n + c] += hv[k];
        if r != c {
            hd[c * n + r] += hv[k];
        }
    }
    let mut eh: f64 = 0.0;
    for i in 0..n {
        let h = 1e-5 * (1.0 + x[i].abs());
        xp[i] = x[i] + h;
        let lp = lagrangian_gradient(nlp, &xp, sigma, lam);
        xp[i] = x[i] - h;
        let lm = lagrangian_gradient(nlp, &xp, sigma, lam);
        xp[i] = x[i];
        for j in 0..n {
            eh = eh.max(rel(hd[j * n + i], (lp[j] - lm[j]) / (2.0 * h)));
        }
    }
    (eg, ej, eh)
}

/// A random point near the starting point, and random multipliers.
pub fn random_point(nlp: &OcpNlp, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut r = Lcg(seed);
    let x: Vec<f64> = nlp
        .starting_point()
        .iter()
        .map(|&v| v + 0.3 * r.next() + 0.05)
        .collect();
    let lam: Vec<f64> = (0..nlp.layout().num_constraints)
        .map(|_| r.next())
        .collect();
    (x, lam)
}

// ---------- a problem using every feature ----------
// Phase 0: implicit dynamics of a point mass on a spring with a control force
// and an algebraic variable z tied by a path constraint z = x·p0 (bounded),
// free initial time and duration, integrand with t dependence.
// Phase 1: explicit dynamics with a parameter and time.
// Events: continuity with an impulse variable; objective with a ratio of an
// integral and a parameter sum.

struct Implicit;
impl PhaseFunction for Implicit {
    fn num_outputs(&self) -> usize {
        2
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        // q̇ = v ; m(q) v̇ + k q = u + z, m(q) = 1 + 0.1 q²
        out[0] = a.xdot[0] - a.x[1];
        out[1] = (a.x[0] * a.x[0] * 0.1 + 1.0) * a.xdot[1] + a.x[0] * a.p[1]
            - a.u[0]
            - a.z[0] * a.t.sin();
    }
}
struct ZPath;
impl PhaseFunction for ZPath {
    fn num_outputs(&self) -> usize {
        2
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        out[0] = a.z[0] - a.x[0] * a.p[0] + a.xdot[1] * 0.1;
        out[1] = a.u[0] * a.u[0] + a.x[1].sin();
    }
}
struct Cost0;
impl PhaseFunction for Cost0 {
    fn num_outputs(&self) -> usize {
        2
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        out[0] = a.u[0] * a.u[0] * (a.t * 0.1 + 1.0);
        out[1] = a.x[0].exp() * a.z[0];
    }
}
struct Explicit;
impl PhaseFunction for Explicit {
    fn num_outputs(&self) -> usize {
        2
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        out[0] = a.x[1] * a.p[0];
        out[1] = -a.x[0].sin() * a.p[1] + a.u[0] * a.t.cos();
    }
}
struct Cost1;
impl PhaseFunction for Cost1 {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        out[0] = a.u[0] * a.u[0] + a.x[0] * a.x[1] * a.x[1];
    }
}
struct Link;
impl BoundaryFunction for Link {
    fn num_outputs(&self) -> usize {
        3
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        let (m, p) = (&a.endpoints[0], &a.endpoints[1]);
        out[0] = p.x[0] - m.x[0] - a.p[0];
        out[1] = p.x[1] * (m.x[0] * m.x[0] + 1.0) - m.x[1] - a.v[0];
        out[2] = a.t0[1] - a.final_time(0) + m.u[0] * m.z[0] * 0.01;
    }
}
struct Ratio;
impl BoundaryFunction for Ratio {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        out[0] = (a.integrals[0][0] + a.integrals[1][0] + a.integrals[0][1] * 0.1)
            / (a.p[0] + a.p[1])
            + a.endpoints[0].x[1] * a.endpoints[0].x[1] * a.duration[1];
    }
}

pub fn kitchen_sink(n: usize) -> Problem {
    let mut p0 = Phase::new(
        "implicit",
        Mesh::from_fractions(&(1..=n).map(|k| k as f64).collect::<Vec<_>>()).unwrap(),
    );
    p0.add_state(
        Variable::new("q")
            .bounds(-5.0, 5.0)
            .fixed_initial(0.0)
            .nominal(2.0),
    );
    p0.add_state(Variable::new("v").bounds(-10.0, 10.0));
    p0.add_control(Variable::new("u").bounds(-3.0, 3.0).nominal(3.0));
    p0.add_algebraic(Variable::new("z").bounds(-10.0, 10.0));
    p0.set_initial_time(TimeSpec::free(0.0, 1.0));
    p0.set_duration(TimeSpec::free(0.1, 3.0).nominal(2.0));
    p0.set_implicit_dynamics(Implicit, vec![1.0, 2.0]);
    p0.add_scaled_path_constraint(
        "z-link",
        ZPath,
        vec![0.0, -1.0],
        vec![0.0, 4.0],
        vec![1.0, 3.0],
    );
    p0.add_integrand(&["effort", "ez"], Cost0);
    let mut p1 = Phase::new("explicit", Mesh::uniform(n).unwrap());
    p1.add_state(Variable::new("a").bounds(-5.0, 5.0).fixed_final(1.0));
    p1.add_state(Variable::new("b").bounds(-5.0, 5.0));
    p1.add_control(Variable::new("w").bounds(-2.0, 2.0));
    p1.set_initial_time(TimeSpec::free(0.0, 5.0));
    p1.set_duration(TimeSpec::free(0.1, 3.0));
    p1.set_dynamics(Explicit);
    p1.add_integrand(&["effort"], Cost1);
    let mut pb = Problem::new("kitchen_sink");
    pb.add_phase(p0);
    pb.add_phase(p1);
    pb.add_parameter(Variable::new("p0").bounds(0.5, 2.0));
    pb.add_parameter(Variable::new("k").bounds(0.5, 4.0).nominal(2.0));
    pb.add_event(
        Event::equality("link", vec![Endpoint::end(0), Endpoint::start(1)], Link)
            .with_variables(vec![Variable::new("impulse").bounds(-1.0, 1.0)]),
    );
    pb.set_objective(vec![Endpoint::end(1)], Ratio);
    pb
}

/// ẋ = v, v̇ = u (states x, v; control u).
pub struct DoubleIntegrator;
impl PhaseFunction for DoubleIntegrator {
    fn num_outputs(&self) -> usize {
        2
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, o: &mut [D]) {
        o[0] = a.x[1];
        o[1] = a.u[0];
    }
}

/// The integrand w u².
pub struct Effort(pub f64);
impl PhaseFunction for Effort {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, o: &mut [D]) {
        o[0] = a.u[0] * a.u[0] * self.0;
    }
}

/// The objective c · (first integral of the first phase).
pub struct ScaledIntegral(pub f64);
impl BoundaryFunction for ScaledIntegral {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, o: &mut [D]) {
        o[0] = a.integrals[0][0] * self.0;
    }
}
