#!/usr/bin/env python3
"""CasADi + IPOPT independent check of the FOUR-phase periodic swing-through
crutch gait (spec /work/shared/specs/crutch-model.md section 5.1 variant),
mirroring gaitopt's `--style four-phase` (crates/crutch-model/src/styles/
four_phase.rs, parts.rs; four-bar of model.rs).

Model: imported from casadi_crutch.py (parameters, M, k, k^e with the passive
hip, R, contact points / Jacobians / Cdot v, coordinate partitioning of the
single supports, bounds); nothing is re-derived here except the closed
four-bar of double support.

Phase sequence (cycle coordinates, feet of this stride at x = 0):
  ph1  stance on the feet (feet at 0), crutches swing          T1 in [0.15, 2] s
  E1   soft crutch touchdown at (L1, 0)
  ph2  double support 1 (feet at 0, tips at L1)                T2 in [0.02, 1] s
  LO1  lift-off of the feet
  ph3  swing on the crutches (tips at L1), legs swing through  T3 in [0.15, 2] s
  E2   soft foot touchdown at (L1 + L2, 0)
  ph4  double support 2 (tips at L1, feet at L1 + L2)           T4 in [0.02, 1] s
  LO2  lift-off of the crutches -> ph1 of the next cycle (shift L1 + L2)

Single supports (ph1, ph3): exactly casadi_crutch.py's partitioned points
  z = [sigma, phi, theta, rates(3), angular accelerations(3), lambda(2), tau],
  x, y, xd, yd, xdd, ydd from the anchored contact, 5 EOM rows; path rows
  x, y, xd, yd, hip flexion, shoulder flexion, friction cone (mu = 0.8);
  clearance of the swinging contact >= 0 on interior nodes and all midpoints.
Double supports (ph2, ph4): closed four-bar in minimal coordinates,
  z = [theta, thetad, thetadd, lambda_F(2), lambda_T(2), tau]; q(theta) from the
  circle intersection (hip = foot - l3 e(theta); shoulder at l2s from the hip
  and l1 from the tip, on the side `mode` of the hip -> tip line, mode = +1:
  shoulder flexed, sigma - phi > 0), as model.rs four_bar_pose; qd = q'(theta)
  thetad and qdd = q'(theta) thetadd + q''(theta) thetad^2 (exact derivatives of
  the closed pose: identical to solving [C_F; C_T] qd = 0 and
  [C_F; C_T] qdd + Cdot qd = 0 with the theta component given, as
  four_bar_velocity / four_bar_acceleration do); 5 EOM rows
  M a + k - k^e - R tau - C_F^T lambda_F - C_T^T lambda_T = 0; path rows x, y,
  xd, yd, hip and shoulder flexion, sigma, phi, sigmad, phid (their bounds),
  closure margin h^2 >= 1e-4 m^2 (Rust: (1 cm)^2), friction cones at both
  contacts, lambda_y >= 0 at both (variable bounds).
Touchdowns E1, E2 ("soft", parts.rs TransitionKind::SoftStrike): the new
  contact at its floor point (2 rows), theta and thetad continuous into the
  four-bar (2 rows), the new contact at rest C_new qd- = 0 (2 rows, |.| <= tol,
  tol = 0 exact; > 0 only as a continuation aid), and the assembly-mode row
  mode * assembly_side(q-) >= 0. No impulse.
Lift-offs LO1, LO2: angles and rates continuous (3 + 3 rows; the x shift by
  the stride at LO2 is implicit in the partitioned ph1). Variants:
  force-free  (spec 5.1, TransitionKind::LiftOff): lambda_open = (0, 0) at the
              double support's end point; that point's lambda_open is fixed to
              0 and its unilateral/friction rows of the opening contact are
              dropped (the Rust ReleaseWindow).
  moment-step (TransitionKind::LiftOffByMomentStep): no condition on lambda at
              the double support's end (lambda_y >= 0 and the cone hold there
              as everywhere); instead the released point's vertical
              acceleration at the start of the next single support (with that
              phase's tau and accelerations) is >= 0.
Cost: J = sum over the 4 phases of int tau^2 dt (Simpson) / (L1 + L2)
  [N^2 m s per m]; IPOPT minimises 1e-4 J, J is reported unscaled.
Mesh: separated Hermite-Simpson, N intervals per single support, Nd per double
  support (defaults 10 / 5). IPOPT exact Hessian, tol 1e-8, max_iter 3000.

Starts (--start, comma list):
  two-phase  ph1/ph3 from the two-phase optimum (casadi_crutch.py solved on the
             same N), ph2/ph4 held at the strike poses (theta of the strike pose,
             thetad of the keep-both impact map there, as Rust's
             guess_from_two_phase) for 0.05 s, lambda/thetadd consistent with
             the EOM at those states.
  cold       key poses (spec 5.7; A and B closed four-bar poses with phi =
             -0.05 / -0.15 rad as Rust KeyPoses) interpolated linearly,
             A->M1->B, hold B, B->M3->A, hold A; L1 = L2 = 1, T1 = T3 = 1.
  cold-short the same key-pose construction with the two-phase optimum's L1, L2,
             T1, T3.
  relax-td   continuation from `two-phase`: touchdown-speed tolerance
             2 -> 1 -> 0.5 -> 0.2 -> 0.1 -> 0.05 -> 0.02 -> 0.01 -> 0 m/s.
  relax-cyc  continuation from `two-phase`: LO2 (cycle-closure) continuity rows
             within +-delta, delta = 1 -> ... -> 0 (rad, rad/s).
  relax-both both tolerances relaxed together and tightened together.
  gap-td-cold / gap-td-two-phase
             first the minimal-touchdown-gap problem (the touchdown-at-rest rows
             |C_new qd-| <= delta with delta >= 0 a variable, minimise delta +
             1e-4 scaled J; everything else exact) from `cold` / `two-phase`,
             then the exact problem from its solution.
  from-moment-step (force-free only)
             gap-td-cold solved with the moment-step lift-off, then a
             continuation that bounds the opening contact's end force,
             |lambda_open(T)| <= s, s = 150 -> 0 N, then the force-free problem.
Every exact success is refined (--refine, default 20x5, 40x10, 80x20),
warm-started from the interpolated coarser solution, and post-checked
(work-energy balance, fine clearance, released points' accelerations).

Usage: benches/.venv/bin/python benches/casadi_four_phase.py [--n 10] [--nd 5]
         [--lift force-free,moment-step] [--modes ff,fe] [--start two-phase,cold,...]
Output: benches/results/casadi_four_phase.json (every run) and, for every
  successful run, benches/results/casadi_four_phase_solution_<tag>.json.
"""

import argparse
import json
import math
import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

import bench_common  # noqa: E402
import casadi_crutch as cc  # noqa: E402

P = cc.P
MG = cc.MG
DEG = cc.DEG
MU = P["mu"]
INF = ca.inf

NZS = cc.NZ          # 12 per single-support point
NZD = 8              # per double-support point: theta, thetad, thetadd, lamF(2), lamT(2), tau
NG = 6               # globals: T1, T2, T3, T4, L1, L2
IT = [0, 1, 2, 3]
IL1, IL2 = 4, 5


# ---------------------------------------------------------------------------
# Four-bar (model.rs four_bar_pose / assembly_side), CasADi
# ---------------------------------------------------------------------------
def four_bar_pose(th, foot_x, tip_x, mode):
    l1, l2s, l3, d1s = P["l1"], P["l2s"], P["l3"], P["d1s"]
    hx, hy = foot_x - ca.sin(th) * l3, ca.cos(th) * l3
    dx, dy = tip_x - hx, 0 - hy
    dd2 = dx * dx + dy * dy
    dd = ca.sqrt(dd2)
    a = (dd2 + l2s * l2s - l1 * l1) / (2 * dd)
    h2 = l2s * l2s - a * a
    h = ca.sqrt(h2)
    ux, uy = dx / dd, dy / dd
    shx = hx + ux * a - uy * h * mode
    shy = hy + uy * a + ux * h * mode
    phi = ca.atan2(-(shx - hx), shy - hy)
    sigma = ca.atan2(tip_x - shx, -(0 - shy))
    q = ca.vertcat(shx + ca.sin(sigma) * d1s, shy - ca.cos(sigma) * d1s, sigma, phi, th)
    return q, h2


def assembly_side(q):
    l1, l2s = P["l1"], P["l2s"]
    wx, wy = -ca.sin(q[3]) * l2s, ca.cos(q[3]) * l2s
    tx, ty = wx + ca.sin(q[2]) * l1, wy - ca.cos(q[2]) * l1
    return (tx * wy - ty * wx) / ca.sqrt(tx * tx + ty * ty)


# path rows of a double-support point
DPATH_LB = [-1.5, 0.6, -5.0, -5.0, -30 * DEG, -60 * DEG, -60 * DEG, -50 * DEG, -15, -15, 1e-4,
            -INF, -INF, -INF, -INF]
DPATH_UB = [3.5, 1.6, 5.0, 5.0, 100 * DEG, 100 * DEG, 60 * DEG, 30 * DEG, 15, 15, INF,
            0.0, 0.0, 0.0, 0.0]
DFRIC_F = [11, 12]
DFRIC_T = [13, 14]


def ds_functions(phase, mode):
    """Point functions of double support ph2 (feet at 0, tips at L1) or ph4
    (tips at L1, feet at L1 + L2) in assembly mode `mode`."""
    z = ca.SX.sym("z", NZD)
    L1, L2 = ca.SX.sym("L1"), ca.SX.sym("L2")
    th, thd, thdd = z[0], z[1], z[2]
    lamF, lamT, tau = z[3:5], z[5:7], z[7]
    foot_x = 0 if phase == 2 else L1 + L2
    q, h2 = four_bar_pose(th, foot_x, L1, mode)
    dq = ca.jacobian(q, th)
    d2q = ca.jacobian(dq, th)
    v = dq * thd
    a = dq * thdd + d2q * thd ** 2
    CF = cc.full_C(cc.C_foot_ang(q))
    CT = cc.full_C(cc.C_tip_ang(q))
    res = (ca.mtimes(cc.mass_matrix(q), a) + cc.coriolis(q, v) - cc.applied(q) - cc.R_VEC * tau
           - ca.mtimes(CF.T, lamF) - ca.mtimes(CT.T, lamT))
    path = ca.vertcat(q[0], q[1], v[0], v[1], q[4] - q[3], q[2] - q[3], q[2], q[3], v[2], v[3], h2,
                      lamF[0] - MU * lamF[1], -lamF[0] - MU * lamF[1],
                      lamT[0] - MU * lamT[1], -lamT[0] - MU * lamT[1])
    fdyn = ca.Function(f"dsdyn{phase}", [z, L1, L2], [res, path])
    fqv = ca.Function(f"dsqv{phase}", [z, L1, L2], [q, v, a, h2])
    return fdyn, fqv


def ss_qva():
    """q, v, a of a single-support point (casadi_crutch.partition) as functions."""
    out = {}
    for phase in (1, 3):
        z = ca.SX.sym("z", NZS)
        L1 = ca.SX.sym("L1")
        q, v, a, _ = cc.partition(z, phase, L1)
        out[phase] = ca.Function(f"ssqva{phase}", [z, L1], [q, v, a])
    return out


SSQVA = ss_qva()


# ---------------------------------------------------------------------------
# The OCP
# ---------------------------------------------------------------------------
class FourPhaseOCP:
    def __init__(self, N=10, Nd=5, lift="force-free", modes=(1.0, 1.0), td_tol=0.0, cyc_tol=0.0,
                 lo1_tol=0.0, cost_scale=1e-4, drop=(), gap=(), lam_end_max=None):
        """gap: names among "td", "cyc", "lo1": those rows get |r| <= delta with
        delta >= 0 a variable and the objective delta + 1e-4 * scaled J (the
        minimal gap problem, a diagnostic)."""
        self.N, self.Nd, self.lift, self.modes = N, Nd, lift, modes
        self.drop = tuple(drop)
        self.Ks = [2 * N + 1, 2 * Nd + 1, 2 * N + 1, 2 * Nd + 1]
        self.nzs = [NZS, NZD, NZS, NZD]
        sizes = [self.nzs[i] * self.Ks[i] for i in range(4)]
        self.offs = np.concatenate([[0], np.cumsum(sizes)]).astype(int)
        self.gap = tuple(gap)
        nw = int(self.offs[-1]) + NG + (1 if self.gap else 0)
        w = ca.SX.sym("w", nw)
        Z = [ca.reshape(w[self.offs[i]:self.offs[i + 1]], self.nzs[i], self.Ks[i]) for i in range(4)]
        G = w[self.offs[-1]:self.offs[-1] + NG]
        delta = w[-1] if self.gap else None
        T = [G[i] for i in IT]
        L1, L2 = G[IL1], G[IL2]
        g, lbg, ubg, blocks = [], [], [], []

        def add_tol(name, expr, tol, key):
            if key in self.gap:
                add(name + " (gap -)", expr - delta, -INF, 0.0)
                add(name + " (gap +)", expr + delta, 0.0, INF)
            else:
                add(name, expr, -tol, tol)

        def add(name, expr, lb, ub):
            if any(name.startswith(d) for d in drop):
                return
            expr = ca.vec(expr)
            n = expr.numel()
            if n == 0:
                return
            start = sum(e.numel() for e in g)
            g.append(expr)
            lbg.extend([lb] * n if np.isscalar(lb) else list(lb))
            ubg.extend([ub] * n if np.isscalar(ub) else list(ub))
            blocks.append((name, start, start + n))

        J = 0
        self.ssf, self.dsf = {}, {}
        force_free = lift == "force-free"
        for i in range(4):
            ph = i + 1
            K = self.Ks[i]
            n = N if ph in (1, 3) else Nd
            h = T[i] / n
            Zi = Z[i]
            if ph in (1, 3):
                fdyn, _ = cc.point_functions(ph)
                self.ssf[ph] = fdyn
                res, path, swing = fdyn.map(K)(Zi, L1)
                add(f"ph{ph} eom", res, 0.0, 0.0)
                add(f"ph{ph} path", path, cc.PATH_LB * K, cc.PATH_UB * K)
                add(f"ph{ph} clearance", swing[:, 1:K - 1], 0.0, INF)
                Xn, Xc = Zi[0:6, 0:K:2], Zi[0:6, 1:K:2]
                Fn = ca.vertcat(Zi[3:6, 0:K:2], Zi[6:9, 0:K:2])
                Fc = ca.vertcat(Zi[3:6, 1:K:2], Zi[6:9, 1:K:2])
                itau = 11
            else:
                mode = modes[0] if ph == 2 else modes[1]
                fdyn, fqv = ds_functions(ph, mode)
                self.dsf[ph] = (fdyn, fqv)
                res, path = fdyn.map(K)(Zi, L1, L2)
                add(f"ph{ph} eom", res, 0.0, 0.0)
                lb = np.tile(DPATH_LB, (K, 1))
                ub = np.tile(DPATH_UB, (K, 1))
                if force_free:
                    # the opening contact (feet in ph2, tips in ph4): its cone rows
                    # are dropped on the end point, where lambda_open = 0
                    rows = DFRIC_F if ph == 2 else DFRIC_T
                    lb[K - 1, rows] = -INF
                    ub[K - 1, rows] = INF
                # path is (15 x K): column-major vec -> point by point
                add(f"ph{ph} path", path, lb.ravel().tolist(), ub.ravel().tolist())
                Xn, Xc = Zi[0:2, 0:K:2], Zi[0:2, 1:K:2]
                Fn = ca.vertcat(Zi[1, 0:K:2], Zi[2, 0:K:2])
                Fc = ca.vertcat(Zi[1, 1:K:2], Zi[2, 1:K:2])
                itau = 7
            a_, b_ = slice(0, n), slice(1, n + 1)
            interp = Xc - (Xn[:, a_] + Xn[:, b_]) / 2 - h / 8 * (Fn[:, a_] - Fn[:, b_])
            colloc = Xn[:, b_] - Xn[:, a_] - h / 6 * (Fn[:, a_] + 4 * Fc + Fn[:, b_])
            add(f"ph{ph} collocation", ca.vertcat(interp, colloc), 0.0, 0.0)
            tn, tc = Zi[itau, 0:K:2], Zi[itau, 1:K:2]
            J = J + h / 6 * ca.sum2(tn[:, a_] ** 2 + 4 * tc ** 2 + tn[:, b_] ** 2)
        J = J / (L1 + L2)

        K1, K2, K3, K4 = self.Ks
        # ---- E1: end ph1 -> start ph2, soft crutch touchdown at (L1, 0)
        q1e, v1e, _ = SSQVA[1](Z[0][:, K1 - 1], L1)
        add("E1 tip position", cc.r_tip(q1e) - ca.vertcat(L1, 0), 0.0, 0.0)
        add("E1 theta, thetad", ca.vertcat(Z[1][0, 0] - q1e[4], Z[1][1, 0] - v1e[4]), 0.0, 0.0)
        add_tol("E1 tip at rest", ca.mtimes(cc.full_C(cc.C_tip_ang(q1e)), v1e), td_tol, "td")
        add("E1 assembly mode", modes[0] * assembly_side(q1e), 0.0, INF)
        # ---- LO1: end ph2 -> start ph3, feet lift off
        q2e, v2e, _, _ = self.dsf[2][1](Z[1][:, K2 - 1], L1, L2)
        q3s, v3s, a3s = SSQVA[3](Z[2][:, 0], L1)
        add_tol("LO1 continuity", ca.vertcat(q3s[2:5] - q2e[2:5], v3s[2:5] - v2e[2:5]), lo1_tol, "lo1")
        if not force_free:
            yddF = (cc.Cdot_foot_v(q3s, v3s) + ca.mtimes(cc.full_C(cc.C_foot_ang(q3s)), a3s))[1]
            add("LO1 foot accelerates up", yddF, 0.0, INF)
        # ---- E2: end ph3 -> start ph4, soft foot touchdown at (L1 + L2, 0)
        q3e, v3e, _ = SSQVA[3](Z[2][:, K3 - 1], L1)
        add("E2 foot position", cc.r_foot(q3e) - ca.vertcat(L1 + L2, 0), 0.0, 0.0)
        add("E2 theta, thetad", ca.vertcat(Z[3][0, 0] - q3e[4], Z[3][1, 0] - v3e[4]), 0.0, 0.0)
        add_tol("E2 foot at rest", ca.mtimes(cc.full_C(cc.C_foot_ang(q3e)), v3e), td_tol, "td")
        add("E2 assembly mode", modes[1] * assembly_side(q3e), 0.0, INF)
        # ---- LO2: end ph4 -> start ph1 (next cycle), crutches lift off
        q4e, v4e, _, _ = self.dsf[4][1](Z[3][:, K4 - 1], L1, L2)
        q1s, v1s, a1s = SSQVA[1](Z[0][:, 0], L1)
        add_tol("LO2 continuity (cycle)", ca.vertcat(q1s[2:5] - q4e[2:5], v1s[2:5] - v4e[2:5]), cyc_tol, "cyc")
        if not force_free:
            yddT = (cc.Cdot_tip_v(q1s, v1s) + ca.mtimes(cc.full_C(cc.C_tip_ang(q1s)), a1s))[1]
            add("LO2 tip accelerates up", yddT, 0.0, INF)

        self.w, self.J = w, J
        self.g = ca.vertcat(*g)
        self.lbg, self.ubg = np.array(lbg, float), np.array(ubg, float)
        self.blocks = blocks
        # variable bounds
        zl, zu = cc.z_bounds()
        dl = [-60 * DEG, -15, -1000, -3 * MG, 0.0, -3 * MG, 0.0, -200.0]
        du = [60 * DEG, 15, 1000, 3 * MG, 5 * MG, 3 * MG, 5 * MG, 200.0]
        lbx, ubx = [], []
        for i in range(4):
            if i in (0, 2):
                lbx += zl * self.Ks[i]
                ubx += zu * self.Ks[i]
            else:
                lo = np.tile(dl, (self.Ks[i], 1))
                hi = np.tile(du, (self.Ks[i], 1))
                cols = [3, 4] if i == 1 else [5, 6]   # ph2: feet open; ph4: tips open
                if force_free:
                    lo[-1, cols] = 0.0
                    hi[-1, cols] = 0.0
                elif lam_end_max is not None:
                    # continuation aid of the moment-step statement toward the
                    # force-free one: |lambda_open| <= lam_end_max at the DS end
                    lo[-1, cols] = [-lam_end_max, 0.0]
                    hi[-1, cols] = [lam_end_max, lam_end_max]
                lbx += lo.ravel().tolist()
                ubx += hi.ravel().tolist()
        lbx += [0.15, 0.02, 0.15, 0.02, 0.2, 0.2]
        ubx += [2.0, 1.0, 2.0, 1.0, 1.6, 1.6]
        if self.gap:
            lbx += [0.0]
            ubx += [INF]
        self.lbx, self.ubx = np.array(lbx, float), np.array(ubx, float)
        self.cost_scale = cost_scale
        self.Jfun = ca.Function("J", [w], [J])
        self.gfun = ca.Function("g", [w], [self.g])
        f = J * cost_scale
        if self.gap:
            f = delta + 1e-4 * f
        self.nlp = {"x": w, "f": f, "g": self.g}

    # -- packing ---------------------------------------------------------
    def unpack(self, wv):
        wv = np.asarray(wv, float).ravel()
        Zs = [wv[self.offs[i]:self.offs[i + 1]].reshape(self.Ks[i], self.nzs[i]).T for i in range(4)]
        return Zs, wv[self.offs[-1]:self.offs[-1] + NG].copy()

    def gap_value(self, wv):
        return float(np.asarray(wv).ravel()[-1]) if self.gap else 0.0

    def pack(self, Zs, G, delta=5.0):
        parts = [Z.T.ravel() for Z in Zs] + [np.asarray(G, float)[:NG]]
        if self.gap:
            parts.append([delta])
        return np.concatenate(parts)

    def violation(self, wv):
        """Max violation of constraints and bounds, and the worst block."""
        gv = np.array(self.gfun(ca.DM(wv))).ravel()
        vg = np.maximum(self.lbg - gv, 0) + np.maximum(gv - self.ubg, 0)
        vg[~np.isfinite(vg)] = np.inf
        wv = np.asarray(wv).ravel()
        vx = np.maximum(self.lbx - wv, 0) + np.maximum(wv - self.ubx, 0)
        per = {}
        for name, a, b in self.blocks:
            per[name] = float(np.max(vg[a:b])) if b > a else 0.0
        worst = max(per, key=per.get)
        return float(max(vg.max(), vx.max())), per, worst

    # -- evaluation helpers ----------------------------------------------
    def point_qv(self, ph, z, G):
        L1, L2 = G[IL1], G[IL2]
        if ph in (1, 3):
            q, v, a = SSQVA[ph](ca.DM(z), L1)
            h2 = None
        else:
            q, v, a, h2 = self.dsf[ph][1](ca.DM(z), L1, L2)
            h2 = float(h2)
        return np.array(q).ravel(), np.array(v).ravel(), np.array(a).ravel(), h2


# ---------------------------------------------------------------------------
# Guesses
# ---------------------------------------------------------------------------
def solve_two_phase(N):
    ocp = cc.CrutchOCP(N)
    solver = ca.nlpsol("two", "ipopt", ocp.nlp, bench_common.ipopt_opts(None, {"ipopt.max_iter": 3000}))
    sol = solver(x0=cc.initial_guess(ocp), lbx=ocp.lbx, ubx=ocp.ubx, lbg=ocp.lbg, ubg=ocp.ubg)
    st = solver.stats()
    wv = np.array(sol["x"]).ravel()
    return ocp, wv, st["return_status"], float(ocp.Jfun(ca.DM(wv)))


def ds_consistent(fqv_fun, mode, th, thd, tau, L1, L2, phase):
    """thetadd and the contact forces from the EOM at (theta, thetad, tau)."""
    z = ca.SX.sym("z", NZD)
    # linear in (thetadd, lamF, lamT): evaluate the residual at unit vectors
    fdyn, _ = ds_functions(phase, mode)
    base = np.zeros(NZD)
    base[0], base[1], base[7] = th, thd, tau
    r0 = np.array(fdyn(ca.DM(base), L1, L2)[0]).ravel()
    A = np.zeros((5, 5))
    for j, col in enumerate([2, 3, 4, 5, 6]):
        zz = base.copy()
        zz[col] = 1.0
        A[:, j] = np.array(fdyn(ca.DM(zz), L1, L2)[0]).ravel() - r0
    sol = np.linalg.solve(A, -r0)
    del z
    return sol  # thetadd, lamF(2), lamT(2)


def ds_hold(ocp, ph, th, thd, tau, G):
    K = ocp.Ks[ph - 1]
    mode = ocp.modes[0] if ph == 2 else ocp.modes[1]
    Z = np.zeros((NZD, K))
    Z[0], Z[1], Z[7] = th, thd, tau
    try:
        s = ds_consistent(None, mode, th, thd, tau, G[IL1], G[IL2], ph)
        if not np.all(np.isfinite(s)):
            raise ValueError
        s[2] = max(s[2], 0.05 * MG)
        s[4] = max(s[4], 0.05 * MG)
    except Exception:
        s = np.array([0.0, 0.0, 0.5 * MG, 0.0, 0.5 * MG])
    Z[2:7] = s[:, None]
    return Z


def closed_pose(phi, foot_x, tip_x, guess):
    """sigma, theta with feet at (foot_x, 0) and tips at (tip_x, 0) for a given phi
    (Newton; model.rs double_contact_pose)."""
    s, t = ca.SX.sym("s"), ca.SX.sym("t")
    ang = ca.vertcat(s, phi, t)
    zz = ca.vertcat(ang, ca.DM.zeros(9))
    q, _, _, _ = cc.partition(zz, 1, 0)
    q = ca.vertcat(q[0] + foot_x, q[1], q[2:5])
    r = cc.r_tip(q) - ca.vertcat(tip_x, 0)
    rf = ca.rootfinder("rf", "newton", ca.Function("f", [ca.vertcat(s, t)], [r]))
    st = np.array(rf(ca.DM(guess))).ravel()
    return np.array([st[0], phi, st[1]])


def guess_two_phase(ocp, two, t_double=0.05):
    ocp2, w2 = two
    Z1, Z3, G2 = ocp2.unpack(w2)
    L1, L2, T1, T3 = G2[cc.IL1], G2[cc.IL2], G2[cc.IT1], G2[cc.IT3]
    G = np.array([T1, t_double, T3, t_double, L1, L2])
    # strike poses and the keep-both impact map's thetad there
    zs = {}
    for ph, Zpre, new, old in ((2, Z1, "T", "F"), (4, Z3, "F", "T")):
        q, v = cc.qv_num(ocp2.qv[1 if ph == 2 else 3], Zpre[:, -1], L1)
        Cb = np.vstack([cc.C_num(q, new), cc.C_num(q, old)])
        _, vp = cc.impact_impulse(q, v, Cb)
        zs[ph] = ds_hold(ocp, ph, q[4], vp[4], Zpre[11, -1], G)
    Z1n = interp_phase(Z1, ocp.Ks[0])
    Z3n = interp_phase(Z3, ocp.Ks[2])
    return ocp.pack([Z1n, zs[2], Z3n, zs[4]], G)


def interp_phase(Z, K):
    s_from = np.linspace(0, 1, Z.shape[1])
    s_to = np.linspace(0, 1, K)
    return np.vstack([np.interp(s_to, s_from, Z[i]) for i in range(Z.shape[0])])


def ss_from_angles(K, T, waypoints, lam_y=MG):
    s = np.linspace(0, 1, K)
    Z = np.zeros((NZS, K))
    wp = np.array(waypoints)
    xs = np.linspace(0, 1, len(waypoints))
    for i in range(3):
        Z[i] = np.interp(s, xs, wp[:, i])
    dt = T / (K - 1)
    Z[3:6] = np.gradient(Z[0:3], dt, axis=1)
    Z[6:9] = np.gradient(Z[3:6], dt, axis=1)
    Z[10] = lam_y
    return Z


def guess_cold(ocp, L1=1.0, L2=1.0, T1=1.0, T3=1.0, Td=0.05):
    A = closed_pose(-0.05, 0.0, -L2, [-0.35, 0.45])
    B = closed_pose(-0.15, 0.0, L1, [0.35, -0.4])
    M1 = np.array([0.0, -5 * DEG, 0.0])
    M3 = np.array([0.0, -30 * DEG, 0.0])
    G = np.array([T1, Td, T3, Td, L1, L2])
    Z1 = ss_from_angles(ocp.Ks[0], T1, [A, M1, B])
    Z3 = ss_from_angles(ocp.Ks[2], T3, [B, M3, A])
    Z2 = ds_hold(ocp, 2, B[2], 0.0, 0.0, G)
    Z4 = ds_hold(ocp, 4, A[2], 0.0, 0.0, G)
    return ocp.pack([Z1, Z2, Z3, Z4], G)


def reinterp(ocp_from, w_from, ocp_to):
    Zs, G = ocp_from.unpack(w_from)
    return ocp_to.pack([interp_phase(Zs[i], ocp_to.Ks[i]) for i in range(4)], G,
                       max(ocp_from.gap_value(w_from), 1e-3))


# ---------------------------------------------------------------------------
# Solve, record, write
# ---------------------------------------------------------------------------
def solve(ocp, w0, max_iter=3000, tol=1e-8, warm=False):
    extra = {"ipopt.max_iter": max_iter, "ipopt.tol": tol}
    if warm:
        extra.update({"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-4,
                      "ipopt.warm_start_bound_push": 1e-6, "ipopt.warm_start_mult_bound_push": 1e-6})
    opts = bench_common.ipopt_opts(None, extra)
    opts["show_eval_warnings"] = False
    solver = ca.nlpsol("four", "ipopt", ocp.nlp, opts)
    t0 = time.perf_counter()
    sol = solver(x0=w0, lbx=ocp.lbx, ubx=ocp.ubx, lbg=ocp.lbg, ubg=ocp.ubg)
    wall = time.perf_counter() - t0
    st = solver.stats()
    wv = np.array(sol["x"]).ravel()
    return wv, st, wall


def record(ocp, wv, st, wall, **info):
    Zs, G = ocp.unpack(wv)
    viol, per, worst = ocp.violation(wv)
    it = st.get("iterations", {})
    rec = dict(info)
    rec.update({
        "N_single": ocp.N, "N_double": ocp.Nd, "lift": ocp.lift,
        "modes": "".join("f" if m > 0 else "e" for m in ocp.modes),
        "status": st["return_status"], "success": bool(st["success"]),
        "iterations": int(st["iter_count"]), "wall_s": wall,
        "J": float(ocp.Jfun(ca.DM(wv))),
        "T": [float(G[i]) for i in IT], "L1": float(G[IL1]), "L2": float(G[IL2]),
        "max_violation": viol, "worst_block": worst,
        "gap_rows": list(ocp.gap), "gap_delta": ocp.gap_value(wv),
        "violation_by_block": {k: v for k, v in per.items() if v > 1e-9},
        "final_inf_pr": float(it["inf_pr"][-1]) if it.get("inf_pr") else None,
        "final_inf_du": float(it["inf_du"][-1]) if it.get("inf_du") else None,
        "n": int(ocp.w.numel()), "m": int(ocp.g.numel()),
    })
    # diagnostics: strike poses, lift-off forces, min lambda_y, min h2
    diag = {}
    K = ocp.Ks
    for ph in (2, 4):
        Z = Zs[ph - 1]
        h2s, sh = [], []
        for j in range(K[ph - 1]):
            q, _, _, h2 = ocp.point_qv(ph, Z[:, j], G)
            h2s.append(h2)
            sh.append(q[2] - q[3])
        diag[f"ph{ph}_min_h2"] = float(np.nanmin(h2s)) if np.any(np.isfinite(h2s)) else None
        diag[f"ph{ph}_shoulder_flexion_deg"] = [float(np.nanmin(sh) / DEG), float(np.nanmax(sh) / DEG)]
        diag[f"ph{ph}_lambda_F_end"] = Z[3:5, -1].tolist()
        diag[f"ph{ph}_lambda_T_end"] = Z[5:7, -1].tolist()
        diag[f"ph{ph}_min_lambda_Fy"] = float(Z[4].min())
        diag[f"ph{ph}_min_lambda_Ty"] = float(Z[6].min())
        diag[f"ph{ph}_theta_deg"] = [float(Z[0, 0] / DEG), float(Z[0, -1] / DEG)]
    for ph in (1, 3):
        diag[f"ph{ph}_min_lambda_y"] = float(Zs[ph - 1][10].min())
        diag[f"ph{ph}_peak_tau"] = float(np.abs(Zs[ph - 1][11]).max())
    rec["diagnostics"] = diag
    return rec


def energy_fun():
    q, v = ca.SX.sym("q", 5), ca.SX.sym("v", 5)
    phiH = q[4] - q[3]
    u = phiH / DEG
    F = -ca.exp(1.4655 - 0.0750 * u) / 0.0750 - ca.exp(1.3403 + 0.0305 * u) / 0.0305 + 8.072 * u
    F0 = -math.exp(1.4655) / 0.0750 - math.exp(1.3403) / 0.0305
    Vh = -P["n_hip"] * DEG * (F - F0)
    return ca.Function("E", [q, v], [cc.kinetic(q, v) + cc.potential_g(q) + Vh])


EFUN = energy_fun()


def post_checks(ocp, wv):
    """Work-energy balance (no impacts: the net shoulder work over the cycle
    must vanish, and within each phase it equals the change of T + V_g + V_hip),
    clearance of the swinging contact on a fine cubic-Hermite resampling of the
    angles, the opening contacts' end forces and the released points' vertical
    accelerations."""
    Zs, G = ocp.unpack(wv)
    out = {"phase_work_j": [], "phase_energy_change_j": [], "phase_abs_work_j": []}
    for i in range(4):
        ph, K, Z = i + 1, ocp.Ks[i], Zs[i]
        n = (K - 1) // 2
        h = G[IT[i]] / n
        itau = 11 if ph in (1, 3) else 7
        pw, E = [], []
        for j in range(K):
            q, v, _, _ = ocp.point_qv(ph, Z[:, j], G)
            pw.append(Z[itau, j] * (v[2] - v[3]))
            E.append(float(EFUN(q, v)))
        pw = np.array(pw)
        simpson = lambda f: float(h / 6 * np.sum(f[0:K - 1:2] + 4 * f[1:K:2] + f[2:K:2]))
        out["phase_work_j"].append(simpson(pw))
        out["phase_abs_work_j"].append(simpson(np.abs(pw)))
        out["phase_energy_change_j"].append(E[-1] - E[0])
    W = sum(out["phase_work_j"])
    out["cycle_shoulder_work_j"] = W
    out["cycle_abs_shoulder_work_j"] = sum(out["phase_abs_work_j"])
    out["work_energy_residual_rel"] = float(abs(W) / max(out["cycle_abs_shoulder_work_j"], 1e-12))
    out["phase_work_minus_energy_change_j"] = [a - b for a, b in zip(out["phase_work_j"],
                                                                     out["phase_energy_change_j"])]
    clear = []
    for ph in (1, 3):
        Z = Zs[ph - 1]
        n = (ocp.Ks[ph - 1] - 1) // 2
        h = G[IT[ph - 1]] / n
        vals = []
        for k in range(n):
            x0, x1 = Z[0:3, 2 * k], Z[0:3, 2 * k + 2]
            d0, d1 = Z[3:6, 2 * k] * h, Z[3:6, 2 * k + 2] * h
            for t in np.linspace(0, 1, 21):
                if (k == 0 and t == 0) or (k == n - 1 and t == 1):
                    continue
                h00, h10 = 2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t
                h01, h11 = -2 * t ** 3 + 3 * t ** 2, t ** 3 - t ** 2
                z = np.zeros(NZS)
                z[0:3] = h00 * x0 + h10 * d0 + h01 * x1 + h11 * d1
                q, _, _ = SSQVA[ph](ca.DM(z), G[IL1])
                q = np.array(q).ravel()
                vals.append(float(cc.r_tip(ca.DM(q))[1] if ph == 1 else cc.r_foot(ca.DM(q))[1]))
        clear.append(min(vals))
    out["min_clearance_fine_m"] = clear
    # released points: vertical acceleration at the start of the next single support
    for name, ph, which in (("feet after LO1", 3, "F"), ("tips after LO2", 1, "T")):
        q, v, a, _ = ocp.point_qv(ph, Zs[ph - 1][:, 0], G)
        qd, vd, ad = ca.DM(q), ca.DM(v), ca.DM(a)
        if which == "F":
            acc = cc.Cdot_foot_v(qd, vd) + ca.mtimes(cc.full_C(cc.C_foot_ang(qd)), ad)
        else:
            acc = cc.Cdot_tip_v(qd, vd) + ca.mtimes(cc.full_C(cc.C_tip_ang(qd)), ad)
        out[f"vertical_acceleration_{which}_{'LO1' if ph == 3 else 'LO2'}_m_s2"] = float(acc[1])
    out["lambda_open_end_ph2_F"] = Zs[1][3:5, -1].tolist()
    out["lambda_open_end_ph4_T"] = Zs[3][5:7, -1].tolist()
    out["tau_jump_LO1"] = float(Zs[2][11, 0] - Zs[1][7, -1])
    out["tau_jump_LO2"] = float(Zs[0][11, 0] - Zs[3][7, -1])
    out["tau_jump_E1"] = float(Zs[1][7, 0] - Zs[0][11, -1])
    out["tau_jump_E2"] = float(Zs[3][7, 0] - Zs[2][11, -1])
    out["speed_m_per_s"] = float((G[IL1] + G[IL2]) / sum(G[i] for i in IT))
    return out


def solution_json(ocp, wv, path, meta):
    Zs, G = ocp.unpack(wv)
    out = {"meta": meta, "durations_s": [float(G[i]) for i in IT], "L1": float(G[IL1]), "L2": float(G[IL2]),
           "J": float(ocp.Jfun(ca.DM(wv))), "phases": []}
    names = ["stance on feet", "double support 1", "swing on crutches", "double support 2"]
    t0 = 0.0
    for i in range(4):
        ph = i + 1
        K, T, Z = ocp.Ks[i], float(G[IT[i]]), Zs[i]
        tt = np.linspace(0, T, K)
        rows = {k: [] for k in ("t_s", "node", "x", "y", "sigma", "phi", "theta", "xd", "yd",
                                "sigmad", "phid", "thetad", "tau")}
        if ph in (1, 3):
            rows.update({"sigmadd": [], "phidd": [], "thetadd": [], "lambda_x": [], "lambda_y": []})
        else:
            rows.update({"thetadd": [], "lambda_Fx": [], "lambda_Fy": [], "lambda_Tx": [], "lambda_Ty": [],
                         "h2": []})
        for j in range(K):
            q, v, a, h2 = ocp.point_qv(ph, Z[:, j], G)
            rows["t_s"].append(float(tt[j]))
            rows["node"].append(j % 2 == 0)
            for k, val in zip(("x", "y", "sigma", "phi", "theta"), q):
                rows[k].append(float(val))
            for k, val in zip(("xd", "yd", "sigmad", "phid", "thetad"), v):
                rows[k].append(float(val))
            if ph in (1, 3):
                rows["tau"].append(float(Z[11, j]))
                for k, val in zip(("sigmadd", "phidd", "thetadd", "lambda_x", "lambda_y"), Z[6:11, j]):
                    rows[k].append(float(val))
            else:
                rows["tau"].append(float(Z[7, j]))
                for k, val in zip(("thetadd", "lambda_Fx", "lambda_Fy", "lambda_Tx", "lambda_Ty"), Z[2:7, j]):
                    rows[k].append(float(val))
                rows["h2"].append(h2)
        out["phases"].append({"phase": ph, "name": names[i], "start_time_s": t0, "duration_s": T,
                              "intervals": ocp.N if ph in (1, 3) else ocp.Nd,
                              "note": "points = nodes and Hermite-Simpson midpoints (node flag); "
                                      "cycle coordinates, feet of ph1 at x = 0",
                              "points": rows})
        t0 += T
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)


TD_PATH = [2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.0]
CYC_PATH = [1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.0]
BOTH_PATH = list(zip([2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.0],
                     [1.0, 0.5, 0.3, 0.2, 0.1, 0.05, 0.02, 0.01, 0.0]))


def run_start(start, N, Nd, lift, modes, two, max_iter, res_dir, save, refine=()):
    runs = []
    tag = f"{start}_{lift}_{''.join('f' if m > 0 else 'e' for m in modes)}_N{N}x{Nd}"
    base = FourPhaseOCP(N, Nd, lift, modes)

    def finish(ocp, wv, st, wall, stage, extra=None):
        rec = record(ocp, wv, st, wall, start=start, stage=stage, **(extra or {}))
        print(f"  [{tag}] {stage:28s} {rec['status']:28s} it {rec['iterations']:5d} J {rec['J']:12.3f} "
              f"T {np.round(rec['T'], 4).tolist()} L {rec['L1']:.4f} {rec['L2']:.4f} "
              f"viol {rec['max_violation']:.2e} ({rec['worst_block']}) {wall:.1f}s", flush=True)
        runs.append(rec)
        return rec

    ok_status = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
    if start == "from-moment-step" and lift != "force-free":
        return runs            # the same as gap-td-cold for the moment-step statement
    if start in ("gap-td-cold", "gap-td-two-phase", "from-moment-step"):
        # stage 1: the minimal touchdown-speed gap problem (|C_new qd-| <= delta,
        # delta a variable, minimised); stage 2: the exact problem from it
        glift = "moment-step" if start == "from-moment-step" else lift
        og = FourPhaseOCP(N, Nd, glift, modes, gap=("td",))
        w0 = guess_two_phase(og, two) if start == "gap-td-two-phase" else guess_cold(og)
        wv, st, wall = solve(og, w0, max_iter)
        rec = finish(og, wv, st, wall, f"min touchdown gap ({glift})")
        print(f"     minimal touchdown speed gap delta = {rec['gap_delta']:.3e} m/s")
        Zs, G = og.unpack(wv)
        oe = FourPhaseOCP(N, Nd, glift, modes)
        w1 = oe.pack(Zs, G)
        wv, st, wall = solve(oe, w1, max_iter)
        rec = finish(oe, wv, st, wall, f"exact ({glift}) from the gap solution")
        final = (oe, wv, rec)
        if start == "from-moment-step" and lift == "force-free":
            if rec["status"] not in ok_status:
                final = (oe, wv, rec)
            else:
                # continuation: bound the opening contact's force at the DS end
                w = wv
                for smax in (150.0, 120.0, 100.0, 80.0, 60.0, 40.0, 20.0, 10.0, 5.0, 2.0, 1.0, 0.0):
                    oc = FourPhaseOCP(N, Nd, "moment-step", modes, lam_end_max=smax)
                    wv, st, wall = solve(oc, w, max_iter, warm=True)
                    if st["return_status"] not in ok_status:
                        wv, st, wall = solve(oc, w, max_iter)
                    rec = finish(oc, wv, st, wall, f"moment-step |lambda_open,end| <= {smax:g} N",
                                 {"lambda_end_max": smax})
                    if st["return_status"] not in ok_status:
                        break
                    w = wv
                wv, st, wall = solve(base, w, max_iter, warm=True)
                if st["return_status"] not in ok_status:
                    wv, st, wall = solve(base, w, max_iter)
                rec = finish(base, wv, st, wall, "force-free from the last continuation point")
                final = (base, wv, rec)
    elif start in ("two-phase", "cold", "cold-short"):
        if start == "two-phase":
            w0 = guess_two_phase(base, two)
        elif start == "cold":
            w0 = guess_cold(base)
        else:
            ocp2, w2 = two
            _, _, G2 = ocp2.unpack(w2)
            w0 = guess_cold(base, G2[cc.IL1], G2[cc.IL2], G2[cc.IT1], G2[cc.IT3])
        wv, st, wall = solve(base, w0, max_iter)
        rec = finish(base, wv, st, wall, "direct")
        final = (base, wv, rec)
    else:
        if start == "relax-td":
            path = [(t, 0.0) for t in TD_PATH]
        elif start == "relax-cyc":
            path = [(0.0, c) for c in CYC_PATH]
        elif start == "relax-both":
            path = BOTH_PATH
        else:
            raise SystemExit(f"unknown start {start}")
        w = guess_two_phase(base, two)
        final = None
        for k, (td, cy) in enumerate(path):
            ocp = FourPhaseOCP(N, Nd, lift, modes, td_tol=td, cyc_tol=cy)
            wv, st, wall = solve(ocp, w, max_iter, warm=k > 0)
            rec = finish(ocp, wv, st, wall, f"td_tol={td} cyc_tol={cy}",
                         {"touchdown_tol": td, "cycle_tol": cy})
            ok = st["return_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")
            if not ok and k > 0:
                # retry this stage cold (no warm-start multipliers)
                wv2, st2, wall2 = solve(ocp, w, max_iter, warm=False)
                rec2 = finish(ocp, wv2, st2, wall2, f"td_tol={td} cyc_tol={cy} (retry cold)",
                              {"touchdown_tol": td, "cycle_tol": cy})
                if st2["return_status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
                    wv, st, rec, ok = wv2, st2, rec2, True
            if not ok:
                break
            w = wv
            final = (ocp, wv, rec)
        if final is None:
            final = (ocp, wv, rec)
    ocp, wv, rec = final

    def save_solution(ocp, wv, rec, suffix):
        rec["post_checks"] = post_checks(ocp, wv)
        if not save:
            return
        path = os.path.join(res_dir, f"casadi_four_phase_solution_{tag}{suffix}.json")
        solution_json(ocp, wv, path, {"start": start, "lift": ocp.lift, "modes": rec["modes"], "N": ocp.N,
                                      "Nd": ocp.Nd, "status": rec["status"], "J": rec["J"],
                                      "max_violation": rec["max_violation"], "post_checks": rec["post_checks"]})
        rec["solution_file"] = os.path.relpath(path, os.path.dirname(res_dir))
        print("   wrote", path)

    exact = (rec.get("touchdown_tol", 0.0) == 0.0 and rec.get("cycle_tol", 0.0) == 0.0
             and "lambda_end_max" not in rec and not ocp.gap and ocp.lift == lift)
    if rec["status"] in ok_status and exact:
        save_solution(ocp, wv, rec, "")
        prev = (ocp, wv)
        for (Nr, Ndr) in refine:
            o = FourPhaseOCP(Nr, Ndr, lift, modes)
            w0 = reinterp(prev[0], prev[1], o)
            w, st, wall = solve(o, w0, max_iter, warm=True)
            if st["return_status"] not in ok_status:
                w, st, wall = solve(o, w0, max_iter)
            r = finish(o, w, st, wall, f"mesh refinement {Nr}/{Ndr}", {"refined_from": [prev[0].N, prev[0].Nd]})
            if st["return_status"] not in ok_status:
                break
            save_solution(o, w, r, f"_refined_N{Nr}x{Ndr}")
            prev = (o, w)
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[10], help="intervals per single support")
    ap.add_argument("--nd", type=int, default=5, help="intervals per double support")
    ap.add_argument("--lift", default="force-free,moment-step")
    ap.add_argument("--modes", default="ff,fe", help="assembly modes of (ph2, ph4): f = flexed (+1), e = extended (-1)")
    ap.add_argument("--start", default="two-phase,cold,cold-short,relax-td,relax-cyc,relax-both,"
                                       "gap-td-cold,gap-td-two-phase,from-moment-step")
    ap.add_argument("--max-iter", type=int, default=3000)
    ap.add_argument("--refine", default="20x5,40x10,80x20",
                    help="meshes (single x double intervals) to refine every exact success to, warm-started")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "results",
                                                  "casadi_four_phase.json"))
    ap.add_argument("--append", action="store_true", help="append to the existing output file")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    refine = [tuple(int(v) for v in m.split("x")) for m in a.refine.split(",") if m]
    res_dir = os.path.dirname(a.out)
    os.makedirs(res_dir, exist_ok=True)
    all_runs = []
    if a.append and os.path.exists(a.out):
        all_runs = json.load(open(a.out))["runs"]
    two_info = {}
    for N in a.n:
        ocp2, w2, st2, J2 = solve_two_phase(N)
        _, _, G2 = ocp2.unpack(w2)
        two_info[N] = {"status": st2, "J": J2, "L1": G2[cc.IL1], "L2": G2[cc.IL2], "T1": G2[cc.IT1],
                       "T3": G2[cc.IT3]}
        print(f"two-phase N={N}: {st2} J={J2:.3f} L1={G2[cc.IL1]:.4f} L2={G2[cc.IL2]:.4f} "
              f"T1={G2[cc.IT1]:.4f} T3={G2[cc.IT3]:.4f}")
        # assembly side at the two-phase strike poses
        Z1, Z3, _ = ocp2.unpack(w2)
        for nm, ph, Z in (("crutch strike", 1, Z1), ("foot strike", 3, Z3)):
            q, _ = cc.qv_num(ocp2.qv[ph], Z[:, -1], G2[cc.IL1])
            side = float(ca.evalf(assembly_side(ca.DM(q))))
            print(f"   {nm}: sigma-phi = {(q[2] - q[3]) / DEG:.2f} deg, assembly side h = {side:.4f} m")
            two_info[N][f"{nm} shoulder flexion deg"] = (q[2] - q[3]) / DEG
        for lift in a.lift.split(","):
            for ms in a.modes.split(","):
                modes = tuple(1.0 if c == "f" else -1.0 for c in ms)
                for start in a.start.split(","):
                    all_runs += run_start(start, N, a.nd, lift, modes, (ocp2, w2), a.max_iter, res_dir,
                                          not a.no_write, refine)
    if not a.no_write:
        with open(a.out, "w") as fh:
            json.dump({"description": "CasADi + IPOPT check of the four-phase swing-through gait "
                                      "(benches/casadi_four_phase.py docstring)",
                       "ipopt": bench_common.ipopt_version(), "casadi": ca.__version__,
                       "two_phase_reference": {str(k): v for k, v in two_info.items()},
                       "runs": all_runs}, fh, indent=1)
        print("wrote", a.out)
    print(f"\n{'start':12} {'stage':30} {'lift':11} {'md':2} {'N':>5} {'status':28} {'iter':>5} {'J':>11} "
          f"{'T1':>6} {'T2':>6} {'T3':>6} {'T4':>6} {'L1':>6} {'L2':>6} {'viol':>8} {'gap':>8}")
    for r in all_runs:
        print(f"{r['start']:12} {r['stage']:30} {r['lift']:11} {r['modes']:2} {r['N_single']:2d}/{r['N_double']:<2d} "
              f"{r['status']:28} {r['iterations']:5d} {r['J']:11.3f} "
              + " ".join(f"{t:6.3f}" for t in r["T"]) + f" {r['L1']:6.3f} {r['L2']:6.3f} {r['max_violation']:8.1e} "
              + (f"{r['gap_delta']:8.1e}" if r.get("gap_rows") else ""))


if __name__ == "__main__":
    main()
