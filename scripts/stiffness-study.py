#!/usr/bin/env python3
"""Why one two-mass take-off needs ~400 Dormand-Prince evaluations.

An independent re-implementation of the two-mass equations of motion
(docs/physics.md; the paper's means, k = 15 kN/m, as in the benches), used to
study the cost of the default integrator, the explicit Dormand-Prince 5(4)
pair, against the GRF error the benches measure (max over 1 kHz samples of
|GRF - GRF_ref| / max |GRF_ref|).

It prints
  1. the contact time (compare `takeoff simulate --model two-mass --set k=15000`),
  2. the Jacobian's eigenvalues along the stance,
  3. which state components set the step (their share of the error norm),
  4. evaluations against the GRF error for the state in Cartesian coordinates
     (as takeoff integrates it) and for the swing mass in the rotating leg
     frame, with our DP5 controller and with SciPy's RK45 and DOP853,
  5. the same for SciPy's implicit (Radau, BDF) and multistep (LSODA) methods.

Needs numpy and scipy (`pip install numpy scipy`). Takes a few seconds.
The results are discussed in docs/performance.md, "Third round".
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665
# The paper's means (Table 1, model column) and the benches' k.
MASS, R0, VX, VY, ALPHA0_DEG = 75.0, 1.19, 8.2, 0.0, 65.0
K, EPS_PER_DEG, MU, LAMBDA, D, NU = 15e3, 3.36e-3, 0.269, 0.252, 10**7.45, 3.0
V2, V2_ANGLE_DEG = 5.31, 32.7

M1 = MASS / (1 + MU)
M2 = MU * M1
EPS = EPS_PER_DEG * 180 / math.pi  # m/rad
ALPHA0 = math.radians(ALPHA0_DEG)
LEG0 = R0 * (1 + MU) / (1 + MU * LAMBDA)  # r1(t0): the body mass on the leg line
A0 = LAMBDA * LEG0  # attachment distance of the swing mass


def touchdown():
    """Cartesian state (x1, y1, u1, w1, x2, y2, u2, w2) at touch-down."""
    e = np.array([-math.cos(ALPHA0), math.sin(ALPHA0)])
    th = math.radians(V2_ANGLE_DEG)
    v2 = V2 * np.array([math.cos(th), -math.sin(th)])
    v1 = (MASS * np.array([VX, VY]) - M2 * v2) / M1
    return np.concatenate([LEG0 * e, v1, A0 * e, v2])


def forces(x1, y1, u1, w1, p, s, pd, sd):
    """Leg-frame quantities shared by both coordinate choices."""
    r2 = x1 * x1 + y1 * y1
    r = math.sqrt(r2)
    ex, ey = x1 / r, y1 / r
    om = (u1 * y1 - w1 * x1) / r2  # leg angle rate
    dq = p - A0
    fq = -D * pd * abs(dq) ** NU  # c = 0 (Table 1 gives none)
    fs = -D * sd * abs(s) ** NU
    alpha = math.atan2(y1, -x1)
    leg = K * (LEG0 - r) + K * EPS * (alpha - ALPHA0)
    moment = fq * s - fs * p
    a1x = (leg * ex + moment * ey / r) / M1
    a1y = (leg * ey - moment * ex / r) / M1 - G
    return r, ex, ey, om, fq, fs, leg, a1x, a1y


def rot_of_cart(y):
    """Swing mass in the rotating leg frame: P = p2.e_r, S = p2.e_t, rates."""
    x1, y1, u1, w1, x2, y2, u2, w2 = y
    r2 = x1 * x1 + y1 * y1
    r = math.sqrt(r2)
    om = (u1 * y1 - w1 * x1) / r2
    p = (x2 * x1 + y2 * y1) / r
    s = (x2 * y1 - y2 * x1) / r
    return np.array([x1, y1, u1, w1, p, s, (u2 * x1 + w2 * y1) / r + om * s, (u2 * y1 - w2 * x1) / r - om * p])


def f_cart(_t, y):
    x1, y1, u1, w1, x2, y2, u2, w2 = y
    q = rot_of_cart(y)
    _, ex, ey, _, fq, fs, leg, a1x, a1y = forces(*q)
    return np.array([u1, w1, a1x, a1y, u2, w2, (fq * ex + fs * ey) / M2, (fq * ey - fs * ex) / M2 - G]), leg


def f_rot(_t, y):
    x1, y1, u1, w1, p, s, pd, sd = y
    r, ex, ey, om, fq, fs, leg, a1x, a1y = forces(*y)
    rdot = u1 * ex + w1 * ey
    omd = (a1x * ey - a1y * ex) / r - 2 * om * rdot / r
    pdd = fq / M2 - G * ey + 2 * om * sd + om * om * p + omd * s
    sdd = fs / M2 + G * ex - 2 * om * pd + om * om * s - omd * p
    return np.array([u1, w1, a1x, a1y, pd, sd, pdd, sdd]), leg


def grf_rot(y):
    _, ex, ey, _, fq, fs, _, a1x, a1y = forces(*y)
    return np.array([M1 * a1x + fq * ex + fs * ey, M1 * (a1y + G) + fq * ey - fs * ex])


def grf_cart(y):
    return grf_rot(rot_of_cart(y))


# Dormand-Prince 5(4) with Hairer's dense output, as crates/takeoff-model/src/integrate.rs.
C = [0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1]
A = [[], [1 / 5], [3 / 40, 9 / 40], [44 / 45, -56 / 15, 32 / 9],
     [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
     [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
     [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]]
E = [71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40]
DD = [-12715105075 / 11282082432, 0, 87487479700 / 32700410799, -10690763975 / 1880347072,
      701980252875 / 199316789632, -1453857185 / 822651844, 69997945 / 29380423]


def dp5(f, y0, rtol, atol, shares=None):
    """Adaptive DP5 (PI controller, beta 0.04) to take-off; returns dense steps."""
    t, y, h = 0.0, y0.copy(), 1e-3
    k1, ev1 = f(t, y)
    nev, err_old, steps = 1, 1e-4, []
    while True:
        ks, evs = [k1], [ev1]
        for i in range(1, 7):
            ki, evi = f(t + C[i] * h, y + h * sum(A[i][j] * ks[j] for j in range(i)))
            ks.append(ki)
            evs.append(evi)
            nev += 1
        ynew = y + h * sum(A[6][j] * ks[j] for j in range(6))
        e = h * sum(E[j] * ks[j] for j in range(7)) / (atol + rtol * np.maximum(abs(y), abs(ynew)))
        err = math.sqrt(np.mean(e * e))
        if err > 1:
            h *= max(0.2, 0.9 * err ** -0.2)
            continue
        r2 = ynew - y
        r3 = h * ks[0] - r2
        r4 = r2 - h * ks[6] - r3
        r5 = h * sum(DD[j] * ks[j] for j in range(7))
        steps.append((t, h, y.copy(), r2, r3, r4, r5))
        if shares is not None:
            shares.append((t, h, e * e / np.sum(e * e)))
        if evs[6] < 0 and t > 0.01:  # the leg force returns to zero: take-off
            lo, hi = 0.0, 1.0
            for _ in range(60):
                th = 0.5 * (lo + hi)
                if f(0, y + th * (r2 + (1 - th) * (r3 + th * (r4 + (1 - th) * r5))))[1] < 0:
                    hi = th
                else:
                    lo = th
            return steps, t + lo * h, nev
        t, y, k1, ev1 = t + h, ynew, ks[6], evs[6]
        h *= min(10, max(0.2, 0.9 * err_old ** 0.04 * max(err, 1e-10) ** -0.17))
        err_old = max(err, 1e-4)


def dense(steps, tt):
    for t, h, y, r2, r3, r4, r5 in steps:
        if t <= tt <= t + h + 1e-15:
            th = (tt - t) / h
            return y + th * (r2 + (1 - th) * (r3 + th * (r4 + (1 - th) * r5)))
    raise ValueError(tt)


def main():
    y0 = touchdown()
    def takeoff(t, y):
        return f_cart(t, y)[1] if t > 0.01 else 1.0

    takeoff.terminal, takeoff.direction = True, -1
    ref = solve_ivp(lambda t, y: f_cart(t, y)[0], (0, 0.3), y0, method="DOP853", rtol=1e-13, atol=1e-14,
                    dense_output=True, events=takeoff)
    toff = ref.t_events[0][0]
    print(f"1. contact time {toff * 1e3:.4f} ms (reference: DOP853, rtol 1e-13)")
    ts = np.arange(0, math.floor(toff * 1e3) + 1) * 1e-3
    gref = np.array([grf_cart(ref.sol(t)) for t in ts])
    peak = np.max(np.hypot(gref[:, 0], gref[:, 1]))

    print("\n2. Jacobian eigenvalues (1/s) with the largest modulus, along the stance")
    for t in [0.005, 0.010, 0.015, 0.020, 0.030, 0.040, 0.060, 0.080, 0.100, 0.115]:
        y = ref.sol(t)
        f0 = f_cart(t, y)[0]
        jac = np.zeros((8, 8))
        for c in range(8):
            yp = y.copy()
            dh = 1e-7 * max(abs(y[c]), 1e-3)
            yp[c] += dh
            jac[:, c] = (f_cart(t, yp)[0] - f0) / dh
        lam = sorted(np.linalg.eigvals(jac), key=lambda z: -abs(z))[:3]
        print(f"   t = {t * 1e3:5.1f} ms: " + ", ".join(f"{z.real:7.1f}{z.imag:+7.1f}i" for z in lam))

    print("\n3. share of the error norm by state component (DP5, rtol 1e-8, atol 4e-7, Cartesian)")
    shares = []
    dp5(f_cart, y0, 1e-8, 4e-7, shares)
    names = ["x1", "y1", "u1", "w1", "x2", "y2", "u2", "w2"]
    for lo, hi in [(0, 0.04), (0.04, 1)]:
        rows = [s for t, h, s in shares if lo <= t < hi]
        mean = np.mean(rows, axis=0)
        hs = [h for t, h, _ in shares if lo <= t < hi]
        print(f"   {lo * 1e3:3.0f}-{min(hi, toff) * 1e3:3.0f} ms: {len(rows)} steps of {min(hs) * 1e3:.2f}-{max(hs) * 1e3:.2f} ms; "
              + " ".join(f"{n} {v:.0%}" for n, v in zip(names, mean)))

    print("\n4. evaluations against the GRF error (to take-off, 1 kHz samples)")
    for name, f, y, grf in [("Cartesian", f_cart, y0, grf_cart), ("rotating frame", f_rot, rot_of_cart(y0), grf_rot)]:
        for atol in [1e-7, 4e-7, 1e-6, 3e-6]:
            steps, t1, nev = dp5(f, y, 1e-8, atol)
            g = np.array([grf(dense(steps, t)) for t in ts if t <= t1])
            err = np.max(np.hypot(*(g - gref[: len(g)]).T)) / peak
            passive = sum(1 for s in steps if s[0] < 0.04)
            print(f"   {name:14} ours   atol {atol:.0e}: {len(steps):3} steps ({passive} before 40 ms), "
                  f"{nev:3} evaluations, GRF error {err:.1e}")
        for method in ["RK45", "DOP853"]:
            for atol in [1e-7, 1e-6]:
                s = solve_ivp(lambda t, yy: f(t, yy)[0], (0, toff), y, method=method, rtol=1e-8, atol=atol,
                              dense_output=True)
                g = np.array([grf(s.sol(t)) for t in ts])
                err = np.max(np.hypot(*(g - gref).T)) / peak
                print(f"   {name:14} {method:6} atol {atol:.0e}: {len(s.t) - 1:3} steps, {s.nfev:3} evaluations, "
                      f"GRF error {err:.1e}")

    print("\n5. implicit and multistep methods (SciPy), Cartesian: steps are accuracy-bound too")
    for method in ["Radau", "BDF", "LSODA"]:
        for atol in [1e-7, 1e-6, 1e-5]:
            s = solve_ivp(lambda t, yy: f_cart(t, yy)[0], (0, toff), y0, method=method, rtol=1e-8, atol=atol,
                          dense_output=True)
            g = np.array([grf_cart(s.sol(t)) for t in ts])
            err = np.max(np.hypot(*(g - gref).T)) / peak
            passive = int(np.sum(s.t[:-1] < 0.04))
            print(f"   {method:6} atol {atol:.0e}: {len(s.t) - 1:3} steps ({passive} before 40 ms), "
                  f"{s.nfev:4} evaluations (+{s.njev} Jacobians, {s.nlu} LU), GRF error {err:.1e}")


if __name__ == "__main__":
    main()
