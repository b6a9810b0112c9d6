"""Independent finite-element reference: a tread layer on an inextensible ring, on a flat road.

What it models (plane, static, linear, small displacements, SI units)
----------------------------------------------------------------------
* The belt: a thin inextensible ring of mid-surface radius R, thickness h, width b on radial
  (k_w) and tangential (k_v) foundation springs, with the inflation pretension, written in
  its Fourier modes v = sum a_n cos n phi + b_n sin n phi (b_0 absent), w = -v'. Its energy is
  diagonal, U = sum (pi R k_n / 2)(a_n^2 + b_n^2) + (2 pi R k_0 / 2) a_0^2 with
  k_n = (EI n^2/R^4 + sigma_A/R^2)(1 - n^2)^2 - (p0 b/R)(1 - n^2) + k_v + k_w n^2,
  sigma_A = p0 b R. Angle phi from the bottom; the undeformed point is r(-sin phi, -cos phi).
  The belt's outer face (r = R + h/2) moves by u_r = w, u_phi = v + (h/2) beta with
  beta = (v - w')/R.
* The tread: a plane-strain linear elastic annulus R + h/2 <= r <= R + h/2 + t_t all round
  (E_t = 4 MPa, nu_t = 0.45 or 0.3, t_t = 8 mm, width b: stiffness = b x plane-strain
  stiffness per unit width), discretised with isoparametric 9-node quadrilaterals (scikit-fem
  ElementQuad2 on a MeshQuad2 whose nodes all lie on their circles), on a structured polar
  mesh: uniform elements of h_patch (0.5 mm, at the outer face) over |phi| <= phi_patch,
  growing geometrically (x1.15) to h_max (4 mm) elsewhere, n_t elements through the thickness.
  Its inner-face nodes are tied to the modal coordinates (their displacement is the belt
  face displacement evaluated at the node's angle).
* The road: the rigid plane z = -R_o + delta (R_o = R + h/2 + t_t, delta = rim lowering),
  frictionless, unilateral, node-to-plane on the outer-face nodes (corner and mid-side) with
  |phi| <= phi_patch. Since the road is flat the penetration of a node is exactly
  p = delta - (z_node + R_o) - u_z (= delta - R_o(1 - cos phi) + u_r cos phi - u_phi sin phi).
  Load control: the road forces (upward, >= 0) sum to Fz; delta is the multiplier.
* Solution: the coupled tread + belt system is condensed exactly onto the vertical (and, for
  post-processing, horizontal) displacements of the candidate contact nodes:
  G = C K_RR^-1 C^T + X_C A^-1 X_C^T, where K_RR is the tread with its inner face clamped,
  X = K_RR^-1 K_RI T (T: inner-face DOFs <- modes) and A = K_belt + T^T (K_II - K_IR X) T is the
  belt stiffness plus the tread's Schur complement on the modes. The contact problem
  (lambda >= 0, p <= 0, lambda.p = 0, sum lambda = Fz) is solved exactly by a primal-dual
  active-set iteration on G (fallback: NNLS for given delta + root finding on delta).
* Post-processing: contact pressure at a node = nodal force / (b x the node's consistent
  tributary length on the outer face x cos phi) (i.e. per unit road-plane area); contact
  length = x(leading edge) - x(trailing edge) in deformed road-plane coordinates, each edge
  placed between the last contacting and the first free node by fitting gap ~ (x - a)^(3/2)
  through the first two free nodes' gaps (clipped to that interval); the node-to-node extent
  is also given. Curvature ratio at the centre = 1 - G(0)/R with G = w + w''.
* Winkler comparison: the layer replaced by independent radial springs of stiffness
  E_t b / t_t per unit outer-face arc length, at the same nodes as the FE outer face, whose tips
  move tangentially with the belt's normal (u_phi = v + (h/2 + t_t) beta) - same belt, same
  road, same contact solver.

Assumptions / simplifications: linear kinematics throughout (the road is flat, so the nodal
penetration is exact in the nodal displacements); no friction; contact only on the patch
region nodes (checked: the contact zone stays well inside it); the inextensible ring is the
only belt model (its modal stiffness is used as given); the tread is plane strain and
ungrooved.

How to run (2 cores shared: single-threaded BLAS recommended):

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python3 benchmarks/tread_fe.py
    python3 benchmarks/tread_fe.py --quick      # coarse mesh, no convergence/validation,
                                                # writes benchmarks/tread_fe_quick.json

Requires numpy, scipy, scikit-fem (tested with scikit-fem 12.0.2). The full run writes
benchmarks/tread_fe.json: {"meta", "cases" (18), "convergence", "validation"}.
"""

import argparse
import json
import math
import os
import re
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402
from scipy.optimize import brentq, nnls  # noqa: E402

import skfem  # noqa: E402
from skfem import (Basis, ElementQuad2, ElementVector, FacetBasis, LinearForm,  # noqa: E402
                   MeshQuad1, MeshQuad2, asm)
from skfem.models.elasticity import lame_parameters, linear_elasticity  # noqa: E402

PRESETS = {
    "table2": dict(b=0.14, h=0.01, EI=2.0, R=0.3, kw=6.3e5, kv=1.9e5, p0=1.2e5),
    "int1": dict(b=0.175, h=0.002, EI=0.03, R=0.23, kw=5e5, kv=1e5, p0=1.0e5),
    "int2": dict(b=0.16, h=0.001, EI=1.41, R=0.285, kw=4.88e5, kv=3.2e5, p0=2.6e5),
}
E_T = 4.0e6
T_T = 0.008
LOADS = [1000.0, 3000.0, 5000.0]
NUS = [0.45, 0.3]

FINE = dict(h_patch=0.5e-3, phi_patch=0.5, h_max=4e-3, n_t=6, growth=1.15)
COARSE = dict(h_patch=1.0e-3, phi_patch=0.5, h_max=6e-3, n_t=4, growth=1.15)
FINER = dict(h_patch=0.25e-3, phi_patch=0.5, h_max=3e-3, n_t=8, growth=1.15)

CHUNK = 128


def default_modes(P):
    return max(120, int(math.ceil(8.0 * math.sqrt(P["p0"] * P["b"] * P["R"] ** 3 / P["EI"]))))


# ----------------------------------------------------------------------------------------
# Belt (modal ring)
# ----------------------------------------------------------------------------------------
class Belt:
    """q = [a_0, a_1..a_M, b_1..b_M]."""

    def __init__(self, P, M):
        self.R, self.h, self.b = P["R"], P["h"], P["b"]
        self.EI, self.kw, self.kv, self.p0 = P["EI"], P["kw"], P["kv"], P["p0"]
        self.M = M
        n = np.arange(M + 1, dtype=float)
        R, b = self.R, self.b
        sigA = self.p0 * b * R
        self.kn = ((self.EI * n ** 2 / R ** 4 + sigA / R ** 2) * (1 - n ** 2) ** 2
                   - (self.p0 * b / R) * (1 - n ** 2) + self.kv + self.kw * n ** 2)
        self.Kdiag = np.concatenate([[2 * np.pi * R * self.kn[0]],
                                     np.pi * R * self.kn[1:], np.pi * R * self.kn[1:]])
        self.nq = 2 * M + 1

    def fields(self, phi):
        """Rows (len(phi) x nq) giving v, w, w', w'' and beta from q."""
        phi = np.atleast_1d(np.asarray(phi, float))
        n = np.arange(1, self.M + 1, dtype=float)
        C = np.cos(np.outer(phi, n))
        S = np.sin(np.outer(phi, n))
        one = np.ones((len(phi), 1))
        zero = np.zeros((len(phi), 1))
        v = np.hstack([one, C, S])
        w = np.hstack([zero, n * S, -n * C])
        w1 = np.hstack([zero, n ** 2 * C, n ** 2 * S])
        w2 = np.hstack([zero, -n ** 3 * S, n ** 3 * C])
        beta = (v - w1) / self.R
        return dict(v=v, w=w, w1=w1, w2=w2, beta=beta)

    def point_rows(self, phi, offset):
        """Cartesian displacement rows of a point on the normal at distance `offset` outside
        the mid-surface (u_r = w, u_phi = v + offset*beta)."""
        f = self.fields(phi)
        ur = f["w"]
        uphi = f["v"] + offset * f["beta"]
        s, c = np.sin(phi)[:, None], np.cos(phi)[:, None]
        ux = -s * ur - c * uphi
        uz = -c * ur + s * uphi
        return ux, uz

    def curvature_ratio_centre(self, q):
        f = self.fields(np.array([0.0]))
        G0 = float(((f["w"] + f["w2"]) @ q)[0])
        return 1.0 - G0 / self.R


# ----------------------------------------------------------------------------------------
# Structured quadratic meshes
# ----------------------------------------------------------------------------------------
def graded_half(h0, x_fine, x_end, h_max, growth):
    """Stations 0..x_end: uniform h0 up to x_fine, then geometric growth to h_max."""
    n_f = max(1, int(math.ceil(x_fine / h0 - 1e-9)))
    fine = np.linspace(0.0, x_fine, n_f + 1)
    if x_end <= x_fine * (1 + 1e-12):
        return fine
    d = x_fine / n_f
    incs = []
    tot = 0.0
    while tot < x_end - x_fine - 1e-12:
        d = min(d * growth, h_max)
        incs.append(d)
        tot += d
    incs = np.array(incs)
    if len(incs) > 1 and tot - (x_end - x_fine) > 0.5 * incs[-1]:
        incs = incs[:-1]
    incs *= (x_end - x_fine) / incs.sum()
    return np.concatenate([fine, x_fine + np.cumsum(incs)])


def structured_q2(P1, ns, nt_nodes, periodic):
    """MeshQuad2 on a structured ns x nt_nodes grid of vertices P1 (2, ns*nt_nodes), index
    i*nt_nodes + j. Returns mesh."""
    nseg = ns if periodic else ns - 1
    ii, jj = np.meshgrid(np.arange(nseg), np.arange(nt_nodes - 1), indexing="ij")
    ii, jj = ii.ravel(), jj.ravel()

    def idx(i, j):
        return (i % ns) * nt_nodes + j

    t = np.array([idx(ii, jj), idx(ii + 1, jj), idx(ii + 1, jj + 1), idx(ii, jj + 1)])
    x, y = P1[0][t], P1[1][t]
    area = 0.5 * ((x[0] - x[2]) * (y[1] - y[3]) - (x[1] - x[3]) * (y[0] - y[2]))
    if np.all(area < 0):
        t = t[[0, 3, 2, 1]]
    elif not np.all(area > 0):
        raise RuntimeError("mixed element orientation")
    m1 = MeshQuad1(P1, t)
    return MeshQuad2.from_mesh(m1)


class Tread:
    """Polar plane-strain annulus, inner face at Ri, thickness tt, width b."""

    def __init__(self, Ri, tt, b, E, nu, h_patch, phi_patch, h_max, n_t, growth):
        self.Ri, self.tt, self.Ro, self.b = Ri, tt, Ri + tt, b
        self.E, self.nu = E, nu
        self.desc = dict(h_patch_m=h_patch, phi_patch_rad=phi_patch, h_max_m=h_max,
                         n_thickness=n_t, growth=growth, element="Q2 (9-node, isoparametric)")
        Ro = self.Ro
        half = graded_half(h_patch / Ro, phi_patch, np.pi, h_max / Ro, growth)
        phis = np.concatenate([-half[::-1][:-1], half[:-1]])  # -pi (=pi) ... pi - d
        self.phis = phis
        ns = len(phis)
        radii = Ri + tt * np.linspace(0.0, 1.0, n_t + 1)
        P1 = np.zeros((2, ns * (n_t + 1)))
        P1[0] = (-radii[None, :] * np.sin(phis[:, None])).ravel()
        P1[1] = (-radii[None, :] * np.cos(phis[:, None])).ravel()
        m2 = structured_q2(P1, ns, n_t + 1, periodic=True)
        # put every higher-order node on its circle (angle of the chord midpoint is exact)
        levels = np.sort(np.concatenate([radii, 0.5 * (radii[1:] + radii[:-1])]))
        dl = m2.doflocs
        r = np.hypot(dl[0], dl[1])
        ph = np.arctan2(-dl[0], -dl[1])
        rs = levels[np.argmin(np.abs(r[:, None] - levels[None, :]), axis=1)]
        assert np.max(np.abs(rs - r)) < 0.25 * tt / n_t
        m2 = MeshQuad2(doflocs=np.array([-rs * np.sin(ph), -rs * np.cos(ph)]), t=m2.t)
        self.mesh = m2
        self.elem = ElementVector(ElementQuad2())
        self.basis = Basis(m2, self.elem, intorder=5)
        area = float(self.basis.dx.sum())
        exact = np.pi * (Ro ** 2 - Ri ** 2)
        assert abs(area / exact - 1) < 1e-6, (area, exact)
        lam, mu = lame_parameters(E, nu)
        self.K = (b * asm(linear_elasticity(lam, mu), self.basis)).tocsr()
        self.N = self.K.shape[0]
        ix, iz = self.basis.split_indices()
        dl = self.basis.doflocs
        assert np.allclose(dl[:, ix], dl[:, iz])
        self.node_x, self.node_z = ix, iz
        self.node_xy = dl[:, ix]
        self.node_r = np.hypot(self.node_xy[0], self.node_xy[1])
        self.node_phi = np.arctan2(-self.node_xy[0], -self.node_xy[1])
        tol = 1e-9
        self.inner_nodes = np.where(np.abs(self.node_r - Ri) < tol)[0]
        self.outer_nodes = np.where(np.abs(self.node_r - Ro) < tol)[0]
        self.desc.update(n_stations=int(ns), n_elements=int(m2.t.shape[1]), n_dofs=int(self.N),
                         n_inner_nodes=int(len(self.inner_nodes)),
                         n_outer_nodes=int(len(self.outer_nodes)))
        # consistent tributary lengths of the outer-face nodes (int N_i ds)
        fac = m2.facets_satisfying(lambda x: np.hypot(x[0], x[1]) > Ro - 0.25 * tt / n_t,
                                   boundaries_only=True)
        self.fb_outer = FacetBasis(m2, self.elem, facets=fac, intorder=6)
        wz = asm(LinearForm(lambda v, w: v.value[1]), self.fb_outer)
        self.trib = wz[iz]  # per node (zero off the outer face)
        assert abs(self.trib[self.outer_nodes].sum() / (2 * np.pi * Ro) - 1) < 1e-8


# ----------------------------------------------------------------------------------------
# Coupled tread + belt condensation
# ----------------------------------------------------------------------------------------
class Coupled:
    def __init__(self, tread, belt, cand_nodes):
        """cand_nodes: tread node indices (outer face) that may touch the road."""
        self.tread, self.belt = tread, belt
        t0 = time.time()
        N = tread.N
        inner_dofs = np.concatenate([tread.node_x[tread.inner_nodes],
                                     tread.node_z[tread.inner_nodes]])
        is_inner = np.zeros(N, bool)
        is_inner[inner_dofs] = True
        self.I = inner_dofs
        self.Rd = np.where(~is_inner)[0]
        pos_in_R = -np.ones(N, int)
        pos_in_R[self.Rd] = np.arange(len(self.Rd))
        self.pos_in_R = pos_in_R
        # T: inner dofs <- modes (belt outer face, offset h/2)
        phi_in = tread.node_phi[tread.inner_nodes]
        ux, uz = belt.point_rows(phi_in, belt.h / 2)
        self.T = np.vstack([ux, uz])
        K = tread.K
        KRR = K[self.Rd][:, self.Rd].tocsc()
        self.KRI = K[self.Rd][:, self.I].tocsr()
        self.KIR = self.KRI.T.tocsr()
        self.KII = K[self.I][:, self.I].tocsr()
        self.lu = spla.splu(KRR, permc_spec="MMD_AT_PLUS_A")
        self.cand = np.asarray(cand_nodes)
        self.cz = pos_in_R[tread.node_z[self.cand]]
        self.cx = pos_in_R[tread.node_x[self.cand]]
        assert np.all(self.cz >= 0) and np.all(self.cx >= 0)
        nq, nc = belt.nq, len(self.cand)
        A = np.diag(belt.Kdiag).astype(float)
        KIIT = self.KII @ self.T
        A += self.T.T @ KIIT
        Xz = np.zeros((nc, nq))
        Xx = np.zeros((nc, nq))
        for c0 in range(0, nq, CHUNK):
            c1 = min(nq, c0 + CHUNK)
            Bc = self.KRI @ self.T[:, c0:c1]
            Xc = self.lu.solve(Bc)
            A[:, c0:c1] -= self.T.T @ (self.KIR @ Xc)
            Xz[:, c0:c1] = Xc[self.cz]
            Xx[:, c0:c1] = Xc[self.cx]
        A = 0.5 * (A + A.T)
        self.A_asym = None
        d = 1.0 / np.sqrt(np.diag(A))
        self.Ad = d
        self.Achol = sla.cho_factor(d[:, None] * A * d[None, :], lower=False)
        # rigid-base compliance of the candidates
        G0z = np.zeros((nc, nc))
        G0x = np.zeros((nc, nc))
        nR = len(self.Rd)
        for c0 in range(0, nc, CHUNK):
            c1 = min(nc, c0 + CHUNK)
            E = np.zeros((nR, c1 - c0))
            E[self.cz[c0:c1], np.arange(c1 - c0)] = 1.0
            Y = self.lu.solve(E)
            G0z[:, c0:c1] = Y[self.cz]
            G0x[:, c0:c1] = Y[self.cx]
        self.H = self.Ainv(Xz.T)  # q = -H lambda
        Gz = G0z + Xz @ self.H
        self.G_asym = float(np.max(np.abs(Gz - Gz.T)) / np.max(np.abs(Gz)))
        self.Gz = 0.5 * (Gz + Gz.T)
        self.Gx = G0x + Xx @ self.H
        xy = tread.node_xy[:, self.cand]
        self.phi = tread.node_phi[self.cand]
        self.x0 = xy[0]
        self.g0 = xy[1] + tread.Ro  # initial gap to the undeformed road z = -Ro
        self.trib_road = tread.trib[self.cand] * np.cos(self.phi)
        self.build_time = time.time() - t0

    def Ainv(self, B):
        d = self.Ad if np.ndim(B) == 2 else self.Ad.ravel()
        dd = d[:, None] if np.ndim(B) == 2 else d
        return dd * sla.cho_solve(self.Achol, dd * B)

    def solve_load(self, fR):
        """General load on the non-inner tread DOFs -> (u_R, q, u_full)."""
        y = self.lu.solve(fR)
        q = -self.Ainv(self.T.T @ (self.KIR @ y))
        uR = y - self.lu.solve(self.KRI @ (self.T @ q))
        u = np.zeros(self.tread.N)
        u[self.Rd] = uR
        u[self.I] = self.T @ q
        return uR, q, u

    def residual(self, lam, q_expected=None):
        """Rebuild the full solution for contact forces lam and check all equations."""
        fR = np.zeros(len(self.Rd))
        fR[self.cz] = lam
        uR, q, u = self.solve_load(fR)
        Ku = self.tread.K @ u
        rR = Ku[self.Rd] - fR
        rq = self.belt.Kdiag * q + self.T.T @ Ku[self.I]
        scale = np.max(np.abs(fR))
        TKu = self.T.T @ Ku[self.I]
        out = dict(tread_residual_rel_to_max_contact_force=float(np.max(np.abs(rR)) / scale),
                   belt_residual_rel_to_max_modal_force=float(np.max(np.abs(rq))
                                                              / np.max(np.abs(TKu))),
                   uz_condensed_vs_full_rel=float(np.max(np.abs(uR[self.cz] - self.Gz @ lam))
                                                  / np.max(np.abs(uR[self.cz]))))
        if q_expected is not None:
            out["q_condensed_vs_full_rel"] = float(np.max(np.abs(q - q_expected))
                                                   / np.max(np.abs(q)))
        return out


# ----------------------------------------------------------------------------------------
# Contact solver (load control)
# ----------------------------------------------------------------------------------------
def kkt_solve(G, g0, Fz, act):
    idx = np.where(act)[0]
    m = len(idx)
    Kk = np.zeros((m + 1, m + 1))
    Kk[:m, :m] = G[np.ix_(idx, idx)]
    Kk[:m, m] = -1.0
    Kk[m, :m] = 1.0
    rhs = np.concatenate([-g0[idx], [Fz]])
    sol = np.linalg.solve(Kk, rhs)
    lam = np.zeros(len(g0))
    lam[idx] = sol[:m]
    return lam, sol[m]


def solve_contact(G, g0, Fz, act0=None, maxit=200):
    n = len(g0)
    c = 1.0 / np.mean(np.diag(G))
    if act0 is None:
        act = np.zeros(n, bool)
        act[np.argsort(g0)[:3]] = True
    else:
        act = act0.copy()
    method = "pdas"
    for it in range(1, maxit + 1):
        lam, delta = kkt_solve(G, g0, Fz, act)
        p = delta - g0 - G @ lam
        new = lam + c * p > 0
        if np.array_equal(new, act):
            break
        act = new
    else:
        method = "nnls+brent"
        L = np.linalg.cholesky(G)

        def lam_of(d):
            rhs = sla.solve_triangular(L, d - g0, lower=True)
            return nnls(L.T, rhs, maxiter=50 * n)[0]

        dlo, dhi = 0.0, 1e-3
        while lam_of(dhi).sum() < Fz:
            dhi *= 2
        d = brentq(lambda d: lam_of(d).sum() - Fz, dlo, dhi, xtol=1e-15, rtol=1e-14)
        act = lam_of(d) > 0
        lam, delta = kkt_solve(G, g0, Fz, act)
        p = delta - g0 - G @ lam
        it = -1
    scale_p = np.max(np.abs(g0[act])) + abs(delta)
    info = dict(method=method, iterations=it, n_active=int(act.sum()),
                min_lambda_active_rel=float(lam[act].min() / lam.max()),
                max_penetration_inactive_m=float(max(0.0, p[~act].max()) if (~act).any() else 0),
                max_abs_gap_active_rel=float(np.max(np.abs(p[act])) / scale_p),
                force_balance_rel=float(abs(lam.sum() - Fz) / Fz))
    ok = (lam[act].min() >= 0 and info["max_penetration_inactive_m"] < 1e-12)
    info["kkt_ok"] = bool(ok)
    return lam, delta, act, p, info


def edge_position(s, gap, k_edge, k_free1, k_free2):
    """Edge between contact node k_edge and free node k_free1, from gap ~ (s - a)^1.5 through
    the first two free nodes, clipped to [s_edge, s_free1]."""
    g1, g2 = gap[k_free1], gap[k_free2]
    s_e, s1, s2 = s[k_edge], s[k_free1], s[k_free2]
    if g1 > 0 and g2 > g1:
        rho = (g1 / g2) ** (2.0 / 3.0)
        a = (s1 - rho * s2) / (1 - rho)
    else:
        a = 0.5 * (s_e + s1)
    lo, hi = min(s_e, s1), max(s_e, s1)
    return float(min(max(a, lo), hi))


def postprocess(lam, delta, act, p, x_def, phi, trib_road, b, Fz):
    order = np.argsort(phi)
    assert np.all(np.diff(phi[order]) > 0)
    a_sorted = act[order]
    ks = np.where(a_sorted)[0]
    contiguous = bool(np.all(np.diff(ks) == 1))
    lo, hi = ks[0], ks[-1]
    assert lo >= 2 and hi <= len(phi) - 3, "contact reaches the end of the candidate zone"
    s = x_def[order]
    gap = -p[order]
    lead = edge_position(s, gap, lo, lo - 1, lo - 2)   # smallest phi = largest x
    trail = edge_position(s, gap, hi, hi + 1, hi + 2)
    length = lead - trail
    length_nodes = s[lo] - s[hi]
    length_outer = s[lo - 1] - s[hi + 1]
    pres = lam / (b * trib_road)
    idx = order[ks]
    return dict(
        rim_lowering_m=float(delta),
        contact_length_m=float(length),
        contact_length_node_extent_m=float(length_nodes),
        contact_length_first_free_nodes_m=float(length_outer),
        contact_edges_x_m=[float(lead), float(trail)],
        contact_angles_rad=[float(phi[order][lo]), float(phi[order][hi])],
        contact_contiguous=contiguous,
        pressure_peak_pa=float(pres[idx].max()),
        pressure_mean_pa=float(Fz / (b * length)),
        n_contact_nodes=int(len(ks)),
        pressure_profile=dict(phi_rad=phi[idx].tolist(), x_deformed_m=x_def[idx].tolist(),
                              pressure_pa=pres[idx].tolist()),
    )


def belt_profile(belt, q, n=200, span=0.6):
    ph = np.linspace(-span, span, n)
    f = belt.fields(ph)
    return dict(phi_rad=ph.tolist(), w_m=(f["w"] @ q).tolist(), v_m=(f["v"] @ q).tolist())


# ----------------------------------------------------------------------------------------
# Cases
# ----------------------------------------------------------------------------------------
def candidates(tread, phi_c):
    on = tread.outer_nodes
    sel = on[np.abs(tread.node_phi[on]) <= phi_c + 1e-12]
    return sel[np.argsort(tread.node_phi[sel])]


def build_fe(preset, nu, mesh, M):
    P = PRESETS[preset]
    belt = Belt(P, M)
    tread = Tread(P["R"] + P["h"] / 2, T_T, P["b"], E_T, nu, **mesh)
    cp = Coupled(tread, belt, candidates(tread, mesh["phi_patch"]))
    return belt, tread, cp


def run_fe_case(belt, tread, cp, Fz, act0=None):
    t0 = time.time()
    lam, delta, act, p, info = solve_contact(cp.Gz, cp.g0, Fz, act0)
    q = -cp.H @ lam
    ux = cp.Gx @ lam
    res = postprocess(lam, delta, act, p, cp.x0 + ux, cp.phi, cp.trib_road, belt.b, Fz)
    res["curvature_ratio_centre"] = belt.curvature_ratio_centre(q)
    res["solver"] = info
    b1 = q[belt.M + 1]
    res["rim_reaction_from_belt_n"] = float(belt.Kdiag[belt.M + 1] * b1)
    res["rim_reaction_rel_err"] = float(abs(belt.Kdiag[belt.M + 1] * b1 - Fz) / Fz)
    res["horizontal_translation_a1_m"] = float(q[1])
    res["solve_time_s"] = time.time() - t0
    return res, lam, q, act


def summary(r):
    keys = ["rim_lowering_m", "contact_length_m", "pressure_peak_pa", "pressure_mean_pa",
            "curvature_ratio_centre"]
    return {k: r[k] for k in keys}


def winkler(preset, Fz, tread_ref, M):
    """Independent radial springs E_t b / t_t per unit outer arc length, at the FE outer-face
    node angles of the reference mesh over the patch."""
    P = PRESETS[preset]
    belt = Belt(P, M)
    Ro = P["R"] + P["h"] / 2 + T_T
    phi_all = np.sort(tread_ref.node_phi[tread_ref.outer_nodes])
    phip = tread_ref.desc["phi_patch_rad"]
    k = np.abs(phi_all) <= phip + 1e-12
    idx = np.where(k)[0]
    phi = phi_all[idx]
    dphi = 0.5 * (phi_all[idx + 1] - phi_all[idx - 1])
    Ks = E_T * P["b"] / T_T * Ro * dphi
    ux, uz = belt.point_rows(phi, P["h"] / 2 + T_T)
    Gz = (uz / belt.Kdiag) @ uz.T + np.diag(np.cos(phi) ** 2 / Ks)
    # tip moves radially inward by lambda cos(phi)/K: ux += -sin(phi)*(-lambda cos/K)
    Gx = (ux / belt.Kdiag) @ uz.T + np.diag(np.sin(phi) * np.cos(phi) / Ks)
    g0 = Ro * (1 - np.cos(phi))
    x0 = -Ro * np.sin(phi)
    lam, delta, act, p, info = solve_contact(Gz, g0, Fz)
    q = (uz.T @ lam) / belt.Kdiag
    trib_road = Ro * dphi * np.cos(phi)
    res = postprocess(lam, delta, act, p, x0 + Gx @ lam, phi, trib_road, P["b"], Fz)
    res["curvature_ratio_centre"] = belt.curvature_ratio_centre(q)
    out = summary(res)
    out["spring_stiffness_n_per_m2"] = E_T * P["b"] / T_T
    out["kkt_ok"] = info["kkt_ok"]
    return out


def fmt_row(r):
    return (f"{r['preset']:7s} {r['fz_n']:6.0f} {r['nu_t']:5.2f} {r['rim_lowering_m']*1e3:9.4f} "
            f"{r['contact_length_m']*1e3:9.3f} {r['pressure_peak_pa']/1e3:9.2f} "
            f"{r['pressure_mean_pa']/1e3:9.2f} {r['curvature_ratio_centre']:9.4f}")


HEADER = (f"{'preset':7s} {'Fz[N]':>6s} {'nu':>5s} {'delta[mm]':>9s} {'L[mm]':>9s} "
          f"{'pmax[kPa]':>9s} {'pmean':>9s} {'curv':>9s}")


# ----------------------------------------------------------------------------------------
# Validation
# ----------------------------------------------------------------------------------------
def validate_belt_alone():
    P = PRESETS["table2"]
    belt = Belt(P, default_modes(P))
    F, phi0 = 1000.0, 0.3
    f = belt.fields(np.array([phi0]))
    gen = F * f["w"][0]
    q = gen / belt.Kdiag
    n = np.arange(1, belt.M + 1)
    Q = F / P["R"]
    a = n * Q * np.sin(n * phi0) / (np.pi * belt.kn[1:])
    bb = -n * Q * np.cos(n * phi0) / (np.pi * belt.kn[1:])
    err = max(np.max(np.abs(q[1:belt.M + 1] - a)), np.max(np.abs(q[belt.M + 1:] - bb)))
    return dict(description="belt alone, radial point load 1000 N at phi0 = 0.3 (table2): "
                "generalised-force solve vs a_n = n Q sin(n phi0)/(pi k_n), "
                "b_n = -n Q cos(n phi0)/(pi k_n)",
                max_abs_diff_m=float(err), w_at_load_m=float(f["w"][0] @ q))


def validate_point_load(meshes):
    """Tread present, no road: 1000 N radial (upward) force at the bottom outer node, and the
    same force as a uniform pressure on |x| < 10 mm; mesh refinement series (table2, 0.45)."""
    P = PRESETS["table2"]
    M = default_modes(P)
    out = []
    for mesh in meshes:
        belt = Belt(P, M)
        tread = Tread(P["R"] + P["h"] / 2, T_T, P["b"], E_T, 0.45, **mesh)
        bottom = tread.outer_nodes[np.argmin(np.abs(tread.node_phi[tread.outer_nodes]))]
        cp = Coupled(tread, belt, np.array([bottom]))
        F = 1000.0
        fR = np.zeros(len(cp.Rd))
        fR[cp.cz[0]] = F
        uR, q, u = cp.solve_load(fR)
        fw = belt.fields(np.array([0.0]))
        row = dict(mesh=tread.desc, point_uz_outer_under_load_m=float(uR[cp.cz[0]]),
                   point_belt_w0_m=float(fw["w"][0] @ q),
                   point_curvature_ratio_centre=belt.curvature_ratio_centre(q),
                   point_b1_m=float(q[M + 1]))
        # strip: pressure p on the outer face over |x| < 10 mm, vertical (upward) traction
        a = 0.010
        pr = F / (P["b"] * 2 * a)

        def strip(v, w):
            x = w.x
            ind = (np.abs(x[0]) < a) & (x[1] < 0)
            # traction (0, +pr) per unit road length -> per unit arc: times |n_z|
            return P["b"] * pr * ind * np.abs(w.n[1]) * v.value[1]

        fs = asm(LinearForm(strip), tread.fb_outer)
        raw_total = float(fs[tread.node_z].sum())
        fs *= F / raw_total  # the strip edges cut elements: rescale to exactly F
        uR2, q2, u2 = cp.solve_load(fs[cp.Rd])
        row.update(strip_unscaled_total_force_n=raw_total,
                   strip_uz_outer_centre_m=float(u2[tread.node_z[bottom]]),
                   strip_belt_w0_m=float(fw["w"][0] @ q2),
                   strip_curvature_ratio_centre=belt.curvature_ratio_centre(q2))
        out.append(row)
    return dict(description="table2, nu 0.45, no road: 1000 N upward force at the bottom "
                "outer node (point; the 2-D point-load displacement under the load diverges "
                "logarithmically with refinement, as it must) and the same 1000 N as a uniform "
                "pressure on |x| < 10 mm (strip; converges)", series=out)


def validate_confined_ring(mesh):
    """Tread on a rigid base (inner face clamped), uniform external pressure: exact Lame."""
    P = PRESETS["table2"]
    out = []
    for nu in NUS:
        tread = Tread(P["R"] + P["h"] / 2, T_T, P["b"], E_T, nu, **mesh)
        pr = 1.0e5
        f = asm(LinearForm(lambda v, w: -pr * P["b"] * (w.n[0] * v.value[0]
                                                         + w.n[1] * v.value[1])),
                tread.fb_outer)
        inner = np.concatenate([tread.node_x[tread.inner_nodes], tread.node_z[tread.inner_nodes]])
        free = np.setdiff1d(np.arange(tread.N), inner)
        u = np.zeros(tread.N)
        u[free] = spla.spsolve(tread.K[free][:, free].tocsc(), f[free])
        on = tread.outer_nodes
        ur = (u[tread.node_x[on]] * tread.node_xy[0, on] + u[tread.node_z[on]]
              * tread.node_xy[1, on]) / tread.Ro
        lam, mu = lame_parameters(E_T, nu)
        a, b_ = tread.Ri, tread.Ro
        A = -pr / (2 * (lam + mu) + 2 * mu * a ** 2 / b_ ** 2)
        exact = A * (b_ - a ** 2 / b_)
        flat = -pr * T_T * (1 + nu) * (1 - 2 * nu) / ((1 - nu) * E_T)
        out.append(dict(nu_t=nu, ur_outer_fe_mean_m=float(ur.mean()),
                        ur_outer_fe_spread_m=float(ur.max() - ur.min()),
                        ur_outer_lame_exact_m=float(exact),
                        rel_err=float(ur.mean() / exact - 1),
                        flat_confined_compression_m=float(flat)))
    return dict(description="tread mesh (fine) on a rigid base, 100 kPa uniform external "
                "pressure: outer radial displacement vs the exact plane-strain Lame solution "
                "(and the flat confined compression t(1+nu)(1-2nu)/((1-nu)E) for reference)",
                results=out)


def validate_half_space(h_surf=0.5e-3):
    """Thick block (the same Q2 element), pressure strip |x|<a on the surface: relative
    surface settlement vs the plane-strain half-space solution."""
    a = 0.008
    L = 0.8
    D = 0.8
    pr = 1.0e5
    out = []
    xs_half = graded_half(h_surf, 4 * a, L, 0.05, 1.15)
    xs = np.concatenate([-xs_half[::-1][:-1], xs_half])
    zs = -graded_half(h_surf, 2 * a, D, 0.05, 1.15)[::-1]
    ns, nz = len(xs), len(zs)
    P1 = np.zeros((2, ns * nz))
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    P1[0], P1[1] = X.ravel(), Z.ravel()
    m2 = structured_q2(P1, ns, nz, periodic=False)
    e = ElementVector(ElementQuad2())
    basis = Basis(m2, e, intorder=4)
    ix, iz = basis.split_indices()
    dl = basis.doflocs
    top = m2.facets_satisfying(lambda x: x[1] > -1e-9, boundaries_only=True)
    fb = FacetBasis(m2, e, facets=top, intorder=6)
    f = asm(LinearForm(lambda v, w: -pr * (np.abs(w.x[0]) < a) * v.value[1]), fb)
    fixed = np.concatenate([ix[dl[1, ix] < -D + 1e-9], iz[dl[1, iz] < -D + 1e-9],
                            ix[np.abs(np.abs(dl[0, ix]) - L) < 1e-9]])
    free = np.setdiff1d(np.arange(basis.N), fixed)
    for nu in NUS:
        lam, mu = lame_parameters(E_T, nu)
        K = asm(linear_elasticity(lam, mu), basis).tocsr()
        u = np.zeros(basis.N)
        u[free] = spla.spsolve(K[free][:, free].tocsc(), f[free])
        sel = iz[(np.abs(dl[1, iz]) < 1e-12) & (dl[0, iz] >= -1e-12) & (dl[0, iz] <= 5 * a)]
        x = dl[0, sel]
        o = np.argsort(x)
        x, uz = x[o], u[sel][o]
        fe = uz - uz[0]   # settlement of x relative to the centre (positive: less settlement)
        c = 2 * (1 - nu ** 2) * pr / (np.pi * E_T)

        def F(xx):
            xp, xm = xx + a, xx - a
            with np.errstate(divide="ignore", invalid="ignore"):
                t1 = np.where(np.abs(xp) > 0, xp * np.log(np.abs(xp)), 0.0)
                t2 = np.where(np.abs(xm) > 0, xm * np.log(np.abs(xm)), 0.0)
            return t1 - t2

        ex = c * (F(x) - F(0 * x))
        err = np.max(np.abs(fe - ex)) / np.max(np.abs(ex))
        out.append(dict(nu_t=nu, max_err_rel_to_settlement_at_5a=float(err),
                        settlement_0_minus_5a_fe_m=float(fe[-1]),
                        settlement_0_minus_5a_exact_m=float(ex[-1]),
                        at_x_over_a=[0.5, 1.0, 2.0, 5.0],
                        fe_m=[float(np.interp(k * a, x, fe)) for k in (0.5, 1, 2, 5)],
                        exact_m=[float(np.interp(k * a, x, ex)) for k in (0.5, 1, 2, 5)]))
    return dict(description=f"0.8 m x 0.8 m block (bottom clamped, sides on rollers), Q2, "
                f"surface element {h_surf*1e3} mm, uniform pressure 100 kPa on |x| < 8 mm: "
                "u_z(x) - u_z(0) for 0 <= x <= 5a vs the half-space "
                "2(1-nu^2)p/(pi E)[(x+a)ln|x+a| - (x-a)ln|x-a| - 2a ln a]",
                n_dofs=int(basis.N), results=out)


# ----------------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="coarse mesh, no convergence study or validation")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    out_path = args.out or os.path.join(here, "tread_fe_quick.json" if args.quick
                                        else "tread_fe.json")
    T0 = time.time()
    main_mesh = COARSE if args.quick else FINE
    cases = []
    convergence = []
    checks = []
    print(HEADER, flush=True)
    for preset in PRESETS:
        P = PRESETS[preset]
        M = default_modes(P)
        for nu in NUS:
            belt, tread, cp = build_fe(preset, nu, main_mesh, M)
            act = None
            for k, Fz in enumerate(LOADS):
                r, lam, q, act = run_fe_case(belt, tread, cp, Fz, act)
                case = dict(preset=preset, fz_n=Fz, nu_t=nu, modes=M, mesh=tread.desc,
                            build_time_s=cp.build_time, G_asymmetry_rel=cp.G_asym)
                case.update(r)
                case["belt"] = belt_profile(belt, q)
                case["winkler"] = winkler(preset, Fz, tread, M)
                if not args.quick and nu == NUS[0] and k == len(LOADS) - 1:
                    case["full_residual_check"] = cp.residual(lam, q)
                cases.append(case)
                print(fmt_row(case), f"  [{cp.build_time:.1f}s build, "
                      f"{r['solver']['iterations']} it]", flush=True)
            del cp
        if args.quick:
            continue
        # convergence: coarse mesh, half modes, double modes (nu = 0.45, all loads)
        variants = [("coarse_mesh", COARSE, M), ("half_modes", FINE, (M + 1) // 2),
                    ("double_modes", FINE, 2 * M)]
        if preset == "int1":
            variants.append(("finer_mesh", FINER, M))
        for name, mesh, Mv in variants:
            belt, tread, cp = build_fe(preset, NUS[0], mesh, Mv)
            act = None
            for Fz in LOADS:
                r, lam, q, act = run_fe_case(belt, tread, cp, Fz, act)
                ref = next(c for c in cases if c["preset"] == preset and c["fz_n"] == Fz
                           and c["nu_t"] == NUS[0])
                row = dict(preset=preset, fz_n=Fz, nu_t=NUS[0], variant=name, modes=Mv,
                           mesh=tread.desc, build_time_s=cp.build_time)
                row.update(summary(r))
                row["rel_diff_vs_main"] = {k: (r[k] - ref[k]) / abs(ref[k])
                                           for k in summary(r) if k != "curvature_ratio_centre"}
                row["abs_diff_vs_main"] = {"curvature_ratio_centre": r["curvature_ratio_centre"]
                                           - ref["curvature_ratio_centre"],
                                           "contact_length_m": r["contact_length_m"]
                                           - ref["contact_length_m"]}
                convergence.append(row)
                d = row["rel_diff_vs_main"]
                print(f"   conv {name:12s} M={Mv:5d} Fz={Fz:5.0f}: d(delta) {d['rim_lowering_m']:+.2e}"
                      f"  d(L) {d['contact_length_m']:+.2e}  d(pmax) {d['pressure_peak_pa']:+.2e}"
                      f"  d(curv) {row['abs_diff_vs_main']['curvature_ratio_centre']:+.2e} (abs)"
                      f"  [{cp.build_time:.1f}s]", flush=True)
            del cp
    validation = {}
    if not args.quick:
        t1 = time.time()
        validation["belt_alone"] = validate_belt_alone()
        validation["point_load_no_road"] = validate_point_load(
            [dict(h_patch=2e-3, phi_patch=0.5, h_max=8e-3, n_t=3, growth=1.15), COARSE, FINE,
             FINER])
        validation["confined_ring"] = validate_confined_ring(FINE)
        validation["half_space"] = validate_half_space()
        validation["equilibrium"] = dict(
            max_sum_contact_minus_fz_rel=max(c["solver"]["force_balance_rel"] for c in cases),
            max_rim_reaction_minus_fz_rel=max(c["rim_reaction_rel_err"] for c in cases),
            all_kkt_ok=all(c["solver"]["kkt_ok"] for c in cases),
            full_residual_checks={c["preset"]: c["full_residual_check"] for c in cases
                                  if "full_residual_check" in c})
        validation["time_s"] = time.time() - t1
        print(json.dumps({k: v for k, v in validation.items() if k != "point_load_no_road"},
                         indent=1)[:6000])
        for row in validation["point_load_no_road"]["series"]:
            print("point/strip h=%.2gmm nt=%d: uz_pt %.6e  w0_pt %.6e  uz_strip %.6e  "
                  "w0_strip %.6e curv_strip %.6f" % (
                      row["mesh"]["h_patch_m"] * 1e3, row["mesh"]["n_thickness"],
                      row["point_uz_outer_under_load_m"], row["point_belt_w0_m"],
                      row["strip_uz_outer_centre_m"], row["strip_belt_w0_m"],
                      row["strip_curvature_ratio_centre"]))
    meta = dict(
        description="Independent plane-strain FE reference (scikit-fem, Q2) of a bonded tread "
                    "layer on the modal inextensible ring, frictionless flat road, load "
                    "control. See the docstring of benchmarks/tread_fe.py.",
        tread=dict(E_t_pa=E_T, t_t_m=T_T), presets=PRESETS, loads_n=LOADS, nu_t=NUS,
        main_mesh=main_mesh, quick=bool(args.quick), scikit_fem=skfem.__version__,
        numpy=np.__version__, units="SI; angles rad from the bottom; x forward, z up",
        pressure="nodal road force / (b * consistent tributary outer-face length * cos phi)",
        contact_length="x(leading) - x(trailing), deformed; edges between last contact and "
                       "first free node by a gap ~ (x-a)^1.5 fit through the first two free "
                       "nodes (clipped)",
        total_time_s=None)
    meta["total_time_s"] = time.time() - T0
    print("\nFE (bonded plane-strain layer) | Winkler springs E_t b/t_t")
    print(HEADER + " | W:delta[mm]   L[mm] pmax[kPa] pmean     curv")
    for c in cases:
        w = c["winkler"]
        print(fmt_row(c) + f" | {w['rim_lowering_m']*1e3:9.4f} {w['contact_length_m']*1e3:7.3f} "
              f"{w['pressure_peak_pa']/1e3:9.2f} {w['pressure_mean_pa']/1e3:7.2f} "
              f"{w['curvature_ratio_centre']:8.4f}")
    text = json.dumps(dict(meta=meta, cases=cases, convergence=convergence,
                           validation=validation), indent=1)
    # keep arrays of numbers on one line
    text = re.sub(r"\[\s*([-+0-9.eE,\s]*?)\s*\]",
                  lambda m: "[" + re.sub(r"\s+", " ", m.group(1)) + "]", text)
    with open(out_path, "w") as fh:
        fh.write(text + "\n")
    print(f"wrote {out_path} in {meta['total_time_s']:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
