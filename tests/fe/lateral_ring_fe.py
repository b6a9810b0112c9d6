#!/usr/bin/env python3
r"""Independent finite-element reference for the out-of-plane (lateral/torsional)
statics of a pre-tensioned circular ring on a lateral + torsional foundation.

Geometry and sign conventions
-----------------------------
* e_y = (0, 1, 0) is the axle (lateral) direction; the ring lies in the x-z plane.
* Centreline point at angle phi:  X(phi) = R e_r(phi),  e_r(phi) = (-sin phi, 0, -cos phi).
* Tangent (increasing phi):  e_phi(phi) = (-cos phi, 0, sin phi);  e_r x e_phi = e_y.
* Reported unknowns at node i (phi_i = 2 pi i / N):
    u     = d_i . e_y            (lateral displacement, m)
    theta = omega_i . e_phi(phi_i)  (component of the node's rotation vector along the
                                     local tangent, right-hand rule about e_phi, rad)

Element
-------
The ring is a closed polygon of N straight two-node 3-D Euler-Bernoulli beam elements
(12 dof: 3 translations + 3 rotation-vector components per node, all in GLOBAL
coordinates).  Element e joins node e to node e+1 (mod N), length L = 2 R sin(pi/N).
Local triad: x' = (X_{e+1}-X_e)/L (chord), y' = e_y, z' = x' x y' (in-plane, ~ e_r).
Local stiffness (dof order per node u, v, w, th_x, th_y, th_z along x', y', z'):
  * axial        EA/L [1 -1; -1 1]                       on (u1, u2)
  * torsion      GJ/L [1 -1; -1 1]                       on (th_x1, th_x2)
  * out-of-plane bending (displacement v along e_y, slope dv/dx = th_z; bending
    about the in-plane radial axis z'), EI_lat/L^3 [12 6L -12 6L; 6L 4L^2 -6L 2L^2; ...]
  * in-plane bending (w along z', dw/dx = -th_y), EI_in, standard Hermite matrix.
  * string geometric stiffness of the pre-tension T, ONLY for v (the e_y direction):
    (T/L)[6/5 L/10 -6/5 L/10; L/10 2L^2/15 -L/10 -L^2/30; -6/5 -L/10 6/5 -L/10;
          L/10 -L^2/30 -L/10 2L^2/15] on (v1, th_z1, v2, th_z2).  Nothing else from T.
K_global = G^T K_local G with G = blockdiag(Lam, Lam, Lam, Lam), Lam = rows (x', y', z').
The bending-torsion coupling of the curved ring arises solely from the change of
element orientation from one element to the next (the nodes share one rotation vector).
In-plane properties (irrelevant, the in-plane problem decouples exactly because every
element lies in the x-z plane): EI_in = EI_lat, EA = 1e3 EI_lat / R^2.

Foundations (LUMPED at the nodes, tributary length L_n = 2 pi R / N = arc length)
-----------------------------------------------------------------------------
* lateral spring k_y L_n on the node's e_y translation;
* torsional spring k_theta L_n (e_phi e_phi^T) on the node's rotation vector, e_phi = e_phi(phi_i);
* to remove the in-plane rigid-body modes (in-plane has no foundation in this problem)
  auxiliary in-plane springs k_y L_n on the e_r and e_phi translations and k_y L_n R^2 on
  the e_y rotation are added.  They only act on in-plane dofs, which stay exactly zero
  for the out-of-plane loads (verified), so they do not affect u or theta.

Loads (at the node phi = 0)
---------------------------
* "force":  P = 100 N along +e_y;
* "moment": M = 10 N m about e_phi(0) = (-1, 0, 0), i.e. moment vector 10 e_phi(0).

Solvers (all three solve the SAME discrete model)
-------------------------------------------------
1. Global assembly (float64): the assembled global stiffness is block-cyclic-tridiagonal
   with 6x6 node blocks; solved exactly by block Gaussian elimination (block Thomas on
   nodes 1..N-1, node 0 as a 6-dof border / Schur complement).  Used for the sanity
   checks (equilibrium, symmetry, in-plane response).  Its round-off grows like
   eps * EI / (k L^4) (cancellation of the O(EI/L^3) entries): ~1e-8 at N=720,
   ~1e-6 at N=2880, ~1e-4 at N=5760, so it cannot by itself reach 1e-6 at fine N.
2. Cyclic symmetry, Gaussian elimination (complex long double): element 0 from the same
   element_global routine, rotated into the node frames (e_r, e_y, e_phi); in those frames
   the assembly is block-circulant (checked: element 1 gives the same node-frame matrix),
   so a DFT in the node index gives N independent 6x6 Hermitian systems.
3. REFERENCE: cyclic symmetry + square-root solve (complex long double).  The same element
   energy written in rigid-body-free natural deformations (twist, string slope, the two
   Hermite "slope minus chord" modes), A(n) with K_hat(n) = A^H A; checked entrywise
   against the symbol of 2. (rel. diff ~4e-19).  x = R^-1 R^-H f with R from a QR of A(n),
   so round-off scales with sqrt(cond) instead of cond: float64 vs long double differ by
   ~1e-12 at N = 92160.
The reported values are the Richardson extrapolation (p = 2, observed 2.0000) of solver 3
at the two finest meshes N = 46080, 92160.  error_estimate_rel is the change between the
two finest Richardson extrapolations (bounds the coarser one's error).  An extra check (4.)
sums the Fourier series of the h -> 0 limit of this energy (kappa = u'' - theta/R,
tau = theta' + u'/R); it agrees with the extrapolated FE to <= 1.2e-10.

Note on equilibrium: the brief's pre-stress term (1/2) T int u'^2 ds is translation-
invariant but not rotation-invariant (a rigid tilt of the ring stores energy), so the
foundation alone does not balance the applied moment about the ring centre; the
geometric-stiffness nodal forces K_g x carry the remainder (checked).

Running this file writes lateral_ring_fe.json next to it.  numpy only.
"""
import json
import os
import sys
import time

import numpy as np

SETS = {
    "A": dict(R=0.3, EI_lat=392.0, GJ=3.08, k_y=3.15e5, k_theta=3087.0, T=5040.0),
    "B": dict(R=0.23, EI_lat=230.0, GJ=0.046, k_y=2.5e5, k_theta=3828.0, T=4025.0),
    "C": dict(R=0.3, EI_lat=50.0, GJ=40.0, k_y=1e5, k_theta=500.0, T=0.0),
}
P_FORCE = 100.0
M_MOMENT = 10.0
N_OUT = 72  # output nodes phi_k = k * 5 deg

N_GLOBAL = [360, 720, 1440, 2880, 5760]          # float64 global-assembly solves
N_FOURIER = [360, 720, 1440, 2880, 5760, 11520, 23040]  # long-double cyclic solves


def pi_of(dtype):
    return np.arctan(dtype(1)) * 4


def e_r(phi):
    return np.array([-np.sin(phi), 0 * phi, -np.cos(phi)])


def e_phi(phi):
    return np.array([-np.cos(phi), 0 * phi, np.sin(phi)])


def node_frame(phi):
    """3x3 matrix with columns (e_r, e_y, e_phi) at angle phi."""
    z = 0 * phi
    return np.array([[-np.sin(phi), z, -np.cos(phi)],
                     [z, z + 1, z],
                     [-np.cos(phi), z, np.sin(phi)]])


def element_global(Xa, Xb, p, dtype=np.float64):
    """12x12 global-coordinate stiffness of a straight 3-D Euler-Bernoulli element."""
    one = dtype(1)
    d = (Xb - Xa).astype(dtype)
    L = np.sqrt(np.sum(d * d))
    ex = d / L
    ey = np.array([0, 1, 0], dtype=dtype)
    ex = ex - ey * np.dot(ex, ey)  # exactly zero for a planar ring; kept for safety
    ex = ex / np.sqrt(np.sum(ex * ex))
    ez = np.cross(ex, ey)
    EIl = dtype(p["EI_lat"]) * one
    EIi = EIl
    EA = dtype(1e3) * EIl / dtype(p["R"]) ** 2
    GJ = dtype(p["GJ"]) * one
    T = dtype(p["T"]) * one
    K = np.zeros((12, 12), dtype=dtype)
    # local dof indices: node a 0..5, node b 6..11; (u v w thx thy thz)
    u1, v1, w1, tx1, ty1, tz1 = range(6)
    u2, v2, w2, tx2, ty2, tz2 = range(6, 12)
    ax = EA / L
    K[np.ix_([u1, u2], [u1, u2])] += ax * np.array([[1, -1], [-1, 1]], dtype=dtype)
    to = GJ / L
    K[np.ix_([tx1, tx2], [tx1, tx2])] += to * np.array([[1, -1], [-1, 1]], dtype=dtype)
    # out-of-plane bending: v along y', dv/dx = th_z
    c = EIl / L ** 3
    kb = c * np.array([[12, 6 * L, -12, 6 * L],
                       [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                       [-12, -6 * L, 12, -6 * L],
                       [6 * L, 2 * L * L, -6 * L, 4 * L * L]], dtype=dtype)
    idx = [v1, tz1, v2, tz2]
    K[np.ix_(idx, idx)] += kb
    # string geometric stiffness for v only
    g = T / L
    kg = g * np.array([[6 / one / 5, L / 10, -6 / one / 5, L / 10],
                       [L / 10, 2 * L * L / 15, -L / 10, -L * L / 30],
                       [-6 / one / 5, -L / 10, 6 / one / 5, -L / 10],
                       [L / 10, -L * L / 30, -L / 10, 2 * L * L / 15]], dtype=dtype)
    K[np.ix_(idx, idx)] += kg
    # in-plane bending: w along z', dw/dx = -th_y
    c = EIi / L ** 3
    kb2 = c * np.array([[12, -6 * L, -12, -6 * L],
                        [-6 * L, 4 * L * L, 6 * L, 2 * L * L],
                        [-12, 6 * L, 12, 6 * L],
                        [-6 * L, 2 * L * L, 6 * L, 4 * L * L]], dtype=dtype)
    idx = [w1, ty1, w2, ty2]
    K[np.ix_(idx, idx)] += kb2
    Lam = np.array([ex, ey, ez], dtype=dtype)  # rows: local axes in global coords
    G = np.zeros((12, 12), dtype=dtype)
    for b in range(4):
        G[3 * b:3 * b + 3, 3 * b:3 * b + 3] = Lam
    return G.T @ K @ G


def nodal_foundation_local(N, p, dtype=np.float64):
    """6x6 nodal foundation in the node frame, dof order (u_r, u_y, u_phi, th_r, th_y, th_phi)."""
    R = dtype(p["R"])
    Ln = 2 * pi_of(dtype) * R / N
    ky = dtype(p["k_y"]) * Ln
    kt = dtype(p["k_theta"]) * Ln
    F = np.zeros((6, 6), dtype=dtype)
    F[1, 1] = ky              # lateral spring (physical)
    F[5, 5] = kt              # torsional spring about e_phi (physical)
    F[0, 0] = ky              # auxiliary in-plane springs (remove in-plane rigid modes)
    F[2, 2] = ky
    F[4, 4] = ky * R * R
    return F


def rot6(Q):
    S = np.zeros((6, 6), dtype=Q.dtype)
    S[:3, :3] = Q
    S[3:, 3:] = Q
    return S


# ----------------------------------------------------------------------------------
# 1. primary: global assembly + block-cyclic-tridiagonal direct solve (float64)
# ----------------------------------------------------------------------------------
def assemble_global(N, p):
    """Return D[i] = K[i,i], U[i] = K[i,i+1 mod N] (6x6 global blocks) and node angles."""
    phi = 2 * np.pi * np.arange(N) / N
    X = p["R"] * e_r(phi).T  # (N,3)
    D = np.zeros((N, 6, 6))
    U = np.zeros((N, 6, 6))
    for e in range(N):
        a, b = e, (e + 1) % N
        Ke = element_global(X[a], X[b], p)
        D[a] += Ke[:6, :6]
        D[b] += Ke[6:, 6:]
        U[a] = Ke[:6, 6:]
    F = nodal_foundation_local(N, p)
    for i in range(N):
        S = rot6(node_frame(phi[i]))
        D[i] += S @ F @ S.T
    return D, U, phi


def solve_block_cyclic(D, U, b):
    """Solve the symmetric block-cyclic-tridiagonal system K x = b.

    K[i,i] = D[i], K[i,i+1] = U[i], K[i+1,i] = U[i]^T (indices mod N), b: (N,6).
    Nodes 1..N-1 form a block-tridiagonal system (block Thomas, exact elimination),
    node 0 is a border eliminated by a 6x6 Schur complement.
    """
    N = D.shape[0]
    m = N - 1
    # right-hand sides for nodes 1..N-1: column 0 = b, columns 1..6 = coupling to x0
    rhs = np.zeros((m, 6, 7))
    rhs[:, :, 0] = b[1:]
    rhs[0, :, 1:] += U[0].T          # K[1,0]
    rhs[m - 1, :, 1:] += U[N - 1]    # K[N-1,0]
    # forward elimination
    Dp = np.empty((m, 6, 6))
    Cp = np.empty((m, 6, 6))
    Rp = np.empty((m, 6, 7))
    Dp[0] = D[1]
    Rp[0] = rhs[0]
    for k in range(1, m):
        Lk = U[k].T                          # K[k+1, k] (row node k+1, col node k)
        W = np.linalg.solve(Dp[k - 1], np.concatenate([U[k], Rp[k - 1]], axis=1))
        Cp[k - 1] = W[:, :6]
        Dp[k] = D[k + 1] - Lk @ W[:, :6]
        Rp[k] = rhs[k] - Lk @ W[:, 6:]
    # back substitution
    Y = np.empty((m, 6, 7))
    Y[m - 1] = np.linalg.solve(Dp[m - 1], Rp[m - 1])
    for k in range(m - 2, -1, -1):
        Y[k] = np.linalg.solve(Dp[k], Rp[k] - U[k + 1] @ Y[k + 1])
    y = Y[:, :, 0]          # A'^{-1} b'
    Z = Y[:, :, 1:]         # A'^{-1} C
    # row 0: D0 x0 + U0 x1 + K[0,N-1] x_{N-1} = b0,  x' = y - Z x0
    K0N = U[N - 1].T
    S = D[0] - U[0] @ Z[0] - K0N @ Z[m - 1]
    r = b[0] - U[0] @ y[0] - K0N @ y[m - 1]
    x0 = np.linalg.solve(S, r)
    x = np.empty((N, 6))
    x[0] = x0
    x[1:] = y - Z @ x0
    return x


def global_load(case):
    b6 = np.zeros(6)
    if case == "force":
        b6[1] = P_FORCE
    else:
        b6[3:] = M_MOMENT * e_phi(0.0)
    return b6


def to_local(x, phi):
    """Global nodal dofs (N,6) -> node-frame dofs (u_r,u_y,u_phi,th_r,th_y,th_phi)."""
    Q = np.moveaxis(node_frame(phi), -1, 0)  # (N,3,3), columns e_r,e_y,e_phi
    t = np.einsum("nij,ni->nj", Q, x[:, :3])
    w = np.einsum("nij,ni->nj", Q, x[:, 3:])
    return np.concatenate([t, w], axis=1)


def run_global(N, p):
    D, U, phi = assemble_global(N, p)
    out = {}
    for case in ("force", "moment"):
        b = np.zeros((N, 6))
        b[0] = global_load(case)
        x = solve_block_cyclic(D, U, b)
        # residual of the full cyclic system
        Kx = np.einsum("nij,nj->ni", D, x) + np.einsum("nij,nj->ni", U, np.roll(x, -1, 0)) \
            + np.einsum("nji,nj->ni", np.roll(U, 1, 0), np.roll(x, 1, 0))
        res = np.max(np.abs(Kx - b)) / np.max(np.abs(b))
        out[case] = dict(x_global=x, local=to_local(x, phi), phi=phi, residual=res)
    return out


# ----------------------------------------------------------------------------------
# 2. check: cyclic symmetry (block-circulant in node frames), complex long double
# ----------------------------------------------------------------------------------
def circulant_blocks(N, p, dtype=np.longdouble):
    pi = pi_of(dtype)
    R = dtype(p["R"])
    phis = [dtype(0), 2 * pi / N, 4 * pi / N]
    X = [R * e_r(f) for f in phis]
    Ke0 = element_global(X[0], X[1], p, dtype)
    Ke1 = element_global(X[1], X[2], p, dtype)
    S0, S1, S2 = (rot6(node_frame(f)) for f in phis)

    def to_frames(Ke, Sa, Sb):
        S = np.zeros((12, 12), dtype=dtype)
        S[:6, :6] = Sa
        S[6:, 6:] = Sb
        return S.T @ Ke @ S

    E0 = to_frames(Ke0, S0, S1)
    E1 = to_frames(Ke1, S1, S2)
    invariance = np.max(np.abs(E0 - E1)) / np.max(np.abs(E0))  # rotational invariance
    B0 = E0[:6, :6] + E0[6:, 6:] + nodal_foundation_local(N, p, dtype)
    B1 = E0[:6, 6:]
    return B0, B1, float(invariance)


def batched_solve(A, b):
    """Gaussian elimination without pivoting (A Hermitian positive definite), batched."""
    A = A.copy()
    b = b.copy()
    n = A.shape[-1]
    for k in range(n):
        piv = A[:, k, k]
        for i in range(k + 1, n):
            f = A[:, i, k] / piv
            A[:, i, k:] -= f[:, None] * A[:, k, k:]
            b[:, i] -= f * b[:, k]
    x = np.zeros_like(b)
    for i in range(n - 1, -1, -1):
        s = b[:, i] - np.sum(A[:, i, i + 1:] * x[:, i + 1:], axis=1)
        x[:, i] = s / A[:, i, i]
    return x


def run_fourier(N, p, dtype=np.longdouble, n_out=N_OUT):
    cdt = np.clongdouble if dtype == np.longdouble else np.complex128
    pi = pi_of(dtype)
    B0, B1, inv = circulant_blocks(N, p, dtype)
    n = np.arange(N)
    ang = 2 * pi * n.astype(dtype) / N
    w = (np.cos(ang) + 1j * np.sin(ang)).astype(cdt)  # omega^n
    Kh = B0[None].astype(cdt) + B1[None] * w[:, None, None] + B1.T[None] * np.conj(w)[:, None, None]
    j = (np.arange(n_out) * (N // n_out))
    m = (np.outer(j, n) % N).astype(dtype)
    Eo = (np.cos(2 * pi * m / N) + 1j * np.sin(2 * pi * m / N)).astype(cdt)
    out = {}
    for case in ("force", "moment"):
        f = np.zeros(6, dtype=dtype)
        if case == "force":
            f[1] = dtype(P_FORCE)
        else:
            f[5] = dtype(M_MOMENT)
        xh = batched_solve(Kh, np.broadcast_to(f.astype(cdt) / N, (N, 6)).copy())
        x = Eo @ xh  # (n_out, 6) local-frame dofs at output nodes
        out[case] = dict(local=np.real(x), imag=float(np.max(np.abs(np.imag(x)))),
                         phi=2 * pi * j.astype(dtype) / N)
    out["invariance"] = inv
    return out


# ----------------------------------------------------------------------------------
# 3. reference: cyclic symmetry + square-root (QR) solve of the SAME element, written
#    in natural deformation modes (rigid-body free), complex long double
# ----------------------------------------------------------------------------------
def natural_rows(N, p, n, dtype=np.longdouble):
    """Rows A(n) (shape (len(n), 6, 3)) with K_hat(n) = A^H A on the out-of-plane
    harmonic amplitudes z = (u_y, th_r, th_phi) in the node frame.

    Element 0 joins phi=0 and phi=h (h = 2 pi / N); its chord frame is
    x' = e_phi(h/2), y' = e_y, z' = e_r(h/2); with c = cos(h/2), s = sin(h/2):
      node a (phi=0): x'-comp = -s r + c phi,  z'-comp = c r + s phi
      node b (phi=h): x'-comp =  s r + c phi,  z'-comp = c r - s phi
    and node-b amplitudes are omega = exp(i n h) times node-a ones.  Element energy
    (identical to the 12x12 Hermite + geometric matrices of element_global):
      GJ/L e_tw^2 + T L s_v^2 + [b1 b2] (EI/L [[4,2],[2,4]] + T L [[2/15,-1/30],[-1/30,2/15]]) [b1 b2]^T
    with e_tw = th_x'(b) - th_x'(a), s_v = (v_b - v_a)/L, b1 = th_z'(a) - s_v, b2 = th_z'(b) - s_v.
    omega - 1 = 2i sin(n h/2) e^{i n h/2} and omega + 1 = 2 cos(n h/2) e^{i n h/2} are
    formed without cancellation, so A(n) is accurate entrywise.
    """
    cdt = np.clongdouble if dtype == np.longdouble else np.complex128
    pi = pi_of(dtype)
    h = 2 * pi / N
    c, s = np.cos(h / 2), np.sin(h / 2)
    R = dtype(p["R"])
    L = 2 * R * s
    Ln = 2 * pi * R / N
    nn = np.asarray(n)
    a = nn.astype(dtype) * h / 2
    eh = (np.cos(a) + 1j * np.sin(a)).astype(cdt)
    om = (eh * eh).astype(cdt)
    om_m1 = (2j * np.sin(a) * eh).astype(cdt)
    om_p1 = (2 * np.cos(a) * eh).astype(cdt)
    EI, GJ, T = dtype(p["EI_lat"]), dtype(p["GJ"]), dtype(p["T"])
    M2 = EI / L * np.array([[4, 2], [2, 4]], dtype=dtype) + \
        T * L * np.array([[2 / dtype(15), -1 / dtype(30)], [-1 / dtype(30), 2 / dtype(15)]], dtype=dtype)
    # upper Cholesky factor C2 (C2^T C2 = M2)
    c11 = np.sqrt(M2[0, 0]); c12 = M2[0, 1] / c11; c22 = np.sqrt(M2[1, 1] - c12 * c12)
    A = np.zeros((nn.size, 6, 3), dtype=cdt)
    zero = np.zeros(nn.size, dtype=cdt)
    one = np.ones(nn.size, dtype=cdt)
    e_tw = np.stack([zero, s * om_p1, c * om_m1], -1)
    s_v = np.stack([om_m1 / L, zero, zero], -1)
    b1 = np.stack([-om_m1 / L, c * one, s * one], -1)
    b2 = np.stack([-om_m1 / L, c * om, -s * om], -1)
    A[:, 0] = np.sqrt(GJ / L) * e_tw
    A[:, 1] = np.sqrt(T * L) * s_v
    A[:, 2] = c11 * b1 + c12 * b2
    A[:, 3] = c22 * b2
    A[:, 4, 0] = np.sqrt(dtype(p["k_y"]) * Ln)
    A[:, 5, 2] = np.sqrt(dtype(p["k_theta"]) * Ln)
    return A


def batched_mgs_r(A):
    """R factor (batch, k, k) of A = Q R by modified Gram-Schmidt (R is backward stable)."""
    A = A.copy()
    b, m, k = A.shape
    Rm = np.zeros((b, k, k), dtype=A.dtype)
    for i in range(k):
        nrm = np.sqrt(np.sum(np.abs(A[:, :, i]) ** 2, axis=1))
        Rm[:, i, i] = nrm
        q = A[:, :, i] / nrm[:, None]
        for j in range(i + 1, k):
            rij = np.sum(np.conj(q) * A[:, :, j], axis=1)
            Rm[:, i, j] = rij
            A[:, :, j] -= q * rij[:, None]
    return Rm


def solve_rr(Rm, f):
    """x = (R^H R)^{-1} f, batched, R upper triangular."""
    k = Rm.shape[-1]
    y = np.zeros_like(f)
    for i in range(k):  # R^H y = f (lower triangular)
        y[:, i] = (f[:, i] - np.sum(np.conj(Rm[:, :i, i]) * y[:, :i], axis=1)) / np.conj(Rm[:, i, i])
    x = np.zeros_like(f)
    for i in range(k - 1, -1, -1):
        x[:, i] = (y[:, i] - np.sum(Rm[:, i, i + 1:] * x[:, i + 1:], axis=1)) / Rm[:, i, i]
    return x


def run_sqrt(N, p, dtype=np.longdouble, n_out=N_OUT):
    cdt = np.clongdouble if dtype == np.longdouble else np.complex128
    pi = pi_of(dtype)
    n = np.arange(N)
    Rm = batched_mgs_r(natural_rows(N, p, n, dtype))
    r = np.arange(n_out)
    kk = np.outer(r, r) % n_out
    Eo = (np.cos(2 * pi * kk.astype(dtype) / n_out) + 1j * np.sin(2 * pi * kk.astype(dtype) / n_out)).astype(cdt)
    out = {}
    for case in ("force", "moment"):
        f = np.zeros((N, 3), dtype=cdt)
        if case == "force":
            f[:, 0] = dtype(P_FORCE) / N
        else:
            f[:, 2] = dtype(M_MOMENT) / N
        xh = solve_rr(Rm, f)
        # x_{j_k} = sum_n xh_n exp(2 pi i n k / n_out): fold n mod n_out, then a small DFT
        S = xh.reshape(N // n_out, n_out, 3).sum(axis=0)
        x = Eo @ S
        out[case] = dict(u=np.real(x[:, 0]), th_r=np.real(x[:, 1]), theta=np.real(x[:, 2]),
                         imag=float(np.max(np.abs(np.imag(x)))), phi=2 * pi * r.astype(dtype) / n_out)
    return out


def check_natural_vs_global(N, p):
    """Max relative difference between A^H A and the out-of-plane block of the
    node-frame circulant symbol built from element_global (long double)."""
    B0, B1, _ = circulant_blocks(N, p, np.longdouble)
    n = np.arange(N)
    pi = pi_of(np.longdouble)
    ang = 2 * pi * n.astype(np.longdouble) / N
    w = (np.cos(ang) + 1j * np.sin(ang)).astype(np.clongdouble)
    Kh = B0[None] + B1[None] * w[:, None, None] + B1.T[None] * np.conj(w)[:, None, None]
    io, ii = [1, 3, 5], [0, 2, 4]
    A = natural_rows(N, p, n)
    Kn = np.conj(np.swapaxes(A, 1, 2)) @ A
    Kn[:, 0, 0] -= 0  # foundation already in A
    d = np.max(np.abs(Kh[:, io][:, :, io] - Kn)) / np.max(np.abs(Kn))
    coupling = np.max(np.abs(Kh[:, io][:, :, ii])) / np.max(np.abs(Kn))
    return float(d), float(coupling)


# ----------------------------------------------------------------------------------
# 4. extra check: h -> 0 limit of the element energy, summed as a Fourier series
# ----------------------------------------------------------------------------------
def continuum_series(p, n_max=2_000_000, chunk=200_000, n_out=N_OUT):
    """Continuum limit of the discrete energy above (derived from natural_rows, h -> 0):
        kappa = u'' - theta/R,  tau = theta' + u'/R,  (' = d/ds, s = R phi)
        E = 1/2 int [EI kappa^2 + GJ tau^2 + T u'^2 + k_y u^2 + k_theta theta^2] ds
    For harmonic cos(n phi), k = n/R, the 2x2 stiffness per unit pi R (2 pi R for n=0) is
        K_uu = EI k^4 + GJ k^2/R^2 + T k^2 + k_y,  K_ut = (EI + GJ) k^2/R,
        K_tt = EI/R^2 + GJ k^2 + k_theta.
    The theta series of the moment case decays like 1/n^2; its tail beyond n_max is added
    analytically at phi = 0 (negligible elsewhere)."""
    R, EI, GJ, T, ky, kt = (p[k] for k in ("R", "EI_lat", "GJ", "T", "k_y", "k_theta"))
    phi = 2 * np.pi * np.arange(n_out) / n_out
    res = {c: {"u": np.zeros(n_out), "theta": np.zeros(n_out)} for c in ("force", "moment")}
    a_tail = None
    for n0 in range(0, n_max + 1, chunk):
        n = np.arange(n0, min(n0 + chunk, n_max + 1), dtype=np.float64)
        k = n / R
        Kuu = EI * k ** 4 + GJ * k ** 2 / R ** 2 + T * k ** 2 + ky
        Kut = (EI + GJ) * k ** 2 / R
        Ktt = EI / R ** 2 + GJ * k ** 2 + kt
        w = np.where(n == 0, 2 * np.pi * R, np.pi * R)
        det = (Kuu * Ktt - Kut ** 2) * w
        C = np.cos(np.outer(phi, n))
        for case, (fu, ft) in (("force", (P_FORCE, 0.0)), ("moment", (0.0, M_MOMENT))):
            U = (Ktt * fu - Kut * ft) / det
            Th = (Kuu * ft - Kut * fu) / det
            res[case]["u"] += C @ U
            res[case]["theta"] += C @ Th
            if case == "moment":
                a_tail = Th[-1] * n[-1] ** 2
    Nn = float(n_max)
    res["moment"]["theta"][0] += a_tail * (1 / Nn - 1 / (2 * Nn ** 2))  # sum_{n>N} a/n^2
    return res


# ----------------------------------------------------------------------------------
# sanity checks on a global solution
# ----------------------------------------------------------------------------------
def sanity(p, N, sol):
    R = p["R"]
    Ln = 2 * np.pi * R / N
    res = {}
    for case in ("force", "moment"):
        x = sol[case]["x_global"]
        loc = sol[case]["local"]
        phi = sol[case]["phi"]
        X = R * e_r(phi).T
        u = loc[:, 1]
        th = loc[:, 5]
        # foundation reactions on the ring (physical springs only; in-plane are ~0)
        fy = -p["k_y"] * Ln * u                      # force along e_y at each node
        f = np.zeros((N, 3))
        f[:, 1] = fy
        mvec = -p["k_theta"] * Ln * th[:, None] * e_phi(phi).T
        b6 = global_load(case)
        # nodal forces of the string geometric stiffness K_g x (global): K_g is translation
        # invariant but NOT rotation invariant (only the e_y string term is kept), so it
        # carries part of the applied moment; the elastic part must carry none.
        pg = dict(p, EI_lat=0.0, GJ=0.0)          # element_global -> geometric part only
        pe = dict(p, T=0.0)                       # elastic part only
        fg = np.zeros((N, 6))
        fe = np.zeros((N, 6))
        for e in range(N):
            a, b = e, (e + 1) % N
            xe = np.concatenate([x[a], x[b]])
            ge = element_global(X[a], X[b], pg) @ xe
            ee = element_global(X[a], X[b], pe) @ xe
            fg[a] += ge[:6]; fg[b] += ge[6:]
            fe[a] += ee[:6]; fe[b] += ee[6:]
        Mg = np.cross(X, fg[:, :3]).sum(0) + fg[:, 3:].sum(0)
        Me = np.cross(X, fe[:, :3]).sum(0) + fe[:, 3:].sum(0)
        Fe = fe[:, :3].sum(0)
        Fg = fg[:, :3].sum(0)
        Ftot = f.sum(0) + b6[:3] - Fg
        Mapp = np.cross(X[0], b6[:3]) + b6[3:]
        Mtot = np.cross(X, f).sum(0) + mvec.sum(0) + Mapp - Mg  # about the centre
        # include auxiliary in-plane springs, too (should be zero)
        inpl = np.max(np.abs(loc[:, [0, 2, 4]])) * np.array([1.0])
        scale_u = np.max(np.abs(u))
        scale_t = np.max(np.abs(th))
        # mirror symmetry phi -> -phi  (node i <-> node N-i)
        ir = (-np.arange(N)) % N
        res[case] = dict(
            sum_spring_force_y=float(-fy.sum()),
            force_balance_resid=float(np.max(np.abs(Ftot))),
            moment_balance_resid=float(np.max(np.abs(Mtot))),
            applied_moment_about_centre=Mapp.tolist(),
            moment_carried_by_foundation=(-(np.cross(X, f).sum(0) + mvec.sum(0))).tolist(),
            moment_carried_by_geometric_stiffness=Mg.tolist(),
            elastic_part_net_force=float(np.max(np.abs(Fe))),
            elastic_part_net_moment=float(np.max(np.abs(Me))),
            inplane_max_abs=dict(u_r=float(np.max(np.abs(loc[:, 0]))),
                                 u_phi=float(np.max(np.abs(loc[:, 2]))),
                                 th_y=float(np.max(np.abs(loc[:, 4])))),
            sym_u_rel=float(np.max(np.abs(u - u[ir])) / scale_u),
            antisym_u_rel=float(np.max(np.abs(u + u[ir])) / scale_u),
            sym_theta_rel=float(np.max(np.abs(th - th[ir])) / scale_t),
            antisym_theta_rel=float(np.max(np.abs(th + th[ir])) / scale_t),
            solve_residual_rel=float(sol[case]["residual"]),
            max_abs_u=float(scale_u), max_abs_theta=float(scale_t),
        )
    return res


def richardson(fine, coarse, p=2.0):
    return fine + (fine - coarse) / (2.0 ** p - 1.0)


N_SQRT = [360 * 2 ** k for k in range(9)]     # 360 ... 92160, long-double reference


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    quick = "--quick" in sys.argv
    n_ref = N_SQRT[:5] if quick else N_SQRT
    n_glob = N_GLOBAL[:3] if quick else N_GLOBAL
    n_four = N_FOURIER[:3] if quick else N_FOURIER[:4]
    result = {
        "source": ("tests/fe/lateral_ring_fe.py (independent FE): closed polygon of N straight 3-D "
                   "Euler-Bernoulli beam elements (12 dof, global assembly with element rotation "
                   "matrices, Hermite bending, string geometric stiffness (T/L)[6/5 ...] on the e_y "
                   "displacement only), lateral and torsional foundations lumped at the nodes with "
                   "tributary arc length 2*pi*R/N. Values = Richardson extrapolation (p=2) of the two "
                   "finest meshes, solved by cyclic symmetry + QR in complex long double; the same "
                   "discrete model is cross-checked against float64 global-assembly direct solves."),
        "conventions": ("e_r=(-sin phi,0,-cos phi), e_phi=(-cos phi,0,sin phi), e_y = axle; "
                        "u = displacement . e_y [m]; theta = rotation vector . e_phi(phi) [rad]; "
                        "force: P=100 N along +e_y at phi=0; moment: M=10 N m about e_phi(0) at phi=0"),
        "foundation_lumping": "lumped at nodes, spring k*2*pi*R/N; torsional k_theta*2*pi*R/N*e_phi e_phi^T",
        "loads": {"force_N": P_FORCE, "moment_Nm": M_MOMENT},
        "sets": {},
        "n_elements": n_ref,
    }
    conv, checks = {}, {}
    orders, errs = [], []
    for name, p in SETS.items():
        t0 = time.time()
        ref = {N: run_sqrt(N, p) for N in n_ref}
        ref64 = run_sqrt(n_ref[-1], p, dtype=np.float64)
        t1 = time.time()
        four = {N: run_fourier(N, p) for N in n_four}
        glob = {N: run_global(N, p) for N in n_glob}
        t2 = time.time()
        print(f"set {name}: reference {t1 - t0:.1f}s, checks {t2 - t1:.1f}s", flush=True)
        sym_d, coupling = check_natural_vs_global(720, p)
        chk = {"natural_vs_global_element_symbol_rel_N720": sym_d,
               "inplane_outofplane_coupling_in_symbol": coupling,
               "element_rotational_invariance": four[n_four[-1]]["invariance"]}
        for Ns in sorted({n_glob[0], n_glob[2], n_glob[-1]}):
            chk["global_float64_N%d" % Ns] = sanity(p, Ns, glob[Ns])
        entry = {"params": p}
        conv[name] = {}
        for case in ("force", "moment"):
            U = {N: ref[N][case]["u"].astype(np.float64) for N in n_ref}
            TH = {N: ref[N][case]["theta"].astype(np.float64) for N in n_ref}
            su = np.max(np.abs(U[n_ref[-1]]))
            st = np.max(np.abs(TH[n_ref[-1]]))
            rows = []
            for k, N in enumerate(n_ref):
                row = {"N": N, "u_phi0": float(U[N][0]), "theta_phi0": float(TH[N][0])}
                if k >= 1:
                    Nc = n_ref[k - 1]
                    row["du_rel"] = float(np.max(np.abs(U[N] - U[Nc])) / su)
                    row["dtheta_rel"] = float(np.max(np.abs(TH[N] - TH[Nc])) / st)
                if k >= 2:
                    row["order_u"] = float(np.log2(rows[k - 1]["du_rel"] / row["du_rel"]))
                    row["order_theta"] = float(np.log2(rows[k - 1]["dtheta_rel"] / row["dtheta_rel"]))
                    Ru, Rt = richardson(U[N], U[n_ref[k - 1]]), richardson(TH[N], TH[n_ref[k - 1]])
                    Rup = richardson(U[n_ref[k - 1]], U[n_ref[k - 2]])
                    Rtp = richardson(TH[n_ref[k - 1]], TH[n_ref[k - 2]])
                    row["rich_change_u_rel"] = float(np.max(np.abs(Ru - Rup)) / su)
                    row["rich_change_theta_rel"] = float(np.max(np.abs(Rt - Rtp)) / st)
                if N in glob:
                    gl = glob[N][case]["local"]
                    jj = np.arange(N_OUT) * (N // N_OUT)
                    row["global64_minus_ref_u_rel"] = float(np.max(np.abs(gl[jj, 1] - U[N])) / su)
                    row["global64_minus_ref_theta_rel"] = float(np.max(np.abs(gl[jj, 5] - TH[N])) / st)
                if N in four:
                    fl = four[N][case]["local"].astype(np.float64)
                    row["fourierGE_ld_minus_ref_u_rel"] = float(np.max(np.abs(fl[:, 1] - U[N])) / su)
                    row["fourierGE_ld_minus_ref_theta_rel"] = float(np.max(np.abs(fl[:, 5] - TH[N])) / st)
                rows.append(row)
            conv[name][case] = rows
            Nf, Nc = n_ref[-1], n_ref[-2]
            Ru = richardson(U[Nf], U[Nc])
            Rt = richardson(TH[Nf], TH[Nc])
            orders += [rows[-1]["order_u"], rows[-1]["order_theta"]]
            errs += [rows[-1]["rich_change_u_rel"], rows[-1]["rich_change_theta_rel"]]
            # round-off of the reference: float64 vs long double at the finest N
            chk["roundoff_" + case] = {
                "float64_minus_longdouble_u_rel": float(np.max(np.abs(ref64[case]["u"] - ref[Nf][case]["u"])) / su),
                "float64_minus_longdouble_theta_rel": float(np.max(np.abs(ref64[case]["theta"] - ref[Nf][case]["theta"])) / st),
                "imag_residue_longdouble": ref[Nf][case]["imag"],
                "th_r_max_abs": float(np.max(np.abs(ref[Nf][case]["th_r"].astype(np.float64))))}
            phi = ref[Nf][case]["phi"].astype(np.float64)
            entry[case] = {"phi_rad": phi.tolist(), "u_m": Ru.tolist(), "theta_rad": Rt.tolist(),
                           "max_abs_u_m": float(np.max(np.abs(Ru))),
                           "max_abs_theta_rad": float(np.max(np.abs(Rt))),
                           "error_estimate_rel_u": rows[-1]["rich_change_u_rel"],
                           "error_estimate_rel_theta": rows[-1]["rich_change_theta_rel"]}
        Nf = n_ref[-1]
        if not quick:
            cs = continuum_series(p)
            for case in ("force", "moment"):
                for q, key in (("u", "u_m"), ("theta", "theta_rad")):
                    v = np.array(entry[case][key])
                    chk["continuum_series_minus_fe_%s_%s_rel" % (case, q)] = float(
                        np.max(np.abs(cs[case][q] - v)) / np.max(np.abs(v)))
        kr = (-np.arange(N_OUT)) % N_OUT
        chk["reference_reciprocity_theta_force_over_P_minus_u_moment_over_M"] = float(
            ref[Nf]["force"]["theta"][0] / P_FORCE - ref[Nf]["moment"]["u"][0] / M_MOMENT)
        chk["reference_reciprocity_scale"] = float(ref[Nf]["force"]["theta"][0] / P_FORCE)
        for case in ("force", "moment"):
            for q in ("u", "theta"):
                v = ref[Nf][case][q].astype(np.float64)
                chk["reference_symmetry_%s_%s_rel" % (case, q)] = float(np.max(np.abs(v - v[kr])) / np.max(np.abs(v)))
        result["sets"][name] = entry
        checks[name] = chk
    result["richardson_order"] = 2
    result["observed_order_finest_pair"] = [float(min(orders)), float(max(orders))]
    result["error_estimate_rel"] = float(max(errs))
    result["error_estimate_note"] = (
        "max over sets, cases and quantities of |Rich(N_f,N_f/2) - Rich(N_f/2,N_f/4)| / max|.| "
        "(the previous extrapolation's error; the finest one, with O(h^4) residual, is smaller). "
        "Round-off of the long-double solve is far below (see checks.roundoff_*).")
    result["convergence"] = conv
    result["checks"] = checks
    if not quick:
        out = os.path.join(here, "lateral_ring_fe.json")
        with open(out, "w") as fh:
            json.dump(result, fh, indent=1)
        print("wrote", out)
    return result


if __name__ == "__main__":
    res = main()
    for name, cs in res["convergence"].items():
        for case, rows in cs.items():
            print(f"\n== set {name} / {case}")
            for r in rows:
                print("  ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in r.items()))
    print(json.dumps(res["checks"], indent=1))
    print("observed order", res["observed_order_finest_pair"], "error estimate", res["error_estimate_rel"])
